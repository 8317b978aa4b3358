// Reading and writing scenes as glTF 2.0, and the built-in default scene.
#pragma once

#include "vitrum/error.h"
#include "vitrum/scene.h"

#include <cstdint>
#include <filesystem>

namespace vitrum {

// What loading one file may allocate, whatever the file's size: a PNG of a few KB can decode
// to a GiB, and accessors may share one buffer view, so a small file can name a huge mesh many
// times over. A file beyond a limit is refused naming the object that crossed it, before the
// memory is taken.
struct LoadLimits {
    // Decoded textures (RGBA8, 4 bytes a pixel), all of the file's together: one 16384² image.
    std::uint64_t imageBytes = std::uint64_t{1} << 30;
    // The meshes' vertices (48 bytes each) and indices (4 bytes), as loaded: strips and fans
    // unrolled, flat-shaded primitives a vertex a corner.
    std::uint64_t geometryBytes = std::uint64_t{1} << 30;
};

// Loads a .gltf (with its buffers and images) or a .glb by ../shared/SCENES.md. Every glTF
// object is validated before use; files outside the scene's folder are never read. On bad
// input returns one message "FILE: OBJECT: reason" and never aborts.
Result<Scene> loadScene(const std::filesystem::path& path, const LoadLimits& limits = {});

// Loads from bytes already in memory; `name` stands for the file in messages and `folder` is
// where relative URIs resolve (empty: none may be used).
Result<Scene> loadSceneFromMemory(const std::vector<std::uint8_t>& bytes, const std::string& name,
                                  const std::filesystem::path& folder,
                                  const LoadLimits& limits = {});

// Writes the scene as one binary glTF (.glb), embedding its textures as PNG; the file is
// written whole or not at all.
Status saveSceneGlb(const Scene& scene, const std::filesystem::path& path);

// The paper's Figure 9 set, made in code: a closed textured room with a glass cube and a wall
// mirror, lit, with named cameras.
Scene makeDefaultScene();

// Derives what the loader and the scene builders leave out: the portals (SCENES.md
// "Portals"), and the one implicit cell when the scene has none. Geometry that cannot form a
// portal (zero area) is skipped. Returns an error naming the object for contract breaks.
Status finalizeScene(Scene& scene);

} // namespace vitrum
