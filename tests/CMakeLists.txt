include(GoogleTest)

# One test executable per module: tests/unit/<module>/*.cpp (one test file per source file).
function(hexembed_unit_tests module)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(test_${module} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(test_${module} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_${module} PRIVATE hexembed::${module} ${ARGN} GTest::gtest GTest::gmock GTest::gtest_main)
  target_compile_definitions(test_${module} PRIVATE
    HEXEMBED_SHARED_DIR="${HEXEMBED_SHARED_DIR}"
    HEXEMBED_BINARY_DIR="${PROJECT_BINARY_DIR}"
    HEXEMBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_${module} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)
endfunction()

hexembed_unit_tests(core)
hexembed_unit_tests(brep)
hexembed_unit_tests(cad hexembed_occt hexembed::embed hexembed::mesh hexembed::complete hexembed::io)
hexembed_unit_tests(grid hexembed::quality)
hexembed_unit_tests(embed hexembed::cad hexembed::mesh hexembed::verify)
hexembed_unit_tests(mesh hexembed::cad)
hexembed_unit_tests(verify hexembed::io hexembed::embed hexembed::cad)
hexembed_unit_tests(quality)
hexembed_unit_tests(io hexembed::cad)
hexembed_unit_tests(complete hexembed::cad hexembed::verify)
hexembed_unit_tests(pipeline)

# Corpus tier over ../shared/models: each test skips with a message when the folder is absent.
file(GLOB corpus_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/*.cpp)
if(corpus_srcs AND HEXEMBED_BUILD_CORPUS)
  add_executable(test_corpus ${corpus_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/support/test_support.cpp)
  target_include_directories(test_corpus PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  target_link_libraries(test_corpus PRIVATE hexembed::cad hexembed::embed hexembed::mesh hexembed::verify
                        hexembed::io GTest::gtest GTest::gtest_main)
  target_compile_definitions(test_corpus PRIVATE
    HEXEMBED_SHARED_DIR="${HEXEMBED_SHARED_DIR}"
    HEXEMBED_BINARY_DIR="${PROJECT_BINARY_DIR}"
    HEXEMBED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  gtest_discover_tests(test_corpus DISCOVERY_TIMEOUT 60 PROPERTIES LABELS corpus)
endif()

# Command-line tests: the CLI as a user runs it (exit codes, error lines, no partial output).
file(GLOB cli_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/test_*.sh)
foreach(t ${cli_tests})
  get_filename_component(name ${t} NAME_WE)
  add_test(NAME cli.${name} COMMAND bash ${t} $<TARGET_FILE:hexembed> ${HEXEMBED_SHARED_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli SKIP_RETURN_CODE 77)
endforeach()

# The installed C++ package: cmake --install into a temporary prefix, examples/consumer built against it.
add_test(NAME package.install COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/package/test_install.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} $<TARGET_FILE:hexembed>)
set_tests_properties(package.install PROPERTIES LABELS package TIMEOUT 600)

# Python tests (tests/python/test_*.py, unittest) with Debian's python3: the module (python/) from the build
# tree, and the clients that read what it writes (CalculiX, ParaView, meshio, gmsh, a headless browser). A file
# whose client program is absent exits 77: skipped, with a message.
if(HEXEMBED_BUILD_PYTHON)
  file(GLOB py_tests CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/python/test_*.py)
  foreach(t ${py_tests})
    get_filename_component(name ${t} NAME_WE)
    add_test(NAME python.${name} COMMAND ${Python_EXECUTABLE} ${t})
    set_tests_properties(python.${name} PROPERTIES LABELS python SKIP_RETURN_CODE 77 TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;HEXEMBED_CLI=$<TARGET_FILE:hexembed>;HEXEMBED_SOURCE_DIR=${PROJECT_SOURCE_DIR};HEXEMBED_SHARED_DIR=${HEXEMBED_SHARED_DIR}")
  endforeach()
endif()

# Fuzz replay: one binary per tests/fuzz/fuzz_<name>.cpp, run over tests/fuzz/seeds/<name>/ as a ctest.
file(GLOB fuzz_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_*.cpp)
foreach(src ${fuzz_srcs})
  get_filename_component(name ${src} NAME_WE)
  file(STRINGS ${src} link_line LIMIT_COUNT 1 REGEX "^// fuzz-link:")
  string(REPLACE "// fuzz-link:" "" link_libs "${link_line}")
  separate_arguments(link_libs)
  add_executable(replay_${name} ${src} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/replay_main.cpp)
  target_link_libraries(replay_${name} PRIVATE ${link_libs})
  string(REPLACE "fuzz_" "" seed_name ${name})
  add_test(NAME fuzz.${name} COMMAND replay_${name} ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/seeds/${seed_name} 100)
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 300)
  if(HEXEMBED_BUILD_FUZZ AND CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE -fsanitize=fuzzer,address)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address)
    target_link_libraries(${name} PRIVATE ${link_libs})
  endif()
endforeach()
