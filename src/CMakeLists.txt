vitrum_room(math SOURCES math/camera_math.cpp math/check.cpp math/log.cpp math/portal_math.cpp)

vitrum_room(image SOURCES image/image.cpp image/metrics.cpp image/pfm.cpp
    PRIVATE_DEPS ${STB_LIBRARY} Threads::Threads)
target_include_directories(vitrum_image PRIVATE ${STB_INCLUDE_DIR})

vitrum_room(scene
    SOURCES scene/scene.cpp scene/tinygltf_impl.cpp scene/gltf_loader.cpp scene/portals.cpp
            scene/gltf_container.cpp scene/gltf_validate.cpp
            scene/default_scene.cpp scene/gltf_writer.cpp scene/shapes.cpp
            scene/media.cpp scene/camera_path.cpp scene/layers.cpp scene/volumes.cpp
    DEPS vitrum::math vitrum::image
    PRIVATE_DEPS ${STB_LIBRARY})
target_include_directories(vitrum_scene PRIVATE ${TINYGLTF_INCLUDE_DIR} ${STB_INCLUDE_DIR}
    ${NLOHMANN_JSON_INCLUDE_DIR})

vitrum_room(plan
    SOURCES plan/view_tree.cpp plan/settings.cpp plan/draw_list.cpp plan/portal_grid.cpp
            plan/frame_plan.cpp plan/atlas.cpp
    DEPS vitrum::scene vitrum::math)

vitrum_room(gl SOURCES gl/context.cpp gl/egl_context.cpp gl/shader.cpp gl/object_counts.cpp
    DEPS vitrum::math PkgConfig::EPOXY PkgConfig::EGL)

# The windowed context lives apart so that only programs with windows link GLFW.
if(VITRUM_WITH_WINDOW)
    vitrum_room(window SOURCES gl/glfw_context.cpp DEPS vitrum::gl PRIVATE_DEPS glfw)
endif()

# The GLSL files, embedded into the render library as strings (render/shader_sources.h).
set(VITRUM_SHADERS forward.vert warp.vert refracted_path.glsl warp.tesc warp.tese fresnel.glsl
    surface.frag present.vert present.frag)
list(TRANSFORM VITRUM_SHADERS PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/render/shaders/
    OUTPUT_VARIABLE VITRUM_SHADER_PATHS)
string(REPLACE ";" "," VITRUM_SHADER_LIST "${VITRUM_SHADERS}") # one argument of the command
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
    COMMAND ${CMAKE_COMMAND} -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
        -DSOURCE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/render/shaders -DSHADERS=${VITRUM_SHADER_LIST}
        -P ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    DEPENDS ${VITRUM_SHADER_PATHS} ${PROJECT_SOURCE_DIR}/cmake/embed_shaders.cmake
    COMMENT "Embedding the shaders")

vitrum_room(render
    SOURCES render/renderer.cpp render/gpu_scene.cpp render/programs.cpp
            render/profiler.cpp render/shader_interface.cpp render/targets.cpp
            render/layer_glsl.cpp
            ${CMAKE_CURRENT_BINARY_DIR}/shader_sources.cpp
    DEPS vitrum::plan vitrum::scene vitrum::gl vitrum::image)


# The reference ray tracer (Embree), beside the renderer: the same scene by the same rules.
# Without it, traceFrame says so.
if(VITRUM_WITH_TRACER)
    find_package(embree 3 REQUIRED)
    vitrum_room(trace SOURCES trace/tracer.cpp trace/texture_filter.cpp trace/trace_settings.cpp
        DEPS vitrum::scene vitrum::math vitrum::image
        PRIVATE_DEPS embree Threads::Threads)
else()
    vitrum_room(trace SOURCES trace/no_tracer.cpp trace/trace_settings.cpp
        DEPS vitrum::scene vitrum::image)
endif()

# vitrum::vitrum: every room but the window, for programs that use the library.
add_library(vitrum_vitrum INTERFACE)
add_library(vitrum::vitrum ALIAS vitrum_vitrum)
set_target_properties(vitrum_vitrum PROPERTIES EXPORT_NAME vitrum)
target_link_libraries(vitrum_vitrum INTERFACE vitrum::render vitrum::trace vitrum::plan
    vitrum::scene vitrum::gl vitrum::image vitrum::math)
