// Errors for bad input: a value that is either the result or one message naming the file, the
// object and the reason. The library returns these instead of aborting; only the apps turn them
// into an exit code.
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace vitrum {

struct Error {
    std::string message;
};

template <class T> class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { return std::get<0>(state_); }
    const T& value() const& { return std::get<0>(state_); }
    T&& value() && { return std::get<0>(std::move(state_)); }
    const Error& error() const { return std::get<1>(state_); }

    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }

private:
    std::variant<T, Error> state_;
};

// A setting out of range: the member, in words, its value as text and the reason. The
// library's checks (findProblem for render and trace settings, the metrics' search radius)
// return these; programs that take settings from their users name the value their own way
// and give the reason as it is (vitrum's CLI: "--max-depth 65: must be 0 to 64").
struct SettingProblem {
    std::string setting; // the member: "maxDepth"; "size" for width and height
    std::string name;    // in words: "max depth"
    std::string value;   // as read: "65", "nan", "1280x0", "grid:0"
    std::string reason;  // "must be 0 to 64"
};

// "max depth 65: must be 0 to 64".
inline std::string describe(const SettingProblem& problem) {
    return problem.name + " " + problem.value + ": " + problem.reason;
}

// For operations that produce nothing but may fail.
class [[nodiscard]] Status {
public:
    Status() = default;
    Status(Error error) : error_(std::move(error)), failed_(true) {}

    bool ok() const { return !failed_; }
    explicit operator bool() const { return ok(); }
    const Error& error() const { return error_; }

private:
    Error error_;
    bool failed_ = false;
};

} // namespace vitrum
