# A program outside hexembed's tree that uses the installed package:
#   cmake --install build --prefix /tmp/hexembed
#   cmake -S examples/consumer -B /tmp/consumer -DCMAKE_PREFIX_PATH=/tmp/hexembed && cmake --build /tmp/consumer
#   /tmp/consumer/mesh_part examples/pyramid4.step /tmp/pyramid4.inp
# The test suite does exactly this (tests/package/test_install.sh).
cmake_minimum_required(VERSION 3.22)
project(hexembed_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(hexembed 0.1 CONFIG REQUIRED)
add_executable(mesh_part mesh_part.cpp)
target_link_libraries(mesh_part PRIVATE hexembed::hexembed)
