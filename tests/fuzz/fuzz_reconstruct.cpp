// libFuzzer harness: a whole reconstruction of a tiny input. The fuzz input is a JSON sections
// text; it is parsed, merged, validated, reconstructed on a coarse grid (8 to 12 samples along
// the longest side, 64 MiB, 1 thread) and its zero level set extracted. Only InputError may
// escape the library. Inputs beyond a few sections and short contours are skipped (return 0)
// so that each run stays far below the fuzzer's timeout.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>
#include "fuzz_common.h"
#include "xsr/extract/marching_cubes.h"
#include "xsr/extract/marching_squares.h"
#include "xsr/interpolate/opencl_backend.h"
#include "xsr/reconstruct.h"
#include "xsr/io/sections_io.h"
#include "xsr/sections/validate_sections.h"

namespace xsr {
// The harness never asks for the OpenCL backend; this stands in for opencl_backend.cpp so the
// fuzz build needs neither the OpenCL headers nor the generated kernel header.
template <int D>
void evaluate_grid_opencl(const std::vector<CellBoundary<D>>&, const std::vector<CellBatch>&, Grid<D>&, double,
                          const EvaluateOptions&, EvaluateStats&) {
  throw InputError("", "--backend opencl", "not built into the fuzz harness");
}
template void evaluate_grid_opencl<2>(const std::vector<CellBoundary<2>>&, const std::vector<CellBatch>&, Grid<2>&,
                                      double, const EvaluateOptions&, EvaluateStats&);
template void evaluate_grid_opencl<3>(const std::vector<CellBoundary<3>>&, const std::vector<CellBatch>&, Grid<3>&,
                                      double, const EvaluateOptions&, EvaluateStats&);
}  // namespace xsr

namespace {

constexpr std::size_t kMaxBytes = 4096;
constexpr std::size_t kMaxSections = 6;
constexpr std::size_t kMaxContours = 8;
constexpr Eigen::Index kMaxPoints = 64;

template <int D>
bool small_enough(const xsr::Sections<D>& s) {
  if (s.sections.size() > kMaxSections) return false;
  for (const auto& sec : s.sections) {
    if (sec.contours.size() > kMaxContours) return false;
    for (const auto& c : sec.contours)
      if (c.rows() > kMaxPoints) return false;
  }
  return true;
}

template <int D>
void run(xsr::Sections<D>& s, int resolution) {
  if (!small_enough(s)) return;
  try {
    xsr::merge_duplicate_sections(s, "fuzz.json");
    xsr::validate_sections(s, "fuzz.json");
    xsr::ReconstructOptions o;
    o.resolution = resolution;
    o.max_memory = 64.0 * (1 << 20);
    o.evaluate.threads = 1;
    const xsr::Reconstruction<D> r = xsr::reconstruct<D>(s, o);
    XSR_FUZZ_CHECK(std::int64_t(r.grid.values.size()) == r.grid.count());
    if constexpr (D == 2) {
      const xsr::MultiPolygon2 m = xsr::marching_squares(r.grid);
      XSR_FUZZ_CHECK(xsr::bg::is_valid(m));
    } else {
      const xsr::TriangleMesh m = xsr::marching_cubes(r.grid);
      XSR_FUZZ_CHECK(m.N.rows() == m.V.rows());
      for (Eigen::Index i = 0; i < m.F.rows(); ++i)
        for (int j = 0; j < 3; ++j) XSR_FUZZ_CHECK(m.F(i, j) >= 0 && m.F(i, j) < m.V.rows());
    }
  } catch (const xsr::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  xsr_fuzz::silence_warnings();
  if (size > kMaxBytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  xsr::AnySections a;
  try {
    a = xsr::parse_sections_json(text, "fuzz.json");
  } catch (const xsr::InputError&) {
    return 0;
  }
  // The resolution follows from the input, so the corpus explores all of 8..12.
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  const int resolution = 8 + int(h % 5);
  if (a.dimension == 2) run(a.s2, resolution);
  else run(a.s3, resolution);
  return 0;
}
