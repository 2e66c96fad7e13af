// The checks every reconstruction runs on its input before anything else, so that later stages
// can rely on well-formed sections and the user learns which section is wrong and why.
#pragma once
#include <string>
#include "xsr/core/error.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

// Throws InputError(file, where, problem) for the first problem found; where is "section K",
// "section K, contour C" or "sections J and K" (indices from 0, in the order of s.sections):
//  - no sections at all; a zero or non-finite normal, a non-finite origin or coordinate;
//    a given domain that is empty or not finite;
//  - D = 2: a contour that is not exactly 2 points, an interval end off its line, an interval of
//    zero length, two intervals of one line that overlap or touch;
//  - D = 3: a contour point off its plane, a contour with fewer than 3 distinct points, a
//    self-intersecting contour, two contours of one section that cross or touch;
//  - two sections on the same hyperplane (either normal sign), for now always an error.
// Lengths are compared with options.plane_tolerance × the diagonal of the domain (s.domain, else
// default_domain(s)). Consecutive repeated points of a 3D contour are tolerated with a warning.
// s: sections, each contour #P by D.
template <int D>
void validate_sections(const Sections<D>& s, const std::string& file, const Options& options = {},
                       const WarningCallback& warn = print_warning);

// Sections given twice (the same hyperplane within the tolerance, either normal sign, e.g. planes
// 1e-9 rad apart): with the same contours (any order, start or direction) the later one is
// dropped with a warning; with different contours InputError names both. Returns how many were
// merged. Run it before validate_sections, which refuses any duplicate left.
template <int D>
int merge_duplicate_sections(Sections<D>& s, const std::string& file, const Options& options = {},
                             const WarningCallback& warn = print_warning);

}  // namespace xsr
