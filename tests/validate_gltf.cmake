# Exports the default scene and runs the Khronos glTF validator on it and on every example in
# scenes/; fails on any validator error.
file(MAKE_DIRECTORY ${OUT})
execute_process(COMMAND ${VITRUM} export-default ${OUT}/default.glb RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
    message(FATAL_ERROR "export-default failed")
endif()
file(GLOB examples ${SOURCE}/scenes/*.glb ${SOURCE}/scenes/*.gltf)
foreach(file ${OUT}/default.glb ${examples})
    execute_process(COMMAND node ${SOURCE}/tools/validate-gltf.mjs ${file} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
        message(FATAL_ERROR "the glTF validator found errors in ${file}")
    endif()
endforeach()
