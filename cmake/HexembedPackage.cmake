# The installed CMake package: `cmake --install build --prefix P` puts the modules' static libraries in
# P/lib, their headers in P/include/hexembed/<module>/, and hexembed-config.cmake with the exported targets in
# P/lib/cmake/hexembed, so that a project outside this tree does
#   find_package(hexembed CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE hexembed::hexembed)
# hexembed::hexembed is the umbrella of every module (hexembed::core ... hexembed::pipeline are there too).
# The config finds the Debian packages the libraries link with find_dependency (examples/consumer uses it).
include(CMakePackageConfigHelpers)

add_library(hexembed_umbrella INTERFACE)
target_link_libraries(hexembed_umbrella INTERFACE hexembed::core hexembed::brep hexembed::cad hexembed::grid
                      hexembed::embed hexembed::mesh hexembed::verify hexembed::quality hexembed::io
                      hexembed::complete hexembed::pipeline)
set_target_properties(hexembed_umbrella PROPERTIES EXPORT_NAME hexembed)
add_library(hexembed::hexembed ALIAS hexembed_umbrella)

set(HEXEMBED_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/hexembed)
install(TARGETS hexembed_umbrella hexembed_occt hexembed_exodus hexembed_lbfgspp EXPORT hexembed-targets)
install(EXPORT hexembed-targets NAMESPACE hexembed:: DESTINATION ${HEXEMBED_CMAKE_DIR} FILE hexembed-targets.cmake)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/hexembed-config.cmake.in
                              ${PROJECT_BINARY_DIR}/hexembed-config.cmake INSTALL_DESTINATION ${HEXEMBED_CMAKE_DIR})
# 0.x: a minor version may change the interface.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/hexembed-config-version.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/hexembed-config.cmake ${PROJECT_BINARY_DIR}/hexembed-config-version.cmake
        DESTINATION ${HEXEMBED_CMAKE_DIR})
