# A project that uses an installed afsim (docs/install.md):
#   cmake --install build --prefix /tmp/afsim            # from afsim's source tree
#   cmake -S examples/cpp -B /tmp/af-sv -DCMAKE_PREFIX_PATH=/tmp/afsim && cmake --build /tmp/af-sv
#   /tmp/af-sv/af_stroke_volume 90                       # AF at 90 bpm, 200 beats: SV mean +- SD
cmake_minimum_required(VERSION 3.25)
project(af_stroke_volume LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(afsim 0.1 REQUIRED)

add_executable(af_stroke_volume af_stroke_volume.cpp)
target_link_libraries(af_stroke_volume PRIVATE afsim::afsim)
