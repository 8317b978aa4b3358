#include "render/layer_glsl.h"

#include <algorithm>
#include <charconv>

namespace vitrum {
namespace {

// A GLSL float literal that reads back as `v`.
std::string literal(float v) {
    char text[32];
    const auto [end, error] = std::to_chars(text, text + sizeof text, v);
    std::string s(text, end);
    if (s.find_first_of(".e") == std::string::npos)
        s += ".0";
    return s;
}

void markUsed(const LayerExpression& e, int node, std::vector<bool>& used) {
    if (node < 0 || used[static_cast<std::size_t>(node)])
        return;
    used[static_cast<std::size_t>(node)] = true;
    for (const int arg : e.nodes[static_cast<std::size_t>(node)].args)
        markUsed(e, arg, used);
}

std::vector<bool> usedBy(const LayerExpression& e, const LayerPass& pass) {
    std::vector<bool> used(e.nodes.size(), false);
    markUsed(e, pass.colour, used);
    markUsed(e, pass.alpha, used);
    return used;
}

} // namespace

bool layerPassUses(const LayerExpression& e, const LayerPass& pass, LayerOp op) {
    const std::vector<bool> used = usedBy(e, pass);
    for (std::size_t i = 0; i < e.nodes.size(); ++i)
        if (used[i] && e.nodes[i].op == op)
            return true;
    return false;
}

std::string layerPassGlsl(const LayerExpression& e, const LayerPass& pass) {
    const std::vector<bool> used = usedBy(e, pass);
    const auto name = [](int i) { return std::string(1, 'l').append(std::to_string(i)); };
    const auto slot = [&](int texture) {
        return std::to_string(std::find(pass.textures.begin(), pass.textures.end(), texture) -
                              pass.textures.begin());
    };
    // Texture coordinates of a texture(i) layer, scrolling with the frame's time.
    const auto coordinate = [&](const LayerNode& n) {
        if (n.scroll == glm::vec2(0.0f))
            return std::string("texCoord");
        return "(texCoord + layerTime * vec2(" + literal(n.scroll.x) + ", " + literal(n.scroll.y) +
               "))";
    };
    std::string body = "vec4 layerColour() {\n";
    for (std::size_t i = 0; i < e.nodes.size(); ++i) {
        if (!used[i])
            continue;
        const LayerNode& n = e.nodes[i];
        const auto arg = [&](int k) { return name(n.args[static_cast<std::size_t>(k)]); };
        std::string value;
        switch (n.op) {
        case LayerOp::Number: value = literal(n.value.x); break;
        case LayerOp::Rgb:
            value = "vec4(" + literal(n.value.r) + ", " + literal(n.value.g) + ", " +
                    literal(n.value.b) + ", 1.0)";
            break;
        case LayerOp::Base: value = "layerBase"; break;
        case LayerOp::Factor: value = "baseColorFactor"; break;
        case LayerOp::VertexColour: value = "vertexColor"; break;
        case LayerOp::Lighting: value = "vec4(ambient + irradiance(layerNormal), 1.0)"; break;
        case LayerOp::Reflection: value = "vec4(reflection(), 1.0)"; break;
        case LayerOp::Refraction: value = "vec4(refraction(), 1.0)"; break;
        case LayerOp::Transmission: value = "transmission"; break;
        case LayerOp::Texture:
            value = "texture(layerTextures[" + slot(n.texture) + "], " + coordinate(n) + ")" +
                    (n.red ? ".r" : "");
            break;
        case LayerOp::Emissive:
        case LayerOp::Occlusion: break; // bound to textures and constants (bindLayers)
        case LayerOp::Add: value = arg(0) + " + " + arg(1); break;
        case LayerOp::Subtract: value = arg(0) + " - " + arg(1); break;
        case LayerOp::Multiply: value = arg(0) + " * " + arg(1); break;
        case LayerOp::Lerp:
            value = "(1.0 - " + arg(2) + ") * " + arg(0) + " + " + arg(2) + " * " + arg(1);
            break;
        case LayerOp::Fresnel: {
            // A product as the refracted side is weighted left to right, (1 − F) × tint × L
            // as SCENES.md writes it, so that the built-in glass is the shading it replaced
            // to the bit.
            const LayerNode& refracted = e.nodes[static_cast<std::size_t>(n.args[1])];
            const std::string weighted =
                refracted.op == LayerOp::Multiply
                    ? name(refracted.args[0]) + " * " + name(refracted.args[1])
                    : arg(1);
            value = "layerFresnel * " + arg(0) + " + (1.0 - layerFresnel) * " + weighted;
            break;
        }
        case LayerOp::Offset: {
            const LayerNode& image = e.nodes[static_cast<std::size_t>(n.args[0])];
            const std::string by = literal(n.value.x) + " * (" + arg(1) + ".rg * 2.0 - 1.0)";
            if (image.op == LayerOp::Texture)
                value = "texture(layerTextures[" + slot(image.texture) + "], " + coordinate(image) +
                        " + " + by + ")";
            else
                value = std::string("vec4(") +
                        (image.op == LayerOp::Reflection ? "reflectionAt(" : "refractionAt(") + by +
                        "), 1.0)";
            break;
        }
        case LayerOp::Alpha: value = arg(0) + ".a"; break;
        case LayerOp::Blur:
            value = std::string("vec4(") +
                    (e.nodes[static_cast<std::size_t>(n.args[0])].op == LayerOp::Reflection
                         ? "reflectionBlurred("
                         : "refractionBlurred(") +
                    arg(1) + "), 1.0)";
            break;
        }
        body += std::string("    ") + (n.type == LayerType::Scalar ? "float " : "vec4 ") +
                name(static_cast<int>(i)) + " = " + value + ";\n";
    }
    const LayerNode& colour = e.nodes[static_cast<std::size_t>(pass.colour)];
    const std::string rgb = colour.type == LayerType::Scalar ? "vec3(" + name(pass.colour) + ")"
                                                             : name(pass.colour) + ".rgb";
    std::string alpha = "1.0";
    if (pass.blend == LayerBlend::Alpha) {
        alpha = pass.alphaFresnel ? "layerFresnel" : name(pass.alpha);
        if (pass.complement)
            alpha = "1.0 - " + alpha;
    }
    return body + "    return vec4(" + rgb + ", " + alpha + ");\n}\n";
}

} // namespace vitrum
