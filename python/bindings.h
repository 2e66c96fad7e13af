// What sections.cpp and reconstruct.cpp give module.cpp, which builds the module from them.
#pragma once

#include <string>

#include <pybind11/pybind11.h>

namespace py = pybind11;

namespace xsr_python {

// sections.cpp: the classes Section<D> and Sections<D> (instantiated for D = 2, 3).
template <int D>
void bind_sections(py::module_& m);

// reconstruct.cpp: the class Result<D> (D = 2, 3); reconstruct(sections, **options), its
// docstring (the options with their defaults) and default_options().
template <int D>
void bind_result(py::module_& m);
py::object reconstruct(py::handle sections, py::kwargs kwargs);
std::string reconstruct_doc();
py::dict default_options();

}  // namespace xsr_python
