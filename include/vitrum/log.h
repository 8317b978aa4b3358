// Where the library's warnings and diagnostics go (the GL driver's KHR_debug messages, skipped
// geometry). By default they are written to stderr as "vitrum: warning: ..."; a program may
// redirect them, for example to collect them in a test.
#pragma once

#include <functional>
#include <string_view>

namespace vitrum {

enum class LogLevel { Debug, Info, Warning, Error };

using LogSink = std::function<void(LogLevel, std::string_view)>;

// Replaces the sink; an empty function restores the default. Not thread-safe: set it before
// rendering starts.
void setLogSink(LogSink sink);
void log(LogLevel level, std::string_view message);

} // namespace vitrum
