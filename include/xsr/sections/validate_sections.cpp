#include "xsr/sections/validate_sections.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <sstream>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"

namespace xsr {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;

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
// resolves at their position.
template <int D>
void check_numbers(const Sections<D>& s, const std::string& file) {
  const auto too_large = [](const Vec<D>& p) { return !(p.cwiseAbs().maxCoeff() <= max_coordinate); };
  const std::string limit = "exceeds the supported magnitude of 1e15 (rescale the input)";
  Box<D> extent;
  double largest = 0.0;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<D>& S = s.sections[k];
    if (!finite<D>(S.origin)) throw InputError(file, sec(k), "the origin is not finite");
    if (too_large(S.origin)) throw InputError(file, sec(k), "the origin " + limit);
    if (!finite<D>(S.normal)) throw InputError(file, sec(k), "the normal is not finite");
    if (!(S.normal.norm() > 0)) throw InputError(file, sec(k), "the normal is zero");
    for (std::size_t c = 0; c < S.contours.size(); ++c) {
      const Points<D>& P = S.contours[c];
      for (Eigen::Index i = 0; i < P.rows(); ++i) {
        const Vec<D> p = P.row(i).transpose();
        if (!finite<D>(p)) throw InputError(file, con(k, c), "point " + std::to_string(i) + " is not finite");
        if (too_large(p)) throw InputError(file, con(k, c), "point " + std::to_string(i) + " " + limit);
        extent.extend(p);
        largest = std::max(largest, p.cwiseAbs().maxCoeff());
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
  // coordinates' rounding (1e-12 of the largest) or squared lengths underflow (1e-100).
  // (A span of 0 is left to the per-contour checks, which name the contour.)
  const double span = extent.isEmpty() ? 0.0 : extent.diagonal().stableNorm();
  if (span > 0.0 && !(span >= std::max(1e-100, 1e-12 * largest))) {
    std::ostringstream m;
    m << "the contours span only " << span << " at coordinates up to " << largest
      << "; xsr needs a span of at least 1e-100 and 1e-12 of the largest coordinate (rescale or recentre the input)";
    throw InputError(file, "", m.str());
  }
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
  for (std::size_t i = 1, last = 0; i < iv.size(); ++i) {
    if (iv[i].lo <= iv[last].hi + tol) {
      const std::size_t a = std::min(iv[i].c, iv[last].c), b = std::max(iv[i].c, iv[last].c);
      throw InputError(file, sec(k), "contours " + std::to_string(a) + " and " + std::to_string(b) +
                                         " overlap or touch (the intervals of a line must be disjoint)");
    }
    if (iv[i].hi > iv[last].hi) last = i;
  }
}

// One edge of a contour in the plane's 2D frame.
struct Edge {
  std::size_t contour;
  std::size_t index;   // position in the contour's de-duplicated ring
  K::Segment_2 seg;
  int x0, y0, x1, y1;  // cells covered by its bounding box
};

// Rings on one plane: on the plane, >= 3 distinct points, simple, mutually disjoint.
void check_section(const Section<3>& S, std::size_t k, const std::string& file, double tol, std::size_t& repeats,
                   std::string& first_repeat) {
  const Vec<3> n = S.normal.normalized();
  Vec<3> u, v;
  plane_frame(n, u, v);

  std::vector<std::vector<K::Point_2>> rings(S.contours.size());
  std::vector<std::vector<Eigen::Index>> source(S.contours.size());   // ring point -> contour row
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
      if (repeats++ == 0) first_repeat = con(k, c);
    }
    for (Eigen::Index i : keep) {
      const Vec<3> p = P.row(i).transpose();
      rings[c].emplace_back(p.dot(u), p.dot(v));
    }
    source[c] = std::move(keep);
  }

  // Candidate edge pairs from a uniform grid over the section, each pair tested once: in the
  // first cell (lowest x, then y) that both edges' boxes cover.
  std::vector<Edge> edges;
  CGAL::Bbox_2 box;
  for (const auto& r : rings)
    for (const auto& p : r) box += p.bbox();
  std::size_t total = 0;
  for (const auto& r : rings) total += r.size();
  if (total == 0) return;
  const int G = std::clamp(int(std::sqrt(double(total))), 1, 256);
  const double w = std::max(box.xmax() - box.xmin(), 1e-300), h = std::max(box.ymax() - box.ymin(), 1e-300);
  auto cell = [&](double x, double lo, double ext) { return std::clamp(int((x - lo) / ext * G), 0, G - 1); };
  for (std::size_t c = 0; c < rings.size(); ++c) {
    const auto& r = rings[c];
    for (std::size_t i = 0; i < r.size(); ++i) {
      K::Segment_2 s(r[i], r[(i + 1) % r.size()]);
      const auto b = s.bbox();
      edges.push_back({c, i, s, cell(b.xmin(), box.xmin(), w), cell(b.ymin(), box.ymin(), h),
                       cell(b.xmax(), box.xmin(), w), cell(b.ymax(), box.ymin(), h)});
    }
  }
  std::vector<std::vector<std::size_t>> grid(std::size_t(G) * G);
  for (std::size_t e = 0; e < edges.size(); ++e)
    for (int y = edges[e].y0; y <= edges[e].y1; ++y)
      for (int x = edges[e].x0; x <= edges[e].x1; ++x) grid[std::size_t(y) * G + x].push_back(e);

  for (int y = 0; y < G; ++y)
    for (int x = 0; x < G; ++x) {
      const auto& in = grid[std::size_t(y) * G + x];
      for (std::size_t ia = 0; ia < in.size(); ++ia)
        for (std::size_t ib = ia + 1; ib < in.size(); ++ib) {
          const Edge& a = edges[in[ia]];
          const Edge& b = edges[in[ib]];
          if (std::max(a.x0, b.x0) != x || std::max(a.y0, b.y0) != y) continue;
          if (a.contour != b.contour) {
            if (CGAL::do_intersect(a.seg, b.seg))
              throw InputError(file, sec(k), "contours " + std::to_string(std::min(a.contour, b.contour)) + " and " +
                                                 std::to_string(std::max(a.contour, b.contour)) + " cross or touch");
            continue;
          }
          const auto& r = rings[a.contour];
          const std::size_t m = r.size();
          // Edges sharing a vertex meet there; they overlap only if they fold back on a line.
          bool bad;
          if ((a.index + 1) % m == b.index || (b.index + 1) % m == a.index) {
            const Edge& first = (a.index + 1) % m == b.index ? a : b;
            const Edge& second = &first == &a ? b : a;
            const auto& p = first.seg.source();
            const auto& q = first.seg.target();
            const auto& s = second.seg.target();
            bad = CGAL::collinear(p, q, s) && (q - p) * (s - q) < 0;
          } else {
            bad = CGAL::do_intersect(a.seg, b.seg);
          }
          if (bad) {
            const auto& src = source[a.contour];
            throw InputError(file, con(k, a.contour),
                             "the contour intersects itself (edges starting at points " +
                                 std::to_string(src[std::min(a.index, b.index)]) + " and " +
                                 std::to_string(src[std::max(a.index, b.index)]) + ")");
          }
        }
    }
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

// Every point of each contour lies within tol of a point of the other one.
template <int D>
bool same_point_set(const Points<D>& p, const Points<D>& q, double tol) {
  for (int i = 0; i < p.rows(); ++i) {
    bool found = false;
    for (int j = 0; j < q.rows() && !found; ++j) found = (p.row(i) - q.row(j)).norm() <= tol;
    if (!found) return false;
  }
  return true;
}

// The same contours, in any order, starting point or direction.
template <int D>
bool same_contours(const Section<D>& a, const Section<D>& b, double tol) {
  if (a.contours.size() != b.contours.size()) return false;
  std::vector<bool> used(b.contours.size(), false);
  for (const auto& c : a.contours) {
    bool found = false;
    for (std::size_t j = 0; j < b.contours.size() && !found; ++j)
      if (!used[j] && same_point_set<D>(c, b.contours[j], tol) && same_point_set<D>(b.contours[j], c, tol))
        found = used[j] = true;
    if (!found) return false;
  }
  return true;
}

template <int D>
void validate_sections(const Sections<D>& s, const std::string& file, const Options& options, const WarningCallback& warn) {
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

  std::size_t repeats = 0;
  std::string first_repeat;
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    if constexpr (D == 2) check_section(s.sections[k], k, file, tol);
    else check_section(s.sections[k], k, file, tol, repeats, first_repeat);
  }
  if (repeats)
    warn((file.empty() ? std::string() : file + ": ") + first_repeat +
         (repeats > 1 ? " and " + std::to_string(repeats - 1) + " more contours" : std::string()) +
         " repeat consecutive points (closer than the tolerance); they count once");

  for (std::size_t i = 0; i < s.sections.size(); ++i)
    for (std::size_t j = i + 1; j < s.sections.size(); ++j)
      if (same_hyperplane(s.sections[i], s.sections[j], dom, tol))
        throw InputError(file, "sections " + std::to_string(i) + " and " + std::to_string(j),
                         "both lie on the same " + std::string(D == 2 ? "line" : "plane") +
                             "; duplicate sections are not supported (merge them or remove one)");
}

template <int D>
int merge_duplicate_sections(Sections<D>& s, const std::string& file, const Options& options, const WarningCallback& warn) {
  if (s.sections.empty()) return 0;
  check_numbers(s, file);
  const Box<D> dom = s.domain ? *s.domain : default_domain(s);
  const double tol = options.plane_tolerance * dom.diagonal().norm();
  std::vector<std::size_t> index(s.sections.size());   // position in the file
  for (std::size_t i = 0; i < index.size(); ++i) index[i] = i;
  int merged = 0;
  for (std::size_t i = 0; i < s.sections.size(); ++i)
    for (std::size_t j = i + 1; j < s.sections.size();) {
      if (!same_hyperplane(s.sections[i], s.sections[j], dom, tol)) { ++j; continue; }
      const std::string both = "sections " + std::to_string(index[i]) + " and " + std::to_string(index[j]);
      if (!same_contours(s.sections[i], s.sections[j], tol))
        throw InputError(file, both, "lie on the same " + std::string(D == 2 ? "line" : "plane") +
                                         " but their contours differ");
      warn((file.empty() ? std::string() : file + ": ") + both + " lie on the same " +
           (D == 2 ? "line" : "plane") + " with the same contours: merged into one");
      s.sections.erase(s.sections.begin() + std::ptrdiff_t(j));
      index.erase(index.begin() + std::ptrdiff_t(j));
      ++merged;
    }
  return merged;
}

template void validate_sections<2>(const Sections<2>&, const std::string&, const Options&, const WarningCallback&);
template void validate_sections<3>(const Sections<3>&, const std::string&, const Options&, const WarningCallback&);
template int merge_duplicate_sections<2>(Sections<2>&, const std::string&, const Options&, const WarningCallback&);
template int merge_duplicate_sections<3>(Sections<3>&, const std::string&, const Options&, const WarningCallback&);

}  // namespace xsr
