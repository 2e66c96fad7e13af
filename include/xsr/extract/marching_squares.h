// Marching squares (docs/method.md): the iso-line of a 2D grid as polygons with holes. The square
// rule below is shared with marching_cubes, which applies it to every cube face, so that the two
// cubes beside a face always cut it the same way.
#pragma once
#include <algorithm>
#include <cmath>
#include "xsr/core/geometry_2.h"
#include "xsr/core/error.h"
#include "xsr/core/grid.h"
#include "xsr/options.h"

namespace xsr {

// Zero level set of a 2D grid as valid polygons with holes; f >= iso counts as inside.
//  g    a 2D grid (dense or sparse)
//  iso  the level
// Returns polygons with counter-clockwise outer rings and clockwise holes (closed rings) that
// pass bg::is_valid. Samples outside the grid (and NaN samples) count as outside, so a shape
// that touches the grid's border is closed along it, crossing_margin·spacing beyond the last
// samples. Every sample with f >= iso lies strictly inside the result, every other strictly
// outside. Throws InputError when g's block tables do not match its size.
// Holes outside every outer ring (possible only on NaN samples) are dropped with a warning.
MultiPolygon2 marching_squares(const Grid<2>& g, double iso = 0.0, const WarningCallback& warn = print_warning);

// Closed rings (each #P by 2, first point not repeated, the inside on its left) that neither
// cross nor touch, as polygons: counter-clockwise rings are outer rings, each clockwise ring a
// hole of the smallest outer ring around it (closed rings, as marching_squares returns them).
// A hole outside every outer ring is dropped with a warning.
MultiPolygon2 polygons_from_rings(const std::vector<Points<2>>& rings, const WarningCallback& warn = print_warning);

// Crossings never sit on a sample: the parameter along a grid edge is kept in
// [crossing_margin, 1 - crossing_margin], so distinct grid edges give distinct points and
// the polygons can never touch themselves or each other.
constexpr double crossing_margin = 1e-6;

// Where the level set crosses the grid edge from sample a to sample b (exactly one of them
// inside, i.e. >= iso), as a fraction of the edge from a: linear interpolation, clamped by
// crossing_margin. Samples beyond the grid are passed as -infinity; a non-finite or NaN value
// puts the crossing next to the inside sample.
inline double crossing_parameter(double va, double vb, double iso) {
  double t = (iso - va) / (vb - va);
  if (std::isnan(t)) t = va >= iso ? 0.0 : 1.0;
  return std::min(std::max(t, crossing_margin), 1.0 - crossing_margin);
}

// The face rule. The corners 0..3 of a square run counter-clockwise about the viewing normal;
// side k joins corner k to corner (k + 1) % 4. Writes the oriented segments
// {from side, to side} that separate inside corners from outside ones, with the inside on the
// left, and returns how many there are (0, 1 or 2). Where corners 0 and 2 are inside and 1
// and 3 outside (or the reverse), join_inside says whether the inside corners are connected
// (the callers pass: mean of the four corner values >= iso).
int square_segments(const bool inside[4], bool join_inside, int segments[2][2]);

}  // namespace xsr
