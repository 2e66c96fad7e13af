#include "xsr/field/boundary_field.h"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "xsr/core/error.h"
#include "xsr/core/parallel_for.h"
#include "xsr/core/planar.h"
#include "xsr/sections/surface_normals.h"

namespace xsr {
namespace {

using K = CGAL::Simple_cartesian<double>;
using Segment = K::Segment_3;
using Segments = std::vector<Segment>;
using Primitive = CGAL::AABB_segment_primitive<K, Segments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

// Distance queries to a set of contours: 3D polylines through an AABB tree, 2D interval ends.
// With normals (one section's contours), each contour point also carries its in-plane inward unit
// normal and the surface's normal there (pointing inwards), which Gradient::surface tilts out of
// the hyperplane (until then the two are the same), or which the section gives (`given`); the
// distance to all sections' contours needs neither.
template <int D>
struct ContourDistance {
  Segments segments;
  std::vector<std::array<int, 2>> segment_ends;   // 3D: per segment its two points
  Tree tree;
  std::vector<Vec<D>> points, inward, normal, given_normal;
  Box<D> box;
  bool empty() const { return points.empty(); }
  bool given() const { return !given_normal.empty(); }

  void add(const Section<D>& s, bool normals) {
    for (const auto& C : s.contours) {
      const int m = int(C.rows()), first = int(points.size());
      for (int j = 0; j < m; ++j) {
        points.push_back(C.row(j).transpose());
        if constexpr (D == 3) {
          const auto a = C.row(j), b = C.row((j + 1) % m);
          segments.emplace_back(K::Point_3(a[0], a[1], a[2]), K::Point_3(b[0], b[1], b[2]));
          segment_ends.push_back({first + j, first + (j + 1) % m});
        }
      }
    }
    if (!normals) return;
    const Vec<D> N = s.normal.normalized();
    const std::vector<Points<D>> A = inward_point_normals<D>(s);
    for (std::size_t c = 0; c < A.size(); ++c)
      for (Eigen::Index j = 0; j < A[c].rows(); ++j) {
        inward.push_back(A[c].row(j).transpose());
        if (!s.surface_normals.empty())
          given_normal.push_back(gradient_from_normal<D>(s.surface_normals[c].row(j).transpose(), inward.back(), N));
      }
  }
  void build() {
    normal = given() ? given_normal : inward;
    for (const auto& p : points) box.extend(p);
    if constexpr (D == 3)
      if (!segments.empty()) {   // built now, not at the first query: the queries run on several threads
        tree.insert(segments.begin(), segments.end());
        tree.build();
        tree.accelerate_distance_queries();
      }
  }

  // The contour point q nearest x, its distance d, and there the contour's unit tangent (3D) and
  // the inward and surface normals (3D: interpolated along the segment).
  struct Nearest {
    double d = std::numeric_limits<double>::infinity();
    Vec<D> q, tangent, inward, normal;
  };
  Nearest nearest(const Vec<D>& x) const {
    Nearest r;
    r.q = x;
    r.tangent = r.inward = r.normal = Vec<D>::Zero();
    if constexpr (D == 3) {
      const auto hit = tree.closest_point_and_primitive(K::Point_3(x[0], x[1], x[2]));
      r.q = Vec<3>(hit.first.x(), hit.first.y(), hit.first.z());
      r.d = (r.q - x).norm();
      const auto [i, j] = segment_ends[std::size_t(hit.second - segments.begin())];
      const Vec<3> t = points[j] - points[i];
      const double len = t.norm();
      if (len > 0) r.tangent = t / len;
      const double s = len > 0 ? std::clamp((r.q - points[i]).dot(t) / (len * len), 0.0, 1.0) : 0.0;
      auto blend = [s](const Vec<3>& a, const Vec<3>& b) {
        const Vec<3> m = (1 - s) * a + s * b;
        return m.norm() > 1e-12 ? Vec<3>(m.normalized()) : a;
      };
      if (!inward.empty()) {
        r.inward = blend(inward[i], inward[j]);
        r.normal = blend(normal[i], normal[j]);
      }
    } else {
      // Points equally near (x on the medial axis: an arrangement vertex on a symmetry line of
      // the sections) are told apart by their coordinates, not by the order of the file.
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double d = (points[i] - x).norm();
        const bool tie = std::abs(d - r.d) <= 1e-12 * d;
        if (tie ? std::lexicographical_compare(points[i].data(), points[i].data() + D, r.q.data(), r.q.data() + D)
                : d < r.d) {
          r.d = d;
          r.q = points[i];
          if (!inward.empty()) {
            r.inward = inward[i];
            r.normal = normal[i];
          }
        }
      }
    }
    return r;
  }
  double query(const Vec<D>& x, Vec<D>& q) const {
    const Nearest r = nearest(x);
    q = r.q;
    return r.d;
  }
};

// +1 (-1) if every other section's contour points lie on the positive (negative) side of section
// k's hyperplane, by more than tol: k is the outermost section of a stack; 0 otherwise.
template <int D>
int outermost_side(const std::vector<ContourDistance<D>>& own, const std::vector<Vec<D>>& normals, int k, double tol) {
  if (own[std::size_t(k)].empty()) return 0;
  const Vec<D>& o = own[std::size_t(k)].points[0];
  bool pos = false, neg = false;
  for (int j = 0; j < int(own.size()); ++j)
    if (j != k)
      for (const Vec<D>& p : own[std::size_t(j)].points) {
        const double t = (p - o).dot(normals[std::size_t(k)]);
        pos = pos || t > tol;
        neg = neg || t < -tol;
        if (pos && neg) return 0;
      }
  return pos == neg ? 0 : pos ? 1 : -1;
}

// Gradient::surface at a contour point x of section k: the surface's unit normal, in the plane
// spanned by the in-plane inward normal a and the hyperplane's normal N (3D: the contour's
// tangent is perpendicular to both, and the surface holds the tangent). Every other section
// shows directions that lie in the surface near x, seen from the point q of its contours nearest
// x: the chord q - x, and in 3D the tangent of its contour at q (where two contours cross, both
// tangents lie in the surface). Of each, only the part in the (a, N) plane counts, weighted by
// (its length / |q - x|)^2: a chord mostly along x's own contour, or a tangent nearly parallel to
// it, says little; a far one is bent by the curvature. Sections whose q faces another way
// (inward normals more than 60 degrees apart: another part of the shape, the next finger) are
// left out, and so are those beyond 1.5 times the nearest q off x's hyperplane
// (|(q - x)·N| >= 0.2 |q - x|): the next section on each side, as a central difference.
// n is perpendicular to the principal direction of those directions and keeps a positive part
// along a (at least 0.2: the surface never lies in the plane at its contour). Where those
// sections are parallel to x's and lie on both sides, the trace of the surface in the (a, N)
// plane is taken as the parabola u = s v + c v^2 through x (u along a, v along N) fitted to the
// chords, and n is normal to its tangent (1 along N, s along a): a central difference. The
// principal direction would read a contour that is the widest of three (chords bending inwards
// on both sides) as a surface lying in the plane. Without such a
// neighbour (a single section) it stays a. On the outermost section of a stack (outer: the side
// where all the others lie, outermost_side) the slope is seen from one side only; a tilt that
// would open the surface away from the stack is dropped (n = a), since the shape closes beyond
// its last section: the one-sided chord to a narrower next section (a bulb on a neck, the tip of
// a ring) would otherwise flare the cap outwards.
template <int D>
struct SurfaceNormal {
  Vec<D> n;
  bool learned;   // some section showed the slope (else n = a)
};
template <int D>
SurfaceNormal<D> surface_normal(const Vec<D>& x, const Vec<D>& a, int k, const std::vector<ContourDistance<D>>& own,
                                const std::vector<Vec<D>>& normals, int outer) {
  const Vec<D>& N = normals[std::size_t(k)];
  struct Seen { double d, u, v, w; };   // distance, unit direction in the (a, N) plane, weight
  std::vector<Seen> seen;
  struct Chord { double d, u, v; bool parallel; };   // distance, parts along a and N; its section parallel to x's
  std::vector<Chord> chords;
  double reach = std::numeric_limits<double>::infinity();
  auto see = [&](double d, const Vec<D>& dir, double scale) {
    const double u = dir.dot(a), v = dir.dot(N), length = std::sqrt(u * u + v * v);
    if (length > 1e-6 * dir.norm()) seen.push_back({d, u / length, v / length, length * length / scale});
  };
  // Only sections within 1.5 times the reach count (below), and a section's contour box bounds
  // its distance from below: so the sections are queried nearest box first, until the boxes lie
  // beyond 1.5 times the reach found so far (it only shrinks), and the hits are read in the
  // sections' order as before. (Querying every section made a stack of 200 planes 20 times
  // slower than the distance gradient.)
  std::vector<std::pair<double, int>> by_box;
  for (int j = 0; j < int(own.size()); ++j)
    if (j != k && !own[j].empty()) by_box.push_back({own[j].box.exteriorDistance(x), j});
  std::sort(by_box.begin(), by_box.end());
  std::vector<std::pair<int, typename ContourDistance<D>::Nearest>> hits;
  for (const auto& [bound, j] : by_box) {
    if (bound > 1.5 * reach) break;
    hits.push_back({j, own[std::size_t(j)].nearest(x)});
    const auto& hit = hits.back().second;
    if (hit.d > 0 && hit.inward.dot(a) >= 0.5 && std::abs((hit.q - x).dot(N)) >= 0.2 * hit.d) reach = std::min(reach, hit.d);
  }
  std::sort(hits.begin(), hits.end(), [](const auto& p, const auto& q) { return p.first < q.first; });
  reach = std::numeric_limits<double>::infinity();
  for (const auto& [j, hit] : hits) {
    if (!(hit.d > 0) || hit.inward.dot(a) < 0.5) continue;
    const Vec<D> r = hit.q - x;
    if (std::abs(r.dot(N)) >= 0.2 * hit.d) reach = std::min(reach, hit.d);
    see(hit.d, r, std::pow(hit.d, 4));
    chords.push_back({hit.d, r.dot(a), r.dot(N), std::abs(normals[std::size_t(j)].dot(N)) > 1.0 - 1e-12});
    if (D == 3) see(hit.d, hit.tangent, hit.d * hit.d);
  }
  double m00 = 0, m01 = 0, m11 = 0;
  for (const Seen& s : seen) {
    if (s.d > 1.5 * reach) continue;
    m00 += s.w * s.u * s.u;
    m01 += s.w * s.u * s.v;
    m11 += s.w * s.v * s.v;
  }
  if (!std::isfinite(reach) || !(m00 + m11 > 0)) return {a, false};
  // The parabola: each chord's u / v = s + c v, a line in v fitted by least squares with
  // weights 1 / d^2; s = du/dv at x.
  double w0 = 0, w1 = 0, w2 = 0, m0 = 0, m1 = 0;
  bool above = false, below = false, parallel = true;
  for (const Chord& c : chords) {
    if (c.d > 1.5 * reach) continue;
    parallel = parallel && c.parallel;
    if (std::abs(c.v) < 0.2 * c.d) continue;
    (c.v > 0 ? above : below) = true;
    const double w = 1.0 / (c.d * c.d), m = c.u / c.v;
    w0 += w;
    w1 += w * c.v;
    w2 += w * c.v * c.v;
    m0 += w * m;
    m1 += w * c.v * m;
  }
  const double det = w0 * w2 - w1 * w1;
  double nu, nv;
  if (parallel && above && below && det > 1e-12 * w0 * w2) {
    const double slope = (w2 * m0 - w1 * m1) / det;
    nu = 1.0 / std::sqrt(1.0 + slope * slope);
    nv = -slope * nu;
  } else {
    // Principal direction (cos t, sin t) of the scatter; the normal is perpendicular to it.
    const double t = 0.5 * std::atan2(2 * m01, m00 - m11);
    nu = -std::sin(t);
    nv = std::cos(t);
    if (nu < 0) { nu = -nu; nv = -nv; }
  }
  if (outer != 0 && nv * outer < 0) { nu = 1.0; nv = 0.0; }   // an outermost section's surface closes beyond it
  return {tilted_gradient<D>(nu, nv, a, N), true};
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
  EvenOddRegion region;   // all the contours together
  explicit SideTest(const Section<3>& s) {
    plane_frame(s.normal.normalized(), u, v);
    region = EvenOddRegion(to_frame(s.contours, u, v));
  }
  int operator()(const Vec<3>& x) const { return region.contains(Vec<2>(x.dot(u), x.dot(v))) ? 1 : -1; }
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
  const int threads = thread_count(options.threads);
  BoundaryField<D> out;
  out.f.setZero(n);
  out.g.assign(n, Vec<D>::Zero());

  ContourDistance<D> all;
  for (const auto& s : S.sections) all.add(s, false);
  all.build();
  std::vector<SideTest<D>> side_of;
  side_of.reserve(S.sections.size());
  for (const auto& s : S.sections) side_of.emplace_back(s);
  std::vector<Vec<D>> normals;
  for (const auto& s : S.sections) normals.push_back(s.normal.normalized());
  std::vector<ContourDistance<D>> own;
  std::vector<int> outer(S.sections.size(), 0);   // Gradient::surface: outermost_side per section
  bool learned = false;   // Gradient::surface: some section showed a slope
  if (options.field == Field::local || options.gradient == Gradient::surface) {
    own.resize(S.sections.size());
    for (std::size_t k = 0; k < S.sections.size(); ++k) {
      if (!surface_normals_fit(S.sections[k]))
        throw InputError("", "section " + std::to_string(k),
                         "its surface normals do not match its contours (one per point, or none)");
      own[k].add(S.sections[k], true);
      own[k].build();
    }
    if (options.gradient == Gradient::surface) {   // every contour point's tilted normal, once
      std::vector<std::pair<int, int>> estimated;   // (section, point)
      for (std::size_t k = 0; k < own.size(); ++k) {
        outer[k] = outermost_side<D>(own, normals, int(k), P.tolerance_length());
        if (own[k].given()) learned = true;   // the section's own normals, not an estimate
        else
          for (std::size_t i = 0; i < own[k].points.size(); ++i) estimated.push_back({int(k), int(i)});
      }
      // Into a buffer first: the estimates read the sections (not their normals) while they run.
      std::vector<SurfaceNormal<D>> found(estimated.size());
      parallel_for_chunked(std::int64_t(estimated.size()), 256, threads, [&](std::int64_t e) {
        const auto [k, i] = estimated[std::size_t(e)];
        const ContourDistance<D>& C = own[std::size_t(k)];
        found[std::size_t(e)] = surface_normal<D>(C.points[std::size_t(i)], C.inward[std::size_t(i)], k, own, normals, outer[std::size_t(k)]);
      });
      for (std::size_t e = 0; e < estimated.size(); ++e) {
        own[std::size_t(estimated[e].first)].normal[std::size_t(estimated[e].second)] = found[e].n;
        learned = learned || found[e].learned;
      }
    }
  }

  // Each vertex on its own, on the CPU threads.
  std::vector<char> disagrees(std::size_t(n), 0);
  parallel_for_chunked(n, 256, threads, [&](std::int64_t vertex) {
    const int v = int(vertex);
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
    const double sign = on_side ? -1.0 : (pos + neg ? double(pos - neg) / double(pos + neg) : -1.0);

    if (B.on_contour[v]) {   // f = 0 exactly, gradient: the contour's inward normal
      out.f[v] = 0.0;
      out.g[v] = B.contour_normal[v];
      if (options.gradient == Gradient::surface && pos + neg == 1 && !on_side && out.g[v].squaredNorm() > 0) {
        int k = -1;
        for (int p : B.planes[v]) if (P.is_cut(p)) k = p - P.first_cut;
        out.g[v] = own[k].given() ? own[k].nearest(x).normal
                                  : surface_normal<D>(x, B.contour_normal[v], k, own, normals, outer[k]).n;
      }
      return;
    }
    // A contour vertex is 0 whatever the votes (another plane's polygon may pass a sagitta beside it).
    if (pos && neg) disagrees[std::size_t(v)] = 1;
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
    // Gradient::surface away from the contours: the surface's normal near x, as the normals at
    // the nearest contour point of each section around (within 6 times the nearest distance),
    // weighted by 1 / distance. The distance gradient points at one contour point; the true
    // one is the normal at the nearest point of the surface, which lies between the sections.
    // (Where no section showed a slope, e.g. a single one, the distance gradient stays; chi has
    // no gradients.)
    if (options.gradient == Gradient::surface && options.field != Field::chi && learned) {
      Vec<D> m = Vec<D>::Zero();
      const double eps = 1e-9 * P.domain.diagonal().norm();
      for (const auto& c : own) {
        if (c.empty() || c.box.exteriorDistance(x) > 6 * d) continue;
        const auto hit = c.nearest(x);
        m += hit.normal / std::max(hit.d, eps);
      }
      if (m.norm() > 0) out.g[v] = m.normalized();
    }
  });
  out.disagreements = int(std::count(disagrees.begin(), disagrees.end(), char(1)));
  if (options.gradient != Gradient::surface)
    for (const auto& s : S.sections)
      if (!s.surface_normals.empty()) {
        warn(std::string("the sections give surface normals, which only gradient 'surface' uses (the gradient is '") +
             to_string(options.gradient) + "')");
        break;
      }
  if (out.disagreements)
    warn(std::to_string(out.disagreements) +
         " face-mesh vertices lie where sections disagree on inside/outside; they take the mean of the votes");
  return out;
}

template BoundaryField<2> boundary_field<2>(const Partition<2>&, const CellBoundaries<2>&, const Sections<2>&, const Options&, const WarningCallback&);
template BoundaryField<3> boundary_field<3>(const Partition<3>&, const CellBoundaries<3>&, const Sections<3>&, const Options&, const WarningCallback&);

}  // namespace xsr
