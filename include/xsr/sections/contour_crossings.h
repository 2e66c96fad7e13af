// Where the closed polygons of one plane meet: a ring that crosses or touches itself, two rings
// that cross or touch each other. validate_sections finds the contours to repair with it, and
// repair_contours checks its own result with it.
#pragma once
#include <cstddef>
#include <limits>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

// Two edges that meet (edge i of a ring runs from its point i to point i + 1, the last one back
// to point 0).
struct ContourCrossing {
  std::size_t ring_a = 0, ring_b = 0;   // ring_a <= ring_b; equal: the ring meets itself
  std::size_t edge_a = 0, edge_b = 0;   // edge_a < edge_b when the ring meets itself
};

// The pairs of edges of `rings` (each #P by 2, closed, first point not repeated, no two
// consecutive points equal) that have a point in common: edges of two rings that cross or
// touch, and edges of one ring that do, except two consecutive edges of a ring meeting at their
// shared point only (folding back along a line is a meeting). The predicates are exact (CGAL's
// exact predicates on the given doubles). Candidates come from a uniform grid over the rings,
// so the cost is about linear in the number of edges for rings that meet rarely.
// first_per_pair: report at most one meeting for each pair of rings (and for each ring with
// itself); limit: stop after that many. In the order found (by grid cell), not sorted.
std::vector<ContourCrossing> contour_crossings(const std::vector<Points<2>>& rings, bool first_per_pair = false,
                                               std::size_t limit = std::numeric_limits<std::size_t>::max());

}  // namespace xsr
