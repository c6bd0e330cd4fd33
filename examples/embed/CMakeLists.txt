# An application embedding Anima, built against the installed package:
#   cmake -S examples/embed -B build-embed -DCMAKE_PREFIX_PATH=/where/anima/is/installed
cmake_minimum_required(VERSION 3.16)
project(anima_embed LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(anima 0.1 REQUIRED)
add_executable(embed main.cpp)
target_link_libraries(embed PRIVATE anima::anima)
