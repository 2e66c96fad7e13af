// Helpers of the sections readers' tests (io/sections_io.cpp, io/sections_rtstruct.cpp).
#pragma once
#include <functional>
#include <string>
#include <vector>
#include "xsr/core/error.h"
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

}  // namespace xsr::test
