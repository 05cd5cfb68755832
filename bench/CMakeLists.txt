file(GLOB bench_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp)
foreach(src ${bench_srcs})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE hexembed::cad hexembed::embed hexembed::mesh hexembed::io hexembed::complete
                        hexembed::quality hexembed::pipeline benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE HEXEMBED_SHARED_DIR="${HEXEMBED_SHARED_DIR}")
endforeach()
