// The sampled field as an NRRD file (opens in 3D Slicer and ParaView): a raw little-endian
// double array with the grid's origin and spacing.
#pragma once
#include <string>
#include "xsr/core/grid.h"

namespace xsr {
template <int D>
void write_nrrd(const std::string& path, const Grid<D>& grid);   // std::runtime_error if unwritable
}  // namespace xsr
