// The evaluators behind evaluate_grid: one function per backend, all of this one signature,
// chosen in one place (evaluate_grid.cpp). Each fills every batch's values and stats.device /
// stats.threads; none of them reads the environment.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "xsr/core/grid.h"
#include "xsr/interpolate/hermite_mvc.h"
#include "xsr/options.h"
#include "xsr/reconstruct.h"

namespace xsr {

// Points of one cell: indices into the grid, and their values once evaluated.
struct CellBatch {
  int cell = -1;
  std::vector<std::int64_t> points;
  std::vector<double> values;   // filled by the evaluator, one per point
};

// cells: each cell's boundary with its data; batches: the points to evaluate, by cell (grid
// gives their positions); eps: an
// absolute length below which a point counts as on a boundary vertex. Uses options.
// interpolation, threads (CPU) or device (OpenCL, "platform:device", "" = the first with double
// precision) and progress.
template <int D>
using Evaluator = void (*)(const std::vector<CellBoundary<D>>& cells, std::vector<CellBatch>& batches,
                           const Grid<D>& grid, double eps, const Options& options, EvaluateStats& stats);

template <int D>
void evaluate_cpu(const std::vector<CellBoundary<D>>&, std::vector<CellBatch>&, const Grid<D>&, double,
                  const Options&, EvaluateStats&);
// InputError (option "backend" or "device") when no usable OpenCL device exists, or when this
// build has no OpenCL (XSR_WITH_OPENCL off).
template <int D>
void evaluate_opencl(const std::vector<CellBoundary<D>>&, std::vector<CellBatch>&, const Grid<D>&, double,
                     const Options&, EvaluateStats&);

// One line per OpenCL platform and device ("p:d  name  (double: yes|no)"); empty without OpenCL.
std::vector<std::string> list_opencl_devices();
// Whether this build can use OpenCL at all.
bool built_with_opencl();

}  // namespace xsr
