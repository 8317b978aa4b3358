#include "render/shader_interface.h"

#include <cctype>
#include <charconv>
#include <string_view>

namespace vitrum::shader {
namespace {

// "viewProjection" -> "VIEW_PROJECTION".
std::string macroName(std::string_view glslName) {
    std::string macro;
    for (const char c : glslName) {
        if (std::isupper(static_cast<unsigned char>(c)) && !macro.empty())
            macro += '_';
        macro += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    }
    return macro;
}

void define(std::string& out, std::string_view name, std::string_view value) {
    out.append("#define ").append(name).append(" ").append(value).append("\n");
}

// A GLSL float literal of the same value: the shortest decimal that reads back as `value`,
// with a ".0" where it would otherwise be an integer.
std::string floatLiteral(double value) {
    char buffer[32];
    const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
    std::string literal(buffer, end);
    if (literal.find_first_of(".e") == std::string::npos)
        literal += ".0";
    return literal;
}

} // namespace

std::string glslInterface() {
    std::string out;
    // Each list's entries with the suffix of their kind.
    const char* suffix = "";
#define VITRUM_SHADER_SLOT(constant, glsl, value)                                                  \
    define(out, macroName(#glsl) + suffix, std::to_string(value));
    suffix = "_ATTRIBUTE";
    VITRUM_SHADER_ATTRIBUTES(VITRUM_SHADER_SLOT)
    suffix = "_LOCATION";
    VITRUM_SHADER_UNIFORMS(VITRUM_SHADER_SLOT)
    suffix = "_UNIT";
    VITRUM_SHADER_TEXTURE_UNITS(VITRUM_SHADER_SLOT)
    suffix = "_BINDING";
    VITRUM_SHADER_BUFFERS(VITRUM_SHADER_SLOT)
    suffix = "_OUTPUT";
    VITRUM_SHADER_OUTPUTS(VITRUM_SHADER_SLOT)
#undef VITRUM_SHADER_SLOT
    define(out, "MAX_WARP_INTERFACES", std::to_string(kMaxWarpInterfaces));
    define(out, "MAX_VOLUME_PLANES", std::to_string(kMaxVolumePlanes));
    define(out, "MAX_PORTAL_EDGES", std::to_string(kMaxPortalEdges));
    define(out, "PORTAL_EDGE_SETS", std::to_string(kPortalEdgeSets));
    define(out, "SHADING_BASE_COLOUR", std::to_string(kShadingBaseColour));
    define(out, "SHADING_LIT", std::to_string(kShadingLit));
    define(out, "SHADING_MIRROR", std::to_string(kShadingMirror));
    define(out, "SHADING_GLASS", std::to_string(kShadingGlass));
    define(out, "LIGHT_DIRECTIONAL", std::to_string(kDirectionalLight));
    define(out, "LIGHT_POINT", std::to_string(kPointLight));
    define(out, "LIGHT_SPOT", std::to_string(kSpotLight));
    define(out, "FRESNEL_SCHLICK", std::to_string(kFresnelSchlick));
    define(out, "FRESNEL_EXACT", std::to_string(kFresnelExact));
    define(out, "FRESNEL_NONE", std::to_string(kFresnelNone));
    define(out, "HAS_POINT_FLAG", std::to_string(kHasPointFlag));
    define(out, "THROUGH_PORTAL_FLAG", std::to_string(kThroughPortalFlag));
    define(out, "MAX_WARP_SLOPE", floatLiteral(kMaxWarpSlope));
    define(out, "CHAIN_TOLERANCE", floatLiteral(kChainTolerance));
    define(out, "TESSELLATION_SEGMENT_PIXELS", floatLiteral(kTessellationSegmentPixels));
    define(out, "TESSELLATION_DEVIATION_PIXELS", floatLiteral(kTessellationDeviationPixels));
    define(out, "TESSELLATION_BOUNDARY_SEGMENT_PIXELS",
           floatLiteral(kTessellationBoundarySegmentPixels));
    define(out, "MAX_TESSELLATION_LEVEL", floatLiteral(kMaxTessellationLevel));
    return out;
}

int lightTypeCode(LightType type) {
    switch (type) {
    case LightType::Directional: return kDirectionalLight;
    case LightType::Point: return kPointLight;
    case LightType::Spot: return kSpotLight;
    }
    return kPointLight;
}

} // namespace vitrum::shader
