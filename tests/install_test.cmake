# The installed package as an outside project uses it: installs this build into a temporary
# prefix, builds examples/embed there with find_package(vitrum) in a project of its own, runs
# it on the built-in scene and checks its picture against the installed `vitrum render`'s.
# cmake -DBUILD=<build dir> -DSOURCE=<source dir> -DOUT=<scratch dir> -DCONFIG=<build type> -P
file(REMOVE_RECURSE ${OUT})
function(run)
    execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE out)
    if(NOT rc EQUAL 0)
        list(JOIN ARGN " " command)
        message(FATAL_ERROR "failed (${rc}): ${command}\n${out}")
    endif()
endfunction()
# The sanitizer build's tests preload the ASan runtime (tests/CMakeLists.txt); the compiler and
# the build tools run without it, the programs built with it keep it.
set(tools ${CMAKE_COMMAND} -E env --unset=LD_PRELOAD)
run(${tools} ${CMAKE_COMMAND} --install ${BUILD} --prefix ${OUT}/prefix)
foreach(file lib/cmake/vitrum/vitrumConfig.cmake lib/cmake/vitrum/vitrumConfigVersion.cmake
        include/vitrum/renderer.h include/vitrum/context.h bin/vitrum)
    if(NOT EXISTS ${OUT}/prefix/${file})
        message(FATAL_ERROR "the install has no ${file}")
    endif()
endforeach()
if(EXISTS ${OUT}/prefix/include/render OR EXISTS ${OUT}/prefix/include/plan)
    message(FATAL_ERROR "the install holds private headers")
endif()
run(${tools} ${CMAKE_COMMAND} -S ${SOURCE}/examples/embed -B ${OUT}/embed
    -DCMAKE_PREFIX_PATH=${OUT}/prefix -DCMAKE_BUILD_TYPE=${CONFIG})
run(${tools} ${CMAKE_COMMAND} --build ${OUT}/embed)
run(${OUT}/embed/vitrum_embed ${OUT}/embed.png)
run(${OUT}/prefix/bin/vitrum render --out ${OUT}/render.png)
file(SHA256 ${OUT}/embed.png embedded)
file(SHA256 ${OUT}/render.png rendered)
if(NOT embedded STREQUAL rendered)
    message(FATAL_ERROR "examples/embed's picture differs from vitrum render's")
endif()
message(STATUS "examples/embed built from the installed package renders the default scene as vitrum render does")
