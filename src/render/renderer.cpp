// Executes a view tree (../shared/DESIGN.md): every portal view is drawn children first into a
// pooled target (level by level, a level's small images in one atlas, when the frame keeps no
// images; depth first otherwise), then its parent draws the portal with the layers of
// SCENES.md sampling the children's images.
#include "vitrum/renderer.h"

#include "gl/shader.h"
#include "math/portal_math.h"
#include "plan/atlas.h"
#include "plan/draw_list.h"
#include "plan/portal_grid.h"
#include "plan/view_tree.h"
#include "render/gpu_scene.h"
#include "render/image_cache.h"
#include "render/profiler.h"
#include "render/programs.h"
#include "render/shader_interface.h"
#include "render/targets.h"

#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <array>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <optional>

namespace vitrum {
namespace {

// A portal view's image as its parent samples it: the target, the view-projection it was
// drawn with (a kept image's own, not the view's now), and whether it sees from the parent's
// eye through a warp (vertex mode), so that it is sampled where the parent draws a point.
struct ChildImage {
    const PortalTarget* target = nullptr;
    glm::mat4 viewProjection{1.0f};
    bool warped = false;
    bool coverage = false; // View::coverage: its alpha is what share of a texel shows something
    // Its view sees from inside a glass volume (View::volume), so it draws the volume's faces
    // alone: beside the portal's outline it shows the background (portalEdgesInImages).
    bool insideVolume = false;
    std::uint64_t kept = 0; // the image cache's entry shown, 0 for an image drawn this frame
    // Fading from the image shown before (RenderSettings::fadeSeconds): it, its camera, and
    // its weight, 0 for none.
    const PortalTarget* previous = nullptr;
    glm::mat4 previousViewProjection{1.0f};
    float previousWeight = 0.0f;
    // Where the image lies in its target, as (origin, size) in texture coordinates: all of it,
    // or its rectangle in an atlas.
    glm::vec4 rect{0.0f, 0.0f, 1.0f, 1.0f};
};
// A view's child images by (portal draw, layer: 0 reflection, 1 refraction, 2 the reflection's
// fallback, PortalDraw::reflectionFallback).
using ChildImages = std::map<std::pair<size_t, int>, ChildImage>;

// The portal's outline in each image it shows, for insidePortal in surface.frag: set 0 in its
// reflection's (or, for an exact reflection, whose warped lookups keep none, in its fallback's),
// 1 in its refraction's, 2 and 3 in the images those fade from (so that a fade mixes what the
// portal shows in both).
struct PortalEdges {
    std::array<glm::vec3, shader::kPortalEdgeSets * shader::kMaxPortalEdges> edges{};
    glm::ivec4 counts{0};
};

// Only for images whose view sees from inside a glass volume (ChildImage::insideVolume): beside
// the portal's outline they show the background. Other images show what lies beyond the
// portal's plane there, as the outline continued, and their lookups stay where they are. Not
// for lookups at warped points (ChildImage::warped in a warped view): the outline bends there.
// `fallback`: the reflection's fallback image (PortalDraw::reflectionFallback), or `none`.
PortalEdges portalEdgesInImages(const View& view, const Portal& portal,
                                const ChildImages::const_iterator (&layers)[2],
                                ChildImages::const_iterator fallback,
                                ChildImages::const_iterator none) {
    PortalEdges out;
    for (int set = 0; set < shader::kPortalEdgeSets; ++set) {
        if (layers[set % 2] == none)
            continue;
        const ChildImages::const_iterator image =
            set == 0 && fallback != none ? fallback : layers[set % 2];
        const ChildImage& shown = image->second;
        const bool previous = set >= 2;
        // An image faded from goes by the warp of the one it gives way to (portalCoord).
        if ((previous && shown.previousWeight <= 0.0f) || !shown.insideVolume ||
            (shown.warped && view.warp.count > 0))
            continue;
        const PortalTarget& target = previous ? *shown.previous : *shown.target;
        const glm::vec2 size = glm::vec2(target.width, target.height) *
                               (previous ? glm::vec2(1.0f) : glm::vec2(shown.rect.z, shown.rect.w));
        const std::vector<glm::vec3> edges = hullEdgesInImage(
            portal.outline, previous ? shown.previousViewProjection : shown.viewProjection, size,
            shader::kMaxPortalEdges);
        std::copy(edges.begin(), edges.end(), out.edges.begin() + set * shader::kMaxPortalEdges);
        out.counts[set] = static_cast<int>(edges.size());
    }
    return out;
}

// Whether a path stopped for `stop` was cut by the view or the pixel budget.
bool cutByBudget(StopReason stop) {
    return stop == StopReason::Budget || stop == StopReason::PixelBudget;
}

// Whether a portal drawn with no view for `stop` shows its latest kept image: a path cut by a
// limit (instead of SCENES.md's black) or a portal out of range, as the settings say.
bool showsLatestImage(StopReason stop, const RenderSettings& settings) {
    const bool cut = stop == StopReason::DepthLimit || cutByBudget(stop);
    return (cut && settings.cutFallback == RenderSettings::CutFallback::LatestImage) ||
           (stop == StopReason::OutOfRange &&
            settings.rangeFallback == RenderSettings::RangeFallback::LatestImage);
}

// The image cache's key of a view through `portal` seen from the view at `parent`: its path
// of portals and kinds from the root ("/3r/7t").
std::string childViewKey(const std::string& parent, int portal, bool reflection) {
    return parent + "/" + std::to_string(portal) + (reflection ? "r" : "t");
}

// The key of view `v` seen from the view keyed `parent`: an exact (warped) reflection's ends
// in "w", its fallback's as any reflection's.
std::string childViewKey(const std::string& parent, const View& v) {
    const bool reflection = v.kind == ViewKind::Reflection;
    return childViewKey(parent, v.portal, reflection) + (reflection && v.warp.count > 0 ? "w" : "");
}

// The child view that layer `layer` of ChildImages shows for `draw`, or -1.
int layerChild(const PortalDraw& draw, int layer) {
    return layer == 0 ? draw.reflection : layer == 1 ? draw.refraction : draw.reflectionFallback;
}

// A portal's name as part of a file name: node names may hold anything, '/' and ".." too.
std::string fileNamePart(const std::string& name) {
    std::string out = name;
    for (char& c : out)
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != '#' && c != '_' && c != '-')
            c = '_';
    return out;
}

// GL's row 0 is the bottom; images keep the top row first.
void flipRows(LinearImage& image) {
    const size_t row = static_cast<size_t>(image.width) * 4;
    for (int y = 0; y < image.height / 2; ++y)
        std::swap_ranges(image.rgba.begin() + y * row, image.rgba.begin() + (y + 1) * row,
                         image.rgba.begin() + (image.height - 1 - y) * row);
}

// The width × height texels of `texture` from `origin` (an image in an atlas, or all of one).
LinearImage readTexture(const gl::Texture& texture, glm::ivec2 origin, int width, int height) {
    LinearImage image{width, height, std::vector<float>(static_cast<size_t>(width) * height * 4)};
    glGetTextureSubImage(texture.id(), 0, origin.x, origin.y, 0, width, height, 1, GL_RGBA,
                         GL_FLOAT, static_cast<GLsizei>(image.rgba.size() * sizeof(float)),
                         image.rgba.data());
    flipRows(image);
    return image;
}

} // namespace

struct Renderer::Impl {
    const Scene& scene;
    GpuScene gpu;
    ProgramVariants programs;
    // Whether any portal has a range of its own.
    const bool portalRanges;
    // The view being drawn: how its program places geometry, the primitives its draws take,
    // its serial (so that a program gets the view's uniforms once), the frame's points and
    // mapping, and the glass volume's planes a warped view keeps to.
    const View* view = nullptr;
    ProgramKey::Geometry geometry = ProgramKey::kForward;
    bool warped = false;
    GLenum primitives = GL_TRIANGLES;
    unsigned viewSerial = 0;
    bool framePoints = false;
    bool frameGrid = false;
    bool frameFades = false; // kept images may give way to fresh ones with a fade
    std::vector<glm::vec4> volumePlanes;
    // The view's cullingPlanes, made once by setView for its geometry and (through a chain)
    // its portals.
    std::vector<glm::vec4> viewCullingPlanes;
    GLuint currentProgram = 0;
    ProgramVariants::Compiled* currentCompiled = nullptr; // useProgram's last
    FrameTarget target;
    TargetPool pool;
    gl::Buffer grid{gl::NoCreate};
    PortalGrids grids; // what `grid` holds
    std::vector<ViewImage> viewImages;
    // Per instance, made once: world bounds (for the draw lists), the normal matrix, and
    // whether its transform mirrors (turns counter-clockwise faces clockwise).
    struct InstanceFrame {
        glm::mat3 normalMatrix;
        bool mirrors = false;
    };
    std::vector<InstanceFrame> instanceFrames; // [Scene::instances index]
    std::vector<Bounds> bounds;                // [Scene::instances index]
    float volumeTolerance = 0.0f; // m; as far as a volume's faces are moved out (clip offset)
    int maxSamples = 0;
    int maxSize = 0;
    int maxTextureSize = 0;
    int maxTextureUnits = 0; // the fragment stage's, GL_MAX_TEXTURE_IMAGE_UNITS
    gl::Sampler blurSampler; // trilinear and clamped: blur()'s lookups of the mip chains
    // The geometry of the parallel warped view being drawn (drawClippedGeometry).
    gl::Buffer clippedVertices;
    gl::VertexArray clippedArray;

    Impl(const Scene& s, GpuScene g)
        : scene(s), gpu(std::move(g)), programs(s, gpu.lightCount),
          portalRanges(std::any_of(s.instances.begin(), s.instances.end(),
                                   [](const Instance& i) { return i.portalSettings.range; })) {}

    // A pass binds at most this many texture units (RenderSettings::textureUnits, or all that
    // this GL leaves a layer expression's textures: those from shader::kLayerTexturesUnit on).
    int layerUnits(const RenderSettings& settings) const {
        return settings.textureUnits > 0 ? settings.textureUnits
                                         : maxTextureUnits - shader::kLayerTexturesUnit;
    }

    // Splits the materials' expressions for the frame's units and compiles the programs the
    // frame's views need that are not made yet.
    Status preparePrograms(const ViewTree& tree, const RenderSettings& settings) {
        std::vector<ProgramKey::Geometry> geometries;
        for (const View& v : tree.views)
            if (std::find(geometries.begin(), geometries.end(), geometryOf(v)) == geometries.end())
                geometries.push_back(geometryOf(v));
        return programs.prepare(geometries, framePoints, frameGrid, frameFades,
                                layerUnits(settings));
    }

    // Makes the program of a material's pass current in the view being drawn, with the view's
    // uniforms. False (nothing to draw with) only if preparePrograms was not called.
    bool useProgram(const MaterialPass& pass, bool fading) {
        ProgramKey key = pass.key;
        key.geometry = geometry;
        key.points = framePoints;
        key.grid = frameGrid;
        key.fade = fading;
        ProgramVariants::Compiled* found = programs.find(key);
        if (!found)
            return false;
        ProgramVariants::Compiled& compiled = *found;
        currentCompiled = &compiled;
        if (compiled.program.id() != currentProgram) {
            glUseProgram(compiled.program.id());
            currentProgram = compiled.program.id();
        }
        if (compiled.viewSerial != viewSerial) {
            uploadViewUniforms(*view);
            compiled.viewSerial = viewSerial;
        }
        return true;
    }

    // The paper's grid for every portal drawn this frame, in one buffer made for the frame.
    // Each draw gets a range of its own, so no draw's data is rewritten while an earlier draw
    // may still read it (llvmpipe was seen to let queued draws read data updated after them).
    void uploadGrids(const ViewTree& tree, int n) {
        GLint alignment = 256;
        glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &alignment);
        grids = portalGrids(tree, n, static_cast<std::size_t>(alignment));
        grid = gl::Buffer();
        if (!grids.bytes.empty())
            glNamedBufferStorage(grid.id(), static_cast<GLsizeiptr>(grids.bytes.size()),
                                 grids.bytes.data(), 0);
    }

    // Starts drawing `v` with its image's lower-left texel at `origin` (in an atlas, else 0):
    // the state every draw of the view shares; each program gets the view's uniforms when it
    // first draws in it.
    void setView(const View& v, glm::ivec2 origin) {
        view = &v;
        ++viewSerial;
        glViewport(origin.x, origin.y, v.width, v.height);
        geometry = geometryOf(v);
        warped = geometry != ProgramKey::kForward;
        primitives = warped ? GL_PATCHES : GL_TRIANGLES;
        if (geometry == ProgramKey::kChain)
            glEnable(GL_CLIP_DISTANCE1); // the evaluation stage's: vertices without a path
        else
            glDisable(GL_CLIP_DISTANCE1);
        if (warped)
            glPatchParameteri(GL_PATCH_VERTICES, 3);
        viewCullingPlanes = cullingPlanes(v);
        volumePlanes.clear();
        if (warped && v.volume >= 0)
            for (const Portal& portal : scene.portals)
                if (portal.volume && portal.instance == v.volume)
                    volumePlanes.emplace_back(portal.plane.normal,
                                              portal.plane.d - volumeTolerance);
        // More faces than the shader holds: none (the depth test alone, as other views).
        if (volumePlanes.size() > static_cast<size_t>(shader::kMaxVolumePlanes))
            volumePlanes.clear();
    }

    // The view's own geometry: everything but mirrors and glass, nearest first so that the
    // depth test rejects hidden fragments before they are shaded.
    void drawGeometry(const ViewTree& tree, int index, FrameStats& stats) {
        const View& view = tree.views[index];
        const std::vector<std::size_t> list =
            drawList(scene, bounds, view, viewCullingPlanes, volumeTolerance);
        if (geometry == ProgramKey::kWarp ||
            (geometry == ProgramKey::kChain && !viewCullingPlanes.empty())) {
            drawClippedGeometry(view, list, viewCullingPlanes, stats);
            return;
        }
        for (const std::size_t i : list) {
            const Instance& instance = scene.instances[i];
            const Mesh& mesh = scene.meshes[instance.mesh];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                const int materialIndex = mesh.primitives[p].material;
                const Material& material = scene.materials[materialIndex];
                // Mirrors and glass are drawn portal by portal below.
                if (material.kind == MaterialKind::Mirror || material.kind == MaterialKind::Glass)
                    continue;
                const GpuPrimitive& gpuPrimitive = gpu.meshes[instance.mesh][p];
                drawPasses(material, materialIndex, static_cast<int>(i), false, [&] {
                    glBindVertexArray(gpuPrimitive.vertexArray.id());
                    glDrawElements(primitives, gpuPrimitive.indexCount, GL_UNSIGNED_INT, nullptr);
                    stats.trianglesDrawn += static_cast<size_t>(gpuPrimitive.indexCount / 3);
                    ++stats.drawCalls;
                });
            }
        }
    }

    // A warped view: its geometry cut on the CPU to where it can be seen (clipGeometry), so
    // that the tessellator gets about the part of each triangle that reaches the image, not a
    // wall many times the image's size at the largest level; through a chain, also into
    // pieces that its tessellation control stage can drop (refineChainGeometry). Through a
    // chain, a wall whose corners all lack a path would otherwise be clipped whole: the
    // vertices with one are those the tessellation puts in the part seen. In world space: the
    // instances' transforms are applied already. One draw a patch: llvmpipe's draw module
    // goes over all of a draw's vertices again each time its buffer of tessellated vertices
    // fills, which cut triangles, many to a draw, made slower than the whole ones.
    // `planes`: the view's cullingPlanes.
    void drawClippedGeometry(const View& view, const std::vector<std::size_t>& list,
                             std::vector<glm::vec4> planes, FrameStats& stats) {
        // A hair in front of the clip plane too: the clip distance cuts there exactly.
        planes.push_back(view.clipPlane + glm::vec4(0.0f, 0.0f, 0.0f, volumeTolerance));
        ClippedGeometry clipped = clipGeometry(scene, list, planes);
        if (!view.warp.parallel)
            clipped = refineChainGeometry(view, clipped);
        if (clipped.vertices.empty())
            return;
        // New storage for each view: draws queued from the last one keep theirs.
        glNamedBufferData(clippedVertices.id(),
                          static_cast<GLsizeiptr>(clipped.vertices.size() * sizeof(Vertex)),
                          clipped.vertices.data(), GL_STREAM_DRAW);
        glBindVertexArray(clippedArray.id());
        for (const ClippedDraw& draw : clipped.draws) {
            const Instance& instance = scene.instances[draw.instance];
            const int materialIndex =
                scene.meshes[instance.mesh].primitives[draw.primitive].material;
            drawPasses(scene.materials[materialIndex], materialIndex,
                       static_cast<int>(draw.instance), true, [&] {
                           for (std::size_t k = 0; k < draw.count; k += 3)
                               glDrawArrays(primitives, static_cast<GLint>(draw.first + k), 3);
                           stats.trianglesDrawn += draw.count / 3;
                           stats.drawCalls += draw.count / 3;
                       });
        }
    }

    // Every pass of an instance's material, each drawn by `draw`; `worldSpace`: its vertices
    // are in world space already.
    template <typename Draw>
    void drawPasses(const Material& material, int materialIndex, int instance, bool worldSpace,
                    Draw&& draw) {
        const std::vector<MaterialPass>& passes = programs.passes(materialIndex);
        for (size_t pass = 0; pass < passes.size(); ++pass) {
            if (!setMaterial(material, passes[pass], false))
                continue;
            beginPass(passes, pass);
            setInstance(instance, *view, worldSpace);
            draw();
        }
        endPasses(passes);
    }

    // The view's mirrors and glass, sampling the images of the children in `images` (a child
    // missing there is drawn as a path that sees black): those that are opaque (`opacity` 1, by
    // portal draw), or those that fade.
    void drawPortals(const ViewTree& tree, int index, const RenderSettings& settings,
                     const ChildImages& images, const std::vector<float>& opacity, bool fadingGlass,
                     FrameStats& stats) {
        const View& view = tree.views[index];
        const FresnelMode fresnel = settings.fresnel.value_or(scene.settings.fresnel);
        const int fresnelMode = fresnel == FresnelMode::Schlick ? shader::kFresnelSchlick
                                : fresnel == FresnelMode::Exact ? shader::kFresnelExact
                                                                : shader::kFresnelNone;
        const bool grid = settings.mapping.kind == Mapping::Kind::Grid;
        // Through a chain, each portal cut to where the view can see, and into pieces
        // (drawClippedGeometry): a face whose corners all lack a path would otherwise be
        // clipped whole.
        std::vector<glm::vec4> portalPlanes;
        if (geometry == ProgramKey::kChain && !viewCullingPlanes.empty()) {
            portalPlanes = viewCullingPlanes;
            portalPlanes.push_back(view.clipPlane + glm::vec4(0.0f, 0.0f, 0.0f, volumeTolerance));
        }
        for (size_t d = 0; d < view.portals.size(); ++d) {
            const PortalDraw& draw = view.portals[d];
            const Portal& portal = scene.portals[draw.portal];
            const Material& material = scene.materials[portal.material];
            // Glass out of range with no image to show (the transparent fallback, or no image
            // kept yet), or seen from air with its views cut by a budget: not drawn, so that
            // what lies behind it shows through, unbent, instead of black (SCENES.md keeps
            // black for the depth limit alone). Inside a volume a cut face is not seen through:
            // unbent from inside glass, the world beyond lands far from where its refraction
            // shows it (the cylinder's mean geometric error rose from 0.8 to 1.8 px). Under
            // CutFallback::Nearest it takes a stand-in's image where there is one
            // (placedChildren), else stays black.
            const bool budgetCut = cutByBudget(draw.stop);
            if (portal.kind == PortalKind::Glass && !images.contains({d, 0}) &&
                !images.contains({d, 1}) &&
                (draw.stop == StopReason::OutOfRange || (budgetCut && view.volume < 0)))
                continue;
            if ((opacity[d] < 1.0f) != fadingGlass || opacity[d] <= 0.0f)
                continue;
            std::vector<Vertex> cutPortal;
            if (!portalPlanes.empty()) {
                cutPortal = refineChainTriangles(view, clipPortal(scene, portal, portalPlanes));
                if (cutPortal.empty())
                    continue;
                glNamedBufferData(clippedVertices.id(),
                                  static_cast<GLsizeiptr>(cutPortal.size() * sizeof(Vertex)),
                                  cutPortal.data(), GL_STREAM_DRAW);
            }
            if (fadingGlass)
                glBlendColor(0.0f, 0.0f, 0.0f, opacity[d]);
            const ChildImages::const_iterator layers[2] = {images.find({d, 0}),
                                                           images.find({d, 1})};
            const float previous[2] = {
                layers[0] != images.end() ? layers[0]->second.previousWeight : 0.0f,
                layers[1] != images.end() ? layers[1]->second.previousWeight : 0.0f};
            const bool fading = previous[0] > 0.0f || previous[1] > 0.0f;
            // Not through the paper's grid, whose lookups go elsewhere.
            const PortalEdges edges =
                grid ? PortalEdges{}
                     : portalEdgesInImages(view, portal, layers, images.find({d, 2}), images.end());
            // Glass fading over what lies behind it blends once: its whole expression in one
            // pass.
            const std::vector<MaterialPass>& passes = programs.passes(portal.material, fadingGlass);
            for (size_t pass = 0; pass < passes.size(); ++pass) {
                if (!setMaterial(material, passes[pass], fading))
                    continue;
                if (!fadingGlass)
                    beginPass(passes, pass);
                if (fading) {
                    glUniform2f(shader::kPreviousWeights, previous[0], previous[1]);
                    for (int layer = 0; layer < 2; ++layer) {
                        if (previous[layer] <= 0.0f)
                            continue;
                        glUniformMatrix4fv(
                            layer == 0 ? shader::kPreviousReflectionMatrix
                                       : shader::kPreviousRefractionMatrix,
                            1, GL_FALSE,
                            glm::value_ptr(layers[layer]->second.previousViewProjection));
                        glBindTextureUnit(shader::kPreviousReflectionUnit + layer,
                                          layers[layer]->second.previous->colour.id());
                    }
                }
                setInstance(portal.instance, view, !cutPortal.empty());
                glUniform1i(shader::kFresnelMode, fresnelMode);
                if (grid)
                    glUniform1i(shader::kGridSize, settings.mapping.gridSize);
                const float side = portal.plane.signedDistance(view.eye);
                const glm::vec3 facing = side >= 0.0f ? portal.plane.normal : -portal.plane.normal;
                glUniform3fv(shader::kFacingNormal, 1, glm::value_ptr(facing));
                glUniform1f(shader::kNNear, draw.nNear);
                glUniform1f(shader::kNFar, draw.nFar);
                glUniform1f(shader::kTransmission, material.transmission);
                // Glass is two-sided; a mirror's back is drawn too (black: it reflects nothing).
                glDisable(GL_CULL_FACE);
                glm::mat4 matrices[2] = {glm::mat4(1.0f), glm::mat4(1.0f)};
                glm::vec4 rects[2] = {glm::vec4(0.0f, 0.0f, 1.0f, 1.0f),
                                      glm::vec4(0.0f, 0.0f, 1.0f, 1.0f)};
                int warpedLookup = 0;
                for (int layer = 0; layer < 2; ++layer) {
                    const auto image = layers[layer];
                    const bool present = image != images.end();
                    glUniform1i(layer == 0 ? shader::kHasReflection : shader::kHasRefraction,
                                present ? 1 : 0);
                    if (!present)
                        continue;
                    matrices[layer] = image->second.viewProjection;
                    rects[layer] = image->second.rect;
                    if (image->second.warped)
                        warpedLookup |= 1 << layer;
                    glBindTextureUnit(shader::kReflectionImageUnit + layer,
                                      image->second.target->colour.id());
                    if (image->second.target->mipmapped) {
                        glBindTextureUnit(shader::kReflectionBlurUnit + layer,
                                          image->second.target->colour.id());
                        glBindSampler(shader::kReflectionBlurUnit + layer, blurSampler.id());
                    }
                    if (settings.writePoints)
                        glBindTextureUnit(shader::kReflectionPointsUnit + layer,
                                          image->second.target->points.id());
                }
                glUniform1i(shader::kWarpedLookup, warpedLookup);
                const bool anyEdges = edges.counts != glm::ivec4(0);
                if (anyEdges || currentCompiled->holdsPortalEdges) {
                    glUniform3fv(shader::kPortalEdges, static_cast<GLsizei>(edges.edges.size()),
                                 glm::value_ptr(edges.edges[0]));
                    glUniform4iv(shader::kPortalEdgeCounts, 1, glm::value_ptr(edges.counts));
                    currentCompiled->holdsPortalEdges = anyEdges;
                }
                bindReflectionFallback(images, d, layers, settings);
                glUniform4fv(shader::kReflectionRect, 1, glm::value_ptr(rects[0]));
                glUniform4fv(shader::kRefractionRect, 1, glm::value_ptr(rects[1]));
                glUniformMatrix4fv(shader::kReflectionMatrix, 1, GL_FALSE,
                                   glm::value_ptr(matrices[0]));
                glUniformMatrix4fv(shader::kRefractionMatrix, 1, GL_FALSE,
                                   glm::value_ptr(matrices[1]));
                const GpuPortal& gpuPortal = gpu.portals[draw.portal];
                if (grid)
                    glBindBufferRange(GL_SHADER_STORAGE_BUFFER, shader::kGridBinding,
                                      this->grid.id(),
                                      static_cast<GLintptr>(grids.offsets[index][d]),
                                      static_cast<GLsizeiptr>(grids.bytesPerDraw));
                if (cutPortal.empty()) {
                    glBindVertexArray(gpuPortal.vertexArray.id());
                    glDrawElements(primitives, gpuPortal.indexCount, GL_UNSIGNED_INT, nullptr);
                    stats.trianglesDrawn += static_cast<size_t>(gpuPortal.indexCount / 3);
                    ++stats.drawCalls;
                } else {
                    // One draw a patch, as drawClippedGeometry does.
                    glBindVertexArray(clippedArray.id());
                    for (std::size_t k = 0; k < cutPortal.size(); k += 3)
                        glDrawArrays(primitives, static_cast<GLint>(k), 3);
                    stats.trianglesDrawn += cutPortal.size() / 3;
                    stats.drawCalls += cutPortal.size() / 3;
                }
            }
            if (!fadingGlass)
                endPasses(passes);
        }
        glBindVertexArray(0);
    }

    // The uniforms and textures of draw `d`'s coverage: which of its layers' images (`layers`,
    // found in `images`) carry it, and an exact reflection's fallback image.
    void bindReflectionFallback(const ChildImages& images, size_t d,
                                const ChildImages::const_iterator (&layers)[2],
                                const RenderSettings& settings) {
        int childCoverage = 0;
        for (int layer = 0; layer < 2; ++layer)
            if (layers[layer] != images.end() && layers[layer]->second.coverage)
                childCoverage |= 1 << layer;
        glUniform1i(shader::kChildCoverage, childCoverage);
        const auto fallback = images.find({d, 2});
        const bool present = fallback != images.end() && layers[0] != images.end();
        glUniform1i(shader::kHasReflectionFallback, present ? 1 : 0);
        if (!present)
            return;
        glUniformMatrix4fv(shader::kReflectionFallbackMatrix, 1, GL_FALSE,
                           glm::value_ptr(fallback->second.viewProjection));
        glUniform4fv(shader::kReflectionFallbackRect, 1, glm::value_ptr(fallback->second.rect));
        glBindTextureUnit(shader::kReflectionFallbackUnit, fallback->second.target->colour.id());
        if (settings.writePoints)
            glBindTextureUnit(shader::kReflectionFallbackPointsUnit,
                              fallback->second.target->points.id());
    }

    // Glass fading in or out (opacity between 0 and 1) over the view's geometry: its depth
    // first, so that only its nearest surface (whose image shows the rest) is blended, once.
    // The points output takes the glass's points unblended.
    void drawFadingGlass(const ViewTree& tree, int index, const RenderSettings& settings,
                         const ChildImages& images, const std::vector<float>& opacity,
                         FrameStats& stats) {
        glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        drawPortals(tree, index, settings, images, opacity, true, stats);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthFunc(GL_LEQUAL);
        glEnablei(GL_BLEND, 0);
        glBlendFunci(0, GL_CONSTANT_ALPHA, GL_ONE_MINUS_CONSTANT_ALPHA);
        drawPortals(tree, index, settings, images, opacity, true, stats);
        glDisablei(GL_BLEND, 0);
        glDepthFunc(GL_LESS);
    }

    // The current program's uniforms that every draw of `v` shares: its camera and clip
    // plane, and in a warped view its interfaces and the volume it keeps to.
    void uploadViewUniforms(const View& v) {
        const glm::mat4 viewProjection = v.projection * v.view;
        glUniformMatrix4fv(shader::kViewProjection, 1, GL_FALSE, glm::value_ptr(viewProjection));
        glUniform4fv(shader::kClipPlane, 1, glm::value_ptr(v.clipPlane));
        glUniform3fv(shader::kEyePosition, 1, glm::value_ptr(v.eye));
        glUniform1f(shader::kLayerTime, static_cast<float>(frameSeconds));
        glUniform1i(shader::kCoverageOutput, v.coverage ? 1 : 0);
        if (!warped)
            return;
        const glm::vec2 finalSize = finalImageSize(v);
        glUniform2f(shader::kFinalImageSize, finalSize.x, finalSize.y);
        glUniform1i(shader::kWarpCount, v.warp.count);
        glUniform3fv(shader::kWarpNormal, 1, glm::value_ptr(v.warp.normal));
        glUniform1fv(shader::kWarpOffsets, kMaxWarpInterfaces, v.warp.offsets);
        glUniform1fv(shader::kWarpIndices, kMaxWarpInterfaces + 1, v.warp.indices);
        glUniform1i(shader::kWarpParallel, v.warp.parallel ? 1 : 0);
        glUniform3fv(shader::kWarpNormals, kMaxWarpInterfaces, glm::value_ptr(v.warp.normals[0]));
        glUniform1i(shader::kWarpReflections, v.warp.reflections);
        glUniform1i(shader::kCoverageView, v.coverage ? 1 : 0);
        glUniform3fv(shader::kWarpStart, 1, glm::value_ptr(v.warp.start));
        glUniform1i(shader::kWarpHasStart, v.warp.hasStart ? 1 : 0);
        const std::optional<WarpInterfaces> stack = unfoldedChain(v.warp);
        glUniform1i(shader::kWarpUnfoldedCount, stack ? stack->count : 0);
        if (stack) {
            glUniform1fv(shader::kWarpUnfoldedOffsets, kMaxWarpInterfaces, stack->offsets);
            glUniform1fv(shader::kWarpUnfoldedIndices, kMaxWarpInterfaces + 1, stack->indices);
        }
        glUniform1i(shader::kVolumePlaneCount, static_cast<GLint>(volumePlanes.size()));
        if (!volumePlanes.empty())
            glUniform4fv(shader::kVolumePlanes, static_cast<GLsizei>(volumePlanes.size()),
                         glm::value_ptr(volumePlanes[0]));
    }

    // `worldSpace`: the vertices are in world space already (drawClippedGeometry), so the
    // model and normal matrices are the identity; the winding still follows the instance's.
    void setInstance(int index, const View& view, bool worldSpace = false) {
        const InstanceFrame& frame = instanceFrames[index];
        const glm::mat4 model = worldSpace ? glm::mat4(1.0f) : scene.instances[index].world;
        const glm::mat3 normalMatrix = worldSpace ? glm::mat3(1.0f) : frame.normalMatrix;
        glUniformMatrix4fv(shader::kModel, 1, GL_FALSE, glm::value_ptr(model));
        glUniformMatrix3fv(shader::kNormalMatrix, 1, GL_FALSE, glm::value_ptr(normalMatrix));
        // A mirroring transform, of the instance or of the view, turns counter-clockwise faces
        // clockwise on screen.
        glFrontFace(frame.mirrors != view.mirrored ? GL_CW : GL_CCW);
    }

    // Makes the program of the material's pass current and sets its uniforms and textures;
    // false when there is none.
    bool setMaterial(const Material& material, const MaterialPass& pass, bool fading) {
        if (!useProgram(pass, fading))
            return false;
        const bool doubleSided = material.doubleSided || material.kind == MaterialKind::Glass;
        if (doubleSided)
            glDisable(GL_CULL_FACE);
        else
            glEnable(GL_CULL_FACE);
        glUniform4fv(shader::kBaseColor, 1, glm::value_ptr(material.baseColorFactor));
        glUniform1i(shader::kDoubleSided, doubleSided ? 1 : 0);
        if (pass.key.textured) {
            const GpuTexture& texture = gpu.textures[material.baseColorTexture];
            glBindTextureUnit(shader::kBaseColorTextureUnit, texture.texture.id());
            glBindSampler(shader::kBaseColorTextureUnit, texture.sampler.id());
        }
        for (size_t slot = 0; slot < pass.textures.size(); ++slot) {
            const GpuTexture& texture = gpu.textures[pass.textures[slot]];
            const GLuint unit = shader::kLayerTexturesUnit + static_cast<GLuint>(slot);
            glBindTextureUnit(unit, texture.texture.id());
            glBindSampler(unit, texture.sampler.id());
        }
        return true;
    }

    // Pass `i` of a material's `passes`, after the first, joins what the ones before it left
    // (Eq. 1's +): drawn where the first one drew (its depth, equal), blended by the pass's
    // operator, the alpha channel kept; the points output is the first pass's.
    void beginPass(const std::vector<MaterialPass>& passes, size_t i) {
        // The first pass writes the coverage as its alpha, which the blends of the others
        // keep; theirs is the pass's own, which the blend may use.
        glUniform1i(shader::kCoverageOutput, view->coverage && i == 0 ? 1 : 0);
        if (i == 0)
            return;
        if (i == 1) {
            glDepthFunc(GL_EQUAL);
            glDepthMask(GL_FALSE);
            glEnablei(GL_BLEND, 0);
            if (framePoints)
                glColorMaski(1, GL_FALSE, GL_FALSE, GL_FALSE, GL_FALSE);
        }
        const LayerBlend blend = passes[i].blend;
        glBlendEquationSeparatei(
            0, blend == LayerBlend::Subtract ? GL_FUNC_REVERSE_SUBTRACT : GL_FUNC_ADD, GL_FUNC_ADD);
        switch (blend) {
        case LayerBlend::Modulate:
            glBlendFuncSeparatei(0, GL_DST_COLOR, GL_ZERO, GL_ZERO, GL_ONE);
            break;
        case LayerBlend::Alpha:
            glBlendFuncSeparatei(0, GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ZERO, GL_ONE);
            break;
        default: glBlendFuncSeparatei(0, GL_ONE, GL_ONE, GL_ZERO, GL_ONE); break;
        }
    }

    // The state every draw starts from again, after a material of several passes.
    void endPasses(const std::vector<MaterialPass>& passes) {
        if (passes.size() < 2)
            return;
        glDepthFunc(GL_LESS);
        glDepthMask(GL_TRUE);
        glDisablei(GL_BLEND, 0);
        glBlendEquationi(0, GL_FUNC_ADD);
        if (framePoints)
            glColorMaski(1, GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
    }

    // Clears all of a target: the scene's background, no points, the far depth (the scissor
    // test off: clears keep to it).
    void clearTarget(GLuint framebuffer, const RenderSettings& settings) {
        glDisable(GL_SCISSOR_TEST);
        const glm::vec4 background(scene.settings.background, 1.0f);
        glClearNamedFramebufferfv(framebuffer, GL_COLOR, 0, glm::value_ptr(background));
        if (settings.writePoints) {
            const glm::vec4 nothing(0.0f); // no point, not through a portal
            glClearNamedFramebufferfv(framebuffer, GL_COLOR, 1, glm::value_ptr(nothing));
        }
        const float farDepth = 1.0f;
        glClearNamedFramebufferfv(framebuffer, GL_DEPTH, 0, &farDepth);
    }

    // One view into `framebuffer`: cleared (or, in an atlas cleared before, its rectangle from
    // `atlasOrigin` alone), its portals with the images in `images`, its geometry, then glass
    // that fades (`opacity` below 1, by portal draw) over it; timed when profiling.
    void drawOneView(const ViewTree& tree, int index, GLuint framebuffer,
                     std::optional<glm::ivec2> atlasOrigin, const RenderSettings& settings,
                     const ChildImages& images, const std::vector<float>& opacity,
                     FrameStats& stats) {
        const View& view = tree.views[index];
        if (settings.profile)
            profiler.beginView({index, view.parent,
                                index == 0 ? std::string("root") : viewName(tree, index),
                                view.width, view.height});
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        if (atlasOrigin) {
            glEnable(GL_SCISSOR_TEST);
            glScissor(atlasOrigin->x, atlasOrigin->y, view.width, view.height);
        } else {
            clearTarget(framebuffer, settings);
        }
        // A coverage view's image starts with nothing (its alpha 0), not the background: where
        // it stays so, the fallback above shows through (View::coverage).
        if (view.coverage) {
            const glm::vec4 nothing(0.0f);
            glClearNamedFramebufferfv(framebuffer, GL_COLOR, 0, glm::value_ptr(nothing));
        }
        setView(view, atlasOrigin.value_or(glm::ivec2(0)));
        profiler.mark(FrameProfiler::kCleared);
        // Portals first: a portal's pixels show only its images, so whatever lies behind it
        // is then rejected by the depth test instead of being shaded and covered.
        drawPortals(tree, index, settings, images, opacity, false, stats);
        profiler.mark(FrameProfiler::kPortalsDrawn);
        drawGeometry(tree, index, stats);
        if (std::any_of(opacity.begin(), opacity.end(), [](float o) { return o < 1.0f; }))
            drawFadingGlass(tree, index, settings, images, opacity, stats);
        profiler.mark(FrameProfiler::kEnd);
    }

    // "view-3-refraction-glass_cube#2-d1": usable as a file name.
    std::string viewName(const ViewTree& tree, int index) const {
        const View& view = tree.views[index];
        return "view-" + std::to_string(index) + "-" + toString(view.kind) + "-" +
               fileNamePart(scene.portals[view.portal].name) + "-d" + std::to_string(view.depth);
    }

    // The image cache's description of view `index` of this frame.
    CacheView cacheView(const ViewTree& tree, int index) const {
        const View& v = tree.views[static_cast<size_t>(index)];
        const Plane& plane = scene.portals[v.portal].plane;
        return {viewKeys[static_cast<size_t>(index)],
                v.portal,
                v.kind == ViewKind::Reflection,
                v.eye,
                v.projection * v.view,
                glm::vec4(plane.normal, plane.d),
                v.projection[1][1] * 0.5f * static_cast<float>(v.height) * std::sqrt(v.pixelScale),
                v.width,
                v.height,
                v.volume >= 0};
    }

    // A child image drawn this frame: its target, its view, and the layer that shows it (for
    // the fade's record once the image is kept).
    struct DrawnChild {
        PortalTarget* target;
        int view;
        std::string layer;
    };

    // A view of a frame that keeps its images, to be drawn: its target (none for the root) with
    // the images and opacities its portals show, and its children drawn this frame.
    struct KeptView {
        int index = 0;
        PortalTarget* own = nullptr;
        bool mipmapped = false;
        ChildImages images;
        std::vector<float> opacity;
        std::vector<DrawnChild> drawn;
    };

    // The image that stands for child `child` of a view: a kept one within the cache's bound,
    // else the child drawn this frame (planned with its subtree), recorded in `drawn`.
    Result<ChildImage> childImage(const ViewTree& tree, int child, const RenderSettings& settings,
                                  std::vector<KeptView>& views, std::vector<DrawnChild>& drawn) {
        const View& view = tree.views[static_cast<size_t>(child)];
        const bool warped = view.warp.count > 0;
        if (reuseImages)
            if (const auto* kept = imageCache.find(cacheView(tree, child),
                                                   settings.cacheMaxErrorPixels, frameNumber))
                return ChildImage{kept->image.get(), kept->view.viewProjection, warped,
                                  view.coverage,     kept->view.insideVolume,   kept->id};
        Result<PortalTarget*> image = planSubtree(tree, child, settings, views);
        if (!image)
            return image.error();
        drawn.push_back({*image, child, {}});
        return ChildImage{*image, view.projection * view.view, warped, view.coverage,
                          view.volume >= 0};
    }

    // Plans the views under `index` that are drawn this frame, children before their parent,
    // into `views`: what each portal shows (a kept image, the latest one for a cut path, or a
    // child drawn now), with its fade, and a target for each; returns the view's own target
    // (none for the root, which draws into the frame target).
    Result<PortalTarget*> planSubtree(const ViewTree& tree, int index,
                                      const RenderSettings& settings,
                                      std::vector<KeptView>& views) {
        const View& view = tree.views[static_cast<size_t>(index)];
        KeptView planned;
        planned.index = index;
        planned.opacity.assign(view.portals.size(), 1.0f);
        ChildImages& images = planned.images;
        std::vector<DrawnChild>& drawn = planned.drawn;
        const bool fadeGlass = fadesGlassOutOfRange(settings);
        for (size_t d = 0; d < view.portals.size(); ++d) {
            const PortalDraw& draw = view.portals[d];
            const bool glass = scene.portals[draw.portal].kind == PortalKind::Glass;
            const bool hiddenGlass = glass && draw.stop == StopReason::OutOfRange;
            if (fadeGlass && glass)
                planned.opacity[d] = glassOpacity(viewKeys[static_cast<size_t>(index)] + "|" +
                                                      std::to_string(draw.portal),
                                                  hiddenGlass, settings);
            for (int layer = 0; layer < 3; ++layer) {
                const int child = layerChild(draw, layer);
                if (child >= 0) {
                    Result<ChildImage> image = childImage(tree, child, settings, views, drawn);
                    if (!image)
                        return image.error();
                    images[{d, layer}] = *image;
                } else if (layer == 2) {
                    continue;
                } else if (showsLatestImage(draw.stop, settings) ||
                           (hiddenGlass && planned.opacity[d] > 0.0f)) {
                    if (const auto* latest =
                            imageCache.latest(childViewKey(viewKeys[static_cast<size_t>(index)],
                                                           draw.portal, layer == 0),
                                              draw.portal, layer == 0, frameNumber))
                        images[{d, layer}] = ChildImage{latest->image.get(),
                                                        latest->view.viewProjection,
                                                        false,
                                                        false,
                                                        latest->view.insideVolume,
                                                        latest->id};
                }
                if (layer < 2) {
                    const std::string key = viewKeys[static_cast<size_t>(index)] + "|" +
                                            std::to_string(draw.portal) + (layer ? "t" : "r");
                    fade(key, images, {d, layer}, settings);
                    const auto image = images.find({d, layer});
                    if (image != images.end() && image->second.kept == 0)
                        drawn.back().layer = key;
                }
            }
        }
        // A portal image that its parent's material blurs gets a mip chain.
        planned.mipmapped = index != 0 && hasMipChain(tree, index);
        if (index != 0) {
            Result<PortalTarget*> acquired =
                pool.acquire(view.width, view.height, settings.writePoints, planned.mipmapped);
            if (!acquired)
                return acquired.error();
            planned.own = *acquired;
        }
        PortalTarget* own = planned.own;
        views.push_back(std::move(planned));
        return own;
    }

    // A frame that keeps its images (for the cache, or to show where paths are cut), planned
    // top-down by planSubtree and then drawn as drawByLevels draws: level by level, the
    // deepest first, each level's small images side by side in an atlas, each then copied to
    // the target it is kept in. On llvmpipe every change of framebuffer waits for the
    // rasterizer's threads: drawn a view a target, depth first, the walk-through with the
    // image cache switched context five times as often as without, and its frames took 1.15
    // to 1.3 times as long as they do now (BENCHMARKS.md, "A/B: frames that keep their
    // images"). Then each view's children drawn fresh are kept, in the order they were
    // planned.
    Status drawKeepingImages(const ViewTree& tree, const RenderSettings& settings,
                             FrameStats& stats) {
        std::vector<KeptView> views;
        if (Result<PortalTarget*> planned = planSubtree(tree, 0, settings, views); !planned)
            return planned.error();
        std::vector<const KeptView*> byIndex(tree.views.size(), nullptr);
        for (const KeptView& v : views)
            byIndex[static_cast<size_t>(v.index)] = &v;
        const std::vector<std::vector<int>> byDepth = viewsByDepth(tree);
        for (size_t depth = byDepth.size(); depth-- > 1;) {
            std::vector<int> drawn; // the level's views not stood for by kept images
            for (const int i : byDepth[depth])
                if (byIndex[static_cast<size_t>(i)])
                    drawn.push_back(i);
            const LevelLayout level = layOutLevel(tree, drawn);
            // The images of their own first: the copies out of the atlas wait for it to be
            // rasterized, and meanwhile the rasterizer has these to draw (drawn after the atlas,
            // the walk-through's 95th percentile rose by a fifth in 7 interleaved pairs).
            for (const int i : level.alone) {
                const KeptView& v = *byIndex[static_cast<size_t>(i)];
                drawOneView(tree, i, v.own->framebuffer.id(), std::nullopt, settings, v.images,
                            v.opacity, stats);
                if (v.mipmapped)
                    glGenerateTextureMipmap(v.own->colour.id());
            }
            if (level.inAtlas.empty())
                continue;
            Result<PortalTarget*> atlas =
                pool.acquire(level.atlas.width, level.atlas.height, settings.writePoints, false);
            if (!atlas)
                return atlas.error();
            clearTarget((*atlas)->framebuffer.id(), settings);
            for (size_t k = 0; k < level.inAtlas.size(); ++k) {
                const KeptView& v = *byIndex[static_cast<size_t>(level.inAtlas[k])];
                drawOneView(tree, v.index, (*atlas)->framebuffer.id(), level.atlas.origins[k],
                            settings, v.images, v.opacity, stats);
            }
            for (size_t k = 0; k < level.inAtlas.size(); ++k) {
                const View& view = tree.views[static_cast<size_t>(level.inAtlas[k])];
                const glm::ivec2 origin = level.atlas.origins[k];
                const PortalTarget& own = *byIndex[static_cast<size_t>(level.inAtlas[k])]->own;
                glCopyImageSubData((*atlas)->colour.id(), GL_TEXTURE_2D, 0, origin.x, origin.y, 0,
                                   own.colour.id(), GL_TEXTURE_2D, 0, 0, 0, 0, view.width,
                                   view.height, 1);
                if (settings.writePoints)
                    glCopyImageSubData((*atlas)->points.id(), GL_TEXTURE_2D, 0, origin.x, origin.y,
                                       0, own.points.id(), GL_TEXTURE_2D, 0, 0, 0, 0, view.width,
                                       view.height, 1);
            }
            pool.release(*atlas);
        }
        drawOneView(tree, 0, target.framebuffer.id(), std::nullopt, settings, byIndex[0]->images,
                    byIndex[0]->opacity, stats);
        const auto budget = static_cast<std::size_t>(settings.cacheMemoryMiB * 1024.0 * 1024.0);
        for (const KeptView& v : views) {
            for (const DrawnChild& child : v.drawn) {
                for (std::unique_ptr<PortalTarget>& evicted :
                     imageCache.insert(cacheView(tree, child.view), child.target->bytes(),
                                       frameNumber, pool.take(child.target), budget))
                    pool.adopt(std::move(evicted));
                if (!child.layer.empty())
                    shown[child.layer].image = imageCache.lastId();
            }
            if (v.own && settings.keepViewImages) {
                const View& view = tree.views[static_cast<size_t>(v.index)];
                viewImages.push_back({viewName(tree, v.index),
                                      readTexture(v.own->colour, {0, 0}, view.width, view.height)});
            }
        }
        return {};
    }

    // Whether view `index` (not the root) gets a mip chain: its parent's material blurs it.
    bool hasMipChain(const ViewTree& tree, int index) const {
        const View& view = tree.views[static_cast<size_t>(index)];
        return programs.blurs(scene.portals[view.portal].material,
                              view.kind != ViewKind::Reflection);
    }

    // Where a view of the frame was drawn by drawByLevels: its target and its image's
    // lower-left texel there.
    struct Placed {
        PortalTarget* target = nullptr;
        glm::ivec2 origin{0};
    };

    // A view drawn this frame that stands for a child of view `index` that a budget cut, at a
    // face inside a glass volume (where the path would otherwise see black): a view through the
    // same face, of the same kind, at the same depth, whose parent is in the same volume, and
    // unwarped (its image is sampled where each point is); of those, the one whose parent's eye
    // is nearest this view's. Its image shows what lies beyond that face from a nearby eye.
    // -1 if there is none, and for every other child without a view.
    int standIn(const ViewTree& tree, int index, size_t draw, int layer,
                const std::vector<Placed>& placed, const RenderSettings& settings) const {
        const View& view = tree.views[static_cast<size_t>(index)];
        const PortalDraw& cut = view.portals[draw];
        if (settings.cutFallback != RenderSettings::CutFallback::Nearest || view.volume < 0 ||
            !cutByBudget(cut.stop))
            return -1;
        const ViewKind kind = layer == 0 ? ViewKind::Reflection : ViewKind::Refraction;
        int best = -1;
        float bestDistance = std::numeric_limits<float>::infinity();
        for (size_t i = 1; i < tree.views.size(); ++i) {
            const View& v = tree.views[i];
            if (v.portal != cut.portal || v.kind != kind || v.depth != view.depth + 1 ||
                v.warp.count > 0 || !placed[i].target ||
                tree.views[static_cast<size_t>(v.parent)].volume != view.volume)
                continue;
            const float distance =
                glm::distance(tree.views[static_cast<size_t>(v.parent)].eye, view.eye);
            if (distance < bestDistance) {
                best = static_cast<int>(i);
                bestDistance = distance;
            }
        }
        return best;
    }

    // The images of view `index`'s children, drawn by drawByLevels: a child cut by a limit has
    // none (its path sees black), but under CutFallback::Nearest a budget's cut child at a face
    // inside a glass volume takes its standIn's.
    ChildImages placedChildren(const ViewTree& tree, int index, const std::vector<Placed>& placed,
                               const RenderSettings& settings) const {
        ChildImages images;
        const View& view = tree.views[static_cast<size_t>(index)];
        for (size_t d = 0; d < view.portals.size(); ++d)
            for (int layer = 0; layer < 3; ++layer) {
                int child = layerChild(view.portals[d], layer);
                if (child < 0 && layer < 2)
                    child = standIn(tree, index, d, layer, placed, settings);
                if (child < 0)
                    continue;
                const View& c = tree.views[static_cast<size_t>(child)];
                const Placed& p = placed[static_cast<size_t>(child)];
                const glm::vec2 size(p.target->width, p.target->height);
                ChildImage image{p.target, c.projection * c.view, c.warp.count > 0, c.coverage,
                                 c.volume >= 0};
                image.rect =
                    glm::vec4(glm::vec2(p.origin) / size, glm::vec2(c.width, c.height) / size);
                images[{d, layer}] = image;
            }
        return images;
    }

    // The frame's portal views by depth ([depth]: in index order; the root, alone at depth 0,
    // left out).
    static std::vector<std::vector<int>> viewsByDepth(const ViewTree& tree) {
        std::vector<std::vector<int>> byDepth;
        for (size_t i = 1; i < tree.views.size(); ++i) {
            const auto depth = static_cast<size_t>(tree.views[i].depth);
            byDepth.resize(std::max(byDepth.size(), depth + 1));
            byDepth[depth].push_back(static_cast<int>(i));
        }
        return byDepth;
    }

    // How a level's views are drawn: images under kAtlasMaxImageTexels without a mip chain
    // side by side in one atlas (plan/atlas.h; `atlas` places them in the order of inAtlas),
    // the others, and all of them when no texture holds the atlas, with targets of their own.
    struct LevelLayout {
        std::vector<int> inAtlas, alone;
        AtlasLayout atlas;
    };

    LevelLayout layOutLevel(const ViewTree& tree, const std::vector<int>& views) const {
        LevelLayout level;
        std::vector<glm::ivec2> sizes;
        for (const int i : views) {
            const View& v = tree.views[static_cast<size_t>(i)];
            if (hasMipChain(tree, i) || v.width * v.height >= kAtlasMaxImageTexels) {
                level.alone.push_back(i);
            } else {
                level.inAtlas.push_back(i);
                sizes.emplace_back(v.width, v.height);
            }
        }
        level.atlas = packAtlas(sizes, std::min(maxTextureSize, maxSize));
        if (level.atlas.width == 0) {
            level.alone.insert(level.alone.end(), level.inAtlas.begin(), level.inAtlas.end());
            level.inAtlas.clear();
        }
        return level;
    }

    // Draws the frame's views level by level, the deepest first, for frames that keep no
    // images (drawKeepingImages draws the others so): a level's small images side by side in
    // one atlas (layOutLevel), so that they are one framebuffer's work. A level's targets go
    // back to the pool once the level above has sampled them.
    Status drawByLevels(const ViewTree& tree, const RenderSettings& settings, FrameStats& stats) {
        const std::vector<std::vector<int>> byDepth = viewsByDepth(tree);
        std::vector<Placed> placed(tree.views.size());
        // The targets of the level drawn last, and of the level being drawn.
        std::vector<PortalTarget*> below, level;
        const auto giveBack = [&](std::vector<PortalTarget*>& targets) {
            for (PortalTarget* t : targets)
                pool.release(t);
            targets.clear();
        };
        const auto fail = [&](Error error) -> Status {
            giveBack(below);
            giveBack(level);
            return error;
        };
        for (size_t depth = byDepth.size(); depth-- > 1;) {
            const LevelLayout levelLayout = layOutLevel(tree, byDepth[depth]);
            const std::vector<int>&inAtlas = levelLayout.inAtlas, &alone = levelLayout.alone;
            const AtlasLayout& layout = levelLayout.atlas;
            if (!inAtlas.empty()) {
                Result<PortalTarget*> atlas =
                    pool.acquire(layout.width, layout.height, settings.writePoints, false);
                if (!atlas)
                    return fail(atlas.error());
                level.push_back(*atlas);
                clearTarget((*atlas)->framebuffer.id(), settings);
                for (size_t k = 0; k < inAtlas.size(); ++k) {
                    const int i = inAtlas[k];
                    placed[static_cast<size_t>(i)] = {*atlas, layout.origins[k]};
                    drawPlaced(tree, i, placed, (*atlas)->framebuffer.id(), layout.origins[k],
                               settings, stats);
                }
            }
            for (const int i : alone) {
                const View& v = tree.views[static_cast<size_t>(i)];
                const bool chain = hasMipChain(tree, i);
                Result<PortalTarget*> own =
                    pool.acquire(v.width, v.height, settings.writePoints, chain);
                if (!own)
                    return fail(own.error());
                level.push_back(*own);
                placed[static_cast<size_t>(i)] = {*own, {0, 0}};
                drawPlaced(tree, i, placed, (*own)->framebuffer.id(), std::nullopt, settings,
                           stats);
                if (chain)
                    glGenerateTextureMipmap((*own)->colour.id());
            }
            if (settings.keepViewImages)
                for (const int i : byDepth[depth]) {
                    const View& v = tree.views[static_cast<size_t>(i)];
                    const Placed& p = placed[static_cast<size_t>(i)];
                    viewImages.push_back({viewName(tree, i), readTexture(p.target->colour, p.origin,
                                                                         v.width, v.height)});
                }
            giveBack(below);
            std::swap(below, level);
        }
        drawPlaced(tree, 0, placed, target.framebuffer.id(), std::nullopt, settings, stats);
        giveBack(below);
        return {};
    }

    // View `index` of drawByLevels, its children drawn: into `framebuffer`, at `atlasOrigin`
    // in an atlas.
    void drawPlaced(const ViewTree& tree, int index, const std::vector<Placed>& placed,
                    GLuint framebuffer, std::optional<glm::ivec2> atlasOrigin,
                    const RenderSettings& settings, FrameStats& stats) {
        const std::vector<float> opaque(tree.views[static_cast<size_t>(index)].portals.size(),
                                        1.0f);
        drawOneView(tree, index, framebuffer, atlasOrigin, settings,
                    placedChildren(tree, index, placed, settings), opaque, stats);
    }

    // The image cache: kept images and what decides their use this frame. Images are kept
    // when the cache reuses them or cut paths show them; a change of the settings that shape
    // images (all but the camera) empties it.
    ImageCache<std::unique_ptr<PortalTarget>> imageCache;
    std::uint64_t frameNumber = 0;
    bool reuseImages = false, keepImages = false;
    std::string cacheSignature;
    std::vector<std::string> viewKeys; // [view]: its path of portals from the root

    // What each portal layer showed last: the kept image (0 for a fresh one) and the fade in
    // progress, by the layer's place in the tree (its view's path, portal and layer).
    struct Shown {
        std::uint64_t image = 0;      // the kept image shown, or the one a fresh image became
        bool fresh = false;           // drawn in that frame
        std::uint64_t fadingFrom = 0; // a kept image, 0 for no fade
        double fadeStart = 0.0;       // seconds
        std::uint64_t frame = 0;
    };
    std::map<std::string, Shown> shown;
    double frameSeconds = 0.0;
    std::chrono::steady_clock::time_point created = std::chrono::steady_clock::now();

    // A layer that showed a kept image last frame and shows another image now (a fresh one,
    // or another kept one) starts a fade from the kept one; frames drawn fresh one after the
    // other are one moving image and fade nothing. While the fade lasts the layer's image
    // carries the one faded from, with its weight. (A fresh image's id is set once it is kept.)
    void fade(const std::string& layer, ChildImages& images, std::pair<size_t, int> slot,
              const RenderSettings& settings) {
        const auto image = images.find(slot);
        Shown& s = shown[layer];
        const bool fresh = image != images.end() && image->second.kept == 0;
        const std::uint64_t now = image != images.end() ? image->second.kept : 0;
        if (s.frame + 1 == frameNumber && !s.fresh && s.image != 0 && (fresh || now != s.image)) {
            s.fadingFrom = s.image;
            s.fadeStart = frameSeconds;
        }
        s.image = now;
        s.fresh = fresh;
        s.frame = frameNumber;
        if (image == images.end() || s.fadingFrom == 0 || s.fadingFrom == now ||
            settings.fadeSeconds <= 0.0f)
            return;
        const double weight = 1.0 - (frameSeconds - s.fadeStart) / settings.fadeSeconds;
        const auto* from = imageCache.byId(s.fadingFrom);
        if (weight <= 0.0 || !from) {
            s.fadingFrom = 0;
            return;
        }
        image->second.previous = from->image.get();
        image->second.previousViewProjection = from->view.viewProjection;
        image->second.previousWeight = static_cast<float>(std::min(weight, 1.0));
    }

    // Whether a frame with these settings keeps its portal images: for the cache to reuse, or
    // to show where a path is cut or a portal is out of range (its latest image, or as glass
    // fading out to transparency). Projective mapping only.
    bool keepsImages(const RenderSettings& s) const {
        return s.mapping.kind == Mapping::Kind::Projective &&
               (s.cache || s.cutFallback == RenderSettings::CutFallback::LatestImage ||
                (ranged(s) && s.rangeFallback == RenderSettings::RangeFallback::LatestImage) ||
                fadesGlassOutOfRange(s));
    }

    // Whether any portal has a maximum range: the settings' own, or a portal's.
    bool ranged(const RenderSettings& s) const {
        return std::isfinite(s.portalRange) || portalRanges;
    }

    // Whether glass that leaves or enters its range under the transparent fallback
    // cross-fades between its images and plain transparency.
    bool fadesGlassOutOfRange(const RenderSettings& s) const {
        return ranged(s) && s.rangeFallback == RenderSettings::RangeFallback::Transparent &&
               s.fadeSeconds > 0.0f;
    }

    // Glass under the transparent fallback by its place in the tree (its view's path and the
    // portal): whether it was hidden (out of range) and how opaque it was when last drawn.
    struct GlassShown {
        bool hidden = false;
        float opacity = 1.0f;
        double since = 0.0; // seconds: when the fade to the state now began, or would have
        std::uint64_t frame = 0;
    };
    std::map<std::string, GlassShown> glassShown;

    // The opacity of glass this frame: 1 drawn, 0 hidden (what lies behind shows through
    // unbent), between while one gives way to the other over fadeSeconds. Glass first seen
    // this frame does not fade; a fade turned back halfway goes back from where it was.
    float glassOpacity(const std::string& key, bool hidden, const RenderSettings& s) {
        const auto [entry, added] = glassShown.try_emplace(key);
        GlassShown& g = entry->second;
        const bool seen = !added && g.frame + 1 == frameNumber;
        // How far the fade towards the state now had gone when it began, 0 to 1; none (-1)
        // for no new fade. Glass first seen is there already.
        const double done = !seen                ? 1.0
                            : g.hidden == hidden ? -1.0
                            : hidden             ? 1.0 - g.opacity
                                                 : g.opacity;
        if (done >= 0.0)
            g.since = frameSeconds - done * s.fadeSeconds;
        const double shown = std::clamp((frameSeconds - g.since) / s.fadeSeconds, 0.0, 1.0);
        g.opacity = static_cast<float>(hidden ? 1.0 - shown : shown);
        g.hidden = hidden;
        g.frame = frameNumber;
        return g.opacity;
    }

    void prepareCache(const ViewTree& tree, const RenderSettings& s) {
        ++frameNumber;
        frameSeconds =
            std::isfinite(s.time)
                ? s.time
                : std::chrono::duration<double>(std::chrono::steady_clock::now() - created).count();
        // Layers not seen for a while are forgotten.
        std::erase_if(shown,
                      [&](const auto& entry) { return entry.second.frame + 8 < frameNumber; });
        std::erase_if(glassShown,
                      [&](const auto& entry) { return entry.second.frame + 8 < frameNumber; });
        const bool projective = s.mapping.kind == Mapping::Kind::Projective;
        reuseImages = s.cache && projective;
        keepImages = keepsImages(s);
        char signature[256];
        std::snprintf(signature, sizeof signature, "%d %d %d %d %d %d %d %g %g %d %g %d", s.width,
                      s.height, static_cast<int>(s.refraction), s.portalResolution.value_or(0),
                      s.maxDepth, s.fresnel ? static_cast<int>(*s.fresnel) : -1,
                      s.writePoints ? 1 : 0, static_cast<double>(s.portalTexelsPerPixel),
                      static_cast<double>(s.vertexMinWorth), s.warpReflections ? 1 : 0,
                      static_cast<double>(s.exactReflectionMinWorth), s.msaaSamples);
        if (!keepImages || cacheSignature != signature)
            imageCache.clear();
        cacheSignature = signature;
        viewKeys.assign(tree.views.size(), std::string());
        for (size_t i = 1; i < tree.views.size(); ++i) {
            const View& v = tree.views[i];
            viewKeys[i] = childViewKey(viewKeys[static_cast<size_t>(v.parent)], v);
        }
    }

    // Checks the settings against this GL, sizes the frame target, plans the frame and sets
    // the state every view draws with.
    Result<ViewTree> beginFrame(const Camera& camera, const RenderSettings& settings,
                                FrameStats& stats) {
        profiler.beginFrame(settings.profile);
        if (Status valid = validate(settings); !valid)
            return valid.error();
        if (settings.width > maxSize || settings.height > maxSize)
            return Error{"size " + std::to_string(settings.width) + "x" +
                         std::to_string(settings.height) + ": width and height must be 1 to " +
                         std::to_string(maxSize) + " on this GL"};
        if (settings.msaaSamples > maxSamples)
            return Error{"MSAA " + std::to_string(settings.msaaSamples) +
                         ": this GL supports 0 to " + std::to_string(maxSamples) + " samples"};
        const int portalLimit = std::min(maxTextureSize, maxSize);
        if (settings.portalResolution && *settings.portalResolution > portalLimit)
            return Error{"portal resolution " + std::to_string(*settings.portalResolution) +
                         ": this GL allows 1 to " + std::to_string(portalLimit)};
        for (const Instance& instance : scene.instances)
            if (instance.portalSettings.resolution &&
                *instance.portalSettings.resolution > portalLimit)
                return Error{scene.source + ": " + instance.name + ": portal resolution " +
                             std::to_string(*instance.portalSettings.resolution) +
                             ": this GL allows 1 to " + std::to_string(portalLimit)};
        if (Status resized = target.resize(settings.width, settings.height, settings.msaaSamples,
                                           settings.writePoints);
            !resized)
            return resized.error();

        const auto planStart = std::chrono::steady_clock::now();
        ViewTree tree = planViews(scene, camera, settings, portalLimit);
        stats.planMilliseconds =
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - planStart)
                .count();
        stats.views = tree.views.size();
        stats.portalPixels = tree.budget.portalPixels;
        planMilliseconds = stats.planMilliseconds;

        viewImages.clear();
        if (settings.msaaSamples > 0)
            glEnable(GL_MULTISAMPLE);
        else
            glDisable(GL_MULTISAMPLE);
        // The state every view draws with, whatever a host left set.
        for (const GLenum capability : {GL_BLEND, GL_SCISSOR_TEST, GL_STENCIL_TEST})
            glDisable(capability);
        glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
        glDepthMask(GL_TRUE);
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glEnable(GL_CLIP_DISTANCE0);
        framePoints = settings.writePoints;
        frameGrid = settings.mapping.kind == Mapping::Kind::Grid;
        frameFades = settings.fadeSeconds > 0.0f && keepsImages(settings);
        if (settings.textureUnits > maxTextureUnits - shader::kLayerTexturesUnit)
            return Error{"texture units " + std::to_string(settings.textureUnits) +
                         ": this GL allows 1 to " +
                         std::to_string(maxTextureUnits - shader::kLayerTexturesUnit) +
                         " a pass (GL_MAX_TEXTURE_IMAGE_UNITS " + std::to_string(maxTextureUnits) +
                         ", less the " + std::to_string(shader::kLayerTexturesUnit) +
                         " vitrum keeps)"};
        if (Status prepared = preparePrograms(tree, settings); !prepared)
            return prepared.error();
        stats.programsCompiled = programs.lastCompiled();
        stats.compileMilliseconds = programs.lastCompileMilliseconds();
        currentProgram = 0; // the host may have used programs of its own since
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, shader::kLightsBinding, gpu.lights.id());
        glBindBufferBase(GL_UNIFORM_BUFFER, shader::kLightsBinding, gpu.lights.id());
        if (settings.mapping.kind == Mapping::Kind::Grid)
            uploadGrids(tree, settings.mapping.gridSize);
        return tree;
    }

    FrameProfiler profiler;
    // Renderer::drawFrameInto's program and the empty vertex array it draws with; made when
    // first used.
    gl::Program presentProgram{gl::NoCreate};
    gl::VertexArray presentVertices{gl::NoCreate};
    double planMilliseconds = 0.0;
    double submitEnd = 0.0; // when the last renderFrame returned, ms since its start
};

Renderer::Renderer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Renderer::~Renderer() = default;

Result<std::unique_ptr<Renderer>> Renderer::create(const Scene& scene) {
    Result<GpuScene> gpu = uploadScene(scene);
    if (!gpu)
        return gpu.error();
    auto impl = std::make_unique<Impl>(scene, std::move(gpu).value());
    glGetIntegerv(GL_MAX_SAMPLES, &impl->maxSamples);
    GLint renderbuffer = 0, viewport[2] = {0, 0};
    glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &renderbuffer);
    glGetIntegerv(GL_MAX_VIEWPORT_DIMS, viewport);
    glGetIntegerv(GL_MAX_TEXTURE_SIZE, &impl->maxTextureSize);
    glGetIntegerv(GL_MAX_TEXTURE_IMAGE_UNITS, &impl->maxTextureUnits);
    const GLuint blur = impl->blurSampler.id();
    glSamplerParameteri(blur, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
    glSamplerParameteri(blur, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    glSamplerParameteri(blur, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
    glSamplerParameteri(blur, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
    for (const Instance& instance : scene.instances) {
        Impl::InstanceFrame frame;
        frame.normalMatrix = glm::transpose(glm::inverse(glm::mat3(instance.world)));
        frame.mirrors = glm::determinant(glm::mat3(instance.world)) < 0.0f;
        impl->instanceFrames.push_back(frame);
    }
    impl->bounds = instanceBounds(scene);
    bindVertexFormat(impl->clippedArray.id(), impl->clippedVertices);
    impl->maxSize = std::min({renderbuffer, viewport[0], viewport[1]});
    impl->volumeTolerance = std::max(1e-5f * scene.bounds().extent(), 1e-5f);
    return std::unique_ptr<Renderer>(new Renderer(std::move(impl)));
}

Result<FrameStats> Renderer::renderFrame(const Camera& camera, const RenderSettings& settings) {
    Impl& r = *impl_;
    FrameStats stats;
    Result<ViewTree> tree = r.beginFrame(camera, settings, stats);
    if (!tree)
        return tree.error();
    r.prepareCache(*tree, settings);
    const CacheStatistics before = r.imageCache.statistics();
    if (r.keepImages) {
        if (Status drawn = r.drawKeepingImages(*tree, settings, stats); !drawn)
            return drawn.error();
    } else if (Status drawn = r.drawByLevels(*tree, settings, stats); !drawn) {
        return drawn.error();
    }
    const CacheStatistics& after = r.imageCache.statistics();
    stats.cacheHits = after.hits - before.hits;
    stats.cacheMisses = after.misses - before.misses;
    stats.cacheEvictions = after.evictions - before.evictions;
    stats.cacheFallbacks = after.fallbacks - before.fallbacks;
    stats.cacheImages = r.imageCache.size();
    stats.cacheMiB = static_cast<double>(after.bytes) / (1024.0 * 1024.0);

    if (settings.msaaSamples > 0)
        glBlitNamedFramebuffer(r.target.framebuffer.id(), r.target.resolved.id(), 0, 0,
                               settings.width, settings.height, 0, 0, settings.width,
                               settings.height, GL_COLOR_BUFFER_BIT, GL_NEAREST);
    r.pool.endFrame();
    stats.glObjects = glObjectCounts();
    r.submitEnd = r.profiler.millisecondsSinceFrameStart();
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{"rendering failed (" + error + ")"};
    return stats;
}

Status Renderer::drawViewAlone(const Camera& camera, const RenderSettings& settings, int index) {
    Impl& r = *impl_;
    FrameStats stats;
    Result<ViewTree> tree = r.beginFrame(camera, settings, stats);
    if (!tree)
        return tree.error();
    if (index < 0 || static_cast<size_t>(index) >= tree->views.size())
        return Error{"view " + std::to_string(index) + ": the frame has views 0 to " +
                     std::to_string(tree->views.size() - 1)};
    const std::vector<float> opaque(tree->views[static_cast<size_t>(index)].portals.size(), 1.0f);
    if (index == 0) {
        r.drawOneView(*tree, 0, r.target.framebuffer.id(), std::nullopt, settings, {}, opaque,
                      stats);
    } else {
        const View& view = tree->views[index];
        Result<PortalTarget*> own =
            r.pool.acquire(view.width, view.height, settings.writePoints, false);
        if (!own)
            return own.error();
        r.drawOneView(*tree, index, (*own)->framebuffer.id(), std::nullopt, settings, {}, opaque,
                      stats);
        r.pool.release(*own);
    }
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{"rendering failed (" + error + ")"};
    return {};
}

FrameProfile Renderer::lastProfile() {
    return impl_->profiler.read(impl_->planMilliseconds, impl_->submitEnd);
}

Result<FramePoints> Renderer::readPoints() {
    const FrameTarget& target = impl_->target;
    if (!target.withPoints)
        return Error{"the last frame was rendered without world points (writePoints)"};
    const size_t pixels = static_cast<size_t>(target.width) * target.height;
    LinearImage drawn{target.width, target.height, std::vector<float>(pixels * 4)};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.framebuffer.id());
    glReadBuffer(GL_COLOR_ATTACHMENT1);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_FLOAT, drawn.rgba.data());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    flipRows(drawn);
    FramePoints out{{target.width, target.height, std::vector<float>(pixels * 3)},
                    {target.width, target.height, std::vector<std::uint8_t>(pixels * 4, 255)}};
    for (size_t i = 0; i < pixels; ++i) {
        const int flags = static_cast<int>(drawn.rgba[i * 4 + 3] + 0.5f);
        for (int c = 0; c < 3; ++c)
            out.points.xyz[i * 3 + c] = flags & shader::kHasPointFlag
                                            ? drawn.rgba[i * 4 + c]
                                            : std::numeric_limits<float>::quiet_NaN();
        const std::uint8_t mask = flags & shader::kThroughPortalFlag ? 255 : 0;
        std::fill_n(&out.mask.rgba[i * 4], 3, mask);
    }
    return out;
}

const std::vector<ViewImage>& Renderer::viewImages() const { return impl_->viewImages; }

void Renderer::finish() { glFinish(); }

LinearImage Renderer::readFrame() {
    const FrameTarget& target = impl_->target;
    LinearImage image{target.width, target.height,
                      std::vector<float>(static_cast<size_t>(target.width) * target.height * 4)};
    glBindFramebuffer(GL_READ_FRAMEBUFFER, target.readFramebuffer());
    glReadBuffer(GL_COLOR_ATTACHMENT0);
    glPixelStorei(GL_PACK_ALIGNMENT, 4);
    glReadPixels(0, 0, target.width, target.height, GL_RGBA, GL_FLOAT, image.rgba.data());
    flipRows(image);
    return image;
}

unsigned Renderer::frameTexture() const { return impl_->target.image.id(); }

Status Renderer::drawFrameInto(unsigned framebuffer, int x, int y, int width, int height) {
    Impl& r = *impl_;
    if (r.target.image.id() == 0)
        return Error{"drawFrameInto: no frame has been rendered yet"};
    if (width < 1 || height < 1)
        return Error{"drawFrameInto: the rectangle " + std::to_string(width) + "x" +
                     std::to_string(height) + " is empty"};
    // (glIsFramebuffer first: asking the status of a name that is none is a GL error.)
    if ((framebuffer != 0 && !glIsFramebuffer(framebuffer)) ||
        glCheckNamedFramebufferStatus(framebuffer, GL_DRAW_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
        return Error{"drawFrameInto: framebuffer " + std::to_string(framebuffer) +
                     " is not a complete framebuffer"};
    if (r.presentProgram.id() == 0) {
        Result<gl::Program> program = buildPresentProgram();
        if (!program)
            return program.error();
        r.presentProgram = std::move(program).value();
        r.presentVertices = gl::VertexArray();
    }
    glBindFramebuffer(GL_DRAW_FRAMEBUFFER, framebuffer);
    glViewport(x, y, width, height);
    for (const GLenum capability : {GL_DEPTH_TEST, GL_BLEND, GL_CULL_FACE, GL_SCISSOR_TEST,
                                    GL_FRAMEBUFFER_SRGB, GL_CLIP_DISTANCE0, GL_CLIP_DISTANCE1})
        glDisable(capability);
    glUseProgram(r.presentProgram.id());
    r.currentProgram = r.presentProgram.id();
    glBindTextureUnit(shader::kFrameImageUnit, r.target.image.id());
    glBindVertexArray(r.presentVertices.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{"drawFrameInto failed (" + error + ")"};
    return {};
}

} // namespace vitrum
