// The OpenCL backend of evaluate_grid (DESIGN 2): kernels/*.cl built by the OpenCL driver
// (PoCL on any machine), the per-element mathematics shared with the CPU through mvc_element.h.
#pragma once
#include <string>
#include <vector>
#include "xsr/evaluate_grid.h"

namespace xsr {

// Evaluates every batch on the OpenCL device that options.opencl_device (or
// $XSR_OPENCL_DEVICE, "platform:device") names; fills stats.device. InputError when no OpenCL
// platform or device is available.
template <int D>
void evaluate_grid_opencl(const std::vector<CellBoundary<D>>& cells, const std::vector<CellBatch>& batches,
                          Grid<D>& grid, double eps, const EvaluateOptions& options, EvaluateStats& stats);

// One line per OpenCL platform and device ("p:d  name  (double: yes|no)").
std::vector<std::string> list_opencl_devices();

}  // namespace xsr
