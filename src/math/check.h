// Invariant checks, in the manner of pbrt's CHECK: for what must never happen whatever the
// input (a broken invariant is a bug in vitrum), aborting with the condition, the place and,
// for comparisons, both values. Bad input is never checked this way: it is a returned Error.
#pragma once

#include <sstream>
#include <string>

namespace vitrum::detail {

[[noreturn]] void checkFailed(const char* file, int line, const std::string& what);

template <class A, class B>
[[noreturn]] void comparisonFailed(const char* file, int line, const char* expression, const A& a,
                                   const B& b) {
    std::ostringstream out;
    out << expression << " (" << a << " against " << b << ")";
    checkFailed(file, line, out.str());
}

} // namespace vitrum::detail

#define VITRUM_CHECK(condition)                                                                    \
    ((condition) ? static_cast<void>(0)                                                            \
                 : ::vitrum::detail::checkFailed(__FILE__, __LINE__, #condition))

#define VITRUM_CHECK_COMPARE(a, op, b)                                                             \
    do {                                                                                           \
        const auto& vitrumCheckA = (a);                                                            \
        const auto& vitrumCheckB = (b);                                                            \
        if (!(vitrumCheckA op vitrumCheckB))                                                       \
            ::vitrum::detail::comparisonFailed(__FILE__, __LINE__, #a " " #op " " #b,              \
                                               vitrumCheckA, vitrumCheckB);                        \
    } while (false)

// A Status that must be ok (a scene made in code must meet the contract), its error printed.
#define VITRUM_CHECK_OK(status)                                                                    \
    do {                                                                                           \
        if (const auto& vitrumCheckStatus = (status); !vitrumCheckStatus)                          \
            ::vitrum::detail::checkFailed(__FILE__, __LINE__,                                      \
                                          std::string(#status ": ") +                              \
                                              vitrumCheckStatus.error().message);                  \
    } while (false)

#define VITRUM_CHECK_EQ(a, b) VITRUM_CHECK_COMPARE(a, ==, b)
#define VITRUM_CHECK_LT(a, b) VITRUM_CHECK_COMPARE(a, <, b)
#define VITRUM_CHECK_LE(a, b) VITRUM_CHECK_COMPARE(a, <=, b)
