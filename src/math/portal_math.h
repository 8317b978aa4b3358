// The portal view modes of the paper's Section 4 as world-space transforms, and the polygon and
// frustum helpers the planner needs. World space is metres; a view matrix maps world to eye
// space (GL conventions: the eye looks down -Z).
#pragma once

#include "vitrum/geometry.h"
#include "vitrum/scene.h"

#include <glm/glm.hpp>

#include <optional>
#include <vector>

namespace vitrum {

// The reflection in `plane` (Eq. 8): x' = x - 2 (n·x + d) n. Its own inverse; determinant -1.
glm::mat4 mirrorMatrix(const Plane& plane);

// Snell's law (Eqs. 10-12): the refracted direction of the unit direction `v` meeting a surface
// whose unit normal `n` faces against it (n·v < 0), for the index ratio eta = n1 / n2. Empty
// under total internal reflection.
std::optional<glm::vec3> refractDirection(const glm::vec3& v, const glm::vec3& n, float eta);

// The rotation taking unit vector `from` onto unit vector `to`, about their common
// perpendicular (the identity when they are equal).
glm::mat3 rotationBetween(const glm::vec3& from, const glm::vec3& to);

// A refraction portal's observer transform T for an eye at `eye` looking through the point `p`
// of the plane whose unit normal `n` faces the eye, with eta = n1 / n2 (Eqs. 10-13): the eye
// turns about `p` by the rotation from Vi = p - eye to Vref, and moves to
// O' = p - distanceScale |Vi| Vref (1 for the paper's mode, n2/n1 for `axis`). The transform
// maps the real camera's frame onto the virtual one; empty under total internal reflection.
std::optional<glm::mat4> refractionTransform(const glm::vec3& eye, const glm::vec3& p,
                                             const glm::vec3& n, float eta,
                                             float distanceScale = 1.0f);

// The paraxial image of what lies behind a flat interface: a scale by `factor` (n1/n2) along
// the plane's normal, about the plane.
glm::mat4 apparentDepthMatrix(const Plane& plane, float factor);

// Exact refraction through a chain of flat interfaces, for RefractionMode::Vertex. Plane i is
// dot(planeNormal(i), x) + offsets[i] = 0, its unit normal pointing back towards where the
// light comes from (the eye's side); the eye lies on the positive side of plane 0 and light
// crosses the planes in the order listed. indices[0] is the eye's medium, indices[i + 1] the
// medium beyond plane i. `parallel` (all planes share `normal`, listed away from the eye: a
// slab, a pool's surface and floor) is solved exactly as one 1-D problem; otherwise each
// plane has its own normal in `normals` (normals[0] == normal: the first plane's), as when
// light enters a box's top and leaves through a side face, and the path is found by
// Gauss-Newton on two parameters (chainPath). A chain may also reflect at a plane (bit k of
// `reflections`: a mirror, or a face of a volume seen by total internal reflection from inside
// a warped view): the light turns back there and stays in its medium (indices[k + 1] ==
// indices[k]); such chains are never `parallel`.
constexpr int kMaxWarpInterfaces = 4;
struct WarpInterfaces {
    int count = 0; // 0: no interface, nothing bends
    glm::vec3 normal{0.0f, 0.0f, 1.0f};
    float offsets[kMaxWarpInterfaces] = {};
    float indices[kMaxWarpInterfaces + 1] = {1.0f, 1.0f, 1.0f, 1.0f, 1.0f};
    bool parallel = true;
    glm::vec3 normals[kMaxWarpInterfaces] = {}; // used where !parallel
    int reflections = 0;                        // bit k: plane k reflects (never `parallel`)
    // A chain's second guess at where a path meets the first plane (chainPath), where the
    // first has no path: the ray through the middle of the view's image, which has one. Unset
    // (the eye's foot, `hasStart` false) where there is no view.
    glm::vec3 start{0.0f};
    bool hasStart = false;
    glm::vec3 planeNormal(int i) const { return parallel ? normal : normals[i]; }
    bool reflects(int i) const { return ((reflections >> i) & 1) != 0; }
};

// The light path from `eye` to `x` that obeys Snell's law at every plane. Parallel planes:
// all of it lies in the plane of incidence (eye, x and the normal), where it is a 1-D
// problem in the invariant p = n sin θ: the horizontal distance D between the feet of the eye
// and of x is the sum of h_i tan θ_i over the layers crossed (h_i their heights along the
// normal), increasing in p; it is solved by safeguarded Newton steps on q = tan θ in the
// layer of least index (so that D(q) has no pole) with a bisection fallback. Every x has a
// solution (TIR limits the eye's side only). Other chains: chainPath. `warped` is where the
// vertex is drawn: on the incident ray from the eye at the path's length, so that depth stays
// ordered along each ray. A point in front of the last plane (clipped, but the clipper
// interpolates towards it) gets the warp continued linearly from its foot on the plane, so
// that a segment crossing the plane stays nearly straight; where that rate of change exceeds
// kMaxWarpSlope (leaving a denser medium outside the Snell window's footprint, where
// everything just beyond the plane is seen at the critical angle) it is taken as lying a hair
// behind the plane (1e-5 of the path's scale), which keeps the map continuous there.
constexpr double kMaxWarpSlope = 8.0;
struct RefractedPath {
    glm::vec3 warped{0.0f};    // eye + length × (direction of the first segment)
    glm::vec3 entry{0.0f};     // where the path meets the first plane (x when it crosses none)
    glm::vec3 direction{0.0f}; // unit direction of the last segment, arriving at x
    int crossed = 0;           // planes the path crosses (all of them, see above)
    double invariant = 0.0;    // p = n sin θ, the same in every layer (parallel planes only)
    double length = 0.0;       // the path's geometric length
    // False where a non-parallel chain has no path to x (see chainPath): the path is then the
    // one through the first plane alone to x mirrored back, or the unfolded stack's (see
    // unfoldedChain), and the renderer clips the vertex away.
    bool exact = true;
    // Through a chain solved as its unfolded stack: the order of traceChain (scene units),
    // positive where the chain has the path, negative where it breaks, and 0 where the
    // chain's paths end; the renderer cuts the triangles where it crosses 0. nullopt
    // elsewhere.
    std::optional<double> margin;
};
RefractedPath refractedPath(const WarpInterfaces& interfaces, const glm::vec3& eye,
                            const glm::vec3& x);

// The path from `eye` to `x` through every plane of the chain in turn, for planes in any
// orientation (refractedPath uses it where !parallel; it also solves parallel stacks, which
// the tests compare with the 1-D solver). The unknown is P1, the path's point on the first
// plane, in 2-D coordinates of that plane: the ray from the eye through P1 is traced through
// the chain (intersect the next plane, refract by Snell or reflect; it must meet each plane
// from its positive side, going in, and not be totally reflected where it refracts) and the
// residual is x's offset from the final ray, perpendicular to it. Gauss-Newton on the 2x2 normal
// equations with a forward-difference Jacobian and step halving (the best iterate is kept), from
// the first-interface solution (refractedPath through plane 0 alone) to x mirrored back across the
// chain's reflecting planes, or where that cannot be traced the straight line to x. When no iterate
// traces or the best residual stays above kChainTolerance of the path's scale (no such path: x is
// not seen through this chain, e.g. above a pool's water line behind its side face), the result is
// the first-interface solution to x mirrored back (near where a path would put x, which keeps
// the tessellation's levels and frustum test meaningful there) with `exact` false, or for a
// chain solved as its unfolded stack whose order breaks, the stack's path with its margin
// (unfoldedChain); the renderer clips such vertices away (drawn anywhere, they could hide what
// the chain does show), or cuts their triangles where the margin crosses 0. The shader's
// chainPath (src/render/shaders/refracted_path.glsl) is the same in float.
constexpr double kChainTolerance = 1e-4;
RefractedPath chainPath(const WarpInterfaces& interfaces, const glm::vec3& eye, const glm::vec3& x);

// A chain with one reflecting plane whose refracting planes, once those beyond the reflection
// are mirrored across it (the path unfolded), are all parallel: the glass cube's or the prism's
// top and bottom with a side face's total internal reflection between them, or a side face and
// the opposite one with the bottom's. Its path to x is the parallel stack's 1-D solution to x
// mirrored (as refractedPath solves `stack`; x mirrored lies behind the stack's last plane, or
// there is no path), folded back, where it meets the chain's planes in order (traceChain from
// its entry lands on x): the unfolded stack has exactly one solution, so where the real chain
// does not trace it x has no path (but for x on the stack's last plane, which the 1-D solver
// takes a hair behind it: there Gauss-Newton decides). chainPath solves such chains so, not by
// Gauss-Newton, and the shader's chainPath the same: one 1-D solve and one trace a vertex,
// where Gauss-Newton traces the chain up to 8 times an iteration in the shader (14 here), from
// up to three starts, and longest for vertices with no path. "Parallel" here is to a
// microradian, so that the stack's solution is the chain's to well within its tolerance.
// Where the chain's order breaks, the stack's path still goes on: it is the answer without a
// path there, with RefractedPath::margin, so that the warp goes on smoothly past where the
// chain's paths end and the renderer cuts the triangles there, not at whole triangles.
// The stack: parallel, the chain's refracting planes, those beyond the reflection mirrored.
std::optional<WarpInterfaces> unfoldedChain(const WarpInterfaces& interfaces);

// The ray from `eye` through `p1` (on the first plane) traced through the chain: false under
// total internal reflection or where it misses a plane's half-space; else `exit`, the point
// on the last plane, `direction`, the unit direction beyond it, and `length`, the path's
// length from the eye to `exit`. `order`, where given: the least distance the ray runs from
// one plane to the next, negative where it stops at a plane already behind it (it changes sign
// continuously where the chain's order first breaks; beyond, where a later plane is behind
// too, it may jump, keeping its sign); nullopt where it stops otherwise.
bool traceChain(const WarpInterfaces& interfaces, const glm::dvec3& eye, const glm::dvec3& p1,
                glm::dvec3& exit, glm::dvec3& direction, double& length,
                std::optional<double>* order = nullptr);

// Vertex mode's tessellation level for an edge from a to b (world space) drawn by a view with
// these interfaces and `viewProjection` into an image of `finalImageSize` final-image pixels
// (its texels times the final-image pixels one stands for: an image drawn at 2 texels a
// pixel is tessellated as finely as one at 1): one segment per kTessellationSegmentPixels of
// the warped edge's length on screen, and enough segments that the warped curve strays less
// than kTessellationDeviationPixels from its chords (the deviation of the warped midpoint from
// the chord, falling with the square of the segment count), within [1, kMaxTessellationLevel].
// An edge some of whose samples (ends and midpoint) have a path through a chain and some have
// none and no RefractedPath::margin gets a segment per kTessellationBoundarySegmentPixels
// instead: its vertices without a path are clipped away, and the finer segments cut it close
// to where its path ends (with a margin the clipper cuts it there). The
// tessellation control shader in src/render/shaders/warp.tesc computes the same.
// Segments of 16 px and 0.1 px of deviation, against 8 px and 0.25 px before: the glass views
// and the pool take 0.71 to 0.85 of the time (the tessellated vertices are solved on
// llvmpipe's calling thread), the accuracy report's views stay within 0.1 dB and 0.05 px, and
// the deviation rule, tighter, puts the vertices where the warp bends: the band at the Snell
// window's edge from under water is no worse (BENCHMARKS.md, "A/B: vertex mode tessellated
// by its bend"). Longer segments (32 px) lost 0.4 dB on the pool from straight above, whose
// warp barely bends: there the segment rule alone bounds how far the rasterizer's
// interpolation across a warped triangle strays from the warp.
constexpr float kTessellationSegmentPixels = 16.0f;
constexpr float kTessellationBoundarySegmentPixels = 1.0f;
constexpr float kTessellationDeviationPixels = 0.1f;
constexpr float kMaxTessellationLevel = 64.0f;
float vertexTessellationLevel(const WarpInterfaces& interfaces, const glm::vec3& eye,
                              const glm::mat4& viewProjection, const glm::vec2& finalImageSize,
                              const glm::vec3& a, const glm::vec3& b);

// Schlick's approximation and the exact dielectric Fresnel reflectance for light crossing from
// index n1 into n2 with cos θ1 = `cosIncident` (> 0). Both return 1 under total internal
// reflection; Schlick takes its cosine on the less dense side.
float schlickFresnel(float cosIncident, float n1, float n2);
bool totalInternalReflection(float cosIncident, float n1, float n2);
float exactFresnel(float cosIncident, float n1, float n2);
// The one Fresnel reflectance of vitrum, by mode, from either side: Schlick's or the exact
// one, or none (0; still 1 under total internal reflection, where there is no transmitted
// ray). The planner, the tracer and, in float, surface.frag's fresnel() compute it.
float fresnelReflectance(FresnelMode mode, float cosIncident, float n1, float n2);

// Clips a convex polygon to the half-space dot(plane, (x, 1)) >= 0 (Sutherland-Hodgman).
std::vector<glm::vec3> clipPolygon(const std::vector<glm::vec3>& polygon, const glm::vec4& plane);

// The six planes of a view-projection matrix's frustum in the space the matrix maps from,
// each as (n, d) with the inside where dot(n, x) + d >= 0 (Gribb & Hartmann).
std::vector<glm::vec4> frustumPlanes(const glm::mat4& viewProjection);

// A polygon's area after projection by `viewProjection`, in pixels of a width × height
// image; corners must lie in front of the eye (clip w > 0).
float projectedArea(const std::vector<glm::vec3>& polygon, const glm::mat4& viewProjection,
                    int width, int height);

// The convex hull of `points` (world space) as the image drawn through `toClip` shows them:
// each of its edges as (n, c), n the unit normal into the hull and n·t + c how far inside that
// edge the image's point t lies, in texels (t from (0, 0) to `texels`), counter-clockwise.
// Empty where the hull has more than `maxEdges` edges or fewer than 3, or a point lies behind
// the image's eye (clip w <= 0) or 1e5 texels or more from the image's corner.
std::vector<glm::vec3> hullEdgesInImage(const std::vector<glm::vec3>& points,
                                        const glm::mat4& toClip, glm::vec2 texels, int maxEdges);

} // namespace vitrum
