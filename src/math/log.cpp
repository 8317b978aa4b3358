// The log lives in the lowest room so that every room may warn.
#include "vitrum/log.h"

#include <cstdio>
#include <string>

namespace vitrum {
namespace {

LogSink& currentSink() {
    static LogSink sink;
    return sink;
}

const char* levelName(LogLevel level) {
    switch (level) {
    case LogLevel::Debug: return "debug";
    case LogLevel::Info: return "info";
    case LogLevel::Warning: return "warning";
    case LogLevel::Error: return "error";
    }
    return "?";
}

} // namespace

void setLogSink(LogSink sink) { currentSink() = std::move(sink); }

void log(LogLevel level, std::string_view message) {
    if (currentSink()) {
        currentSink()(level, message);
        return;
    }
    if (level == LogLevel::Debug)
        return;
    std::fprintf(stderr, "vitrum: %s: %.*s\n", levelName(level), static_cast<int>(message.size()),
                 message.data());
}

} // namespace vitrum
