// The limits vitrum holds its input and output to, whatever the GL: the bounds every
// OpenGL 4.5 implementation guarantees. GL limits beyond them are checked when rendering.
#pragma once

namespace vitrum {

// The largest width and height of a frame, a portal image, a traced image, a PFM and a
// decoded texture: GL 4.5 guarantees GL_MAX_TEXTURE_SIZE >= 16384, and a 16384² RGBA8 image
// is 1 GiB.
inline constexpr int kMaxImageSide = 16384;

} // namespace vitrum
