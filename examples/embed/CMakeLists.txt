# A program that embeds pltrack through its installed package:
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-embed && build-embed/pltrack_embed rec.raw
cmake_minimum_required(VERSION 3.20)
project(pltrack_embed LANGUAGES CXX)
find_package(pltrack 0.1 REQUIRED)
add_executable(pltrack_embed main.cpp)
target_link_libraries(pltrack_embed PRIVATE pltrack::pltrack)
