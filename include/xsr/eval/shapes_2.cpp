#include "xsr/eval/shapes_2.h"

#include <algorithm>
#include <cmath>
#include <map>

#include <boost/polygon/polygon.hpp>

#include "xsr/core/error.h"

namespace xsr {

MultiPolygon2 triangle_shape() {
  Polygon2 p;
  bg::append(p.outer(), Point2(0, 0));
  bg::append(p.outer(), Point2(1, 0));
  bg::append(p.outer(), Point2(0.3, 0.8));
  bg::append(p.outer(), Point2(0, 0));
  return MultiPolygon2{p};
}

MultiPolygon2 flower_shape(int petals, int samples) {
  if (petals < 1) throw InputError("", "flower", "petals must be >= 1");
  if (samples < 3) throw InputError("", "flower", "samples must be >= 3");
  Polygon2 p;
  for (int i = 0; i < samples; ++i) {
    const double th = 2.0 * M_PI * i / samples;
    const double r = 1.0 + 0.35 * std::cos(petals * th);
    bg::append(p.outer(), Point2(r * std::cos(th), r * std::sin(th)));
  }
  bg::append(p.outer(), p.outer().front());
  return MultiPolygon2{p};
}

MultiPolygon2 mesh_silhouette(const TriangleMesh& m, int axis, const WarningCallback& warn) {
  if (axis < 0 || axis > 2) throw InputError("", "silhouette", "axis must be 0, 1 or 2");
  const int ax = (axis + 1) % 3, ay = (axis + 2) % 3;  // a right-handed pair: (y,z), (z,x), (x,y)
  if (m.V.rows() == 0) throw InputError("", "silhouette", "empty mesh");
  const Eigen::Vector2d lo(m.V.col(ax).minCoeff(), m.V.col(ay).minCoeff());
  const Eigen::Vector2d hi(m.V.col(ax).maxCoeff(), m.V.col(ay).maxCoeff());
  const double diag = (hi - lo).norm();
  const double min_area = 1e-14 * diag * diag;

  // On a closed, consistently oriented mesh every ray through the silhouette leaves the solid
  // through a triangle facing the viewer, so those alone cover it. Using only them halves the
  // work and avoids the exactly coincident back-and-front pairs (a torus's top and bottom) on
  // which Boost.Geometry's overlay goes wrong.
  std::map<std::pair<int, int>, int> half;  // directed edge -> count
  for (Eigen::Index f = 0; f < m.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) ++half[{m.F(f, k), m.F(f, (k + 1) % 3)}];
  bool closed = true;
  for (const auto& [e, n] : half)
    if (n != 1 || !half.count({e.second, e.first}) || half.at({e.second, e.first}) != 1) { closed = false; break; }

  // The union runs in Boost.Polygon on integer coordinates (about 2^-25 of the box): its
  // scan-line union is exact on them and takes all triangles at once. Boost.Geometry's
  // floating-point overlay, even pairwise in a tree, breaks on the collinear edges that regular
  // meshes are full of (a torus's vertices lie on rays from its axis).
  namespace gtl = boost::polygon;
  const double scale = double(1 << 25) / std::max((hi - lo).maxCoeff(), 1e-300);
  auto to_int = [&](double x, double o) { return int(std::lround((x - o) * scale)); };
  gtl::polygon_set_data<int> set;
  std::size_t kept = 0;
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector2d q[3];
    for (int k = 0; k < 3; ++k) q[k] = Eigen::Vector2d(m.V(m.F(f, k), ax), m.V(m.F(f, k), ay));
    const double a2 = (q[1] - q[0]).x() * (q[2] - q[0]).y() - (q[1] - q[0]).y() * (q[2] - q[0]).x();
    if (std::abs(a2) <= 2 * min_area) continue;  // edge-on triangles add nothing but trouble
    if (closed && a2 < 0) continue;               // facing away: covered by the front ones
    if (a2 < 0) std::swap(q[1], q[2]);
    std::vector<gtl::point_data<int>> pts;
    for (int k = 0; k < 3; ++k) pts.emplace_back(to_int(q[k].x(), lo.x()), to_int(q[k].y(), lo.y()));
    gtl::polygon_data<int> t;
    t.set(pts.begin(), pts.end());
    set.insert(t);
    ++kept;
  }
  if (kept == 0) throw InputError("", "silhouette", "no non-degenerate projected triangle");
  std::vector<gtl::polygon_with_holes_data<int>> pieces;
  set.get(pieces);

  auto ring_of = [&](auto b, auto e) {
    Polygon2::ring_type r;
    for (auto it = b; it != e; ++it) r.emplace_back(lo.x() + it->x() / scale, lo.y() + it->y() / scale);
    if (!r.empty()) r.push_back(r.front());
    return r;
  };
  MultiPolygon2 u;
  for (const auto& p : pieces) {
    Polygon2 poly;
    poly.outer() = ring_of(p.begin(), p.end());
    for (auto h = p.begin_holes(); h != p.end_holes(); ++h) poly.inners().push_back(ring_of(h->begin(), h->end()));
    u.push_back(std::move(poly));
  }
  bg::correct(u);

  // Drop specks and pinholes left by near-coincident triangle edges.
  const double total = bg::area(u);
  MultiPolygon2 clean;
  for (auto& p : u) {
    if (std::abs(bg::area(p.outer())) < 1e-4 * total) continue;
    auto& in = p.inners();
    in.erase(std::remove_if(in.begin(), in.end(), [&](const Polygon2::ring_type& r) { return std::abs(bg::area(r)) < 1e-4 * total; }),
             in.end());
    clean.push_back(std::move(p));
  }
  bg::correct(clean);
  MultiPolygon2 simple;
  bg::simplify(clean, simple, 1e-4 * diag);
  bg::correct(simple);
  if (bg::is_valid(simple)) return simple;
  if (!bg::is_valid(clean)) warn("silhouette: the union of the projected triangles is not valid");
  return clean;
}

}  // namespace xsr
