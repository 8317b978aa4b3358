// The contract between the renderer's C++ and the GLSL of src/render/shaders/: every attribute,
// uniform location, texture unit, buffer binding, output and array size that both sides use,
// and the constants of the math the shaders repeat in float. Written here once and injected
// into every shader as #defines (glslInterface()); tests/gl/shader_interface_test.cpp checks
// the linked programs against it.
#pragma once

#include "math/portal_math.h"
#include "vitrum/scene.h"

#include <string>

namespace vitrum::shader {

// X(C++ name, GLSL name, value): one list per kind of slot, so that the C++ constant, the
// GLSL macro (the GLSL name in upper snake case with the kind's suffix) and the test's table
// are one entry.
#define VITRUM_SHADER_ATTRIBUTES(X)                                                                \
    X(kPositionAttribute, position, 0)                                                             \
    X(kNormalAttribute, normal, 1)                                                                 \
    X(kUvAttribute, uv, 2)                                                                         \
    X(kColorAttribute, color, 3)

// Arrays take consecutive locations from their first: warpOffsets 26 to 29, warpIndices 30 to
// 34, volumePlanes 36 to 67, warpNormals 69 to 72, portalEdges 88 to 151, warpUnfoldedOffsets
// 154 to 157, warpUnfoldedIndices 158 to 162 (static_asserts below).
#define VITRUM_SHADER_UNIFORMS(X)                                                                  \
    X(kModel, model, 0)                                                                            \
    X(kViewProjection, viewProjection, 1)                                                          \
    X(kNormalMatrix, normalMatrix, 2)                                                              \
    X(kBaseColor, baseColorFactor, 4)                                                              \
    X(kAmbient, ambient, 6)                                                                        \
    X(kLightCount, lightCount, 7)                                                                  \
    X(kDoubleSided, doubleSided, 8)                                                                \
    X(kReflectionMatrix, reflectionMatrix, 9)                                                      \
    X(kRefractionMatrix, refractionMatrix, 10)                                                     \
    X(kHasReflection, hasReflection, 11)                                                           \
    X(kHasRefraction, hasRefraction, 12)                                                           \
    X(kFacingNormal, facingNormal, 13)                                                             \
    X(kNNear, nNear, 14)                                                                           \
    X(kNFar, nFar, 15)                                                                             \
    X(kTransmission, transmission, 16)                                                             \
    X(kFresnelMode, fresnelMode, 17)                                                               \
    X(kEyePosition, eyePosition, 18)                                                               \
    X(kClipPlane, clipPlane, 19)                                                                   \
    X(kGridSize, gridSize, 20)                                                                     \
    X(kWarpedLookup, warpedLookup, 22)                                                             \
    X(kFinalImageSize, finalImageSize, 23)                                                         \
    X(kWarpCount, warpCount, 24)                                                                   \
    X(kWarpNormal, warpNormal, 25)                                                                 \
    X(kWarpOffsets, warpOffsets, 26)                                                               \
    X(kWarpIndices, warpIndices, 30)                                                               \
    X(kVolumePlaneCount, volumePlaneCount, 35)                                                     \
    X(kVolumePlanes, volumePlanes, 36)                                                             \
    X(kWarpParallel, warpParallel, 68)                                                             \
    X(kWarpNormals, warpNormals, 69)                                                               \
    X(kWarpReflections, warpReflections, 73)                                                       \
    X(kPreviousReflectionMatrix, previousReflectionMatrix, 74)                                     \
    X(kPreviousRefractionMatrix, previousRefractionMatrix, 75)                                     \
    X(kPreviousWeights, previousWeights, 76)                                                       \
    X(kLayerTime, layerTime, 77)                                                                   \
    X(kReflectionRect, reflectionRect, 78)                                                         \
    X(kRefractionRect, refractionRect, 79)                                                         \
    X(kCoverageOutput, coverageOutput, 80)                                                         \
    X(kChildCoverage, childCoverage, 81)                                                           \
    X(kHasReflectionFallback, hasReflectionFallback, 82)                                           \
    X(kReflectionFallbackMatrix, reflectionFallbackMatrix, 83)                                     \
    X(kReflectionFallbackRect, reflectionFallbackRect, 84)                                         \
    X(kWarpStart, warpStart, 85)                                                                   \
    X(kWarpHasStart, warpHasStart, 86)                                                             \
    X(kCoverageView, coverageView, 87)                                                             \
    X(kPortalEdges, portalEdges, 88)                                                               \
    X(kPortalEdgeCounts, portalEdgeCounts, 152)                                                    \
    X(kWarpUnfoldedCount, warpUnfoldedCount, 153)                                                  \
    X(kWarpUnfoldedOffsets, warpUnfoldedOffsets, 154)                                              \
    X(kWarpUnfoldedIndices, warpUnfoldedIndices, 158)

// Units 0 to 11 are vitrum's own (8 and 9: the portal images again, through a mipmapping
// sampler, for blur(); 10 and 11: an exact reflection's fallback, PortalDraw::
// reflectionFallback); a layer expression's pass samples its glTF textures (its texture(i)
// layers) from unit 12 on, one each.
#define VITRUM_SHADER_TEXTURE_UNITS(X)                                                             \
    X(kBaseColorTextureUnit, baseColorTexture, 0)                                                  \
    X(kReflectionImageUnit, reflectionImage, 1)                                                    \
    X(kRefractionImageUnit, refractionImage, 2)                                                    \
    X(kReflectionPointsUnit, reflectionPoints, 3)                                                  \
    X(kRefractionPointsUnit, refractionPoints, 4)                                                  \
    X(kPreviousReflectionUnit, previousReflection, 5)                                              \
    X(kPreviousRefractionUnit, previousRefraction, 6)                                              \
    X(kFrameImageUnit, frameImage, 7)                                                              \
    X(kReflectionBlurUnit, reflectionBlur, 8)                                                      \
    X(kRefractionBlurUnit, refractionBlur, 9)                                                      \
    X(kReflectionFallbackUnit, reflectionFallback, 10)                                             \
    X(kReflectionFallbackPointsUnit, reflectionFallbackPoints, 11)                                 \
    X(kLayerTexturesUnit, layerTextures, 12)

// Lights: a uniform block where the shader lists them, else a storage buffer (both binding 0,
// the same buffer); the grid mapping's storage buffer.
#define VITRUM_SHADER_BUFFERS(X)                                                                   \
    X(kLightsBinding, lights, 0)                                                                   \
    X(kGridBinding, grid, 1)

#define VITRUM_SHADER_OUTPUTS(X)                                                                   \
    X(kColourOutput, fragColor, 0)                                                                 \
    X(kPointOutput, fragPoint, 1)

#define VITRUM_SHADER_ENUM_ENTRY(constant, glsl, value) constant = value,
enum Attribute : int { VITRUM_SHADER_ATTRIBUTES(VITRUM_SHADER_ENUM_ENTRY) };
enum Uniform : int { VITRUM_SHADER_UNIFORMS(VITRUM_SHADER_ENUM_ENTRY) };
enum TextureUnit : int { VITRUM_SHADER_TEXTURE_UNITS(VITRUM_SHADER_ENUM_ENTRY) };
enum BufferBinding : int { VITRUM_SHADER_BUFFERS(VITRUM_SHADER_ENUM_ENTRY) };
enum Output : int { VITRUM_SHADER_OUTPUTS(VITRUM_SHADER_ENUM_ENTRY) };
#undef VITRUM_SHADER_ENUM_ENTRY

// A warped view inside a glass volume keeps to at most this many of its faces.
inline constexpr int kMaxVolumePlanes = 32;
// A portal's outline in each of the images it shows (portalEdges: its reflection, refraction,
// and the two they fade from), at most this many edges each: an outline with more (the glass
// cylinder's 24-sided caps) keeps its lookups where they are. With 32, the cylinder's three
// accuracy views lost 0.01 to 0.08 dB.
inline constexpr int kMaxPortalEdges = 16;
inline constexpr int kPortalEdgeSets = 4;

// Array sizes as the shaders declare them (MAX_WARP_INTERFACES, MAX_VOLUME_PLANES,
// PORTAL_EDGE_SETS times MAX_PORTAL_EDGES).
static_assert(kWarpOffsets + kMaxWarpInterfaces <= kWarpIndices);
static_assert(kWarpIndices + kMaxWarpInterfaces + 1 <= kVolumePlaneCount);
static_assert(kVolumePlanes + kMaxVolumePlanes <= kWarpParallel);
static_assert(kWarpNormals + kMaxWarpInterfaces <= kWarpReflections);
static_assert(kPortalEdges + kPortalEdgeSets * kMaxPortalEdges <= kPortalEdgeCounts);
static_assert(kWarpUnfoldedOffsets + kMaxWarpInterfaces <= kWarpUnfoldedIndices);

// surface.frag's SHADING, the program variant: SHADING_BASE_COLOUR, SHADING_LIT,
// SHADING_MIRROR, SHADING_GLASS (SCENES.md's L = B, lit, mirror and glass).
inline constexpr int kShadingBaseColour = 0;
inline constexpr int kShadingLit = 1;
inline constexpr int kShadingMirror = 2;
inline constexpr int kShadingGlass = 3;

// A light's type: LIGHT_DIRECTIONAL, LIGHT_POINT, LIGHT_SPOT (the constants of LIGHT_SUM, and
// Light.positionType.w where the shader loops over the lights).
inline constexpr int kDirectionalLight = 0;
inline constexpr int kPointLight = 1;
inline constexpr int kSpotLight = 2;

// surface.frag's fresnelMode: FRESNEL_SCHLICK, FRESNEL_EXACT, FRESNEL_NONE.
inline constexpr int kFresnelSchlick = 0;
inline constexpr int kFresnelExact = 1;
inline constexpr int kFresnelNone = 2;

// The world-point output's flags in its w (RenderSettings::writePoints).
inline constexpr int kHasPointFlag = 1;      // xyz is the point the pixel's path ends on
inline constexpr int kThroughPortalFlag = 2; // the path went through a portal

// The #define lines every shader starts with: each slot above as NAME_LOCATION, NAME_ATTRIBUTE,
// NAME_UNIT, NAME_BINDING or NAME_OUTPUT ("VIEW_PROJECTION_LOCATION 1"), the array sizes, the
// shadings, light types and Fresnel modes, the point flags, and portal_math.h's constants that the
// GLSL repeats (the warp's slope limit, the chain's tolerance, the tessellation levels).
std::string glslInterface();

// A light's type as the shaders know it (kDirectionalLight, kPointLight, kSpotLight).
int lightTypeCode(LightType type);

} // namespace vitrum::shader
