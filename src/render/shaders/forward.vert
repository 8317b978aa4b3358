// Forward shading by SCENES.md "Surfaces", in world space. Every draw is clipped to the view's
// half-space: the plane of the portal it is seen through.
layout(location = POSITION_ATTRIBUTE) in vec3 position;
layout(location = NORMAL_ATTRIBUTE) in vec3 normal;
layout(location = UV_ATTRIBUTE) in vec2 uv;
layout(location = COLOR_ATTRIBUTE) in vec4 color;
layout(location = MODEL_LOCATION) uniform mat4 model;
layout(location = VIEW_PROJECTION_LOCATION) uniform mat4 viewProjection;
layout(location = NORMAL_MATRIX_LOCATION) uniform mat3 normalMatrix;
layout(location = EYE_POSITION_LOCATION) uniform vec3 eyePosition;
layout(location = CLIP_PLANE_LOCATION) uniform vec4 clipPlane;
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
