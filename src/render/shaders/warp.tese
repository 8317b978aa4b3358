// Vertex mode's tessellation evaluation stage: each tessellated vertex drawn where its
// refracted path shows it (refracted_path.glsl), lit and clipped where it is.
layout(triangles, equal_spacing, ccw) in;
// View::coverage (declared in both warp programs, so that its location stays reserved).
layout(location = COVERAGE_VIEW_LOCATION) uniform bool coverageView;
in vec3 tcPosition[];
in vec3 tcNormal[];
in vec2 tcUv[];
in vec4 tcColor[];
patch in vec3 tcCornerWarped[3];
patch in vec3 tcCornerDirection[3];
patch in vec3 tcCornerSolution[3];
patch in float tcCornerMargin[3];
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
    // A corner's path is the control stage's; the others start from the corners' solutions
    // (a few Gauss-Newton steps instead of a search) where those they are interpolated from
    // have a path: on an edge only its two corners, so that both patches sharing it start
    // its vertices alike and place them alike (no cracks).
    // The corner b sits on, if any; 2 where there is none, so that the index stays in range
    // even there (llvmpipe may read an array under a branch that no vertex takes).
    int corner = b.x == 1.0 ? 0 : b.y == 1.0 ? 1 : 2;
    bool exact;
    float margin;
    if (b[corner] == 1.0) {
        warpedPosition = tcCornerWarped[corner];
        incidentDirection = tcCornerDirection[corner];
        exact = tcCornerSolution[corner].z > 0.5;
        margin = tcCornerMargin[corner];
    } else {
        vec3 s0 = tcCornerSolution[0], s1 = tcCornerSolution[1], s2 = tcCornerSolution[2];
        bool started = (b.x == 0.0 || s0.z > 0.5) && (b.y == 0.0 || s1.z > 0.5) &&
                       (b.z == 0.0 || s2.z > 0.5);
        vec2 solution;
        exact = refractedPath(x, started, b.x * s0.xy + b.y * s1.xy + b.z * s2.xy,
                              warpedPosition, incidentDirection, solution, margin);
    }
    gl_ClipDistance[0] = dot(clipPlane, vec4(x, 1.0));
#ifdef CHAIN_WARP
    // Where the path has a margin (RefractedPath::margin, scene units), the triangles are cut
    // where it crosses 0, where the path ends (towards a vertex without one, whose clip
    // distance is ±1 below, the cut lies near the vertex with the margin). Elsewhere a vertex
    // with no path through the chain is
    // clipped away (its triangles up to the middle of their edges towards vertices with one):
    // drawn anywhere, it could hide what is seen. In a coverage view (View::coverage) the
    // fallback shows what is not drawn, so only the triangles all of whose vertices have a
    // path are (up to 1e-4 of the edges beyond).
    gl_ClipDistance[1] = margin > NO_MARGIN ? margin : exact ? 1.0 : coverageView ? -1.0e4 : -1.0;
#endif
    gl_Position = viewProjection * vec4(warpedPosition, 1.0);
}
