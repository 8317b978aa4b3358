// The inputs the fuzzers (fuzz/) and people found crashes with, kept in fuzz/regressions/TARGET
// and replayed here under the ordinary builds (and the sanitizer build): each loads as its
// target loads it, or is refused in one line naming the file.
#include "vitrum/frame_plan.h"
#include "vitrum/scene_io.h"

#include "support/test_files.h"

#include <gtest/gtest.h>

#include <filesystem>

namespace vitrum {
namespace {

namespace fs = std::filesystem;

TEST(FuzzRegressions, EachKeptInputLoadsOrIsRefusedInOneLine) {
    const fs::path fuzz = fs::path(VITRUM_SOURCE_DIR) / "fuzz";
    int replayed = 0;
    for (const char* target : {"load_glb", "load_gltf", "plan_scene"}) {
        const fs::path kept = fuzz / "regressions" / target;
        if (!fs::is_directory(kept))
            continue;
        for (const fs::directory_entry& entry : fs::directory_iterator(kept)) {
            SCOPED_TRACE(entry.path().string());
            const std::string name = std::string(target) == "load_glb" ? "fuzz.glb" : "fuzz.gltf";
            const fs::path folder = name == "fuzz.glb" ? fs::path() : fuzz / "folder";
            Result<Scene> scene = loadSceneFromMemory(test::readBytes(entry.path()), name, folder);
            ++replayed;
            if (!scene) {
                EXPECT_EQ(scene.error().message.rfind(name + ": ", 0), 0u) << scene.error().message;
                EXPECT_EQ(scene.error().message.find('\n'), std::string::npos);
                continue;
            }
            RenderSettings settings;
            settings.width = 64;
            settings.height = 48;
            for (const Camera& camera : scene->cameras)
                EXPECT_FALSE(planFrame(*scene, camera, settings).views.empty());
        }
    }
    EXPECT_GT(replayed, 0);
}

} // namespace
} // namespace vitrum
