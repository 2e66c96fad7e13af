// Several labels at once (materials, docs/method.md): the boundary of every label's region on a
// LabelGrid, by marching over the Kuhn triangulation of the grid (each cube split into D!
// simplices along its main diagonal, so that neighbouring cubes split their common face alike).
//
// In a simplex whose corners hold two labels the boundary is marching triangles/tetrahedra's
// piece between the crossings of its edges; with three or four labels, the pieces meet at one
// extra vertex inside it (the mean of its crossings) and, on a triangle face with three labels,
// at one on that face. Every label's region is thus the region of its samples in the simplices'
// barycentric subdivision, whose boundary is a closed manifold: each label's mesh is closed,
// consistently oriented and manifold, two labels that touch share their interface exactly (the
// same vertices, the same triangles reversed), and the regions do not overlap. A crossing lies
// on its grid edge where F_a - F_b = 0 (linear interpolation, crossing_margin from the ends);
// samples beyond the grid are the outside (label 0).
#pragma once
#include <vector>
#include "xsr/core/geometry_2.h"
#include "xsr/core/types.h"
#include "xsr/interpolate/sample_labels.h"

namespace xsr {

// One closed, outward oriented (#V by 3, #F by 3, unit vertex normals #V by 3) mesh per label of
// lg.labels but 0, in that order; `occupied`, if given, gets the boundary of all of them together.
std::vector<TriangleMesh> marching_tetrahedra(const LabelGrid<3>& lg, TriangleMesh* occupied = nullptr);

// One region per label of lg.labels but 0, as polygons with holes (counter-clockwise outer rings,
// clockwise holes, closed rings); `occupied`, if given, gets the union of them.
std::vector<MultiPolygon2> marching_triangles(const LabelGrid<2>& lg, MultiPolygon2* occupied = nullptr,
                                              const WarningCallback& warn = print_warning);

}  // namespace xsr
