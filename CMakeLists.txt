cmake_minimum_required(VERSION 3.16)
project(xsr VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The library needs Eigen, CGAL, Boost, nlohmann-json, Clipper (polyclipping), DCMTK (its
# dcmdata module, for DICOM RT Structure Sets), zlib (deflated DICOM) and threads; everything
# else is optional.
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Boost REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)
find_path(POLYCLIPPING_INCLUDE_DIR polyclipping/clipper.hpp)
find_library(POLYCLIPPING_LIBRARY polyclipping)
if(NOT POLYCLIPPING_INCLUDE_DIR OR NOT POLYCLIPPING_LIBRARY)
  message(FATAL_ERROR "Clipper (polyclipping) not found: install libpolyclipping-dev (.ci/install-deps)")
endif()
add_library(polyclipping::polyclipping UNKNOWN IMPORTED)
set_target_properties(polyclipping::polyclipping PROPERTIES IMPORTED_LOCATION ${POLYCLIPPING_LIBRARY}
                      INTERFACE_INCLUDE_DIRECTORIES ${POLYCLIPPING_INCLUDE_DIR})
# Debian's libdcmtk-dev ships a CMake package (lib/cmake/dcmtk) with one imported target per module.
find_package(DCMTK REQUIRED CONFIG)
if(NOT TARGET DCMTK::dcmdata)
  message(FATAL_ERROR "DCMTK's dcmdata module not found: install libdcmtk-dev (.ci/install-deps)")
endif()
find_package(ZLIB REQUIRED)
find_package(OpenCL QUIET)
find_package(CLI11 QUIET)
find_package(doctest QUIET)
find_package(benchmark QUIET)
# The Python module is for the system's Python, where Debian's python3-numpy lives (a python3
# earlier on PATH, such as a pyenv shim, has neither numpy nor the matching headers).
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 QUIET CONFIG)

set(XSR_OPENCL_DEFAULT OFF)
if(OpenCL_FOUND)
  set(XSR_OPENCL_DEFAULT ON)
endif()
option(XSR_WITH_OPENCL "Build the OpenCL backend (needs an OpenCL ICD loader and headers)" ${XSR_OPENCL_DEFAULT})
option(XSR_BUILD_TOOLS "Build the xsr command line tool (needs CLI11)" ${CLI11_FOUND})
option(XSR_BUILD_TESTS "Build the tests (needs doctest and the command line tool)" ${doctest_FOUND})
option(XSR_BUILD_EXAMPLES "Build the example programs" ON)
option(XSR_BUILD_PYTHON "Build the Python module into build/python (needs pybind11)" ${pybind11_FOUND})
option(XSR_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(XSR_SANITIZE)
  # float-cast-overflow: part of Clang's undefined (the fuzzers'), not of GCC's.
  add_compile_options(-fsanitize=address,undefined,float-cast-overflow -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined,float-cast-overflow)
  add_link_options(-fsanitize=address,undefined,float-cast-overflow)
  # GCC 12 at -Og flags a null closure in a lambda of the CPU passes' AVX2 clone (the same code
  # built once is clean), so the sanitized build checks the baseline version only.
  add_compile_definitions(XSR_NO_TARGET_CLONES)
endif()
if(XSR_WITH_OPENCL)
  find_package(OpenCL REQUIRED)
endif()

# The library: libigl style, one algorithm per header, the compiled parts beside it, the folders
# in the order of the pipeline (sections, partition, field, interpolate, extract; io, eval).
file(GLOB_RECURSE XSR_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/include/xsr/*.cpp)
if(NOT XSR_WITH_OPENCL)
  list(FILTER XSR_SOURCES EXCLUDE REGEX "evaluate_opencl\\.cpp$")
endif()
add_library(xsr STATIC ${XSR_SOURCES})
add_library(xsr::xsr ALIAS xsr)
# The CPU passes: sqrt need not set errno (xsr never reads it; the results are the same), and
# GCC's note that 32-byte vectors would be passed differently without AVX does not apply (every
# function taking them is inlined).
set_source_files_properties(${CMAKE_SOURCE_DIR}/include/xsr/interpolate/cell_tables_3.cpp PROPERTIES
                            COMPILE_OPTIONS "$<$<CXX_COMPILER_ID:GNU,Clang>:-fno-math-errno;-Wno-psabi>")
set_target_properties(xsr PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME xsr)
target_include_directories(xsr PUBLIC $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/include>
                                      $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(xsr PUBLIC Eigen3::Eigen Boost::boost Threads::Threads
                          PRIVATE CGAL::CGAL nlohmann_json::nlohmann_json polyclipping::polyclipping DCMTK::dcmdata ZLIB::ZLIB)
if(XSR_WITH_OPENCL)
  target_link_libraries(xsr PRIVATE OpenCL::OpenCL)
  target_compile_definitions(xsr PRIVATE XSR_WITH_OPENCL CL_HPP_TARGET_OPENCL_VERSION=120
                                         CL_HPP_MINIMUM_OPENCL_VERSION=120)
  target_include_directories(xsr PRIVATE ${CMAKE_BINARY_DIR}/generated)
  include(cmake/embed_kernels.cmake)
endif()

# Installed: headers, the library and a CMake package (find_package(xsr) + xsr::xsr). The
# kernels are embedded in the library, so nothing else is needed at run time.
install(DIRECTORY include/xsr DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(TARGETS xsr EXPORT xsrTargets ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(EXPORT xsrTargets NAMESPACE xsr:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xsr)
configure_package_config_file(cmake/xsrConfig.cmake.in ${CMAKE_BINARY_DIR}/xsrConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xsr)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/xsrConfigVersion.cmake COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_BINARY_DIR}/xsrConfig.cmake ${CMAKE_BINARY_DIR}/xsrConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/xsr)

# The command-line tool: build/bin/xsr
if(XSR_BUILD_TOOLS)
  find_package(CLI11 REQUIRED)
  add_executable(xsr_cli tools/xsr.cpp)
  set_target_properties(xsr_cli PROPERTIES OUTPUT_NAME xsr)
  target_link_libraries(xsr_cli PRIVATE xsr CLI11::CLI11)
  install(TARGETS xsr_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Examples are programs a user can copy. The experiments' programs are built by `make
# experiments` only (cmake --build --target experiments_programs), not by every build.
if(XSR_BUILD_EXAMPLES)
  foreach(example examples2d/reconstruct_lines examples3d/reconstruct_file examples3d/sphere_in_shell)
    get_filename_component(name ${example} NAME)
    add_executable(${name} ${example}.cpp)
    target_link_libraries(${name} PRIVATE xsr)
  endforeach()
  add_custom_target(experiments_programs)
  foreach(example examples2d/thesis_2d examples3d/thesis_3d examples3d/gradients_3d examples3d/normals_3d
                  examples3d/materials_3d examples2d/materials_2d)
    get_filename_component(name ${example} NAME)
    add_executable(${name} EXCLUDE_FROM_ALL ${example}.cpp)
    target_link_libraries(${name} PRIVATE xsr)
    add_dependencies(experiments_programs ${name})
  endforeach()
  target_link_libraries(gradients_3d PRIVATE CGAL::CGAL)   # its Poisson comparison
endif()

if(XSR_BUILD_PYTHON)
  add_subdirectory(python)
endif()

# Tests mirror the include tree: tests/<stage>/<name>.cpp, one ctest entry per file.
if(XSR_BUILD_TESTS)
  find_package(doctest REQUIRED)
  enable_testing()
  file(GLOB_RECURSE XSR_TESTS CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/tests/*.cpp)
  list(FILTER XSR_TESTS EXCLUDE REGEX "/tests/(fuzz|package|python)/")
  # A regex over the tests' names (folder/name, as ctest lists them): build only those, e.g. the
  # sanitized subset of make test.
  set(XSR_TESTS_ONLY "" CACHE STRING "build only the test files whose name matches this regex")
  if(XSR_TESTS_ONLY)
    set(kept ${CMAKE_SOURCE_DIR}/tests/main.cpp)
    foreach(t ${XSR_TESTS})
      file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/tests ${t})
      string(REGEX REPLACE "\\.cpp$" "" name ${rel})
      if(name MATCHES "${XSR_TESTS_ONLY}")
        list(APPEND kept ${t})
      endif()
    endforeach()
    set(XSR_TESTS ${kept})
  endif()
  add_executable(xsr_tests ${XSR_TESTS})
  target_include_directories(xsr_tests PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  # DCMTK: tests/io/sections_rtstruct.cpp writes the RT Structure Sets it reads back.
  target_link_libraries(xsr_tests PRIVATE xsr doctest::doctest CGAL::CGAL nlohmann_json::nlohmann_json DCMTK::dcmdata)
  target_compile_definitions(xsr_tests PRIVATE
    XSR_BINARY="$<TARGET_FILE:xsr_cli>"
    XSR_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    XSR_DATA_DIR="${CMAKE_BINARY_DIR}/data"
    $<$<BOOL:${XSR_WITH_OPENCL}>:XSR_WITH_OPENCL>)
  add_dependencies(xsr_tests xsr_cli)
  foreach(t ${XSR_TESTS})
    file(RELATIVE_PATH rel ${CMAKE_SOURCE_DIR}/tests ${t})
    string(REGEX REPLACE "\\.cpp$" "" name ${rel})
    if(NOT name STREQUAL "main")
      add_test(NAME ${name} COMMAND xsr_tests --source-file=*tests/${rel})
    endif()
  endforeach()
  # The installed package: install into the build tree, then configure, build and run a
  # consumer program against it (tests/package).
  add_test(NAME package COMMAND ${CMAKE_COMMAND} -DXSR_BUILD=${CMAKE_BINARY_DIR} -DXSR_SOURCE=${CMAKE_SOURCE_DIR}
                                -P ${CMAKE_SOURCE_DIR}/tests/package/run.cmake)
  # The examples a user copies, run as they are.
  if(XSR_BUILD_EXAMPLES)
    add_test(NAME examples/reconstruct_lines COMMAND reconstruct_lines 96)
    set_tests_properties(examples/reconstruct_lines PROPERTIES PASS_REGULAR_EXPRESSION "edges, area 3\\.[01]")
    add_test(NAME examples/reconstruct_file COMMAND reconstruct_file ${CMAKE_SOURCE_DIR}/tests/fuzz/corpus/json/cube3d.json
                                                   ${CMAKE_BINARY_DIR}/cube3d.off 24)
    set_tests_properties(examples/reconstruct_file PROPERTIES PASS_REGULAR_EXPRESSION "vertices, [1-9][0-9]* triangles")
    add_test(NAME examples/sphere_in_shell COMMAND sphere_in_shell 40)
    set_tests_properties(examples/sphere_in_shell PROPERTIES PASS_REGULAR_EXPRESSION
                         "label 1: [1-9][0-9]* triangles, volume 3\\.[5-8].*label 2: [1-9][0-9]* triangles, volume 0\\.(4[6-9]|5|6[0-2])")
  endif()
  if(XSR_BUILD_PYTHON)
    add_test(NAME python COMMAND ${Python_EXECUTABLE} ${CMAKE_SOURCE_DIR}/tests/python/test_xsr.py)
    set_tests_properties(python PROPERTIES ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;XSR_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
  endif()
endif()

# Built by `make bench` only.
if(benchmark_FOUND AND EXISTS ${CMAKE_SOURCE_DIR}/tools/bench.cpp)
  add_executable(xsr_bench EXCLUDE_FROM_ALL tools/bench.cpp)
  target_link_libraries(xsr_bench PRIVATE xsr benchmark::benchmark)
endif()
