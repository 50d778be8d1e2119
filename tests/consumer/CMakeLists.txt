# A separate project that uses an installed springs through find_package.
cmake_minimum_required(VERSION 3.16)
project(springs_consumer LANGUAGES CXX)
find_package(springs CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE springs::springs)
