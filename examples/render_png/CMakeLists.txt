# A program built on the installed engine (cmake --install, then find_package(Canopy)):
#   cmake -S examples/render_png -B build-example -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-example
cmake_minimum_required(VERSION 3.25)
project(render_png LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(Canopy REQUIRED)
add_executable(render_png main.cpp)
target_link_libraries(render_png PRIVATE Canopy::engine)
