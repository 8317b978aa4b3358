// Vertex mode (RefractionMode::Vertex; View::warp): the view sees from the real eye and every
// point behind the view's parallel interfaces is drawn where exact refraction shows it. A
// program of its own: the vertex stage only goes to world space, the control stage picks
// per-edge tessellation levels from the warped edges on screen, the evaluation stage warps
// each tessellated vertex. Lighting and clipping use the original position; the fragment
// stage is the forward one.
layout(location = POSITION_ATTRIBUTE) in vec3 position;
layout(location = NORMAL_ATTRIBUTE) in vec3 normal;
layout(location = UV_ATTRIBUTE) in vec2 uv;
layout(location = COLOR_ATTRIBUTE) in vec4 color;
layout(location = MODEL_LOCATION) uniform mat4 model;
layout(location = NORMAL_MATRIX_LOCATION) uniform mat3 normalMatrix;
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
