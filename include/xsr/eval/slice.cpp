#include "xsr/eval/slice.h"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/core/vertex_normals.h"
#include "xsr/eval/surface_mesh.h"

namespace xsr {
namespace {

using K = SurfaceKernel;
using Mesh = SurfaceMesh;

template <int D>
Vec<D> read_vector(const nlohmann::json& j, const char* key, const std::string& path, const std::string& where) {
  if (!j.is_object() || !j.contains(key)) throw InputError(path, where, std::string("missing \"") + key + "\"");
  const auto& a = j.at(key);
  if (!a.is_array() || a.size() != std::size_t(D))
    throw InputError(path, where, std::string("\"") + key + "\" must be an array of " + std::to_string(D) + " numbers");
  Vec<D> v;
  for (int i = 0; i < D; ++i) {
    if (!a[std::size_t(i)].is_number())
      throw InputError(path, where, std::string("\"") + key + "\" must be an array of " + std::to_string(D) + " numbers");
    v[i] = a[std::size_t(i)].get<double>();
  }
  if (!v.allFinite()) throw InputError(path, where, std::string("\"") + key + "\" is not finite");
  return v;
}

// Uniform in (0, 1) and standard normal from raw mt19937 output: the standard distributions are
// implementation-defined, these transforms are not.
double uniform01(std::mt19937& g) { return (double(g()) + 0.5) / 4294967296.0; }
double normal01(std::mt19937& g) {
  const double u1 = uniform01(g), u2 = uniform01(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

// A random direction (not normalised, length >= 1e-9) with standard normal components, the
// component along `flat` (if any) zero.
template <int D>
Vec<D> random_direction(std::mt19937& g, int flat = -1) {
  Vec<D> n;
  do {
    for (int a = 0; a < D; ++a) n[a] = normal01(g);
    if (flat >= 0) n[flat] = 0.0;
  } while (n.norm() < 1e-9);
  return n;
}

}  // namespace

template <int D>
std::vector<Section<D>> read_planes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot open the file");
  nlohmann::json j;
  try {
    in >> j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains("planes") || !j["planes"].is_array())
    throw InputError(path, "", "expected {\"planes\": [{\"origin\": [...], \"normal\": [...]}, ...]}");
  std::vector<Section<D>> out;
  for (std::size_t i = 0; i < j["planes"].size(); ++i) {
    const std::string where = "plane " + std::to_string(i);
    const auto& p = j["planes"][i];
    Section<D> s;
    s.origin = read_vector<D>(p, "origin", path, where);
    const Vec<D> n = read_vector<D>(p, "normal", path, where);
    if (!(s.origin.cwiseAbs().maxCoeff() <= max_coordinate))
      throw InputError(path, where, "the origin exceeds the supported magnitude of 1e15");
    const double len = n.stableNorm();   // no overflow for huge components
    if (!(len > 0)) throw InputError(path, where, "zero normal");
    s.normal = n / len;
    out.push_back(s);
  }
  return out;
}

Sections<3> slice_mesh(const TriangleMesh& closed_mesh, const std::vector<Section<3>>& planes, bool with_normals) {
  Sections<3> out;
  if (closed_mesh.F.rows() == 0) throw InputError("", "mesh", "no triangle to slice");
  const Mesh sm = to_surface_mesh(closed_mesh);
  // The normal at a contour point: the mesh's area-weighted vertex normals, interpolated over
  // the triangle nearest the point (it lies on an edge, where both triangles agree).
  TriangleMesh normals;
  using FaceTree = CGAL::AABB_tree<CGAL::AABB_traits<K, CGAL::AABB_face_graph_triangle_primitive<Mesh>>>;
  FaceTree faces;
  double outward = 1.0;   // -1 for a mesh whose triangles face inwards (negative volume)
  if (with_normals) {
    normals.V = closed_mesh.V;
    normals.F = closed_mesh.F;
    area_weighted_normals(normals);
    double volume = 0.0;
    for (Eigen::Index f = 0; f < closed_mesh.F.rows(); ++f)
      volume += closed_mesh.V.row(closed_mesh.F(f, 0)).dot(
          closed_mesh.V.row(closed_mesh.F(f, 1)).cross(closed_mesh.V.row(closed_mesh.F(f, 2))));
    if (volume < 0) outward = -1.0;
    faces.insert(CGAL::faces(sm).first, CGAL::faces(sm).second, sm);
    faces.accelerate_distance_queries();
  }
  const auto normal_at = [&](const Vec<3>& p) {
    const auto hit = faces.closest_point_and_primitive(K::Point_3(p.x(), p.y(), p.z()));
    const Vec<3> q(hit.first.x(), hit.first.y(), hit.first.z());
    std::array<int, 3> v{};
    int i = 0;
    for (const auto w : CGAL::vertices_around_face(sm.halfedge(hit.second), sm)) v[std::size_t(i++)] = int(w);
    const Vec<3> a = closed_mesh.V.row(v[0]).transpose(), b = closed_mesh.V.row(v[1]).transpose(),
                 c = closed_mesh.V.row(v[2]).transpose();
    // Barycentric coordinates of q from the areas of the sub-triangles.
    const Vec<3> n = (b - a).cross(c - a);
    const double area = n.squaredNorm();
    Vec<3> m = normals.N.row(v[0]).transpose();
    if (area > 0) {
      const double wa = (c - b).cross(q - b).dot(n) / area, wb = (a - c).cross(q - c).dot(n) / area;
      m = wa * normals.N.row(v[0]).transpose() + wb * normals.N.row(v[1]).transpose() +
          (1 - wa - wb) * normals.N.row(v[2]).transpose();
      if (!(m.norm() > 1e-12)) m = n;
    }
    return Vec<3>(outward * m.normalized());
  };
  const double diag = (closed_mesh.V.colwise().maxCoeff() - closed_mesh.V.colwise().minCoeff()).norm();
  // Points closer than this count once: a plane passing within rounding of a mesh vertex crosses
  // its edges at nearly one point. Above the tolerance that reconstruct reads repeats with (1e-6
  // of its domain's diagonal; the default domain's is at most 1.1 times the mesh's), so that the
  // sections it is given repeat no point.
  const double dup = 2e-6 * diag;
  CGAL::Polygon_mesh_slicer<Mesh, K> slicer(sm);  // builds the AABB tree once for all planes
  for (std::size_t pi = 0; pi < planes.size(); ++pi) {
    Section<3> s;
    s.normal = planes[pi].normal.normalized();
    s.origin = planes[pi].origin;
    const Eigen::Vector3d& n = s.normal;
    std::vector<std::vector<K::Point_3>> polylines;
    slicer(K::Plane_3(n.x(), n.y(), n.z(), -n.dot(s.origin)), std::back_inserter(polylines));

    for (const auto& pl : polylines) {
      if (pl.size() <= 1) continue;   // a plane touching the mesh at one vertex: no contour
      if (pl.front() != pl.back())
        throw InputError("", "section " + std::to_string(pi), "the cut gives an open polyline: the mesh is not closed");
      Points<3> P(Eigen::Index(pl.size() - 1), 3);
      for (std::size_t i = 0; i + 1 < pl.size(); ++i) P.row(Eigen::Index(i)) << pl[i].x(), pl[i].y(), pl[i].z();
      P = without_repeated_points(P, dup);
      if (P.rows() >= 3) s.contours.push_back(std::move(P));  // a touching point is no contour
    }
    // Orient by even-odd nesting depth: outer rings counter-clockwise seen from the normal.
    Vec<3> u, v;
    plane_frame(n, u, v);
    const std::vector<Points<2>> flat = to_frame(s.contours, u, v);
    const std::vector<int> depth = nesting_depths(flat);
    for (std::size_t c = 0; c < flat.size(); ++c)
      if ((signed_area(flat[c]) > 0) != (depth[c] % 2 == 0)) s.contours[c] = s.contours[c].colwise().reverse().eval();
    if (with_normals)
      for (const Points<3>& P : s.contours) {
        Points<3> G(P.rows(), 3);
        for (Eigen::Index i = 0; i < P.rows(); ++i) G.row(i) = normal_at(P.row(i).transpose()).transpose();
        s.surface_normals.push_back(std::move(G));
      }
    out.sections.push_back(std::move(s));
  }
  return out;
}

Sections<2> slice_polygon(const MultiPolygon2& shape, const std::vector<Section<2>>& lines, bool with_normals) {
  Sections<2> out;
  bg::model::box<Point2> bb;
  bg::envelope(shape, bb);
  const double diag = shape.empty() ? 1.0 : bg::distance(bb.min_corner(), bb.max_corner());
  const double eps = 1e-12 * std::max(diag, 1e-300);
  for (std::size_t li = 0; li < lines.size(); ++li) {
    Section<2> s;
    s.origin = lines[li].origin;
    s.normal = lines[li].normal.normalized();
    const Eigen::Vector2d t(-s.normal.y(), s.normal.x());
    // Where the line crosses the boundary (t along it), and the crossed edge's unit normal
    // (either way round: the interval's side orients it).
    std::vector<std::pair<double, Eigen::Vector2d>> ts;
    auto add_ring = [&](const Polygon2::ring_type& ring) {
      const std::size_t m = ring.size();
      for (std::size_t i = 0; i < m; ++i) {
        const Eigen::Vector2d a(ring[i].x(), ring[i].y()), b(ring[(i + 1) % m].x(), ring[(i + 1) % m].y());
        const double sa = s.normal.dot(a - s.origin), sb = s.normal.dot(b - s.origin);
        // sign >= 0 counts as positive: a vertex on the line is nudged to one side, which keeps
        // the number of crossings of every ring even.
        if ((sa >= 0) == (sb >= 0)) continue;
        const Eigen::Vector2d x = a + (b - a) * (sa / (sa - sb));
        ts.emplace_back(t.dot(x - s.origin), Eigen::Vector2d(b.y() - a.y(), a.x() - b.x()).normalized());
      }
    };
    for (const auto& poly : shape) {
      add_ring(poly.outer());
      for (const auto& h : poly.inners()) add_ring(h);
    }
    std::sort(ts.begin(), ts.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
    // Even-odd over all rings of a valid multipolygon is the union of its polygons.
    struct Interval { double a, b; Eigen::Vector2d na, nb; };
    std::vector<Interval> iv;
    for (std::size_t i = 0; i + 1 < ts.size(); i += 2) {
      if (ts[i + 1].first - ts[i].first <= eps) continue;
      if (!iv.empty() && ts[i].first - iv.back().b <= eps) {
        iv.back().b = ts[i + 1].first;
        iv.back().nb = ts[i + 1].second;
      } else {
        iv.push_back({ts[i].first, ts[i + 1].first, ts[i].second, ts[i + 1].second});
      }
    }
    for (const Interval& v : iv) {
      Points<2> P(2, 2);
      P.row(0) = (s.origin + v.a * t).transpose();
      P.row(1) = (s.origin + v.b * t).transpose();
      s.contours.push_back(P);
      if (!with_normals) continue;
      // Outward: away from the interval along the line, at the lower end against t.
      Points<2> G(2, 2);
      G.row(0) = (v.na.dot(t) < 0 ? v.na : Eigen::Vector2d(-v.na)).transpose();
      G.row(1) = (v.nb.dot(t) > 0 ? v.nb : Eigen::Vector2d(-v.nb)).transpose();
      s.surface_normals.push_back(G);
    }
    out.sections.push_back(std::move(s));
  }
  return out;
}

template <int D>
std::vector<Section<D>> random_planes(const Box<D>& box, int k, unsigned seed) {
  if (k < 0) throw InputError("", "", "the number of random planes must be >= 0");
  if (box.isEmpty()) throw InputError("", "", "random planes need a non-empty box");
  std::mt19937 g(seed);
  std::vector<Section<D>> out;
  for (int i = 0; i < k; ++i) {
    Section<D> s;
    for (int a = 0; a < D; ++a) s.origin[a] = box.min()[a] + box.sizes()[a] * (0.2 + 0.6 * uniform01(g));
    s.normal = random_direction<D>(g).normalized();
    out.push_back(s);
  }
  return out;
}

template <int D>
std::vector<Section<D>> parallel_planes(const Box<D>& box, int k) {
  if (k < 1) throw InputError("", "", "the number of parallel planes must be >= 1");
  if (box.isEmpty()) throw InputError("", "", "parallel planes need a non-empty box");
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  std::vector<Section<D>> out(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    Section<D>& s = out[std::size_t(i)];
    s.normal = Vec<D>::Unit(axis);
    s.origin = box.center();
    s.origin[axis] = box.min()[axis] + (i + 0.5) * box.sizes()[axis] / k;
  }
  return out;
}

template <int D>
std::vector<Section<D>> spread_planes(const Box<D>& box, int k, unsigned seed) {
  if (k < 1) throw InputError("", "", "the number of spread planes must be >= 1");
  if (box.isEmpty()) throw InputError("", "", "spread planes need a non-empty box");
  std::mt19937 g(seed);
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  const int along = D == 2 ? (k >= 3 ? 1 : 0) : (k >= 4 ? 2 : (k >= 2 ? 1 : 0)), across = k - along;
  std::vector<Section<D>> out;
  const double max_tilt = 25.0 * M_PI / 180.0;
  for (int i = 0; i < across; ++i) {   // across the longest axis, evenly spaced, tilted
    Section<D> s;
    s.origin = box.center();
    s.origin[axis] = box.min()[axis] + box.sizes()[axis] * (0.05 + 0.9 * (i + 0.5) / across);
    const Vec<D> t = random_direction<D>(g, axis);
    const double tilt = max_tilt * uniform01(g);
    s.normal = (std::cos(tilt) * Vec<D>::Unit(axis) + std::sin(tilt) * t.normalized()).normalized();
    out.push_back(s);
  }
  for (int i = 0; i < along; ++i) {    // containing the longest axis, through the centre
    Section<D> s;
    s.origin = box.center();
    Vec<D> n = random_direction<D>(g, axis);
    if constexpr (D == 3) {   // two lengthwise planes about 90 degrees apart
      if (i == 1) n = Vec<3>::Unit(axis).cross(out.back().normal).normalized();
    }
    s.normal = n.normalized();
    s.origin += 0.05 * (uniform01(g) - 0.5) * box.sizes().minCoeff() * s.normal;
    out.push_back(s);
  }
  return out;
}

template std::vector<Section<2>> read_planes<2>(const std::string&);
template std::vector<Section<3>> read_planes<3>(const std::string&);
template std::vector<Section<2>> random_planes<2>(const Box<2>&, int, unsigned);
template std::vector<Section<3>> random_planes<3>(const Box<3>&, int, unsigned);
template std::vector<Section<2>> parallel_planes<2>(const Box<2>&, int);
template std::vector<Section<3>> parallel_planes<3>(const Box<3>&, int);
template std::vector<Section<2>> spread_planes<2>(const Box<2>&, int, unsigned);
template std::vector<Section<3>> spread_planes<3>(const Box<3>&, int, unsigned);

}  // namespace xsr
