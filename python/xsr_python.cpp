// The Python module `xsr` (pybind11): sections, reconstruct, results and the file readers and
// writers of <xsr/xsr.h>. The module docstring (kModuleDoc) is the user's reference; docs/python.md
// repeats it with examples.
//
// Design: Section2/3 and Sections2/3 hold plain Python objects (float64 numpy arrays, lists), so
// that they can be changed in place the Python way; they are checked and converted to
// xsr::Sections<D> when used. Reconstruct's keyword arguments are the fields of xsr::Options,
// read from one table (kOptions) whose defaults come from a default-constructed Options. The GIL
// is released while the library works; callbacks take it back (they may run on worker threads;
// the library serialises them).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <climits>
#include <cstring>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <xsr/xsr.h>

namespace py = pybind11;
using namespace pybind11::literals;

namespace {

using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

std::string type_name(py::handle h) { return Py_TYPE(h.ptr())->tp_name; }

std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Paths: str, bytes or os.PathLike.
std::string path_of(py::handle p) { return py::str(py::module_::import("os").attr("fsdecode")(p)); }

// An array of numbers of the given number of columns (cols > 0: shape (n, cols); cols < 0:
// shape (-cols,)), as a float64 array of its own. `what` names it in errors.
py::array_t<double> numbers(py::handle h, const std::string& what, int cols) {
  const bool text = py::isinstance<py::str>(h) || py::isinstance<py::bytes>(h);
  const InArray a = h.is_none() || text ? py::reinterpret_steal<InArray>(py::handle()) : InArray::ensure(h);
  const std::string expected = cols > 0 ? "(n, " + std::to_string(cols) + ")" : "(" + std::to_string(-cols) + ",)";
  if (!a) throw py::type_error(what + ": expected an array of numbers of shape " + expected + ", got " + type_name(h));
  if (cols > 0 ? (a.ndim() != 2 || a.shape(1) != cols) : (a.ndim() != 1 || a.shape(0) != -cols))
    throw py::value_error(what + ": expected an array of shape " + expected + ", got shape " + shape_of(a));
  py::array_t<double> out(std::vector<py::ssize_t>(a.shape(), a.shape() + a.ndim()));
  if (a.size()) std::memcpy(out.mutable_data(), a.data(), sizeof(double) * std::size_t(a.size()));
  return out;
}

template <int D>
xsr::Vec<D> to_vec(py::handle h, const std::string& what) {
  const py::array_t<double> a = numbers(h, what, -D);
  xsr::Vec<D> v;
  for (int i = 0; i < D; ++i) v[i] = a.data()[i];
  return v;
}

template <int D>
py::array_t<double> from_vec(const xsr::Vec<D>& v) {
  py::array_t<double> a(D);
  for (int i = 0; i < D; ++i) a.mutable_data()[i] = v[i];
  return a;
}

// A #rows by cols numpy array (C order) of any Eigen matrix, of the given element type.
template <class T, class M>
py::array_t<T> from_matrix(const M& m, int cols) {
  py::array_t<T> a({py::ssize_t(m.rows()), py::ssize_t(cols)});
  T* p = a.mutable_data();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (int j = 0; j < cols; ++j) p[i * cols + j] = T(m(i, j));
  return a;
}

// ---- Sections --------------------------------------------------------------------------------

template <int D>
struct PySection {
  py::array_t<double> origin, normal;
  py::list contours;

  void set_origin(py::handle h) { origin = numbers(h, "origin", -D); }
  void set_normal(py::handle h) { normal = numbers(h, "normal", -D); }
  void set_contours(py::handle h) {
    if (py::isinstance<py::str>(h) || !py::isinstance<py::iterable>(h))
      throw py::type_error("contours: expected a list of arrays of shape (n, " + std::to_string(D) + "), got " +
                           type_name(h));
    py::list l;
    int c = 0;
    for (py::handle item : h) l.append(numbers(item, "contour " + std::to_string(c++), D));
    contours = l;
  }
};

template <int D>
struct PySections {
  py::list sections;
  py::object domain = py::none();
  std::string source;

  void set_sections(py::handle h);
  void set_domain(py::handle h) {
    if (h.is_none()) {
      domain = py::none();
      return;
    }
    const py::array_t<double> a = numbers(h, "domain (min, max)", D);
    if (a.shape(0) != 2)
      throw py::value_error("domain: expected (min, max), two points of " + std::to_string(D) + " coordinates, got " +
                            std::to_string(a.shape(0)) + " points");
    xsr::Vec<D> lo, hi;
    for (int i = 0; i < D; ++i) lo[i] = a.data()[i], hi[i] = a.data()[D + i];
    domain = py::make_tuple(from_vec<D>(lo), from_vec<D>(hi));
  }
};

template <int D>
const char* section_name() { return D == 2 ? "xsr.Section2" : "xsr.Section3"; }

template <int D>
void PySections<D>::set_sections(py::handle h) {
  if (py::isinstance<py::str>(h) || !py::isinstance<py::iterable>(h))
    throw py::type_error(std::string("sections: expected a list of ") + section_name<D>() + ", got " + type_name(h));
  py::list l;
  int k = 0;
  for (py::handle item : h) {
    if (!py::isinstance<PySection<D>>(item))
      throw py::type_error("sections[" + std::to_string(k) + "]: expected " + section_name<D>() + ", got " +
                           type_name(item));
    l.append(item);
    ++k;
  }
  sections = l;
}

// Checks the Python objects (the user may have changed them in place) and converts them.
template <int D>
xsr::Sections<D> to_cpp(const PySections<D>& ps) {
  xsr::Sections<D> s;
  s.source = ps.source;
  int k = 0;
  for (py::handle item : ps.sections) {
    const std::string where = "section " + std::to_string(k++);
    if (!py::isinstance<PySection<D>>(item))
      throw py::type_error(where + ": expected " + section_name<D>() + ", got " + type_name(item));
    const PySection<D>& p = item.cast<const PySection<D>&>();
    xsr::Section<D> sec;
    sec.origin = to_vec<D>(p.origin, where + ": origin");
    sec.normal = to_vec<D>(p.normal, where + ": normal");
    int c = 0;
    for (py::handle contour : p.contours) {
      const py::array_t<double> a = numbers(contour, where + ", contour " + std::to_string(c++), D);
      xsr::Points<D> P(a.shape(0), D);   // row major, as the array
      if (a.size()) std::memcpy(P.data(), a.data(), sizeof(double) * std::size_t(a.size()));
      sec.contours.push_back(std::move(P));
    }
    s.sections.push_back(std::move(sec));
  }
  if (!ps.domain.is_none()) {
    const py::tuple t = py::reinterpret_borrow<py::tuple>(ps.domain);
    s.domain = xsr::Box<D>(to_vec<D>(t[0], "domain min"), to_vec<D>(t[1], "domain max"));
  }
  return s;
}

template <int D>
PySections<D> from_cpp(const xsr::Sections<D>& s) {
  PySections<D> ps;
  ps.source = s.source;
  for (const xsr::Section<D>& sec : s.sections) {
    PySection<D> p;
    p.origin = from_vec<D>(sec.origin);
    p.normal = from_vec<D>(sec.normal);
    for (const xsr::Points<D>& P : sec.contours) p.contours.append(from_matrix<double>(P, D));
    ps.sections.append(py::cast(std::move(p)));
  }
  if (s.domain) ps.domain = py::make_tuple(from_vec<D>(s.domain->min()), from_vec<D>(s.domain->max()));
  return ps;
}

template <int D>
std::string repr_array(const py::array_t<double>& a) {
  std::ostringstream o;
  o << "[";
  for (int i = 0; i < D && i < a.size(); ++i) o << (i ? ", " : "") << a.data()[i];
  return o.str() + "]";
}

template <int D>
void bind_sections(py::module_& m) {
  const std::string d = std::to_string(D);
  const std::string section = "Section" + d, sections = "Sections" + d;
  const char* contour_doc = D == 3 ? "closed polygons on the plane, each an array (n, 3), its first point not "
                                     "repeated; the section's region is their even-odd fill"
                                   : "inside intervals of the line, each an array (2, 2) holding its two ends";
  py::class_<PySection<D>>(m, section.c_str(),
                           (std::string("One cutting ") + (D == 3 ? "plane" : "line") +
                            " and what it cuts: origin, normal (arrays of shape (" + d +
                            ",)) and contours (a list of " + contour_doc +
                            "). No contours: the hyperplane misses the shape.")
                               .c_str())
      .def(py::init([](py::handle origin, py::handle normal, py::handle contours) {
             PySection<D> s;
             s.set_origin(origin);
             s.set_normal(normal);
             s.set_contours(contours);
             return s;
           }),
           "origin"_a, "normal"_a, "contours"_a = py::list())
      .def_property("origin", [](const PySection<D>& s) { return s.origin; }, &PySection<D>::set_origin,
                    "a point on the hyperplane, float64 array of shape (D,)")
      .def_property("normal", [](const PySection<D>& s) { return s.normal; }, &PySection<D>::set_normal,
                    "its normal (need not be unit length), float64 array of shape (D,)")
      .def_property("contours", [](const PySection<D>& s) { return s.contours; }, &PySection<D>::set_contours,
                    contour_doc)
      .def_property_readonly_static("dimension", [](py::handle) { return D; })
      .def("__repr__", [section](const PySection<D>& s) {
        return section + "(origin=" + repr_array<D>(s.origin) + ", normal=" + repr_array<D>(s.normal) + ", " +
               std::to_string(py::len(s.contours)) + " contours)";
      });

  py::class_<PySections<D>>(m, sections.c_str(),
                            ("The input of a reconstruction: sections (a list of " + section +
                             "), domain (None: the contours' box scaled by domain_scale; or (min, max), two arrays "
                             "of shape (" + d + ",)) and source (the file name that error messages name).")
                                .c_str())
      .def(py::init([](py::handle sections, py::handle domain, std::string source) {
             PySections<D> s;
             s.set_sections(sections);
             s.set_domain(domain);
             s.source = std::move(source);
             return s;
           }),
           "sections"_a = py::list(), "domain"_a = py::none(), "source"_a = "")
      .def_static(
          "from_arrays",
          [](py::handle origins, py::handle normals, py::handle contours, py::handle domain) {
            const py::array_t<double> O = numbers(origins, "origins", D), N = numbers(normals, "normals", D);
            if (N.shape(0) != O.shape(0))
              throw py::value_error("normals: " + std::to_string(N.shape(0)) + " normals for " +
                                    std::to_string(O.shape(0)) + " origins");
            const py::ssize_t K = O.shape(0);
            std::vector<py::object> lists;
            if (!contours.is_none())
              for (py::handle c : contours) lists.push_back(py::reinterpret_borrow<py::object>(c));
            if (!contours.is_none() && py::ssize_t(lists.size()) != K)
              throw py::value_error("contours: " + std::to_string(lists.size()) + " lists of contours for " +
                                    std::to_string(K) + " sections");
            PySections<D> s;
            for (py::ssize_t k = 0; k < K; ++k) {
              PySection<D> p;
              p.origin = numbers(O[py::int_(k)], "origins", -D);
              p.normal = numbers(N[py::int_(k)], "normals", -D);
              try {
                if (!lists.empty()) p.set_contours(lists[std::size_t(k)]);
              } catch (py::error_already_set& e) {
                throw;
              } catch (const py::builtin_exception& e) {
                // name the section: "contours of section 2, contour 0: ..."
                const std::string what = "section " + std::to_string(k) + ", " + e.what();
                if (dynamic_cast<const py::type_error*>(&e)) throw py::type_error(what);
                throw py::value_error(what);
              }
              s.sections.append(py::cast(std::move(p)));
            }
            s.set_domain(domain);
            return s;
          },
          "origins"_a, "normals"_a, "contours"_a = py::none(), "domain"_a = py::none(),
          ("Sections from arrays: origins and normals of shape (K, " + d + "), contours a list of K lists of " +
           "arrays (" + (D == 3 ? "n, 3" : "2, 2") + "), or None for K hyperplanes that miss the shape.")
              .c_str())
      .def_property("sections", [](const PySections<D>& s) { return s.sections; }, &PySections<D>::set_sections,
                    ("the list of " + section + " (a Python list: append, remove, reorder it in place)").c_str())
      .def_property("domain", [](const PySections<D>& s) { return s.domain; }, &PySections<D>::set_domain,
                    "None, or (min, max): the box that is partitioned and sampled")
      .def_readwrite("source", &PySections<D>::source, "the file read ('' if built in memory)")
      .def_property_readonly_static("dimension", [](py::handle) { return D; })
      .def("__len__", [](const PySections<D>& s) { return py::len(s.sections); })
      .def("__iter__", [](const PySections<D>& s) { return s.sections.attr("__iter__")(); })
      .def("__getitem__", [](const PySections<D>& s, py::handle i) { return py::object(s.sections[i]); })
      .def("__repr__", [sections](const PySections<D>& s) {
        std::size_t contours = 0;
        for (py::handle item : s.sections)
          if (py::isinstance<PySection<D>>(item)) contours += py::len(item.cast<const PySection<D>&>().contours);
        return sections + "(" + std::to_string(py::len(s.sections)) + " sections, " + std::to_string(contours) +
               " contours" + (s.domain.is_none() ? "" : ", with a domain") +
               (s.source.empty() ? "" : ", from '" + s.source + "'") + ")";
      });
}

// ---- Callbacks -------------------------------------------------------------------------------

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

py::object callable_or_none(py::handle h, const char* name) {
  if (!h.is_none() && !PyCallable_Check(h.ptr()))
    throw py::type_error(std::string(name) + ": expected a callable or None, got " + type_name(h));
  return py::reinterpret_borrow<py::object>(h);
}

// Warnings of readers and writers, when no callback is given: Python's warnings.warn.
py::object python_warn() {
  return py::cpp_function([](const std::string& m) {
    py::module_::import("warnings").attr("warn")(m, py::handle(PyExc_UserWarning), 1);
  });
}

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
    {"gradient", "off-contour gradient at face vertices: 'zero' or 'distance'",
     [](xsr::Options& o, py::handle h, const char* n) { o.gradient = xsr::parse_gradient(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.gradient)); }},
    {"interpolation", "inside a cell: 'hermite' (smooth) or 'linear'",
     [](xsr::Options& o, py::handle h, const char* n) { o.interpolation = xsr::parse_interpolation(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.interpolation)); }},
    {"backend", "where the grid is evaluated: 'cpu' or 'opencl'",
     [](xsr::Options& o, py::handle h, const char* n) { o.backend = xsr::parse_backend(to_str(h, n)); },
     [](const xsr::Options& o) -> py::object { return py::str(xsr::to_string(o.backend)); }},
    {"device", "OpenCL 'platform:device' (indices); '' = the first device",
     [](xsr::Options& o, py::handle h, const char* n) { o.device = to_str(h, n); },
     [](const xsr::Options& o) -> py::object { return py::str(o.device); }},
    {"threads", "CPU threads, 0 = every core (at most 1024)",
     [](xsr::Options& o, py::handle h, const char* n) { o.threads = to_int(h, n); },
     [](const xsr::Options& o) -> py::object { return py::int_(o.threads); }},
    {"spacing", "face-mesh spacing in world units, 0 = automatic",
     [](xsr::Options& o, py::handle h, const char* n) { o.spacing = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.spacing); }},
    {"domain_scale", "domain: the contours' box scaled by this (>= 1)",
     [](xsr::Options& o, py::handle h, const char* n) { o.domain_scale = to_double(h, n); },
     [](const xsr::Options& o) -> py::object { return py::float_(o.domain_scale); }},
    {"max_memory_mib", "largest grid, MiB; checked before anything is allocated",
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
};

std::string option_names() {
  std::string s;
  for (const OptionSpec& spec : kOptions) s += std::string(spec.name) + ", ";
  return s + "progress, warning";
}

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
  py::object V, F, N, E, field, origin, domain, timings, warnings;
  double spacing = 0;
};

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
  // without a copy: the array owns the vector.
  std::vector<py::ssize_t> shape;
  for (int a = D - 1; a >= 0; --a) shape.push_back(r.grid.size[a]);
  auto* values = new std::vector<double>(std::move(r.grid.values));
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
  return p;
}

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
      .def("__repr__", [name](const PyResult<D>& r) {
        const std::string parts = D == 3 ? std::to_string(py::len(r.V)) + " vertices, " +
                                               std::to_string(py::len(r.F)) + " triangles"
                                         : std::to_string(py::len(r.V)) + " vertices, " +
                                               std::to_string(py::len(r.E)) + " edges";
        return name + "(" + parts + ", " + std::to_string(py::len(r.warnings)) + " warnings)";
      });
}

// ---- Functions -------------------------------------------------------------------------------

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

py::object read_sections(py::handle path, py::handle warning) {
  Callbacks cb;
  cb.warning = warning.is_none() ? python_warn() : callable_or_none(warning, "warning");
  xsr::AnySections a = xsr::read_any_sections(path_of(path), cb.warning_callback());
  cb.rethrow();
  if (a.dimension == 2) return py::cast(from_cpp<2>(a.s2));
  return py::cast(from_cpp<3>(a.s3));
}

void write_sections(py::handle path, py::handle sections) {
  const std::string p = path_of(path);
  if (py::isinstance<PySections<3>>(sections)) return xsr::write_sections<3>(p, to_cpp(sections.cast<const PySections<3>&>()));
  if (py::isinstance<PySections<2>>(sections)) return xsr::write_sections<2>(p, to_cpp(sections.cast<const PySections<2>&>()));
  throw py::type_error("write_sections(): sections: expected xsr.Sections2 or xsr.Sections3, got " + type_name(sections));
}

py::tuple read_mesh(py::handle path) {
  const xsr::TriangleMesh m = xsr::read_mesh(path_of(path));
  return py::make_tuple(from_matrix<double>(m.V, 3), from_matrix<int>(m.F, 3));
}

void write_mesh(py::handle path, py::handle V, py::handle F, py::handle N, py::handle warning) {
  const std::string p = path_of(path);
  const py::array_t<double> v = numbers(V, "V", 3);
  // Triangles must be integers: a float array is refused rather than truncated.
  const py::array f0 = py::array::ensure(F);
  if (!f0 || (f0.dtype().kind() != 'i' && f0.dtype().kind() != 'u'))
    throw py::type_error("F: expected an integer array of shape (n, 3), got " +
                         (f0 ? "dtype " + std::string(py::str(f0.dtype())) : type_name(F)));
  using IntArray = py::array_t<long long, py::array::c_style | py::array::forcecast>;
  const IntArray f = IntArray::ensure(f0);
  if (f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("F: expected an array of shape (n, 3), got shape " + shape_of(f));
  Eigen::MatrixXd EV(v.shape(0), 3), EN;
  Eigen::MatrixXi EF(f.shape(0), 3);
  for (py::ssize_t i = 0; i < v.shape(0); ++i)
    for (int j = 0; j < 3; ++j) EV(i, j) = v.data()[i * 3 + j];
  for (py::ssize_t i = 0; i < f.shape(0); ++i)
    for (int j = 0; j < 3; ++j) {
      const long long x = f.data()[i * 3 + j];
      if (x < 0 || x >= v.shape(0))
        throw xsr::InputError("", "F", "triangle " + std::to_string(i) + " has vertex index " + std::to_string(x) +
                                           ", out of range for " + std::to_string(v.shape(0)) + " vertices");
      EF(i, j) = int(x);
    }
  if (!N.is_none()) {
    const py::array_t<double> n = numbers(N, "N", 3);
    if (n.shape(0) != v.shape(0))
      throw py::value_error("N: " + std::to_string(n.shape(0)) + " normals for " + std::to_string(v.shape(0)) +
                            " vertices");
    EN.resize(n.shape(0), 3);
    for (py::ssize_t i = 0; i < n.shape(0); ++i)
      for (int j = 0; j < 3; ++j) EN(i, j) = n.data()[i * 3 + j];
  }
  Callbacks cb;
  cb.warning = warning.is_none() ? python_warn() : callable_or_none(warning, "warning");
  xsr::write_mesh(p, EV, EF, EN, cb.warning_callback());
  cb.rethrow();
}

const char* const kModuleDoc = R"doc(xsr: smooth closed curves (2D) and surfaces (3D) from cross sections.

    import numpy as np, xsr
    s = xsr.read_sections("input.json")          # Sections2 or Sections3 (.json, or .csl for 3D)
    r = xsr.reconstruct(s, resolution=64)        # Result3: r.V (#V, 3), r.F (#F, 3)
    xsr.write_mesh("out.off", r.V, r.F)
    print(r.timings["total"], r.warnings)

Sections (the input)
  Section3(origin, normal, contours=[])   one cutting plane: origin and normal are arrays of shape
      (3,); contours a list of closed polygons on the plane, each an array (n, 3) with its first
      point not repeated; the section's region is their even-odd fill.
  Section2(origin, normal, contours=[])   one cutting line: origin, normal of shape (2,); each
      contour is one inside interval of the line, an array (2, 2) holding its two ends.
      A section without contours is a hyperplane that misses the shape.
  Sections3(sections=[], domain=None, source=""), Sections2(...)   sections: a list of Section3
      (Section2); domain: None (the contours' box scaled by domain_scale) or (min, max), two
      arrays of shape (D,); source: the file name that error messages name.
  Sections3.from_arrays(origins, normals, contours=None, domain=None)   the same from arrays:
      origins and normals (K, D), contours a list of K lists of arrays.
  Every attribute holds plain Python objects (float64 numpy arrays, lists), so they can be
  changed in place: s.sections.append(sec), sec.origin[2] = 0.5, sec.contours.append(P).
  Assigning converts and checks the value; all is checked again when the sections are used.
  len(s), s[k] and iteration go through s.sections. Sections2/3.dimension is 2/3.

Functions
  read_sections(path, warning=None) -> Sections2 | Sections3
  write_sections(path, sections)                    .json (2D, 3D) or .csl (3D), by extension
  reconstruct(sections, **options) -> Result2 | Result3   (see its docstring for the options)
  default_options() -> dict                         the keyword arguments of reconstruct and
                                                    their defaults (those of xsr::Options)
  read_mesh(path) -> (V, F)                         .off .obj .ply .stl
  write_mesh(path, V, F, N=None, warning=None)
  warning: a callable taking the message; None: readers and writers pass warnings to
  warnings.warn, reconstruct collects them in Result.warnings only.

Results
  Result3: V (#V, 3) float64, F (#F, 3) int32 counter-clockwise seen from outside, N (#V, 3)
           outward unit vertex normals.
  Result2: V (#V, 2) float64, E (#E, 2) int32 edges with the interior on their left.
  Both: field: the sampled field (>= 0 inside), float64 of shape (nz, ny, nx) in 3D, (ny, nx)
        in 2D (the grid stores x fastest): field[k, j, i] is the sample at
        origin + spacing * (i, j, k); origin (D,) and spacing (float) are attributes of the
        result; domain (min, max); timings (dict: seconds per stage and the evaluator's
        statistics, the keys of the command line's --timings); warnings (list of str).

Errors
  Invalid input or options raise xsr.InputError, a subclass of ValueError, with the library's
  message, which names the file, the section ("section 3, contour 1") or the option
  ("resolution: must be an integer of at least 2, got 1"). Arguments of the wrong type raise
  TypeError.
)doc";

}  // namespace

PYBIND11_MODULE(xsr, m) {
  m.doc() = kModuleDoc;
#ifdef XSR_VERSION
  m.attr("__version__") = XSR_VERSION;
#endif
  // xsr::InputError -> xsr.InputError, a ValueError carrying the same message.
  py::register_exception<xsr::InputError>(m, "InputError", PyExc_ValueError)
      .attr("__doc__") = "Invalid input or options: the message names the file, the section or the option.";

  bind_sections<2>(m);
  bind_sections<3>(m);
  bind_result<2>(m);
  bind_result<3>(m);

  m.def("read_sections", &read_sections, "path"_a, "warning"_a = py::none(),
        "Reads a sections file: .json (2D or 3D) or .csl (3D). Returns Sections2 or Sections3 (source = path). "
        "Warnings go to warning(message), or to warnings.warn when it is None. Bad files raise xsr.InputError.");
  m.def("write_sections", &write_sections, "path"_a, "sections"_a,
        "Writes Sections2 or Sections3 by the extension of path: .json (numbers read back bit for bit), or .csl "
        "for 3D (the domain is not stored in .csl).");
  m.def("default_options", &default_options,
        "The keyword arguments of reconstruct with their defaults (those of a default xsr::Options), as a dict.");
  m.def("read_mesh", &read_mesh, "path"_a,
        "Reads a triangle mesh (.off .obj .ply .stl): returns (V, F), V (#V, 3) float64 and F (#F, 3) int32.");
  m.def("write_mesh", &write_mesh, "path"_a, "V"_a, "F"_a, "N"_a = py::none(), "warning"_a = py::none(),
        "Writes a triangle mesh by the extension of path (.off .obj .ply .stl): V (#V, 3), F (#F, 3) integer "
        "indices, N (#V, 3) vertex normals or None. Warnings go to warning(message), or to warnings.warn.");
  {
    py::options options;
    options.disable_function_signatures();
    static const std::string doc = reconstruct_doc();
    m.def("reconstruct", &reconstruct, "sections"_a, doc.c_str());
  }
}
