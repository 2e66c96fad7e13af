// Python callbacks for the library (Options::progress, Options::warning and the warning callbacks
// of the readers and writers), shared by reconstruct.cpp and module.cpp.
#pragma once

#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "convert.h"

namespace xsr_python {

// Python callables behind Options::progress and Options::warning. Each call takes the GIL (the
// library calls them with it released, possibly from a worker thread). An exception a callback
// raises is kept, later calls are skipped, and it is raised again once the library returns
// (throwing through a worker thread would end the process).
struct Callbacks {
  py::object progress = py::none(), warning = py::none();
  std::unique_ptr<py::error_already_set> error;

  template <class... A>
  void call(const py::object& fn, A&&... args) {
    py::gil_scoped_acquire gil;
    if (error) return;
    try {
      fn(std::forward<A>(args)...);
    } catch (py::error_already_set& e) {
      error = std::make_unique<py::error_already_set>(std::move(e));
    } catch (const std::exception& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
      error = std::make_unique<py::error_already_set>();
    }
  }
  void rethrow() {
    if (error) {
      const py::error_already_set e = *error;
      error.reset();
      throw e;
    }
  }
  // The callbacks read a pointer to this object only: copies of the std::functions (the library
  // makes some) never touch a Python reference count without the GIL.
  xsr::WarningCallback warning_callback() {
    if (warning.is_none()) return {};
    return [self = this](const std::string& m) { self->call(self->warning, m); };
  }
  xsr::ProgressCallback progress_callback() {
    if (progress.is_none()) return {};
    return [self = this](const std::string& stage, double f) { self->call(self->progress, stage, f); };
  }
};

inline py::object callable_or_none(py::handle h, const char* name) {
  if (!h.is_none() && !PyCallable_Check(h.ptr()))
    throw py::type_error(std::string(name) + ": expected a callable or None, got " + type_name(h));
  return py::reinterpret_borrow<py::object>(h);
}

// Warnings of readers and writers, when no callback is given: Python's warnings.warn.
inline py::object python_warn() {
  return py::cpp_function([](const std::string& m) {
    py::module_::import("warnings").attr("warn")(m, py::handle(PyExc_UserWarning), 1);
  });
}

}  // namespace xsr_python
