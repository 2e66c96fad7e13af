# The Python module `xsr` (python/xsr_python.cpp), built as build/python/xsr.<abi>.so so that
#   PYTHONPATH=build/python python3 -c "import xsr"
# works without installing anything. docs/python.md describes the API; tests/python/test_xsr.py
# is the ctest `python`.
find_package(pybind11 CONFIG REQUIRED)
pybind11_add_module(xsr_python MODULE xsr_python.cpp)
set_target_properties(xsr_python PROPERTIES
  OUTPUT_NAME xsr
  LIBRARY_OUTPUT_DIRECTORY $<1:${CMAKE_BINARY_DIR}/python>)  # $<1:> keeps multi-config generators from adding a subfolder
target_link_libraries(xsr_python PRIVATE xsr)
target_compile_definitions(xsr_python PRIVATE XSR_VERSION="${PROJECT_VERSION}")
