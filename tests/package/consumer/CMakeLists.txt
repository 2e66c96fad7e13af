# A user's project: nothing of xsr but its installed package.
cmake_minimum_required(VERSION 3.16)
project(xsr_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(xsr REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE xsr::xsr)
