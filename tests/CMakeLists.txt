find_package(GTest REQUIRED)
include(GoogleTest)

# CPU-only unit tests: no GL context, always run.
file(GLOB VITRUM_UNIT_TEST_SOURCES CONFIGURE_DEPENDS
    math/*_test.cpp image/*_test.cpp scene/*_test.cpp plan/*_test.cpp trace/*_test.cpp
    render/*_test.cpp)
add_executable(vitrum_unit_tests ${VITRUM_UNIT_TEST_SOURCES} support/test_files.cpp
    support/golden.cpp)
target_link_libraries(vitrum_unit_tests PRIVATE vitrum::trace vitrum::plan vitrum::scene
    vitrum::math vitrum::image vitrum::internal vitrum::warnings GTest::gtest_main)
target_include_directories(vitrum_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests
    ${NLOHMANN_JSON_INCLUDE_DIR})
target_compile_definitions(vitrum_unit_tests PRIVATE
    VITRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(vitrum_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")

# GL tests: one headless context (EGL) shared by the executable; label "gl".
file(GLOB VITRUM_GL_TEST_SOURCES CONFIGURE_DEPENDS gl/*_test.cpp)
add_executable(vitrum_gl_tests ${VITRUM_GL_TEST_SOURCES} gl/gl_environment.cpp
    support/test_files.cpp support/golden.cpp)
target_link_libraries(vitrum_gl_tests PRIVATE vitrum::render vitrum::trace vitrum::gl
    vitrum::scene vitrum::image vitrum::internal vitrum::warnings
    GTest::gtest_main)
target_include_directories(vitrum_gl_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(vitrum_gl_tests PRIVATE VITRUM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set(VITRUM_GL_TEST_ENVIRONMENT "")
if(VITRUM_SANITIZE)
    # See tests/support/no_dlclose.c. The ASan runtime must stay first in the preload list.
    add_library(vitrum_no_dlclose SHARED support/no_dlclose.c)
    set_target_properties(vitrum_no_dlclose PROPERTIES
        LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
    add_dependencies(vitrum_gl_tests vitrum_no_dlclose)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so
        OUTPUT_VARIABLE VITRUM_ASAN_RUNTIME OUTPUT_STRIP_TRAILING_WHITESPACE)
    set(VITRUM_GL_TEST_ENVIRONMENT
        "LD_PRELOAD=${VITRUM_ASAN_RUNTIME} ${CMAKE_CURRENT_BINARY_DIR}/libvitrum_no_dlclose.so")
    # See tests/support/asan_options.c. The GL tests carry the option in the executable:
    # gtest_discover_tests cannot pass a second environment variable.
    target_sources(vitrum_gl_tests PRIVATE support/asan_options.c)
    set(VITRUM_CLI_ASAN_OPTIONS "ASAN_OPTIONS=intercept_tls_get_addr=0")
endif()
gtest_discover_tests(vitrum_gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "gl"
    ENVIRONMENT "${VITRUM_GL_TEST_ENVIRONMENT}")

# The command line: bad input refused in one line, good input rendered.
add_test(NAME cli COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/cli_test.sh $<TARGET_FILE:vitrum>)
set_tests_properties(cli PROPERTIES LABELS "cli;gl" TIMEOUT 300
    ENVIRONMENT "${VITRUM_GL_TEST_ENVIRONMENT};${VITRUM_CLI_ASAN_OPTIONS}")

# The soak, short: four scenes loaded, drawn and unloaded in turn with the cache evicting; the
# run fails on a GL object not given back or a GL error (bench/soak.sh runs the long one).
add_test(NAME soak_short COMMAND $<TARGET_FILE:vitrum> bench soak --frames 120 --frames-per-visit 30
    --size 64x36 default ${PROJECT_SOURCE_DIR}/scenes/glass_cube.glb
    ${PROJECT_SOURCE_DIR}/scenes/facing_mirrors.glb ${PROJECT_SOURCE_DIR}/scenes/layer_gallery.glb)
set_tests_properties(soak_short PROPERTIES LABELS "gl" TIMEOUT 300
    ENVIRONMENT "${VITRUM_GL_TEST_ENVIRONMENT};${VITRUM_CLI_ASAN_OPTIONS}")

# Memcheck over one frame of the default scene with every refraction in vertex mode and every
# reflection exact: the GL programs' machine code (llvmpipe's) reads no memory outside what
# the driver allocated. AddressSanitizer catches such a read only where it leaves mapped
# memory (it did, now and then, in soak_short); Memcheck checks every one. Not under the
# sanitizers, which Memcheck cannot run beside. About two minutes of one core.
find_program(VITRUM_VALGRIND valgrind)
if(VITRUM_VALGRIND AND NOT VITRUM_SANITIZE)
    add_test(NAME memcheck_vertex_mode_frame COMMAND ${VITRUM_VALGRIND} --error-exitcode=1
        --leak-check=no --suppressions=${PROJECT_SOURCE_DIR}/tests/support/valgrind.supp
        $<TARGET_FILE:vitrum> render --size 64x36 --frames 1 --vertex-min-worth 0
        --exact-reflection-min-worth 0 --out ${CMAKE_CURRENT_BINARY_DIR}/memcheck/frame.png)
    set_tests_properties(memcheck_vertex_mode_frame PROPERTIES LABELS "gl" TIMEOUT 600)
elseif(NOT VITRUM_SANITIZE)
    message(STATUS "valgrind not found: memcheck_vertex_mode_frame not registered "
        "(scripts/setup.sh installs it)")
endif()

# The viewer: its window-free pieces, and the window itself in a virtual X display.
if(TARGET vitrum_viewer)
    add_executable(vitrum_viewer_tests viewer/viewer_test.cpp)
    target_link_libraries(vitrum_viewer_tests PRIVATE vitrum_viewer vitrum::warnings
        GTest::gtest_main)
    gtest_discover_tests(vitrum_viewer_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "unit")
    add_test(NAME viewer COMMAND ${PROJECT_SOURCE_DIR}/tests/viewer/viewer_test.sh
        $<TARGET_FILE:vitrum>)
    set_tests_properties(viewer PROPERTIES LABELS "viewer;gl" TIMEOUT 300
        ENVIRONMENT "${VITRUM_GL_TEST_ENVIRONMENT};${VITRUM_CLI_ASAN_OPTIONS}")
endif()

# The Khronos validator accepts the exported default scene and the example scenes with no
# errors (needs the npm package that scripts/setup.sh installs).
add_test(NAME gltf_validator_default_scene
    COMMAND ${CMAKE_COMMAND} -DVITRUM=$<TARGET_FILE:vitrum> -DSOURCE=${PROJECT_SOURCE_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/validator -P ${PROJECT_SOURCE_DIR}/tests/validate_gltf.cmake)
set_tests_properties(gltf_validator_default_scene PROPERTIES LABELS "validator" TIMEOUT 120)

# The installed package: examples/embed built by a project of its own with find_package(vitrum).
add_test(NAME install_and_embed
    COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSOURCE=${PROJECT_SOURCE_DIR}
            -DOUT=${CMAKE_CURRENT_BINARY_DIR}/install_test -DCONFIG=${CMAKE_BUILD_TYPE}
            -P ${PROJECT_SOURCE_DIR}/tests/install_test.cmake)
# Under the sanitizers, cmake itself runs with the ASan runtime preloaded: no leak checks here
# (the GL and CLI tests check the library's).
set_tests_properties(install_and_embed PROPERTIES LABELS "install;gl" TIMEOUT 300
    ENVIRONMENT "${VITRUM_GL_TEST_ENVIRONMENT};ASAN_OPTIONS=detect_leaks=0")
