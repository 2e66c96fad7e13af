// Values and gradients at the boundary vertices of every cell (docs/method.md).
//  sdf:   f = sign · distance to all contours of all sections (globally consistent)
//  chi:   f = ±1, 0 on contours (Bermano et al.)
//  local: f = sign · distance to the contours of the vertex's own hyperplane(s) only
//         (Sharma & Anton, as extended to 3D in the thesis §6.2)
// The sign is + inside the section of the vertex's hyperplane, - outside and on the domain's
// sides; a vertex on several cutting hyperplanes takes the mean of their values.
#pragma once
#include <string>
#include <vector>
#include "xsr/partition/cell_boundaries.h"

namespace xsr {

template <int D>
struct BoundaryField {
  Eigen::VectorXd f;               // #V values
  std::vector<Vec<D>> g;           // #V gradients
  int disagreements = 0;           // vertices whose hyperplanes' sections disagree on inside/outside
};

template <int D>
BoundaryField<D> boundary_field(const Partition<D>& partition, const CellBoundaries<D>& boundaries,
                                const Sections<D>& sections, const Options& options = {},
                                const WarningCallback& warn = print_warning);

// +1 if x (on the section's hyperplane) is inside the section, -1 if outside (even-odd fill).
// 3D: each call projects the section's contours into its plane's frame (boundary_field does that
// once per section).
template <int D>
int section_side(const Section<D>& section, const Vec<D>& x);

}  // namespace xsr
