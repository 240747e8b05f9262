# An ocelot plugin built outside the ocelot source tree, against an installed
# toolkit:  cmake -S . -B build -Docelot_DIR=<prefix>/lib/cmake/ocelot && cmake --build build
# then point OCELOT_PLUGIN_PATH at build/ and use `plugin: smooth_effort` in a config.
cmake_minimum_required(VERSION 3.16)
project(ocelot_smooth_effort LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(ocelot REQUIRED)
ocelot_add_plugin(smooth_effort SOURCES smooth_effort.cpp)
