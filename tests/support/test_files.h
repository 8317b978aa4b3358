// Temporary files for tests.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace vitrum::test {

// A new empty directory under the system's temporary folder, unique to this call (tests run as
// parallel processes), named after `tag`. It is left behind for inspection after a failure.
std::filesystem::path makeTempDir(const std::string& tag);

// Writes `bytes` to `path` (replacing it), creating its parent folders; aborts the test
// program when it cannot, since no test can go on without its input.
void writeFile(const std::filesystem::path& path, std::string_view bytes);

// The whole file; aborts the test program when it cannot be read.
std::vector<std::uint8_t> readBytes(const std::filesystem::path& path);

} // namespace vitrum::test
