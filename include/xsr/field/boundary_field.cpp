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

// Gradient::surface at a contour vertex x of section k: the surface's unit normal, in the plane
// spanned by the in-plane inward normal a and the hyperplane's normal N (3D: the contour's
// tangent is perpendicular to both, and the surface holds the tangent). The neighbouring
// sections show the slope: the sections nearly parallel to x's (within 30°: across them the
// contour moves; an oblique section says little about the slope here), each through its contour
// point q nearest x, where q lies off x's hyperplane (|(q - x)·N| >= 0.2 |q - x|) and within 1.5
// times the nearest such distance (the next section on each side, as a central difference).
// n is perpendicular to the principal direction of those points in the (a, N) coordinates, each
// weighted by 1/|q - x|^2, and keeps a positive part along a (at least 0.2: the surface never
// lies in the plane at its contour). Without such a neighbour (a single section, or a cap
// beyond the last one seen from nowhere) it stays a.
template <int D>
struct SurfaceNormal {
  Vec<D> n;
  double reach;
};
template <int D>
SurfaceNormal<D> surface_normal(const Vec<D>& x, const Vec<D>& a, const Vec<D>& N, int k,
                                const std::vector<ContourDistance<D>>& own, const std::vector<Vec<D>>& normals) {
  struct Seen { double d, u, v; };
  std::vector<Seen> seen;
  double nearest = std::numeric_limits<double>::infinity();
  for (int j = 0; j < int(own.size()); ++j) {
    if (j == k || own[j].empty() || std::abs(normals[j].dot(N)) < 0.866) continue;
    Vec<D> q;
    const double d = own[j].query(x, q);
    const Vec<D> r = q - x;
    if (!(d > 0) || std::abs(r.dot(N)) < 0.2 * d) continue;
    seen.push_back({d, r.dot(a), r.dot(N)});
    nearest = std::min(nearest, d);
  }
  double m00 = 0, m01 = 0, m11 = 0;
  for (const Seen& s : seen) {
    if (s.d > 1.5 * nearest) continue;
    const double w = 1.0 / (s.d * s.d * s.d * s.d);   // 1/d^2 on the unit direction
    m00 += w * s.u * s.u;
    m01 += w * s.u * s.v;
    m11 += w * s.v * s.v;
  }
  if (seen.empty() || !(m00 + m11 > 0)) return {a, std::numeric_limits<double>::infinity()};
  // Principal direction (cos t, sin t) of the scatter; the normal is perpendicular to it.
  const double t = 0.5 * std::atan2(2 * m01, m00 - m11);
  double nu = -std::sin(t), nv = std::cos(t);
  if (nu < 0) { nu = -nu; nv = -nv; }
  if (nu < 0.2) { nu = 0.2; nv = std::copysign(std::sqrt(1 - 0.04), nv); }
  return {nu * a + nv * N, nearest};
}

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
  std::vector<Vec<D>> normals;
  for (const auto& s : S.sections) normals.push_back(s.normal.normalized());
  std::vector<ContourDistance<D>> own;
  if (options.field == Field::local || options.gradient == Gradient::surface) {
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
      if (options.gradient == Gradient::surface && pos + neg == 1 && !on_side && out.g[v].squaredNorm() > 0) {
        int k = -1;
        for (int p : B.planes[v]) if (P.is_cut(p)) k = p - P.first_cut;
        out.g[v] = surface_normal<D>(x, B.contour_normal[v], S.sections[k].normal.normalized(), k, own, normals).n;
      }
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
    if (options.gradient != Gradient::zero) out.g[v] = grad;
    // Gradient::surface on a cutting hyperplane, near its contours: the surface is tilted there
    // (normal n at the nearest contour point p, at an angle whose cosine is n·a to the plane),
    // so its signed distance is about sign·|v - p|·(n·a) with gradient n, not the in-plane
    // distance. Blended into the distance field's over the reach of the neighbours' slope.
    if (options.gradient == Gradient::surface && options.field == Field::sdf && pos + neg == 1 && !on_side) {
      int k = -1;
      for (int p : B.planes[v]) if (P.is_cut(p)) k = p - P.first_cut;
      if (own[k].empty()) continue;
      Vec<D> p;
      const double dk = own[k].query(x, p);
      if (!(dk > 0)) continue;
      const Vec<D> a = sign * (x - p) / dk;   // the inward in-plane normal at p
      const SurfaceNormal<D> s = surface_normal<D>(p, a, S.sections[k].normal.normalized(), k, own, normals);
      if (!std::isfinite(s.reach)) continue;
      const double w = std::exp(-(dk / s.reach) * (dk / s.reach));
      out.f[v] = w * sign * dk * s.n.dot(a) + (1 - w) * out.f[v];
      const Vec<D> g = w * s.n + (1 - w) * out.g[v];
      if (g.norm() > 0) out.g[v] = g.normalized();
    }
  }
  if (out.disagreements)
    warn(std::to_string(out.disagreements) +
         " face-mesh vertices lie where sections disagree on inside/outside; they take the mean of the votes");
  return out;
}

template BoundaryField<2> boundary_field<2>(const Partition<2>&, const CellBoundaries<2>&, const Sections<2>&, const Options&, const WarningCallback&);
template BoundaryField<3> boundary_field<3>(const Partition<3>&, const CellBoundaries<3>&, const Sections<3>&, const Options&, const WarningCallback&);

}  // namespace xsr
