// One headless GL context shared by every GL test in the executable; made before the first
// test and destroyed after the last. Tests call `glErrors()` after each step that touches GL.
#pragma once

#include "vitrum/context.h"
#include "gl/shader.h"

#include <gtest/gtest.h>

namespace vitrum::test {

Context& glContext();

#define EXPECT_NO_GL_ERROR() EXPECT_EQ(::vitrum::gl::takeGlErrors(), "")

} // namespace vitrum::test
