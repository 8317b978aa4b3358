// How the glTF loader refuses bad input. Checks run deep inside the validation, so a refusal is
// thrown as a Refusal and turned into one vitrum::Error ("FILE: OBJECT: reason") at the loader's
// entry points; it never leaves the library.
#pragma once

#include "vitrum/geometry.h" // formatNumber

#include <cstddef>
#include <cstdio>
#include <string>

namespace vitrum::gltf {

// Deliberately not a std::exception, so that handlers for parser exceptions never catch it.
struct Refusal {
    std::string object; // e.g. `accessors[2] "Cube_pos"`, or "file", "GLB", "JSON"
    std::string reason;
};

[[noreturn]] inline void refuse(std::string object, std::string reason) {
    throw Refusal{std::move(object), std::move(reason)};
}

// A name in double quotes, with quotes and control characters escaped so that a message stays
// on one line whatever the file holds.
inline std::string quoted(const std::string& text) {
    static const char* hex = "0123456789abcdef";
    std::string out = "\"";
    for (char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') {
            out += '\\';
            out += c;
        } else if (u < 0x20 || u == 0x7f) {
            out += "\\x";
            out += hex[u >> 4];
            out += hex[u & 15];
        } else {
            out += c;
        }
    }
    return out + "\"";
}

// Shortest readable form of a number from the file ("0.5", "1e+39").
// `array[index]`, followed by the object's quoted name when it has one.
inline std::string objectName(const char* array, std::size_t index, const std::string& name = {}) {
    std::string out = std::string(array) + "[" + std::to_string(index) + "]";
    if (!name.empty())
        out.append(" ").append(quoted(name)); // not " " + ...: GCC 12 warns falsely (restrict)
    return out;
}

} // namespace vitrum::gltf
