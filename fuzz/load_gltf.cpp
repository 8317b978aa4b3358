// libFuzzer target: any bytes loaded as a .gltf whose relative URIs resolve inside
// fuzz/folder (a buffer and a PNG the seeds name): file access stays in that folder.
#include "vitrum/scene_io.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes(data, data + size);
    (void)vitrum::loadSceneFromMemory(bytes, "fuzz.gltf", VITRUM_FUZZ_FOLDER);
    return 0;
}
