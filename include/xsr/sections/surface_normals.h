// The shape's normals at the contour points, where the input gives them
// (Section::surface_normals): what the checks require of them, how they follow the contours
// when a repair rewrites these, and the gradient the field takes from them.
#pragma once
#include <cmath>
#include <string>
#include <vector>
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

// Whether s's surface normals are none, or one list per contour with a row per point: what
// validate_sections checks, and the stages that read them (for sections that skipped it,
// sample_field's) require, refusing otherwise with InputError("", "section K", ...).
template <int D>
bool surface_normals_fit(const Section<D>& s) {
  if (s.surface_normals.empty()) return true;
  if (s.surface_normals.size() != s.contours.size()) return false;
  for (std::size_t c = 0; c < s.contours.size(); ++c)
    if (s.surface_normals[c].rows() != s.contours[c].rows()) return false;
  return true;
}

// Per contour of s (#P by D, row i at point i) the unit normal in the hyperplane at each point
// that points into the section's region: 3D, the unit sum of the inward normals of the point's
// two edges (inward_edge_normals; where they cancel, or one edge has no length, the next edge's);
// 2D, along the line into the interval. The field's contour gradients are these.
template <int D>
std::vector<Points<D>> inward_point_normals(const Section<D>& s);

// u a + v N for a unit (u, v), turned to at least 0.2 along a (the tilt's sign kept): the surface
// never lies in the plane at its contour. The floor of Gradient::surface's estimate and of
// gradient_from_normal alike.
template <int D>
Vec<D> tilted_gradient(double u, double v, const Vec<D>& a, const Vec<D>& N) {
  if (u < 0.2) {
    u = 0.2;
    v = std::copysign(std::sqrt(1.0 - 0.04), v);
  }
  return u * a + v * N;
}

// The gradient (pointing into the shape) that a contour point takes from the shape's outward
// unit normal n there, a being its in-plane inward normal and N the hyperplane's unit normal:
// -n in the plane of a and N (3D: its part along the contour dropped, since the surface holds
// the contour), unit, and at least 0.2 along a, as Gradient::surface's estimate
// (tilted_gradient); a itself where less than 0.1 of n lies in that plane.
template <int D>
Vec<D> gradient_from_normal(const Vec<D>& n, const Vec<D>& a, const Vec<D>& N);

// Sets after.surface_normals for after.contours, which bound the region before.contours did
// (rewritten by a repair): at each point the normal of `before` at the nearest point of its
// contours (3D: interpolated along that edge, then unit). Clears it when `before` has none.
template <int D>
void carry_surface_normals(const Section<D>& before, Section<D>& after);

// The checks on given normals that need the contours' geometry, after validate_sections's own
// (which checks that each contour has one normal per point, finite and non-zero, and calls this
// last): every normal is made unit; InputError(file, "", problem) when most of the normals
// point into their section's region (their part across the contour against the inward normal:
// inward normals, or contours the other way round); one warning counts the normals that lean
// into their region or lie along their contour and names their sections (usable but
// suspicious: a mesh's interpolated normals on a contour smaller than its triangles;
// gradient_from_normal says what the gradient takes there). tol: repeated points closer than
// this count once (validate_sections's tolerance).
template <int D>
void check_surface_normals(Sections<D>& s, const std::string& file, double tol, const WarningCallback& warn);

}  // namespace xsr
