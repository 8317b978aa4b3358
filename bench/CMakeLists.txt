# The scenes the frame benchmarks (`vitrum bench`) time, built with the public API (and the
# invariant check of math/check.h).
add_library(vitrum_bench_scenes STATIC scenes.cpp)
target_include_directories(vitrum_bench_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vitrum_bench_scenes PUBLIC vitrum::scene PRIVATE vitrum::internal vitrum::warnings)

# CPU micro-benchmarks of the planner's internals: built with everything, run on purpose
# (never by ctest). See BENCHMARKS.md.
find_package(benchmark REQUIRED)
add_executable(vitrum_cpu_bench cpu_bench.cpp)
target_link_libraries(vitrum_cpu_bench PRIVATE vitrum::plan vitrum::scene vitrum::math
    vitrum::internal vitrum::warnings benchmark::benchmark)

# The rasterizer's floor: a frame and portal images each textured once, with GL alone. Run on
# purpose (never by ctest); BENCHMARKS.md, "The rasterizer's floor".
add_executable(vitrum_fill_floor fill_floor.cpp)
target_link_libraries(vitrum_fill_floor PRIVATE vitrum::gl vitrum::warnings)
