// Helpers of the sections readers' tests (io/sections_io.cpp, io/sections_rtstruct.cpp).
#pragma once
#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/core/planar.h"
#include "xsr/sections/sections.h"

namespace xsr::test {

// The message of the InputError that f throws ("" if it throws none).
inline std::string input_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

inline bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// A closed contour through pts.
inline Points<3> ring(const std::vector<Vec<3>>& pts) {
  Points<3> P(Eigen::Index(pts.size()), 3);
  for (std::size_t i = 0; i < pts.size(); ++i) P.row(Eigen::Index(i)) = pts[i].transpose();
  return P;
}

// An axis square of half side r around (cx, cy) at height z, counter-clockwise seen from +z.
inline Points<3> square(double cx, double cy, double r, double z) {
  return ring({{cx - r, cy - r, z}, {cx + r, cy - r, z}, {cx + r, cy + r, z}, {cx - r, cy + r, z}});
}

// The label of the point q of the section's plane by Section's rule, for contours that do not
// cross: the contours around q from the outermost in (by area), each either its own label or,
// when that is 0 or the label around it, a hole, inside which the label around its parent
// returns; 0 outside them all.
inline int label_at(const Section<3>& s, const Vec<3>& q) {
  Vec<3> u, v;
  plane_frame(s.normal.normalized(), u, v);
  const Vec<2> q2(q.dot(u), q.dot(v));
  std::vector<std::pair<double, std::size_t>> around;   // (area, contour) of those around q
  for (std::size_t c = 0; c < s.contours.size(); ++c) {
    const Points<2> ring = to_frame(s.contours[c], u, v);
    if (contains_point(ring, q2)) around.emplace_back(std::abs(signed_area(ring)), c);
  }
  std::sort(around.begin(), around.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  int outside_parent = 0, here = 0;   // the label around the current contour's parent; around it
  for (const auto& a : around) {
    const int l = s.label(a.second);
    const int inside = (l == 0 || l == here) ? outside_parent : l;
    outside_parent = here;
    here = inside;
  }
  return here;
}

// The labels of the section's contours (1 each when it has none), for messages and checks.
template <int D>
std::vector<int> labels_of(const Section<D>& s) {
  std::vector<int> out;
  for (std::size_t c = 0; c < s.contours.size(); ++c) out.push_back(s.label(c));
  return out;
}

}  // namespace xsr::test
