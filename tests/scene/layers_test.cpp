#include "vitrum/layers.h"

#include <gtest/gtest.h>

namespace vitrum {
namespace {

LayerExpression parsed(std::string_view text) {
    LayerParse p = parseLayers(text);
    EXPECT_FALSE(p.problem) << text << ": " << p.problem->reason;
    return p.expression;
}

// The problem `text` has, as "column: reason".
std::string problemOf(std::string_view text) {
    const LayerParse p = parseLayers(text);
    if (!p.problem)
        return "none";
    return std::to_string(p.problem->position + 1) + ": " + p.problem->reason;
}

TEST(LayerParse, ReadsTheBuiltInExpressionsOfEveryKind) {
    for (const MaterialKind kind :
         {MaterialKind::Unlit, MaterialKind::Lit, MaterialKind::Mirror, MaterialKind::Glass})
        for (const float t : {0.5f, 1.0f}) {
            Material m;
            m.kind = kind;
            m.transmission = t;
            const LayerExpression e = parsed(builtinLayers(m));
            EXPECT_FALSE(checkLayers(e, m, 0)) << builtinLayers(m);
        }
    const LayerExpression e = parsed("lerp(base * lighting, fresnel(reflection, factor * "
                                     "refraction), transmission)");
    EXPECT_EQ(e.nodes.back().op, LayerOp::Lerp);
    EXPECT_EQ(e.nodes.size(), 10u);
}

TEST(LayerParse, ProductsBindTighterThanSumsAndGroupLeftToRight) {
    const LayerExpression e = parsed("base + lighting * factor - 0.5");
    const LayerNode& root = e.nodes.back();
    ASSERT_EQ(root.op, LayerOp::Subtract);
    const LayerNode& sum = e.nodes[static_cast<std::size_t>(root.args[0])];
    ASSERT_EQ(sum.op, LayerOp::Add);
    EXPECT_EQ(e.nodes[static_cast<std::size_t>(sum.args[1])].op, LayerOp::Multiply);
    EXPECT_EQ(e.nodes[static_cast<std::size_t>(root.args[1])].value.x, 0.5f);
}

TEST(LayerParse, ReadsConstantsTexturesAndDefinitions) {
    const LayerExpression e =
        parsed("dirt = texture(2); tinted = rgb(0.9, 0.8, -0.1) * reflection;\n"
               "lerp(tinted, dirt, alpha(dirt) * 0.5)");
    int textures = 0;
    for (const LayerNode& n : e.nodes)
        if (n.op == LayerOp::Texture) {
            ++textures;
            EXPECT_EQ(n.texture, 2);
        } else if (n.op == LayerOp::Rgb) {
            EXPECT_EQ(n.value, glm::vec3(0.9f, 0.8f, -0.1f));
        }
    EXPECT_EQ(textures, 1) << "a definition is one node however often it is used";
    const LayerExpression scrolling = parsed("texture(0, 0.25, -0.5)");
    EXPECT_EQ(scrolling.nodes.back().scroll, glm::vec2(0.25f, -0.5f));
    EXPECT_EQ(parsed("x = base; x").nodes.back().op, LayerOp::Base);
}

TEST(LayerParse, RefusesBadExpressionsNamingTheColumnAndTheReason) {
    EXPECT_EQ(problemOf("base * refelction"),
              "8: unknown layer 'refelction' (layers: base, factor, vertex_colour, lighting, "
              "reflection, refraction, transmission, emissive, occlusion, textures texture(i), "
              "and the expression's own definitions)");
    EXPECT_EQ(problemOf("lerp(base, reflection, reflection)"),
              "24: type mismatch: lerp's factor must be a scalar, not a colour (alpha(...) "
              "takes a colour's alpha)");
    EXPECT_EQ(problemOf("alpha(0.5)"), "7: type mismatch: alpha takes a colour, not a scalar");
    EXPECT_EQ(problemOf("offset(base, texture(1), 0.1)"),
              "8: type mismatch: offset looks up an image (reflection, refraction or "
              "texture(i)), and this is a value");
    EXPECT_EQ(problemOf("a = b * base; b = a + lighting; a"),
              "19: 'a' is defined through itself (a cycle)");
    EXPECT_EQ(problemOf("a = a; a"), "5: 'a' is defined through itself (a cycle)");
    EXPECT_EQ(problemOf("base *"), "7: expected a layer, a number or '(', found the end");
    EXPECT_EQ(problemOf("(base"), "6: expected ')', found the end");
    EXPECT_EQ(problemOf("base base"), "6: expected an operator or the end, found 'base'");
    EXPECT_EQ(problemOf("base $ 2"), "6: unexpected character '$'");
    EXPECT_EQ(problemOf("lerp(base, lighting)"), "1: lerp takes 3 arguments, not 2");
    EXPECT_EQ(problemOf("texture(1, 0.5)"),
              "1: texture takes its index alone or with both scrolling speeds (du, dv), not "
              "one");
    EXPECT_EQ(problemOf("texture(1.5)"),
              "9: texture's index must be a whole number from 0, not 1.5");
    EXPECT_EQ(problemOf("rgb(1, base, 0)"), "8: rgb's argument 2 must be a number");
    EXPECT_EQ(problemOf("sharpen(reflection, 0.5)"),
              "1: unknown function 'sharpen' (functions: rgb, texture, lerp, fresnel, offset, "
              "alpha, blur)");
    EXPECT_EQ(problemOf("blur(base, 0.5)"),
              "6: type mismatch: blur blurs a portal image (reflection or refraction), and this "
              "is not one");
    EXPECT_EQ(problemOf("blur(reflection, base)"),
              "18: type mismatch: blur's roughness must be a scalar, not a colour (alpha(...) "
              "takes a colour's alpha)");
    EXPECT_EQ(problemOf("lerp * 2"), "1: 'lerp' is a function: it needs its arguments in "
                                     "parentheses");
    EXPECT_EQ(problemOf("x = base; lighting"), "1: 'x' is defined but never used");
    EXPECT_EQ(problemOf("x = base; x = lighting; x"), "11: 'x' is defined twice");
    EXPECT_EQ(problemOf("base = lighting; base"),
              "1: 'base' is a layer or function; a definition needs a name of its own");
    EXPECT_EQ(problemOf("1e999"), "1: '1e999' is not a number vitrum takes (finite, at most 1e30)");
    EXPECT_EQ(problemOf(""), "1: the expression is empty");
    EXPECT_EQ(problemOf("x = base;"), "10: expected an expression after the definitions");
    EXPECT_EQ(problemOf(std::string(100, '(') + "base" + std::string(100, ')')),
              "65: nested deeper than 64 levels");
    std::string long_sum = "base";
    for (int i = 0; i < 300; ++i)
        long_sum += " + base";
    EXPECT_EQ(problemOf(long_sum), "895: more than 256 terms");
}

TEST(LayerBind, EmissiveAndOcclusionBecomeTheMaterialsMapsOrConstants) {
    const LayerExpression e = parsed("base * lighting * occlusion + emissive");
    Material plain;
    const LayerExpression none = bindLayers(e, plain);
    // Without maps: occlusion 1, emissive its factor (black).
    EXPECT_EQ(none.nodes.size(), e.nodes.size());
    int constants = 0;
    for (const LayerNode& n : none.nodes)
        constants += n.op == LayerOp::Number || n.op == LayerOp::Rgb;
    EXPECT_EQ(constants, 2);
    Material mapped;
    mapped.emissiveFactor = glm::vec3(1.0f, 0.5f, 0.25f);
    mapped.emissiveTexture = 3;
    mapped.occlusionTexture = 1;
    const LayerExpression bound = bindLayers(e, mapped);
    ASSERT_EQ(bound.nodes.size(), e.nodes.size() + 2); // emissive: factor × map
    std::vector<int> textures;
    for (const LayerNode& n : bound.nodes)
        if (n.op == LayerOp::Texture)
            textures.push_back(n.texture * (n.red ? -1 : 1));
    EXPECT_EQ(textures, (std::vector<int>{-1, 3})); // occlusion's red, then the emissive map
    EXPECT_EQ(layerTextureUnits(bound, bound.root(), false), 2);
    EXPECT_EQ(bound.nodes.back().op, LayerOp::Add);
}

TEST(LayerCheck, RefusesLayersTheMaterialDoesNotHave) {
    Material lit;
    lit.name = "wall";
    const auto problem = [&](std::string_view text, const Material& m, std::size_t textures) {
        const auto p = checkLayers(parsed(text), m, textures);
        return p ? std::to_string(p->position + 1) + ": " + p->reason : std::string("none");
    };
    EXPECT_EQ(problem("base * reflection", lit, 0),
              "8: reflection: only mirrors and glass have portal images, and this material is "
              "lit");
    Material mirror = lit;
    mirror.kind = MaterialKind::Mirror;
    EXPECT_EQ(problem("refraction", mirror, 0),
              "1: refraction: only glass refracts, and this material is mirror");
    EXPECT_EQ(problem("fresnel(reflection, base)", mirror, 0),
              "1: fresnel: only glass refracts, and this material is mirror");
    EXPECT_EQ(problem("base * texture(3)", lit, 3),
              "8: texture 3 does not exist (the scene has 3 textures)");
    EXPECT_EQ(problem("texture(2) * reflection", mirror, 3), "none");
    EXPECT_EQ(describeLayerProblem({7, "the reason"}),
              "extras.vitrum.layers, column 8: the reason");
}

// The passes of `text` with `units` a pass, as "blend:colour-op+alpha ..." in order.
std::string passesOf(std::string_view text, int units, bool baseTextured = false) {
    const LayerExpression e = parsed(text);
    const LayerPasses split = splitLayers(e, units, baseTextured);
    if (split.problem)
        return "refused at " + std::to_string(split.problem->position + 1) + ": " +
               split.problem->reason;
    std::string out;
    for (const LayerPass& pass : split.passes) {
        static const char* blends[] = {"replace", "add", "modulate", "subtract", "alpha"};
        if (!out.empty())
            out += ' ';
        out.append(blends[static_cast<int>(pass.blend)]).append("[");
        out.append(std::to_string(pass.textures.size())).append(" textures");
        if (pass.blend == LayerBlend::Alpha)
            out += pass.alphaFresnel ? (pass.complement ? ", 1-F" : ", F")
                                     : (pass.complement ? ", 1-a" : ", a");
        out += "]";
    }
    return out;
}

TEST(LayerPasses, CountsTextureUnitsOncePerDistinctTexture) {
    const LayerExpression e = parsed("texture(0) * texture(1) + texture(0) * reflection");
    EXPECT_EQ(layerTextureUnits(e, e.root(), false), 3);
    // A blurred lookup binds the image again, through a mipmapping sampler.
    const LayerExpression blurred = parsed("reflection + blur(reflection, alpha(texture(0)))");
    EXPECT_EQ(layerTextureUnits(blurred, blurred.root(), false), 3);
    EXPECT_TRUE(layersBlur(blurred, false));
    EXPECT_FALSE(layersBlur(blurred, true));
    const LayerExpression b = parsed("base * lighting");
    EXPECT_EQ(layerTextureUnits(b, b.root(), false), 0);
    EXPECT_EQ(layerTextureUnits(b, b.root(), true), 1);
}

TEST(LayerPasses, OnePassWhenTheUnitsSuffice) {
    EXPECT_EQ(passesOf("fresnel(reflection, factor * refraction)", 2), "replace[0 textures]");
    EXPECT_EQ(passesOf("texture(0) * texture(1) * texture(2) * texture(3)", 4),
              "replace[4 textures]"); // Eq. 2
}

TEST(LayerPasses, SplitsFollowingTheGrouping) {
    // Eq. 3: C1 C2 + C3 C4 on two units is two passes joined by a sum.
    EXPECT_EQ(passesOf("texture(0) * texture(1) + texture(2) * texture(3)", 2),
              "replace[2 textures] add[2 textures]");
    // A product of four on two units: modulating passes.
    EXPECT_EQ(passesOf("texture(0) * texture(1) * texture(2) * texture(3)", 2),
              "replace[2 textures] modulate[2 textures]");
    EXPECT_EQ(passesOf("texture(0) * texture(1) * texture(2) * texture(3)", 1),
              "replace[1 textures] modulate[1 textures] modulate[1 textures] "
              "modulate[1 textures]");
    // A sum of sums goes on adding; a difference subtracts each pass of its right side.
    EXPECT_EQ(passesOf("texture(0) + texture(1) + texture(2)", 1),
              "replace[1 textures] add[1 textures] add[1 textures]");
    EXPECT_EQ(passesOf("texture(0) - (texture(1) + texture(2))", 1),
              "replace[1 textures] subtract[1 textures] subtract[1 textures]");
    // A product whose left side is a sum that needs passes: the sum first, then the product.
    EXPECT_EQ(passesOf("texture(0) * (texture(1) + texture(2))", 1),
              "replace[1 textures] add[1 textures] modulate[1 textures]");
    // lerp and fresnel blend one colour by alpha over the other's passes.
    EXPECT_EQ(passesOf("lerp(texture(0) * texture(1), texture(2), alpha(texture(2)))", 2),
              "replace[2 textures] alpha[1 textures, a]");
    EXPECT_EQ(passesOf("lerp(texture(2), texture(0) * texture(1), alpha(texture(2)))", 2),
              "replace[2 textures] alpha[1 textures, 1-a]");
    EXPECT_EQ(passesOf("fresnel(reflection, factor * refraction)", 1),
              "replace[0 textures] alpha[0 textures, 1-F]");
    EXPECT_EQ(passesOf("lerp(base * lighting, fresnel(reflection, factor * refraction), "
                       "transmission)",
                       1, true),
              "replace[0 textures] alpha[0 textures, 1-F] alpha[0 textures, 1-a]");
}

TEST(LayerPasses, DefinitionsOfDefinitionsAreCountedAndSplitOncePerNode) {
    // x40 is texture(0) to the power 2^40 through shared definitions: a walk that did not
    // visit each node once would take 2^40 steps.
    std::string text = "x0 = texture(0) * texture(1);";
    for (int i = 1; i <= 40; ++i)
        text += " x" + std::to_string(i) + " = x" + std::to_string(i - 1) + " * x" +
                std::to_string(i - 1) + ";";
    text += " x40 + reflection";
    const LayerExpression e = parsed(text);
    EXPECT_EQ(layerTextureUnits(e, e.root(), false), 3);
    EXPECT_EQ(passesOf(text, 2), "replace[2 textures] add[0 textures]");
    // At one unit x40 must be split as a product of its terms: refused once they pass 256,
    // not expanded 2^40 times.
    EXPECT_EQ(passesOf(text, 1),
              "refused at 675: '*' has more than 256 terms once its definitions are expanded");
}

TEST(LayerPasses, RefusesWhatBlendingCannotFormNamingTheOperator) {
    // Eq. 4: (C1 + C2)(C3 + C4) with one unit a pass: both sides need passes of their own.
    EXPECT_EQ(passesOf("(texture(0) + texture(1)) * (texture(2) + texture(3))", 1),
              "refused at 27: '*' joins terms that each need passes of their own (2 and 2 "
              "texture units, 1 a pass), which framebuffer blending cannot combine (the "
              "paper's Eq. 4); group the expression so that one side fits a pass, or allow "
              "more units");
    EXPECT_EQ(passesOf("offset(reflection, texture(0), 0.1)", 1),
              "refused at 1: this term alone needs 2 texture units in one pass, more than the "
              "1 a pass has");
}

} // namespace
} // namespace vitrum
