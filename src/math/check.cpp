#include "math/check.h"

#include <cstdio>
#include <cstdlib>

namespace vitrum::detail {

void checkFailed(const char* file, int line, const std::string& what) {
    std::fprintf(stderr, "%s:%d: vitrum internal check failed: %s\n", file, line, what.c_str());
    std::abort();
}

} // namespace vitrum::detail
