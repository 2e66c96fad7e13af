// Regression tests for what the fuzzers of tests/fuzz/ found (`make fuzz`): each case is the
// minimized input of one finding, and asserts that it is now refused as an InputError that
// names the place, rather than crashing or escaping as another exception type.
#include <doctest/doctest.h>

#include <exception>
#include <functional>
#include <string>
#include <vector>
#include "mesh_checks.h"
#include "xsr/core/error.h"
#include "xsr/reconstruct.h"
#include "xsr/io/sections_io.h"
#include "xsr/io/shape_wkt.h"
#include "xsr/sections/validate_sections.h"

using namespace xsr;

namespace {

// "input error: <message>" for an InputError, "other: <what>" for any other exception, "" for none.
std::string outcome(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return std::string("input error: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("other: ") + e.what();
  }
  return "";
}

bool has(const std::string& s, const std::string& part) { return s.find(part) != std::string::npos; }

// The outcome of reconstructing a 3D JSON input (at resolution 10 unless told) on one thread,
// warnings dropped; the result in *out.
std::string reconstruct_3(const std::string& text, const std::string& name, Result<3>* out = nullptr, int resolution = 10) {
  AnySections a = parse_sections_json(text, name);
  REQUIRE(a.dimension == 3);
  Options o;
  o.resolution = resolution;
  o.threads = 1;
  o.warning = [](const std::string&) {};
  Result<3> r;
  const std::string what = outcome([&] { r = reconstruct<3>(a.s3, o); });
  if (out) *out = std::move(r);
  return what;
}

// What "reconstructs" means here: no exception, and a closed, oriented, manifold surface.
void check_reconstructed(const std::string& what, const Result<3>& r) {
  CHECK(what == "");
  CHECK(r.F.rows() > 0);
  CHECK(test::closed_oriented_manifold(test::mesh_of(r)));
}

}  // namespace

TEST_CASE("fuzz wkt: huge coordinates are an input error naming the point, not a Boost overflow") {
  // fuzz_wkt crash-c0bf034b: bg::is_valid threw boost::numeric::positive_overflow.
  const std::string r = outcome([] { parse_wkt("POLYGON((0 0,1e308 0,0e308 1e308,0 5))", "huge.wkt"); });
  CHECK(has(r, "input error: huge.wkt: polygon 0, ring 0, point 1"));
}

TEST_CASE("fuzz wkt: a non-finite coordinate is named by its point") {
  const std::string r = outcome([] { parse_wkt("POLYGON((0 0,1 0,1 1,0 1,0 0),(0.2 0.2,0.2 0.4,nan 0.4,0.2 0.2))", "nan.wkt"); });
  CHECK(has(r, "input error: nan.wkt: polygon 0, ring 1, point 2"));
  CHECK(has(r, "not finite"));
}

TEST_CASE("fuzz wkt: coordinates up to the supported magnitude read, beyond it are refused") {
  const MultiPolygon2 m = parse_wkt("POLYGON((0 0,1e15 0,1e15 1e15,0 0))", "big.wkt");
  CHECK(bg::area(m) > 0);
  // 1e19 is where Boost.Geometry's rescaling overflowed.
  CHECK(has(outcome([] { parse_wkt("POLYGON((0 0,1e19 0,1e19 1e19,0 0))", "big.wkt"); }), "input error: big.wkt: polygon 0, ring 0, point 1"));
}

TEST_CASE("fuzz csl: a huge vertex count is an input error naming the section, not a signed overflow") {
  // fuzz_csl crash-a03d9405: can_hold(3 * nv) overflowed a long (UBSan: signed integer overflow).
  const std::string r = outcome([] { parse_csl("CSLC\n1 2\n1 7777777777777777773 0 0 0 1 0\n0 0 0\n", "big.csl"); });
  CHECK(has(r, "input error: big.csl: section 0 (plane 1)"));
  CHECK(has(r, "too short for 7777777777777777773 vertices"));
}

TEST_CASE("fuzz csl: the largest count a long holds is refused the same way") {
  const std::string r = outcome([] { parse_csl("CSLC\n1 2\n1 9223372036854775807 0 0 0 1 0\n", "max.csl"); });
  CHECK(has(r, "input error: max.csl: section 0 (plane 1)"));
}

// validate_sections tolerates consecutive repeated contour points with a warning
// (validate_sections.h); mesh_cell_boundaries used to throw "face mesh: vertices N and M
// coincide" on them, so the command line exited 1 on input it accepted. reconstruct now drops
// the repeats first. fuzz_reconstruct crash-b3b11044, minimized by hand.
TEST_CASE("fuzz reconstruct: a contour with a repeated consecutive point reconstructs") {
  const std::string text =
      R"({"dimension": 3, "sections": [{"origin": [0, 0, 0], "normal": [0, 0, 1],)"
      R"( "contours": [[[0, 0, 0], [1, 0, 0], [1, 0, 0], [0, 1, 0]]]}]})";
  AnySections a = parse_sections_json(text, "repeat.json");
  REQUIRE(a.dimension == 3);
  std::vector<std::string> warnings;
  validate_sections(a.s3, "repeat.json", {}, [&](const std::string& m) { warnings.push_back(m); });
  REQUIRE(warnings.size() == 2);   // accepted, with a warning (and that one section alone has contours)
  CHECK(has(warnings[0], "repeat consecutive points"));
  Result<3> res;
  const std::string r = reconstruct_3(text, "repeat.json", &res);
  check_reconstructed(r, res);   // accepted input must reconstruct
}

// Contours that, split where other sections cross them, make crossing edges on a face: CGAL's
// constrained triangulation threw its own exception, which left the library as no InputError
// (the command line exited 1 with "Unauthorized intersections of constraints").
// fuzz_reconstruct crash-69572cd9.
TEST_CASE("fuzz reconstruct: face-mesh edges that cross are an input error naming the section") {
  const std::string text =
      R"({"dimension": 3, "sections": [)"
      R"({"origin": [0, 0, 0], "normal": [0, 0, 1], "contours": [)"
      R"([[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0]], [[1, 1, 0], [1, 3, 0], [3, 3, 0], [3, 0, 0]]]},)"
      R"({"origin": [2, 2, 0], "normal": [0, 1, 0], "contours": [[[0, 2, -1], [4, 2, -1], [4, 2, 0], [0, 2, 1]]]},)"
      R"({"origin": [2, 2, 0.5], "normal": [1, 1, 8.3], "contours": []}],)"
      R"( "domain": {"min": [-0, -0, -2], "max": [5, 5, 2]}})";
  const std::string r = reconstruct_3(text, "cross.json");
  CHECK(has(r, "input error"));
  CHECK(has(r, "section 0"));
  CHECK(has(r, "cross each other"));
}

// Boost's WKT reader accepted empty coordinates; with them, is_valid reached signed overflow in
// its integer rescaling (fuzz_wkt, minimized). Both are refused or gone now.
TEST_CASE("fuzz wkt: empty coordinates are malformed WKT") {
  for (const char* text : {"MULTIPOLYGON(((9,,3 2)(,9000000,2 2)))", "POLYGON((0 0,1 0,1 1,))", "POLYGON((,0 0,1 0,1 1))"}) {
    CAPTURE(text);
    const std::string r = outcome([&] { parse_wkt(text, "e.wkt"); });
    CHECK(has(r, "input error"));
    CHECK(has(r, "e.wkt"));
    CHECK(has(r, "malformed WKT"));
  }
}

// Contours lying along the domain's side (collinear with arrangement edges, the case of a user
// domain that touches them): their vertices on those edges were missed, and the face mesh met
// two vertices at one point (fuzz_reconstruct crash-71668c79).
TEST_CASE("fuzz reconstruct: contours along the domain's boundary reconstruct") {
  const std::string text = R"({"dimension": 3, "sections": [
 {"origin": [0, 0, 0], "normal": [0, 0, 1], "contours": [
   [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0]], [[1, 1, 0], [1, 3, 0], [3, 3, 0], [3, 1, 0]]]},
 {"origin": [2, 2, 0], "normal": [0, 1, 0], "contours": [[[0, 2, -1], [4, 2, -1], [4, 2, 1], [0, 2, 1]]]},
 {"origin": [2, 2, 0.5], "normal": [1, 1, 0.3], "contours": []}],
 "domain": {"min": [-0, -1, -2], "max": [5, 5, 2]}})";
  Result<3> res;
  const std::string r = reconstruct_3(text, "side.json", &res, 12);
  check_reconstructed(r, res);
}

// A user domain without volume, or one that does not hold the contours, is refused by
// validate_sections (fuzz_reconstruct: it reached the face mesher as coincident vertices).
TEST_CASE("fuzz reconstruct: a flat domain or contours outside the domain are input errors") {
  const std::string flat = R"({"dimension": 3, "sections": [{"origin": [0, 0, 0], "normal": [0, 0, 1],
    "contours": [[[0, 0, 0], [1, 0, 0], [0, 1, 0]]]}], "domain": {"min": [0, -1, -1], "max": [0, 2, 1]}})";
  AnySections a = parse_sections_json(flat, "flat.json");
  const std::string r = outcome([&] { validate_sections(a.s3, "flat.json"); });
  CHECK(has(r, "input error"));
  CHECK(has(r, "flat.json"));
  CHECK(has(r, "domain"));
  const std::string outside = R"({"dimension": 3, "sections": [{"origin": [0, 0, 0], "normal": [0, 0, 1],
    "contours": [[[0, 0, 0], [4, 0, 0], [0, 1, 0]]]}], "domain": {"min": [-1, -1, -1], "max": [2, 2, 1]}})";
  a = parse_sections_json(outside, "out.json");
  const std::string q = outcome([&] { validate_sections(a.s3, "out.json"); });
  CHECK(has(q, "input error"));
  CHECK(has(q, "section 0, contour 0"));
  CHECK(has(q, "outside the domain"));
}

// fuzz_reconstruct crash-f034957f: a self-crossing contour repaired beside contours of other
// labels that cross it. The check after the repair took those crossings for its own failure
// and indexed no group (an out-of-range index under UBSan, std::bad_alloc without it); contours
// of different labels may cross, so only same-label meetings count.
TEST_CASE("fuzz reconstruct: a repaired contour beside crossing contours of other labels reconstructs") {
  const std::string text =
      R"({"dimension": 3, "sections": [)"
      R"({"origin": [0, 0, 0.5], "normal": [0, 0, 1], "contours": [)"
      R"({"points": [[0, 0, 0.5], [1, 0, 0.5], [1, 1, 0.5], [0, 1, 0.5]], "label": 1},)"
      R"({"points": [[5, 0, 0.5], [2, 0, 0.5], [2, 1, 0.5], [1, 1, 0.5]], "label": 2},)"
      R"({"points": [[5.2, 0.2, 0.5], [0.6, 0.2, 0.5], [0.6, 0.6, 0.5]], "label": 3}]},)"
      R"({"origin": [0, 0.5, 0], "normal": [0, 1, 0], "contours": [)"
      R"({"points": [[0, 0.5, 0], [0, 0.5, 1], [1.5, 0.5, 1], [1.5, 0.5, 0]], "label": 2},)"
      R"({"points": [[1.2, 0.5, 0.1], [1.2, 0.5, 0.9], [2, 0.5, 0.9], [2, 0.5, 1.1]], "label": 1}]}]})";
  Result<3> res;
  // (at resolution 10 the labels are thinner than a spacing and vanish, with a warning)
  const std::string r = reconstruct_3(text, "labels.json", &res, 40);
  check_reconstructed(r, res);
}

// fuzz_reconstruct crash-40c0c461: an empty section whose plane lies far outside the domain.
// The conforming extraction converted the plane's grid layers (1.7e14 spacings away) to int, an
// overflow. The output lies in the domain, so such a plane holds without a word and changes
// nothing: the same surface as without it.
TEST_CASE("fuzz reconstruct: an empty section whose plane misses the domain changes nothing") {
  const std::string text = R"({"dimension": 3, "sections": [
 {"origin": [1, 0, 0], "normal": [0, 0, 1], "contours":
 [   [[0, 0, 0], [4, 0, 0], [4, 4, 0], [0, 4, 0]], [[1, 1, 0], [1, 3, 0], [4, 3, 0], [2, 1, 0]]]},
 {"origin": [1, 2, 0], "normal": [0, 1, 0], "contours": [[[0, 2, -1], [4, 2, -1], [4, 2, 1], [0, 2, 1]]]},
 {"origin": [91531043472032, 2, 0.2], "normal": [1, 1, 0.3], "contours": []}],
 "domain": {"min": [-1, -1, -2], "max": [5, 5, 2]}})";
  AnySections a = parse_sections_json(text, "far.json");
  REQUIRE(a.dimension == 3);
  Options o;
  o.resolution = 10;
  o.threads = 1;
  o.warning = [](const std::string&) {};
  Result<3> with;
  CHECK(outcome([&] { with = reconstruct<3>(a.s3, o); }) == "");
  a.s3.sections.pop_back();
  const Result<3> without = reconstruct<3>(a.s3, o);
  REQUIRE(with.F.rows() > 0);
  CHECK(with.V == without.V);
  CHECK(with.F == without.F);
}
