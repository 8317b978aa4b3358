// What a view draws of the scene's own geometry, and in what order: CPU culling and sorting
// of instances against a planned view (the renderer draws the list as it is).
#pragma once

#include "plan/view_tree.h"
#include "vitrum/scene.h"

#include <cstddef>
#include <vector>

namespace vitrum {

// Each instance's bounds in world space, [Scene::instances index].
std::vector<Bounds> instanceBounds(const Scene& scene);

// The instances `view` may show, nearest first (by the distance from its eye to their
// bounds), those around the eye (a room) last: those inside its frustum and on the kept side
// of its clip plane; in a warped view, those whose projection onto the first interface can
// reach the image (warpCullingPlanes); in a view inside a glass volume, only those that
// overlap the volume's bounds grown by `volumeTolerance` (metres), since every ray there
// leaves through one of its faces. `bounds` from instanceBounds().
std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, float volumeTolerance);

// The planes drawList culls `view`'s instances by, besides its clip plane: its frustum's, or a
// warped view's warpCullingPlanes (a warped view's frustum holds where things are drawn, not
// where they are).
std::vector<glm::vec4> cullingPlanes(const View& view);

// drawList with the view's cullingPlanes made already (a warped view cuts its triangles to the
// same planes).
std::vector<std::size_t> drawList(const Scene& scene, const std::vector<Bounds>& bounds,
                                  const View& view, std::vector<glm::vec4> planes,
                                  float volumeTolerance);

// A warped view's culling planes, in world space (keep dot(plane, (x, 1)) >= 0): a point X
// outside one of them is not seen. Parallel planes only (chainCullingPlanes for a chain of
// planes of their own). A point X beyond the view's interfaces is drawn on the ray
// from the eye through its path's entry point P1 on the first plane, so P1 lies in Q, where
// the view's frustum (grown by kRegionMarginTexels a side) meets that plane. In the plane of
// incidence P1 lies on the segment from the eye's foot F to X's projection onto the plane, at
// h0 tan θ0 from F, and X's horizontal distance D from F grows with the path's invariant p,
// which Q bounds. So, on the plane's coordinates:
// - X projects inside the wedge from F through Q, and on the kept side of each frustum side
//   plane that F lies outside of (each extruded along the normal);
// - D ≤ D(p_max) and D ≥ D(p_min): for X beyond the last plane both are affine in X's depth
//   there, bounded by planes through the wedge's sides and middle.
// Valid for points beyond the last interface, the only ones a warped view draws (its clip
// plane is the last interface's).
constexpr float kRegionMarginTexels = 8.0f;
std::vector<glm::vec4> warpCullingPlanes(const View& view, const std::vector<glm::vec4>& frustum);

// The culling planes of a view warped through a chain of planes of their own: the rays from
// the eye through kChainBoundaryRays points of each side of its image (grown by
// kRegionMarginTexels a side), traced through the chain's planes, leave the last one as a
// bundle of nearly concurrent lines (exactly so where the planes reflect). A point the view
// draws lies on one of them, so inside their hull: for each two neighbouring boundary rays,
// the plane through the first ray and the second's start, moved out until every traced ray
// (those of the boundary and of a grid over the image) up to the view's far plane lies on its
// kept side, and then by 1 % of that distance. Empty (only the clip plane culls) where fewer
// than three boundary rays have a path.
constexpr int kChainBoundaryRays = 8;
std::vector<glm::vec4> chainCullingPlanes(const View& view);

// A warped view's own geometry cut to where it can be seen, in world space: its instances'
// triangles (`list`, mirrors and glass left out) clipped to `planes` (Sutherland-Hodgman, then
// fans), so that vertex mode tessellates only what may reach the image, at levels set by the
// part that does. A triangle wholly inside is kept as it is. Each cut point is computed from
// the edge's two ends in a fixed order, so the triangles on both sides of an edge are cut at
// the same point and their tessellations meet.
struct ClippedDraw {
    std::size_t instance = 0;  // Scene::instances index
    std::size_t primitive = 0; // in its mesh
    std::size_t first = 0;     // ClippedGeometry::vertices, three a triangle
    std::size_t count = 0;
};
struct ClippedGeometry {
    std::vector<Vertex> vertices; // world positions; normals by the instance's normal matrix
    std::vector<ClippedDraw> draws;
};
ClippedGeometry clipGeometry(const Scene& scene, const std::vector<std::size_t>& list,
                             const std::vector<glm::vec4>& planes);

// A chain view's cut geometry (clipGeometry) made into pieces that its tessellation control
// stage can judge on their own: the chain culling planes bound the hull of the rays the view
// traces, whose far parts a warped image does not reach, so a floor there keeps triangles
// whose warped images run hundreds of pixels past the image, and the tessellator gives such
// an edge one segment per kTessellationSegmentPixels along all of its length (most of the
// tessellated vertices of an exact reflection's view lay off the image). An edge whose warped
// image (refractedPath) is longer than kRefineEdgePixels and has an end outside the image
// (grown by kRegionMarginTexels) is halved, its triangle split red-green by the halved edges,
// up to kMaxRefineDepth times; a piece wholly outside one side of the image (its corners and
// edge midpoints, by more than twice its edges bend, as warp.tesc judges, but with each
// midpoint solved on its own where the shader starts it from its corners' solutions) is
// dropped. The decision for an edge depends on its two ends and its depth alone, and a
// midpoint is computed alike from both sides, so the pieces on both sides of an edge meet (no
// cracks).
constexpr float kRefineEdgePixels = 64.0f;
constexpr int kMaxRefineDepth = 4;
ClippedGeometry refineChainGeometry(const View& view, const ClippedGeometry& geometry);
// The same for triangles (three vertices a triangle): a portal cut by clipPortal.
std::vector<Vertex> refineChainTriangles(const View& view, const std::vector<Vertex>& triangles);

// The triangles of `portal` the same way (world space, three vertices a triangle).
std::vector<Vertex> clipPortal(const Scene& scene, const Portal& portal,
                               const std::vector<glm::vec4>& planes);

} // namespace vitrum
