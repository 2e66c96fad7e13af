// Cross sections: the input of a reconstruction (docs/formats.md).
#pragma once
#include <optional>
#include <string>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

constexpr int max_label = 65535;   // labels are 0 (the outside) to this

// One cutting hyperplane and what it cuts.
//  D = 3: contours are closed polygons (#P by 3, first point not repeated) on the plane; the
//         section's region is their even-odd fill.
//  D = 2: each contour is one inside interval of the line (2 by 2: its two ends).
// A section with no contours is a hyperplane that misses the shape.
// Labels (materials, docs/method.md): each contour carries one, 1 unless given. A point of the
// hyperplane has the label of the innermost contour around it, 0 (the outside) if none; a
// contour whose label is that of the region around it is a hole: inside it the label around its
// parent returns (with one label this is the even-odd fill); inside a contour of label 0 is the
// outside. D = 2: an interval's label is the label of its inside (never 0); intervals of
// different labels may share an end.
template <int D>
struct Section {
  Vec<D> origin = Vec<D>::Zero();      // a point on the hyperplane
  Vec<D> normal = Vec<D>::UnitX();     // unit normal
  std::vector<Points<D>> contours;
  std::vector<int> labels;             // per contour its label (>= 0), or empty: every contour 1
  // Optional: per contour (#P by D, row i at point i) the shape's outward normal at each contour
  // point, where the input knows it (a mesh's normals, a CAD model's); empty: none given.
  // Gradient::surface takes these in place of its estimate (docs/method.md); they are unit after
  // validate_sections, and follow the contours when a repair rewrites them
  // (carry_surface_normals).
  std::vector<Points<D>> surface_normals;
  int label(std::size_t contour) const { return labels.empty() ? 1 : labels[contour]; }
  Hyperplane<D> hyperplane() const { return Hyperplane<D>(normal.normalized(), origin); }
};

template <int D>
struct Sections {
  std::vector<Section<D>> sections;
  std::optional<Box<D>> domain;        // optional user-given domain
  std::string source;                  // the file read ("" if built in memory): errors name it
};

// Axis box around every contour point, scaled by `scale` about its centre, and on every axis at
// least max(scale - 1, 0.1) times the box's longest side thick (the domain Ω, docs/method.md).
// With no contour points at all, the box of the section origins is used.
template <int D>
Box<D> default_domain(const Sections<D>& s, double scale = 1.1) {
  Box<D> b;
  for (const auto& sec : s.sections)
    for (const auto& c : sec.contours)
      for (int i = 0; i < c.rows(); ++i) b.extend(c.row(i).transpose());
  if (b.isEmpty())
    for (const auto& sec : s.sections) b.extend(sec.origin);
  const Vec<D> c = b.center();
  Vec<D> half = 0.5 * scale * b.sizes();
  // Contours that lie in one axis-aligned hyperplane (a lone section's) leave the box flat, and a
  // grid a layer or two across it, too few to close the shape in: across such an axis the domain
  // reaches as far on each side as the margin along the longest one (5 % of it at scale 1.1, and
  // never less), so that `scale` sets a lone section's thickness as it sets how far a stack
  // reaches. Relative
  // to the contours' size, so that the reconstruction does not depend on the unit of length;
  // without contours (only origins) the unit is the coordinates'.
  const double longest = b.sizes().maxCoeff();
  const double minimum = longest > 0.0 ? 0.5 * std::max(scale - 1.0, 0.1) * longest
                                       : 1e-3 * std::max(1.0, c.cwiseAbs().maxCoeff());
  half = half.cwiseMax(minimum);
  return Box<D>(c - half, c + half);
}

}  // namespace xsr
