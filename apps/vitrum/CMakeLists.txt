# The command-line program: the public API (vitrum::vitrum), as any outside program, and the
# benchmark scenes of bench/.
add_executable(vitrum main.cpp commands.cpp bench.cpp view.cpp)
target_include_directories(vitrum PRIVATE ${CLI11_INCLUDE_DIR} ${NLOHMANN_JSON_INCLUDE_DIR})
target_link_libraries(vitrum PRIVATE vitrum::vitrum vitrum_bench_scenes vitrum::warnings)
# `vitrum view`, where the window context is built.
if(TARGET vitrum_viewer)
    target_link_libraries(vitrum PRIVATE vitrum_viewer)
    target_compile_definitions(vitrum PRIVATE VITRUM_WITH_VIEWER=1)
endif()
