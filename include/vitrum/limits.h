// The limits vitrum holds its input and output to, whatever the GL: the bounds every
// OpenGL 4.5 implementation guarantees. GL limits beyond them are checked when rendering.
#pragma once

namespace vitrum {

// The largest width and height of a frame, a portal image, a traced image, a PFM and a
// decoded texture: GL 4.5 guarantees GL_MAX_TEXTURE_SIZE >= 16384, and a 16384² RGBA8 image
// is 1 GiB.
inline constexpr int kMaxImageSide = 16384;

// The largest index of refraction vitrum reads (KHR_materials_ior): beyond every real
// material (diamond 2.42, the densest glasses about 2.1), and far from where Snell's and
// Fresnel's formulas lose their float precision.
inline constexpr double kMaxIor = 10.0;

} // namespace vitrum
