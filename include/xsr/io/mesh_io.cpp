#include "xsr/io/mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <fstream>
#include <iterator>
#include <map>

#include "xsr/core/error.h"
#include "xsr/io/mesh_formats.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VI = Mesh::Vertex_index;
namespace PMP = CGAL::Polygon_mesh_processing;

// The extension without its dot, lower case ("off").
std::string extension_of(const std::string& path) {
  const std::string e = detail::extension(path);
  return e.empty() ? e : e.substr(1);
}

bool known_format(const std::string& e) { return e == "off" || e == "obj" || e == "ply" || e == "stl"; }

// Triangulates one planar-ish polygon through CGAL (handles non-convex polygons, unlike a fan).
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<K::Point_3>& pts,
                                                    const std::vector<std::size_t>& poly) {
  Mesh one;
  std::vector<VI> vs;
  for (std::size_t i : poly) vs.push_back(one.add_vertex(pts[i]));
  std::vector<std::array<int, 3>> out;
  // A polygon folded onto a line (or crossing itself, seen from its normal) CGAL cannot split.
  if (one.add_face(vs) == Mesh::null_face()) return out;
  // It can also report success for a polygon far from planar and leave a broken mesh (two
  // triangles for a pentagon), so the result is checked before it is walked.
  try {
    if (!PMP::triangulate_faces(one) || !one.is_valid(false) || one.number_of_faces() != poly.size() - 2) return out;
  } catch (const std::exception&) {
    return out;
  }
  for (auto f : one.faces()) {
    if (CGAL::degree(f, one) != 3) return {};
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : CGAL::vertices_around_face(one.halfedge(f), one)) t[k++] = int(poly[std::size_t(v)]);
    out.push_back(t);
  }
  return out;
}

struct Soup {
  std::vector<K::Point_3> pts;
  std::vector<std::vector<std::size_t>> polys;
};

// Before any of CGAL's code builds or splits faces: every point finite and within the supported
// magnitude (the exact predicates of the triangulation that splits polygons trap on an infinite
// one), every face's indices in range (CGAL's readers into a Surface_mesh index the points with
// them unchecked), and three corners or more.
void check_soup(const std::string& path, const Soup& s) {
  for (std::size_t i = 0; i < s.pts.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (!std::isfinite(s.pts[i][k])) throw InputError(path, "vertex " + std::to_string(i), "non-finite coordinate");
      else if (!(std::abs(s.pts[i][k]) <= max_coordinate))
        throw InputError(path, "vertex " + std::to_string(i), "a coordinate exceeds the supported magnitude of 1e15");
  for (std::size_t p = 0; p < s.polys.size(); ++p) {
    for (std::size_t i : s.polys[p])
      if (i >= s.pts.size())
        throw InputError(path, "face " + std::to_string(p), "vertex index " + std::to_string(i) + " out of range");
    if (s.polys[p].size() < 3) throw InputError(path, "face " + std::to_string(p), "fewer than three vertices");
    // A polygon is triangulated with a constrained triangulation, whose constraints need distinct
    // ends (a precondition, so without this check undefined in a release build).
    if (s.polys[p].size() > 3) {
      std::vector<K::Point_3> corners;
      for (std::size_t i : s.polys[p]) corners.push_back(s.pts[i]);
      std::sort(corners.begin(), corners.end());
      if (std::adjacent_find(corners.begin(), corners.end()) != corners.end())
        throw InputError(path, "face " + std::to_string(p), "a polygon with two corners at the same point");
    }
  }
}

// The soup as a triangle mesh: the file's vertex and face lists as they are, whatever the
// topology, polygons triangulated.
TriangleMesh triangulated(const std::string& path, const Soup& s) {
  TriangleMesh m;
  m.V.resize(Eigen::Index(s.pts.size()), 3);
  for (std::size_t i = 0; i < s.pts.size(); ++i)
    m.V.row(Eigen::Index(i)) << s.pts[i].x(), s.pts[i].y(), s.pts[i].z();
  std::vector<std::array<int, 3>> tris;
  for (std::size_t p = 0; p < s.polys.size(); ++p) {
    const auto& poly = s.polys[p];
    if (poly.size() == 3) {
      tris.push_back({int(poly[0]), int(poly[1]), int(poly[2])});
    } else {
      auto t = triangulate_polygon(s.pts, poly);
      if (t.empty())
        throw InputError(path, "face " + std::to_string(p),
                         "a polygon that cannot be triangulated (its corners on a line, far from a plane or crossing?)");
      tris.insert(tris.end(), t.begin(), t.end());
    }
  }
  m.F.resize(Eigen::Index(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) m.F.row(Eigen::Index(i)) << tris[i][0], tris[i][1], tris[i][2];
  m.N.resize(0, 3);
  return m;
}

template <class NP>
bool read_format(const std::string& e, const std::string& path, Mesh& sm, const NP& np) {
  if (e == "obj") return CGAL::IO::read_OBJ(path, sm, np);
  return CGAL::IO::read_STL(path, sm, np);
}

// OFF or PLY as xsr reads it (mesh_formats.h): triangulated, with its vertex normals.
TriangleMesh soup_mesh(const std::string& path, const PolygonSoup& ply) {
  Soup soup;
  for (const auto& p : ply.points) soup.pts.emplace_back(p[0], p[1], p[2]);
  soup.polys = ply.polygons;
  check_soup(path, soup);
  TriangleMesh m = triangulated(path, soup);
  if (!ply.normals.empty()) {
    m.N.resize(Eigen::Index(ply.normals.size()), 3);
    for (std::size_t i = 0; i < ply.normals.size(); ++i)
      m.N.row(Eigen::Index(i)) << ply.normals[i][0], ply.normals[i][1], ply.normals[i][2];
  }
  return m;
}

}  // namespace

TriangleMesh read_mesh(const std::string& path) {
  const std::string e = extension_of(path);
  if (!known_format(e)) throw InputError(path, "", "unknown mesh format '." + e + "' (expected .off .obj .ply .stl)");
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw InputError(path, "", "cannot open the file");

  TriangleMesh m;
  if (e == "off" || e == "ply") {
    const std::string text(std::istreambuf_iterator<char>(in), {});
    m = soup_mesh(path, e == "off" ? read_off(path, text) : read_ply(path, text));
  } else {
    // The soup first, to check its faces before CGAL's readers into a Surface_mesh use them.
    Soup soup;
    if (!CGAL::IO::read_polygon_soup(path, soup.pts, soup.polys, CGAL::parameters::verbose(false)))
      throw InputError(path, "", "not a readable ." + e + " mesh");
    check_soup(path, soup);
    Mesh sm;
    auto vnm = sm.add_property_map<VI, K::Vector_3>("v:normal", K::Vector_3(0, 0, 0)).first;
    bool ok = read_format(e, path, sm, CGAL::parameters::vertex_normal_map(vnm).verbose(false));
    // A polygon that CGAL cannot split sends the file down the soup's path, which names it.
    if (ok && !sm.is_empty() && !CGAL::is_triangle_mesh(sm)) {
      try {
        std::size_t triangles = 0;   // a polygon of k corners becomes k - 2 triangles
        for (auto f : sm.faces()) triangles += CGAL::degree(f, sm) - 2;
        ok = PMP::triangulate_faces(sm) && sm.is_valid(false) && sm.number_of_faces() == triangles &&
             CGAL::is_triangle_mesh(sm);
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (ok && !sm.is_empty()) {
      // A freshly read mesh has no removed elements, but index through a map all the same.
      std::map<VI, int> id;
      m.V.resize(Eigen::Index(sm.number_of_vertices()), 3);
      m.N.resize(Eigen::Index(sm.number_of_vertices()), 3);
      bool any_normal = false;
      for (VI v : sm.vertices()) {
        const int i = int(id.size());
        id[v] = i;
        const auto& p = sm.point(v);
        m.V.row(i) << p.x(), p.y(), p.z();
        const K::Vector_3 n = vnm[v];
        m.N.row(i) << n.x(), n.y(), n.z();
        any_normal = any_normal || n.squared_length() > 0;
      }
      if (!any_normal) m.N.resize(0, 3);
      m.F.resize(Eigen::Index(sm.number_of_faces()), 3);
      int r = 0;
      for (auto f : sm.faces()) {
        int k = 0;
        for (VI v : CGAL::vertices_around_face(sm.halfedge(f), sm)) m.F(r, k++) = id[v];
        ++r;
      }
    } else {
      m = triangulated(path, soup);
    }
  }

  if (m.V.rows() == 0 || m.F.rows() == 0) throw InputError(path, "", "the mesh has no triangle");
  if (m.N.rows() && !m.N.allFinite()) m.N.resize(0, 3);
  return m;
}

void write_mesh(const std::string& path, const TriangleMesh& m, const WarningCallback& warn) {
  const std::string e = extension_of(path);
  if (!known_format(e)) throw InputError(path, "", "unknown mesh format '." + e + "' (expected .off .obj .ply .stl)");
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k)
      if (m.F(f, k) < 0 || m.F(f, k) >= m.V.rows())
        throw InputError(path, "face " + std::to_string(f), "vertex index out of range");
  const bool with_normals = m.N.rows() == m.V.rows() && m.V.rows() > 0;

  Mesh sm;
  std::vector<VI> vs;
  vs.reserve(std::size_t(m.V.rows()));
  for (Eigen::Index i = 0; i < m.V.rows(); ++i) vs.push_back(sm.add_vertex(K::Point_3(m.V(i, 0), m.V(i, 1), m.V(i, 2))));
  bool manifold = true;
  for (Eigen::Index f = 0; f < m.F.rows() && manifold; ++f)
    manifold = sm.add_face(vs[std::size_t(m.F(f, 0))], vs[std::size_t(m.F(f, 1))], vs[std::size_t(m.F(f, 2))]) != Mesh::null_face();

  const auto np = CGAL::parameters::stream_precision(17).use_binary_mode(false);
  bool ok = false;
  if (manifold) {
    if (with_normals) {
      // "v:normal" is the name the Surface_mesh PLY writer picks up by itself; OFF and OBJ take
      // it as vertex_normal_map.
      auto vnm = sm.add_property_map<VI, K::Vector_3>("v:normal", K::Vector_3(0, 0, 0)).first;
      for (Eigen::Index i = 0; i < m.V.rows(); ++i) vnm[vs[std::size_t(i)]] = K::Vector_3(m.N(i, 0), m.N(i, 1), m.N(i, 2));
      if (e == "ply" || e == "stl")
        ok = CGAL::IO::write_polygon_mesh(path, sm, np);
      else
        ok = CGAL::IO::write_polygon_mesh(path, sm, np.vertex_normal_map(vnm));
    } else {
      ok = CGAL::IO::write_polygon_mesh(path, sm, np);
    }
  } else {
    // Surface_mesh refuses non-manifold faces: write the lists as a soup (no normals).
    if (with_normals) warn(path + ": non-manifold mesh written without its vertex normals");
    std::vector<K::Point_3> pts;
    for (Eigen::Index i = 0; i < m.V.rows(); ++i) pts.emplace_back(m.V(i, 0), m.V(i, 1), m.V(i, 2));
    std::vector<std::vector<std::size_t>> polys;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      polys.push_back({std::size_t(m.F(f, 0)), std::size_t(m.F(f, 1)), std::size_t(m.F(f, 2))});
    ok = CGAL::IO::write_polygon_soup(path, pts, polys, np);
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the mesh");
}

void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F, const Eigen::MatrixXd& N,
                const WarningCallback& warn) {
  if ((V.rows() && V.cols() != 3) || (F.rows() && F.cols() != 3) || (N.rows() && (N.cols() != 3 || N.rows() != V.rows())))
    throw InputError(path, "", "V and N must be #V by 3 and F #F by 3");
  // TriangleMesh has 3 columns at compile time: an empty (0 by 0) matrix becomes 0 by 3.
  TriangleMesh m;
  if (V.rows()) m.V = V; else m.V.resize(0, 3);
  if (F.rows()) m.F = F; else m.F.resize(0, 3);
  if (N.rows()) m.N = N; else m.N.resize(0, 3);
  write_mesh(path, m, warn);
}

}  // namespace xsr
