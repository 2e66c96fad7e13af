// Contours of one plane section that cross or touch themselves or each other, replaced by simple
// contours that do not meet, with the same region: the section's region is the even-odd fill
// of its contours (docs/formats.md), and the repair keeps that fill. validate_sections calls it
// where it finds such contours, and warns with what it returns.
#pragma once
#include <cstddef>
#include <string>
#include <vector>
#include "xsr/sections/sections.h"

namespace xsr {

// What became of one group of contours.
struct ContourRepair {
  std::vector<std::size_t> contours;   // the group: indices into the section's contours before the repair
  std::size_t first = 0, count = 0;    // it became contours first .. first + count - 1 after the repair
  double area = 0.0;                   // the area of the group's even-odd region
  double changed = 0.0;                // the area of the symmetric difference between that region and the new contours' region
};

// Replaces each group of section.contours (a contour that crosses itself, or contours that
// cross one another; the groups disjoint, their indices in range) by the boundary of the
// group's even-odd region, as simple contours (outer rings counter-clockwise, holes clockwise
// seen from the normal's side) that meet neither each other nor the section's other contours,
// which are kept as they are. The new contours take the place of the group's first contour; the
// others keep their order. Points are kept where the region's boundary passes through them
// (bit for bit); new points (crossings, and the cuts below) lie on the plane.
//
// The work is done by Clipper (polyclipping) in the plane's frame (plane_frame) on a
// fixed-point grid of tol / 16, tol = Options::plane_tolerance × the domain's diagonal, which
// rounds a point by at most tol / 22: below the tolerance every check already allows (the grid
// is coarsened so that coordinates stay within 2^28 of the group's centre, which matters only
// for a plane_tolerance under 1e-7). The result is read as validate_sections reads contours
// (consecutive points closer than tol count once) beside the section's other contours; where
// any of them meet (the two loops of a figure eight touch at its crossing; rounding can bring
// pieces together), the hull of squares of half side 4 tol about the stretch where the two
// edges come within 4 tol of each other is cut out of the region, so that the pieces become
// separate contours about that far apart (the area changed says how much the cuts took), and
// the result is read again; if pieces still meet after 24 rounds, it starts again with cuts of
// 16 and then 64 tol.
// Throws InputError(file, "section <index>, contour C" (or "contours A, B"), problem) when a
// group has no area (its even-odd region is empty, or thinner than tol everywhere), meets
// itself at more than 256 places (a scribble, not a shape, and slow to resolve), or
// cannot be made to pass those checks. Returns one ContourRepair per group, in the order of
// `groups`.
std::vector<ContourRepair> repair_contours(Section<3>& section, const std::vector<std::vector<std::size_t>>& groups,
                                           double tol, const std::string& file = "", std::size_t index = 0);

}  // namespace xsr
