# All dependencies are Debian 12 packages found with CMake; nothing is downloaded.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# oneTBB, not OpenMP: Embree on Debian already runs on TBB's scheduler, so one task arena serves both
# (no oversubscription), and parallel_for with a static partitioner over fixed chunks keeps results in a
# fixed order for any thread count.
find_package(TBB REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()
find_package(embree 3 REQUIRED)

# OpenCASCADE 7.6: the config is used without COMPONENTS; its include dir is added by hand. This target and
# hexembed_exodus are private to their modules; they are exported (hexembed::occt, hexembed::exodus) because
# a static library's consumers link what it links (cmake/HexembedPackage.cmake).
find_package(OpenCASCADE REQUIRED)
add_library(hexembed_occt INTERFACE)
set_target_properties(hexembed_occt PROPERTIES EXPORT_NAME occt)
target_include_directories(hexembed_occt SYSTEM INTERFACE $<BUILD_INTERFACE:${OpenCASCADE_INCLUDE_DIR}>)
target_link_libraries(hexembed_occt INTERFACE TKXDESTEP TKXDEIGES TKXCAF TKLCAF TKCAF TKBO TKPrim TKMesh TKSTL
                      TKTopAlgo TKBRep TKGeomAlgo TKGeomBase TKG3d TKG2d TKMath TKernel TKShHealing TKBool
                      TKXSBase TKSTEP TKIGES TKFillet TKOffset)

# Exodus II 6.02 has no CMake config. It links netcdf_mpi itself: serial netcdf is not linked here.
find_path(EXODUS_INCLUDE_DIR exodusII.h REQUIRED)
find_library(EXODUS_LIBRARY exoIIv2c REQUIRED)
add_library(hexembed_exodus INTERFACE)
set_target_properties(hexembed_exodus PROPERTIES EXPORT_NAME exodus)
target_include_directories(hexembed_exodus SYSTEM INTERFACE $<BUILD_INTERFACE:${EXODUS_INCLUDE_DIR}>)
target_link_libraries(hexembed_exodus INTERFACE ${EXODUS_LIBRARY})

# The Python module (python/): Debian's /usr/bin/python3 (not another python3 first on PATH) and pybind11.
if(HEXEMBED_BUILD_PYTHON)
  if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python 3 REQUIRED COMPONENTS Interpreter Development.Module)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 REQUIRED CONFIG)
  # Where <prefix>'s python3 looks on Debian (lib/python3.11/dist-packages: /usr/local's is on sys.path).
  set(HEXEMBED_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
      CACHE STRING "Where cmake --install puts the Python package hexembed, relative to the prefix")
endif()

if(HEXEMBED_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(HEXEMBED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
