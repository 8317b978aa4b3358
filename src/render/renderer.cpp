// Executes a view tree (../shared/DESIGN.md): every portal view is drawn children first into a
// pooled target, then its parent draws the portal with the layers of SCENES.md sampling the
// children's images.
#include "vitrum/renderer.h"

#include "gl/shader.h"
#include "math/portal_math.h"
#include "plan/view_tree.h"
#include "render/gpu_scene.h"
#include "render/image_cache.h"

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <tuple>

namespace vitrum {
namespace {

// Forward shading by SCENES.md "Surfaces", in world space. Every draw is clipped to the view's
// half-space: the plane of the portal it is seen through.
constexpr const char* kVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec4 color;
layout(location = 0) uniform mat4 model;
layout(location = 1) uniform mat4 viewProjection;
layout(location = 2) uniform mat3 normalMatrix;
layout(location = 18) uniform vec3 eyePosition;
layout(location = 19) uniform vec4 clipPlane;
out vec3 worldPosition;
out vec3 worldNormal;
out vec2 texCoord;
out vec4 vertexColor;
out vec3 warpedPosition;    // where it is drawn: here, where it is
out vec3 incidentDirection; // the light path's direction arriving here (not unit)
void main() {
    vec4 world = model * vec4(position, 1.0);
    worldPosition = world.xyz;
    warpedPosition = world.xyz;
    incidentDirection = world.xyz - eyePosition;
    worldNormal = normalMatrix * normal;
    texCoord = uv;
    vertexColor = color;
    gl_ClipDistance[0] = dot(clipPlane, world);
    gl_Position = viewProjection * world;
}
)";

// Vertex mode (RefractionMode::Vertex; View::warp): the view sees from the real eye and every
// point behind the view's parallel interfaces is drawn where exact refraction shows it. A
// program of its own: the vertex stage only goes to world space, the control stage picks
// per-edge tessellation levels from the warped edges on screen, the evaluation stage warps
// each tessellated vertex. Lighting and clipping use the original position; the fragment
// stage is the forward one.
constexpr const char* kWarpVertexShader = R"(#version 450 core
layout(location = 0) in vec3 position;
layout(location = 1) in vec3 normal;
layout(location = 2) in vec2 uv;
layout(location = 3) in vec4 color;
layout(location = 0) uniform mat4 model;
layout(location = 2) uniform mat3 normalMatrix;
out vec3 vsPosition;
out vec3 vsNormal;
out vec2 vsUv;
out vec4 vsColor;
void main() {
    vsPosition = (model * vec4(position, 1.0)).xyz;
    vsNormal = normalMatrix * normal;
    vsUv = uv;
    vsColor = color;
}
)";

// refractedPath() of src/math/portal_math.cpp in single precision: the path from the eye to x
// through parallel planes, solved for q = tan θ in the layer of least index by safeguarded
// Newton steps (bisection when a step leaves the bracket); through a chain of planes of their
// own (warpParallel false), chainPath's Gauss-Newton on the path's point on the first plane.
// Called with warpCount >= 1 only (the program draws warped views only).
constexpr const char* kWarpFunctions = R"(
layout(location = 1) uniform mat4 viewProjection;
layout(location = 18) uniform vec3 eyePosition;
layout(location = 19) uniform vec4 clipPlane;
layout(location = 23) uniform vec2 viewportSize;
layout(location = 24) uniform int warpCount;
layout(location = 25) uniform vec3 warpNormal;    // towards the eye
layout(location = 26) uniform float warpOffsets[4]; // plane i: dot(warpNormal, x) + offset = 0
layout(location = 30) uniform float warpIndices[5]; // [0] the eye's medium, [i + 1] beyond plane i
layout(location = 68) uniform bool warpParallel;      // false: plane i's normal is warpNormals[i]
layout(location = 69) uniform vec3 warpNormals[4];
layout(location = 73) uniform int warpReflections;   // bit k: plane k reflects

// The parallel solver through the first `crossed` planes; `entry` on the first one.
void solvePath(vec3 x, int crossed, out vec3 warped, out vec3 direction, out vec3 entry) {
    vec3 n = warpNormal;
    vec3 v = x - eyePosition;
    vec3 horizontal = v - n * dot(n, v);
    float distance = length(horizontal);
    vec3 u = distance > 0.0 ? horizontal / distance : vec3(0.0);
    float h[5];
    float index[5];
    float t[5];
    int m = -1;
    for (int i = 0; i <= crossed; ++i) {
        index[i] = warpIndices[i];
        float below = i == 0 ? 0.0 : -(dot(n, x) + warpOffsets[i - 1]);
        if (i == 0)
            h[i] = max(dot(n, eyePosition) + warpOffsets[0], 0.0);
        else if (i < crossed)
            h[i] = clamp(below, 0.0, warpOffsets[i] - warpOffsets[i - 1]);
        else
            h[i] = max(below, 1e-5 * (h[0] + distance) + 1e-9);
        t[i] = 0.0;
        if (h[i] > 0.0 && (m < 0 || index[i] < index[m]))
            m = i;
    }
    if (m >= 0 && distance > 0.0) {
        float lo = 0.0, hi = distance / h[m], q = 0.0;
        for (int iteration = 0; iteration < 16; ++iteration) {
            float root2 = 1.0 + q * q;
            float root = sqrt(root2);
            float p = index[m] * q / root;
            float dp = index[m] / (root2 * root);
            float f = -distance, df = 0.0;
            for (int i = 0; i <= crossed; ++i) {
                // n_i² - p², without cancellation when n_i = n_m
                float k = max(index[i] * index[i] - index[m] * index[m] +
                              index[m] * index[m] / root2, 1e-30);
                t[i] = i == m ? q : p * inversesqrt(k);
                f += h[i] * t[i];
                df += h[i] * (i == m ? 1.0 : index[i] * index[i] * inversesqrt(k) / k * dp);
            }
            // Converged when the Newton step is below float resolution (testing the bracket
            // first would turn a step too small to move q into a bisection).
            if (df > 0.0 && abs(f) <= 1e-7 * (1.0 + q) * df)
                break;
            if (f < 0.0)
                lo = q;
            else
                hi = q;
            float next = df > 0.0 ? q - f / df : 0.5 * (lo + hi);
            if (!(next > lo && next < hi))
                next = 0.5 * (lo + hi);
            q = next;
        }
        float root2 = 1.0 + q * q;
        float p = index[m] * q * inversesqrt(root2);
        for (int i = 0; i <= crossed; ++i) {
            float k = max(index[i] * index[i] - index[m] * index[m] +
                          index[m] * index[m] / root2, 1e-30);
            t[i] = i == m ? q : p * inversesqrt(k);
        }
    }
    float pathLength = 0.0;
    for (int i = 0; i <= crossed; ++i)
        pathLength += h[i] * sqrt(1.0 + t[i] * t[i]);
    warped = eyePosition + pathLength * (u * t[0] - n) * inversesqrt(1.0 + t[0] * t[0]);
    direction = u * t[crossed] - n;
    entry = eyePosition + h[0] * (u * t[0] - n);
}

// The chain solver: only in the program for chains (CHAIN_WARP), so that views through
// parallel planes run the 1-D solver alone.
#ifdef CHAIN_WARP
vec3 planeNormal(int k) { return warpParallel ? warpNormal : warpNormals[k]; }

// traceChain(): the ray from the eye through p1 on the first plane, through every plane; false
// under total internal reflection or where it misses a plane's half-space. `pathLength` up to
// the last plane.
bool traceChain(vec3 p1, out vec3 exitPoint, out vec3 direction, out float pathLength) {
    vec3 d = normalize(p1 - eyePosition);
    vec3 p = p1;
    pathLength = length(p1 - eyePosition);
    for (int k = 0; k < warpCount; ++k) {
        vec3 n = planeNormal(k);
        float cos1 = -dot(n, d);
        if (!(cos1 > 1e-7))
            return false;
        if (k > 0) {
            float t = (dot(n, p) + warpOffsets[k]) / cos1;
            if (t < 0.0)
                return false;
            p += t * d;
            pathLength += t;
        }
        if (((warpReflections >> k) & 1) != 0) {
            d = normalize(d + 2.0 * cos1 * n);
            continue;
        }
        float eta = warpIndices[k] / warpIndices[k + 1];
        float s = 1.0 - eta * eta * (1.0 - cos1 * cos1);
        if (s < 0.0)
            return false;
        d = normalize(eta * d + (eta * cos1 - sqrt(s)) * n);
    }
    exitPoint = p;
    direction = d;
    return true;
}

// chainPath() in float: Gauss-Newton on P1's coordinates in the first plane, residual x's
// offset perpendicular to the traced final ray; the first-interface solution where no path is
// found (residual above kChainTolerance = 1e-4 of the path's scale).
bool chainResidual(vec3 x, vec3 foot, vec3 axisU, vec3 axisV, vec2 q, out vec3 residual,
                   out vec3 direction, out float pathLength) {
    vec3 exitPoint;
    if (!traceChain(foot + q.x * axisU + q.y * axisV, exitPoint, direction, pathLength))
        return false;
    vec3 to = x - exitPoint;
    float ahead = dot(to, direction);
    if (ahead <= 0.0)
        return false;
    residual = to - direction * ahead;
    pathLength += length(to);
    return true;
}

// refractedPath() through the first plane alone (with its continuation in front of it).
void firstInterface(vec3 x, out vec3 warped, out vec3 direction, out vec3 entry) {
    vec3 n = warpNormal;
    float front = dot(n, x) + warpOffsets[0];
    if (front <= 0.0) {
        solvePath(x, 1, warped, direction, entry);
        return;
    }
    vec3 foot = x - n * front;
    vec3 v = foot - eyePosition;
    float scale =
        1e-3 * (dot(n, eyePosition) + warpOffsets[0] + length(v - n * dot(n, v))) + 1e-9;
    vec3 inner;
    solvePath(foot - n * scale, 1, inner, direction, entry);
    vec3 slope = (foot - inner) / scale;
    if (length(slope) > 8.0)
        solvePath(x, 1, warped, direction, entry);
    else
        warped = foot + front * slope;
}

bool chainPath(vec3 x, out vec3 warped, out vec3 direction) {
    vec3 entry;
    firstInterface(x, warped, direction, entry); // the start, and the answer without a path
    vec3 n0 = warpNormal;
    float h0 = dot(n0, eyePosition) + warpOffsets[0];
    if (h0 <= 0.0)
        return false;
    vec3 foot = eyePosition - n0 * h0;
    vec3 axisU = normalize(abs(n0.x) < 0.9 ? cross(n0, vec3(1.0, 0.0, 0.0))
                                           : cross(n0, vec3(0.0, 1.0, 0.0)));
    vec3 axisV = cross(n0, axisU);
    float scale = h0 + length(x - eyePosition);
    // The start: x mirrored back across the reflecting planes, through the first plane.
    vec3 unfolded = x;
    for (int k = warpCount - 1; k >= 1; --k)
        if (((warpReflections >> k) & 1) != 0)
            unfolded -= 2.0 * (dot(warpNormals[k], unfolded) + warpOffsets[k]) * warpNormals[k];
    if (unfolded != x) {
        vec3 w, dir;
        firstInterface(unfolded, w, dir, entry);
    }
    vec2 q = vec2(dot(entry - foot, axisU), dot(entry - foot, axisV));
    vec3 r, d;
    float len;
    if (!chainResidual(x, foot, axisU, axisV, q, r, d, len)) {
        float along = dot(n0, x - eyePosition);
        if (along >= 0.0)
            return false;
        vec3 p = eyePosition + (x - eyePosition) * (h0 / -along);
        q = vec2(dot(p - foot, axisU), dot(p - foot, axisV));
        if (!chainResidual(x, foot, axisU, axisV, q, r, d, len))
            return false;
    }
    float error = length(r);
    // Converged at 1e-6 of the path's scale (micrometres: float's resolution is about 1e-7).
    // Given up after 4 iterations still 1e-2 of the scale off (no path: most of what a chain
    // view draws), as chainPath does.
    for (int iteration = 0; iteration < 10 && error > 1e-6 * scale; ++iteration) {
        if (iteration >= 4 && error > 1e-2 * scale)
            break;
        float h = 3e-4 * scale;
        vec3 c0, c1, rs, ds;
        float ls;
        if (chainResidual(x, foot, axisU, axisV, q + vec2(h, 0.0), rs, ds, ls))
            c0 = (rs - r) / h;
        else if (chainResidual(x, foot, axisU, axisV, q - vec2(h, 0.0), rs, ds, ls))
            c0 = (r - rs) / h;
        else
            break;
        if (chainResidual(x, foot, axisU, axisV, q + vec2(0.0, h), rs, ds, ls))
            c1 = (rs - r) / h;
        else if (chainResidual(x, foot, axisU, axisV, q - vec2(0.0, h), rs, ds, ls))
            c1 = (r - rs) / h;
        else
            break;
        float a11 = dot(c0, c0), a12 = dot(c0, c1), a22 = dot(c1, c1);
        float b1 = -dot(c0, r), b2 = -dot(c1, r);
        float det = a11 * a22 - a12 * a12;
        if (!(det > 1e-10 * a11 * a22))
            break;
        vec2 delta = vec2(b1 * a22 - b2 * a12, a11 * b2 - a12 * b1) / det;
        bool accepted = false;
        for (int halving = 0; halving < 4 && !accepted; ++halving) {
            if (chainResidual(x, foot, axisU, axisV, q + delta, rs, ds, ls) &&
                length(rs) < error) {
                q += delta;
                r = rs;
                d = ds;
                len = ls;
                error = length(rs);
                accepted = true;
            }
            delta *= 0.5;
        }
        if (!accepted)
            break;
    }
    if (error > 1e-4 * scale)
        return false;
    vec3 p1 = foot + q.x * axisU + q.y * axisV;
    warped = eyePosition + len * normalize(p1 - eyePosition);
    direction = d;
    return true;
}

#endif

bool solveAny(vec3 x, out vec3 warped, out vec3 direction) {
#ifdef CHAIN_WARP
    if (!warpParallel)
        return chainPath(x, warped, direction);
#endif
    vec3 entry;
    solvePath(x, warpCount, warped, direction, entry);
    return true;
}

// In front of the last plane: continued linearly from the foot (kMaxWarpSlope = 8). False
// where a chain has no path (RefractedPath::exact).
bool refractedPath(vec3 x, out vec3 warped, out vec3 direction) {
    vec3 n0 = warpNormal;
#ifdef CHAIN_WARP
    // Turned away from what the last plane shows (a reflecting one shows its positive side).
    float turn = ((warpReflections >> (warpCount - 1)) & 1) != 0 ? -1.0 : 1.0;
    vec3 n = turn * planeNormal(warpCount - 1);
#else
    float turn = 1.0;
    vec3 n = warpNormal;
#endif
    float front = dot(n, x) + turn * warpOffsets[warpCount - 1];
    if (front <= 0.0)
        return solveAny(x, warped, direction);
    vec3 foot = x - n * front;
    vec3 v = foot - eyePosition;
    float scale =
        1e-3 * (dot(n0, eyePosition) + warpOffsets[0] + length(v - n0 * dot(n0, v))) + 1e-9;
    vec3 inner;
    bool exact = solveAny(foot - n * scale, inner, direction);
    vec3 slope = (foot - inner) / scale;
    if (length(slope) > 8.0)
        return solveAny(x, warped, direction);
    warped = foot + front * slope;
    return exact;
}

vec3 warp(vec3 x) {
    vec3 warped, direction;
    bool unused = refractedPath(x, warped, direction);
    return warped;
}
)";

// vertexTessellationLevel() of src/math/portal_math.cpp: one segment per 8 pixels of the
// warped edge, and enough that the warped curve strays under 0.25 pixels from its chords.
constexpr const char* kWarpControlShader = R"(
layout(vertices = 3) out;
in vec3 vsPosition[];
in vec3 vsNormal[];
in vec2 vsUv[];
in vec4 vsColor[];
out vec3 tcPosition[];
out vec3 tcNormal[];
out vec2 tcUv[];
out vec4 tcColor[];

vec4 clipOf(vec3 x) { return viewProjection * vec4(warp(x), 1.0); }

float level(vec4 ca, vec4 cb, vec4 cm) {
    if (ca.w <= 1e-6 || cb.w <= 1e-6 || cm.w <= 1e-6)
        return 64.0;
    vec2 halfSize = 0.5 * viewportSize;
    vec2 pa = halfSize * ca.xy / ca.w, pb = halfSize * cb.xy / cb.w, pm = halfSize * cm.xy / cm.w;
    float segments = max(length(pa - pb) / 8.0, sqrt(length(pm - 0.5 * (pa + pb)) / 0.25));
    return clamp(ceil(segments), 1.0, 64.0);
}

// True when the warped corners and edge midpoints all lie beyond one side of the frustum by
// more than the edges bend (the midpoints' deviation from the chords, twice, in clip units).
bool outsideFrustum(vec4 c[6]) {
    float bend = 0.0;
    for (int e = 0; e < 3; ++e) {
        vec4 a = c[e], b = c[(e + 1) % 3], m = c[3 + e];
        if (a.w <= 1e-6 || b.w <= 1e-6 || m.w <= 1e-6)
            return false;
        bend = max(bend, length(m.xy / m.w - 0.5 * (a.xy / a.w + b.xy / b.w)));
    }
    float margin = 2.0 * bend;
    for (int axis = 0; axis < 2; ++axis)
        for (int sign = -1; sign <= 1; sign += 2) {
            bool all = true;
            for (int i = 0; i < 6 && all; ++i)
                all = sign * c[i][axis] / c[i].w > 1.0 + margin;
            if (all)
                return true;
        }
    return false;
}

void main() {
    tcPosition[gl_InvocationID] = vsPosition[gl_InvocationID];
    tcNormal[gl_InvocationID] = vsNormal[gl_InvocationID];
    tcUv[gl_InvocationID] = vsUv[gl_InvocationID];
    tcColor[gl_InvocationID] = vsColor[gl_InvocationID];
    if (gl_InvocationID == 0) {
        bool kept = false;
        for (int i = 0; i < 3; ++i)
            kept = kept || dot(clipPlane, vec4(vsPosition[i], 1.0)) >= 0.0;
        vec4 c[6];
        if (kept) {
            for (int i = 0; i < 3; ++i) {
                c[i] = clipOf(vsPosition[i]);
                c[3 + i] = clipOf(0.5 * (vsPosition[i] + vsPosition[(i + 1) % 3]));
            }
            kept = !outsideFrustum(c);
        }
        if (!kept) {
            // Wholly on the clipped side (clip distances are linear), or outside the frustum:
            // no patch at all.
            gl_TessLevelOuter[0] = gl_TessLevelOuter[1] = gl_TessLevelOuter[2] = 0.0;
            gl_TessLevelInner[0] = 0.0;
        } else {
            // Outer level k belongs to the edge opposite corner k; the same formula on the
            // same two corners on both sides of a shared edge, so no cracks.
            gl_TessLevelOuter[0] = level(c[1], c[2], c[4]);
            gl_TessLevelOuter[1] = level(c[2], c[0], c[5]);
            gl_TessLevelOuter[2] = level(c[0], c[1], c[3]);
            gl_TessLevelInner[0] =
                max(gl_TessLevelOuter[0], max(gl_TessLevelOuter[1], gl_TessLevelOuter[2]));
        }
    }
}
)";

constexpr const char* kWarpEvaluationShader = R"(
layout(triangles, equal_spacing, ccw) in;
in vec3 tcPosition[];
in vec3 tcNormal[];
in vec2 tcUv[];
in vec4 tcColor[];
out vec3 worldPosition;
out vec3 worldNormal;
out vec2 texCoord;
out vec4 vertexColor;
out vec3 warpedPosition;
out vec3 incidentDirection;
void main() {
    vec3 b = gl_TessCoord;
    vec3 x = b.x * tcPosition[0] + b.y * tcPosition[1] + b.z * tcPosition[2];
    worldPosition = x;
    worldNormal = b.x * tcNormal[0] + b.y * tcNormal[1] + b.z * tcNormal[2];
    texCoord = b.x * tcUv[0] + b.y * tcUv[1] + b.z * tcUv[2];
    vertexColor = b.x * tcColor[0] + b.y * tcColor[1] + b.z * tcColor[2];
    bool exact = refractedPath(x, warpedPosition, incidentDirection);
    gl_ClipDistance[0] = dot(clipPlane, vec4(x, 1.0));
#ifdef CHAIN_WARP
    // A vertex with no path through the chain is clipped away (its triangles up to the middle
    // of their edges towards vertices with one): drawn anywhere, it could hide what is seen.
    gl_ClipDistance[1] = exact ? 1.0 : -1.0;
#endif
    gl_Position = viewProjection * vec4(warpedPosition, 1.0);
}
)";

constexpr const char* kFragmentShader = R"(
struct Light {
    vec4 positionType;   // w: 0 directional, 1 point, 2 spot
    vec4 directionRange; // w: range, 0 for none
    vec4 colorIntensity;
    vec4 cone;           // cos(outer), cos(inner)
};
// Listed lights (LIGHT_SUM) are read from a uniform block, which llvmpipe loads once for all
// pixels; the loop over many reads a storage buffer. The same buffer, std140 = std430 here.
#ifdef LIGHT_SUM
layout(std140, binding = 0) uniform Lights { Light lights[LIGHT_COUNT]; };
#else
layout(std430, binding = 0) readonly buffer Lights { Light lights[]; };
#endif
// The paper's grid mapping: for the reflection (0) and refraction (1) image, the grid's
// rectangle in the portal's plane and (N + 1)² texture coordinates at its corners.
struct GridFrame {
    vec4 origin;
    vec4 u;
    vec4 v;
};
layout(std430, binding = 1) readonly buffer Grid {
    GridFrame gridFrames[2];
    vec2 gridCoords[];
};

// The program is made for one shading (SHADING: 0 L = B, 1 lit, 2 mirror, 3 glass), with or
// without a base colour texture (TEXTURED), world points (WRITE_POINTS) and the grid mapping
// (GRID_MAPPING): llvmpipe runs every branch of a shader for every pixel, masked, so work a
// material does not need is compiled out, not skipped at run time.
layout(location = 4) uniform vec4 baseColorFactor;
layout(location = 6) uniform vec3 ambient;
layout(location = 7) uniform int lightCount;
layout(location = 8) uniform bool doubleSided;
layout(location = 9) uniform mat4 reflectionMatrix;   // world to the reflection view's clip
layout(location = 10) uniform mat4 refractionMatrix;
layout(location = 11) uniform bool hasReflection;
layout(location = 12) uniform bool hasRefraction;
layout(location = 13) uniform vec3 facingNormal;      // the portal's normal, towards the eye
layout(location = 14) uniform float nNear;
layout(location = 15) uniform float nFar;
layout(location = 16) uniform float transmission;
layout(location = 17) uniform int fresnelMode;        // 0 Schlick, 1 exact, 2 none
layout(location = 18) uniform vec3 eyePosition;       // the view's (virtual) eye, world space
layout(location = 20) uniform int gridSize;           // N of the grid mapping
// Bit 0 (reflection), bit 1 (refraction): the child sees from this view's eye through a warp
// (vertex mode), so its image is sampled where this point is drawn, not where it is.
layout(location = 22) uniform int warpedLookup;
// A warped view inside a (convex) volume draws only what lies inside it: what lies beyond its
// faces is seen through them, in their children. Without this the warp's chords would let
// surfaces a millimetre outside a face (a pool's tiles) poke through it. Planes outwards,
// moved out by the clip offset. Only in the warp program (WARPED_VIEW), so that the forward
// program keeps no discard.
#ifdef WARPED_VIEW
layout(location = 35) uniform int volumePlaneCount;
layout(location = 36) uniform vec4 volumePlanes[32];
#endif
layout(binding = 0) uniform sampler2D baseColorTexture;
layout(binding = 1) uniform sampler2D reflectionImage;
layout(binding = 2) uniform sampler2D refractionImage;
layout(binding = 3) uniform sampler2D reflectionPoints;
layout(binding = 4) uniform sampler2D refractionPoints;
in vec3 worldPosition;
in vec3 worldNormal;
in vec2 texCoord;
in vec4 vertexColor;
in vec3 warpedPosition;
in vec3 incidentDirection;
layout(location = 0) out vec4 fragColor;
#if WRITE_POINTS
// With RenderSettings::writePoints: xyz the world point the pixel's primary path ends on; w
// the flags kHasPoint (1) and kThroughPortal (2).
layout(location = 1) out vec4 fragPoint;
#endif

// One light's irradiance at this point on the normal n; `type` 0 directional, 1 point, 2 spot.
vec3 lightIrradiance(Light light, int type, vec3 n) {
    vec3 toLight;
    vec3 e = light.colorIntensity.rgb * light.colorIntensity.w;
    if (type == 0) {
        toLight = -light.directionRange.xyz;
    } else {
        vec3 d = light.positionType.xyz - worldPosition;
        float distance = length(d);
        float range = light.directionRange.w;
        if (range > 0.0 && distance > range)
            return vec3(0.0);
        toLight = d / distance;
        e /= distance * distance;
        if (type == 2) {
            // KHR_lights_punctual's cone falloff between the outer and inner angles.
            float cd = dot(light.directionRange.xyz, -toLight);
            float t = clamp((cd - light.cone.x) / max(light.cone.y - light.cone.x, 1e-4),
                            0.0, 1.0);
            e *= t * t;
        }
    }
    return max(dot(n, toLight), 0.0) * e;
}

// The scene's lights, each with its type known when compiling (LIGHT_SUM, made by the
// renderer: "sum += lightIrradiance(lights[0], 1, n);" a light), so that every pixel runs only
// its lights' own formulas; more than kMaxListedLights: a loop over them all.
vec3 irradiance(vec3 n) {
    vec3 sum = vec3(0.0);
#ifdef LIGHT_SUM
    LIGHT_SUM
#else
    for (int i = 0; i < lightCount; ++i)
        sum += lightIrradiance(lights[i], int(lights[i].positionType.w), n);
#endif
    return sum;
}

// Where this fragment's point lands in a portal image: exactly (projective) or by the paper's
// linear interpolation of texture coordinates over an N × N grid.
vec2 portalCoord(mat4 toClip, int gridSet) {
#if !GRID_MAPPING
    vec3 x = ((warpedLookup >> gridSet) & 1) != 0 ? warpedPosition : worldPosition;
    vec4 clip = toClip * vec4(x, 1.0);
    return 0.5 * clip.xy / clip.w + 0.5;
#else
    vec3 d = worldPosition - gridFrames[gridSet].origin.xyz;
    vec3 u = gridFrames[gridSet].u.xyz;
    vec3 v = gridFrames[gridSet].v.xyz;
    vec2 ab = clamp(vec2(dot(d, u) / dot(u, u), dot(d, v) / dot(v, v)), 0.0, 1.0) *
              float(gridSize);
    ivec2 cell = min(ivec2(ab), ivec2(gridSize - 1));
    vec2 f = ab - vec2(cell);
    int row = gridSize + 1;
    int base = gridSet * row * row + cell.y * row + cell.x;
    vec2 c00 = gridCoords[base], c10 = gridCoords[base + 1];
    vec2 c01 = gridCoords[base + row], c11 = gridCoords[base + row + 1];
    // Each cell is two triangles, (00, 10, 11) and (00, 11, 01), interpolated linearly.
    if (f.x >= f.y)
        return c00 + f.x * (c10 - c00) + f.y * (c11 - c10);
    return c00 + f.y * (c01 - c00) + f.x * (c11 - c01);
#endif
}

// FADE: a layer whose image changed source (a kept image giving way to a fresh one) mixes in
// the one it showed before, by weights that fall from 1 to 0 over the fade's time.
layout(location = 74) uniform mat4 previousReflectionMatrix;
layout(location = 75) uniform mat4 previousRefractionMatrix;
layout(location = 76) uniform vec2 previousWeights; // reflection, refraction
layout(binding = 5) uniform sampler2D previousReflection;
layout(binding = 6) uniform sampler2D previousRefraction;

// What a layer's view shows at this point; black where there is none (a path that stopped sees
// black).
vec3 layerColour(bool present, sampler2D image, mat4 toClip, int set, sampler2D previous,
                 mat4 previousToClip, float previousWeight) {
    vec3 c = present ? texture(image, portalCoord(toClip, set)).rgb : vec3(0.0);
#if FADE
    if (previousWeight > 0.0)
        c = mix(c, texture(previous, portalCoord(previousToClip, set)).rgb, previousWeight);
#endif
    return c;
}

vec3 reflection() {
    return layerColour(hasReflection, reflectionImage, reflectionMatrix, 0, previousReflection,
                       previousReflectionMatrix, previousWeights.x);
}

vec3 refraction() {
    return layerColour(hasRefraction, refractionImage, refractionMatrix, 1, previousRefraction,
                       previousRefractionMatrix, previousWeights.y);
}

// The point a child view shows where this fragment samples it (the texel, unfiltered: a blend
// of points across a silhouette would be a point on no surface), marked as seen through a
// portal.
vec4 childPoint(sampler2D points, bool present, mat4 toClip, int gridSet) {
    if (!present)
        return vec4(0.0, 0.0, 0.0, 2.0);
    ivec2 size = textureSize(points, 0);
    ivec2 texel = clamp(ivec2(portalCoord(toClip, gridSet) * vec2(size)), ivec2(0), size - 1);
    vec4 p = texelFetch(points, texel, 0);
    return vec4(p.xyz, mod(p.w, 2.0) + 2.0);
}

float fresnel(float cos1) {
    float eta = nNear / nFar;
    float k = 1.0 - eta * eta * (1.0 - cos1 * cos1);
    if (k < 0.0)
        return 1.0;  // total internal reflection
    float cos2 = sqrt(k);
    if (fresnelMode == 2)
        return 0.0;
    if (fresnelMode == 1) {
        float rs = (nNear * cos1 - nFar * cos2) / (nNear * cos1 + nFar * cos2);
        float rp = (nFar * cos1 - nNear * cos2) / (nFar * cos1 + nNear * cos2);
        return 0.5 * (rs * rs + rp * rp);
    }
    float c = nNear <= nFar ? cos1 : cos2;  // Schlick's cosine on the less dense side
    float f0 = (nNear - nFar) / (nNear + nFar);
    f0 *= f0;
    return f0 + (1.0 - f0) * pow(1.0 - clamp(c, 0.0, 1.0), 5.0);
}

void main() {
    vec4 base = baseColorFactor * vertexColor;
#if TEXTURED
    base *= texture(baseColorTexture, texCoord);
#endif
#ifdef WARPED_VIEW
    for (int i = 0; i < volumePlaneCount; ++i)
        if (dot(volumePlanes[i], vec4(worldPosition, 1.0)) > 0.0)
            discard;
#endif
#if SHADING == 0
    vec3 color = base.rgb;
#elif SHADING == 1
    vec3 n = normalize(worldNormal);
    if (doubleSided && !gl_FrontFacing)
        n = -n;
    vec3 color = base.rgb * (ambient + irradiance(n));
#elif SHADING == 2
    vec3 color = baseColorFactor.rgb * reflection();
#else
    // Clear glass (t = 1) has no lit term: its lights are not worth evaluating.
    vec3 lit = transmission < 1.0 ? base.rgb * (ambient + irradiance(facingNormal))
                                  : vec3(0.0);
    float cos1 = abs(dot(normalize(incidentDirection), facingNormal));
    float f = fresnel(cos1);
    vec3 reflected = reflection();
    vec3 refracted = refraction();
    vec3 color = (1.0 - transmission) * lit +
                 transmission * (f * reflected + (1.0 - f) * baseColorFactor.rgb * refracted);
#endif
    fragColor = vec4(color, 1.0);
#if WRITE_POINTS && SHADING == 2
    fragPoint = childPoint(reflectionPoints, hasReflection, reflectionMatrix, 0);
#elif WRITE_POINTS && SHADING == 3
    // Without a refraction view (total internal reflection): the reflection's point.
    fragPoint = hasRefraction
        ? childPoint(refractionPoints, true, refractionMatrix, 1)
        : childPoint(reflectionPoints, hasReflection, reflectionMatrix, 0);
#elif WRITE_POINTS
    fragPoint = vec4(worldPosition, 1.0);
#endif
}
)";

enum Location {
    kModel = 0,
    kViewProjection = 1,
    kNormalMatrix = 2,
    kBaseColor = 4,
    kAmbient = 6,
    kLightCount = 7,
    kDoubleSided = 8,
    kReflectionMatrix = 9,
    kRefractionMatrix = 10,
    kHasReflection = 11,
    kHasRefraction = 12,
    kFacingNormal = 13,
    kNNear = 14,
    kNFar = 15,
    kTransmission = 16,
    kFresnelMode = 17,
    kEyePosition = 18,
    kClipPlane = 19,
    kGridSize = 20,
    kWarpedLookup = 22,
    kViewportSize = 23,
    kWarpCount = 24,
    kWarpNormal = 25,
    kWarpOffsets = 26, // 26 to 29
    kWarpIndices = 30, // 30 to 34
    kVolumePlaneCount = 35,
    kVolumePlanes = 36, // 36 to 67
    kWarpParallel = 68,
    kWarpNormals = 69, // 69 to 72
    kWarpReflections = 73,
    kPreviousReflectionMatrix = 74,
    kPreviousRefractionMatrix = 75,
    kPreviousWeights = 76,
};
constexpr int kMaxVolumePlanes = 32;

enum Shading { kBaseColour = 0, kLit = 1, kMirror = 2, kGlass = 3 };

// What a program is made for: how its view places geometry (as it is, or tessellated and
// warped by vertex mode through parallel planes or a chain) and what its fragment stage
// computes. Each is compiled once, when a frame first needs it.
struct ProgramKey {
    enum Geometry { kForward, kWarp, kChain } geometry = kForward;
    Shading shading = kBaseColour;
    bool textured = false; // samples the base colour texture
    bool points = false;   // writes world points (RenderSettings::writePoints)
    bool grid = false;     // the paper's grid mapping (Mapping::Kind::Grid)
    bool fade = false;     // mirrors and glass: mixes in a previous image (FADE)
    auto operator<=>(const ProgramKey&) const = default;
};

ProgramKey::Geometry geometryOf(const View& view) {
    if (view.warp.count == 0)
        return ProgramKey::kForward;
    return view.warp.parallel ? ProgramKey::kWarp : ProgramKey::kChain;
}

// Scenes with more lights than this loop over them in the shader instead of listing them.
constexpr size_t kMaxListedLights = 64;

// The fragment stage's LIGHT_SUM: every light of the scene with its type as a constant.
std::string lightSum(const Scene& scene) {
    if (scene.lights.size() > kMaxListedLights)
        return {};
    if (scene.lights.empty())
        return "#define LIGHT_COUNT 1\n#define LIGHT_SUM\n"; // one unused light keeps it valid
    std::string sum =
        "#define LIGHT_COUNT " + std::to_string(scene.lights.size()) + "\n#define LIGHT_SUM";
    for (size_t i = 0; i < scene.lights.size(); ++i) {
        const LightType type = scene.lights[i].type;
        const int code = type == LightType::Directional ? 0 : type == LightType::Point ? 1 : 2;
        sum += " sum += lightIrradiance(lights[" + std::to_string(i) + "], " +
               std::to_string(code) + ", n);";
    }
    return sum + "\n";
}

Result<gl::Program> buildProgram(const ProgramKey& key, const std::string& lights) {
    std::string defines = "#version 450 core\n#define SHADING " + std::to_string(key.shading) +
                          "\n#define TEXTURED " + std::to_string(key.textured ? 1 : 0) +
                          "\n#define WRITE_POINTS " + std::to_string(key.points ? 1 : 0) +
                          "\n#define GRID_MAPPING " + std::to_string(key.grid ? 1 : 0) +
                          "\n#define FADE " + std::to_string(key.fade ? 1 : 0) + "\n" + lights;
    std::string name = "shader (shading " + std::to_string(key.shading) + ")";
    if (key.geometry == ProgramKey::kForward)
        return gl::linkProgram("forward " + name, kVertexShader, defines + kFragmentShader);
    const std::string fragment = defines + "#define WARPED_VIEW\n" + kFragmentShader;
    std::string warpHeader = "#version 450 core\n";
    if (key.geometry == ProgramKey::kChain)
        warpHeader += "#define CHAIN_WARP\n";
    return gl::linkProgram(
        (key.geometry == ProgramKey::kChain ? "chain vertex-mode " : "vertex-mode ") + name,
        kWarpVertexShader, warpHeader + kWarpFunctions + kWarpControlShader,
        warpHeader + kWarpFunctions + kWarpEvaluationShader, fragment);
}

// Both colour attachments of a target with world points: colour, then points.
constexpr GLenum kColourAndPoints[2] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1};

// Where a frame is drawn: linear half-float colour, so that sRGB encoding happens once, on
// read-back (half a float's bandwidth: 14.2 against 17.5 ms for the peer room's frame on
// llvmpipe; its 11 significant bits move about 1.5% of 8-bit codes by one against 32-bit
// floats); with MSAA, a multisampled target resolved into a single-sampled one. With points, a
// second attachment takes each pixel's world point and flags (fragPoint, 32-bit: metres).
constexpr GLenum kFrameColourFormat = GL_RGBA16F;
struct FrameTarget {
    int width = 0, height = 0, samples = 0;
    bool withPoints = false;
    gl::Framebuffer framebuffer{gl::NoCreate};
    gl::Renderbuffer colour{gl::NoCreate};
    gl::Renderbuffer depth{gl::NoCreate};
    gl::Renderbuffer points{gl::NoCreate};
    gl::Framebuffer resolved{gl::NoCreate};
    gl::Renderbuffer resolvedColour{gl::NoCreate};

    Status resize(int w, int h, int s, bool p) {
        if (w == width && h == height && s == samples && p == withPoints)
            return {};
        width = w;
        height = h;
        samples = s;
        withPoints = p;
        framebuffer = gl::Framebuffer();
        colour = gl::Renderbuffer();
        depth = gl::Renderbuffer();
        glNamedRenderbufferStorageMultisample(colour.id(), s, kFrameColourFormat, w, h);
        glNamedRenderbufferStorageMultisample(depth.id(), s, GL_DEPTH_COMPONENT32F, w, h);
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                       colour.id());
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                       depth.id());
        points = gl::Renderbuffer(gl::NoCreate);
        if (p) {
            points = gl::Renderbuffer();
            glNamedRenderbufferStorage(points.id(), GL_RGBA32F, w, h);
            glNamedFramebufferRenderbuffer(framebuffer.id(), GL_COLOR_ATTACHMENT1, GL_RENDERBUFFER,
                                           points.id());
            glNamedFramebufferDrawBuffers(framebuffer.id(), 2, kColourAndPoints);
        }
        if (Status complete = gl::checkFramebuffer(framebuffer, "frame target"); !complete)
            return complete;
        if (s > 0) {
            resolved = gl::Framebuffer();
            resolvedColour = gl::Renderbuffer();
            glNamedRenderbufferStorage(resolvedColour.id(), kFrameColourFormat, w, h);
            glNamedFramebufferRenderbuffer(resolved.id(), GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER,
                                           resolvedColour.id());
            return gl::checkFramebuffer(resolved, "resolved frame target");
        }
        resolved = gl::Framebuffer(gl::NoCreate);
        return {};
    }
    GLuint readFramebuffer() const { return samples > 0 ? resolved.id() : framebuffer.id(); }
};

// A portal view's image: half-float colour (sampled, linear filtering, clamped) and depth;
// with points, a float texture of world points and flags (sampled texel by texel).
struct PortalTarget {
    int width = 0, height = 0;
    bool withPoints = false;
    gl::Texture colour{GL_TEXTURE_2D};
    gl::Renderbuffer depth;
    gl::Framebuffer framebuffer;
    gl::Texture points{gl::NoCreate};
    std::uint64_t lastUsed = 0; // the pool's frame count when it was last acquired

    PortalTarget(int w, int h, bool p) : width(w), height(h), withPoints(p) {
        glTextureStorage2D(colour.id(), 1, GL_RGBA16F, w, h);
        glTextureParameteri(colour.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
        glTextureParameteri(colour.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
        glTextureParameteri(colour.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
        glTextureParameteri(colour.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
        glNamedRenderbufferStorage(depth.id(), GL_DEPTH_COMPONENT32F, w, h);
        glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, colour.id(), 0);
        glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER,
                                       depth.id());
        if (withPoints) {
            points = gl::Texture(GL_TEXTURE_2D);
            glTextureStorage2D(points.id(), 1, GL_RGBA32F, w, h);
            glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT1, points.id(), 0);
            glNamedFramebufferDrawBuffers(framebuffer.id(), 2, kColourAndPoints);
        }
    }
};

// Targets are reused across views and frames, keyed by size and attachments: a view's target
// is held from its drawing until its parent has sampled it. Adaptive sizes change as the
// camera moves: a free target not used for kKeptFrames frames is deleted.
class TargetPool {
public:
    Result<PortalTarget*> acquire(int width, int height, bool withPoints) {
        std::vector<std::unique_ptr<PortalTarget>>& free = free_[{width, height, withPoints}];
        if (free.empty()) {
            auto target = std::make_unique<PortalTarget>(width, height, withPoints);
            if (Status complete = gl::checkFramebuffer(target->framebuffer, "portal target");
                !complete)
                return complete.error();
            free.push_back(std::move(target));
        }
        PortalTarget* target = free.back().get();
        target->lastUsed = frame_;
        inUse_.push_back(std::move(free.back()));
        free.pop_back();
        return target;
    }
    void release(PortalTarget* target) { adopt(take(target)); }
    // Hands a target in use over to the caller (the image cache), out of the pool for good.
    std::unique_ptr<PortalTarget> take(PortalTarget* target) {
        const auto it = std::find_if(inUse_.begin(), inUse_.end(),
                                     [&](const auto& t) { return t.get() == target; });
        if (it == inUse_.end())
            return nullptr;
        std::unique_ptr<PortalTarget> taken = std::move(*it);
        inUse_.erase(it);
        return taken;
    }
    // Takes a target back (given back, or one the image cache no longer keeps), free for use.
    void adopt(std::unique_ptr<PortalTarget> target) {
        if (!target)
            return;
        target->lastUsed = frame_;
        auto& free = free_[{target->width, target->height, target->withPoints}];
        free.push_back(std::move(target));
    }
    // Called once a frame: deletes the targets that have been free for kKeptFrames frames.
    void endFrame() {
        ++frame_;
        for (auto it = free_.begin(); it != free_.end();) {
            std::erase_if(it->second,
                          [&](const auto& t) { return t->lastUsed + kKeptFrames < frame_; });
            it = it->second.empty() ? free_.erase(it) : std::next(it);
        }
    }

private:
    static constexpr std::uint64_t kKeptFrames = 8;
    std::map<std::tuple<int, int, bool>, std::vector<std::unique_ptr<PortalTarget>>> free_;
    std::vector<std::unique_ptr<PortalTarget>> inUse_;
    std::uint64_t frame_ = 0;
};

// A portal view's image as its parent samples it: the target, the view-projection it was
// drawn with (a kept image's own, not the view's now), and whether it sees from the parent's
// eye through a warp (vertex mode), so that it is sampled where the parent draws a point.
struct ChildImage {
    const PortalTarget* target = nullptr;
    glm::mat4 viewProjection{1.0f};
    bool warped = false;
    std::uint64_t kept = 0; // the image cache's entry shown, 0 for an image drawn this frame
    // Fading from the image shown before (RenderSettings::fadeSeconds): it, its camera, and
    // its weight, 0 for none.
    const PortalTarget* previous = nullptr;
    glm::mat4 previousViewProjection{1.0f};
    float previousWeight = 0.0f;
};
// A view's child images by (portal draw, layer: 0 reflection, 1 refraction).
using ChildImages = std::map<std::pair<size_t, int>, ChildImage>;

// Whether a portal drawn with no view for `stop` shows its latest kept image: a path cut by a
// limit (instead of SCENES.md's black) or a portal out of range, as the settings say.
bool showsLatestImage(StopReason stop, const RenderSettings& settings) {
    const bool cut = stop == StopReason::DepthLimit || stop == StopReason::Budget ||
                     stop == StopReason::PixelBudget;
    return (cut && settings.cutFallback == RenderSettings::CutFallback::LatestImage) ||
           (stop == StopReason::OutOfRange &&
            settings.rangeFallback == RenderSettings::RangeFallback::LatestImage);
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

LinearImage readTexture(const gl::Texture& texture, int width, int height) {
    LinearImage image{width, height, std::vector<float>(static_cast<size_t>(width) * height * 4)};
    glGetTextureImage(texture.id(), 0, GL_RGBA, GL_FLOAT,
                      static_cast<GLsizei>(image.rgba.size() * sizeof(float)), image.rgba.data());
    flipRows(image);
    return image;
}

} // namespace

struct Renderer::Impl {
    const Scene& scene;
    GpuScene gpu;
    struct CompiledProgram {
        gl::Program program;
        unsigned viewSerial = 0; // the view whose uniforms it holds (Impl::viewSerial)
    };
    std::map<ProgramKey, CompiledProgram> programs;
    // What the scene's materials need of the fragment stage: (shading, textured) pairs; its
    // lights as the fragment stage lists them; whether any portal has a range of its own.
    std::vector<std::pair<Shading, bool>> materialVariants;
    const std::string listedLights;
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
    GLuint currentProgram = 0;
    FrameTarget target;
    TargetPool pool;
    gl::Buffer grid{gl::NoCreate};
    std::vector<std::vector<size_t>> gridOffsets; // [view][portal draw] byte offset in `grid`
    size_t gridBytesPerDraw = 0;
    std::vector<ViewImage> viewImages;
    // Per instance, made once: world bounds, the normal matrix, and whether its transform
    // mirrors (turns counter-clockwise faces clockwise).
    struct InstanceFrame {
        Bounds bounds;
        glm::mat3 normalMatrix;
        bool mirrors = false;
    };
    std::vector<InstanceFrame> instanceFrames; // [Scene::instances index]
    float volumeTolerance = 0.0f; // m; as far as a volume's faces are moved out (clip offset)
    int maxSamples = 0;
    int maxSize = 0;
    int maxTextureSize = 0;

    Impl(const Scene& s, GpuScene g)
        : scene(s), gpu(std::move(g)), listedLights(lightSum(s)),
          portalRanges(std::any_of(s.instances.begin(), s.instances.end(),
                                   [](const Instance& i) { return i.portalSettings.range; })) {
        for (const Mesh& mesh : scene.meshes)
            for (const Primitive& primitive : mesh.primitives) {
                const Material& m = scene.materials[primitive.material];
                const Shading shading = m.kind == MaterialKind::Mirror  ? kMirror
                                        : m.kind == MaterialKind::Glass ? kGlass
                                        : m.kind == MaterialKind::Lit   ? kLit
                                                                        : kBaseColour;
                const std::pair<Shading, bool> variant{shading, textured(m, shading)};
                if (std::find(materialVariants.begin(), materialVariants.end(), variant) ==
                    materialVariants.end())
                    materialVariants.push_back(variant);
            }
    }

    // A mirror shows its reflection tinted by the factor alone; the others modulate by the
    // texture where the material has one.
    static bool textured(const Material& material, Shading shading) {
        return shading != kMirror && material.baseColorTexture >= 0;
    }

    // Compiles the programs the frame's views need that are not made yet.
    Status preparePrograms(const ViewTree& tree) {
        bool geometries[3] = {false, false, false};
        for (const View& v : tree.views)
            geometries[geometryOf(v)] = true;
        for (int g = 0; g < 3; ++g) {
            if (!geometries[g])
                continue;
            for (const auto& [shading, withTexture] : materialVariants)
                for (const bool fading : {false, true}) {
                    const ProgramKey key{static_cast<ProgramKey::Geometry>(g),
                                         shading,
                                         withTexture,
                                         framePoints,
                                         frameGrid,
                                         fading};
                    if (programs.contains(key) ||
                        (fading && (!frameFades || (shading != kMirror && shading != kGlass))))
                        continue;
                    Result<gl::Program> built = buildProgram(key, listedLights);
                    if (!built)
                        return built.error();
                    const GLuint id = built->id();
                    glProgramUniform3fv(id, kAmbient, 1, glm::value_ptr(scene.settings.ambient));
                    glProgramUniform1i(id, kLightCount, gpu.lightCount);
                    programs.emplace(key, CompiledProgram{std::move(built).value()});
                }
        }
        return {};
    }

    // Makes the program for `shading` current in the view being drawn, with the view's
    // uniforms. False (nothing to draw with) only if preparePrograms was not called.
    bool useProgram(Shading shading, bool withTexture, bool fading = false) {
        const auto found = programs.find(
            ProgramKey{geometry, shading, withTexture, framePoints, frameGrid, fading});
        if (found == programs.end())
            return false;
        CompiledProgram& compiled = found->second;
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

    // The paper's grid for every portal drawn this frame, in one buffer made for the frame:
    // for each draw, the grid rectangles of its reflection and refraction views and the
    // texture coordinates of their images at the (N + 1)² corners of each grid. Each draw gets
    // a range of its own, so no draw's data is rewritten while an earlier draw may still read
    // it (llvmpipe was seen to let queued draws read data updated after them).
    void uploadGrids(const ViewTree& tree, int n) {
        GLint alignment = 256;
        glGetIntegerv(GL_SHADER_STORAGE_BUFFER_OFFSET_ALIGNMENT, &alignment);
        std::vector<std::uint8_t> data;
        gridOffsets.assign(tree.views.size(), {});
        for (size_t viewIndex = 0; viewIndex < tree.views.size(); ++viewIndex)
            for (const PortalDraw& draw : tree.views[viewIndex].portals) {
                data.resize((data.size() + alignment - 1) / alignment * alignment);
                gridOffsets[viewIndex].push_back(data.size());
                // std430: two frames of three vec4, then the vec2 coordinates of both grids.
                std::vector<glm::vec4> frames;
                std::vector<glm::vec2> coords;
                for (int child : {draw.reflection, draw.refraction}) {
                    const View* v = child >= 0 ? &tree.views[child] : nullptr;
                    const glm::vec3 origin = v ? v->gridOrigin : glm::vec3(0.0f);
                    const glm::vec3 u = v ? v->gridU : glm::vec3(1.0f, 0.0f, 0.0f);
                    const glm::vec3 w = v ? v->gridV : glm::vec3(0.0f, 1.0f, 0.0f);
                    frames.insert(frames.end(), {glm::vec4(origin, 1.0f), glm::vec4(u, 0.0f),
                                                 glm::vec4(w, 0.0f)});
                    const glm::mat4 toClip = v ? v->projection * v->view : glm::mat4(1.0f);
                    // A vertex-mode child sees the grid point where this view draws it.
                    const View& self = tree.views[viewIndex];
                    const bool warped = v && v->warp.count > 0 && self.warp.count > 0;
                    for (int j = 0; j <= n; ++j)
                        for (int i = 0; i <= n; ++i) {
                            glm::vec3 x = origin + (static_cast<float>(i) / n) * u +
                                          (static_cast<float>(j) / n) * w;
                            if (warped)
                                x = refractedPath(self.warp, self.eye, x).warped;
                            const glm::vec4 clip = toClip * glm::vec4(x, 1.0f);
                            coords.push_back(0.5f * glm::vec2(clip) / clip.w + 0.5f);
                        }
                }
                const auto* f = reinterpret_cast<const std::uint8_t*>(frames.data());
                const auto* c = reinterpret_cast<const std::uint8_t*>(coords.data());
                data.insert(data.end(), f, f + frames.size() * sizeof(glm::vec4));
                data.insert(data.end(), c, c + coords.size() * sizeof(glm::vec2));
            }
        gridBytesPerDraw = 6 * sizeof(glm::vec4) + 2 * (n + 1) * (n + 1) * sizeof(glm::vec2);
        grid = gl::Buffer();
        if (!data.empty())
            glNamedBufferStorage(grid.id(), static_cast<GLsizeiptr>(data.size()), data.data(), 0);
    }

    // Starts drawing `v`: the state every draw of the view shares; each program gets the
    // view's uniforms when it first draws in it.
    void setView(const View& v) {
        view = &v;
        ++viewSerial;
        glViewport(0, 0, v.width, v.height);
        geometry = geometryOf(v);
        warped = geometry != ProgramKey::kForward;
        primitives = warped ? GL_PATCHES : GL_TRIANGLES;
        if (geometry == ProgramKey::kChain)
            glEnable(GL_CLIP_DISTANCE1); // the evaluation stage's: vertices without a path
        else
            glDisable(GL_CLIP_DISTANCE1);
        if (warped)
            glPatchParameteri(GL_PATCH_VERTICES, 3);
        volumePlanes.clear();
        if (warped && v.volume >= 0)
            for (const Portal& portal : scene.portals)
                if (portal.volume && portal.instance == v.volume)
                    volumePlanes.emplace_back(portal.plane.normal,
                                              portal.plane.d - volumeTolerance);
        // More faces than the shader holds: none (the depth test alone, as other views).
        if (volumePlanes.size() > static_cast<size_t>(kMaxVolumePlanes))
            volumePlanes.clear();
    }

    // The view's own geometry: everything but mirrors and glass, nearest first so that the
    // depth test rejects hidden fragments before they are shaded.
    void drawGeometry(const ViewTree& tree, int index, FrameStats& stats) {
        const View& view = tree.views[index];
        // Only what can reach the view's image: inside its (narrowed) frustum and on the kept
        // side of its clip plane. A warped view's frustum holds where things are drawn, not
        // where they are: its clip plane culls, and the side planes by outsideWarped.
        std::vector<glm::vec4> planes = frustumPlanes(view.projection * view.view);
        std::vector<glm::vec4> sides;
        if (warped) {
            sides = warpCullingPlanes(view, planes);
            planes.clear();
        }
        planes.push_back(view.clipPlane);
        // Inside a glass volume (taken as convex) every ray leaves through one of its faces,
        // drawn first as portals: what lies wholly outside the volume is hidden behind them.
        const Bounds* volume = view.volume >= 0 ? &instanceFrames[view.volume].bounds : nullptr;
        std::vector<std::pair<float, size_t>> visible; // (distance from the eye, instance)
        for (size_t i = 0; i < scene.instances.size(); ++i) {
            const Bounds& box = instanceFrames[i].bounds;
            if (outside(box, planes) || outsideWarped(box, view, sides) ||
                (volume && !overlaps(box, *volume, volumeTolerance)))
                continue;
            // An instance around the eye (a room) is the backdrop: drawn last.
            const glm::vec3 nearest = glm::clamp(view.eye, box.min, box.max);
            const float distance = nearest == view.eye ? std::numeric_limits<float>::max()
                                                       : glm::distance(nearest, view.eye);
            visible.emplace_back(distance, i);
        }
        std::sort(visible.begin(), visible.end());
        for (const auto& [distance, i] : visible) {
            const Instance& instance = scene.instances[i];
            const Mesh& mesh = scene.meshes[instance.mesh];
            for (size_t p = 0; p < mesh.primitives.size(); ++p) {
                const Material& material = scene.materials[mesh.primitives[p].material];
                // Mirrors and glass are drawn portal by portal below.
                if (material.kind == MaterialKind::Mirror || material.kind == MaterialKind::Glass)
                    continue;
                if (!setMaterial(material, material.kind == MaterialKind::Lit ? kLit : kBaseColour))
                    continue;
                setInstance(static_cast<int>(i), view);
                const GpuPrimitive& gpuPrimitive = gpu.meshes[instance.mesh][p];
                glBindVertexArray(gpuPrimitive.vertexArray.id());
                glDrawElements(primitives, gpuPrimitive.indexCount, GL_UNSIGNED_INT, nullptr);
                stats.trianglesDrawn += static_cast<size_t>(gpuPrimitive.indexCount / 3);
                ++stats.drawCalls;
            }
        }
    }

    // The view's mirrors and glass, sampling the images of the children in `images` (a child
    // missing there is drawn as a path that sees black).
    void drawPortals(const ViewTree& tree, int index, const RenderSettings& settings,
                     const ChildImages& images, FrameStats& stats) {
        const View& view = tree.views[index];
        const FresnelMode fresnel = settings.fresnel.value_or(scene.settings.fresnel);
        const int fresnelMode = fresnel == FresnelMode::Schlick ? 0
                                : fresnel == FresnelMode::Exact ? 1
                                                                : 2;
        const bool grid = settings.mapping.kind == Mapping::Kind::Grid;
        for (size_t d = 0; d < view.portals.size(); ++d) {
            const PortalDraw& draw = view.portals[d];
            const Portal& portal = scene.portals[draw.portal];
            const Material& material = scene.materials[portal.material];
            // Glass out of range with no image to show (the transparent fallback, or no image
            // kept yet): not drawn, so that what lies behind it shows through, unbent.
            if (draw.stop == StopReason::OutOfRange && portal.kind == PortalKind::Glass &&
                !images.contains({d, 0}) && !images.contains({d, 1}))
                continue;
            const ChildImages::const_iterator layers[2] = {images.find({d, 0}),
                                                           images.find({d, 1})};
            const float previous[2] = {
                layers[0] != images.end() ? layers[0]->second.previousWeight : 0.0f,
                layers[1] != images.end() ? layers[1]->second.previousWeight : 0.0f};
            const bool fading = previous[0] > 0.0f || previous[1] > 0.0f;
            if (!setMaterial(material, portal.kind == PortalKind::Mirror ? kMirror : kGlass,
                             fading))
                continue;
            if (fading) {
                glUniform2f(kPreviousWeights, previous[0], previous[1]);
                for (int layer = 0; layer < 2; ++layer) {
                    if (previous[layer] <= 0.0f)
                        continue;
                    glUniformMatrix4fv(
                        layer == 0 ? kPreviousReflectionMatrix : kPreviousRefractionMatrix, 1,
                        GL_FALSE, glm::value_ptr(layers[layer]->second.previousViewProjection));
                    glBindTextureUnit(5 + layer, layers[layer]->second.previous->colour.id());
                }
            }
            setInstance(portal.instance, view);
            glUniform1i(kFresnelMode, fresnelMode);
            if (grid)
                glUniform1i(kGridSize, settings.mapping.gridSize);
            const float side = portal.plane.signedDistance(view.eye);
            const glm::vec3 facing = side >= 0.0f ? portal.plane.normal : -portal.plane.normal;
            glUniform3fv(kFacingNormal, 1, glm::value_ptr(facing));
            glUniform1f(kNNear, draw.nNear);
            glUniform1f(kNFar, draw.nFar);
            glUniform1f(kTransmission, material.transmission);
            // Glass is two-sided; a mirror's back is drawn too (black: it reflects nothing).
            glDisable(GL_CULL_FACE);
            glm::mat4 matrices[2] = {glm::mat4(1.0f), glm::mat4(1.0f)};
            int warpedLookup = 0;
            for (int layer = 0; layer < 2; ++layer) {
                const auto image = layers[layer];
                const bool present = image != images.end();
                glUniform1i(layer == 0 ? kHasReflection : kHasRefraction, present ? 1 : 0);
                if (!present)
                    continue;
                matrices[layer] = image->second.viewProjection;
                if (image->second.warped)
                    warpedLookup |= 1 << layer;
                glBindTextureUnit(1 + layer, image->second.target->colour.id());
                if (settings.writePoints)
                    glBindTextureUnit(3 + layer, image->second.target->points.id());
            }
            glUniform1i(kWarpedLookup, warpedLookup);
            glUniformMatrix4fv(kReflectionMatrix, 1, GL_FALSE, glm::value_ptr(matrices[0]));
            glUniformMatrix4fv(kRefractionMatrix, 1, GL_FALSE, glm::value_ptr(matrices[1]));
            const GpuPortal& gpuPortal = gpu.portals[draw.portal];
            if (grid)
                glBindBufferRange(GL_SHADER_STORAGE_BUFFER, 1, this->grid.id(),
                                  static_cast<GLintptr>(gridOffsets[index][d]),
                                  static_cast<GLsizeiptr>(gridBytesPerDraw));
            glBindVertexArray(gpuPortal.vertexArray.id());
            glDrawElements(primitives, gpuPortal.indexCount, GL_UNSIGNED_INT, nullptr);
            stats.trianglesDrawn += static_cast<size_t>(gpuPortal.indexCount / 3);
            ++stats.drawCalls;
        }
        glBindVertexArray(0);
    }

    // The current program's uniforms that every draw of `v` shares: its camera and clip
    // plane, and in a warped view its interfaces and the volume it keeps to.
    void uploadViewUniforms(const View& v) {
        const glm::mat4 viewProjection = v.projection * v.view;
        glUniformMatrix4fv(kViewProjection, 1, GL_FALSE, glm::value_ptr(viewProjection));
        glUniform4fv(kClipPlane, 1, glm::value_ptr(v.clipPlane));
        glUniform3fv(kEyePosition, 1, glm::value_ptr(v.eye));
        if (!warped)
            return;
        glUniform2f(kViewportSize, static_cast<float>(v.width), static_cast<float>(v.height));
        glUniform1i(kWarpCount, v.warp.count);
        glUniform3fv(kWarpNormal, 1, glm::value_ptr(v.warp.normal));
        glUniform1fv(kWarpOffsets, kMaxWarpInterfaces, v.warp.offsets);
        glUniform1fv(kWarpIndices, kMaxWarpInterfaces + 1, v.warp.indices);
        glUniform1i(kWarpParallel, v.warp.parallel ? 1 : 0);
        glUniform3fv(kWarpNormals, kMaxWarpInterfaces, glm::value_ptr(v.warp.normals[0]));
        glUniform1i(kWarpReflections, v.warp.reflections);
        glUniform1i(kVolumePlaneCount, static_cast<GLint>(volumePlanes.size()));
        if (!volumePlanes.empty())
            glUniform4fv(kVolumePlanes, static_cast<GLsizei>(volumePlanes.size()),
                         glm::value_ptr(volumePlanes[0]));
    }

    // A warped view's culling planes: the frustum's side planes (they pass through the eye)
    // that the eye's foot on the first interface lies outside of. A point X is drawn on the
    // ray from the eye through its path's entry point P1, and P1 lies on the first plane
    // between the eye's foot and X's projection onto it: where both are outside a side plane,
    // so is P1, and X is not seen.
    // Parallel planes only: through a chain of planes of their own, P1 need not lie there, and
    // only the clip plane culls.
    static std::vector<glm::vec4> warpCullingPlanes(const View& view,
                                                    const std::vector<glm::vec4>& frustum) {
        if (!view.warp.parallel)
            return {};
        const glm::vec3 n = view.warp.normal;
        const glm::vec3 foot = view.eye - n * (glm::dot(n, view.eye) + view.warp.offsets[0]);
        std::vector<glm::vec4> sides;
        for (int k = 0; k < 4; ++k)
            if (glm::dot(glm::vec3(frustum[k]), foot) + frustum[k].w < 0.0f)
                sides.push_back(frustum[k]);
        return sides;
    }

    // True when the box's projection onto the view's first interface lies wholly outside one
    // of the planes (see warpCullingPlanes).
    static bool outsideWarped(const Bounds& box, const View& view,
                              const std::vector<glm::vec4>& sides) {
        const glm::vec3 n = view.warp.normal;
        for (const glm::vec4& plane : sides) {
            bool all = true;
            for (int corner = 0; corner < 8 && all; ++corner) {
                const glm::vec3 c((corner & 1) ? box.max.x : box.min.x,
                                  (corner & 2) ? box.max.y : box.min.y,
                                  (corner & 4) ? box.max.z : box.min.z);
                const glm::vec3 projected = c - n * (glm::dot(n, c) + view.warp.offsets[0]);
                all = glm::dot(glm::vec3(plane), projected) + plane.w < 0.0f;
            }
            if (all)
                return true;
        }
        return false;
    }

    // True when the boxes, each grown by `margin`, share a point.
    static bool overlaps(const Bounds& a, const Bounds& b, float margin) {
        return glm::all(glm::lessThanEqual(a.min, b.max + margin)) &&
               glm::all(glm::lessThanEqual(b.min, a.max + margin));
    }

    // True when the box lies wholly on the negative side of one of the planes.
    static bool outside(const Bounds& box, const std::vector<glm::vec4>& planes) {
        for (const glm::vec4& plane : planes) {
            const glm::vec3 n(plane);
            const glm::vec3 farthest(n.x >= 0.0f ? box.max.x : box.min.x,
                                     n.y >= 0.0f ? box.max.y : box.min.y,
                                     n.z >= 0.0f ? box.max.z : box.min.z);
            if (glm::dot(n, farthest) + plane.w < 0.0f)
                return true;
        }
        return false;
    }

    void setInstance(int index, const View& view) {
        const InstanceFrame& frame = instanceFrames[index];
        glUniformMatrix4fv(kModel, 1, GL_FALSE, glm::value_ptr(scene.instances[index].world));
        glUniformMatrix3fv(kNormalMatrix, 1, GL_FALSE, glm::value_ptr(frame.normalMatrix));
        // A mirroring transform, of the instance or of the view, turns counter-clockwise faces
        // clockwise on screen.
        glFrontFace(frame.mirrors != view.mirrored ? GL_CW : GL_CCW);
    }

    // Makes the material's program current and sets its uniforms; false when there is none.
    bool setMaterial(const Material& material, Shading shading, bool fading = false) {
        const bool withTexture = textured(material, shading);
        if (!useProgram(shading, withTexture, fading))
            return false;
        const bool doubleSided = material.doubleSided || material.kind == MaterialKind::Glass;
        if (doubleSided)
            glDisable(GL_CULL_FACE);
        else
            glEnable(GL_CULL_FACE);
        glUniform4fv(kBaseColor, 1, glm::value_ptr(material.baseColorFactor));
        glUniform1i(kDoubleSided, doubleSided ? 1 : 0);
        if (withTexture) {
            const GpuTexture& texture = gpu.textures[material.baseColorTexture];
            glBindTextureUnit(0, texture.texture.id());
            glBindSampler(0, texture.sampler.id());
        }
        return true;
    }

    // One view into `framebuffer`: cleared, its geometry, then its portals with the images in
    // `images`; timed when profiling.
    void drawOneView(const ViewTree& tree, int index, GLuint framebuffer,
                     const RenderSettings& settings, const ChildImages& images, FrameStats& stats) {
        const View& view = tree.views[index];
        ViewTimestamps* timing = nullptr;
        if (settings.profile) {
            ViewProfile profile;
            profile.view = index;
            profile.parent = view.parent;
            profile.label = index == 0 ? std::string("root") : viewName(tree, index);
            profile.width = view.width;
            profile.height = view.height;
            profile.cpuBegin = millisecondsSinceFrameStart();
            pendingProfiles.push_back({profile, {timestamp(), 0, 0, 0}});
            timing = &pendingProfiles.back();
        }
        glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
        const glm::vec4 background(scene.settings.background, 1.0f);
        glClearNamedFramebufferfv(framebuffer, GL_COLOR, 0, glm::value_ptr(background));
        if (settings.writePoints) {
            const glm::vec4 nothing(0.0f); // no point, not through a portal
            glClearNamedFramebufferfv(framebuffer, GL_COLOR, 1, glm::value_ptr(nothing));
        }
        const float farDepth = 1.0f;
        glClearNamedFramebufferfv(framebuffer, GL_DEPTH, 0, &farDepth);
        setView(view);
        if (timing)
            timing->queries[1] = timestamp();
        // Portals first: a portal's pixels show only its images, so whatever lies behind it
        // is then rejected by the depth test instead of being shaded and covered.
        drawPortals(tree, index, settings, images, stats);
        if (timing)
            timing->queries[2] = timestamp();
        drawGeometry(tree, index, stats);
        if (timing) {
            timing->queries[3] = timestamp();
            timing->profile.cpuEnd = millisecondsSinceFrameStart();
        }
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
                v.height};
    }

    // A child image drawn this frame: its target, its view, and the layer that shows it (for
    // the fade's record once the image is kept; empty when images are not kept).
    struct DrawnChild {
        PortalTarget* target;
        int view;
        std::string layer;
    };

    // The image that stands for child `child` of a view: a kept one within the cache's bound,
    // else the child drawn now (its subtree first), recorded in `drawn`.
    Result<ChildImage> childImage(const ViewTree& tree, int child, const RenderSettings& settings,
                                  FrameStats& stats, std::vector<DrawnChild>& drawn) {
        const View& view = tree.views[static_cast<size_t>(child)];
        const bool warped = view.warp.count > 0;
        if (reuseImages)
            if (const auto* kept = imageCache.find(cacheView(tree, child),
                                                   settings.cacheMaxErrorPixels, frameNumber))
                return ChildImage{kept->image.get(), kept->view.viewProjection, warped, kept->id};
        Result<PortalTarget*> image = drawSubtree(tree, child, settings, stats);
        if (!image)
            return image.error();
        drawn.push_back({*image, child, {}});
        return ChildImage{*image, view.projection * view.view, warped};
    }

    // Draws the subtree under `index` children first; returns the view's own target (none for
    // the root, which draws into the frame target).
    Result<PortalTarget*> drawSubtree(const ViewTree& tree, int index,
                                      const RenderSettings& settings, FrameStats& stats) {
        const View& view = tree.views[static_cast<size_t>(index)];
        ChildImages images;
        std::vector<DrawnChild> drawn;
        for (size_t d = 0; d < view.portals.size(); ++d) {
            const PortalDraw& draw = view.portals[d];
            for (int layer = 0; layer < 2; ++layer) {
                const int child = layer == 0 ? draw.reflection : draw.refraction;
                if (child >= 0) {
                    Result<ChildImage> image = childImage(tree, child, settings, stats, drawn);
                    if (!image)
                        return image.error();
                    images[{d, layer}] = *image;
                } else if (keepImages && showsLatestImage(draw.stop, settings)) {
                    if (const auto* latest =
                            imageCache.latest(draw.portal, layer == 0, frameNumber))
                        images[{d, layer}] = ChildImage{
                            latest->image.get(), latest->view.viewProjection, false, latest->id};
                }
                if (keepImages) {
                    const std::string key = viewKeys[static_cast<size_t>(index)] + "|" +
                                            std::to_string(draw.portal) + (layer ? "t" : "r");
                    fade(key, images, {d, layer}, settings);
                    const auto image = images.find({d, layer});
                    if (image != images.end() && image->second.kept == 0)
                        drawn.back().layer = key;
                }
            }
        }
        PortalTarget* own = nullptr;
        GLuint framebuffer = target.framebuffer.id();
        if (index != 0) {
            Result<PortalTarget*> acquired =
                pool.acquire(view.width, view.height, settings.writePoints);
            if (!acquired)
                return acquired.error();
            own = *acquired;
            framebuffer = own->framebuffer.id();
        }
        drawOneView(tree, index, framebuffer, settings, images, stats);
        // Children drawn fresh: kept for later frames, or back to the pool.
        const auto budget = static_cast<std::size_t>(settings.cacheMemoryMiB * 1024.0 * 1024.0);
        for (const DrawnChild& child : drawn) {
            if (!keepImages) {
                pool.release(child.target);
                continue;
            }
            const std::size_t bytes = static_cast<std::size_t>(child.target->width) *
                                      static_cast<std::size_t>(child.target->height) *
                                      (child.target->withPoints ? 28 : 12);
            for (std::unique_ptr<PortalTarget>& evicted :
                 imageCache.insert(cacheView(tree, child.view), bytes, frameNumber,
                                   pool.take(child.target), budget))
                pool.adopt(std::move(evicted));
            if (!child.layer.empty())
                shown[child.layer].image = imageCache.lastId();
        }
        if (own && settings.keepViewImages)
            viewImages.push_back(
                {viewName(tree, index), readTexture(own->colour, view.width, view.height)});
        return own;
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
    // to show where a path is cut or a portal is out of range. Projective mapping only.
    bool keepsImages(const RenderSettings& s) const {
        const bool ranged = std::isfinite(s.portalRange) || portalRanges;
        return s.mapping.kind == Mapping::Kind::Projective &&
               (s.cache || s.cutFallback == RenderSettings::CutFallback::LatestImage ||
                (ranged && s.rangeFallback == RenderSettings::RangeFallback::LatestImage));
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
        const bool projective = s.mapping.kind == Mapping::Kind::Projective;
        reuseImages = s.cache && projective;
        keepImages = keepsImages(s);
        char signature[256];
        std::snprintf(signature, sizeof signature, "%d %d %d %d %d %d %d %g %g %d %d", s.width,
                      s.height, static_cast<int>(s.refraction), s.portalResolution.value_or(0),
                      s.maxDepth, s.fresnel ? static_cast<int>(*s.fresnel) : -1,
                      s.writePoints ? 1 : 0, static_cast<double>(s.portalTexelsPerPixel),
                      static_cast<double>(s.vertexMinWorth), s.warpReflections ? 1 : 0,
                      s.msaaSamples);
        if (!keepImages || cacheSignature != signature)
            imageCache.clear();
        cacheSignature = signature;
        viewKeys.assign(tree.views.size(), std::string());
        for (size_t i = 1; i < tree.views.size(); ++i) {
            const View& v = tree.views[i];
            viewKeys[i] = viewKeys[static_cast<size_t>(v.parent)] + "/" + std::to_string(v.portal) +
                          (v.kind == ViewKind::Reflection ? "r" : "t");
        }
    }

    // Checks the settings against this GL, sizes the frame target, plans the frame and sets
    // the state every view draws with.
    Result<ViewTree> beginFrame(const Camera& camera, const RenderSettings& settings,
                                FrameStats& stats) {
        frameStart = std::chrono::steady_clock::now();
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

        pendingProfiles.clear();
        timestampsUsed = 0;
        if (settings.profile) // both clocks read together: GPU timestamps onto the CPU's
            glGetInteger64v(GL_TIMESTAMP, &gpuFrameStart);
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
        glEnable(GL_DEPTH_TEST);
        glDepthFunc(GL_LESS);
        glEnable(GL_CLIP_DISTANCE0);
        framePoints = settings.writePoints;
        frameGrid = settings.mapping.kind == Mapping::Kind::Grid;
        frameFades = settings.fadeSeconds > 0.0f && keepsImages(settings);
        if (Status prepared = preparePrograms(tree); !prepared)
            return prepared.error();
        currentProgram = 0; // the host may have used programs of its own since
        glBindBufferBase(GL_SHADER_STORAGE_BUFFER, 0, gpu.lights.id());
        glBindBufferBase(GL_UNIFORM_BUFFER, 0, gpu.lights.id());
        if (settings.mapping.kind == Mapping::Kind::Grid)
            uploadGrids(tree, settings.mapping.gridSize);
        return tree;
    }

    // Profiling: GPU timestamps from queries reused frame after frame.
    struct ViewTimestamps {
        ViewProfile profile;
        size_t queries[4]; // indices in timestampQueries: begin, cleared, portals drawn, end
    };
    std::vector<gl::Query> timestampQueries;
    size_t timestampsUsed = 0;
    std::vector<ViewTimestamps> pendingProfiles;
    std::chrono::steady_clock::time_point frameStart;
    GLint64 gpuFrameStart = 0; // GPU clock at frameStart, nanoseconds
    double planMilliseconds = 0.0;
    double submitEnd = 0.0;

    size_t timestamp() {
        if (timestampsUsed == timestampQueries.size())
            timestampQueries.emplace_back(GL_TIMESTAMP);
        glQueryCounter(timestampQueries[timestampsUsed].id(), GL_TIMESTAMP);
        return timestampsUsed++;
    }

    double millisecondsSinceFrameStart() const {
        return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() -
                                                         frameStart)
            .count();
    }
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
    for (const Instance& instance : scene.instances) {
        Impl::InstanceFrame frame;
        for (const Primitive& primitive : scene.meshes[instance.mesh].primitives)
            for (const Vertex& v : primitive.vertices)
                frame.bounds.add(glm::vec3(instance.world * glm::vec4(v.position, 1.0f)));
        frame.normalMatrix = glm::transpose(glm::inverse(glm::mat3(instance.world)));
        frame.mirrors = glm::determinant(glm::mat3(instance.world)) < 0.0f;
        impl->instanceFrames.push_back(frame);
    }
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
    if (Result<PortalTarget*> drawn = r.drawSubtree(*tree, 0, settings, stats); !drawn)
        return drawn.error();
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
    r.submitEnd = r.millisecondsSinceFrameStart();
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
    if (index == 0) {
        r.drawOneView(*tree, 0, r.target.framebuffer.id(), settings, {}, stats);
    } else {
        const View& view = tree->views[index];
        Result<PortalTarget*> own = r.pool.acquire(view.width, view.height, settings.writePoints);
        if (!own)
            return own.error();
        r.drawOneView(*tree, index, (*own)->framebuffer.id(), settings, {}, stats);
        r.pool.release(*own);
    }
    if (std::string error = gl::takeGlErrors(); !error.empty())
        return Error{"rendering failed (" + error + ")"};
    return {};
}

FrameProfile Renderer::lastProfile() {
    Impl& r = *impl_;
    FrameProfile profile;
    profile.planMilliseconds = r.planMilliseconds;
    profile.submitEnd = r.submitEnd;
    auto gpuMilliseconds = [&](size_t query) {
        GLuint64 nanoseconds = 0;
        glGetQueryObjectui64v(r.timestampQueries[query].id(), GL_QUERY_RESULT, &nanoseconds);
        return (static_cast<double>(nanoseconds) - static_cast<double>(r.gpuFrameStart)) * 1e-6;
    };
    for (Impl::ViewTimestamps& pending : r.pendingProfiles) {
        ViewProfile view = pending.profile;
        view.gpuBegin = gpuMilliseconds(pending.queries[0]);
        view.gpuCleared = gpuMilliseconds(pending.queries[1]);
        view.gpuPortalsEnd = gpuMilliseconds(pending.queries[2]);
        view.gpuEnd = gpuMilliseconds(pending.queries[3]);
        profile.views.push_back(std::move(view));
    }
    return profile;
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
            out.points.xyz[i * 3 + c] =
                flags & 1 ? drawn.rgba[i * 4 + c] : std::numeric_limits<float>::quiet_NaN();
        const std::uint8_t mask = flags & 2 ? 255 : 0;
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

Camera framingCamera(const Scene& scene) {
    Camera camera;
    camera.name = "<framing>";
    camera.yfov = glm::radians(45.0f);
    const Bounds b = scene.bounds();
    const glm::vec3 centre = b.empty() ? glm::vec3(0.0f) : b.center();
    const float radius = b.empty() ? 1.0f : std::max(0.5f * b.extent(), 1e-3f);
    const float distance = radius / std::sin(0.5f * camera.yfov);
    camera.world = glm::translate(glm::mat4(1.0f), centre + glm::vec3(0.0f, 0.0f, distance));
    camera.znear = std::max(distance - radius, distance * 1e-3f) * 0.5f;
    camera.zfar = distance + 2.0f * radius;
    return camera;
}

} // namespace vitrum
