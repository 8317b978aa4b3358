// refractedPath() of src/math/portal_math.cpp in single precision: the path from the eye to x
// through parallel planes, solved for q = tan θ in the layer of least index by safeguarded
// Newton steps (bisection when a step leaves the bracket); through a chain of planes of their
// own (warpParallel false), chainPath's Gauss-Newton on the path's point on the first plane,
// or where the chain unfolds parallel across its reflecting plane, the same 1-D solver through
// the unfolded stack.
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
// unfoldedChain() of src/math/portal_math.h: a chain with one reflecting plane whose refracting
// planes unfold parallel, solved as their stack; 0 planes for other chains. The stack's
// planes have warpNormal; its first plane and medium are the chain's.
layout(location = WARP_UNFOLDED_COUNT_LOCATION) uniform int warpUnfoldedCount;
layout(location = WARP_UNFOLDED_OFFSETS_LOCATION) uniform float warpUnfoldedOffsets[MAX_WARP_INTERFACES];
layout(location = WARP_UNFOLDED_INDICES_LOCATION) uniform float warpUnfoldedIndices[MAX_WARP_INTERFACES + 1];

// A path's margin where none is known (RefractedPath::margin).
const float NO_MARGIN = -1.0e30;

// Plane i's offset and medium i of the chain's stack of parallel planes, or of its unfolded
// stack: uniform reads both, not a local copy (indexed per lane on llvmpipe, which slowed every
// warped view).
float stackOffset(bool unfolded, int i) {
    return unfolded ? warpUnfoldedOffsets[i] : warpOffsets[i];
}
float stackIndex(bool unfolded, int i) {
    return unfolded ? warpUnfoldedIndices[i] : warpIndices[i];
}

// The parallel solver through the first `crossed` planes (of the unfolded stack where
// `unfolded`); `entry` on the first one.
void solvePath(vec3 x, int crossed, bool unfolded, out vec3 warped, out vec3 direction,
               out vec3 entry) {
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
        index[i] = stackIndex(unfolded, i);
        // Indices in range for every i (max, min), where a select reads both sides.
        float below = i == 0 ? 0.0 : -(dot(n, x) + stackOffset(unfolded, max(i - 1, 0)));
        if (i == 0)
            h[i] = max(dot(n, eyePosition) + stackOffset(unfolded, 0), 0.0);
        else if (i < crossed)
            h[i] = clamp(below, 0.0,
                         stackOffset(unfolded, min(i, MAX_WARP_INTERFACES - 1)) -
                             stackOffset(unfolded, max(i - 1, 0)));
        else
            h[i] = max(below, 1e-5 * (h[0] + distance) + 1e-9);
        t[i] = 0.0;
        if (h[i] > 0.0 && (m < 0 || index[i] < index[max(m, 0)]))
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

// A point in front of a plane (`front` from it, `foot` its foot) is drawn continued linearly
// from the foot, at the slope the path of a point `scale` behind the foot has (kMaxWarpSlope =
// 8), and solved itself where that is steeper. Its two tries, in turn: `continued` for the one
// behind the foot, whose path ends at `solved`; true when `warped` is the answer.
bool continuedPath(bool continued, vec3 solved, vec3 foot, float front, float scale,
                   out vec3 warped) {
    if (!continued) {
        warped = solved;
        return true;
    }
    vec3 slope = (foot - solved) / scale;
    warped = foot + front * slope;
    return length(slope) <= MAX_WARP_SLOPE;
}

// The chain solver: only in the program for chains (CHAIN_WARP), so that views through
// parallel planes run the 1-D solver alone.
#ifdef CHAIN_WARP
vec3 planeNormal(int k) { return warpParallel ? warpNormal : warpNormals[k]; }

// traceChain(): the ray from the eye through p1 on the first plane, through every plane; false
// under total internal reflection or where it misses a plane's half-space. `pathLength` up to
// the last plane. `order`: the least distance the ray runs from one plane to the next, negative
// where it stopped at a plane already behind it; NO_MARGIN where it stopped otherwise.
bool traceChain(vec3 p1, out vec3 exitPoint, out vec3 direction, out float pathLength,
                out float order) {
    vec3 d = normalize(p1 - eyePosition);
    vec3 p = p1;
    pathLength = length(p1 - eyePosition);
    order = -NO_MARGIN;
    for (int k = 0; k < warpCount; ++k) {
        vec3 n = planeNormal(k);
        float cos1 = -dot(n, d);
        if (!(cos1 > 1e-7)) {
            order = NO_MARGIN;
            return false;
        }
        if (k > 0) {
            float t = (dot(n, p) + warpOffsets[k]) / cos1;
            order = min(order, t);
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
        if (s < 0.0) {
            order = NO_MARGIN;
            return false;
        }
        d = normalize(eta * d + (eta * cos1 - sqrt(s)) * n);
    }
    exitPoint = p;
    direction = d;
    return true;
}

// refractedPath() through the first plane alone (with its continuation in front of it).
void firstInterface(vec3 x, out vec3 warped, out vec3 direction, out vec3 entry) {
    vec3 n = warpNormal;
    float front = dot(n, x) + warpOffsets[0];
    vec3 foot = x - n * front;
    vec3 v = foot - eyePosition;
    float scale =
        1e-3 * (dot(n, eyePosition) + warpOffsets[0] + length(v - n * dot(n, v))) + 1e-9;
    // The tries (a point just behind the plane, then x itself where the slope is too steep) in
    // a loop around one call, not a call each: llvmpipe compiles every inlined copy, and a
    // chain program's copies took it seconds to compile.
    for (int attempt = 0; attempt < 2; ++attempt) {
        bool continued = front > 0.0 && attempt == 0;
        vec3 solved;
        solvePath(continued ? foot - n * scale : x, 1, false, solved, direction, entry);
        if (continuedPath(continued, solved, foot, front, scale, warped))
            return;
    }
}

// Where chainPath() looks for x's path: the eye's foot on the first plane and two axes in it;
// a path is the point foot + q.x * axisU + q.y * axisV of that plane. `scale`: the path's
// scale, for its tolerances.
struct ChainFrame {
    vec3 foot, axisU, axisV;
    float scale;
};

vec3 chainPoint(ChainFrame f, vec2 q) { return f.foot + q.x * f.axisU + q.y * f.axisV; }
vec2 chainCoordinates(ChainFrame f, vec3 p) {
    return vec2(dot(p - f.foot, f.axisU), dot(p - f.foot, f.axisV));
}

// chainPath() in float: Gauss-Newton on P1's coordinates in the first plane, residual x's
// offset perpendicular to the traced final ray.
bool chainResidual(vec3 x, ChainFrame f, vec2 q, out vec3 residual, out vec3 direction,
                   out float pathLength) {
    vec3 exitPoint;
    float order;
    if (!traceChain(chainPoint(f, q), exitPoint, direction, pathLength, order))
        return false;
    vec3 to = x - exitPoint;
    float ahead = dot(to, direction);
    if (ahead <= 0.0)
        return false;
    residual = to - direction * ahead;
    pathLength += length(to);
    return true;
}

// Gauss-Newton from q, whose residual is r: true when it ends within kChainTolerance of the
// path's scale (a path found), with q, the final direction d and the path's length there.
bool chainIterate(vec3 x, ChainFrame f, inout vec2 q, vec3 r, inout vec3 d, inout float len) {
    float error = length(r);
    // Converged at 1e-5 of the path's scale (tens of micrometres, a hundredth of a pixel at
    // any size this draws). Given up after 4 iterations still 1e-2 of the scale off (no path:
    // most of what a chain view draws), as chainPath does.
    for (int iteration = 0; iteration < 10 && error > 1e-5 * f.scale; ++iteration) {
        if (iteration >= 4 && error > 1e-2 * f.scale)
            break;
        // The Jacobian's columns by forward differences, backward where the step has no path.
        float h = 3e-4 * f.scale;
        vec3 column[2];
        int found = 0;
        for (int k = 0; k < 4; ++k) {
            int j = k / 2;
            float side = (k & 1) == 0 ? 1.0 : -1.0;
            if (found > j)
                continue;
            if (found < j)
                break; // column j - 1 has no path either way
            vec3 rs, ds;
            float ls;
            vec2 step = j == 0 ? vec2(side * h, 0.0) : vec2(0.0, side * h);
            if (chainResidual(x, f, q + step, rs, ds, ls)) {
                column[j] = side * (rs - r) / h;
                found = j + 1;
            }
        }
        if (found < 2)
            break;
        float a11 = dot(column[0], column[0]), a12 = dot(column[0], column[1]),
              a22 = dot(column[1], column[1]);
        float b1 = -dot(column[0], r), b2 = -dot(column[1], r);
        float det = a11 * a22 - a12 * a12;
        if (!(det > 1e-10 * a11 * a22))
            break;
        vec2 delta = vec2(b1 * a22 - b2 * a12, a11 * b2 - a12 * b1) / det;
        bool accepted = false;
        for (int halving = 0; halving < 4 && !accepted; ++halving) {
            vec3 rs, ds;
            float ls;
            if (chainResidual(x, f, q + delta, rs, ds, ls) && length(rs) < error) {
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
    return error <= CHAIN_TOLERANCE * f.scale;
}

// `v` mirrored back across the chain's reflecting planes, last first: a point where `point` is
// 1, a direction where it is 0.
vec3 mirroredBack(vec3 v, float point) {
    for (int k = warpCount - 1; k >= 1; --k)
        if (((warpReflections >> k) & 1) != 0)
            v -= 2.0 * (dot(warpNormals[k], v) + point * warpOffsets[k]) * warpNormals[k];
    return v;
}

// x's path through the chain, from `start` (its point's coordinates q on the first plane, say
// interpolated from a patch's corners) where one is given and leads to a path, else from
// chainPath's own starts. Where there is none (false), `warped` is the first-interface
// solution to x unfolded (x mirrored back across the chain's reflecting planes), or through an
// unfolded chain whose order breaks, the stack's path. `solution`: the path's q. `margin`:
// RefractedPath::margin.
bool chainPath(vec3 x, bool hasStart, vec2 start, out vec3 warped, out vec3 direction,
               out vec2 solution, out float margin) {
    vec3 n0 = warpNormal;
    float h0 = dot(n0, eyePosition) + warpOffsets[0];
    ChainFrame f;
    f.foot = eyePosition - n0 * h0;
    f.axisU = normalize(abs(n0.x) < 0.9 ? cross(n0, vec3(1.0, 0.0, 0.0))
                                        : cross(n0, vec3(0.0, 1.0, 0.0)));
    f.axisV = cross(n0, f.axisU);
    f.scale = h0 + length(x - eyePosition);
    solution = vec2(0.0);
    margin = NO_MARGIN;
    // The path with its reflections unfolded ends at x mirrored back.
    vec3 unfolded = mirroredBack(x, 1.0);
    int next = hasStart && h0 > 0.0 ? 0 : 1;
    bool noPath = false; // an unfolded chain's verdict: only the answer without a path
    if (warpUnfoldedCount > 0) {
        // The stack's solution to x unfolded (behind the stack's last plane or on it, to the
        // chain's tolerance, or there is none), where the chain traces it to x; else no path:
        // only the answer without one is made below.
        int last = clamp(warpUnfoldedCount - 1, 0, MAX_WARP_INTERFACES - 1);
        float beyond = dot(n0, unfolded) + warpUnfoldedOffsets[last];
        // On the stack's last plane, to the tolerance, Gauss-Newton decides (chainPath of
        // portal_math.cpp); elsewhere there is no path where the stack's has none.
        noPath = abs(beyond) > CHAIN_TOLERANCE * f.scale;
        if (h0 > 0.0 && beyond <= CHAIN_TOLERANCE * f.scale) {
            vec3 placed, bent, entry;
            solvePath(unfolded, warpUnfoldedCount, true, placed, bent, entry);
            // x's offset from the final ray; x on the last plane (a volume's edge on a
            // reflecting face) is the ray's start.
            vec3 exitPoint, d;
            float len, order;
            bool traced = traceChain(entry, exitPoint, d, len, order);
            if (traced) {
                vec3 to = x - exitPoint;
                if (length(to - d * max(dot(to, d), 0.0)) <= CHAIN_TOLERANCE * f.scale) {
                    warped = eyePosition + (len + length(to)) * normalize(entry - eyePosition);
                    direction = d;
                    solution = chainCoordinates(f, entry);
                    margin = order;
                    return true;
                }
            } else if (noPath && order > NO_MARGIN) {
                // The chain's order breaks: no path, and the stack's continues the warp
                // smoothly past where the chain's ends (RefractedPath::margin), its final
                // direction mirrored back as the chain's is.
                warped = placed;
                direction = mirroredBack(bent, 0.0);
                solution = chainCoordinates(f, entry);
                margin = order;
                return false;
            }
        }
        if (noPath)
            next = 1;
    }
    // The starts, in turn, until one traces: the given one; the first-interface solution to x
    // with the chain's reflections unfolded (x mirrored back across them, last first), which
    // also makes the answer without a path; WarpInterfaces::start; where the straight line
    // from the eye to x meets the first plane. Gauss-Newton runs from the given start, and
    // again from the first of the others that traces where it fails. With the eye behind the
    // first plane, or an unfolded chain's x without a path (noPath), only the answer without
    // one is made.
    while (next < 4) {
        vec2 q = start;
        vec3 r, d;
        float len;
        bool started = false;
        for (; next < 4 && !started; ++next) {
            if (next == 1) {
                // x unfolded through the first plane: the start, and the answer without a
                // path (near where a path would put x, so that the levels and the frustum
                // test of warp.tesc stay meaningful where the chain has none).
                vec3 entry;
                firstInterface(unfolded, warped, direction, entry);
                q = chainCoordinates(f, entry);
                if (h0 <= 0.0 || noPath)
                    break;
            } else if (next == 2) {
                if (!warpHasStart)
                    continue;
                q = chainCoordinates(f, warpStart);
            } else if (next == 3) {
                float along = dot(n0, x - eyePosition);
                if (along >= 0.0)
                    break;
                q = chainCoordinates(f, eyePosition + (x - eyePosition) * (h0 / -along));
            }
            started = chainResidual(x, f, q, r, d, len);
        }
        if (!started)
            break;
        if (chainIterate(x, f, q, r, d, len)) {
            warped = eyePosition + len * normalize(chainPoint(f, q) - eyePosition);
            direction = d;
            solution = q;
            return true;
        }
        // From the given start: once more from the others. From theirs: no path.
        if (next > 1)
            break;
    }
    return false;
}

#endif

// False where a chain has no path (through parallel planes there is always one). `margin`:
// RefractedPath::margin.
bool solveAny(vec3 x, bool hasStart, vec2 start, out vec3 warped, out vec3 direction,
              out vec2 solution, out float margin) {
    solution = vec2(0.0);
    margin = NO_MARGIN;
#ifdef CHAIN_WARP
    if (!warpParallel)
        return chainPath(x, hasStart, start, warped, direction, solution, margin);
#endif
    vec3 entry;
    solvePath(x, warpCount, false, warped, direction, entry);
    return true;
}

// In front of the last plane: continued from the foot (continuedPath). False where a chain
// has no path (RefractedPath::exact). `start`, `solution` and `margin`: as chainPath's.
bool refractedPath(vec3 x, bool hasStart, vec2 start, out vec3 warped, out vec3 direction,
                   out vec2 solution, out float margin) {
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
    vec3 foot = x - n * front;
    vec3 v = foot - eyePosition;
    float scale =
        1e-3 * (dot(n0, eyePosition) + warpOffsets[0] + length(v - n0 * dot(n0, v))) + 1e-9;
    bool exact = false;
    // Two tries from one call site, as in firstInterface.
    for (int attempt = 0; attempt < 2; ++attempt) {
        bool continued = front > 0.0 && attempt == 0;
        vec3 solved;
        exact = solveAny(continued ? foot - n * scale : x, hasStart, start, solved, direction,
                         solution, margin);
        if (continuedPath(continued, solved, foot, front, scale, warped))
            break;
    }
    return exact;
}
