// libFuzzer target: any bytes loaded as a binary glTF (.glb) from memory. No file may be
// read (the scene has no folder); the loader must refuse or load, never crash or leak.
#include "vitrum/scene_io.h"

#include <cstddef>
#include <cstdint>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::vector<std::uint8_t> bytes(data, data + size);
    (void)vitrum::loadSceneFromMemory(bytes, "fuzz.glb", {});
    return 0;
}
