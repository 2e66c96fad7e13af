#include "xsr/sections/validate_sections.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <utility>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/sections/contour_crossings.h"
#include "xsr/sections/repair_contours.h"
#include "xsr/sections/surface_normals.h"

namespace xsr {
namespace {

std::string sec(std::size_t k) { return "section " + std::to_string(k); }
std::string con(std::size_t k, std::size_t c) { return sec(k) + ", contour " + std::to_string(c); }
std::string fmt(double x) {
  std::ostringstream ss;
  ss.precision(3);
  ss << x;
  return ss.str();
}

template <int D>
bool finite(const Vec<D>& v) {
  return v.allFinite();
}

// Every number finite and within max_coordinate; the contours span a length that rounding
// resolves at their position. Scales every normal (the sections' and their surface normals) to
// unit length.
template <int D>
void check_numbers(Sections<D>& s, const std::string& file) {
  const auto too_large = [](const Vec<D>& p) { return !(p.cwiseAbs().maxCoeff() <= max_coordinate); };
  const std::string limit = "exceeds the supported magnitude of 1e15 (rescale the input)";
  Box<D> extent;
  double largest = 0.0;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    Section<D>& S = s.sections[k];
    if (!finite<D>(S.origin)) throw InputError(file, sec(k), "the origin is not finite");
    if (too_large(S.origin)) throw InputError(file, sec(k), "the origin " + limit);
    if (!finite<D>(S.normal)) throw InputError(file, sec(k), "the normal is not finite");
    // Scaled to unit length here, once: normalized() squares the components, which overflows
    // for a normal of 1e300 and underflows for 1e-300; stableNorm does not.
    if (!(S.normal.stableNorm() > 0)) throw InputError(file, sec(k), "the normal is zero");
    S.normal /= S.normal.stableNorm();
    if (!S.labels.empty() && S.labels.size() != S.contours.size())
      throw InputError(file, sec(k), std::to_string(S.labels.size()) + " labels for " +
                                         std::to_string(S.contours.size()) + " contours (one each, or none)");
    for (std::size_t c = 0; c < S.labels.size(); ++c)
      if (S.labels[c] < 0 || S.labels[c] > max_label)
        throw InputError(file, con(k, c), "label " + std::to_string(S.labels[c]) + " is out of range (0 to " +
                                              std::to_string(max_label) + ")");
    if (!S.surface_normals.empty() && S.surface_normals.size() != S.contours.size())
      throw InputError(file, sec(k), std::to_string(S.surface_normals.size()) + " lists of surface normals for " +
                                         std::to_string(S.contours.size()) + " contours (one each, or none)");
    for (std::size_t c = 0; c < S.contours.size(); ++c) {
      const Points<D>& P = S.contours[c];
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Vec<D> p = P.row(i).transpose();
        if (!finite<D>(p)) throw InputError(file, con(k, c), "point " + std::to_string(i) + " is not finite");
        if (too_large(p)) throw InputError(file, con(k, c), "point " + std::to_string(i) + " " + limit);
        extent.extend(p);
        largest = std::max(largest, p.cwiseAbs().maxCoeff());
      }
      if (S.surface_normals.empty()) continue;
      Points<D>& G = S.surface_normals[c];
      if (G.rows() != P.rows() || G.cols() != D)
        throw InputError(file, con(k, c), std::to_string(G.rows()) + " surface normals for " + std::to_string(P.rows()) +
                                              " points (one each)");
      for (Eigen::Index i = 0; i < G.rows(); ++i) {
        const Vec<D> n = G.row(i).transpose();
        if (!finite<D>(n)) throw InputError(file, con(k, c), "the normal at point " + std::to_string(i) + " is not finite");
        if (!(n.stableNorm() > 0)) throw InputError(file, con(k, c), "the normal at point " + std::to_string(i) + " is zero");
        G.row(i) /= n.stableNorm();
      }
    }
  }
  if (s.domain) {
    if (!s.domain->min().allFinite() || !s.domain->max().allFinite())
      throw InputError(file, "domain", "the domain is not finite");
    if (too_large(s.domain->min()) || too_large(s.domain->max())) throw InputError(file, "domain", "a corner " + limit);
    if (s.domain->isEmpty()) throw InputError(file, "domain", "the domain is empty (min exceeds max)");
  }
  // Tolerances are relative to the domain's size; below these bounds they fall under the
  // coordinates' rounding (1e-12 of the largest) or squared lengths underflow (1e-100). 2D:
  // Boost.Geometry, which holds the polygons, compares coordinates below 1 with an absolute
  // tolerance (2e-16), so there the span must also reach 1e-12 itself.
  // (A span of 0 is left to the per-contour checks, which name the contour.)
  const double span = extent.isEmpty() ? 0.0 : extent.diagonal().stableNorm();
  const double least = D == 2 ? 1e-12 * std::max(1.0, largest) : std::max(1e-100, 1e-12 * largest);
  if (span > 0.0 && !(span >= least)) {
    std::ostringstream m;
    m << "the contours span only " << span << " at coordinates up to " << largest << "; xsr needs a span of at least "
      << (D == 2 ? "1e-12 (2D: the polygons' library compares coordinates below 1 absolutely)"
                 : "1e-100")
      << " and 1e-12 of the largest coordinate (rescale or recentre the input)";
    throw InputError(file, "", m.str());
  }
}

// A contour given twice on one hyperplane (the same points within tol, from any start, in
// either direction; a hand-traced file exported twice) is dropped: as given, the even-odd region
// of a contour and its copy is empty, which no one means. A copy with another label is an
// InputError (which material is it?). One warning per section.
template <int D>
void drop_repeated_contours(Section<D>& S, std::size_t k, const std::string& file, double tol, const WarningCallback& warn) {
  std::vector<Points<D>> rings;
  for (const Points<D>& P : S.contours) {
    if constexpr (D == 2) rings.push_back(P);
    else rings.push_back(without_repeated_points<3>(P, tol));
  }
  // Same points within tol, from any start, in either direction (the boxes agree already).
  auto same = [&](const Points<D>& A, const Points<D>& B) {
    const Eigen::Index n = A.rows();
    for (Eigen::Index j = 0; j < n; ++j) {
      if ((B.row(j) - A.row(0)).norm() > tol) continue;
      for (int dir : {1, -1}) {
        Eigen::Index i = 1;
        while (i < n && (B.row(((j + dir * i) % n + n) % n) - A.row(i)).norm() <= tol) ++i;
        if (i == n) return true;
      }
    }
    return false;
  };
  // Candidates: as many points and boxes within tol, found along the boxes' lower x in order
  // (a section of thousands of contours, most pairs far apart).
  const std::size_t C = rings.size();
  std::vector<Vec<D>> lo(C), hi(C);
  std::vector<std::size_t> by_x;
  for (std::size_t c = 0; c < C; ++c) {
    if (rings[c].rows() == 0) continue;
    lo[c] = rings[c].colwise().minCoeff().transpose();
    hi[c] = rings[c].colwise().maxCoeff().transpose();
    by_x.push_back(c);
  }
  std::sort(by_x.begin(), by_x.end(), [&](std::size_t a, std::size_t b) { return lo[a][0] < lo[b][0]; });
  std::vector<std::pair<std::size_t, std::size_t>> candidates;   // (later, earlier)
  for (std::size_t p = 0; p < by_x.size(); ++p)
    for (std::size_t q = p + 1; q < by_x.size() && lo[by_x[q]][0] - lo[by_x[p]][0] <= tol; ++q) {
      const std::size_t a = std::min(by_x[p], by_x[q]), b = std::max(by_x[p], by_x[q]);
      if (rings[a].rows() == rings[b].rows() && (lo[a] - lo[b]).cwiseAbs().maxCoeff() <= tol &&
          (hi[a] - hi[b]).cwiseAbs().maxCoeff() <= tol)
        candidates.push_back({b, a});
    }
  std::sort(candidates.begin(), candidates.end());
  std::vector<std::pair<std::size_t, std::size_t>> copies;   // (copy, the contour it repeats)
  std::vector<char> dropped(C, 0);
  for (const auto& [b, a] : candidates) {   // each copy repeats the first contour it matches
    if (dropped[b] || dropped[a] || !same(rings[a], rings[b])) continue;
    if (S.label(a) != S.label(b))
      throw InputError(file, sec(k), "contours " + std::to_string(a) + " and " + std::to_string(b) +
                                         " are the same polygon with different labels (" + std::to_string(S.label(a)) +
                                         " and " + std::to_string(S.label(b)) + "): which material is it?");
    dropped[b] = 1;
    copies.push_back({b, a});
  }
  if (copies.empty()) return;
  std::ostringstream m;
  if (!file.empty()) m << file << ": ";
  m << sec(k) << ": contour " << copies[0].first << " repeats contour " << copies[0].second;
  if (copies.size() > 1) m << " (and " << copies.size() - 1 << " more contours repeat earlier ones)";
  m << ", the same points: dropped (a contour and its copy would bound no region); later messages count the contours without "
    << (copies.size() > 1 ? "them" : "it");
  for (std::size_t c = S.contours.size(); c-- > 0;) {
    if (!dropped[c]) continue;
    S.contours.erase(S.contours.begin() + std::ptrdiff_t(c));
    if (!S.labels.empty()) S.labels.erase(S.labels.begin() + std::ptrdiff_t(c));
    if (c < S.surface_normals.size()) S.surface_normals.erase(S.surface_normals.begin() + std::ptrdiff_t(c));
  }
  warn(m.str());
}

// Intervals on one line: ends on the line, non-zero length, pairwise disjoint.
void check_section(const Section<2>& S, std::size_t k, const std::string& file, double tol) {
  const Vec<2> n = S.normal.normalized();
  const Vec<2> t(-n[1], n[0]);
  struct Interval { double lo, hi; std::size_t c; };
  std::vector<Interval> iv;
  for (std::size_t c = 0; c < S.contours.size(); ++c) {
    const Points<2>& P = S.contours[c];
    if (P.rows() != 2)
      throw InputError(file, con(k, c), "a 2D contour is one interval: exactly 2 points, not " + std::to_string(P.rows()));
    for (int e = 0; e < 2; ++e) {
      const double off = std::abs(n.dot(P.row(e).transpose() - S.origin));
      if (off > tol)
        throw InputError(file, con(k, c), "end " + std::to_string(e) + " is off the line by " + fmt(off) +
                                              " (tolerance " + fmt(tol) + ")");
    }
    const double a = t.dot(P.row(0).transpose() - S.origin), b = t.dot(P.row(1).transpose() - S.origin);
    if (std::abs(b - a) <= tol) throw InputError(file, con(k, c), "the interval has zero length");
    iv.push_back({std::min(a, b), std::max(a, b), c});
  }
  std::sort(iv.begin(), iv.end(), [](const Interval& x, const Interval& y) { return x.lo < y.lo; });
  // Intervals of different labels may share an end (touching materials), nothing more.
  for (std::size_t i = 1, last = 0; i < iv.size(); ++i) {
    const bool touch = S.label(iv[i].c) != S.label(iv[last].c) && iv[i].lo >= iv[last].hi - tol;
    if (iv[i].lo <= iv[last].hi + tol && !touch) {
      const std::size_t a = std::min(iv[i].c, iv[last].c), b = std::max(iv[i].c, iv[last].c);
      throw InputError(file, sec(k), "contours " + std::to_string(a) + " and " + std::to_string(b) +
                                         (S.label(a) == S.label(b)
                                              ? " overlap or touch (the intervals of a line must be disjoint)"
                                              : " overlap (intervals of different labels may share an end, no more)"));
    }
    if (iv[i].hi > iv[last].hi) last = i;
  }
}

// A section's contours in its plane's 2D frame, each without consecutive points closer than
// tol, and for each ring point the contour row it comes from. Checks that every point lies on
// the plane and that every contour keeps at least 3 distinct points.
struct PlaneRings {
  std::vector<Points<2>> rings;
  std::vector<std::vector<Eigen::Index>> source;
};
// Contours with repeated consecutive points, for one warning: those that only end with their
// first point again (a common way to close a polygon, harmless) apart from the others.
struct Repeats {
  std::size_t closing = 0, other = 0;
  std::string first_closing, first_other;
};
PlaneRings plane_rings(const Section<3>& S, std::size_t k, const std::string& file, double tol, Repeats& repeats) {
  const Vec<3> n = S.normal.normalized();
  Vec<3> u, v;
  plane_frame(n, u, v);
  PlaneRings R;
  R.rings.resize(S.contours.size());
  R.source.resize(S.contours.size());
  for (std::size_t c = 0; c < S.contours.size(); ++c) {
    const Points<3>& P = S.contours[c];
    for (Eigen::Index i = 0; i < P.rows(); ++i) {
      const Vec<3> p = P.row(i).transpose();
      const double off = std::abs(n.dot(p - S.origin));
      if (off > tol)
        throw InputError(file, con(k, c), "point " + std::to_string(i) + " is off the plane by " + fmt(off) +
                                              " (tolerance " + fmt(tol) + ")");
    }
    // Drop consecutive points closer than tol (also across the wrap-around).
    std::vector<Eigen::Index> keep = distinct_point_rows<3>(P, tol);
    if (keep.size() < 3)
      throw InputError(file, con(k, c), "has fewer than 3 distinct points (" + std::to_string(keep.size()) + ")");
    if (Eigen::Index(keep.size()) < P.rows()) {
      const bool closing = Eigen::Index(keep.size()) + 1 == P.rows() && keep.back() + 2 == P.rows() &&
                           (P.row(P.rows() - 1) - P.row(0)).norm() <= tol;
      if (closing && repeats.closing++ == 0) repeats.first_closing = con(k, c);
      if (!closing && repeats.other++ == 0) repeats.first_other = con(k, c);
    }
    R.rings[c].resize(Eigen::Index(keep.size()), 2);
    for (std::size_t i = 0; i < keep.size(); ++i) {
      const Vec<3> p = P.row(keep[i]).transpose();
      R.rings[c].row(Eigen::Index(i)) << p.dot(u), p.dot(v);
    }
    R.source[c] = std::move(keep);
  }
  return R;
}

// contour_crossings among the rings of each label apart (contours of different labels may
// touch: label_regions reads how they lie), indices into all rings.
std::vector<ContourCrossing> same_label_crossings(const Section<3>& S, const std::vector<Points<2>>& rings,
                                                  std::size_t limit = std::numeric_limits<std::size_t>::max()) {
  if (S.labels.empty()) return contour_crossings(rings, true, limit);
  std::vector<int> labels(S.labels);
  std::sort(labels.begin(), labels.end());
  labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
  std::vector<ContourCrossing> out;
  for (int l : labels) {
    std::vector<std::size_t> index;
    std::vector<Points<2>> sub;
    for (std::size_t c = 0; c < rings.size(); ++c)
      if (S.label(c) == l) {
        index.push_back(c);
        sub.push_back(rings[c]);
      }
    for (ContourCrossing m : contour_crossings(sub, true, limit - out.size())) {
      m.ring_a = index[m.ring_a];
      m.ring_b = index[m.ring_b];
      out.push_back(m);
    }
    if (out.size() >= limit) break;
  }
  return out;
}

// Contours on one plane: on the plane, >= 3 distinct points, each simple and all mutually
// disjoint. Contours that cross or touch (themselves or each other) are resolved to their
// even-odd region by repair_contours, with a warning for each group resolved together.
void check_section(Section<3>& S, std::size_t k, const std::string& file, double tol, Repeats& repeats,
                   const WarningCallback& warn) {
  const PlaneRings R = plane_rings(S, k, file, tol, repeats);
  const std::vector<ContourCrossing> meets = same_label_crossings(S, R.rings);
  if (meets.empty()) return;

  // Groups: the contours that meet, joined transitively (union-find); the first place where each
  // contour meets itself, for the warning.
  const std::size_t C = S.contours.size();
  std::vector<std::size_t> parent(C);
  for (std::size_t c = 0; c < C; ++c) parent[c] = c;
  const auto root = [&](std::size_t c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  std::vector<char> involved(C, 0);
  std::vector<std::string> self(C);
  for (const ContourCrossing& m : meets) {
    involved[m.ring_a] = involved[m.ring_b] = 1;
    if (m.ring_a == m.ring_b) {
      if (self[m.ring_a].empty())
        self[m.ring_a] = "edges from points " + std::to_string(R.source[m.ring_a][m.edge_a]) + " and " +
                         std::to_string(R.source[m.ring_a][m.edge_b]);
    } else {
      parent[root(m.ring_a)] = root(m.ring_b);
    }
  }
  std::vector<std::vector<std::size_t>> groups;
  std::vector<std::size_t> group_at(C, C);
  for (std::size_t c = 0; c < C; ++c) {
    if (!involved[c]) continue;
    const std::size_t r = root(c);
    if (group_at[r] == C) {
      group_at[r] = groups.size();
      groups.emplace_back();
    }
    groups[group_at[r]].push_back(c);
  }

  const Section<3> before = S;
  const std::vector<ContourRepair> repairs = repair_contours(S, groups, tol, file, k);
  carry_surface_normals(before, S);
  for (const ContourRepair& rep : repairs) {
    std::ostringstream m;
    if (!file.empty()) m << file << ": ";
    m << sec(k) << ", ";
    if (rep.contours.size() == 1) {
      m << "contour " << rep.contours[0] << " crosses or touches itself (" << self[rep.contours[0]] << ")";
    } else {
      m << "contours ";
      for (std::size_t i = 0; i < rep.contours.size(); ++i)
        m << (i == 0 ? "" : i + 1 == rep.contours.size() ? " and " : ", ") << rep.contours[i];
      m << " cross or touch";
      for (std::size_t c : rep.contours)
        if (!self[c].empty()) m << " (contour " << c << " also itself: " << self[c] << ")";
    }
    m << ": resolved to the even-odd region, " << rep.count << " simple contour(s) (now contour"
      << (rep.count == 1 ? " " + std::to_string(rep.first)
                         : "s " + std::to_string(rep.first) + " to " + std::to_string(rep.first + rep.count - 1))
      << "); area " << fmt(rep.area) << ", the area changed by " << fmt(rep.changed) << " (a fraction "
      << fmt(rep.changed / rep.area) << ")";
    warn(m.str());
  }
  // repair_contours checked its result the way these checks read it; nothing unchecked goes on.
  Repeats again;
  const PlaneRings after = plane_rings(S, k, file, tol, again);
  if (!same_label_crossings(S, after.rings, 1).empty())
    throw InputError(file, sec(k), "its crossing contours could not be resolved into contours that do not meet");
}

}  // namespace

// Same hyperplane within the domain: the two signed distances agree (up to sign) at every
// corner of the domain, hence everywhere inside it.
template <int D>
bool same_hyperplane(const Section<D>& a, const Section<D>& b, const Box<D>& dom, double tol) {
  const Vec<D> na = a.normal.normalized(), nb = b.normal.normalized();
  const double dot = na.dot(nb);
  if (std::abs(dot) < 0.5) return false;
  const double sign = dot > 0 ? 1.0 : -1.0;
  for (int m = 0; m < (1 << D); ++m) {
    Vec<D> c;
    for (int k = 0; k < D; ++k) c[k] = (m >> k & 1) ? dom.max()[k] : dom.min()[k];
    if (std::abs(na.dot(c - a.origin) - sign * nb.dot(c - b.origin)) > tol) return false;
  }
  return true;
}

namespace {

// The distance from p to the segment [a, b].
template <int D>
double point_segment_distance(const Vec<D>& p, const Vec<D>& a, const Vec<D>& b) {
  const Vec<D> ab = b - a;
  const double L = ab.squaredNorm();
  const double t = L > 0.0 ? std::clamp((p - a).dot(ab) / L, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

template <int D>
using Segments = std::vector<std::pair<Vec<D>, Vec<D>>>;

// A section's contours as the segments of closed polylines (a 2D interval: its segment, twice).
template <int D>
Segments<D> contour_segments(const Section<D>& s) {
  Segments<D> out;
  for (const auto& c : s.contours)
    for (Eigen::Index i = 0, m = c.rows(); i < m; ++i)
      out.emplace_back(c.row(i).transpose(), c.row((i + 1) % m).transpose());
  return out;
}

// The directed Hausdorff distance from the polylines A to the polylines B, point to segment: the
// largest distance from a point of A to the nearest segment of B, over A's vertices and points
// along its segments at most `step` apart, so that it is within step / 2 of the exact value (the
// distance to B changes no faster than the point moves). A point nearer to B than the largest
// distance so far cannot raise it, so the search over B stops there; it starts at the segment
// nearest to the previous point, which is where a sampling of the same curve finds it.
template <int D>
double directed_hausdorff(const Segments<D>& A, const Segments<D>& B, double step) {
  if (A.empty()) return 0.0;
  if (B.empty()) return std::numeric_limits<double>::infinity();
  double worst = 0.0;
  std::size_t hint = 0;
  for (const auto& [a, b] : A) {
    const double pieces = std::ceil((b - a).norm() / step);
    const long m = pieces >= 1.0 ? long(pieces) : 1L;   // step bounds the total, see below
    for (long i = 0; i < m; ++i) {   // a up to b exclusive: b starts the ring's next segment
      const Vec<D> p = a + (double(i) / double(m)) * (b - a);
      double best = std::numeric_limits<double>::infinity();
      const std::size_t start = hint;
      for (std::size_t t = 0; t < B.size(); ++t) {
        const std::size_t j = (start + t) % B.size();
        const double d = point_segment_distance<D>(p, B[j].first, B[j].second);
        if (d < best) {
          best = d;
          hint = j;
          if (best <= worst) break;
        }
      }
      worst = std::max(worst, best);
    }
  }
  return worst;
}

// The symmetric Hausdorff distance between the contours of two sections, sampled at step
// (raised so that neither side takes more than 200 000 points).
template <int D>
double contour_gap(const Section<D>& a, const Section<D>& b, double step) {
  const Segments<D> A = contour_segments(a), B = contour_segments(b);
  double length = 0.0;
  for (const auto* S : {&A, &B}) {
    double sum = 0.0;
    for (const auto& [p, q] : *S) sum += (q - p).norm();
    length = std::max(length, sum);
  }
  step = std::max({step, length / 2e5, std::numeric_limits<double>::min()});
  return std::max(directed_hausdorff<D>(A, B, step), directed_hausdorff<D>(B, A, step));
}

}  // namespace

template <int D>
void validate_sections(Sections<D>& s, const std::string& file, const Options& options, const WarningCallback& warn) {
  if (s.sections.empty()) throw InputError(file, "", "no sections");
  check_numbers(s, file);
  const Box<D> dom = s.domain ? *s.domain : default_domain(s);
  const double tol = options.plane_tolerance * dom.diagonal().norm();
  if (s.domain) {   // a user domain must have volume and hold every contour
    for (int a = 0; a < D; ++a)
      if (!(dom.max()[a] > dom.min()[a]))
        throw InputError(file, "domain", "has no extent along axis " + std::to_string(a));
    for (std::size_t k = 0; k < s.sections.size(); ++k)
      for (std::size_t c = 0; c < s.sections[k].contours.size(); ++c) {
        const Points<D>& P = s.sections[k].contours[c];
        for (Eigen::Index i = 0; i < P.rows(); ++i) {
          const Vec<D> p = P.row(i).transpose();
          if ((p - dom.min()).minCoeff() < -tol || (dom.max() - p).minCoeff() < -tol)
            throw InputError(file, con(k, c), "point " + std::to_string(i) + " lies outside the domain");
        }
      }
  }

  Repeats repeats;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    drop_repeated_contours<D>(s.sections[k], k, file, tol, warn);
    if constexpr (D == 2) check_section(s.sections[k], k, file, tol);
    else check_section(s.sections[k], k, file, tol, repeats, warn);
  }
  const std::string in = file.empty() ? std::string() : file + ": ";
  const auto more = [](std::size_t n) { return n > 1 ? " and " + std::to_string(n - 1) + " more contours" : std::string(); };
  if (repeats.other)
    warn(in + repeats.first_other + more(repeats.other) +
         " repeat consecutive points (closer than the tolerance); they count once");
  if (repeats.closing)
    warn(in + repeats.first_closing + more(repeats.closing) +
         " end with their first point again; a contour is closed without it, so it counts once");

  for (std::size_t i = 0; i < s.sections.size(); ++i)
    for (std::size_t j = i + 1; j < s.sections.size(); ++j)
      if (same_hyperplane(s.sections[i], s.sections[j], dom, tol))
        throw InputError(file, "sections " + std::to_string(i) + " and " + std::to_string(j),
                         "both lie on the same " + std::string(D == 2 ? "line" : "plane") +
                             "; duplicate sections are not supported (merge them or remove one)");
  check_surface_normals(s, file, tol, warn);
  // Valid, but almost always a wrong file or filter: every hyperplane misses the shape, or one
  // alone meets it and nothing but the domain says how far the shape reaches across it.
  const std::string where = file.empty() ? std::string() : file + ": ";
  const char* hyperplane = D == 2 ? "line" : "plane";
  const auto holding = std::count_if(s.sections.begin(), s.sections.end(), [](const Section<D>& sec) { return !sec.contours.empty(); });
  const bool inside = std::any_of(s.sections.begin(), s.sections.end(), [](const Section<D>& sec) {
    for (std::size_t c = 0; c < sec.contours.size(); ++c)
      if (sec.label(c) != 0) return true;
    return false;
  });
  if (holding == 0)
    warn(where + "no section has a contour: the shape misses every " + hyperplane + ", so the reconstruction is empty");
  else if (!inside)
    warn(where + "every contour has label 0 (the outside: a hole in the label around it), so nothing is inside and the reconstruction is empty");
  else if (holding == 1 && !s.domain)
    warn(where + "one section alone has contours: nothing says how far the shape reaches across its " + hyperplane +
         " but the domain (domain_scale, or a domain given with the sections, sets it)");
}

template <int D>
int merge_duplicate_sections(Sections<D>& s, const std::string& file, const Options& options, const WarningCallback& warn) {
  if (s.sections.empty()) return 0;
  check_numbers(s, file);
  const Box<D> dom = s.domain ? *s.domain : default_domain(s);
  const double tol = options.plane_tolerance * dom.diagonal().norm();
  // Two samplings of one curve differ by the sagitta of their chords; the reconstruction sees the
  // contours through face meshes of spacing h (Options::spacing, else default_face_spacing on the
  // domain the reconstruction will use), and a difference under h / 4 stays below what they
  // resolve. Contours further apart than that are different data, not a different sampling.
  const Box<D> face_dom = s.domain ? *s.domain : default_domain(s, options.domain_scale);
  const double spacing = options.spacing > 0.0 ? options.spacing : default_face_spacing<D>(s, face_dom);
  const double same_curves = std::max(0.25 * spacing, tol);
  const std::string what = D == 2 ? "line" : "plane";
  std::vector<std::size_t> index(s.sections.size());   // position in the file
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  int merged = 0;
  for (std::size_t i = 0; i < s.sections.size(); ++i)
    for (std::size_t j = i + 1; j < s.sections.size();) {
      if (!same_hyperplane(s.sections[i], s.sections[j], dom, tol)) { ++j; continue; }
      const Section<D>& a = s.sections[i];
      const Section<D>& b = s.sections[j];
      const std::string both = "sections " + std::to_string(index[i]) + " and " + std::to_string(index[j]);
      const double gap = contour_gap<D>(a, b, same_curves / 8.0);
      std::vector<int> la, lb;   // the labels, as sets of contours in any order
      for (std::size_t c = 0; c < a.contours.size(); ++c) la.push_back(a.label(c));
      for (std::size_t c = 0; c < b.contours.size(); ++c) lb.push_back(b.label(c));
      std::sort(la.begin(), la.end());
      std::sort(lb.begin(), lb.end());
      if (a.contours.size() == b.contours.size() && la != lb)
        throw InputError(file, both, "lie on the same " + what + " with the same number of contours but other labels");
      if (a.contours.size() != b.contours.size() || !(gap <= same_curves)) {
        std::ostringstream m;
        m << "lie on the same " << what << " but their contours differ: ";
        if (a.contours.size() != b.contours.size())
          m << a.contours.size() << " against " << b.contours.size() << " contours, ";
        m << "the largest gap between them is " << fmt(gap) << " (they merge within a quarter of the face-mesh spacing, "
          << fmt(same_curves) << ")";
        throw InputError(file, both, m.str());
      }
      std::ostringstream m;
      if (!file.empty()) m << file << ": ";
      m << both << " lie on the same " << what;
      if (gap <= tol)
        m << " with the same contours: merged into one";
      else
        m << " and their contours describe the same curves (the largest gap between them is " << fmt(gap)
          << ", within a quarter of the face-mesh spacing, " << fmt(same_curves) << "): merged into one, section "
          << index[i] << " kept";
      warn(m.str());
      s.sections.erase(s.sections.begin() + std::ptrdiff_t(j));
      index.erase(index.begin() + std::ptrdiff_t(j));
      ++merged;
    }
  return merged;
}

template void validate_sections<2>(Sections<2>&, const std::string&, const Options&, const WarningCallback&);
template void validate_sections<3>(Sections<3>&, const std::string&, const Options&, const WarningCallback&);
template int merge_duplicate_sections<2>(Sections<2>&, const std::string&, const Options&, const WarningCallback&);
template int merge_duplicate_sections<3>(Sections<3>&, const std::string&, const Options&, const WarningCallback&);

}  // namespace xsr
