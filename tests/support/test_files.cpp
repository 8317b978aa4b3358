#include "support/test_files.h"

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <vector>

#include <stdlib.h> // mkdtemp (POSIX)

namespace vitrum::test {

namespace {

[[noreturn]] void fail(const std::string& what) {
    std::fprintf(stderr, "test_files: %s\n", what.c_str());
    std::abort();
}

} // namespace

std::filesystem::path makeTempDir(const std::string& tag) {
    std::string pattern =
        (std::filesystem::temp_directory_path() / ("vitrum-" + tag + "-XXXXXX")).string();
    std::vector<char> buffer(pattern.begin(), pattern.end());
    buffer.push_back('\0');
    // mkdtemp (POSIX) makes the name unique across parallel test processes.
    if (mkdtemp(buffer.data()) == nullptr)
        fail("cannot create a temporary directory from " + pattern);
    return std::filesystem::path(buffer.data());
}

void writeFile(const std::filesystem::path& path, std::string_view bytes) {
    std::error_code ec;
    if (path.has_parent_path())
        std::filesystem::create_directories(path.parent_path(), ec);
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out)
        fail("cannot write " + path.string());
}

std::vector<std::uint8_t> readBytes(const std::filesystem::path& path) {
    std::ifstream in(path, std::ios::binary);
    std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                    std::istreambuf_iterator<char>());
    if (!in.good() && !in.eof())
        fail("cannot read " + path.string());
    return bytes;
}

} // namespace vitrum::test
