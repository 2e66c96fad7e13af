// The checks every reconstruction runs on its input before anything else, so that later stages
// can rely on well-formed sections and the user learns which section is wrong and why; and the
// two repairs it makes instead of refusing: crossing contours, sections given twice.
#pragma once
#include <string>
#include "xsr/core/error.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

// Throws InputError(file, where, problem) for the first problem found; where is "section K",
// "section K, contour C" or "sections J and K" (indices from 0, in the order of s.sections):
//  - no sections at all; a zero or non-finite normal, a non-finite origin or coordinate
//    (the normals, the sections' and their surface normals, are scaled to unit length in s);
//    a given domain that is empty or not finite, or a contour point outside it;
//  - D = 2: a contour that is not exactly 2 points, an interval end off its line, an interval of
//    zero length, two intervals of one line that overlap or touch;
//  - D = 3: a contour point off its plane, a contour with fewer than 3 distinct points;
//  - two sections on the same hyperplane (either normal sign): merge_duplicate_sections, which
//    reconstruct runs first, merges those that repeat the same contours; any left is refused.
// A contour that repeats another of its section (the same points within the tolerance, from
// any start, in either direction) is dropped, in s, with one warning per section: with its copy
// it would bound no region; a copy with another label is an InputError.
// D = 3: contours that cross or touch themselves or each other are not refused but resolved, in
// s, to the even-odd region they bound (repair_contours: simple contours that do not meet),
// with a warning for each contour (or group of contours that meet) giving the area changed;
// only what cannot be repaired (no area left) is an InputError naming the section and contour.
// Labels: as many as contours (or none), each 0 to max_label; the repairs and the checks above
// look at the contours of one label at a time (contours of different labels may touch or nest,
// label_regions reads them); 2D intervals of different labels may share an end.
// Surface normals (Section::surface_normals): one per contour point, finite and non-zero, then
// check_surface_normals; a repair carries them to the new contours (carry_surface_normals).
// Later messages count the contours of a repaired section as they are after the repair.
// Lengths are compared with options.plane_tolerance × the diagonal of the domain (s.domain, else
// default_domain(s)). Consecutive repeated points of a 3D contour are tolerated with a warning.
// s: sections, each contour #P by D.
template <int D>
void validate_sections(Sections<D>& s, const std::string& file, const Options& options = {},
                       const WarningCallback& warn = print_warning);

// Sections given twice: the same hyperplane within the tolerance (either normal sign, e.g.
// planes 1e-9 rad apart) with contours that describe the same curves, whatever their points
// (any order, start, direction or sampling): as many contours, and a symmetric Hausdorff
// distance between their polylines (point to segment) of at most a quarter of the face-mesh
// spacing (Options::spacing, else default_face_spacing; and at least the tolerance). The later
// one is dropped with a warning that names both (and the largest gap, unless it is within the
// tolerance: the same contours); contours that differ more are an InputError naming both
// sections and the largest gap. Returns how many were merged. Run it before
// validate_sections, which refuses any duplicate left.
template <int D>
int merge_duplicate_sections(Sections<D>& s, const std::string& file, const Options& options = {},
                             const WarningCallback& warn = print_warning);

}  // namespace xsr
