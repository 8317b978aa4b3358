// Renderer::drawFrameInto: the frame (linear RGB) encoded to sRGB here, as readFrame's
// encodeSrgb8 does on the CPU, so that the host's framebuffer gets display values whatever
// its format.
layout(binding = FRAME_IMAGE_UNIT) uniform sampler2D frameImage;
in vec2 frameCoord;
layout(location = FRAG_COLOR_OUTPUT) out vec4 fragColor;

vec3 encodeSrgb(vec3 linear) {
    vec3 c = clamp(linear, 0.0, 1.0);
    return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055,
               greaterThan(c, vec3(0.0031308)));
}

void main() {
    fragColor = vec4(encodeSrgb(texture(frameImage, frameCoord).rgb), 1.0);
}
