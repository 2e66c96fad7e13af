// libFuzzer harness: a whole reconstruction of a tiny input. The fuzz input is a JSON sections
// text; it is parsed, then xsr::reconstruct merges, validates, samples the field on a coarse grid
// (8 to 12 samples along the longest side, 64 MiB, 1 thread, the CPU backend, each of the three
// Options::gradient and the Hermite interpolations mean-value and across, in 3D with or without
// thinning the contours (Options::contour_tolerance), chosen by the input like the resolution)
// and extracts its
// zero level set. Only InputError may escape the library. Warnings are collected in
// Result::warnings (Options::warning is left empty), so nothing is printed. Inputs beyond a few
// sections and short contours are skipped (return 0) so that each run stays far below the
// fuzzer's timeout.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>
#include "fuzz_common.h"
#include "xsr/io/sections_io.h"
#include "xsr/reconstruct.h"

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
void run(const xsr::Sections<D>& s, int resolution, xsr::Gradient gradient, xsr::Interpolation how, double thin) {
  if (!small_enough(s)) return;
  try {
    xsr::Options o;
    o.resolution = resolution;
    o.gradient = gradient;
    o.interpolation = how;
    if (D == 3) o.contour_tolerance = thin;
    o.max_memory_mib = 64;
    o.threads = 1;
    const xsr::Result<D> r = xsr::reconstruct<D>(s, o);
    XSR_FUZZ_CHECK(r.grid.valid());
    if constexpr (D == 2) {
      XSR_FUZZ_CHECK(xsr::bg::is_valid(r.polygons));
      XSR_FUZZ_CHECK(r.V.cols() == 2 && r.E.cols() == 2);
      for (Eigen::Index i = 0; i < r.E.rows(); ++i)
        for (int j = 0; j < 2; ++j) XSR_FUZZ_CHECK(r.E(i, j) >= 0 && r.E(i, j) < r.V.rows());
    } else {
      XSR_FUZZ_CHECK(r.N.rows() == r.V.rows());
      for (Eigen::Index i = 0; i < r.F.rows(); ++i)
        for (int j = 0; j < 3; ++j) XSR_FUZZ_CHECK(r.F(i, j) >= 0 && r.F(i, j) < r.V.rows());
    }
  } catch (const xsr::InputError&) {
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > kMaxBytes) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  xsr::AnySections a;
  try {
    a = xsr::parse_sections_json(text, "fuzz.json", xsr_fuzz::quiet);
  } catch (const xsr::InputError&) {
    return 0;
  }
  // The resolution, gradient and interpolation follow from the input, so the corpus explores all of them.
  std::uint32_t h = 2166136261u;
  for (std::size_t i = 0; i < size; ++i) h = (h ^ data[i]) * 16777619u;
  const int resolution = 8 + int(h % 5);
  const xsr::Gradient gradients[] = {xsr::Gradient::distance, xsr::Gradient::surface, xsr::Gradient::zero};
  const xsr::Gradient gradient = gradients[(h / 5) % 3];
  const xsr::Interpolation how = (h / 15) % 2 ? xsr::Interpolation::across : xsr::Interpolation::hermite;
  const double thin = ((h / 30) % 3) * 3e-3;   // 0: every contour point kept
  if (a.dimension == 2) run(a.s2, resolution, gradient, how, thin);
  else run(a.s3, resolution, gradient, how, thin);
  return 0;
}
