cmake_minimum_required(VERSION 3.22)
project(hexembed VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "All-hexahedral meshing of CAD models by feature embedding in a Cartesian grid")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(HEXEMBED_BUILD_TESTS "Build the GoogleTest suite" ON)
option(HEXEMBED_BUILD_BENCH "Build the benchmarks in bench/" ON)
option(HEXEMBED_BUILD_PYTHON "Build the Python module (python/, pybind11)" ON)
option(HEXEMBED_BUILD_FUZZ "Build libFuzzer targets (needs clang)" OFF)
option(HEXEMBED_WERROR "Treat warnings as errors" OFF)
option(HEXEMBED_BUILD_CORPUS "Build the corpus test tier (tests/corpus)" ON)
set(HEXEMBED_SANITIZE "" CACHE STRING
    "Sanitizers for every target, as -fsanitize= takes them (scripts/test-sanitizers.sh: address,undefined)")

if(HEXEMBED_SANITIZE)
  # Fail at the first finding (no recovery), with frame pointers for readable stacks.
  add_compile_options(-fsanitize=${HEXEMBED_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${HEXEMBED_SANITIZE})
endif()

# Position-independent code: the Python module (python/) links the static libraries into a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(GNUInstallDirs)
include(HexembedDependencies)
include(HexembedModule)

# Shared models (../shared/models) for the corpus test tier; absent in a user's clone.
set(HEXEMBED_SHARED_DIR "${CMAKE_CURRENT_SOURCE_DIR}/../shared" CACHE PATH "Folder with models/ and tools/hexcheck.py")

# Modules, in dependency order (core -> brep -> cad, grid -> embed -> mesh -> complete; quality, io on mesh;
# pipeline above them all, apps on pipeline).
add_subdirectory(src/hexembed/core)
add_subdirectory(src/hexembed/brep)
add_subdirectory(src/hexembed/cad)
add_subdirectory(src/hexembed/grid)
add_subdirectory(src/hexembed/embed)
add_subdirectory(src/hexembed/mesh)
add_subdirectory(src/hexembed/verify)
add_subdirectory(src/hexembed/quality)
add_subdirectory(src/hexembed/io)
add_subdirectory(src/hexembed/complete)
add_subdirectory(src/hexembed/pipeline)
add_subdirectory(apps/hexembed)
add_subdirectory(examples)
if(HEXEMBED_BUILD_PYTHON)
  add_subdirectory(python)
endif()
include(HexembedPackage)  # cmake --install: libraries, headers, hexembed-config.cmake (hexembed::hexembed)

if(HEXEMBED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(HEXEMBED_BUILD_BENCH)
  add_subdirectory(bench)
endif()
