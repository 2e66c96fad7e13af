#include "xsr/sections/repair_contours.h"

#include <polyclipping/clipper.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/sections/contour_crossings.h"

namespace xsr {
namespace {

namespace cl = ClipperLib;

// Clipper computes in integers. A group's frame coordinates (x, y) become the grid point
// round((x - cx) / q), round((y - cy) / q), about the centre (cx, cy) of the group's box; q is
// tol / 16 (tol = plane_tolerance × the domain's diagonal), so rounding moves a point by at most
// q / sqrt(2) < tol / 22, inside the tolerance within which points already count as on their
// plane and as the same point. q is raised where needed to keep every coordinate within 2^28 of
// the centre (the box side over 2^28, only for a plane_tolerance under about 1e-7): then the
// cross products of coordinate differences below stay exact in 64 bits, and Clipper keeps to
// its fast 64-bit range.
struct FixedGrid {
  double cx = 0.0, cy = 0.0, q = 1.0;
  cl::IntPoint to_grid(double x, double y) const {
    return cl::IntPoint(cl::cInt(std::llround((x - cx) / q)), cl::cInt(std::llround((y - cy) / q)));
  }
  Vec<2> to_frame(const cl::IntPoint& p) const { return Vec<2>(cx + q * double(p.X), cy + q * double(p.Y)); }
};

// The net area of non-crossing rings in grid units² (Clipper: outer rings positive, holes negative).
double area_of(const cl::Paths& paths) {
  double a = 0.0;
  for (const auto& p : paths) a += cl::Area(p);
  return a;
}

// One Clipper operation; the subject is read by the even-odd rule (the sections' rule), the clip
// by clip_fill. The result is strictly simple (no ring touches itself) and keeps collinear points
// (the input's points stay where the boundary passes through them).
cl::Paths clip(cl::ClipType type, const cl::Paths& subject, const cl::Paths& clip_paths, cl::PolyFillType clip_fill) {
  cl::Clipper c;
  c.StrictlySimple(true);
  c.PreserveCollinear(true);
  c.AddPaths(subject, cl::ptSubject, true);   // degenerate paths (under 3 points) are left out
  if (!clip_paths.empty()) c.AddPaths(clip_paths, cl::ptClip, true);
  cl::Paths out;
  c.Execute(type, out, cl::pftEvenOdd, clip_fill);
  return out;
}

// Without consecutive equal points (the closing pair included) and without rings left under 3.
void clean(cl::Paths& paths) {
  cl::Paths kept;
  for (auto& p : paths) {
    cl::Path q;
    for (const auto& pt : p)
      if (q.empty() || !(pt == q.back())) q.push_back(pt);
    while (q.size() > 1 && q.back() == q.front()) q.pop_back();
    if (q.size() >= 3) kept.push_back(std::move(q));
  }
  paths = std::move(kept);
}

// The distance from p to the segment [a, b].
double segment_distance(const Vec<2>& p, const Vec<2>& a, const Vec<2>& b) {
  const Vec<2> ab = b - a;
  const double L = ab.squaredNorm();
  const double t = L > 0.0 ? std::clamp((p - a).dot(ab) / L, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

// The stretch of the segment [a0, a1] within eps of the segment [b0, b1], as its two ends (one
// point twice where only the nearest point is that close). The distance is convex along the
// segment, so the stretch is one interval: its nearest point by ternary search, its ends by
// bisection.
std::pair<Vec<2>, Vec<2>> near_stretch(const Vec<2>& a0, const Vec<2>& a1, const Vec<2>& b0, const Vec<2>& b1,
                                       double eps) {
  const auto at = [&](double t) -> Vec<2> { return a0 + t * (a1 - a0); };
  const auto f = [&](double t) { return segment_distance(at(t), b0, b1); };
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 100; ++i) {
    const double m1 = lo + (hi - lo) / 3, m2 = hi - (hi - lo) / 3;
    if (f(m1) <= f(m2))
      hi = m2;
    else
      lo = m1;
  }
  const double best = 0.5 * (lo + hi);
  if (f(best) > eps) return {at(best), at(best)};
  const auto end = [&](double inside, double outside) {
    if (f(outside) <= eps) return outside;
    for (int i = 0; i < 60; ++i) {
      const double m = 0.5 * (inside + outside);
      if (f(m) <= eps)
        inside = m;
      else
        outside = m;
    }
    return inside;
  };
  return {at(end(best, 0.0)), at(end(best, 1.0))};
}

// The convex hull of points, counter-clockwise (Andrew's monotone chain; exact on the grid,
// coordinates within 2^29).
cl::Path convex_hull(std::vector<cl::IntPoint> p) {
  std::sort(p.begin(), p.end(), [](const cl::IntPoint& a, const cl::IntPoint& b) {
    return a.X < b.X || (a.X == b.X && a.Y < b.Y);
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3) return p;
  const auto turn = [](const cl::IntPoint& o, const cl::IntPoint& a, const cl::IntPoint& b) {
    return (long long)(a.X - o.X) * (b.Y - o.Y) - (long long)(a.Y - o.Y) * (b.X - o.X);
  };
  cl::Path h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && turn(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  return h;
}

// What is cut out of a group's region where two of the contours met (edges [a0, a1] and
// [b0, b1], frame coordinates): the hull of squares of half side `half` about the ends of the
// stretches of either edge within `half` of the other, so that what is left of both keeps about
// `half` apart. A touch at a point (two loops of a figure eight) cuts one square; edges that run
// along each other cut a strip around the whole stretch. On the group's grid.
cl::Path cut_around(const Vec<2>& a0, const Vec<2>& a1, const Vec<2>& b0, const Vec<2>& b1, double half,
                    const FixedGrid& grid) {
  const auto [p, q] = near_stretch(a0, a1, b0, b1, half);
  const auto [r, s] = near_stretch(b0, b1, a0, a1, half);
  const cl::cInt h = std::max<cl::cInt>(1, cl::cInt(std::ceil(half / grid.q)));
  std::vector<cl::IntPoint> corners;
  for (const Vec<2>& c : {p, q, r, s}) {
    const cl::IntPoint g = grid.to_grid(c[0], c[1]);
    for (int dx : {-1, 1})
      for (int dy : {-1, 1}) corners.emplace_back(g.X + dx * h, g.Y + dy * h);
  }
  return convex_hull(std::move(corners));
}

std::string fmt(double x) {
  std::ostringstream ss;
  ss.precision(3);
  ss << x;
  return ss.str();
}

// What the group does: "crosses itself" (one contour) or "cross each other".
std::string fault(const std::vector<std::size_t>& group) {
  return group.size() == 1 ? "crosses itself" : "cross each other";
}

// The most places at which one group may meet itself and still be repaired.
constexpr std::size_t max_meetings = 256;

// "section K, contour C", "section K, contours A and B", "section K, contours A, B and C".
std::string place(std::size_t index, const std::vector<std::size_t>& group) {
  std::vector<std::size_t> g = group;
  std::sort(g.begin(), g.end());
  std::string s = "section " + std::to_string(index) + (g.size() == 1 ? ", contour " : ", contours ");
  for (std::size_t i = 0; i < g.size(); ++i) {
    if (i > 0) s += i + 1 == g.size() ? " and " : ", ";
    s += std::to_string(g[i]);
  }
  return s;
}

// One group's input on its grid: the rings, the even-odd region, and the input's own points by
// grid point (so that the result keeps them bit for bit).
struct Group {
  FixedGrid grid;
  cl::Paths input, region;
  std::map<std::pair<cl::cInt, cl::cInt>, Vec<3>> original;
  double area = 0.0;   // world units²
};

}  // namespace

std::vector<ContourRepair> repair_contours(Section<3>& S, const std::vector<std::vector<std::size_t>>& groups,
                                           double tol, const std::string& file, std::size_t index) {
  const std::size_t C = S.contours.size();
  std::vector<int> group_of(C, -1);
  for (std::size_t g = 0; g < groups.size(); ++g) {
    if (groups[g].empty()) throw std::invalid_argument("repair_contours: an empty group");
    for (std::size_t c : groups[g]) {
      if (c >= C || group_of[c] != -1) throw std::invalid_argument("repair_contours: a contour index out of range or in two groups");
      group_of[c] = int(g);
    }
  }
  if (groups.empty()) return {};
  const Vec<3> n = S.normal.normalized();
  Vec<3> u, v;
  plane_frame(n, u, v);
  const double offset = n.dot(S.origin);   // the plane is n·x = offset
  const auto to_3d = [&](const Vec<2>& p) -> Vec<3> { return p[0] * u + p[1] * v + offset * n; };
  // A contour without consecutive points closer than tol (as validate_sections reads it), in the frame.
  const auto frame_ring = [&](const Points<3>& P) {
    const std::vector<Eigen::Index> keep = distinct_point_rows<3>(P, tol);
    Points<2> r(Eigen::Index(keep.size()), 2);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const Vec<3> p = P.row(keep[i]).transpose();
      r.row(Eigen::Index(i)) << p.dot(u), p.dot(v);
    }
    return r;
  };

  std::vector<Group> work(groups.size());
  try {
    for (std::size_t g = 0; g < groups.size(); ++g) {
      Group& G = work[g];
      std::vector<Points<2>> rings;
      Eigen::AlignedBox<double, 2> box;
      for (std::size_t c : groups[g]) {
        rings.push_back(frame_ring(S.contours[c]));
        for (Eigen::Index i = 0; i < rings.back().rows(); ++i) box.extend(rings.back().row(i).transpose());
      }
      // Real data cross themselves at a few places; a scribble that does so at hundreds stands for
      // no shape, and its thousands of pieces take seconds: refused, like the other limits.
      if (contour_crossings(rings, false, max_meetings + 1).size() > max_meetings)
        throw InputError(file, place(index, groups[g]),
                         fault(groups[g]) + " at more than " + std::to_string(max_meetings) +
                             " places: too tangled to repair (trace it again)");
      const double extent = box.isEmpty() ? 0.0 : box.sizes().maxCoeff();
      G.grid.cx = box.isEmpty() ? 0.0 : box.center()[0];
      G.grid.cy = box.isEmpty() ? 0.0 : box.center()[1];
      G.grid.q = std::max({tol / 16.0, extent / double(1 << 28), std::numeric_limits<double>::min()});
      for (std::size_t k = 0; k < groups[g].size(); ++k) {
        const Points<3>& P = S.contours[groups[g][k]];
        const std::vector<Eigen::Index> keep = distinct_point_rows<3>(P, tol);
        cl::Path path;
        for (std::size_t i = 0; i < keep.size(); ++i) {
          const cl::IntPoint p = G.grid.to_grid(rings[k](Eigen::Index(i), 0), rings[k](Eigen::Index(i), 1));
          path.push_back(p);
          G.original.emplace(std::make_pair(p.X, p.Y), Vec<3>(P.row(keep[i]).transpose()));
        }
        G.input.push_back(std::move(path));
      }
      clean(G.input);
      G.region = clip(cl::ctUnion, G.input, {}, cl::pftEvenOdd);
      clean(G.region);
      G.area = area_of(G.region) * G.grid.q * G.grid.q;
      if (!(G.area > 0.0))
        throw InputError(file, place(index, groups[g]),
                         fault(groups[g]) + " and the even-odd region is empty (no area): it cannot be repaired");
    }

    // Each try: the regions are made into contours, read as validate_sections reads them
    // (consecutive points closer than tol count once) beside the section's other contours; where
    // any of them meet, a cut (cut_around) is taken out of the region of the group(s) they belong
    // to, and again, at most 24 times. Then the next try, with cuts four times as wide.
    double cut = 4.0 * tol;
    std::size_t failed = 0;   // the group whose result met something, on the last try
    for (int attempt = 0; attempt < 3; ++attempt, cut *= 4.0) {
      std::vector<cl::Paths> regions(groups.size());
      for (std::size_t g = 0; g < groups.size(); ++g) regions[g] = work[g].region;
      for (int round = 0; round < 24; ++round) {
        std::vector<std::vector<Points<3>>> made(groups.size());
        std::vector<cl::Paths> kept(groups.size());
        std::vector<double> dropped(groups.size(), 0.0);   // the area of the slivers left out, grid units²
        for (std::size_t g = 0; g < groups.size(); ++g) {
          const Group& G = work[g];
          for (const cl::Path& path : regions[g]) {
            Points<3> ring(Eigen::Index(path.size()), 3);
            for (std::size_t i = 0; i < path.size(); ++i) {
              const auto it = G.original.find({path[i].X, path[i].Y});
              ring.row(Eigen::Index(i)) =
                  (it != G.original.end() ? it->second : to_3d(G.grid.to_frame(path[i]))).transpose();
            }
            if (distinct_point_rows<3>(ring, tol).size() < 3) {   // a sliver thinner than tol
              dropped[g] += std::abs(cl::Area(path));
              continue;
            }
            made[g].push_back(std::move(ring));
            kept[g].push_back(path);
          }
          if (made[g].empty())
            throw InputError(file, place(index, groups[g]),
                             fault(groups[g]) + " and the even-odd region is nowhere wider than the tolerance (" +
                                 fmt(tol) + "): it cannot be repaired");
        }
        std::vector<Points<2>> rings;
        std::vector<int> owner, ring_label;
        for (std::size_t c = 0; c < C; ++c)
          if (group_of[c] < 0) {
            rings.push_back(frame_ring(S.contours[c]));
            owner.push_back(-1);
            ring_label.push_back(S.label(c));
          }
        for (std::size_t g = 0; g < groups.size(); ++g)
          for (const auto& r : made[g]) {
            rings.push_back(frame_ring(r));
            owner.push_back(int(g));
            ring_label.push_back(S.label(groups[g].front()));
          }
        // Only contours of one label must not meet (contours of different labels may cross:
        // the label regions resolve that), and untouched ones did not meet before.
        std::vector<ContourCrossing> meets;
        std::map<int, std::vector<std::size_t>> by_label;
        for (std::size_t r = 0; r < rings.size(); ++r) by_label[ring_label[r]].push_back(r);
        for (const auto& [label, ids] : by_label) {
          std::vector<Points<2>> same;
          for (std::size_t r : ids) same.push_back(rings[r]);
          for (ContourCrossing m : contour_crossings(same, false, 4096)) {
            m.ring_a = ids[m.ring_a];
            m.ring_b = ids[m.ring_b];
            if (owner[m.ring_a] >= 0 || owner[m.ring_b] >= 0) meets.push_back(m);
          }
        }
        if (!meets.empty()) {
          std::vector<cl::Paths> cuts(groups.size());
          for (const ContourCrossing& m : meets) {
            const Points<2>& A = rings[m.ring_a];
            const Points<2>& B = rings[m.ring_b];
            const Vec<2> a0 = A.row(Eigen::Index(m.edge_a)).transpose();
            const Vec<2> a1 = A.row(Eigen::Index((m.edge_a + 1) % std::size_t(A.rows()))).transpose();
            const Vec<2> b0 = B.row(Eigen::Index(m.edge_b)).transpose();
            const Vec<2> b1 = B.row(Eigen::Index((m.edge_b + 1) % std::size_t(B.rows()))).transpose();
            const int ga = owner[m.ring_a], gb = owner[m.ring_b];   // not both -1: those did not meet before
            if (ga >= 0) cuts[std::size_t(ga)].push_back(cut_around(a0, a1, b0, b1, cut, work[std::size_t(ga)].grid));
            if (gb >= 0 && gb != ga)
              cuts[std::size_t(gb)].push_back(cut_around(a0, a1, b0, b1, cut, work[std::size_t(gb)].grid));
            failed = std::size_t(ga >= 0 ? ga : gb);
          }
          for (std::size_t g = 0; g < groups.size(); ++g)
            if (!cuts[g].empty()) {
              regions[g] = clip(cl::ctDifference, regions[g], cuts[g], cl::pftNonZero);
              clean(regions[g]);
            }
          continue;
        }

        std::vector<ContourRepair> out(groups.size());
        std::vector<Points<3>> contours;
        std::vector<int> labels;   // a group's contours share one label (validate_sections groups by label)
        for (std::size_t c = 0; c < C; ++c) {
          const int g = group_of[c];
          if (g < 0) {
            contours.push_back(S.contours[c]);
            labels.push_back(S.label(c));
          } else if (c == *std::min_element(groups[g].begin(), groups[g].end())) {
            labels.insert(labels.end(), made[g].size(), S.label(c));
            ContourRepair& R = out[std::size_t(g)];
            R.contours = groups[g];
            R.first = contours.size();
            R.count = made[g].size();
            R.area = work[g].area;
            // The cuts only take away (regions ⊆ the even-odd region), and leaving out a ring
            // flips the even-odd region on its inside: the symmetric difference is what the cuts
            // took plus the slivers left out (these are disjoint). (A Clipper XOR would say the
            // same, but slowly where thousands of pieces are left.)
            const double q = work[g].grid.q;
            R.changed = (std::max(0.0, area_of(work[g].region) - area_of(regions[g])) + dropped[g]) * q * q;
            for (auto& r : made[g]) contours.push_back(std::move(r));
          }
        }
        S.contours = std::move(contours);
        if (!S.labels.empty()) S.labels = std::move(labels);
        return out;
      }
    }
    throw InputError(file, place(index, groups[failed]),
                     fault(groups[failed]) +
                         "; the even-odd region could not be made into contours that do not meet (they come closer "
                         "than the tolerance, " + fmt(tol) + ", to each other or to another contour)");
  } catch (const cl::clipperException& e) {
    throw InputError(file, "section " + std::to_string(index),
                     std::string("the polygon library (Clipper) failed on its crossing contours: ") + e.what());
  }
}

}  // namespace xsr
