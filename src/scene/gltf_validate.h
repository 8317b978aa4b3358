// Validation of a glTF file, by the Khronos glTF-Validator's issue codes, in two passes:
// the raw JSON before tinygltf parses it (what tinygltf 2.7 would mishandle while parsing:
// files outside the folder, image bufferViews it reads unchecked, sizes it trusts), and every
// object of the parsed model before the loader reads any data through it. Refusals are thrown
// as gltf::Refusal (gltf_refusal.h).
#pragma once

#include "scene/gltf_container.h"

#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

namespace vitrum::gltf {

void checkBeforeParsing(const nlohmann::json& root, const Container& container,
                        const UriSandbox& sandbox);

// After this, every index in the model is in range, every accessor lies inside its buffer
// view and buffer with the type its use needs, every index value is below its vertex count,
// the node graph is a forest and every transform is finite.
void checkModel(const tinygltf::Model& model);

// Bytes per component of a glTF componentType, 0 for an unknown one.
int componentBytes(int componentType);

} // namespace vitrum::gltf
