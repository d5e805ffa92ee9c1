# A minimal program using an installed bvkit. Build it against an install:
#   cmake -S examples/cpp -B build-example -DCMAKE_PREFIX_PATH=/path/to/prefix
#   cmake --build build-example && ./build-example/bvkit_example
cmake_minimum_required(VERSION 3.25)
project(bvkit_example LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(bvkit CONFIG REQUIRED)

add_executable(bvkit_example main.cc)
target_link_libraries(bvkit_example PRIVATE bvkit::bvkit)
