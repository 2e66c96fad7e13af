// Values and gradients at the boundary vertices of every cell (DESIGN 1.2).
//  sdf:   f = sign · distance to all contours of all sections (globally consistent)
//  chi:   f = ±1, 0 on contours (Bermano et al.)
//  local: f = sign · distance to the contours of the vertex's own hyperplane(s) only
//         (Sharma & Anton, as extended to 3D in the thesis §6.2)
// The sign is + inside the section of the vertex's hyperplane, - outside and on the domain's
// sides; a vertex on several cutting hyperplanes takes the mean of their values.
#pragma once
#include <string>
#include <vector>
#include "xsr/cell_boundaries.h"

namespace xsr {

enum class FieldKind { sdf, chi, local };
// Gradient away from the contours: 0 (the reference implementation) or the distance field's.
enum class GradientKind { zero, distance };

struct FieldOptions {
  FieldKind field = FieldKind::sdf;            // which field the thesis compares
  // Off-contour gradient (on contours it is always the in-plane inward normal). The distance
  // field's gradient is the default: it beats 0 in docs/results_2d.md and results_3d.md.
  GradientKind gradient = GradientKind::distance;
};

template <int D>
struct BoundaryField {
  Eigen::VectorXd f;               // #V values
  std::vector<Vec<D>> g;           // #V gradients
  int disagreements = 0;           // vertices whose hyperplanes' sections disagree on inside/outside
};

template <int D>
BoundaryField<D> boundary_field(const Partition<D>& partition, const CellBoundaries<D>& boundaries,
                                const Sections<D>& sections, const FieldOptions& options = {});

// +1 if x (on the section's hyperplane) is inside the section, -1 if outside (even-odd fill).
template <int D>
int section_side(const Section<D>& section, const Vec<D>& x);

FieldKind parse_field_kind(const std::string& name);          // InputError for unknown names
GradientKind parse_gradient_kind(const std::string& name);

}  // namespace xsr
