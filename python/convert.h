// Shared by the files of the Python module `xsr` (module.cpp describes the design): checking and
// converting Python values (arrays of numbers, paths), and Section2/3, Sections2/3 with their
// conversions to and from xsr::Sections<D>. Named namespace xsr_python, not an anonymous one: the
// classes are bound in sections.cpp and cast in the other files, so every file must see one type.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstring>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include <xsr/xsr.h>

namespace py = pybind11;

namespace xsr_python {

using InArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

inline std::string type_name(py::handle h) { return Py_TYPE(h.ptr())->tp_name; }

inline std::string shape_of(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t d = 0; d < a.ndim(); ++d) s += (d ? ", " : "") + std::to_string(a.shape(d));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

// Paths: str, bytes or os.PathLike.
inline std::string path_of(py::handle p) { return py::str(py::module_::import("os").attr("fsdecode")(p)); }

// An array of numbers of the given number of columns (cols > 0: shape (n, cols); cols < 0:
// shape (-cols,)), as a float64 array of its own. `what` names it in errors.
inline py::array_t<double> numbers(py::handle h, const std::string& what, int cols) {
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

// ---- Sections: the Python objects ---------------------------------------------------------

// A contour's label: an integer (int, numpy integer; not bool, not float) of at least 0 (D = 2:
// 1, an interval is never the outside) that fits an int.
template <int D>
int label_of(py::handle h, const std::string& what) {
  if (py::isinstance<py::bool_>(h) || !PyIndex_Check(h.ptr()))
    throw py::type_error(what + ": a label is an int, got " + type_name(h));
  const py::int_ i(py::reinterpret_borrow<py::object>(h));
  int overflow = 0;
  long long v = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
  if (overflow) v = overflow > 0 ? std::numeric_limits<long long>::max() : std::numeric_limits<long long>::min();
  const int least = D == 2 ? 1 : 0;
  if (v > std::numeric_limits<int>::max())
    throw py::value_error(what + ": label " + py::str(i.ptr()).cast<std::string>() + " is too large (at most " +
                          std::to_string(std::numeric_limits<int>::max()) + ")");
  if (v < least)
    throw py::value_error(what + ": label " + py::str(i.ptr()).cast<std::string>() +
                          (D == 2 ? ": must be at least 1 (a 2D interval's label is its inside's, never 0)"
                                  : ": must be at least 0 (0 is the outside)"));
  return int(v);
}

template <int D>
struct PySection {
  // A list of arrays shaped (n, D), item k named `item` + k in errors: the contours and their normals.
  static py::list arrays_per_contour(py::handle h, const std::string& field, const std::string& note,
                                     const std::string& item) {
    if (py::isinstance<py::str>(h) || !py::isinstance<py::iterable>(h))
      throw py::type_error(field + ": expected a list of arrays of shape (n, " + std::to_string(D) + ")" + note +
                           ", got " + type_name(h));
    py::list l;
    int c = 0;
    for (py::handle i : h) l.append(numbers(i, item + std::to_string(c++), D));
    return l;
  }

  py::array_t<double> origin, normal;
  py::list contours;

  void set_origin(py::handle h) { origin = numbers(h, "origin", -D); }
  void set_normal(py::handle h) { normal = numbers(h, "normal", -D); }
  void set_contours(py::handle h) { contours = arrays_per_contour(h, "contours", "", "contour "); }
  // Per contour the shape's outward normal at each point (an array shaped as the contour), or
  // empty: none given.
  py::list normals;
  void set_normals(py::handle h) {
    normals = h.is_none() ? py::list() : arrays_per_contour(h, "normals", " (one per contour)", "normals of contour ");
  }
  // Per contour its label (an int >= 0; >= 1 in 2D), or empty: every contour 1.
  py::list labels;
  void set_labels(py::handle h) {
    if (h.is_none()) {
      labels = py::list();
      return;
    }
    if (py::isinstance<py::str>(h) || !py::isinstance<py::iterable>(h))
      throw py::type_error("labels: expected a list of int (one per contour), got " + type_name(h));
    py::list l;
    int c = 0;
    for (py::handle item : h) l.append(label_of<D>(item, "labels[" + std::to_string(c++) + "]"));
    labels = l;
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
    int c1 = 0;
    for (py::handle normals : p.normals) {
      const py::array_t<double> a = numbers(normals, where + ", normals of contour " + std::to_string(c1++), D);
      xsr::Points<D> G(a.shape(0), D);
      if (a.size()) std::memcpy(G.data(), a.data(), sizeof(double) * std::size_t(a.size()));
      sec.surface_normals.push_back(std::move(G));
    }
    int c2 = 0;
    for (py::handle l : p.labels) sec.labels.push_back(label_of<D>(l, where + ", labels[" + std::to_string(c2++) + "]"));
    if (!sec.labels.empty() && sec.labels.size() != sec.contours.size())
      throw py::value_error(where + ": " + std::to_string(sec.labels.size()) + " labels for " +
                            std::to_string(sec.contours.size()) + " contours: one label per contour, or none");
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
    for (const xsr::Points<D>& G : sec.surface_normals) p.normals.append(from_matrix<double>(G, D));
    for (int l : sec.labels) p.labels.append(l);
    ps.sections.append(py::cast(std::move(p)));
  }
  if (s.domain) ps.domain = py::make_tuple(from_vec<D>(s.domain->min()), from_vec<D>(s.domain->max()));
  return ps;
}

}  // namespace xsr_python
