#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include "scratch_dir.h"
#include "xsr/core/error.h"
#include "xsr/io/shape_wkt.h"

using namespace xsr;

namespace {
std::string wkt_error(const std::string& text) {
  try {
    parse_wkt(text, "shape.wkt");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }
}  // namespace

TEST_CASE("shape_wkt: a POLYGON with a hole reads as a valid one-polygon multipolygon") {
  const MultiPolygon2 m = parse_wkt("POLYGON((0 0,4 0,4 4,0 4,0 0),(1 1,1 3,3 3,3 1,1 1))", "p.wkt");
  REQUIRE(m.size() == 1);
  CHECK(m[0].inners().size() == 1);
  CHECK(bg::is_valid(m));
  CHECK(bg::area(m) == doctest::Approx(12));
}

TEST_CASE("shape_wkt: orientation and closure are corrected before validation") {
  // Clockwise outer ring, counter-clockwise hole, rings not closed, lower-case keyword.
  const MultiPolygon2 m = parse_wkt("multipolygon(((0 0,0 4,4 4,4 0)),((10 0,10 2,12 2,12 0),(10.5 0.5,11.5 0.5,11.5 1.5,10.5 1.5)))", "m.wkt");
  REQUIRE(m.size() == 2);
  CHECK(bg::is_valid(m));
  CHECK(bg::area(m) == doctest::Approx(16 + 4 - 1));
  CHECK(bg::area(m[0].outer()) > 0);   // counter-clockwise after correction
  CHECK(bg::equals(m[0].outer().front(), m[0].outer().back()));
}

TEST_CASE("shape_wkt: write then read gives the same coordinates") {
  MultiPolygon2 m = parse_wkt("POLYGON((0.1 0.2,4.000000000000001 0,3.3333333333333335 4,0 4.7,0.1 0.2))", "q.wkt");
  const xsr::test::ScratchDir dir("xsr_tests_shape_wkt");
  const auto path = (dir.path() / "q.wkt").string();
  write_wkt(path, m);
  const MultiPolygon2 r = read_wkt(path);
  REQUIRE(r.size() == 1);
  REQUIRE(r[0].outer().size() == m[0].outer().size());
  for (std::size_t i = 0; i < r[0].outer().size(); ++i) {
    CHECK(r[0].outer()[i].x() == m[0].outer()[i].x());
    CHECK(r[0].outer()[i].y() == m[0].outer()[i].y());
  }
}

TEST_CASE("shape_wkt: errors name the file and the problem") {
  CHECK(has(wkt_error("POLYGON((0 0,1 0,1 1"), "shape.wkt: malformed WKT"));
  CHECK(has(wkt_error("LINESTRING(0 0,1 1)"), "expected a WKT POLYGON or MULTIPOLYGON"));
  CHECK(has(wkt_error("MULTIPOLYGON EMPTY"), "empty"));
  const std::string bow = wkt_error("POLYGON((0 0,4 0,4 4,3 -1,0 4,0 0))");
  CHECK(has(bow, "shape.wkt: invalid shape"));
  CHECK(has(bow, "self-intersection"));
  try {
    read_wkt("/nonexistent/x.wkt");
    CHECK(false);
  } catch (const InputError& e) {
    CHECK(has(e.what(), "/nonexistent/x.wkt: cannot read"));
  }
}
