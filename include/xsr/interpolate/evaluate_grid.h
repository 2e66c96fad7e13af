// Evaluation of the interpolated field at grid points (docs/method.md). The unit of work is one
// cell's boundary with a batch of points inside that cell, so sparse sampling (sample_grid.h)
// feeds only the points it needs and a backend can keep a cell's boundary in device memory. The
// backend is a run-time value (Options::backend); the evaluators are in evaluator.h.
#pragma once
#include <vector>
#include "xsr/core/parallel_for.h"
#include "xsr/field/boundary_field.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/partition/partition_domain.h"

namespace xsr {

// Each cell's boundary with local vertex ids and its field (the evaluator's input).
template <int D>
std::vector<CellBoundary<D>> cell_boundaries_with_field(const CellBoundaries<D>& boundaries,
                                                        const BoundaryField<D>& field);

// Groups grid points (indices, as Grid::index) by the cell that contains them; an empty
// `points` stands for every point of the grid.
template <int D>
std::vector<CellBatch> batch_points(const Partition<D>& partition, const Grid<D>& grid,
                                    const std::vector<std::int64_t>& points, int threads);

// Fills every batch's values on options.backend; stats, if given, adds the points and pairs
// evaluated and names the device.
template <int D>
void evaluate_points(const std::vector<CellBoundary<D>>& cells, std::vector<CellBatch>& batches,
                     const Grid<D>& grid, double eps, const Options& options, EvaluateStats* stats = nullptr);

}  // namespace xsr
