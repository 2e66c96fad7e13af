#include "xsr/extract/marching_squares.h"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {

int square_segments(const bool inside[4], bool join_inside, int segments[2][2]) {
  // Walking the square counter-clockwise, a "leaving" side goes inside -> outside and an
  // "entering" side outside -> inside; a segment with the inside on its left runs from a
  // leaving side to an entering one.
  int leaving[2], n = 0;
  for (int k = 0; k < 4; ++k)
    if (inside[k] && !inside[(k + 1) & 3]) leaving[n++] = k;  // leaving and entering alternate: n <= 2
  if (n == 1) {
    const int k = leaving[0];
    // The inside run starts after the entering side: the first side, going backwards from
    // k, whose start corner is outside.
    int e = (k + 3) & 3;
    while (inside[e]) e = (e + 3) & 3;
    segments[0][0] = k;
    segments[0][1] = e;
    return 1;
  }
  if (n == 2) {
    // Ambiguous: joined inside corners cut off the outside corner after each leaving side
    // (next side), separated ones cut off the inside corner before it (previous side).
    for (int s = 0; s < 2; ++s) {
      segments[s][0] = leaving[s];
      segments[s][1] = join_inside ? (leaving[s] + 1) & 3 : (leaving[s] + 3) & 3;
    }
    return 2;
  }
  return 0;
}

namespace {

struct Ring {
  Points<2> points;   // #P by 2, open: the first point is not repeated
  double area = 0;    // signed: > 0 counter-clockwise
  Box<2> box;
};

// The ring closed (the first point repeated), as Boost.Geometry holds it.
Polygon2::ring_type closed(const Ring& r) {
  Polygon2::ring_type out;
  for (Eigen::Index i = 0; i <= r.points.rows(); ++i)
    out.emplace_back(r.points(i % r.points.rows(), 0), r.points(i % r.points.rows(), 1));
  return out;
}

}  // namespace

MultiPolygon2 marching_squares(const Grid<2>& g, double iso, const WarningCallback& warn) {
  const int nx = g.size[0], ny = g.size[1];
  if (nx < 1 || ny < 1)
    throw InputError("", "grid", "size " + std::to_string(nx) + " x " + std::to_string(ny) + " is empty");
  if (!g.valid()) throw InputError("", "grid", "its block tables do not match its size (call clear or store_all)");
  const double outside = -std::numeric_limits<double>::infinity();  // the padding layer
  auto value = [&](int i, int j) {
    return (i < 0 || j < 0 || i >= nx || j >= ny) ? outside : g.value(Eigen::Vector2i(i, j));
  };
  // Grid edges of the padded grid (one layer of padding each side), named by their lower
  // sample and axis: the vertex identity, independent of coordinates.
  const std::int64_t px = nx + 2, py = ny + 2;
  auto key = [&](int i, int j, int axis) { return ((std::int64_t(j) + 1) * px + (i + 1)) * 2 + axis; };
  std::vector<std::int64_t> next(std::size_t(px * py * 2), -1);

  for (int j = -1; j < ny; ++j)
    for (int i = -1; i < nx; ++i) {
      const double v[4] = {value(i, j), value(i + 1, j), value(i + 1, j + 1), value(i, j + 1)};
      bool in[4];
      for (int k = 0; k < 4; ++k) in[k] = v[k] >= iso;
      if (in[0] == in[1] && in[1] == in[2] && in[2] == in[3]) continue;
      const std::int64_t side[4] = {key(i, j, 0), key(i + 1, j, 1), key(i, j + 1, 0), key(i, j, 1)};
      // Fixed summation order: marching_cubes decides shared faces the same way.
      const bool join = ((v[0] + v[1]) + (v[2] + v[3])) * 0.25 >= iso;
      int seg[2][2];
      const int n = square_segments(in, join, seg);
      for (int s = 0; s < n; ++s) next[side[seg[s][0]]] = side[seg[s][1]];
    }

  auto position = [&](std::int64_t k) {
    const int axis = int(k % 2);
    const std::int64_t p = k / 2;
    const int i = int(p % px) - 1, j = int(p / px) - 1;
    const double t = axis == 0 ? crossing_parameter(value(i, j), value(i + 1, j), iso)
                               : crossing_parameter(value(i, j), value(i, j + 1), iso);
    // The fixed coordinate is computed the same way for every point on a grid line.
    const double x = g.origin[0] + g.spacing * (double(i) + (axis == 0 ? t : 0.0));
    const double y = g.origin[1] + g.spacing * (double(j) + (axis == 1 ? t : 0.0));
    return Point2(x, y);
  };

  // Every crossing has one segment in and one out (the two cells beside its edge traverse
  // it in opposite senses), so following `next` closes rings.
  std::vector<Points<2>> rings;
  for (std::int64_t start = 0; start < std::int64_t(next.size()); ++start) {
    if (next[start] < 0) continue;
    std::vector<Point2> points;
    std::int64_t k = start;
    do {
      const std::int64_t n = next[k];
      if (n < 0) throw std::logic_error("marching_squares: open ring");
      points.push_back(position(k));
      next[k] = -1;
      k = n;
    } while (k != start);
    Points<2> r(Eigen::Index(points.size()), 2);
    for (std::size_t a = 0; a < points.size(); ++a) r.row(Eigen::Index(a)) << points[a].x(), points[a].y();
    rings.push_back(std::move(r));
  }
  return polygons_from_rings(rings, warn);
}

MultiPolygon2 polygons_from_rings(const std::vector<Points<2>>& input, const WarningCallback& warn) {
  std::vector<Ring> rings;
  for (const Points<2>& p : input) {
    Ring r;
    r.points = p;
    for (Eigen::Index a = 0; a < p.rows(); ++a) r.box.extend(p.row(a).transpose());
    r.area = signed_area(r.points);   // relative to the first point: tiny rings keep their sign
    rings.push_back(std::move(r));
  }

  // Outer rings (inside on the left, so counter-clockwise) become polygons; each hole goes to
  // the smallest outer ring around it, which is the innermost since rings never cross.
  MultiPolygon2 out;
  std::vector<std::size_t> outer_of_polygon;
  for (std::size_t a = 0; a < rings.size(); ++a)
    if (rings[a].area > 0) {
      Polygon2 poly;
      poly.outer() = closed(rings[a]);
      out.push_back(std::move(poly));
      outer_of_polygon.push_back(a);
    }
  std::size_t orphans = 0;
  for (const Ring& h : rings) {
    if (h.area > 0) continue;
    std::ptrdiff_t best = -1;   // the rings never touch, so h's first point is never on o
    for (std::size_t p = 0; p < out.size(); ++p) {
      const Ring& o = rings[outer_of_polygon[p]];
      if (!o.box.contains(h.box) || !contains_point(o.points, h.points.row(0).transpose())) continue;
      if (best < 0 || o.area < rings[outer_of_polygon[best]].area) best = std::ptrdiff_t(p);
    }
    if (best < 0) {  // impossible with exact arithmetic: the padding is outside
      ++orphans;
      continue;
    }
    out[best].inners().push_back(closed(h));
  }
  if (orphans) warn("dropped " + std::to_string(orphans) + " hole(s) outside every outer ring");
  return out;
}

}  // namespace xsr
