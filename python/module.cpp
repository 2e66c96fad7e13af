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
//
// Files: convert.h (conversions of Python values, the Section/Sections objects), callbacks.h
// (Python callbacks for the library), sections.cpp (the classes Section2/3, Sections2/3),
// reconstruct.cpp (options, Result2/3, reconstruct), bindings.h (what they give this file) and
// this one: the file functions, the module docstring and the module itself.
#include <string>

#include "bindings.h"
#include "callbacks.h"
#include "convert.h"

using namespace pybind11::literals;

namespace xsr_python {

namespace {

// ---- File functions --------------------------------------------------------------------------

py::object read_sections(py::handle path, py::handle warning, py::handle roi) {
  Callbacks cb;
  cb.warning = warning.is_none() ? python_warn() : callable_or_none(warning, "warning");
  // roi: an RT Structure Set's ROI Name (str) or ROI Number (int); None for the only one.
  std::string r;
  if (py::isinstance<py::str>(roi)) r = roi.cast<std::string>();
  else if (py::isinstance<py::int_>(roi) && !py::isinstance<py::bool_>(roi)) r = py::str(roi).cast<std::string>();
  else if (!roi.is_none())
    throw py::type_error("read_sections(): roi: expected a str (ROI Name), an int (ROI Number) or None, got " +
                         type_name(roi));
  xsr::AnySections a = xsr::read_any_sections(path_of(path), cb.warning_callback(), r);
  cb.rethrow();
  if (a.dimension == 2) return py::cast(from_cpp<2>(a.s2));
  return py::cast(from_cpp<3>(a.s3));
}

py::list rtstruct_rois(py::handle path) {
  py::list out;
  for (const xsr::RtstructRoi& r : xsr::rtstruct_rois(path_of(path)))
    out.append(py::dict("number"_a = r.number, "name"_a = r.name, "contours"_a = r.contours));
  return out;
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

// ---- The module ------------------------------------------------------------------------------

const char* const kModuleDoc = R"doc(xsr: smooth closed curves (2D) and surfaces (3D) from cross sections.

    import numpy as np, xsr
    s = xsr.read_sections("input.json")          # Sections2 or Sections3 (.json; 3D also .csl, .dcm)
    r = xsr.reconstruct(s, resolution=64)        # Result3: r.V (#V, 3), r.F (#F, 3)
    xsr.write_mesh("out.off", r.V, r.F)
    print(r.timings["total"], r.warnings)

Sections (the input)
  Section3(origin, normal, contours=[], labels=[], normals=[])   one cutting plane: origin and normal are
      arrays of shape (3,); contours a list of closed polygons on the plane, each an array (n, 3)
      with its first point not repeated; the section's region is their even-odd fill (one label).
  Section2(origin, normal, contours=[], labels=[], normals=[])   one cutting line: origin, normal of shape
      (2,); each contour is one inside interval of the line, an array (2, 2) holding its two ends.
      labels: per contour its label (material; int >= 0, >= 1 in 2D), or []: every contour 1. A
      point has the label of the innermost contour around it; a contour of label 0 or of the
      label around it is a hole, inside which the label around its parent returns.
      normals: per contour the shape's outward normal at each point (an array shaped as the
      contour), or []: none given; gradient="surface" uses them in place of its estimate (one label
      only: with several they are not used, and a warning says so).
      A section without contours is a hyperplane that misses the shape.
  Sections3(sections=[], domain=None, source=""), Sections2(...)   sections: a list of Section3
      (Section2); domain: None (the contours' box scaled by domain_scale) or (min, max), two
      arrays of shape (D,); source: the file name that error messages name.
  Sections3.from_arrays(origins, normals, contours=None, domain=None, surface_normals=None)   the
      same from arrays: origins and normals (K, D), contours a list of K lists of arrays,
      surface_normals None or K lists of arrays shaped as the contours.
  Every attribute holds plain Python objects (float64 numpy arrays, lists), so they can be
  changed in place: s.sections.append(sec), sec.origin[2] = 0.5, sec.contours.append(P).
  Assigning converts and checks the value; all is checked again when the sections are used.
  len(s), s[k] and iteration go through s.sections. Sections2/3.dimension is 2/3.

Functions
  read_sections(path, warning=None, roi=None) -> Sections2 | Sections3
                                                    .json, .csl (3D) or .dcm (a DICOM RT Structure
                                                    Set, 3D): roi picks its ROI by name (str) or
                                                    number (int); None: every ROI, each contour
                                                    labelled with its ROI Number
  rtstruct_rois(path) -> list of dict               the ROIs of a DICOM RT Structure Set:
                                                    {"number": int, "name": str, "contours": int}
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
        statistics, the keys of the command line's --timings but 'backend'); warnings (list of str).

Errors
  Invalid input or options raise xsr.InputError, a subclass of ValueError, with the library's
  message, which names the file, the section ("section 3, contour 1") or the option
  ("resolution: must be an integer of at least 2, got 1"). Arguments of the wrong type raise
  TypeError.
)doc";

}  // namespace

}  // namespace xsr_python

using namespace xsr_python;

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

  m.def("read_sections", &read_sections, "path"_a, "warning"_a = py::none(), "roi"_a = py::none(),
        "Reads a sections file: .json (2D or 3D), .csl (3D) or .dcm (a DICOM RT Structure Set, 3D). Returns "
        "Sections2 or Sections3 (source = path). roi picks the RT Structure Set's ROI by name (str) or number "
        "(int), without labels; None reads every ROI, each contour labelled with its ROI Number (one ROI: no labels); "
        "roi for another format is an error. "
        "Warnings go to warning(message), or to warnings.warn when it is None. Bad files raise xsr.InputError.");
  m.def("rtstruct_rois", &rtstruct_rois, "path"_a,
        "The ROIs of a DICOM RT Structure Set, in the file's order: a list of dicts {'number': ROI Number (the label "
        "of its contours when every ROI is read), 'name': ROI Name, 'contours': how many contours it has}. Bad files "
        "raise xsr.InputError.");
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
