#include "xsr/sections/label_regions.h"

#include <algorithm>
#include <map>
#include <numeric>
#include <sstream>

#include "xsr/core/geometry_2.h"
#include "xsr/core/planar.h"

#include <boost/geometry/index/rtree.hpp>

namespace xsr {
namespace {

template <int D>
std::vector<int> used_labels(const Sections<D>& s) {
  std::vector<int> out;
  for (const auto& sec : s.sections)
    for (std::size_t c = 0; c < sec.contours.size(); ++c)
      if (sec.label(c) != 0) out.push_back(sec.label(c));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// The same hyperplanes without contours.
template <int D>
Sections<D> without_contours(const Sections<D>& s) {
  Sections<D> t;
  t.domain = s.domain;
  t.source = s.source;
  for (const auto& sec : s.sections) {
    Section<D> e = sec;
    e.contours.clear();
    e.labels.clear();
    t.sections.push_back(std::move(e));
  }
  return t;
}

Polygon2 polygon_of(const Points<2>& ring) {
  Polygon2 p;
  for (Eigen::Index i = 0; i <= ring.rows(); ++i)
    p.outer().emplace_back(ring(i % ring.rows(), 0), ring(i % ring.rows(), 1));
  bg::correct(p);
  return p;
}

// The rings of a region as contours on the plane (first point not repeated).
std::vector<Points<3>> contours_of(const MultiPolygon2& region, const Vec<3>& n, double offset, const Vec<3>& u,
                                   const Vec<3>& v) {
  std::vector<Points<3>> out;
  auto add = [&](const Polygon2::ring_type& r) {
    if (r.size() < 4) return;
    Points<3> P(Eigen::Index(r.size() - 1), 3);
    for (std::size_t i = 0; i + 1 < r.size(); ++i)
      P.row(Eigen::Index(i)) = (offset * n + r[i].x() * u + r[i].y() * v).transpose();
    out.push_back(std::move(P));
  };
  for (const Polygon2& p : region) {
    add(p.outer());
    for (const auto& h : p.inners()) add(h);
  }
  return out;
}

// The rings of every region of one plane, each with the other rings' vertices that lie on its
// edges (within tol) inserted there, as contours on the plane: rings that share a stretch of
// boundary then share its vertices, and no two cross.
std::vector<Points<3>> shared_boundaries(const std::vector<MultiPolygon2>& regions, const Vec<3>& n, double offset,
                                         const Vec<3>& u, const Vec<3>& v, double tol) {
  namespace bgi = bg::index;
  std::vector<std::vector<Vec<2>>> rings;
  auto add = [&](const Polygon2::ring_type& r) {
    std::vector<Vec<2>> ring;
    for (std::size_t i = 0; i + 1 < r.size(); ++i) ring.emplace_back(r[i].x(), r[i].y());
    if (ring.size() >= 3) rings.push_back(std::move(ring));
  };
  for (const MultiPolygon2& region : regions)
    for (const Polygon2& p : region) {
      add(p.outer());
      for (const auto& h : p.inners()) add(h);
    }
  // Vertices of different rings within tol are one point: the region operations can leave the
  // two sides of a shared stretch a rounding apart, and a vertex within tol of another ring's
  // vertex is not inserted into that ring's edges below, so it would be left lying on one (a
  // "crossing" no face mesh holds). Each takes the first point of its cluster.
  {
    std::vector<std::pair<Point2, std::size_t>> flat;
    std::vector<std::size_t> ring_of;
    for (std::size_t r = 0; r < rings.size(); ++r)
      for (const Vec<2>& q : rings[r]) {
        flat.emplace_back(Point2(q.x(), q.y()), flat.size());
        ring_of.push_back(r);
      }
    const bgi::rtree<std::pair<Point2, std::size_t>, bgi::quadratic<16>> near_tree(flat.begin(), flat.end());
    std::vector<std::size_t> parent(flat.size());
    std::iota(parent.begin(), parent.end(), std::size_t(0));
    const auto root = [&](std::size_t i) {
      while (parent[i] != i) i = parent[i] = parent[parent[i]];
      return i;
    };
    for (const auto& [pt, i] : flat) {
      const bg::model::box<Point2> box(Point2(pt.x() - tol, pt.y() - tol), Point2(pt.x() + tol, pt.y() + tol));
      std::vector<std::pair<Point2, std::size_t>> close;
      near_tree.query(bgi::intersects(box), std::back_inserter(close));
      for (const auto& [qt, j] : close)
        if (ring_of[j] != ring_of[i] && bg::distance(pt, qt) <= tol) {
          const std::size_t a = root(i), b = root(j);
          parent[std::max(a, b)] = std::min(a, b);
        }
    }
    std::size_t i = 0;
    for (auto& r : rings) {
      std::vector<Vec<2>> snapped;
      for (std::size_t k = 0; k < r.size(); ++k, ++i) {
        const Point2& p = flat[root(i)].first;
        const Vec<2> q(p.x(), p.y());
        if (snapped.empty() || q != snapped.back()) snapped.push_back(q);
      }
      while (snapped.size() > 1 && snapped.back() == snapped.front()) snapped.pop_back();
      r = std::move(snapped);
    }
    rings.erase(std::remove_if(rings.begin(), rings.end(), [](const auto& r) { return r.size() < 3; }), rings.end());
  }
  std::vector<std::pair<Point2, Vec<2>>> points;
  for (const auto& r : rings)
    for (const Vec<2>& q : r) points.emplace_back(Point2(q.x(), q.y()), q);
  const bgi::rtree<std::pair<Point2, Vec<2>>, bgi::quadratic<16>> tree(points.begin(), points.end());
  std::vector<Points<3>> out;
  for (const auto& r : rings) {
    std::vector<Vec<2>> ring;
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec<2> a = r[i], b = r[(i + 1) % r.size()];
      ring.push_back(a);
      const bg::model::box<Point2> box(Point2(std::min(a.x(), b.x()) - tol, std::min(a.y(), b.y()) - tol),
                                       Point2(std::max(a.x(), b.x()) + tol, std::max(a.y(), b.y()) + tol));
      std::vector<std::pair<Point2, Vec<2>>> near;
      tree.query(bgi::intersects(box), std::back_inserter(near));
      std::vector<std::pair<double, Vec<2>>> inside;
      const double len2 = (b - a).squaredNorm();
      for (const auto& [pt, q] : near) {
        const double t = (q - a).dot(b - a) / len2;
        if (!(t > 0 && t < 1) || (q - a).norm() <= tol || (q - b).norm() <= tol || (a + t * (b - a) - q).norm() > tol)
          continue;
        inside.emplace_back(t, q);
      }
      std::sort(inside.begin(), inside.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
      for (const auto& [t, q] : inside)
        if ((q - ring.back()).norm() > tol) ring.push_back(q);
    }
    Points<3> P(Eigen::Index(ring.size()), 3);
    for (std::size_t i = 0; i < ring.size(); ++i)
      P.row(Eigen::Index(i)) = (offset * n + ring[i].x() * u + ring[i].y() * v).transpose();
    out.push_back(std::move(P));
  }
  return out;
}

MultiPolygon2 minus(const MultiPolygon2& a, const Polygon2& b) {
  MultiPolygon2 out;
  bg::difference(a, b, out);
  return out;
}
MultiPolygon2 plus(const MultiPolygon2& a, const MultiPolygon2& b) {
  MultiPolygon2 out;
  bg::union_(a, b, out);
  return out;
}

// One plane: each label's region, painted contour by contour from the largest down, so that a
// contour's inside label covers what lies inside it and the contours inside it paint theirs on
// top (the innermost rule); `index` of `labels` per label value.
std::vector<MultiPolygon2> plane_regions(const Section<3>& S, std::size_t k, const std::vector<int>& labels,
                                         const std::string& file, double tol, const WarningCallback& warn) {
  Vec<3> u, v;
  const Vec<3> n = S.normal.normalized();
  plane_frame(n, u, v);
  const std::vector<Points<2>> rings = to_frame(S.contours, u, v);
  const std::size_t C = rings.size();
  std::vector<Polygon2> poly(C);
  std::vector<double> area(C);
  std::vector<bg::model::box<Point2>> box(C);
  for (std::size_t c = 0; c < C; ++c) {
    poly[c] = polygon_of(rings[c]);
    area[c] = bg::area(poly[c]);
    bg::envelope(poly[c], box[c]);
  }
  std::vector<std::size_t> order(C);
  std::iota(order.begin(), order.end(), std::size_t(0));
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return area[a] > area[b]; });

  // Parent: the smallest contour that holds c (before it in `order`); where contours of different
  // labels overlap without nesting, say so.
  std::vector<std::ptrdiff_t> parent(C, -1);
  for (std::size_t i = 0; i < C; ++i) {
    const std::size_t c = order[i];
    for (std::size_t j = 0; j < i; ++j) {
      const std::size_t d = order[j];
      if (!bg::intersects(box[c], box[d])) continue;
      if (bg::covered_by(poly[c], poly[d])) {
        parent[c] = std::ptrdiff_t(d);   // later d are smaller: the last that holds c is the innermost
        continue;
      }
      MultiPolygon2 common;
      bg::intersection(poly[c], poly[d], common);
      const double a = bg::area(common);
      if (a > tol * std::sqrt(area[c]) && S.label(c) != S.label(d)) {
        std::ostringstream m;
        if (!file.empty()) m << file << ": ";
        m << "section " << k << ", contours " << d << " (label " << S.label(d) << ") and " << c << " (label "
          << S.label(c) << ") overlap without one lying inside the other (area " << a
          << "); the overlap takes the label of the smaller, contour " << c;
        warn(m.str());
      }
    }
  }
  std::vector<int> inside(C, 0);
  for (std::size_t c : order) {
    const int around = parent[c] >= 0 ? inside[std::size_t(parent[c])] : 0;
    const int beyond = parent[c] >= 0 && parent[std::size_t(parent[c])] >= 0
                           ? inside[std::size_t(parent[std::size_t(parent[c])])]
                           : 0;
    inside[c] = S.label(c) == 0 ? 0 : S.label(c) == around ? beyond : S.label(c);
  }

  std::vector<MultiPolygon2> region(labels.size());
  for (std::size_t c : order) {
    for (std::size_t l = 0; l < labels.size(); ++l)
      if (!region[l].empty() && labels[l] != inside[c]) region[l] = minus(region[l], poly[c]);
    if (inside[c] == 0) continue;
    const std::size_t l = std::size_t(std::lower_bound(labels.begin(), labels.end(), inside[c]) - labels.begin());
    region[l] = plus(region[l], MultiPolygon2{poly[c]});
  }
  return region;
}

}  // namespace

template <int D>
bool has_labels(const Sections<D>& s) {
  for (const auto& sec : s.sections)
    for (int l : sec.labels)
      if (l != 1) return true;
  return false;
}

template <>
LabelRegions<3> label_regions<3>(const Sections<3>& s, const std::string& file, double tol, const WarningCallback& warn) {
  LabelRegions<3> out;
  out.labels = used_labels(s);
  const std::size_t L = out.labels.size();
  out.occupied = without_contours(s);
  out.regions.assign(L, out.occupied);
  out.boundaries = out.occupied;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<3>& S = s.sections[k];
    if (S.contours.empty()) continue;
    Vec<3> u, v;
    const Vec<3> n = S.normal.normalized();
    plane_frame(n, u, v);
    const double offset = n.dot(S.origin);
    try {
      const std::vector<MultiPolygon2> region = plane_regions(S, k, out.labels, file, tol, warn);
      MultiPolygon2 all;
      for (std::size_t l = 0; l < L; ++l) {
        out.regions[l].sections[k].contours = contours_of(region[l], n, offset, u, v);
        all = plus(all, region[l]);
      }
      out.occupied.sections[k].contours = contours_of(all, n, offset, u, v);
      out.boundaries.sections[k].contours = shared_boundaries(region, n, offset, u, v, tol);
    } catch (const bg::exception& e) {   // validated contours are simple: not expected, but never a crash
      throw InputError(file, "section " + std::to_string(k),
                       std::string("the polygon library (Boost.Geometry) could not combine its labelled contours: ") + e.what());
    }
  }
  return out;
}

template <>
LabelRegions<2> label_regions<2>(const Sections<2>& s, const std::string& file, double tol, const WarningCallback&) {
  LabelRegions<2> out;
  out.labels = used_labels(s);
  out.occupied = without_contours(s);
  out.regions.assign(out.labels.size(), out.occupied);
  out.boundaries = s;   // intervals meet only at shared ends (validate_sections)
  for (auto& sec : out.boundaries.sections) sec.labels.clear();
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<2>& S = s.sections[k];
    const Vec<2> dir(-S.normal.y(), S.normal.x());
    struct Interval { double a, b; std::size_t c; };
    std::vector<Interval> iv;
    for (std::size_t c = 0; c < S.contours.size(); ++c) {
      if (S.label(c) == 0)
        throw InputError(file, "section " + std::to_string(k) + ", contour " + std::to_string(c),
                         "label 0 is the outside: an interval's label is that of its inside (>= 1)");
      const double a = Vec<2>(S.contours[c].row(0)).dot(dir), b = Vec<2>(S.contours[c].row(1)).dot(dir);
      iv.push_back({std::min(a, b), std::max(a, b), c});
      const std::size_t l =
          std::size_t(std::lower_bound(out.labels.begin(), out.labels.end(), S.label(c)) - out.labels.begin());
      out.regions[l].sections[k].contours.push_back(S.contours[c]);
    }
    // The occupied intervals: those that share an end join.
    std::sort(iv.begin(), iv.end(), [](const Interval& x, const Interval& y) { return x.a < y.a; });
    for (std::size_t i = 0; i < iv.size();) {
      std::size_t j = i;
      Points<2> P = S.contours[iv[i].c];
      const bool forward = Vec<2>(P.row(0)).dot(dir) <= Vec<2>(P.row(1)).dot(dir);
      Vec<2> lo = P.row(forward ? 0 : 1).transpose(), hi = P.row(forward ? 1 : 0).transpose();
      while (j + 1 < iv.size() && iv[j + 1].a <= iv[j].b + tol) {
        ++j;
        const Points<2>& Q = S.contours[iv[j].c];
        hi = Vec<2>(Q.row(0)).dot(dir) > Vec<2>(Q.row(1)).dot(dir) ? Q.row(0).transpose() : Q.row(1).transpose();
      }
      P.row(0) = lo.transpose();
      P.row(1) = hi.transpose();
      out.occupied.sections[k].contours.push_back(P);
      i = j + 1;
    }
  }
  return out;
}

template bool has_labels<2>(const Sections<2>&);
template bool has_labels<3>(const Sections<3>&);

}  // namespace xsr
