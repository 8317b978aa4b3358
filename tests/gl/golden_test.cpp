// The golden images: each view of tests/golden/goldens.txt rendered with the default settings
// and held to the rule of tests/golden/README.md against its approved image. On failure the
// actual image and the difference go to golden-failures/ in the build folder. With
// VITRUM_GOLDEN_OUT=DIR set, each actual image is written to DIR/NAME.png instead, for
// scripts/approve_goldens.py.
#include "gl/gl_environment.h"
#include "support/golden.h"
#include "vitrum/renderer.h"
#include "vitrum/scene_io.h"

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace vitrum {
namespace {

namespace fs = std::filesystem;

TEST(GoldenImages, EachViewRendersAsItsApprovedImage) {
    const fs::path source = VITRUM_SOURCE_DIR;
    const char* candidates = std::getenv("VITRUM_GOLDEN_OUT");
    // Goldens hold one driver's pixels: tests/golden/RENDERER names it (the first word of
    // GL_RENDERER when they were approved). Another rasterizer is skipped, saying so.
    std::ifstream approvedOn(source / "tests" / "golden" / "RENDERER");
    std::string renderer;
    approvedOn >> renderer;
    ASSERT_FALSE(renderer.empty()) << "tests/golden/RENDERER names no renderer";
    const std::string here = test::glContext().info().renderer;
    if (!candidates && here.substr(0, here.find(' ')) != renderer)
        GTEST_SKIP() << "the golden images were approved on " << renderer << "; this GL is "
                     << here << " (VITRUM_EGL_PLATFORM=surfaceless uses Mesa's llvmpipe)";
    const std::vector<test::GoldenView> views =
        test::readGoldenViews(source / "tests" / "golden" / "goldens.txt");
    ASSERT_FALSE(views.empty());
    for (const test::GoldenView& view : views) {
        SCOPED_TRACE(view.name);
        Result<Scene> scene = view.scene == "default" ? Result<Scene>(makeDefaultScene())
                                                      : loadScene(source / view.scene);
        ASSERT_TRUE(scene) << scene.error().message;
        ASSERT_FALSE(scene->cameras.empty());
        const Camera* camera = &scene->cameras[0];
        for (const Camera& c : scene->cameras)
            if (c.name == view.camera)
                camera = &c;
        ASSERT_TRUE(view.camera == "-" || camera->name == view.camera) << view.camera;
        Result<std::unique_ptr<Renderer>> renderer = Renderer::create(*scene);
        ASSERT_TRUE(renderer) << renderer.error().message;
        RenderSettings settings;
        settings.width = view.width;
        settings.height = view.height;
        ASSERT_TRUE((*renderer)->renderFrame(*camera, settings));
        const Image8 actual = toSrgb8((*renderer)->readFrame());
        if (candidates) {
            ASSERT_TRUE(writePng(fs::path(candidates) / (view.name + ".png"), actual));
            continue;
        }
        const fs::path goldenPath = source / "tests" / "golden" / (view.name + ".png");
        Result<Image8> golden = readPng(goldenPath);
        ASSERT_TRUE(golden) << golden.error().message
                            << " (scripts/approve_goldens.py makes golden images)";
        const test::GoldenComparison comparison = test::compareToGolden(*golden, actual);
        if (!comparison.passes()) {
            const fs::path failures = fs::current_path() / "golden-failures";
            fs::create_directories(failures);
            ASSERT_TRUE(writePng(failures / (view.name + "-actual.png"), actual));
            ASSERT_TRUE(writePng(failures / (view.name + "-difference.png"),
                                 test::goldenDifference(*golden, actual)));
            ADD_FAILURE() << goldenPath.string() << ": " << comparison.describe()
                          << "; the actual image and the difference are in " << failures.string();
        }
    }
    EXPECT_NO_GL_ERROR();
}

} // namespace
} // namespace vitrum
