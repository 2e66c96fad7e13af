#include "xsr/io/mesh_io.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/IO/polygon_mesh_io.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <iterator>

#include "xsr/core/error.h"
#include "xsr/io/mesh_formats.h"
#include "xsr/io/text_io.h"

namespace xsr {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Mesh = CGAL::Surface_mesh<K::Point_3>;
using VI = Mesh::Vertex_index;

// The extension without its dot, lower case ("off").
std::string extension_of(const std::string& path) {
  const std::string e = detail::extension(path);
  return e.empty() ? e : e.substr(1);
}

bool known_format(const std::string& e) { return e == "off" || e == "obj" || e == "ply" || e == "stl"; }

// Splits one polygon into triangles by ear clipping in the plane that its Newell normal faces (a
// fan would cover area outside a non-convex polygon). CGAL's polygon triangulation was tried
// here and hangs or reports success with a broken mesh on hostile polygons. Empty when the
// polygon has no area seen from its normal (its corners on a line), crosses itself or is too
// far from planar to have an ear, or is non-convex with more corners than ear clipping should
// meet (its cost grows as the cube of that).
std::vector<std::array<int, 3>> triangulate_polygon(const std::vector<std::array<double, 3>>& pts,
                                                    const std::vector<std::size_t>& poly) {
  const std::size_t n = poly.size();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const std::array<double, 3>& a = pts[poly[i]];
    const std::array<double, 3>& b = pts[poly[(i + 1) % n]];
    normal += Eigen::Vector3d((a[1] - b[1]) * (a[2] + b[2]), (a[2] - b[2]) * (a[0] + b[0]), (a[0] - b[0]) * (a[1] + b[1]));
  }
  if (!(normal.norm() > 0.0)) return {};
  // The two axes of the plane seen from the normal, counter-clockwise around it.
  int drop = 0;
  normal.cwiseAbs().maxCoeff(&drop);
  const int u = (drop + 1) % 3, v = (drop + 2) % 3;
  const double sign = normal[drop] > 0.0 ? 1.0 : -1.0;
  std::vector<Eigen::Vector2d> q(n);
  for (std::size_t i = 0; i < n; ++i) q[i] = Eigen::Vector2d(pts[poly[i]][u], sign * pts[poly[i]][v]);
  auto cross = [&](std::size_t a, std::size_t b, std::size_t c) {
    return (q[b] - q[a]).x() * (q[c] - q[a]).y() - (q[b] - q[a]).y() * (q[c] - q[a]).x();
  };
  std::vector<std::array<int, 3>> out;
  // Convex: every turn to the left, and one turn around in all (a star turns left at every
  // corner too, but twice around).
  bool convex = true;
  double turning = 0.0;
  for (std::size_t i = 0; i < n && convex; ++i) {
    const std::size_t a = i, b = (i + 1) % n, c = (i + 2) % n;
    convex = cross(a, b, c) > 0.0;
    turning += std::atan2(cross(a, b, c), (q[b] - q[a]).dot(q[c] - q[b]));
  }
  convex = convex && turning < 3.0 * 3.14159265358979323846;
  if (convex) {   // a fan, for polygons of any size
    for (std::size_t i = 1; i + 1 < n; ++i) out.push_back({int(poly[0]), int(poly[i]), int(poly[i + 1])});
    return out;
  }
  if (n > 1000) return {};
  std::vector<std::size_t> left(n);
  for (std::size_t i = 0; i < n; ++i) left[i] = i;
  while (left.size() > 3) {
    bool clipped = false;
    for (std::size_t k = 0; k < left.size() && !clipped; ++k) {
      const std::size_t a = left[(k + left.size() - 1) % left.size()], b = left[k], c = left[(k + 1) % left.size()];
      if (!(cross(a, b, c) > 0.0)) continue;   // a reflex or flat corner is no ear
      bool empty = true;   // no other corner inside or on the ear
      for (std::size_t r : left)
        if (r != a && r != b && r != c && cross(a, b, r) >= 0.0 && cross(b, c, r) >= 0.0 && cross(c, a, r) >= 0.0)
          empty = false;
      if (!empty) continue;
      out.push_back({int(poly[a]), int(poly[b]), int(poly[c])});
      left.erase(left.begin() + std::ptrdiff_t(k));
      clipped = true;
    }
    if (!clipped) return {};
  }
  if (!(cross(left[0], left[1], left[2]) > 0.0)) return {};
  out.push_back({int(poly[left[0]]), int(poly[left[1]]), int(poly[left[2]])});
  return out;
}

// Before any face is built or split: every point finite and within the supported magnitude (so
// that the products of splitting stay finite), every face's indices in range (CGAL's reader into
// a Surface_mesh indexes the points with them unchecked), and three corners or more.
void check_soup(const std::string& path, const PolygonSoup& s) {
  for (std::size_t i = 0; i < s.points.size(); ++i)
    for (double x : s.points[i])
      if (!std::isfinite(x)) throw InputError(path, "vertex " + std::to_string(i), "non-finite coordinate");
      else if (!(std::abs(x) <= max_coordinate))
        throw InputError(path, "vertex " + std::to_string(i), "a coordinate exceeds the supported magnitude of 1e15");
  for (std::size_t p = 0; p < s.polygons.size(); ++p) {
    const auto& poly = s.polygons[p];
    for (std::size_t i : poly)
      if (i >= s.points.size())
        throw InputError(path, "face " + std::to_string(p), "vertex index " + std::to_string(i) + " out of range");
    if (poly.size() < 3) throw InputError(path, "face " + std::to_string(p), "fewer than three vertices");
    // Two corners at one point: the polygon touches itself, and no split into triangles covers
    // it as it is.
    if (poly.size() > 3) {
      std::vector<std::array<double, 3>> corners;
      for (std::size_t i : poly) corners.push_back(s.points[i]);
      std::sort(corners.begin(), corners.end());
      if (std::adjacent_find(corners.begin(), corners.end()) != corners.end())
        throw InputError(path, "face " + std::to_string(p), "a polygon with two corners at the same point");
    }
  }
}

// The checked soup as a triangle mesh: the file's vertex and face lists as they are, whatever
// the topology, polygons triangulated, with the soup's normals.
TriangleMesh triangulated(const std::string& path, const PolygonSoup& s) {
  TriangleMesh m;
  m.V.resize(Eigen::Index(s.points.size()), 3);
  for (std::size_t i = 0; i < s.points.size(); ++i) m.V.row(Eigen::Index(i)) << s.points[i][0], s.points[i][1], s.points[i][2];
  std::vector<std::array<int, 3>> tris;
  for (std::size_t p = 0; p < s.polygons.size(); ++p) {
    const auto& poly = s.polygons[p];
    if (poly.size() == 3) {
      tris.push_back({int(poly[0]), int(poly[1]), int(poly[2])});
    } else {
      auto t = triangulate_polygon(s.points, poly);
      if (t.empty())
        throw InputError(path, "face " + std::to_string(p),
                         "a polygon that cannot be triangulated (its corners on a line, crossing, far from a plane, "
                         "or over 1000 of them around a non-convex polygon?)");
      tris.insert(tris.end(), t.begin(), t.end());
    }
  }
  m.F.resize(Eigen::Index(tris.size()), 3);
  for (std::size_t i = 0; i < tris.size(); ++i) m.F.row(Eigen::Index(i)) << tris[i][0], tris[i][1], tris[i][2];
  m.N.resize(Eigen::Index(s.normals.size()), 3);
  for (std::size_t i = 0; i < s.normals.size(); ++i) m.N.row(Eigen::Index(i)) << s.normals[i][0], s.normals[i][1], s.normals[i][2];
  return m;
}

}  // namespace

TriangleMesh read_mesh(const std::string& path) {
  const std::string e = extension_of(path);
  if (!known_format(e)) throw InputError(path, "", "unknown mesh format '." + e + "' (expected .off .obj .ply .stl)");
  std::ifstream in(path, std::ios::binary);
  if (!in.good()) throw InputError(path, "", "cannot open the file");

  // OFF and PLY as xsr reads them (mesh_formats.h), OBJ and STL as CGAL's soup reader does.
  PolygonSoup soup;
  if (e == "off" || e == "ply") {
    const std::string text(std::istreambuf_iterator<char>(in), {});
    soup = e == "off" ? read_off(path, text) : read_ply(path, text);
  } else {
    std::vector<K::Point_3> pts;
    if (!CGAL::IO::read_polygon_soup(path, pts, soup.polygons, CGAL::parameters::verbose(false)))
      throw InputError(path, "", "not a readable ." + e + " mesh");
    for (const K::Point_3& p : pts) soup.points.push_back({p.x(), p.y(), p.z()});
  }
  check_soup(path, soup);
  TriangleMesh m = triangulated(path, soup);
  if (e == "obj") {
    // OBJ's vertex normals: CGAL's reader into a Surface_mesh maps them to the vertices (safe
    // now that the soup's faces are checked), in the soup's order of points.
    Mesh sm;
    auto vnm = sm.add_property_map<VI, K::Vector_3>("v:normal", K::Vector_3(0, 0, 0)).first;
    if (CGAL::IO::read_OBJ(path, sm, CGAL::parameters::vertex_normal_map(vnm).verbose(false)) &&
        sm.number_of_vertices() == soup.points.size()) {
      m.N.resize(m.V.rows(), 3);
      bool any_normal = false;
      Eigen::Index i = 0;
      for (VI v : sm.vertices()) {
        const K::Vector_3 n = vnm[v];
        m.N.row(i++) << n.x(), n.y(), n.z();
        any_normal = any_normal || n.squared_length() > 0;
      }
      if (!any_normal) m.N.resize(0, 3);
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
  {  // CGAL's writers only print "Could not create file." when they cannot: say why instead
    std::ofstream probe(path, std::ios::app);
    if (!probe) throw std::runtime_error(path + ": cannot write the mesh (" + std::strerror(errno) + ")");
  }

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
