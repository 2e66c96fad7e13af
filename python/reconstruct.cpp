// xsr.reconstruct of the Python module `xsr`: its keyword arguments (the table kOptions of the
// fields of xsr::Options, default_options), the classes Result2/3 and the run itself.
#include <climits>
#include <cstddef>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "callbacks.h"
#include "convert.h"

namespace xsr_python {

namespace {

// ---- Options ---------------------------------------------------------------------------------

long long to_integer(py::handle h, const char* name) {
  if (PyBool_Check(h.ptr()) || PyFloat_Check(h.ptr()) || !PyIndex_Check(h.ptr()))
    throw py::type_error(std::string(name) + ": expected an int, got " + type_name(h));
  const py::object i = py::reinterpret_steal<py::object>(PyNumber_Index(h.ptr()));
  if (!i) throw py::error_already_set();
  int overflow = 0;
  const long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow) throw py::value_error(std::string(name) + ": " + std::string(py::str(i)) + " is out of range");
  return v;
}
int to_int(py::handle h, const char* name) {
  const long long v = to_integer(h, name);
  if (v < INT_MIN || v > INT_MAX) throw py::value_error(std::string(name) + ": " + std::to_string(v) + " is out of range");
  return int(v);
}
double to_double(py::handle h, const char* name) {
  if (PyBool_Check(h.ptr()) || py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h))
    throw py::type_error(std::string(name) + ": expected a number, got " + type_name(h));
  const double v = PyFloat_AsDouble(h.ptr());
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    throw py::type_error(std::string(name) + ": expected a number, got " + type_name(h));
  }
  return v;
}
bool to_bool(py::handle h, const char* name) {
  if (!PyBool_Check(h.ptr())) throw py::type_error(std::string(name) + ": expected a bool, got " + type_name(h));
  return h.ptr() == Py_True;
}
std::string to_str(py::handle h, const char* name) {
  if (!py::isinstance<py::str>(h)) throw py::type_error(std::string(name) + ": expected a str, got " + type_name(h));
  return h.cast<std::string>();
}

// One row per field of xsr::Options but the callbacks: its name, how to set it from Python and
// how to read it (the defaults shown come from a default-constructed Options).
struct OptionSpec {
  const char* name;
  const char* help;
  void (*set)(xsr::Options&, py::handle, const char* name);
  py::object (*get)(const xsr::Options&);
};

const OptionSpec kOptions[] = {
    {"resolution", "grid samples along the domain's longest side (>= 2)",
     [](xsr::Options& o, py::handle h, const char* n) { o.resolution = to_int(h, n); },
     [](const xsr::Options& o) -> py::object { return py::int_(o.resolution); }},
    {"field", "values at the face vertices: 'sdf', 'chi' or 'local'",
     [](xsr::Options& o, py::handle h, const char* n) { o.field = xsr::parse_field(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.field)); }},
    {"gradient", "gradients at the face vertices: 'zero', 'distance' or 'surface'",
     [](xsr::Options& o, py::handle h, const char* n) { o.gradient = xsr::parse_gradient(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.gradient)); }},
    {"interpolation", "inside a cell: 'hermite' (smooth), 'linear' or 'across' (cubic Hermite along each cell's direction, between the two faces a line meets)",
     [](xsr::Options& o, py::handle h, const char* n) { o.interpolation = xsr::parse_interpolation(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.interpolation)); }},
    {"backend", "where the grid is evaluated: 'cpu' or 'opencl'",
     [](xsr::Options& o, py::handle h, const char* n) { o.backend = xsr::parse_backend(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.backend)); }},
    {"sampling", "which samples are evaluated: 'sparse' (near the surface) or 'dense' (every one)",
     [](xsr::Options& o, py::handle h, const char* n) { o.sampling = xsr::parse_sampling(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.sampling)); }},
    {"extraction", "'conforming' (the output holds every interval / contour exactly and crosses no line / plane elsewhere) or 'grid' "
                   "(marching squares / cubes); one label only: several labels are always extracted from the grid",
     [](xsr::Options& o, py::handle h, const char* n) { o.extraction = xsr::parse_extraction(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.extraction)); }},
    {"keep_unsupported", "conforming: keep the components through no interval end / contour (else dropped with a warning)",
     [](xsr::Options& o, py::handle h, const char* n) { o.keep_unsupported = to_bool(h, n); },
     [](const xsr::Options& o) -> py::object { return py::bool_(o.keep_unsupported); }},
    {"far_field_tolerance", "3D: triangles smaller than this times their distance take a quadrature rule; 0 = exact",
     [](xsr::Options& o, py::handle h, const char* n) { o.far_field_tolerance = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.far_field_tolerance); }},
    {"remesh", "3D, one label: target edge length of an isotropic remeshing that keeps the contours (world units), 0 = none",
     [](xsr::Options& o, py::handle h, const char* n) { o.remesh = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.remesh); }},
    {"device", "OpenCL 'platform:device' (indices); '' = the first device with double precision",
     [](xsr::Options& o, py::handle h, const char* n) { o.device = to_str(h, n); },
     [](const xsr::Options& o) -> py::object { return py::str(o.device); }},
    {"threads", "CPU threads, 0 = every core (at most 1024)",
     [](xsr::Options& o, py::handle h, const char* n) { o.threads = to_int(h, n); },
     [](const xsr::Options& o) -> py::object { return py::int_(o.threads); }},
    {"spacing", "face-mesh spacing in world units, 0 = automatic",
     [](xsr::Options& o, py::handle h, const char* n) { o.spacing = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.spacing); }},
    {"domain_scale", "domain: the contours' box scaled by this (>= 1); a stack closes about halfway to its side",
     [](xsr::Options& o, py::handle h, const char* n) { o.domain_scale = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.domain_scale); }},
    {"max_memory_mib", "largest grid storage, MiB; estimated first, enforced while sampling",
     [](xsr::Options& o, py::handle h, const char* n) { o.max_memory_mib = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.max_memory_mib); }},
    {"max_cells", "most cells the hyperplanes may cut the domain into",
     [](xsr::Options& o, py::handle h, const char* n) {
       const long long v = to_integer(h, n);
       if (v < 0) throw py::value_error(std::string(n) + ": " + std::to_string(v) + " is out of range");
       o.max_cells = std::size_t(v);
     },
     [](const xsr::Options& o) -> py::object { return py::int_(o.max_cells); }},
    {"plane_tolerance", "x domain diagonal: contour points this close lie on their plane",
     [](xsr::Options& o, py::handle h, const char* n) { o.plane_tolerance = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.plane_tolerance); }},
    {"partition_tolerance", "x domain diagonal: arrangement vertices this close lie on a hyperplane",
     [](xsr::Options& o, py::handle h, const char* n) { o.partition_tolerance = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.partition_tolerance); }},
    {"snap", "x domain diagonal: contour points this close to an arrangement edge join it",
     [](xsr::Options& o, py::handle h, const char* n) { o.snap = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.snap); }},
    {"contour_tolerance", "3D: x domain diagonal: each contour thinned (Douglas-Peucker) to within this of it; 0 = every point kept",
     [](xsr::Options& o, py::handle h, const char* n) { o.contour_tolerance = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.contour_tolerance); }},
};

std::string option_names() {
  std::string s;
  for (const OptionSpec& spec : kOptions) s += std::string(spec.name) + ", ";
  return s + "progress, warning";
}

}  // namespace

py::dict default_options() {
  const xsr::Options defaults;
  py::dict d;
  for (const OptionSpec& spec : kOptions) d[spec.name] = spec.get(defaults);
  d["progress"] = py::none();
  d["warning"] = py::none();
  return d;
}

// ---- Results ---------------------------------------------------------------------------------

template <int D>
struct PyResult {
  py::object V, F, N, E, field, origin, domain, timings, warnings, materials;
  double spacing = 0;
};

namespace {

py::dict timings_dict(const xsr::Timings& t) {
  // The keys and order of xsr::Timings::to_json (the command line's --timings).
  py::dict d;
  d["partition"] = t.partition;
  d["face_meshes"] = t.face_meshes;
  d["field"] = t.field;
  d["interpolation"] = t.interpolation;
  d["extraction"] = t.extraction;
  d["total"] = t.total;
  d["cells"] = t.cells;
  d["boundary_vertices"] = t.boundary_vertices;
  d["boundary_simplices"] = t.boundary_simplices;
  d["grid_points"] = t.evaluate.points;
  d["pairs"] = t.evaluate.pairs;
  d["pairs_per_second"] = t.interpolation > 0 ? double(t.evaluate.pairs) / t.interpolation : 0.0;
  d["threads"] = t.evaluate.threads;
  d["device"] = t.evaluate.device;
  return d;
}

template <int D>
PyResult<D> make_result(xsr::Result<D>&& r) {
  PyResult<D> p;
  if constexpr (D == 3) {
    p.V = from_matrix<double>(r.V, 3);
    p.F = from_matrix<int>(r.F, 3);
    p.N = from_matrix<double>(r.N, 3);
  } else {
    p.V = from_matrix<double>(r.V, 2);
    p.E = from_matrix<int>(r.E, 2);
  }
  // The grid's values, x fastest, become a C-order array of shape (nz, ny, nx) / (ny, nx)
  // (samples that hold only their side are ±inf); the array owns the vector.
  std::vector<py::ssize_t> shape;
  for (int a = D - 1; a >= 0; --a) shape.push_back(r.grid.size[a]);
  auto* values = new std::vector<double>(r.grid.dense());
  const py::capsule owner(values, [](void* v) { delete static_cast<std::vector<double>*>(v); });
  if (py::ssize_t(values->size()) != r.grid.count()) values->resize(std::size_t(r.grid.count()), 0.0);
  p.field = py::array_t<double>(shape, values->data(), owner);
  p.origin = from_vec<D>(r.grid.origin);
  p.spacing = r.grid.spacing;
  p.domain = py::make_tuple(from_vec<D>(r.domain.min()), from_vec<D>(r.domain.max()));
  p.timings = timings_dict(r.timings);
  py::list w;
  for (const std::string& m : r.warnings) w.append(py::str(m));
  p.warnings = w;
  py::list materials;
  for (const xsr::Material<D>& mat : r.materials) {
    py::dict d;
    d["label"] = mat.label;
    if constexpr (D == 3) {
      d["V"] = from_matrix<double>(mat.V, 3);
      d["F"] = from_matrix<int>(mat.F, 3);
      d["N"] = from_matrix<double>(mat.N, 3);
    } else {
      d["V"] = from_matrix<double>(mat.V, 2);
      d["E"] = from_matrix<int>(mat.E, 2);
    }
    materials.append(d);
  }
  p.materials = materials;
  return p;
}

}  // namespace

template <int D>
void bind_result(py::module_& m) {
  const std::string name = "Result" + std::to_string(D);
  py::class_<PyResult<D>> c(m, name.c_str(),
                            D == 3 ? "A reconstructed closed surface and the field it is the zero level set of."
                                   : "A reconstructed closed curve and the field it is the zero level set of.");
  if constexpr (D == 3) {
    c.def_readonly("V", &PyResult<D>::V, "#V by 3 vertex positions (float64)")
        .def_readonly("F", &PyResult<D>::F, "#F by 3 triangles (int32), counter-clockwise seen from outside")
        .def_readonly("N", &PyResult<D>::N, "#V by 3 unit outward vertex normals (float64)");
  } else {
    c.def_readonly("V", &PyResult<D>::V, "#V by 2 vertex positions (float64)")
        .def_readonly("E", &PyResult<D>::E, "#E by 2 edges (int32), the interior on their left");
  }
  c.def_readonly("field", &PyResult<D>::field,
                 D == 3 ? "the sampled field (float64, >= 0 inside), shape (nz, ny, nx): field[k, j, i] is the "
                          "sample at origin + spacing * (i, j, k)"
                        : "the sampled field (float64, >= 0 inside), shape (ny, nx): field[j, i] is the sample at "
                          "origin + spacing * (i, j)")
      .def_readonly("origin", &PyResult<D>::origin, "position of the field's sample 0, array (x, y[, z])")
      .def_readonly("spacing", &PyResult<D>::spacing, "distance between neighbouring samples (every axis)")
      .def_readonly("domain", &PyResult<D>::domain, "(min, max): the box that was partitioned and sampled")
      .def_readonly("timings", &PyResult<D>::timings,
                    "dict: seconds per stage (partition, face_meshes, field, interpolation, extraction, total) and "
                    "the sizes that explain them (cells, boundary_vertices, boundary_simplices, grid_points, pairs, "
                    "pairs_per_second, threads, device)")
      .def_readonly("warnings", &PyResult<D>::warnings, "list of str: every warning of the run, in order")
      .def_readonly("materials", &PyResult<D>::materials,
                    D == 3 ? "list of dict, one per label when some contour has a label other than 1 (else empty), in increasing "
                             "label order: label (int), V, F, N as above; the result's own V, F are then the boundary "
                             "of all of them together"
                           : "list of dict, one per label when some contour has a label other than 1 (else empty), in increasing "
                             "label order: label (int), V, E as above; the result's own V, E are then the boundary "
                             "of all of them together")
      .def("__repr__", [name](const PyResult<D>& r) {
        const std::string parts = D == 3 ? std::to_string(py::len(r.V)) + " vertices, " +
                                               std::to_string(py::len(r.F)) + " triangles"
                                         : std::to_string(py::len(r.V)) + " vertices, " +
                                               std::to_string(py::len(r.E)) + " edges";
        return name + "(" + parts + ", " + std::to_string(py::len(r.warnings)) + " warnings)";
      });
}

template void bind_result<2>(py::module_& m);
template void bind_result<3>(py::module_& m);

// ---- Functions -------------------------------------------------------------------------------

namespace {

template <int D>
py::object run_reconstruct(const PySections<D>& ps, xsr::Options& o, Callbacks& cb) {
  const xsr::Sections<D> s = to_cpp(ps);
  o.progress = cb.progress_callback();
  o.warning = cb.warning_callback();
  xsr::Result<D> r;
  try {
    py::gil_scoped_release release;
    r = xsr::reconstruct(s, o);
  } catch (...) {
    cb.rethrow();   // a callback's exception first: it may be why the run failed
    throw;
  }
  cb.rethrow();
  return py::cast(make_result<D>(std::move(r)));
}

}  // namespace

py::object reconstruct(py::handle sections, py::kwargs kwargs) {
  xsr::Options o;
  Callbacks cb;
  for (auto item : kwargs) {
    const std::string key = py::str(item.first);
    if (key == "progress") {
      cb.progress = callable_or_none(item.second, "progress");
      continue;
    }
    if (key == "warning") {
      cb.warning = callable_or_none(item.second, "warning");
      continue;
    }
    const OptionSpec* spec = nullptr;
    for (const OptionSpec& s : kOptions)
      if (key == s.name) spec = &s;
    if (!spec)
      throw py::type_error("reconstruct() got an unexpected keyword argument '" + key + "' (the options are: " +
                           option_names() + ")");
    spec->set(o, item.second, spec->name);
  }
  if (py::isinstance<PySections<3>>(sections)) return run_reconstruct<3>(sections.cast<const PySections<3>&>(), o, cb);
  if (py::isinstance<PySections<2>>(sections)) return run_reconstruct<2>(sections.cast<const PySections<2>&>(), o, cb);
  throw py::type_error("reconstruct(): sections: expected xsr.Sections2 or xsr.Sections3, got " + type_name(sections));
}

std::string reconstruct_doc() {
  const xsr::Options defaults;
  std::string sig = "reconstruct(sections, *", doc;
  for (const OptionSpec& s : kOptions) {
    const std::string value = py::repr(s.get(defaults));
    sig += ", " + std::string(s.name) + "=" + value;
    doc += "    " + std::string(s.name) + " = " + value + ": " + s.help + "\n";
  }
  sig += ", progress=None, warning=None) -> Result2 | Result3\n\n";
  return sig +
         "Reconstructs a closed curve (Sections2) or surface (Sections3): merges sections given twice, validates "
         "them, partitions the domain, meshes the cell faces, interpolates the field on the grid and extracts its "
         "zero level set.\n\nThe keyword arguments are the fields of xsr::Options (defaults: a default Options; "
         "xsr.default_options() gives them as a dict):\n" +
         doc +
         "    progress = None: progress(stage: str, fraction: float) as a long stage advances (from worker "
         "threads, one call at a time)\n"
         "    warning = None: warning(message: str) for each warning as it arises (all of them are also in "
         "Result.warnings)\n\n"
         "An unknown keyword raises TypeError. Invalid sections or options raise xsr.InputError (a ValueError) "
         "naming the section or the option. An exception raised by a callback is raised again when the run "
         "returns (the run itself goes on to its end). The GIL is released during the run.";
}

}  // namespace xsr_python
