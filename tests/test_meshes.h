// Small closed boundaries for the interpolation tests.
#pragma once
#include <cmath>
#include "xsr/mean_value_coordinates.h"

namespace xsr::test {

// A convex polygon: n points on an ellipse, counter-clockwise.
inline void convex_polygon(int n, BoundaryVertices<2>& V, BoundarySimplices<2>& F) {
  V.resize(n, 2);
  F.resize(n, 2);
  for (int i = 0; i < n; ++i) {
    const double t = 2 * M_PI * i / n + 0.1 * std::sin(3.0 * i);
    V.row(i) << 1.3 * std::cos(t), 0.8 * std::sin(t);
    F.row(i) << i, (i + 1) % n;
  }
}

// The unit cube [0,1]^3 with each side split into two triangles, outward oriented.
inline void cube(BoundaryVertices<3>& V, BoundarySimplices<3>& F) {
  V.resize(8, 3);
  for (int m = 0; m < 8; ++m) V.row(m) << (m & 1), (m >> 1) & 1, (m >> 2) & 1;
  F.resize(12, 3);
  F << 0, 2, 1, 1, 2, 3,   // z = 0
      4, 5, 6, 5, 7, 6,    // z = 1
      0, 1, 4, 1, 5, 4,    // y = 0
      2, 6, 3, 3, 6, 7,    // y = 1
      0, 4, 2, 2, 4, 6,    // x = 0
      1, 3, 5, 3, 7, 5;    // x = 1
}

}  // namespace xsr::test
