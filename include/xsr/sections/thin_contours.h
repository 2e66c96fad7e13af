// Contours traced far finer than the grid (a segmentation's outline, a point per pixel) cost in
// every stage after the partition and give the surface nothing that the grid can show.
// Options::contour_tolerance thins them: each contour keeps those of its own points that
// Douglas–Peucker (Boost.Geometry's simplify, in the plane's frame) needs for every dropped point
// to lie within the tolerance of it. docs/performance.md measures it.
#pragma once
#include <cstddef>
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

struct ThinningStats {
  std::size_t points_before = 0, points_after = 0;
  std::size_t kept = 0;   // contours left as given: thinned, they would have met themselves or
                          // another contour where they did not, or kept fewer than 3 points
};

// Thins every contour of S in place (its surface normals with it); the points kept are the
// given ones, bit for bit. tol: the largest distance from a dropped point to the thinned contour
// (world units). Always kept: a point within `same` of a point of another contour of its section
// (touching contours, several materials, keep touching), and both ends of every segment that
// crosses or comes within `same` of the common line with another section's plane, so that two
// sections still cross their common line at the same points.
ThinningStats thin_contours(Sections<3>& S, double tol, double same);

// The median length of the contours' segments and their number of points, which the warning
// about contours much finer than the grid reads (reconstruct).
struct ContourDensity {
  double median_segment = 0.0;
  std::size_t points = 0;
};
ContourDensity contour_density(const Sections<3>& S);

}  // namespace xsr
