# The viewer behind `vitrum view`: a window (GLFW), a panel (Dear ImGui) and the public API.
# Its window and panel libraries are linked here and nowhere else.
add_library(vitrum_viewer STATIC viewer.cpp panel.cpp fly_camera.cpp path_recorder.cpp)
target_include_directories(vitrum_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(vitrum_viewer PUBLIC vitrum::vitrum
    PRIVATE vitrum::window PkgConfig::IMGUI glfw PkgConfig::EPOXY ${CMAKE_DL_LIBS}
            vitrum::warnings)
