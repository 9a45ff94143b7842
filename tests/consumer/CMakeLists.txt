# An outside project that uses an installed mps through its CMake package.
cmake_minimum_required(VERSION 3.25)
project(mps_consumer LANGUAGES CXX)
find_package(mps CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE mps::mps)
