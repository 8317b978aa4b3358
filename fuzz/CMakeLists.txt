# libFuzzer targets (VITRUM_FUZZ=ON, clang only): the loader and what runs on what it loads,
# built with AddressSanitizer and UndefinedBehaviorSanitizer. The scene room compiles
# tinygltf from its header (scene/tinygltf_impl.cpp), so the sanitizers see its parsing too.
# `make fuzz` builds and runs them; see fuzz/README.md.
foreach(target load_glb load_gltf plan_scene)
    add_executable(fuzz_${target} ${target}.cpp)
    target_link_libraries(fuzz_${target} PRIVATE vitrum::plan vitrum::scene vitrum::warnings)
    target_compile_definitions(fuzz_${target} PRIVATE
        VITRUM_FUZZ_FOLDER="${CMAKE_CURRENT_SOURCE_DIR}/folder")
    target_link_options(fuzz_${target} PRIVATE -fsanitize=fuzzer)
    list(APPEND VITRUM_FUZZ_TARGETS fuzz_${target})
endforeach()
add_custom_target(fuzz_targets DEPENDS ${VITRUM_FUZZ_TARGETS})
