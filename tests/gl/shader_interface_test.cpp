// The CPU side's shader interface (render/shader_interface.h) against the linked programs:
// every attribute, uniform location, texture unit, buffer binding, output and array size the
// renderer uses is what the GLSL declares, in every variant that declares it.
#include "gl/gl_environment.h"
#include "math/portal_math.h"
#include "render/layer_glsl.h"
#include "render/programs.h"
#include "render/shader_interface.h"
#include "render/shader_sources.h"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

namespace vitrum {
namespace {

struct Variant {
    std::string label;
    gl::Program program;
};

// Every geometry and shading, once with every option off and once with all of them on but the
// grid mapping (which replaces the image matrices); the grid mapping on the portals' shadings;
// and the lights as a loop. Together they hold every slot of the interface.
std::vector<Variant> allVariants() {
    Scene listed;
    listed.lights.resize(2);
    Scene looped;
    looped.lights.resize(kMaxListedLights + 1);
    std::vector<Variant> variants;
    // The built-in expression of the key's shading (clear glass for kGlass), as the renderer
    // would compile it for a material of that kind, unless `glsl` is given.
    const auto builtin = [](Shading shading) {
        Material m;
        m.kind = shading == kGlass    ? MaterialKind::Glass
                 : shading == kMirror ? MaterialKind::Mirror
                 : shading == kLit    ? MaterialKind::Lit
                                      : MaterialKind::Unlit;
        m.transmission = shading == kGlass ? 1.0f : 0.0f;
        const LayerParse parsed = parseLayers(builtinLayers(m));
        const LayerPasses split = splitLayers(parsed.expression, 64, false);
        return layerPassGlsl(split.expression, split.passes.at(0));
    };
    const auto add = [&](const ProgramKey& key, const Scene& lights, const std::string& label,
                         const std::string& glsl = {}) {
        Result<gl::Program> program =
            buildProgram(key, glsl.empty() ? builtin(key.shading) : glsl, lightSum(lights));
        EXPECT_TRUE(program) << label << ": " << program.error().message;
        if (program)
            variants.push_back({label, std::move(program).value()});
    };
    const auto key = [](ProgramKey::Geometry geometry, Shading shading, bool textured = false,
                        bool points = false, bool grid = false, bool fade = false) {
        ProgramKey k;
        k.geometry = geometry;
        k.shading = shading;
        k.textured = textured;
        k.points = points;
        k.grid = grid;
        k.fade = fade;
        return k;
    };
    // A layer expression's pass with two scrolling glTF textures.
    const LayerParse parsed = parseLayers("texture(0, 0.1, 0.0) * texture(1) * base");
    const LayerPasses layered = splitLayers(parsed.expression, 8, true);
    for (const auto geometry : {ProgramKey::kForward, ProgramKey::kWarp, ProgramKey::kChain})
        for (const Shading shading : {kBaseColour, kLit, kMirror, kGlass}) {
            const std::string label =
                "geometry " + std::to_string(geometry) + " shading " + std::to_string(shading);
            add(key(geometry, shading), listed, label);
            add(key(geometry, shading, true, true, false, true), listed, label + " all");
            ProgramKey textures = key(geometry, shading, true);
            textures.layerTextures = 2;
            add(textures, listed, label + " layer textures",
                layerPassGlsl(layered.expression, layered.passes[0]));
            if (geometry == ProgramKey::kForward)
                add(key(geometry, shading), looped, label + " looped lights");
            if (geometry == ProgramKey::kForward && (shading == kMirror || shading == kGlass))
                add(key(geometry, shading, false, false, true, false), listed, label + " grid");
        }
    // Glass that is not clear (t < 1) has a lit term by its transmission.
    Material tinted;
    tinted.kind = MaterialKind::Glass;
    tinted.transmission = 0.5f;
    const LayerParse lerp = parseLayers(builtinLayers(tinted));
    const LayerPasses onePass = splitLayers(lerp.expression, 8, true);
    add(key(ProgramKey::kForward, kGlass, true), listed, "glass with t < 1",
        layerPassGlsl(onePass.expression, onePass.passes[0]));
    // Both portal images blurred.
    const LayerParse blur = parseLayers("blur(reflection, 0.5) + blur(refraction, 0.25)");
    const LayerPasses blurPass = splitLayers(blur.expression, 8, false);
    add(key(ProgramKey::kForward, kGlass), listed, "blurred glass",
        layerPassGlsl(blurPass.expression, blurPass.passes[0]));
    Result<gl::Program> present = buildPresentProgram();
    EXPECT_TRUE(present) << present.error().message;
    if (present)
        variants.push_back({"present", std::move(present).value()});
    return variants;
}

// Built once for the suite, inside the shared context's life.
class ShaderInterface : public ::testing::Test {
protected:
    static void SetUpTestSuite() { built = new std::vector<Variant>(allVariants()); }
    static void TearDownTestSuite() {
        delete built;
        built = nullptr;
    }
    static const std::vector<Variant>& variants() { return *built; }
    static std::vector<Variant>* built;
};
std::vector<Variant>* ShaderInterface::built = nullptr;

TEST_F(ShaderInterface, UniformLocationsAndArraySizesAreTheShadersOwn) {
    const std::map<std::string, int> arraySizes = {
        {"warpOffsets", kMaxWarpInterfaces},
        {"warpIndices", kMaxWarpInterfaces + 1},
        {"warpNormals", kMaxWarpInterfaces},
        {"warpUnfoldedOffsets", kMaxWarpInterfaces},
        {"warpUnfoldedIndices", kMaxWarpInterfaces + 1},
        {"volumePlanes", shader::kMaxVolumePlanes},
        {"portalEdges", shader::kPortalEdgeSets * shader::kMaxPortalEdges}};
    struct Expected {
        const char* name;
        int location;
    };
    const Expected uniforms[] = {
#define VITRUM_EXPECTED(constant, glsl, value) {#glsl, shader::constant},
        VITRUM_SHADER_UNIFORMS(VITRUM_EXPECTED)
#undef VITRUM_EXPECTED
    };
    for (const Expected& uniform : uniforms) {
        int active = 0;
        for (const Variant& v : variants()) {
            // Arrays are named by their first element.
            const std::string name =
                std::string(uniform.name) + (arraySizes.contains(uniform.name) ? "[0]" : "");
            const GLuint index =
                glGetProgramResourceIndex(v.program.id(), GL_UNIFORM, name.c_str());
            if (index == GL_INVALID_INDEX)
                continue; // not used by this variant
            ++active;
            const GLenum properties[] = {GL_LOCATION, GL_ARRAY_SIZE};
            GLint values[2] = {-1, -1};
            glGetProgramResourceiv(v.program.id(), GL_UNIFORM, index, 2, properties, 2, nullptr,
                                   values);
            EXPECT_EQ(values[0], uniform.location) << uniform.name << " in " << v.label;
            const auto size = arraySizes.find(uniform.name);
            EXPECT_EQ(values[1], size == arraySizes.end() ? 1 : size->second)
                << uniform.name << " in " << v.label;
        }
        EXPECT_GT(active, 0) << uniform.name << " is in no program";
    }
    EXPECT_NO_GL_ERROR();
}

TEST_F(ShaderInterface, AttributesUnitsBuffersAndOutputsAreTheShadersOwn) {
    struct Expected {
        const char* name;
        int value;
    };
#define VITRUM_EXPECTED(constant, glsl, value) {#glsl, shader::constant},
    const Expected attributes[] = {VITRUM_SHADER_ATTRIBUTES(VITRUM_EXPECTED)};
    const Expected units[] = {VITRUM_SHADER_TEXTURE_UNITS(VITRUM_EXPECTED)};
    const Expected outputs[] = {VITRUM_SHADER_OUTPUTS(VITRUM_EXPECTED)};
#undef VITRUM_EXPECTED
    std::set<std::string> seen;
    for (const Variant& v : variants()) {
        const GLuint id = v.program.id();
        for (const Expected& a : attributes)
            if (const GLint location = glGetAttribLocation(id, a.name); location >= 0) {
                EXPECT_EQ(location, a.value) << a.name << " in " << v.label;
                seen.insert(a.name);
            }
        for (const Expected& u : units)
            if (const GLint location = glGetUniformLocation(id, u.name); location >= 0) {
                GLint unit = -1;
                glGetUniformiv(id, location, &unit);
                EXPECT_EQ(unit, u.value) << u.name << " in " << v.label;
                seen.insert(u.name);
            }
        for (const Expected& o : outputs)
            if (const GLint location = glGetFragDataLocation(id, o.name); location >= 0) {
                EXPECT_EQ(location, o.value) << o.name << " in " << v.label;
                seen.insert(o.name);
            }
        // Lights: a uniform block where listed, a storage block where looped; the grid's
        // storage block.
        for (const auto& [interface, block, binding] :
             {std::tuple{GL_UNIFORM_BLOCK, "Lights", shader::kLightsBinding},
              std::tuple{GL_SHADER_STORAGE_BLOCK, "Lights", shader::kLightsBinding},
              std::tuple{GL_SHADER_STORAGE_BLOCK, "Grid", shader::kGridBinding}}) {
            const GLuint index = glGetProgramResourceIndex(id, interface, block);
            if (index == GL_INVALID_INDEX)
                continue;
            const GLenum property = GL_BUFFER_BINDING;
            GLint value = -1;
            glGetProgramResourceiv(id, interface, index, 1, &property, 1, nullptr, &value);
            EXPECT_EQ(value, binding) << block << " in " << v.label;
            seen.insert(std::string(block) + (interface == GL_UNIFORM_BLOCK ? " uniform" : ""));
        }
    }
    for (const char* name : {"position",
                             "normal",
                             "uv",
                             "color",
                             "baseColorTexture",
                             "reflectionImage",
                             "refractionImage",
                             "reflectionPoints",
                             "refractionPoints",
                             "previousReflection",
                             "previousRefraction",
                             "frameImage",
                             "reflectionBlur",
                             "refractionBlur",
                             "layerTextures",
                             "fragColor",
                             "fragPoint",
                             "Lights",
                             "Lights uniform",
                             "Grid"})
        EXPECT_TRUE(seen.contains(name)) << name << " is in no program";
    EXPECT_NO_GL_ERROR();
}

std::string_view shaderText(std::string_view name) {
    for (const ShaderFile& file : shaderFiles())
        if (file.name == name)
            return file.text;
    ADD_FAILURE() << name << " is not embedded";
    return {};
}

// fresnel.glsl's fresnelReflectance against the C++ one (math/portal_math.h) that the planner
// and the tracer use: every mode, both sides of three interfaces, cos θ1 from 0 to 1.
TEST(ShaderFiles, GlslFresnelIsTheCppOne) {
    const std::string header = "#version 450 core\n" + shader::glslInterface();
    const std::string fragment = header + std::string(shaderText("fresnel.glsl")) + R"(
layout(location = 0) out vec4 result;
const vec2 media[6] = vec2[](vec2(1.0, 1.5), vec2(1.5, 1.0), vec2(1.0, 1.333), vec2(1.333, 1.0),
                             vec2(1.333, 1.5), vec2(1.5, 1.333));
void main() {
    ivec2 p = ivec2(gl_FragCoord.xy);
    vec2 n = media[p.y % 6];
    result = vec4(fresnelReflectance(p.y / 6, float(p.x) / 64.0, n.x, n.y), 0.0, 0.0, 1.0);
}
)";
    Result<gl::Program> program =
        gl::linkProgram("fresnel twin", header + std::string(shaderText("present.vert")), fragment);
    ASSERT_TRUE(program) << program.error().message;
    const int width = 65, height = 18; // cos 0 to 1 in 64ths; 3 modes × 6 media pairs
    gl::Texture values(GL_TEXTURE_2D);
    glTextureStorage2D(values.id(), 1, GL_R32F, width, height);
    gl::Framebuffer framebuffer;
    glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, values.id(), 0);
    gl::VertexArray vertices;
    glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
    glViewport(0, 0, width, height);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glUseProgram(program->id());
    glBindVertexArray(vertices.id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    std::vector<float> got(static_cast<size_t>(width) * height);
    glGetTextureImage(values.id(), 0, GL_RED, GL_FLOAT, static_cast<GLsizei>(got.size() * 4),
                      got.data());
    glBindVertexArray(0);
    glUseProgram(0);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    const glm::vec2 media[6] = {{1.0f, 1.5f},   {1.5f, 1.0f},   {1.0f, 1.333f},
                                {1.333f, 1.0f}, {1.333f, 1.5f}, {1.5f, 1.333f}};
    const FresnelMode modes[3] = {FresnelMode::Schlick, FresnelMode::Exact, FresnelMode::None};
    static_assert(shader::kFresnelSchlick == 0 && shader::kFresnelExact == 1 &&
                  shader::kFresnelNone == 2);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            const glm::vec2 n = media[y % 6];
            const float expected =
                fresnelReflectance(modes[y / 6], static_cast<float>(x) / 64.0f, n.x, n.y);
            ASSERT_NEAR(got[static_cast<size_t>(y) * width + x], expected, 2e-5f)
                << "mode " << y / 6 << ", n " << n.x << " to " << n.y << ", cos " << x << "/64";
        }
    EXPECT_NO_GL_ERROR();
}

// The embedded files are the files of src/render/shaders/, all of them, as they are.
TEST(ShaderFiles, EmbeddedShadersAreTheSourceFiles) {
    const std::filesystem::path folder =
        std::filesystem::path(VITRUM_SOURCE_DIR) / "src/render/shaders";
    std::set<std::string> onDisk;
    for (const auto& entry : std::filesystem::directory_iterator(folder))
        onDisk.insert(entry.path().filename().string());
    std::set<std::string> embedded;
    for (const ShaderFile& file : shaderFiles()) {
        embedded.insert(std::string(file.name));
        std::ifstream in(folder / file.name, std::ios::binary);
        std::stringstream text;
        text << in.rdbuf();
        EXPECT_EQ(text.str(), file.text) << file.name;
    }
    EXPECT_EQ(embedded, onDisk);
}

TEST(ShaderFiles, CompileErrorsNameTheFileAndLine) {
    const std::string_view names[] = {"preamble", "first.frag", "second.frag"};
    Result<gl::Program> program = gl::linkProgram(
        "lines", "#version 450 core\nvoid main() { gl_Position = vec4(0); }", {}, {},
        "#version 450 core\n#line 10001\nvoid f() {}\n#line 20001\n\n\nvoid main() { nothing(); }",
        names);
    ASSERT_FALSE(program);
    const std::string& message = program.error().message;
    EXPECT_TRUE(message.find("second.frag:3") != std::string::npos || // Mesa
                message.find("second.frag(3)") != std::string::npos)  // NVIDIA
        << message;
    EXPECT_NO_GL_ERROR();
}

TEST(ShaderFiles, DriverLogsGetFileNames) {
    const std::string_view names[] = {"preamble", "a.frag"};
    // Line 10012 is line 12 of source 1 (gl::kLinesPerSource), whatever the string number.
    EXPECT_EQ(gl::nameSourceLines("0:10012(5): error: x\n0:3(2): warning\n", names),
              "a.frag:12(5): error: x\npreamble:3(2): warning\n");
    EXPECT_EQ(gl::nameSourceLines("0(10012) : error C0000: y", names),
              "a.frag(12) : error C0000: y");
    // Sources without a name, and lines that start otherwise, stay as they are.
    EXPECT_EQ(gl::nameSourceLines("0:70001(1): z\nerror 1:2\n", names),
              "0:70001(1): z\nerror 1:2\n");
    EXPECT_EQ(gl::nameSourceLines("0:99999999999999999999: w", names), "0:99999999999999999999: w");
}

} // namespace
} // namespace vitrum
