// The region of every label on every hyperplane (materials, docs/method.md): what the labelled
// contours of a section describe, as one set of contours per label whose even-odd fill is that
// label's region. The field of each label is built from its own region exactly as the field of
// a single-label input is built from the section's contours.
#pragma once
#include <string>
#include <vector>
#include "xsr/core/error.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

template <int D>
struct LabelRegions {
  std::vector<int> labels;             // the labels used besides 0, increasing
  // Per label (in the order of `labels`): the sections with the same hyperplanes, whose contours
  // bound the label's region (their even-odd fill; labels empty).
  std::vector<Sections<D>> regions;
  // The sections whose contours bound the union of every labelled region: where some label is.
  Sections<D> occupied;
  // Every label's region boundary on each hyperplane, as contours that meet only at common
  // points (3D: where a vertex of one lies on another's edge, it is a vertex of both): what the
  // face meshes hold (labels empty).
  Sections<D> boundaries;
};

// Whether some contour has a label other than 1: the reconstruction then goes by labels (one
// shape per label, even for one label such as 2); else it is the binary one, inside/outside.
template <int D>
bool has_labels(const Sections<D>& sections);

// Labels are read by the rule of Section (the innermost contour around a point gives its label;
// a contour with the label around it is a hole; inside a contour of label 0 is the outside). Validated sections only (contours of
// one label do not meet; validate_sections). Contours of different labels may share stretches
// of boundary (touching materials) or nest; where two of them overlap without one lying inside
// the other, the overlap takes the label of the smaller, with a warning naming the section, both
// contours and the area. D = 3 works with Boost.Geometry in each plane's frame; D = 2 joins
// intervals that share an end. tol: lengths below it are rounding (plane_tolerance × diagonal).
template <int D>
LabelRegions<D> label_regions(const Sections<D>& sections, const std::string& file, double tol,
                              const WarningCallback& warn = print_warning);

}  // namespace xsr
