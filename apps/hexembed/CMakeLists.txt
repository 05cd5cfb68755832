file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hexembed ${app_srcs})
target_link_libraries(hexembed PRIVATE hexembed::pipeline CLI11::CLI11)
target_compile_definitions(hexembed PRIVATE HEXEMBED_VERSION="${PROJECT_VERSION}")
hexembed_warnings(hexembed)
# build/hexembed, where the README and scripts expect it
set_target_properties(hexembed PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
install(TARGETS hexembed RUNTIME DESTINATION bin)
