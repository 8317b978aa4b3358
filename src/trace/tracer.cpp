// The reference tracer: Whitted-style rays through Embree's BVH, shaded by SCENES.md with the
// formulas of the rasterizer's fragment shader (src/render/shaders/surface.frag), so that the
// two differ only in how mirror and glass images are formed.
#include "vitrum/tracer.h"

#include "math/camera_math.h"
#include "math/portal_math.h"
#include "scene/media.h"
#include "trace/texture_filter.h"
#include "vitrum/layers.h"
#include "vitrum/limits.h"

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <system_error>
#include <thread>
#include <vector>

namespace vitrum {
namespace {

// Branches whose contribution to the pixel falls below this are cut (seen as black).
constexpr float kCutWeight = 1e-4f;
constexpr float kInfinity = std::numeric_limits<float>::infinity();
constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

// One primitive of one instance, in world space, as Embree geometry number `index`.
struct Geometry {
    const Primitive* primitive = nullptr;
    const Material* material = nullptr;
    glm::mat3 normalMatrix{1.0f};
    std::vector<glm::vec3> frontNormals; // unit, world space, per triangle: the front by winding
    std::vector<int> portals;            // per triangle: index into Scene::portals, or -1
    // Per triangle of a textured material: 0.5 log2(UV area / world area), the paper's Δ
    // without the texture's size (which sampling adds, 0.5 log2(w h)).
    std::vector<float> uvDensityLog2;
};

// A ray cone (Ray Tracing Gems ch. 20): its width (m) where the ray starts and its spread
// angle (radians), the width growing by spread × distance along the ray.
struct Cone {
    float width = 0.0f;
    float spread = 0.0f;
};

// Back faces of single-sided opaque meshes are culled by the rasterizer: rays pass them.
void cullBackFaces(const RTCFilterFunctionNArguments* args) {
    const auto* geometry = static_cast<const Geometry*>(args->geometryUserPtr);
    for (unsigned i = 0; i < args->N; ++i) {
        if (args->valid[i] != -1)
            continue;
        const unsigned triangle = RTCHitN_primID(args->hit, args->N, i);
        const glm::vec3 dir(RTCRayN_dir_x(args->ray, args->N, i),
                            RTCRayN_dir_y(args->ray, args->N, i),
                            RTCRayN_dir_z(args->ray, args->N, i));
        if (glm::dot(dir, geometry->frontNormals[triangle]) >= 0.0f)
            args->valid[i] = 0;
    }
}

float maxComponent(const glm::vec3& v) { return std::max({v.x, v.y, v.z}); }

struct Hit {
    const Geometry* geometry = nullptr;
    unsigned triangle = 0;
    glm::vec3 point{0.0f};
    float distance = 0.0f;    // m, from the ray's origin
    float u = 0.0f, v = 0.0f; // Embree's barycentrics of corners 1 and 2
};

// How a ray meets a mirror or glass face: the flat normal of its portal turned towards the
// ray's origin, and for glass the indices on both sides and the refracted direction.
struct Crossing {
    glm::vec3 facing{0.0f};
    float cos1 = 1.0f;
    float n1 = 1.0f, n2 = 1.0f;
    bool totalInternalReflection = false;
    glm::vec3 reflected{0.0f};
    glm::vec3 refracted{0.0f};
    float mediumAfter = 1.0f; // the index the refracted ray travels in
    bool back = false;        // the ray meets the back of the face (the side away from its normal)
};

class Tracer {
public:
    Tracer(const Scene& scene, const TraceSettings& settings, RTCScene rtc,
           const std::vector<Geometry>& geometries, const std::vector<MipTexture>& textures,
           const std::vector<LayerExpression>& layers)
        : scene_(scene), settings_(settings), rtc_(rtc), geometries_(geometries),
          textures_(textures), layers_(layers),
          fresnel_(settings.fresnel.value_or(scene.settings.fresnel)),
          offset_(std::max(1e-5f * scene.bounds().extent(), 1e-5f)) {}

    // What the ray from `origin` along `dir` sees between `tnear` and `tfar` (in units of
    // |dir|), at bounce `depth`, with `weight` its share of the sample, travelling in `medium`,
    // its footprint the ray cone `cone` (which sets the level of detail of the textures it
    // meets).
    glm::vec3 radiance(const glm::vec3& origin, const glm::vec3& dir, float tnear, float tfar,
                       int depth, float weight, float medium, Cone cone,
                       std::uint64_t& rays) const {
        if (depth > settings_.maxDepth)
            return glm::vec3(0.0f);
        ++rays;
        Hit hit;
        if (!intersect(origin, dir, tnear, tfar, hit))
            return scene_.settings.background;
        const Material& material = *hit.geometry->material;
        const glm::vec3 d = glm::normalize(dir);
        // The cone's width here; beyond a flat mirror or flat glass it goes on from this width.
        cone.width += cone.spread * hit.distance;
        const LayerExpression& layers =
            layers_[static_cast<std::size_t>(&material - scene_.materials.data())];
        if (!layers.nodes.empty())
            return layered(layers, hit, d, depth, weight, medium, cone, rays);
        switch (material.kind) {
        case MaterialKind::Unlit:
            return glm::vec3(baseColour(hit, interpolated(hit), d, cone.width));
        case MaterialKind::Lit: {
            const Vertex v = interpolated(hit);
            glm::vec3 n = glm::normalize(hit.geometry->normalMatrix * v.normal);
            if (material.doubleSided &&
                glm::dot(d, hit.geometry->frontNormals[hit.triangle]) >= 0.0f)
                n = -n;
            return glm::vec3(baseColour(hit, v, d, cone.width)) *
                   (scene_.settings.ambient + irradiance(hit.point, n));
        }
        case MaterialKind::Mirror: {
            const Crossing c = crossing(hit, d, medium);
            if (c.back)
                return glm::vec3(0.0f); // a mirror's back reflects nothing
            const glm::vec3 tint(material.baseColorFactor);
            const float w = weight * maxComponent(tint);
            if (w < kCutWeight)
                return glm::vec3(0.0f);
            // A flat mirror keeps the spread.
            return tint * radiance(hit.point + offset_ * c.facing, c.reflected, 0.0f, kInfinity,
                                   depth + 1, w, medium, cone, rays);
        }
        case MaterialKind::Glass: {
            const Crossing c = crossing(hit, d, medium);
            const float t = material.transmission;
            const float f = fresnelReflectance(fresnel_, c.cos1, c.n1, c.n2);
            glm::vec3 colour(0.0f);
            if (t < 1.0f)
                colour += (1.0f - t) *
                          glm::vec3(baseColour(hit, interpolated(hit), d, cone.width)) *
                          (scene_.settings.ambient + irradiance(hit.point, c.facing));
            const float reflectedWeight = weight * t * f;
            if (reflectedWeight >= kCutWeight)
                colour += t * f *
                          radiance(hit.point + offset_ * c.facing, c.reflected, 0.0f, kInfinity,
                                   depth + 1, reflectedWeight, medium, cone, rays);
            const glm::vec3 tint(material.baseColorFactor);
            const float refractedWeight = weight * t * (1.0f - f) * maxComponent(tint);
            // Flat refraction scales the spread by n1 / n2 to first order (exactly across the
            // plane of incidence; the cone then seems to come from the axis mode's virtual eye,
            // n2 / n1 times as far); thin glass passes it straight through.
            Cone refracted = cone;
            if (material.isVolume())
                refracted.spread *= c.n1 / c.n2;
            if (!c.totalInternalReflection && refractedWeight >= kCutWeight)
                colour += t * (1.0f - f) * tint *
                          radiance(hit.point - offset_ * c.facing, c.refracted, 0.0f, kInfinity,
                                   depth + 1, refractedWeight, c.mediumAfter, refracted, rays);
            return colour;
        }
        }
        return glm::vec3(0.0f);
    }

    // The primary path of one ray (see TraceResult::points); `portal` tells whether its first
    // hit is a mirror or glass face.
    glm::vec3 pathEnd(glm::vec3 origin, glm::vec3 dir, float tnear, float tfar, float medium,
                      bool& portal, std::uint64_t& rays) const {
        portal = false;
        for (int depth = 0; depth <= settings_.maxDepth; ++depth) {
            ++rays;
            Hit hit;
            if (!intersect(origin, dir, tnear, tfar, hit))
                break;
            const Material& material = *hit.geometry->material;
            const bool opaque =
                material.kind == MaterialKind::Unlit || material.kind == MaterialKind::Lit;
            if (depth == 0)
                portal = !opaque;
            if (opaque)
                return hit.point;
            const Crossing c = crossing(hit, glm::normalize(dir), medium);
            if (material.kind == MaterialKind::Mirror && c.back)
                break;
            tnear = 0.0f;
            tfar = kInfinity;
            if (material.kind == MaterialKind::Mirror || c.totalInternalReflection) {
                origin = hit.point + offset_ * c.facing;
                dir = c.reflected;
            } else {
                origin = hit.point - offset_ * c.facing;
                dir = c.refracted;
                medium = c.mediumAfter;
            }
        }
        return glm::vec3(kNaN);
    }

private:
    bool intersect(const glm::vec3& origin, const glm::vec3& dir, float tnear, float tfar,
                   Hit& hit) const {
        RTCIntersectContext context;
        rtcInitIntersectContext(&context);
        RTCRayHit rayHit{};
        rayHit.ray.org_x = origin.x;
        rayHit.ray.org_y = origin.y;
        rayHit.ray.org_z = origin.z;
        rayHit.ray.dir_x = dir.x;
        rayHit.ray.dir_y = dir.y;
        rayHit.ray.dir_z = dir.z;
        rayHit.ray.tnear = tnear;
        rayHit.ray.tfar = tfar;
        rayHit.ray.mask = ~0u;
        rayHit.hit.geomID = RTC_INVALID_GEOMETRY_ID;
        rayHit.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
        rtcIntersect1(rtc_, &context, &rayHit);
        if (rayHit.hit.geomID == RTC_INVALID_GEOMETRY_ID)
            return false;
        hit.geometry = &geometries_[rayHit.hit.geomID];
        hit.triangle = rayHit.hit.primID;
        hit.u = rayHit.hit.u;
        hit.v = rayHit.hit.v;
        hit.point = origin + rayHit.ray.tfar * dir;
        hit.distance = rayHit.ray.tfar * glm::length(dir);
        return true;
    }

    Vertex interpolated(const Hit& hit) const {
        const Primitive& p = *hit.geometry->primitive;
        const Vertex& a = p.vertices[p.indices[3 * hit.triangle]];
        const Vertex& b = p.vertices[p.indices[3 * hit.triangle + 1]];
        const Vertex& c = p.vertices[p.indices[3 * hit.triangle + 2]];
        // a + u (b − a) + v (c − a): exact where the corners agree (unlit colours must be).
        auto mix = [&](const auto& pa, const auto& pb, const auto& pc) {
            return pa + hit.u * (pb - pa) + hit.v * (pc - pa);
        };
        Vertex v;
        v.position = mix(a.position, b.position, c.position);
        v.normal = mix(a.normal, b.normal, c.normal);
        v.uv = mix(a.uv, b.uv, c.uv);
        v.color = mix(a.color, b.color, c.color);
        return v;
    }

    // B = baseColorFactor × COLOR_0 × baseColorTexture, `v` interpolated at the hit, the
    // texture filtered over the footprint of a cone of width `coneWidth` arriving along `d`.
    glm::vec4 baseColour(const Hit& hit, const Vertex& v, const glm::vec3& d,
                         float coneWidth) const {
        const Material& material = *hit.geometry->material;
        glm::vec4 base = material.baseColorFactor * v.color;
        if (material.baseColorTexture >= 0)
            base *= textureAt(textures_[material.baseColorTexture], hit, v.uv, d, coneWidth);
        return base;
    }

    // A material's own layer expression (vitrum/layers.h) at a hit, every node evaluated once
    // in order, as the rasterizer's pass does; the portal images are the rays they stand for,
    // at full weight (a lerp or Fresnel weight is not known before they are traced). Scrolling
    // textures are at time 0.
    glm::vec3 layered(const LayerExpression& e, const Hit& hit, const glm::vec3& d, int depth,
                      float weight, float medium, const Cone& cone, std::uint64_t& rays) const {
        const Material& material = *hit.geometry->material;
        const Vertex v = interpolated(hit);
        const bool portal =
            material.kind == MaterialKind::Mirror || material.kind == MaterialKind::Glass;
        const Crossing c = portal ? crossing(hit, d, medium) : Crossing{};
        if (material.kind == MaterialKind::Mirror && c.back)
            return glm::vec3(0.0f); // a mirror's back reflects nothing
        glm::vec3 n = c.facing;
        if (!portal) {
            n = glm::normalize(hit.geometry->normalMatrix * v.normal);
            if (material.doubleSided &&
                glm::dot(d, hit.geometry->frontNormals[hit.triangle]) >= 0.0f)
                n = -n;
        }
        const float f = material.kind == MaterialKind::Glass
                            ? fresnelReflectance(fresnel_, c.cos1, c.n1, c.n2)
                            : 0.0f;
        const auto lookup = [&](const LayerNode& texture, glm::vec2 offset) {
            return textureAt(textures_[static_cast<std::size_t>(texture.texture)], hit,
                             v.uv + offset, d, cone.width);
        };
        std::vector<glm::vec4> values(e.nodes.size());
        for (std::size_t i = 0; i < e.nodes.size(); ++i) {
            const LayerNode& node = e.nodes[i];
            const auto arg = [&](int k) {
                return values[static_cast<std::size_t>(node.args[static_cast<std::size_t>(k)])];
            };
            glm::vec4& out = values[i];
            switch (node.op) {
            case LayerOp::Number: out = glm::vec4(node.value.x); break;
            case LayerOp::Rgb: out = glm::vec4(node.value, 1.0f); break;
            case LayerOp::Base: out = baseColour(hit, v, d, cone.width); break;
            case LayerOp::Factor: out = material.baseColorFactor; break;
            case LayerOp::VertexColour: out = v.color; break;
            case LayerOp::Lighting:
                out = glm::vec4(scene_.settings.ambient + irradiance(hit.point, n), 1.0f);
                break;
            case LayerOp::Reflection:
                out = glm::vec4(radiance(hit.point + offset_ * c.facing, c.reflected, 0.0f,
                                         kInfinity, depth + 1, weight, medium, cone, rays),
                                1.0f);
                break;
            case LayerOp::Refraction: {
                Cone refracted = cone;
                if (material.isVolume())
                    refracted.spread *= c.n1 / c.n2;
                out = c.totalInternalReflection
                          ? glm::vec4(0.0f, 0.0f, 0.0f, 1.0f)
                          : glm::vec4(radiance(hit.point - offset_ * c.facing, c.refracted, 0.0f,
                                               kInfinity, depth + 1, weight, c.mediumAfter,
                                               refracted, rays),
                                      1.0f);
                break;
            }
            case LayerOp::Transmission: out = glm::vec4(material.transmission); break;
            case LayerOp::Texture:
                out = lookup(node, glm::vec2(0.0f));
                if (node.red)
                    out = glm::vec4(out.r);
                break;
            case LayerOp::Emissive:
            case LayerOp::Occlusion: break; // bound to textures and constants (bindLayers)
            case LayerOp::Add: out = arg(0) + arg(1); break;
            case LayerOp::Subtract: out = arg(0) - arg(1); break;
            case LayerOp::Multiply: out = arg(0) * arg(1); break;
            case LayerOp::Lerp: out = (1.0f - arg(2).x) * arg(0) + arg(2).x * arg(1); break;
            case LayerOp::Fresnel: out = f * arg(0) + (1.0f - f) * arg(1); break;
            case LayerOp::Offset:
                // traceFrame refuses offsets of the portal images: only textures get here.
                out = lookup(e.nodes[static_cast<std::size_t>(node.args[0])],
                             node.value.x * (glm::vec2(arg(1)) * 2.0f - 1.0f));
                break;
            case LayerOp::Alpha: out = glm::vec4(arg(0).a); break;
            case LayerOp::Blur: break; // refused by traceFrame
            }
        }
        return glm::vec3(values.back());
    }

    // A glTF texture at `uv`, filtered by the ray cone's footprint as the base colour is.
    glm::vec4 textureAt(const MipTexture& texture, const Hit& hit, glm::vec2 uv, const glm::vec3& d,
                        float coneWidth) const {
        const MipLevel& level0 = texture.levels.front();
        const float density = hit.geometry->uvDensityLog2[hit.triangle] +
                              0.5f * std::log2(static_cast<float>(level0.width) * level0.height);
        const float lod =
            coneLod(density, coneWidth, glm::dot(d, hit.geometry->frontNormals[hit.triangle]));
        return sampleTexture(texture, uv, lod);
    }

    // The forward shader's irradiance(): Σ max(0, n·L) E over the lights, no shadows.
    glm::vec3 irradiance(const glm::vec3& point, const glm::vec3& n) const {
        glm::vec3 sum(0.0f);
        for (const Light& light : scene_.lights) {
            glm::vec3 toLight;
            glm::vec3 e = light.color * light.intensity;
            if (light.type == LightType::Directional) {
                toLight = -light.direction;
            } else {
                const glm::vec3 d = light.position - point;
                const float distance = glm::length(d);
                if (light.range && *light.range > 0.0f && distance > *light.range)
                    continue;
                toLight = d / distance;
                e /= distance * distance;
                if (light.type == LightType::Spot) {
                    const float cosOuter = std::cos(light.outerConeAngle);
                    const float cosInner = std::cos(light.innerConeAngle);
                    const float cd = glm::dot(light.direction, -toLight);
                    const float t = std::clamp(
                        (cd - cosOuter) / std::max(cosInner - cosOuter, 1e-4f), 0.0f, 1.0f);
                    e *= t * t;
                }
            }
            sum += std::max(glm::dot(n, toLight), 0.0f) * e;
        }
        return sum;
    }

    // `d` is the unit ray direction; `medium` the index it travels in.
    Crossing crossing(const Hit& hit, const glm::vec3& d, float medium) const {
        const int portal = hit.geometry->portals[hit.triangle];
        // A face that belongs to no portal (too small to have an outline) uses its own plane.
        const glm::vec3 n = portal >= 0 ? scene_.portals[portal].plane.normal
                                        : hit.geometry->frontNormals[hit.triangle];
        const Material& material = *hit.geometry->material;
        Crossing c;
        c.back = glm::dot(d, n) >= 0.0f;
        c.facing = c.back ? -n : n;
        c.cos1 = std::min(std::abs(glm::dot(d, n)), 1.0f);
        c.reflected = d - 2.0f * glm::dot(d, c.facing) * c.facing;
        if (material.kind != MaterialKind::Glass)
            return c;
        c.mediumAfter = medium;
        if (material.isVolume()) {
            // Entered from the side its normals point to, left from the other.
            c.n1 = medium;
            c.n2 = c.back ? 1.0f : material.ior;
            c.mediumAfter = c.n2;
        } else {
            // Thin glass: Fresnel as air to glass, light passing straight through.
            c.n1 = 1.0f;
            c.n2 = material.ior;
        }
        const std::optional<glm::vec3> refracted = refractDirection(d, c.facing, c.n1 / c.n2);
        c.totalInternalReflection = !refracted;
        if (!material.isVolume())
            c.refracted = d;
        else if (refracted)
            c.refracted = *refracted;
        return c;
    }

    const Scene& scene_;
    const TraceSettings& settings_;
    RTCScene rtc_;
    const std::vector<Geometry>& geometries_;
    const std::vector<MipTexture>& textures_;
    const std::vector<LayerExpression>& layers_; // by material; no nodes: its kind's rule
    FresnelMode fresnel_;
    float offset_; // m: secondary rays start this far off the portal's plane, on their side
};

// Deterministic per-pixel random numbers in [0, 1) (SplitMix64).
class PixelRandom {
public:
    PixelRandom(int x, int y) : state_((static_cast<std::uint64_t>(y) << 32) ^ x) {}
    float next() {
        std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        return static_cast<float>(z >> 40) * (1.0f / 16777216.0f);
    }

private:
    std::uint64_t state_;
};

struct DeviceDeleter {
    void operator()(RTCDevice d) const { rtcReleaseDevice(d); }
};
struct SceneDeleter {
    void operator()(RTCScene s) const { rtcReleaseScene(s); }
};
using DeviceHandle = std::unique_ptr<RTCDeviceTy, DeviceDeleter>;
using SceneHandle = std::unique_ptr<RTCSceneTy, SceneDeleter>;

// The first error Embree reported, kept for the message.
struct EmbreeErrors {
    std::mutex mutex;
    std::string first;
};

void recordError(void* user, RTCError code, const char* text) {
    auto* errors = static_cast<EmbreeErrors*>(user);
    std::lock_guard lock(errors->mutex);
    if (errors->first.empty())
        errors->first = "Embree error " + std::to_string(static_cast<int>(code)) + " (" +
                        (text ? text : "no message") + ")";
}

} // namespace

Result<TraceResult> traceFrame(const Scene& scene, const Camera& camera,
                               const TraceSettings& settings,
                               const std::function<void(int rowsDone, int rows)>& progress) {
    if (const std::optional<SettingProblem> problem = findProblem(settings))
        return Error{describe(*problem)};
    const int threads = settings.threads > 0
                            ? settings.threads
                            : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));

    EmbreeErrors errors;
    const std::string config = "threads=" + std::to_string(threads);
    DeviceHandle device(rtcNewDevice(config.c_str()));
    if (!device)
        return Error{"the ray tracer could not start Embree (" +
                     std::to_string(static_cast<int>(rtcGetDeviceError(nullptr))) + ")"};
    rtcSetDeviceErrorFunction(device.get(), recordError, &errors);
    SceneHandle rtc(rtcNewScene(device.get()));
    if (!rtc)
        return Error{"the ray tracer could not make an Embree scene: " + errors.first};

    // One Embree geometry a primitive of each instance, in world space; its ID indexes
    // `geometries` (reserved: the filter function holds pointers into it).
    std::vector<Geometry> geometries;
    size_t primitiveCount = 0;
    for (const Instance& instance : scene.instances)
        primitiveCount += scene.meshes[instance.mesh].primitives.size();
    geometries.reserve(primitiveCount);
    std::vector<std::vector<int>> firstGeometry(scene.instances.size());
    for (size_t i = 0; i < scene.instances.size(); ++i) {
        const Instance& instance = scene.instances[i];
        const bool mirrors = glm::determinant(glm::mat3(instance.world)) < 0.0f;
        for (const Primitive& primitive : scene.meshes[instance.mesh].primitives) {
            firstGeometry[i].push_back(static_cast<int>(geometries.size()));
            Geometry& g = geometries.emplace_back();
            g.primitive = &primitive;
            g.material = &scene.materials[primitive.material];
            g.normalMatrix = glm::transpose(glm::inverse(glm::mat3(instance.world)));
            const size_t triangles = primitive.indices.size() / 3;
            g.portals.assign(triangles, -1);
            g.frontNormals.resize(triangles);
            if (triangles == 0)
                continue; // nothing to hit; the entry keeps the IDs in step
            RTCGeometry geometry = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
            if (!geometry)
                return Error{"the ray tracer could not make an Embree geometry: " + errors.first};
            auto* positions = static_cast<float*>(
                rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3,
                                        3 * sizeof(float), primitive.vertices.size()));
            auto* indices = static_cast<unsigned*>(
                rtcSetNewGeometryBuffer(geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                        3 * sizeof(unsigned), triangles));
            if (!positions || !indices) {
                rtcReleaseGeometry(geometry);
                return Error{"the ray tracer could not allocate Embree buffers: " + errors.first};
            }
            std::vector<glm::vec3> world(primitive.vertices.size());
            for (size_t v = 0; v < world.size(); ++v) {
                world[v] =
                    glm::vec3(instance.world * glm::vec4(primitive.vertices[v].position, 1.0f));
                positions[3 * v] = world[v].x;
                positions[3 * v + 1] = world[v].y;
                positions[3 * v + 2] = world[v].z;
            }
            for (size_t t = 0; t < triangles; ++t) {
                const std::uint32_t a = primitive.indices[3 * t], b = primitive.indices[3 * t + 1],
                                    c = primitive.indices[3 * t + 2];
                indices[3 * t] = a;
                indices[3 * t + 1] = b;
                indices[3 * t + 2] = c;
                // Counter-clockwise is the front; a mirroring transform turns it clockwise.
                const glm::vec3 n = glm::cross(world[b] - world[a], world[c] - world[a]);
                const float length = glm::length(n);
                g.frontNormals[t] =
                    length > 0.0f ? (mirrors ? -n : n) / length : glm::vec3(0.0f, 0.0f, 1.0f);
                // Wherever a texture may be sampled: a base colour or a layer expression's.
                if (g.material->baseColorTexture >= 0 || !g.material->layers.empty()) {
                    // Twice the areas on both sides: the factor cancels. A triangle without UV
                    // area gets −∞ (sampled as magnified, as GL's zero derivatives are).
                    const glm::vec2 ta = primitive.vertices[a].uv, tb = primitive.vertices[b].uv,
                                    tc = primitive.vertices[c].uv;
                    const glm::vec2 e1 = tb - ta, e2 = tc - ta;
                    const float uvArea = std::abs(e1.x * e2.y - e1.y * e2.x);
                    g.uvDensityLog2.push_back(0.5f * std::log2(uvArea / length));
                }
            }
            const Material& material = *g.material;
            const bool culled = !material.doubleSided && (material.kind == MaterialKind::Lit ||
                                                          material.kind == MaterialKind::Unlit);
            rtcSetGeometryUserData(geometry, &g);
            if (culled)
                rtcSetGeometryIntersectFilterFunction(geometry, cullBackFaces);
            rtcCommitGeometry(geometry);
            rtcAttachGeometryByID(rtc.get(), geometry,
                                  static_cast<unsigned>(geometries.size() - 1));
            rtcReleaseGeometry(geometry);
        }
    }
    for (size_t p = 0; p < scene.portals.size(); ++p) {
        const Portal& portal = scene.portals[p];
        Geometry& g = geometries[firstGeometry[portal.instance][portal.primitive]];
        for (std::uint32_t t : portal.triangles)
            g.portals[t] = static_cast<int>(p);
    }
    rtcCommitScene(rtc.get());
    if (rtcGetDeviceError(device.get()) != RTC_ERROR_NONE || !errors.first.empty())
        return Error{"the ray tracer could not build its scene: " + errors.first};

    // Each texture's mip pyramid, once a frame: decoded from sRGB, filtered after decoding.
    std::vector<MipTexture> textures;
    for (const Texture& texture : scene.textures)
        textures.push_back(buildMipTexture(scene.images[texture.image], texture.sampler));

    // Materials with expressions of their own; the built-in ones are the kinds' rules above.
    std::vector<LayerExpression> layers(scene.materials.size());
    for (std::size_t i = 0; i < scene.materials.size(); ++i) {
        const Material& m = scene.materials[i];
        if (m.layers.empty())
            continue;
        LayerParse parsed = parseLayers(m.layers);
        std::optional<LayerProblem> problem =
            parsed.problem ? parsed.problem
                           : checkLayers(parsed.expression, m, scene.textures.size());
        for (const LayerNode& node : parsed.expression.nodes)
            if (!problem && (node.op == LayerOp::Blur ||
                             (node.op == LayerOp::Offset &&
                              parsed.expression.nodes[static_cast<std::size_t>(node.args[0])].op !=
                                  LayerOp::Texture)))
                problem = LayerProblem{node.position,
                                       std::string(node.op == LayerOp::Blur ? "blur" : "offset") +
                                           " looks up the rasterizer's portal image, which the "
                                           "tracer has none of (it traces the rays instead)"};
        if (problem)
            return Error{"material '" + m.name + "': " + describeLayerProblem(*problem)};
        layers[i] = bindLayers(parsed.expression, m);
    }

    const Tracer tracer(scene, settings, rtc.get(), geometries, textures, layers);
    const int width = settings.width, height = settings.height;
    TraceResult result;
    result.colour = {width, height, std::vector<float>(static_cast<size_t>(width) * height * 4)};
    result.mask = {width, height,
                   std::vector<std::uint8_t>(static_cast<size_t>(width) * height * 4)};
    result.points = {width, height, std::vector<float>(static_cast<size_t>(width) * height * 3)};

    // The root view of the rasterizer: the rigid camera frame, the viewport's aspect, rays
    // scaled to unit eye-space depth so that znear and zfar clip as its projection does.
    const glm::mat4 toWorld = rigidPart(camera.world);
    const glm::vec3 eye(toWorld[3]);
    const glm::mat3 axes(toWorld);
    const float tanHalf = std::tan(0.5f * camera.yfov);
    const float aspect = static_cast<float>(width) / height;
    const float znear = camera.znear, zfar = camera.zfar.value_or(kInfinity);
    const float eyeMedium = enclosingMedium(scene, eye).ior;
    auto primary = [&](float x, float y) {
        return axes * glm::vec3((2.0f * x / width - 1.0f) * aspect * tanHalf,
                                (1.0f - 2.0f * y / height) * tanHalf, -1.0f);
    };
    // Primary ray cones start at the eye with the angle of one pixel, γ = atan(2 tan(yfov/2) /
    // height), at φ off the view axis times cos^1.5 φ (the rays have unit eye depth: cos φ =
    // 1 / |dir|): a pixel there subtends γ cos φ across the radius and γ cos² φ along it, a
    // solid angle of γ² cos³ φ, which the isotropic cone matches (tried against the rasterizer:
    // spread γ, γ cos φ, γ cos^1.5 φ and γ cos² φ; this one agrees best on textured floors).
    // Every sample of a pixel gets the pixel's cone, as every MSAA sample gets the pixel's LOD.
    const float pixelAngle = std::atan(2.0f * tanHalf / static_cast<float>(height));
    auto cone = [&](const glm::vec3& dir) {
        const float cosPhi = 1.0f / glm::length(dir);
        return Cone{0.0f, pixelAngle * cosPhi * std::sqrt(cosPhi)};
    };
    const int spp = settings.samplesPerPixel;
    const int grid = static_cast<int>(std::lround(std::sqrt(static_cast<double>(spp))));
    const bool square = grid * grid == spp;

    std::atomic<int> nextRow{0};
    std::atomic<std::uint64_t> rays{0};
    std::mutex progressMutex;
    int rowsDone = 0;
    auto work = [&] {
        std::uint64_t ownRays = 0;
        for (int y = nextRow++; y < height; y = nextRow++) {
            for (int x = 0; x < width; ++x) {
                glm::vec3 sum(0.0f);
                if (spp == 1) {
                    const glm::vec3 dir = primary(x + 0.5f, y + 0.5f);
                    sum = tracer.radiance(eye, dir, znear, zfar, 0, 1.0f, eyeMedium, cone(dir),
                                          ownRays);
                } else {
                    PixelRandom random(x, y);
                    for (int s = 0; s < spp; ++s) {
                        float sx, sy;
                        if (square) {
                            sx = (s % grid + random.next()) / grid;
                            sy = (s / grid + random.next()) / grid;
                        } else {
                            sx = random.next();
                            sy = (s + random.next()) / spp;
                        }
                        const glm::vec3 dir = primary(x + sx, y + sy);
                        sum += tracer.radiance(eye, dir, znear, zfar, 0, 1.0f, eyeMedium, cone(dir),
                                               ownRays);
                    }
                    sum /= static_cast<float>(spp);
                }
                float* colour = result.colour.pixel(x, y);
                colour[0] = sum.r;
                colour[1] = sum.g;
                colour[2] = sum.b;
                colour[3] = 1.0f;

                bool portal = false;
                const glm::vec3 end = tracer.pathEnd(eye, primary(x + 0.5f, y + 0.5f), znear, zfar,
                                                     eyeMedium, portal, ownRays);
                std::uint8_t* mask = result.mask.pixel(x, y);
                mask[0] = mask[1] = mask[2] = portal ? 255 : 0;
                mask[3] = 255;
                float* point = result.points.pixel(x, y);
                point[0] = end.x;
                point[1] = end.y;
                point[2] = end.z;
            }
            if (progress) {
                std::lock_guard lock(progressMutex);
                progress(++rowsDone, height);
            }
        }
        rays += ownRays;
    };
    std::vector<std::thread> workers;
    try {
        for (int i = 1; i < std::min(threads, height); ++i)
            workers.emplace_back(work);
    } catch (const std::system_error&) {
        // Fewer threads than asked for: the ones that started (and this one) share the rows.
    }
    work();
    for (std::thread& worker : workers)
        worker.join();
    if (!errors.first.empty())
        return Error{"the ray tracer failed: " + errors.first};
    result.rays = rays;
    return result;
}

} // namespace vitrum
