#include "xsr/field/boundary_field.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <cmath>
#include <limits>

#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Segment = K::Segment_3;
using Segments = std::vector<Segment>;
using Primitive = CGAL::AABB_segment_primitive<K, Segments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Distance queries to a set of contours: 3D polylines through an AABB tree, 2D interval ends.
template <int D>
struct ContourDistance {
  Segments segments;
  Tree tree;
  std::vector<Vec<D>> points;
  bool empty() const { return D == 3 ? segments.empty() : points.empty(); }

  void add(const Section<D>& s) {
    for (const auto& c : s.contours) {
      if constexpr (D == 3) {
        for (int j = 0; j < c.rows(); ++j) {
          const auto a = c.row(j), b = c.row((j + 1) % c.rows());
          segments.emplace_back(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]));
        }
      } else {
        points.push_back(c.row(0).transpose());
        points.push_back(c.row(1).transpose());
      }
    }
  }
  void build() {
    if constexpr (D == 3)
      if (!segments.empty()) {
        tree.insert(segments.begin(), segments.end());
        tree.accelerate_distance_queries();
      }
  }
  // distance and nearest point
  double query(const Vec<D>& x, Vec<D>& nearest) const {
    if constexpr (D == 3) {
      const K::Point_3 p = tree.closest_point(K::Point_3(x[0], x[1], x[2]));
      nearest = Vec<3>(p.x(), p.y(), p.z());
      return (nearest - x).norm();
    } else {
      double best = std::numeric_limits<double>::infinity();
      for (const auto& p : points)
        if ((p - x).norm() < best) { best = (p - x).norm(); nearest = p; }
      return best;
    }
  }
};

}  // namespace

template <>
int section_side<2>(const Section<2>& s, const Vec<2>& x) {
  const Vec<2> dir(-s.normal.y(), s.normal.x());
  const double t = x.dot(dir);
  for (const auto& c : s.contours) {
    const double a = Vec<2>(c.row(0)).dot(dir), b = Vec<2>(c.row(1)).dot(dir);
    if (t >= std::min(a, b) && t <= std::max(a, b)) return 1;
  }
  return -1;
}

namespace {

// section_side for many points of one section: 3D, the contours are projected into the plane's
// frame once (section_side runs per face-mesh vertex per plane).
template <int D>
struct SideTest;

template <>
struct SideTest<2> {
  const Section<2>* s;
  explicit SideTest(const Section<2>& section) : s(&section) {}
  int operator()(const Vec<2>& x) const { return section_side<2>(*s, x); }
};

template <>
struct SideTest<3> {
  Vec<3> u, v;
  std::vector<Points<2>> rings;
  explicit SideTest(const Section<3>& s) {
    plane_frame(s.normal.normalized(), u, v);
    rings = to_frame(s.contours, u, v);
  }
  // Even-odd over all the contours together.
  int operator()(const Vec<3>& x) const {
    const Vec<2> q(x.dot(u), x.dot(v));
    bool in = false;
    for (const auto& r : rings) in ^= contains_point(r, q);
    return in ? 1 : -1;
  }
};

}  // namespace

template <>
int section_side<3>(const Section<3>& s, const Vec<3>& x) {
  return SideTest<3>(s)(x);
}

template <int D>
BoundaryField<D> boundary_field(const Partition<D>& P, const CellBoundaries<D>& B, const Sections<D>& S,
                                const Options& options, const WarningCallback& warn) {
  const int n = int(B.vertices.size());
  BoundaryField<D> out;
  out.f.setZero(n);
  out.g.assign(n, Vec<D>::Zero());

  ContourDistance<D> all;
  for (const auto& s : S.sections) all.add(s);
  all.build();
  std::vector<SideTest<D>> side_of;
  side_of.reserve(S.sections.size());
  for (const auto& s : S.sections) side_of.emplace_back(s);
  std::vector<ContourDistance<D>> own;
  if (options.field == Field::local) {
    own.resize(S.sections.size());
    for (std::size_t k = 0; k < S.sections.size(); ++k) { own[k].add(S.sections[k]); own[k].build(); }
  }

  for (int v = 0; v < n; ++v) {
    const Vec<D>& x = B.vertices[v];
    bool on_side = false;
    int pos = 0, neg = 0;
    double local_sum = 0.0;
    int local_count = 0;
    Vec<D> local_grad = Vec<D>::Zero();
    for (int p : B.planes[v]) {
      if (!P.is_cut(p)) { on_side = true; continue; }
      const int k = p - P.first_cut;
      const int side = side_of[k](x);
      (side > 0 ? pos : neg)++;
      if (options.field == Field::local && !own[k].empty()) {
        Vec<D> q;
        const double d = own[k].query(x, q);
        local_sum += side * d;
        if (d > 0) local_grad += side * (x - q) / d;
        ++local_count;
      }
    }
    if (pos && neg) ++out.disagreements;
    const double sign = on_side ? -1.0 : (pos + neg ? double(pos - neg) / double(pos + neg) : -1.0);

    if (B.on_contour[v]) {   // f = 0 exactly, gradient: the contour's inward normal
      out.f[v] = 0.0;
      out.g[v] = B.contour_normal[v];
      continue;
    }
    Vec<D> q = x;
    double d = all.empty() ? P.domain.diagonal().norm() : all.query(x, q);
    Vec<D> grad = d > 0 && !all.empty() ? Vec<D>(sign * (x - q) / d) : Vec<D>::Zero();
    switch (options.field) {
      case Field::sdf: out.f[v] = sign * d; break;
      case Field::chi: out.f[v] = sign; grad.setZero(); break;
      case Field::local:
        if (local_count && !on_side) {
          out.f[v] = local_sum / local_count;
          grad = local_grad / local_count;
        } else {   // no contour on the vertex's hyperplanes: the global distance, outside
          out.f[v] = -d;
          grad = d > 0 && !all.empty() ? Vec<D>(-(x - q) / d) : Vec<D>::Zero();
        }
        break;
    }
    if (options.gradient == Gradient::distance) out.g[v] = grad;
  }
  if (out.disagreements)
    warn(std::to_string(out.disagreements) +
         " face-mesh vertices lie where sections disagree on inside/outside; they take the mean of the votes");
  return out;
}

template BoundaryField<2> boundary_field<2>(const Partition<2>&, const CellBoundaries<2>&, const Sections<2>&, const Options&, const WarningCallback&);
template BoundaryField<3> boundary_field<3>(const Partition<3>&, const CellBoundaries<3>&, const Sections<3>&, const Options&, const WarningCallback&);

}  // namespace xsr
