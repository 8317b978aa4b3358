// Renderer::drawFrameInto: one triangle that covers the viewport, with the frame's texture
// coordinates (0 to 1 over the viewport).
out vec2 frameCoord;
void main() {
    vec2 corner = vec2(float((gl_VertexID << 1) & 2), float(gl_VertexID & 2));
    frameCoord = corner;
    gl_Position = vec4(2.0 * corner - 1.0, 0.0, 1.0);
}
