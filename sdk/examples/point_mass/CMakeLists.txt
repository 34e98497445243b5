# An out-of-tree cloudfall plugin: builds against an installed cloudfall through find_package alone.
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/path/to/cloudfall/prefix && cmake --build build
#   CLOUDFALL_PLUGIN_PATH=$PWD/build cloudfall run example.yaml
cmake_minimum_required(VERSION 3.18)
project(cloudfall_point_mass LANGUAGES CXX)

find_package(cloudfall REQUIRED)
cloudfall_add_plugin(cf_gravity_point_mass SOURCES src/point_mass.cpp)
