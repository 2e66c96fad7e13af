// The classes Section2/3 and Sections2/3 of the Python module `xsr` (the objects are in convert.h).
#include <cstddef>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "bindings.h"
#include "convert.h"

using namespace pybind11::literals;

namespace xsr_python {

namespace {

template <int D>
std::string repr_array(const py::array_t<double>& a) {
  std::ostringstream o;
  o << "[";
  for (int i = 0; i < D && i < a.size(); ++i) o << (i ? ", " : "") << a.data()[i];
  return o.str() + "]";
}

}  // namespace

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
                            ",)), contours (a list of " + contour_doc +
                            "), labels (per contour its label, a list of int; []: every contour 1) and normals "
                            "(per contour the shape's outward normal at each point, an array shaped as the contour; "
                            "[]: none given, Gradient 'surface' estimates them). No contours: the hyperplane misses "
                            "the shape.")
                               .c_str())
      .def(py::init([](py::handle origin, py::handle normal, py::handle contours, py::handle labels,
                       py::handle normals) {
             PySection<D> s;
             s.set_origin(origin);
             s.set_normal(normal);
             s.set_contours(contours);
             s.set_labels(labels);
             s.set_normals(normals);
             return s;
           }),
           "origin"_a, "normal"_a, "contours"_a = py::list(), "labels"_a = py::list(), "normals"_a = py::list())
      .def_property("origin", [](const PySection<D>& s) { return s.origin; }, &PySection<D>::set_origin,
                    "a point on the hyperplane, float64 array of shape (D,)")
      .def_property("normal", [](const PySection<D>& s) { return s.normal; }, &PySection<D>::set_normal,
                    "its normal (need not be unit length), float64 array of shape (D,)")
      .def_property("contours", [](const PySection<D>& s) { return s.contours; }, &PySection<D>::set_contours,
                    contour_doc)
      .def_property("labels", [](const PySection<D>& s) { return s.labels; }, &PySection<D>::set_labels,
                    D == 3 ? "per contour its label (material), a list of int >= 0, or [] (None assigns []): every "
                             "contour 1. A point of the plane has the label of the innermost contour around it; a "
                             "contour of label 0 or of the label around it is a hole"
                           : "per interval its label (material, the label of its inside), a list of int >= 1, or [] "
                             "(None assigns []): every interval 1")
      .def_property("normals", [](const PySection<D>& s) { return s.normals; }, &PySection<D>::set_normals,
                    "per contour the shape's outward normal at each of its points, float64 arrays shaped as the "
                    "contours, or [] (None assigns []): none given. Only gradient 'surface' uses them, in place of "
                    "its estimate, and not with several labels (a warning says so)")
      .def_property_readonly_static("dimension", [](py::handle) { return D; })
      .def("__repr__", [section](const PySection<D>& s) {
        std::string labels;
        for (py::handle l : s.labels) labels += (labels.empty() ? "" : ", ") + std::string(py::str(l));
        return section + "(origin=" + repr_array<D>(s.origin) + ", normal=" + repr_array<D>(s.normal) + ", " +
               std::to_string(py::len(s.contours)) + " contours" +
               (labels.empty() ? std::string() : ", labels [" + labels + "]") +
               (py::len(s.normals) ? ", with normals" : "") + ")";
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
          [](py::handle origins, py::handle normals, py::handle contours, py::handle domain,
             py::handle surface_normals) {
            const py::array_t<double> O = numbers(origins, "origins", D), N = numbers(normals, "normals", D);
            if (N.shape(0) != O.shape(0))
              throw py::value_error("normals: " + std::to_string(N.shape(0)) + " normals for " +
                                    std::to_string(O.shape(0)) + " origins");
            const py::ssize_t K = O.shape(0);
            // One list per section, or none when h is None.
            const auto per_section = [K](py::handle h, const std::string& name, const std::string& what) {
              std::vector<py::object> items;
              if (h.is_none()) return items;
              for (py::handle c : h) items.push_back(py::reinterpret_borrow<py::object>(c));
              if (py::ssize_t(items.size()) != K)
                throw py::value_error(name + ": " + std::to_string(items.size()) + " lists of " + what + " for " +
                                      std::to_string(K) + " sections");
              return items;
            };
            const std::vector<py::object> lists = per_section(contours, "contours", "contours"),
                                          given = per_section(surface_normals, "surface_normals", "normals");
            PySections<D> s;
            for (py::ssize_t k = 0; k < K; ++k) {
              PySection<D> p;
              p.origin = numbers(O[py::int_(k)], "origins", -D);
              p.normal = numbers(N[py::int_(k)], "normals", -D);
              try {
                if (!lists.empty()) p.set_contours(lists[std::size_t(k)]);
                if (!given.empty()) p.set_normals(given[std::size_t(k)]);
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
          "surface_normals"_a = py::none(),
          ("Sections from arrays: origins and normals of shape (K, " + d + "), contours a list of K lists of " +
           "arrays (" + (D == 3 ? "n, 3" : "2, 2") + "), or None for K hyperplanes that miss the shape; " +
           "surface_normals None, or K lists of arrays shaped as the contours: the shape's outward normals at " +
           "their points (Section.normals).")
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

template void bind_sections<2>(py::module_& m);
template void bind_sections<3>(py::module_& m);

}  // namespace xsr_python
