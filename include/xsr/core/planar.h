// Planar helpers shared by every stage that works in a hyperplane: the plane's frame, signed
// area, even-odd point in contour, nesting, and repeated points. One copy of each.
#pragma once
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

// A right-handed orthonormal frame (u, v) of a plane with unit normal n (u × v = n), so that
// counter-clockwise seen from the normal's side is a positive signed area in (u, v).
void plane_frame(const Vec<3>& n, Vec<3>& u, Vec<3>& v);

// A contour (#P by 3) in the frame (u, v): #P by 2 coordinates.
Points<2> to_frame(const Points<3>& contour, const Vec<3>& u, const Vec<3>& v);

// Signed area of a closed polygon (#P by 2, first point not repeated): > 0 if counter-clockwise.
double signed_area(const Points<2>& ring);

// Even-odd (crossing number) test: is q inside the closed polygon (#P by 2)? Points on the
// boundary may fall either way.
bool contains_point(const Points<2>& ring, const Vec<2>& q);

// For each ring, how many of the other rings contain its first point (even-odd nesting: even
// depth is an outer ring, odd a hole).
std::vector<int> nesting_depths(const std::vector<Points<2>>& rings);

// The contour (#P by D) without consecutive points closer than tol, the closing pair included
// (the first point kept).
template <int D>
Points<D> without_repeated_points(const Points<D>& contour, double tol);

}  // namespace xsr
