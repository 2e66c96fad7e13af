#include "xsr/opencl_backend.h"

#include "xsr/error.h"

namespace xsr {

// Not built yet: the OpenCL backend is issue 4. Asking for it is a clear error until then.
template <int D>
void evaluate_grid_opencl(const std::vector<CellBoundary<D>>&, const std::vector<CellBatch>&, Grid<D>&, double,
                          const EvaluateOptions&, EvaluateStats&) {
  throw InputError("", "--backend opencl", "the OpenCL backend is not available in this build");
}
std::vector<std::string> list_opencl_devices() { return {}; }

template void evaluate_grid_opencl<2>(const std::vector<CellBoundary<2>>&, const std::vector<CellBatch>&, Grid<2>&,
                                      double, const EvaluateOptions&, EvaluateStats&);
template void evaluate_grid_opencl<3>(const std::vector<CellBoundary<3>>&, const std::vector<CellBatch>&, Grid<3>&,
                                      double, const EvaluateOptions&, EvaluateStats&);

}  // namespace xsr
