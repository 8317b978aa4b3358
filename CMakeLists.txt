cmake_minimum_required(VERSION 3.25)
project(vitrum VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(VITRUM_BUILD_TESTS "Build the tests" ON)
option(VITRUM_WERROR "Treat warnings as errors" OFF)
option(VITRUM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(VITRUM_WITH_TRACER "Build the reference ray tracer (needs Embree); without it, tracing \
reports that it is not built" ON)
option(VITRUM_WITH_WINDOW "Build the GLFW window context (vitrum::window) and the viewer" ON)
option(VITRUM_FUZZ "Build the libFuzzer targets (fuzz/; clang, with the sanitizers)" OFF)

find_package(PkgConfig REQUIRED)
pkg_check_modules(EPOXY REQUIRED IMPORTED_TARGET epoxy)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
if(VITRUM_WITH_WINDOW)
    find_package(glfw3 REQUIRED)
    pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui) # the viewer's panel
endif()
find_package(Threads REQUIRED)
find_path(GLM_INCLUDE_DIR glm/glm.hpp REQUIRED)
find_path(TINYGLTF_INCLUDE_DIR tiny_gltf.h REQUIRED)
find_path(STB_INCLUDE_DIR stb_image.h PATH_SUFFIXES stb REQUIRED)
find_library(STB_LIBRARY stb REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
find_path(NLOHMANN_JSON_INCLUDE_DIR nlohmann/json.hpp REQUIRED)

# Warnings for every target of ours; errors in CI.
add_library(vitrum_warnings INTERFACE)
target_compile_options(vitrum_warnings INTERFACE -Wall -Wextra -Wpedantic
    $<$<BOOL:${VITRUM_WERROR}>:-Werror>)
if(VITRUM_SANITIZE)
    # GCC's maybe-uninitialized analysis gives false positives on ASan-instrumented code.
    target_compile_options(vitrum_warnings INTERFACE -fsanitize=address,undefined
        -fno-omit-frame-pointer -fno-sanitize-recover=undefined -Wno-maybe-uninitialized)
    target_link_options(vitrum_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(VITRUM_FUZZ)
    if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
        message(FATAL_ERROR "VITRUM_FUZZ needs clang (libFuzzer): configure with "
                            "-DCMAKE_CXX_COMPILER=clang++-14 -DCMAKE_C_COMPILER=clang-14")
    endif()
    # Every room is instrumented for coverage and checked; the targets add libFuzzer's main.
    target_compile_options(vitrum_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
        -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
    target_link_options(vitrum_warnings INTERFACE -fsanitize=address,undefined)
endif()
add_library(vitrum::warnings ALIAS vitrum_warnings)

# The rooms' private side: src/, where their own headers live. Linked privately by the rooms
# and by the tests (which reach internals through it), never part of the public interface.
add_library(vitrum_internal INTERFACE)
target_include_directories(vitrum_internal INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/src>)
add_library(vitrum::internal ALIAS vitrum_internal)

# One library a room (../shared/DESIGN.md), each calling only the rooms below it. Each exports
# include/ (the public API) and keeps src/ to itself; vitrum::vitrum is all of them.
function(vitrum_room name)
    cmake_parse_arguments(ROOM "" "" "SOURCES;DEPS;PRIVATE_DEPS" ${ARGN})
    add_library(vitrum_${name} STATIC ${ROOM_SOURCES})
    add_library(vitrum::${name} ALIAS vitrum_${name})
    set_target_properties(vitrum_${name} PROPERTIES EXPORT_NAME ${name})
    target_include_directories(vitrum_${name}
        PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
               $<BUILD_INTERFACE:${GLM_INCLUDE_DIR}>)
    target_link_libraries(vitrum_${name} PUBLIC ${ROOM_DEPS}
        PRIVATE vitrum::warnings vitrum::internal ${ROOM_PRIVATE_DEPS})
    set_property(GLOBAL APPEND PROPERTY VITRUM_ROOMS vitrum_${name})
endfunction()

add_subdirectory(src)
add_subdirectory(bench)
if(VITRUM_WITH_WINDOW)
    add_subdirectory(apps/viewer)
endif()
add_subdirectory(apps/vitrum)
include(cmake/install.cmake)
if(VITRUM_FUZZ)
    add_subdirectory(fuzz)
endif()

if(VITRUM_BUILD_TESTS)
    if(NOT VITRUM_WITH_TRACER)
        message(FATAL_ERROR "the tests compare against the reference tracer: configure with "
                            "-DVITRUM_BUILD_TESTS=OFF to build without it (VITRUM_WITH_TRACER=OFF)")
    endif()
    enable_testing()
    add_subdirectory(tests)
endif()
