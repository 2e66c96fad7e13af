# The Python module `xsr` (python/module.cpp; its file-top comment names the other files), built
# as build/python/xsr.<abi>.so so that
#   PYTHONPATH=build/python python3 -c "import xsr"
# works without installing anything. docs/python.md describes the API; tests/python/test_xsr.py
# is the ctest `python`.
find_package(pybind11 CONFIG REQUIRED)
# pybind11 links with LTO unless this is defined; a serial LTO link of the three files costs more
# build time than it saves at run time (the work is in the library).
set(CMAKE_INTERPROCEDURAL_OPTIMIZATION OFF)
pybind11_add_module(xsr_python MODULE module.cpp sections.cpp reconstruct.cpp
  bindings.h callbacks.h convert.h)
set_target_properties(xsr_python PROPERTIES
  OUTPUT_NAME xsr
  LIBRARY_OUTPUT_DIRECTORY $<1:${CMAKE_BINARY_DIR}/python>)  # $<1:> keeps multi-config generators from adding a subfolder
target_link_libraries(xsr_python PRIVATE xsr)
target_compile_definitions(xsr_python PRIVATE XSR_VERSION="${PROJECT_VERSION}")
