# An out-of-tree diagnostics plugin: Lagrangian radii into stats.csv. Builds against an installed
# cloudfall through find_package alone:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/cloudfall/prefix && cmake --build build
#   ctest --test-dir build                                   # its unit test (Catch2)
#   CLOUDFALL_PLUGIN_PATH=$PWD/build cloudfall run example.yaml
cmake_minimum_required(VERSION 3.18)
project(cloudfall_lagrangian_radii LANGUAGES CXX)

find_package(cloudfall REQUIRED)
# The file name (libcf_diagnostics_lagrangian_radii.so) follows from ROLE and NAME.
cloudfall_add_plugin(ROLE diagnostics NAME lagrangian_radii SOURCES src/lagrangian_radii.cpp src/enclosed_mass.cpp)
enable_testing()
cloudfall_add_test(test_lagrangian_radii SOURCES tests/test_enclosed_mass.cpp src/enclosed_mass.cpp)
target_include_directories(test_lagrangian_radii PRIVATE src)
