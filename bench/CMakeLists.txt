# CPU micro-benchmarks: built with everything, run on purpose (never by ctest); the frame
# benchmarks are `vitrum bench`. See BENCHMARKS.md.

find_package(benchmark REQUIRED)
add_executable(vitrum_cpu_bench cpu_bench.cpp)
target_link_libraries(vitrum_cpu_bench PRIVATE vitrum::plan vitrum::scene vitrum::math
    vitrum::warnings benchmark::benchmark)
