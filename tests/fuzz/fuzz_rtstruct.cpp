// libFuzzer harness: the DICOM RT Structure Set reader (parse_rtstruct_rois, then parse_rtstruct
// for no ROI, every ROI as a label, and for each of the first four ROIs it lists, by number),
// the properties of what it returns (labels included), and the input checks
// (merge_duplicate_sections, validate_sections). Seeds: tests/fuzz/corpus/rtstruct, written by
// tests/io/sections_rtstruct.cpp ("rtstruct: fuzz seeds").
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dcmtk/config/osconfig.h"
#include "dcmtk/oflog/oflog.h"

#include "fuzz_common.h"
#include "xsr/io/sections_io.h"
#include "xsr/sections/validate_sections.h"

namespace {

// What the reader promises: finite numbers, unit normals, at least 3 points per contour, every
// point on its section's plane, at least one contour per section.
// Labels: none when an ROI is picked; else none, or per contour the number of one of the ROIs
// listed, 1 to 65535, in every section.
void check(const xsr::Sections<3>& s, const std::vector<long>& numbers, bool picked) {
  XSR_FUZZ_CHECK(!s.sections.empty());
  const bool labelled = !s.sections.front().labels.empty();
  XSR_FUZZ_CHECK(!(picked && labelled));
  for (const auto& sec : s.sections) {
    XSR_FUZZ_CHECK(sec.labels.size() == (labelled ? sec.contours.size() : 0));
    for (int l : sec.labels) {
      XSR_FUZZ_CHECK(l >= 1 && l <= 65535);
      XSR_FUZZ_CHECK(std::find(numbers.begin(), numbers.end(), long(l)) != numbers.end());
    }
    XSR_FUZZ_CHECK(sec.origin.allFinite());
    XSR_FUZZ_CHECK(std::abs(sec.normal.norm() - 1.0) <= 1e-12);
    XSR_FUZZ_CHECK(!sec.contours.empty());
    for (const auto& c : sec.contours) {
      XSR_FUZZ_CHECK(c.rows() >= 3);
      XSR_FUZZ_CHECK(c.allFinite());
      for (Eigen::Index i = 0; i < c.rows(); ++i) {
        const xsr::Vec<3> p = c.row(i).transpose();
        const double scale = p.cwiseAbs().maxCoeff() + sec.origin.cwiseAbs().maxCoeff();
        XSR_FUZZ_CHECK(std::abs(sec.normal.dot(p - sec.origin)) <= 1e-12 * scale + 1e-300);
      }
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  // DCMTK's logger would print its diagnostics of every broken input.
  static const bool quiet_dcmtk = [] {
    OFLog::configure(OFLogger::OFF_LOG_LEVEL);
    return true;
  }();
  (void)quiet_dcmtk;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::vector<std::string> picks = {""};
  std::vector<long> numbers;
  try {
    for (const xsr::RtstructRoi& r : xsr::parse_rtstruct_rois(bytes, "fuzz.dcm")) {
      numbers.push_back(r.number);
      if (picks.size() <= 4) picks.push_back(std::to_string(r.number));
    }
  } catch (const xsr::InputError&) {
    return 0;
  }
  for (const std::string& roi : picks) {
    xsr::Sections<3> s;
    try {
      s = xsr::parse_rtstruct(bytes, "fuzz.dcm", roi, xsr_fuzz::quiet);
    } catch (const xsr::InputError&) {
      continue;
    }
    XSR_FUZZ_CHECK(s.source == "fuzz.dcm");
    check(s, numbers, !roi.empty());
    try {
      xsr::merge_duplicate_sections(s, "fuzz.dcm", {}, xsr_fuzz::quiet);
      xsr::validate_sections(s, "fuzz.dcm", {}, xsr_fuzz::quiet);
    } catch (const xsr::InputError&) {
    }
  }
  return 0;
}
