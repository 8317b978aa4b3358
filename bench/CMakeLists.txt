# Benchmarks: built with everything, run on purpose (never by ctest). See BENCHMARKS.md.
add_executable(vitrum_portal_bench portal_bench.cpp)
target_link_libraries(vitrum_portal_bench PRIVATE vitrum::render vitrum::plan vitrum::scene
    vitrum::gl vitrum::warnings)

find_package(benchmark REQUIRED)
add_executable(vitrum_cpu_bench cpu_bench.cpp)
target_link_libraries(vitrum_cpu_bench PRIVATE vitrum::plan vitrum::scene vitrum::math
    vitrum::warnings benchmark::benchmark)
