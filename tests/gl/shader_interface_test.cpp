// The CPU side's shader interface (render/shader_interface.h) against the linked programs:
// every attribute, uniform location, texture unit, buffer binding, output and array size the
// renderer uses is what the GLSL declares, in every variant that declares it.
#include "gl/gl_environment.h"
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
    const auto add = [&](const ProgramKey& key, const Scene& lights, const std::string& label) {
        Result<gl::Program> program = buildProgram(key, lightSum(lights));
        EXPECT_TRUE(program) << label << ": " << program.error().message;
        if (program)
            variants.push_back({label, std::move(program).value()});
    };
    for (const auto geometry : {ProgramKey::kForward, ProgramKey::kWarp, ProgramKey::kChain})
        for (const Shading shading : {kBaseColour, kLit, kMirror, kGlass}) {
            const std::string label =
                "geometry " + std::to_string(geometry) + " shading " + std::to_string(shading);
            add({geometry, shading}, listed, label);
            add({geometry, shading, true, true, false, true}, listed, label + " all");
            if (geometry == ProgramKey::kForward)
                add({geometry, shading}, looped, label + " looped lights");
            if (geometry == ProgramKey::kForward && (shading == kMirror || shading == kGlass))
                add({geometry, shading, false, false, true, false}, listed, label + " grid");
        }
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
    const std::map<std::string, int> arraySizes = {{"warpOffsets", kMaxWarpInterfaces},
                                                   {"warpIndices", kMaxWarpInterfaces + 1},
                                                   {"warpNormals", kMaxWarpInterfaces},
                                                   {"volumePlanes", shader::kMaxVolumePlanes}};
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
    for (const char* name : {"position", "normal", "uv", "color", "baseColorTexture",
                             "reflectionImage", "refractionImage", "reflectionPoints",
                             "refractionPoints", "previousReflection", "previousRefraction",
                             "fragColor", "fragPoint", "Lights", "Lights uniform", "Grid"})
        EXPECT_TRUE(seen.contains(name)) << name << " is in no program";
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
    EXPECT_TRUE(message.find("second.frag:3") != std::string::npos ||  // Mesa
                message.find("second.frag(3)") != std::string::npos)    // NVIDIA
        << message;
    EXPECT_NO_GL_ERROR();
}

TEST(ShaderFiles, DriverLogsGetFileNames) {
    const std::string_view names[] = {"preamble", "a.frag"};
    // Line 10012 is line 12 of source 1 (gl::kLinesPerSource), whatever the string number.
    EXPECT_EQ(gl::nameSourceLines("0:10012(5): error: x\n0:3(2): warning\n", names),
              "a.frag:12(5): error: x\npreamble:3(2): warning\n");
    EXPECT_EQ(gl::nameSourceLines("0(10012) : error C0000: y", names), "a.frag(12) : error C0000: y");
    // Sources without a name, and lines that start otherwise, stay as they are.
    EXPECT_EQ(gl::nameSourceLines("0:70001(1): z\nerror 1:2\n", names), "0:70001(1): z\nerror 1:2\n");
    EXPECT_EQ(gl::nameSourceLines("0:99999999999999999999: w", names),
              "0:99999999999999999999: w");
}

} // namespace
} // namespace vitrum
