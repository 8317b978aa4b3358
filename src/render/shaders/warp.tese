// Vertex mode's tessellation evaluation stage: each tessellated vertex drawn where its
// refracted path shows it (refracted_path.glsl), lit and clipped where it is.
layout(triangles, equal_spacing, ccw) in;
// View::coverage (declared in both warp programs, so that its location stays reserved).
layout(location = COVERAGE_VIEW_LOCATION) uniform bool coverageView;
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
    // In a coverage view (View::coverage) the fallback shows what is not drawn, so only the
    // triangles all of whose vertices have a path are (up to 1e-4 of the edges beyond).
    gl_ClipDistance[1] = exact ? 1.0 : coverageView ? -1.0e4 : -1.0;
#endif
    gl_Position = viewProjection * vec4(warpedPosition, 1.0);
}
