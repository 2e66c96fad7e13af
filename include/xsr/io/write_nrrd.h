// The sampled field as an NRRD file (opens in 3D Slicer and ParaView): a raw little-endian
// double array with the grid's origin and spacing.
#pragma once
#include <string>
#include "xsr/core/grid.h"

namespace xsr {
template <int D>
void write_nrrd(const Grid<D>& grid, const std::string& path);   // std::runtime_error if unwritable
}  // namespace xsr
