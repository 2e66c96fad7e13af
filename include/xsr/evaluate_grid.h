// Evaluation of the interpolated field on a grid (DESIGN 1.3, 1.4, 2). The unit of work is one
// cell's boundary with a batch of points inside that cell, so narrow-band or adaptive sampling
// can later feed only some points, and a backend can keep a cell's boundary in device memory.
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include "xsr/boundary_field.h"
#include "xsr/grid.h"
#include "xsr/hermite_mvc.h"

namespace xsr {

enum class Backend { cpu, opencl };
Backend parse_backend(const std::string& name);   // "cpu" | "opencl"; InputError otherwise
std::string to_string(Backend b);

struct EvaluateOptions {
  Interpolation interpolation = Interpolation::hermite;  // hermite (smooth) or linear (plain MVC)
  Backend backend = Backend::cpu;                        // where the grid is evaluated
  int threads = 0;                                       // CPU threads; 0: every core
  bool progress = false;                                 // show progress on a terminal (stderr)
  std::string opencl_device;                             // "platform:device" indices, "" = $XSR_OPENCL_DEVICE or the first
};

struct EvaluateStats {
  std::int64_t points = 0;   // grid points evaluated
  std::int64_t pairs = 0;    // (point, boundary simplex) pairs evaluated
  int threads = 0;
  std::string device;        // what evaluated them
};

// Points of one cell: indices into the grid.
struct CellBatch {
  int cell = -1;
  std::vector<std::int64_t> points;
};

// Each cell's boundary with local vertex ids and its field (the evaluator's input).
template <int D>
std::vector<CellBoundary<D>> cell_boundaries_with_field(const CellBoundaries<D>& boundaries,
                                                        const BoundaryField<D>& field);

// Groups every grid point by the cell that contains it.
template <int D>
std::vector<CellBatch> batch_grid_points(const Partition<D>& partition, const Grid<D>& grid, int threads);

// Fills grid.values (resized to grid.count()).
template <int D>
void evaluate_grid(const std::vector<CellBoundary<D>>& cells, const std::vector<CellBatch>& batches,
                   Grid<D>& grid, double eps, const EvaluateOptions& options, EvaluateStats* stats = nullptr);

// The number of threads that options.threads stands for.
int thread_count(int requested);

}  // namespace xsr
