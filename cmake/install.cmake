# `cmake --install`: the libraries (vitrum::vitrum, and vitrum::window where built), the public
# headers, the `vitrum` program and a package that `find_package(vitrum)` finds.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

get_property(VITRUM_ROOM_TARGETS GLOBAL PROPERTY VITRUM_ROOMS)
# The rooms are static: the interface targets they link privately (warnings, src/) go along,
# with nothing in them that points into this tree.
install(TARGETS ${VITRUM_ROOM_TARGETS} vitrum_vitrum vitrum_warnings vitrum_internal
    EXPORT vitrumTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(TARGETS vitrum RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
if(VITRUM_WITH_WINDOW)
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/vitrum DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
else()
    install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/vitrum DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        PATTERN window.h EXCLUDE)
endif()

set(VITRUM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/vitrum)
install(EXPORT vitrumTargets NAMESPACE vitrum:: DESTINATION ${VITRUM_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/vitrumConfig.cmake.in
    ${PROJECT_BINARY_DIR}/vitrumConfig.cmake INSTALL_DESTINATION ${VITRUM_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/vitrumConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/vitrumConfig.cmake
    ${PROJECT_BINARY_DIR}/vitrumConfigVersion.cmake DESTINATION ${VITRUM_CMAKE_DIR})
