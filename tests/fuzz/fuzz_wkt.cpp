// libFuzzer harness: the WKT reader (parse_wkt). What it accepts is valid with positive area,
// and to_wkt of it reads back.
#include <cstddef>
#include <cstdint>
#include <string>
#include "fuzz_common.h"
#include "xsr/io/shape_wkt.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  xsr::MultiPolygon2 m;
  try {
    m = xsr::parse_wkt(text, "fuzz.wkt");
  } catch (const xsr::InputError&) {
    return 0;
  }
  XSR_FUZZ_CHECK(xsr::bg::is_valid(m));
  XSR_FUZZ_CHECK(xsr::bg::area(m) > 0);
  const xsr::MultiPolygon2 back = xsr::parse_wkt(xsr::to_wkt(m), "round trip");
  XSR_FUZZ_CHECK(xsr::bg::num_points(back) == xsr::bg::num_points(m));
  return 0;
}
