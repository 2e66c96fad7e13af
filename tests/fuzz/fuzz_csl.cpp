// libFuzzer harness: the .csl reader (parse_csl), the properties of its labels, the input checks
// (merge_duplicate_sections, validate_sections) and a to_csl/parse_csl round trip of what was
// read.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include "fuzz_common.h"
#include "xsr/io/sections_io.h"
#include "xsr/sections/validate_sections.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  xsr::Sections<3> s;
  try {
    s = xsr::parse_csl(text, "fuzz.csl", xsr_fuzz::quiet);
  } catch (const xsr::InputError&) {
    return 0;
  }
  // The reader only returns finite numbers and unit normals.
  for (const auto& sec : s.sections) {
    XSR_FUZZ_CHECK(sec.origin.allFinite());
    XSR_FUZZ_CHECK(std::abs(sec.normal.norm() - 1.0) <= 1e-12);
    for (const auto& c : sec.contours) XSR_FUZZ_CHECK(c.allFinite());
  }
  // Labels: none anywhere, or one per contour everywhere with one of them not 1; none negative.
  bool any = false, other = false;
  for (const auto& sec : s.sections) {
    any = any || !sec.labels.empty();
    for (int l : sec.labels) {
      XSR_FUZZ_CHECK(l >= 0);
      other = other || l != 1;
    }
  }
  XSR_FUZZ_CHECK(any == other);
  if (any)
    for (const auto& sec : s.sections) XSR_FUZZ_CHECK(sec.labels.size() == sec.contours.size());
  // What the writer makes, the reader takes back: same planes, same contour sizes, labels
  // (when there are labels) of the same count; a file without labels stays without.
  const xsr::Sections<3> back = xsr::parse_csl(xsr::to_csl(s), "round trip", xsr_fuzz::quiet);
  XSR_FUZZ_CHECK(back.sections.size() == s.sections.size());
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    XSR_FUZZ_CHECK(back.sections[k].contours.size() == s.sections[k].contours.size());
    for (std::size_t c = 0; c < s.sections[k].contours.size(); ++c)
      XSR_FUZZ_CHECK(back.sections[k].contours[c].rows() == s.sections[k].contours[c].rows());
    if (!any) XSR_FUZZ_CHECK(back.sections[k].labels.empty());
    if (!back.sections[k].labels.empty())
      XSR_FUZZ_CHECK(back.sections[k].labels.size() == back.sections[k].contours.size());
  }
  try {
    xsr::merge_duplicate_sections(s, "fuzz.csl", {}, xsr_fuzz::quiet);
    xsr::validate_sections(s, "fuzz.csl", {}, xsr_fuzz::quiet);
  } catch (const xsr::InputError&) {
  }
  return 0;
}
