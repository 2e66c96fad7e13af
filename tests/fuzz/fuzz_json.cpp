// libFuzzer harness: the JSON sections reader (parse_sections_json), the properties of its
// labels and surface normals, a write/read round trip (labels and normals included), then the
// checks every reconstruction runs (merge_duplicate_sections, validate_sections) and what they
// promise of the normals. InputError is the one accepted way to refuse input; anything else is a finding.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include "fuzz_common.h"
#include "xsr/io/sections_io.h"
#include "xsr/sections/validate_sections.h"

namespace {

// What a file read back from to_json must hold: the same points bit for bit (the writer
// promises that), the same normals up to renormalisation, and no key the reader does not know.
template <int D>
void check_round_trip(const xsr::Sections<D>& s) {
  int warnings = 0;
  const xsr::AnySections back =
      xsr::parse_sections_json(xsr::to_json(s), "round trip", [&](const std::string&) { ++warnings; });
  XSR_FUZZ_CHECK(warnings == 0);
  XSR_FUZZ_CHECK(back.dimension == D);
  const xsr::Sections<D>& r = [&]() -> const xsr::Sections<D>& {
    if constexpr (D == 2) return back.s2; else return back.s3;
  }();
  XSR_FUZZ_CHECK(r.sections.size() == s.sections.size());
  XSR_FUZZ_CHECK(r.domain.has_value() == s.domain.has_value());
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const auto& a = s.sections[k];
    const auto& b = r.sections[k];
    XSR_FUZZ_CHECK(a.origin == b.origin);
    XSR_FUZZ_CHECK((a.normal - b.normal).norm() <= 1e-12);
    XSR_FUZZ_CHECK(a.contours.size() == b.contours.size());
    for (std::size_t c = 0; c < a.contours.size(); ++c) XSR_FUZZ_CHECK(a.contours[c] == b.contours[c]);
    XSR_FUZZ_CHECK(a.labels == b.labels);   // the same labels, or none in both
    XSR_FUZZ_CHECK(a.surface_normals.size() == b.surface_normals.size());
    for (std::size_t c = 0; c < a.surface_normals.size(); ++c) XSR_FUZZ_CHECK(a.surface_normals[c] == b.surface_normals[c]);
  }
}

// What the reader promises of labels: none in any section, or one per contour in every section
// and one of them not 1; each >= 0 (>= 1 in 2D).
template <int D>
void check_labels(const xsr::Sections<D>& s) {
  bool any = false, other = false;
  for (const auto& sec : s.sections) {
    any = any || !sec.labels.empty();
    for (int l : sec.labels) {
      XSR_FUZZ_CHECK(l >= (D == 2 ? 1 : 0));
      other = other || l != 1;
    }
  }
  XSR_FUZZ_CHECK(any == other);
  if (any)
    for (const auto& sec : s.sections) XSR_FUZZ_CHECK(sec.labels.size() == sec.contours.size());
}

// Surface normals: none, or one list per contour with a row per point (the reader's promise,
// and validate_sections's after its repairs); after validate_sections each is unit.
template <int D>
void check_normals(const xsr::Sections<D>& s, bool unit) {
  for (const auto& sec : s.sections) {
    if (sec.surface_normals.empty()) continue;
    XSR_FUZZ_CHECK(sec.surface_normals.size() == sec.contours.size());
    for (std::size_t c = 0; c < sec.contours.size(); ++c) {
      XSR_FUZZ_CHECK(sec.surface_normals[c].rows() == sec.contours[c].rows());
      for (Eigen::Index i = 0; i < sec.surface_normals[c].rows(); ++i) {
        XSR_FUZZ_CHECK(sec.surface_normals[c].row(i).allFinite());
        if (unit) XSR_FUZZ_CHECK(std::abs(sec.surface_normals[c].row(i).norm() - 1.0) <= 1e-12);
      }
    }
  }
}

template <int D>
void check(xsr::Sections<D>& s) {
  check_labels(s);
  check_normals(s, false);
  check_round_trip(s);
  try {
    xsr::merge_duplicate_sections(s, "fuzz.json", {}, xsr_fuzz::quiet);
    xsr::validate_sections(s, "fuzz.json", {}, xsr_fuzz::quiet);
  } catch (const xsr::InputError&) {
    return;
  }
  check_normals(s, true);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  xsr::AnySections a;
  int warnings = 0;
  try {
    a = xsr::parse_sections_json(text, "fuzz.json", [&](const std::string&) { ++warnings; });
  } catch (const xsr::InputError&) {
    return 0;
  }
  XSR_FUZZ_CHECK(warnings <= 1);   // the keys the format does not know, all in one
  XSR_FUZZ_CHECK(a.dimension == 2 || a.dimension == 3);
  if (a.dimension == 2) check(a.s2);
  else check(a.s3);
  return 0;
}
