// refractedPath() of src/math/portal_math.cpp in single precision: the path from the eye to x
// through parallel planes, solved for q = tan θ in the layer of least index by safeguarded
// Newton steps (bisection when a step leaves the bracket); through a chain of planes of their
// own (warpParallel false), chainPath's Gauss-Newton on the path's point on the first plane.
// Called with warpCount >= 1 only (the program draws warped views only). Included by the
// tessellation stages, warp.tesc and warp.tese.
layout(location = VIEW_PROJECTION_LOCATION) uniform mat4 viewProjection;
layout(location = EYE_POSITION_LOCATION) uniform vec3 eyePosition;
layout(location = CLIP_PLANE_LOCATION) uniform vec4 clipPlane;
// The view's image size in final-image pixels (finalImageSize() of src/plan/view_tree.h): the
// tessellation's pixels.
layout(location = FINAL_IMAGE_SIZE_LOCATION) uniform vec2 finalImageSize;
layout(location = WARP_COUNT_LOCATION) uniform int warpCount;
layout(location = WARP_NORMAL_LOCATION) uniform vec3 warpNormal; // towards the eye
// Plane i: dot(warpNormal, x) + warpOffsets[i] = 0.
layout(location = WARP_OFFSETS_LOCATION) uniform float warpOffsets[MAX_WARP_INTERFACES];
// [0] the eye's medium, [i + 1] the medium beyond plane i.
layout(location = WARP_INDICES_LOCATION) uniform float warpIndices[MAX_WARP_INTERFACES + 1];
// False: plane i's normal is warpNormals[i].
layout(location = WARP_PARALLEL_LOCATION) uniform bool warpParallel;
layout(location = WARP_NORMALS_LOCATION) uniform vec3 warpNormals[MAX_WARP_INTERFACES];
layout(location = WARP_REFLECTIONS_LOCATION) uniform int warpReflections; // bit k: plane k reflects
// WarpInterfaces::start: a chain's second guess at where a path meets the first plane.
layout(location = WARP_START_LOCATION) uniform vec3 warpStart;
layout(location = WARP_HAS_START_LOCATION) uniform bool warpHasStart;

// The parallel solver through the first `crossed` planes; `entry` on the first one.
void solvePath(vec3 x, int crossed, out vec3 warped, out vec3 direction, out vec3 entry) {
    vec3 n = warpNormal;
    vec3 v = x - eyePosition;
    vec3 horizontal = v - n * dot(n, v);
    float distance = length(horizontal);
    vec3 u = distance > 0.0 ? horizontal / distance : vec3(0.0);
    float h[MAX_WARP_INTERFACES + 1];
    float index[MAX_WARP_INTERFACES + 1];
    float t[MAX_WARP_INTERFACES + 1];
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
    if (length(slope) > MAX_WARP_SLOPE)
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
    bool started = chainResidual(x, foot, axisU, axisV, q, r, d, len);
    if (!started && warpHasStart) {
        q = vec2(dot(warpStart - foot, axisU), dot(warpStart - foot, axisV));
        started = chainResidual(x, foot, axisU, axisV, q, r, d, len);
    }
    if (!started) {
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
    if (error > CHAIN_TOLERANCE * scale)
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
    if (length(slope) > MAX_WARP_SLOPE)
        return solveAny(x, warped, direction);
    warped = foot + front * slope;
    return exact;
}

vec3 warp(vec3 x) {
    vec3 warped, direction;
    bool unused = refractedPath(x, warped, direction);
    return warped;
}
