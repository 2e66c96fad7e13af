// Extraction that holds every interval end exactly (docs/method.md). Marching squares samples
// the field on a grid that knows nothing of the cutting lines, so an interval shorter than a
// spacing can vanish and the curve can cross a line away from its intervals. Here every cell is
// meshed on its own: a Delaunay triangulation of the cell's boundary vertices (the cell's
// polygon, split at the interval ends and along its sides) and the grid samples inside it. On
// a cell side the field is the boundary data's, 0 exactly at the interval ends and nowhere
// else, so the zero set extracted from the triangles meets every line exactly at its interval
// ends (each one an output vertex) and crosses no line elsewhere; both cells beside a side cut
// it at the same vertices, so the pieces join. conforming_extraction_3 keeps the same promise
// for planes and contours.
#pragma once
#include <cstdint>
#include <vector>
#include "xsr/core/grid.h"
#include "xsr/core/types.h"
#include "xsr/field/boundary_field.h"
#include "xsr/interpolate/hermite_mvc.h"
#include "xsr/options.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/reconstruct.h"
#include "xsr/sections/sections.h"

namespace xsr {

struct ConformingStats {
  std::int64_t evaluated = 0;       // grid samples evaluated that the sampling had only a side for
  std::int64_t unsupported = 0;     // components through no interval end / contour (dropped unless kept)
  std::int64_t cut_cubes = 0;       // 3D: grid cubes meshed piece by piece
  bool fell_back = false;           // 3D: marching cubes was used instead (warned)
};

// P, B, field and cells: the partition, the cells' boundaries, their data and each cell's
// boundary with that data (cells[c] is B.cells[c] with local ids); g: the sampled grid (dense or
// sparse; samples with a side only are evaluated where the zero set passes next to them; NaN
// counts as outside). eps as in evaluate_points. keep_unsupported: keep the components that
// pass through no interval end (else dropped, counted in stats and warned about). Uses
// options.threads, backend, interpolation.
// Returns the region F >= 0 as valid polygons (outer rings counter-clockwise, holes clockwise).
MultiPolygon2 conforming_extraction_2(const Partition<2>& P, const CellBoundaries<2>& B, const BoundaryField<2>& field,
                                      const std::vector<CellBoundary<2>>& cells, const Grid<2>& g, double eps, const Options& options, bool keep_unsupported,
                                      const WarningCallback& warn, ConformingStats* stats = nullptr,
                                      EvaluateStats* evaluate = nullptr);

// 3D: the zero level set of g as a closed, consistently oriented, edge-manifold triangle mesh
// (V #V by 3, F #F by 3 counter-clockwise seen from outside, N #V by 3) that meets every plane
// of S exactly in its contours: each contour is a closed chain of output edges (its points and
// its crossings with grid and cell edges), and no triangle crosses a plane elsewhere. Grid cubes
// that a plane touches are split by their planes into convex pieces meshed on their own (the
// zero set on each piece face, fanned around a point inside the piece); every other cube is
// marching cubes' (marching_cubes.h), with which they join. On a plane the data are the
// section's: the sign its contours give (even-odd) and the in-plane distance to them; off the
// planes the grid's samples. S: the sections the field was built on (contours without repeated
// points). keep_unsupported: keep components through no contour (else dropped, counted, warned).
// Where two sections' contours cross their common line at points apart (up to 2 spacings), the
// later section's crossing moves onto the earlier one's (warned); where they still cannot be
// joined, or the surface comes out open, the whole surface is marching cubes' (warned,
// stats->fell_back). threads: as Options::threads (0 = every core); the cut cubes are meshed in
// at most 8 parts.
TriangleMesh conforming_extraction_3(const Sections<3>& S, const Grid<3>& g, bool keep_unsupported, const WarningCallback& warn,
                                     ConformingStats* stats = nullptr, int threads = 0);

}  // namespace xsr
