cmake_minimum_required(VERSION 3.16)
project(xsr VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
option(XSR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(XSR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 REQUIRED)
find_package(doctest REQUIRED)
find_package(OpenCL REQUIRED)
find_package(Threads REQUIRED)
find_package(benchmark QUIET)

# The library: libigl style, one algorithm per header, the compiled parts beside it.
file(GLOB XSR_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/xsr/*.cpp)
add_library(xsr STATIC ${XSR_SOURCES})
target_include_directories(xsr PUBLIC ${CMAKE_SOURCE_DIR}/include ${CMAKE_BINARY_DIR}/generated)
target_link_libraries(xsr PUBLIC Eigen3::Eigen CGAL::CGAL Boost::boost nlohmann_json::nlohmann_json
                      Threads::Threads OpenCL::OpenCL)
target_compile_definitions(xsr PUBLIC CL_HPP_TARGET_OPENCL_VERSION=120 CL_HPP_MINIMUM_OPENCL_VERSION=120)
include(cmake/embed_kernels.cmake OPTIONAL)

# The command-line tool: build/bin/xsr
add_executable(xsr_cli tools/xsr.cpp)
set_target_properties(xsr_cli PROPERTIES OUTPUT_NAME xsr)
target_link_libraries(xsr_cli PRIVATE xsr CLI11::CLI11)

# Tests mirror the include tree: tests/<stage>.cpp, one ctest entry per file.
enable_testing()
file(GLOB XSR_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
add_executable(xsr_tests ${XSR_TESTS})
target_link_libraries(xsr_tests PRIVATE xsr doctest::doctest)
target_compile_definitions(xsr_tests PRIVATE
  XSR_BINARY="$<TARGET_FILE:xsr_cli>"
  XSR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  XSR_DATA_DIR="${CMAKE_BINARY_DIR}/data")
add_dependencies(xsr_tests xsr_cli)
foreach(t ${XSR_TESTS})
  get_filename_component(name ${t} NAME_WE)
  if(NOT name STREQUAL "main")
    add_test(NAME ${name} COMMAND xsr_tests --source-file=*tests/${name}.cpp)
  endif()
endforeach()

# The thesis's experiments, as programs a user can copy.
foreach(example examples2d/thesis_2d examples3d/thesis_3d)
  get_filename_component(name ${example} NAME)
  add_executable(${name} ${example}.cpp)
  target_link_libraries(${name} PRIVATE xsr)
endforeach()

if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/tools/bench.cpp)
  add_executable(xsr_bench tools/bench.cpp)
  target_link_libraries(xsr_bench PRIVATE xsr benchmark::benchmark)
endif()
