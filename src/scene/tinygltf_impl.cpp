// The one translation unit that holds tinygltf's implementation. stb_image and stb_image_write
// come from Debian's libstb, which holds their implementations, so only their declarations are
// included here; tinygltf's default image reader and writer stay available (gltf_writer.cpp
// writes PNGs through the latter).
#include <stb_image.h>
#include <stb_image_write.h>

#define TINYGLTF_IMPLEMENTATION
#define TINYGLTF_NO_INCLUDE_STB_IMAGE
#define TINYGLTF_NO_INCLUDE_STB_IMAGE_WRITE
#include <tiny_gltf.h>
