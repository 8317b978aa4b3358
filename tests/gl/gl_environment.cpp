#include "gl/gl_environment.h"

#include "vitrum/log.h"

#include <cstdio>
#include <cstdlib>
#include <memory>

namespace vitrum::test {
namespace {

std::unique_ptr<Context> context;

class GlEnvironment : public ::testing::Environment {
public:
    void SetUp() override {
        Result<std::unique_ptr<Context>> created = createHeadlessContext();
        if (!created) {
            std::fprintf(stderr, "GL tests need a headless OpenGL 4.5 context: %s\n",
                         created.error().message.c_str());
            std::exit(1);
        }
        context = std::move(created).value();
        // A driver error during any test is a failure of that test.
        setLogSink([](LogLevel level, std::string_view message) {
            if (level == LogLevel::Error)
                ADD_FAILURE() << "GL debug message: " << message;
        });
    }
    void TearDown() override {
        setLogSink({});
        context.reset();
    }
};

const auto* registered = ::testing::AddGlobalTestEnvironment(new GlEnvironment);

} // namespace

Context& glContext() { return *context; }

} // namespace vitrum::test
