#include "xsr/sections/thin_contours.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "xsr/core/geometry_2.h"
#include "xsr/core/planar.h"
#include "xsr/sections/contour_crossings.h"

#include <boost/geometry/geometries/register/point.hpp>

// A contour point in its plane's frame, with its row: simplify copies the points it keeps, so the
// row says which of the given points they are.
namespace xsr {
namespace {
struct FramePoint {
  double x = 0.0, y = 0.0;
  Eigen::Index row = 0;
};
}  // namespace
}  // namespace xsr
BOOST_GEOMETRY_REGISTER_POINT_2D(xsr::FramePoint, double, boost::geometry::cs::cartesian, x, y)

namespace xsr {
namespace {

using Chain = bg::model::linestring<FramePoint>;

// Marks the points of section k's contours that must stay (see thin_contours).
std::vector<std::vector<char>> pinned_points(const Sections<3>& S, std::size_t k, const std::vector<Points<2>>& p,
                                             double same) {
  const Section<3>& sec = S.sections[k];
  std::vector<std::vector<char>> pin(p.size());
  for (std::size_t c = 0; c < p.size(); ++c) pin[c].assign(std::size_t(p[c].rows()), 0);
  // Common lines: a segment of this plane's contour crosses its common line with plane j where
  // it crosses plane j (as meet_on_common_lines finds them); the distance to the line in this
  // plane is the distance to plane j over the sine of the planes' angle.
  const Vec<3> n = sec.normal.normalized();
  for (std::size_t j = 0; j < S.sections.size(); ++j) {
    if (j == k) continue;
    const Hyperplane<3> other = S.sections[j].hyperplane();
    const double sine = n.cross(other.normal()).norm();
    if (sine < 1e-9) continue;   // parallel (or the same plane): no common line
    for (std::size_t c = 0; c < p.size(); ++c) {
      const Points<3>& C = sec.contours[c];
      const Eigen::Index np = C.rows();
      for (Eigen::Index i = 0; i < np; ++i) {
        const Eigen::Index i2 = (i + 1) % np;
        const double s0 = other.signedDistance(C.row(i).transpose()) / sine,
                     s1 = other.signedDistance(C.row(i2).transpose()) / sine;
        if (s0 * s1 <= 0.0 || std::fabs(s0) <= same || std::fabs(s1) <= same) pin[c][std::size_t(i)] = pin[c][std::size_t(i2)] = 1;
      }
    }
  }
  // Points shared with another contour: a hash grid of cell `same` from the section's lowest
  // corner (so the cell numbers stay small wherever the shape lies), the 3 × 3 cells around each.
  if (p.size() > 1 && same > 0.0) {
    double x0 = INFINITY, y0 = INFINITY;
    for (const Points<2>& c : p) {
      x0 = std::min(x0, c.col(0).minCoeff());
      y0 = std::min(y0, c.col(1).minCoeff());
    }
    auto key = [&](double x, double y) {
      const auto i = std::int64_t(std::floor((x - x0) / same)), j = std::int64_t(std::floor((y - y0) / same));
      return (std::uint64_t(i) << 32) ^ std::uint64_t(std::uint32_t(j));
    };
    std::unordered_multimap<std::uint64_t, std::pair<std::size_t, Eigen::Index>> cells;
    for (std::size_t c = 0; c < p.size(); ++c)
      for (Eigen::Index i = 0; i < p[c].rows(); ++i) cells.emplace(key(p[c](i, 0), p[c](i, 1)), std::make_pair(c, i));
    for (std::size_t c = 0; c < p.size(); ++c)
      for (Eigen::Index i = 0; i < p[c].rows(); ++i)
        for (int dx = -1; dx <= 1; ++dx)
          for (int dy = -1; dy <= 1; ++dy) {
            const auto range = cells.equal_range(key(p[c](i, 0) + dx * same, p[c](i, 1) + dy * same));
            for (auto it = range.first; it != range.second; ++it) {
              const auto [c2, i2] = it->second;
              if (c2 != c && (p[c2].row(i2) - p[c].row(i)).norm() <= same) pin[c][std::size_t(i)] = 1;
            }
          }
  }
  return pin;
}

// The rows of contour p that Douglas–Peucker keeps within tol, the pinned ones always.
std::vector<Eigen::Index> thinned_rows(const Points<2>& p, const std::vector<char>& pin, double tol) {
  const Eigen::Index n = p.rows();
  std::vector<Eigen::Index> pins;
  for (Eigen::Index i = 0; i < n; ++i)
    if (pin[std::size_t(i)]) pins.push_back(i);
  if (pins.empty()) pins.push_back(0);
  if (pins.size() == 1) {   // a loop needs two ends: the point farthest from the one it has
    Eigen::Index far = pins[0];
    for (Eigen::Index i = 0; i < n; ++i)
      if ((p.row(i) - p.row(pins[0])).squaredNorm() > (p.row(far) - p.row(pins[0])).squaredNorm()) far = i;
    if (far != pins[0]) pins.push_back(far);
    std::sort(pins.begin(), pins.end());
  }
  std::vector<Eigen::Index> rows;
  for (std::size_t k = 0; k < pins.size(); ++k) {
    const Eigen::Index from = pins[k], to = pins[(k + 1) % pins.size()] + (k + 1 == pins.size() ? n : 0);
    Chain chain, kept;
    for (Eigen::Index i = from; i <= to; ++i) {
      const Eigen::Index r = i % n;
      chain.push_back(FramePoint{p(r, 0), p(r, 1), r});
    }
    if (chain.size() > 2)
      bg::simplify(chain, kept, tol);
    else
      kept = chain;
    for (std::size_t i = 0; i + 1 < kept.size(); ++i) rows.push_back(kept[i].row);   // the last is the next chain's first
  }
  return rows;
}

}  // namespace

ThinningStats thin_contours(Sections<3>& S, double tol, double same) {
  ThinningStats st;
  for (std::size_t k = 0; k < S.sections.size(); ++k) {
    Section<3>& sec = S.sections[k];
    if (sec.contours.empty()) continue;
    Vec<3> u, v;
    plane_frame(sec.normal.normalized(), u, v);
    std::vector<Points<2>> p = to_frame(sec.contours, u, v);
    const std::vector<std::vector<char>> pin = pinned_points(S, k, p, same);
    const std::size_t nc = p.size();
    std::vector<Points<2>> ring(nc);   // as thinned, in the frame
    std::vector<std::vector<Eigen::Index>> rows(nc);
    std::vector<char> thinned(nc, 0);
    auto keep_as_given = [&](std::size_t c) {
      rows[c].clear();
      ring[c] = p[c];
      thinned[c] = 0;
      ++st.kept;
    };
    for (std::size_t c = 0; c < nc; ++c) {
      st.points_before += std::size_t(p[c].rows());
      rows[c] = thinned_rows(p[c], pin[c], tol);
      ring[c] = p[c](rows[c], Eigen::all);
      thinned[c] = rows[c].size() < std::size_t(p[c].rows());
      if (thinned[c] && rows[c].size() < 3) keep_as_given(c);
      else if (!thinned[c]) ring[c] = p[c];
    }
    // A thinned contour must not meet itself, nor another where the given ones do not (touching
    // materials do): such contours keep every point, and the check runs again until none is left.
    for (bool again = true; again;) {
      again = false;
      for (const ContourCrossing& x : contour_crossings(ring, true)) {
        if (!(thinned[x.ring_a] || thinned[x.ring_b])) continue;
        if (x.ring_a != x.ring_b && !contour_crossings({p[x.ring_a], p[x.ring_b]}, true, 1).empty()) continue;
        for (std::size_t c : {x.ring_a, x.ring_b})
          if (thinned[c]) keep_as_given(c);
        again = true;
      }
    }
    for (std::size_t c = 0; c < nc; ++c) {
      if (thinned[c]) {
        sec.contours[c] = sec.contours[c](rows[c], Eigen::all).eval();
        if (!sec.surface_normals.empty()) sec.surface_normals[c] = sec.surface_normals[c](rows[c], Eigen::all).eval();
      }
      st.points_after += std::size_t(sec.contours[c].rows());
    }
  }
  return st;
}

ContourDensity contour_density(const Sections<3>& S) {
  std::vector<double> lengths;
  for (const auto& sec : S.sections)
    for (const auto& c : sec.contours)
      for (Eigen::Index i = 0; i < c.rows(); ++i) lengths.push_back((c.row((i + 1) % c.rows()) - c.row(i)).norm());
  ContourDensity d;
  d.points = lengths.size();
  if (lengths.empty()) return d;
  std::nth_element(lengths.begin(), lengths.begin() + std::ptrdiff_t(lengths.size() / 2), lengths.end());
  d.median_segment = lengths[lengths.size() / 2];
  return d;
}

}  // namespace xsr
