// Vertex mode's tessellation control stage: the levels of vertexTessellationLevel() of
// src/math/portal_math.cpp (one segment per TESSELLATION_SEGMENT_PIXELS of the warped edge,
// and enough that the warped curve strays under TESSELLATION_DEVIATION_PIXELS from its
// chords, both in final-image pixels), and no patch where the triangle is clipped or off
// screen. Follows refracted_path.glsl.
layout(vertices = 3) out;
in vec3 vsPosition[];
in vec3 vsNormal[];
in vec2 vsUv[];
in vec4 vsColor[];
out vec3 tcPosition[];
out vec3 tcNormal[];
out vec2 tcUv[];
out vec4 tcColor[];
// The corners' paths, for the evaluation stage: their warped points and final directions as
// they are, and the interior's start: the corners' q, to be interpolated (z = 1 where a corner
// has a path). Solved once here, where the levels need them anyway.
patch out vec3 tcCornerWarped[3];
patch out vec3 tcCornerDirection[3];
patch out vec3 tcCornerSolution[3];
patch out float tcCornerMargin[3]; // RefractedPath::margin

// `boundary`: some of the edge's samples have a path through the chain and some have none and
// no margin to cut the edge by (RefractedPath::margin); its segments are then
// TESSELLATION_BOUNDARY_SEGMENT_PIXELS long, so that the vertices clipped for want of a path
// cut the edge close to where its path ends.
float level(vec4 ca, vec4 cb, vec4 cm, bool boundary) {
    if (ca.w <= 1e-6 || cb.w <= 1e-6 || cm.w <= 1e-6)
        return MAX_TESSELLATION_LEVEL;
    vec2 halfSize = 0.5 * finalImageSize;
    vec2 pa = halfSize * ca.xy / ca.w, pb = halfSize * cb.xy / cb.w, pm = halfSize * cm.xy / cm.w;
    float segment = boundary ? TESSELLATION_BOUNDARY_SEGMENT_PIXELS : TESSELLATION_SEGMENT_PIXELS;
    float segments = max(length(pa - pb) / segment,
                         sqrt(length(pm - 0.5 * (pa + pb)) / TESSELLATION_DEVIATION_PIXELS));
    return clamp(ceil(segments), 1.0, MAX_TESSELLATION_LEVEL);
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
        // Per sample: a path; no path and no margin (the edge is cut only at its vertices).
        bool exactAt[6], unplaced[6];
        if (kept) {
            // Samples 0-2: the corners; 3-5: the edges' midpoints, each from its corners'
            // solutions. One call site (see firstInterface).
            for (int i = 0; i < 6; ++i) {
                // Edge e runs from corner e to corner f. Every index stays in range for every
                // i: llvmpipe evaluates both sides of a select, and an index out of range reads
                // memory outside the patch (AddressSanitizer's SEGV in soak_short).
                int e = i % 3, f = (e + 1) % 3;
                bool midpoint = i >= 3;
                vec3 a = midpoint ? tcCornerSolution[e] : vec3(0.0);
                vec3 b = midpoint ? tcCornerSolution[f] : vec3(0.0);
                vec3 x = midpoint ? 0.5 * (vsPosition[e] + vsPosition[f]) : vsPosition[e];
                vec3 warped, direction;
                vec2 q;
                float margin;
                bool exact = refractedPath(x, midpoint && a.z > 0.5 && b.z > 0.5,
                                           0.5 * (a.xy + b.xy), warped, direction, q, margin);
                if (i < 3) {
                    tcCornerWarped[i] = warped;
                    tcCornerDirection[i] = direction;
                    tcCornerSolution[i] = vec3(q, exact ? 1.0 : 0.0);
                    tcCornerMargin[i] = margin;
                }
                c[i] = viewProjection * vec4(warped, 1.0);
                exactAt[i] = exact;
                unplaced[i] = !exact && margin <= NO_MARGIN;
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
            gl_TessLevelOuter[0] =
                level(c[1], c[2], c[4], (exactAt[1] || exactAt[2] || exactAt[4]) &&
                                            (unplaced[1] || unplaced[2] || unplaced[4]));
            gl_TessLevelOuter[1] =
                level(c[2], c[0], c[5], (exactAt[2] || exactAt[0] || exactAt[5]) &&
                                            (unplaced[2] || unplaced[0] || unplaced[5]));
            gl_TessLevelOuter[2] =
                level(c[0], c[1], c[3], (exactAt[0] || exactAt[1] || exactAt[3]) &&
                                            (unplaced[0] || unplaced[1] || unplaced[3]));
            gl_TessLevelInner[0] =
                max(gl_TessLevelOuter[0], max(gl_TessLevelOuter[1], gl_TessLevelOuter[2]));
        }
    }
}
