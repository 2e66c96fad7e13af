#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>
#include "scratch_dir.h"
#include "sections_checks.h"
#include "xsr/core/error.h"
#include "xsr/io/sections_io.h"

using namespace xsr;
using test::has;
using test::input_error;
using test::ring;
using test::square;

namespace {


Points<3> reversed(const Points<3>& P) { return P.colwise().reverse(); }

// Twice the area vector (Newell): its direction is the side from which P runs counter-clockwise.
Vec<3> area_vector(const Points<3>& P) {
  Vec<3> a = Vec<3>::Zero();
  for (Eigen::Index i = 0; i < P.rows(); ++i) {
    const Vec<3> p = P.row(i).transpose(), q = P.row((i + 1) % P.rows()).transpose();
    a += p.cross(q);
  }
  return a;
}

// The same closed polygon, in either direction and from any starting point, within tol.
bool same_ring(const Points<3>& A, const Points<3>& B, double tol) {
  if (A.rows() != B.rows()) return false;
  const Eigen::Index n = A.rows();
  for (int dir : {1, -1})
    for (Eigen::Index s = 0; s < n; ++s) {
      bool ok = true;
      for (Eigen::Index i = 0; i < n && ok; ++i)
        ok = (A.row(i) - B.row(((s + dir * i) % n + n) % n)).norm() <= tol;
      if (ok) return true;
    }
  return false;
}

std::string temp_path(const std::string& file) {
  static const test::ScratchDir dir("xsr_tests_sections_io");
  return (dir.path() / file).string();
}

Sections<3> sample_3d() {
  Sections<3> s;
  Section<3> a;
  a.origin = Vec<3>(0.1, -0.2, 0.3);
  a.normal = Vec<3>(0, 0, 1);
  a.contours.push_back(square(0.1, 0.2, 1.0 / 3.0, 0.3));
  a.contours.push_back(reversed(square(0.1, 0.2, 0.1, 0.3)));
  s.sections.push_back(a);
  Section<3> b;   // tilted plane through (0.2, 0, 0) that misses the shape: no contours
  b.origin = Vec<3>(0.2, 0, 0);
  b.normal = Vec<3>(1, 2, -2).normalized();
  s.sections.push_back(b);
  s.domain = Box<3>(Vec<3>(-1, -1, -1), Vec<3>(1, 1.5, 2));
  return s;
}

std::string json3(const std::string& sections) { return "{\"dimension\": 3, \"sections\": [" + sections + "]}"; }
const std::string kGood3 = "{\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], \"contours\": [[[0,0,0],[1,0,0],[0,1,0]]]}";

}  // namespace

TEST_CASE("sections_io: a 3D JSON round trip gives bit-identical sections") {
  const Sections<3> s = sample_3d();
  std::vector<std::string> warnings;
  const AnySections r = parse_sections_json(to_json(s), "mem.json", [&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.empty());   // the writer uses the format's keys only
  REQUIRE(r.dimension == 3);
  REQUIRE(r.s3.sections.size() == s.sections.size());
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    CHECK(r.s3.sections[k].origin == s.sections[k].origin);
    CHECK(r.s3.sections[k].normal.isApprox(s.sections[k].normal, 1e-15));
    REQUIRE(r.s3.sections[k].contours.size() == s.sections[k].contours.size());
    for (std::size_t c = 0; c < s.sections[k].contours.size(); ++c)
      CHECK(r.s3.sections[k].contours[c] == s.sections[k].contours[c]);
  }
  REQUIRE(r.s3.domain.has_value());
  CHECK(r.s3.domain->min() == s.domain->min());
  CHECK(r.s3.domain->max() == s.domain->max());
}

// A misspelt optional key would be lost without a word: keys the format does not know, at every
// level, are counted in one warning that names the first three and where they are; the file
// still reads, without them.
TEST_CASE("sections_io: JSON keys the format does not know are ignored with one warning") {
  const std::string text =
      R"({"dimension": 3, "domian": {"min": [0, 0, 0], "max": [1, 1, 1]}, "sections": [)"
      R"({"origin": [0, 0, 0], "normal": [0, 0, 1], "note": "axial",)"
      R"( "contours": [{"points": [[0, 0, 0], [1, 0, 0], [0, 1, 0]], "lable": 2}]}],)"
      R"( "domain": {"min": [-1, -1, -1], "max": [2, 2, 2], "margin": 1}, "units": "mm"})";
  std::vector<std::string> warnings;
  const AnySections r = parse_sections_json(text, "typo.json", [&](const std::string& w) { warnings.push_back(w); });
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0].find("typo.json: 5 keys that the format does not know, ignored: ") == 0);
  // nlohmann keeps an object's keys sorted: "domian" and "units" at the top level come first
  CHECK(warnings[0].find("\"domian\" (top level), \"units\" (top level), \"note\" (section 0) and 2 more") !=
        std::string::npos);
  REQUIRE(r.dimension == 3);
  CHECK(r.s3.sections[0].labels.empty());   // "lable" is no label: label 1
  REQUIRE(r.s3.domain.has_value());
  CHECK(r.s3.domain->min() == Vec<3>(-1, -1, -1));
  // One unknown key, inside a contour object: named with its contour.
  warnings.clear();
  parse_sections_json(R"({"dimension": 2, "sections": [{"origin": [0, 0], "normal": [0, 1],)"
                      R"( "contours": [{"points": [[0, 0], [1, 0]], "labels": 2}]}]})",
                      "one.json", [&](const std::string& w) { warnings.push_back(w); });
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == "one.json: 1 key that the format does not know, ignored: \"labels\" (section 0, contour 0)");
}

TEST_CASE("sections_io: a 2D JSON file round trips through the file system") {
  Sections<2> s;
  Section<2> a;
  a.origin = Vec<2>(0.5, 0.1);
  a.normal = Vec<2>(0.6, 0.8);
  Points<2> iv(2, 2);
  iv << 0.5 - 0.8 * 0.3, 0.1 + 0.6 * 0.3, 0.5 + 0.8 * 0.7, 0.1 - 0.6 * 0.7;
  a.contours.push_back(iv);
  s.sections.push_back(a);
  s.sections.push_back(Section<2>());   // a line that misses the shape
  const std::string path = temp_path("two.json");
  write_sections(path, s);
  const AnySections r = read_any_sections(path);
  REQUIRE(r.dimension == 2);
  CHECK(r.s2.source == path);
  REQUIRE(r.s2.sections.size() == 2);
  CHECK(r.s2.sections[0].origin == a.origin);
  CHECK(r.s2.sections[0].contours.at(0) == iv);
  CHECK(r.s2.sections[1].contours.empty());
  CHECK(!r.s2.domain.has_value());
  const Sections<2> r2 = read_sections<2>(path);
  CHECK(r2.sections.size() == 2);
  CHECK(r2.source == path);
  CHECK(has(input_error([&] { read_sections<3>(path); }), "2D"));
}

TEST_CASE("sections_io: normals are normalised on read") {
  const AnySections r = parse_sections_json(
      json3("{\"origin\": [0, 0, 1], \"normal\": [0, 3, 4], \"contours\": []}"), "n.json");
  CHECK(r.s3.sections.at(0).normal.isApprox(Vec<3>(0, 0.6, 0.8), 1e-15));
}

TEST_CASE("sections_io: JSON errors name the file, the section and the problem") {
  auto err = [](const std::string& text) { return input_error([&] { parse_sections_json(text, "in.json"); }); };
  std::string m;

  m = err("{\"dimension\": 3, \"sections\": [");
  CHECK(has(m, "in.json"));
  CHECK(has(m, "malformed JSON"));
  CHECK(has(m, "line 1"));

  m = err(json3(kGood3 + ", {\"origin\": [0, 0, 1], \"contours\": []}"));
  CHECK(has(m, "in.json: section 1"));
  CHECK(has(m, "missing field \"normal\""));

  m = err(json3("{\"origin\": \"here\", \"normal\": [0, 0, 1], \"contours\": []}"));
  CHECK(has(m, "section 0"));
  CHECK(has(m, "origin must be an array"));

  m = err("{\"dimension\": 4, \"sections\": []}");
  CHECK(has(m, "in.json"));
  CHECK(has(m, "dimension"));

  m = err(json3(kGood3 + ", {\"origin\": [0, 0], \"normal\": [0, 0, 1], \"contours\": []}"));
  CHECK(has(m, "section 1"));
  CHECK(has(m, "origin has 2 numbers; expected 3"));

  m = err(json3(kGood3 + ", " + kGood3 + ", {\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], " +
                "\"contours\": [[[0, 0, 0], [1e999, 0, 0], [0, 1, 0]]]}"));
  CHECK(has(m, "section 2, contour 0"));
  CHECK(has(m, "point 1[0] is not a finite number (1e999)"));

  m = err(json3("{\"origin\": [0, 0, 0], \"normal\": [0, -1e400, 0], \"contours\": []}"));
  CHECK(has(m, "section 0"));
  CHECK(has(m, "not a finite number"));

  m = err(json3(kGood3 + ", {\"origin\": [0, 0, 1], \"normal\": [0, 0, 0], \"contours\": []}"));
  CHECK(has(m, "section 1"));
  CHECK(has(m, "normal is zero"));

  m = err("{\"dimension\": 2, \"sections\": [{\"origin\": [0, 0], \"normal\": [0, 1], "
          "\"contours\": [[[0, 0], [1, 0]], [[2, 0], [3, 0], [4, 0]]]}]}");
  CHECK(has(m, "section 0, contour 1"));
  CHECK(has(m, "exactly 2 points"));

  m = err("{\"dimension\": 3, \"sections\": [], \"domain\": {\"min\": [0, 0, 0], \"max\": [1, -1, 1]}}");
  CHECK(has(m, "domain"));
  CHECK(has(m, "min exceeds max"));

  // A string that happens to look like an overflowing number is not touched.
  m = err("{\"note\": \"1e999\", \"dimension\": 3, \"sections\": [{\"origin\": [0, 0, 1e999], "
          "\"normal\": [0, 0, 1], \"contours\": []}]}");
  CHECK(has(m, "section 0"));
  CHECK(has(m, "origin[2] is not a finite number"));
}

TEST_CASE("sections_io: file-level errors") {
  CHECK(has(input_error([] { read_any_sections("/nonexistent/dir/x.json"); }), "/nonexistent/dir/x.json: cannot read"));
  CHECK(has(input_error([] { read_sections<3>("/nonexistent/dir/x.json"); }), "/nonexistent/dir/x.json: cannot read"));
  CHECK(has(input_error([] { read_any_sections("sections.txt"); }), "expected .json, .csl or .dcm"));
  Sections<2> s2;
  CHECK(has(input_error([&] { write_sections(temp_path("a.csl"), s2); }), "3D sections only"));
}

TEST_CASE("sections_io: reading CSL") {
  const std::string csl =
      "CSLC\n2 2\n\n"
      "1 8 2 0 0 2 -1\n\n"   // z = 0.5, written with a non-unit normal
      "0 0 0.5\n2 0 0.5\n2 2 0.5\n0 2 0.5\n"
      "0.5 0.5 0.5\n0.5 1.5 0.5\n1.5 1.5 0.5\n1.5 0.5 0.5\n\n"
      "4 1 0 1 2 3\n4h0 1 4 5 6 7\n\n"
      "2 0 0 1 0 0 -3\n";   // x = 3, misses the shape
  const Sections<3> s = parse_csl(csl, "m.csl");
  REQUIRE(s.sections.size() == 2);
  CHECK(s.sections[0].normal.isApprox(Vec<3>(0, 0, 1), 1e-15));
  CHECK(s.sections[0].origin.isApprox(Vec<3>(1, 1, 0.5), 1e-15));   // centroid of the 8 vertices
  REQUIRE(s.sections[0].contours.size() == 2);
  CHECK(s.sections[0].contours[0] == square(1, 1, 1, 0.5));
  CHECK(s.sections[0].contours[1](1, 1) == 1.5);
  CHECK(s.sections[1].contours.empty());
  CHECK(s.sections[1].origin.isApprox(Vec<3>(3, 0, 0), 1e-15));   // closest to 0: no vertices
}

TEST_CASE("sections_io: off-plane CSL vertices are projected, with a warning") {
  std::vector<std::string> warnings;
  const Sections<3> s = parse_csl("CSLC\n1 2\n1 3 1 0 0 1 -0.86\n0 0 0.8636\n1 0 0.8636\n0 1 0.8636\n3 1 0 1 2\n", "p.csl",
                                  [&](const std::string& m) { warnings.push_back(m); });
  REQUIRE(s.sections.size() == 1);
  for (Eigen::Index i = 0; i < 3; ++i) CHECK(s.sections[0].contours[0](i, 2) == doctest::Approx(0.86).epsilon(1e-14));
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "p.csl"));
  CHECK(has(warnings[0], "projected"));
}

TEST_CASE("sections_io: writing CSL orients rings and names hole parents by nesting") {
  // A (outer) > B (hole) > C (island) > E (hole), and D, a separate outer ring; all written in
  // the wrong direction or with mixed directions.
  Section<3> sec;
  sec.normal = Vec<3>(0, 0, -1);   // seen from below: counter-clockwise there is clockwise from +z
  sec.origin = Vec<3>(0, 0, 2);
  const Points<3> A = square(0, 0, 10, 2), B = square(0, 0, 8, 2), C = square(0, 0, 6, 2),
                  D = square(30, 0, 3, 2), E = reversed(square(1, 1, 2, 2));
  sec.contours = {E, C, A, D, B};
  Sections<3> s;
  s.sections.push_back(sec);
  const std::string text = to_csl(s);
  // Component lines, in the order of the contours: E is a hole of C (index 1), B of A (index 2).
  CHECK(has(text, "\n4h1 1 0 1 2 3\n4 1 4 5 6 7\n4 1 8 9 10 11\n4 1 12 13 14 15\n4h2 1 16 17 18 19\n"));
  const Sections<3> r = parse_csl(text, "w.csl");
  REQUIRE(r.sections.size() == 1);
  REQUIRE(r.sections[0].contours.size() == 5);
  const bool outer[5] = {false, true, true, true, false};
  for (std::size_t c = 0; c < 5; ++c) {
    const double side = area_vector(r.sections[0].contours[c]).dot(sec.normal);
    CHECK_MESSAGE((outer[c] ? side > 0 : side < 0), "contour " << c);
    CHECK(same_ring(r.sections[0].contours[c], sec.contours[c], 1e-12));
  }
}

TEST_CASE("sections_io: CSL write then read gives the same sections") {
  Sections<3> s = sample_3d();
  // A tilted plane with a triangle on it, in both directions.
  Section<3> t;
  t.normal = Vec<3>(1, 2, -2).normalized();
  t.origin = Vec<3>(0.2, 0, 0) + 0.25 * t.normal;
  const Vec<3> u = Vec<3>(2, -1, 0).normalized(), v = t.normal.cross(u);
  t.contours.push_back(ring({t.origin, t.origin + 0.5 * u, t.origin + 0.5 * v}));
  t.contours.push_back(ring({t.origin - 0.1 * u, t.origin - 0.5 * v, t.origin - 0.5 * u}));
  s.sections.push_back(t);
  const std::string path = temp_path("round.csl");
  write_sections(path, s);
  const Sections<3> r = read_sections<3>(path);
  CHECK(r.source == path);
  REQUIRE(r.sections.size() == s.sections.size());
  for (std::size_t k = 0; k < s.sections.size(); ++k) {
    const Section<3>& a = s.sections[k];
    const Section<3>& b = r.sections[k];
    CHECK(b.normal.isApprox(a.normal, 1e-15));
    CHECK(std::abs(a.normal.dot(b.origin - a.origin)) < 1e-14);   // the same plane
    REQUIRE(b.contours.size() == a.contours.size());
    for (std::size_t c = 0; c < a.contours.size(); ++c) {
      CHECK(same_ring(b.contours[c], a.contours[c], 1e-14));
      // Section 0's contour 1 is its hole (clockwise); every other contour is an outer ring.
      const double side = area_vector(b.contours[c]).dot(b.normal);
      CHECK((k == 0 && c == 1 ? side < 0 : side > 0));
    }
  }
  CHECK(!r.domain.has_value());
}

TEST_CASE("sections_io: CSL errors name the file, the section and the problem") {
  auto err = [](const std::string& text) { return input_error([&] { parse_csl(text, "bad.csl"); }); };
  const std::string plane0 = "1 3 1 0 0 1 0\n0 0 0\n1 0 0\n0 1 0\n3 1 0 1 2\n";
  std::string m;

  m = err("CSL\n1 2\n" + plane0);
  CHECK(has(m, "bad.csl"));
  CHECK(has(m, "CSLC"));

  m = err("CSLC\n2 2\n" + plane0 + "2 3 1 0 0 1 -1\n0 0 1\n1 0 1\n");
  CHECK(has(m, "bad.csl: section 1 (plane 2)"));
  CHECK(has(m, "ends early"));

  m = err("CSLC\n1 2\n1 3 1 0 0 1 0\n0 0 0\n1 zero 0\n0 1 0\n3 1 0 1 2\n");
  CHECK(has(m, "section 0 (plane 1)"));
  CHECK(has(m, "line 5"));
  CHECK(has(m, "'zero'"));

  m = err("CSLC\n2 2\n" + plane0 + "2 3 1 0 0 1 -1\n0 0 1\n1 0 1\n0 1 1\n3 1 0 1 3\n");
  CHECK(has(m, "section 1 (plane 2), contour 0"));
  CHECK(has(m, "vertex index 3 is out of range"));

  m = err("CSLC\n1 2\n1 0 0 0 0 0 1\n");
  CHECK(has(m, "section 0 (plane 1)"));
  CHECK(has(m, "normal (A, B, C) is zero"));

  m = err("CSLC\n1 3\n1 3 1 0 0 1 0\n0 0 0\n1 0 0\n0 1 0\n3 -1 0 1 2\n");
  CHECK(has(m, "bad.csl: section 0 (plane 1), contour 0: line 7: label -1 is negative"));

  m = err("CSLC\n1 2\n1 3 1 0 0 1 0\n0 0 0\n1 0 0\n0 1 0\n3h4 1 0 1 2\n");
  CHECK(has(m, "section 0 (plane 1), contour 0"));
  CHECK(has(m, "hole parent 4"));

  m = err("CSLC\n1 2\n" + plane0 + "2 0 0 1 0 0 -3\n");
  CHECK(has(m, "bad.csl"));
  CHECK(has(m, "header says 1 planes"));

  m = err("CSLC\n1 2\n1 999999999999 1 0 0 1 0\n0 0 0\n");   // no allocation for absurd counts
  CHECK(has(m, "section 0 (plane 1)"));
  CHECK(has(m, "too short for 999999999999 vertices"));

  m = err("CSLC\n1 2\n1 3 1 0 0 1 1e999\n");
  CHECK(has(m, "section 0 (plane 1)"));
  CHECK(has(m, "not a finite number"));
}

// ---- Labels (materials) --------------------------------------------------------------------

namespace {

// A plane z = 0.5: a body (label 1) holding an organ (2) with a cavity (a hole: label 2 again)
// and a separate lesion (3); a plane that misses; a plane of label 1 only.
Sections<3> labelled_3d() {
  Sections<3> s;
  Section<3> a;
  a.origin = Vec<3>(0, 0, 0.5);
  a.normal = Vec<3>(0, 0, 1);
  a.contours = {square(0, 0, 10, 0.5), square(-2, 0, 4, 0.5), reversed(square(-2, 0, 1, 0.5)), square(6, 6, 1.0 / 3, 0.5)};
  a.labels = {1, 2, 2, 3};
  s.sections.push_back(a);
  Section<3> b;
  b.origin = Vec<3>(0.2, 0, 0);
  b.normal = Vec<3>(1, 2, -2).normalized();
  s.sections.push_back(b);
  Section<3> c;
  c.origin = Vec<3>(0, 0, 1.5);
  c.normal = Vec<3>(0, 0, 1);
  c.contours = {square(0, 0, 9, 1.5)};
  c.labels = {1};
  s.sections.push_back(c);
  return s;
}

std::string with_contours(const std::string& contours) {
  return json3("{\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], \"contours\": [" + contours + "]}");
}
const std::string kTriangle = "[[0,0,0],[1,0,0],[0,1,0]]";

}  // namespace

TEST_CASE("sections_io: JSON labels round trip in 3D, as objects, bit for bit") {
  const Sections<3> s = labelled_3d();
  const std::string text = to_json(s);
  CHECK(has(text, "{\"label\": 3, \"points\": [["));
  const AnySections r = parse_sections_json(text, "l.json");
  REQUIRE(r.s3.sections.size() == 3);
  for (std::size_t k = 0; k < 3; ++k) {
    INFO("section ", k);
    CHECK(r.s3.sections[k].labels == s.sections[k].labels);
    REQUIRE(r.s3.sections[k].contours.size() == s.sections[k].contours.size());
    for (std::size_t c = 0; c < s.sections[k].contours.size(); ++c)
      CHECK(r.s3.sections[k].contours[c] == s.sections[k].contours[c]);
  }
  // Through the file system, and the writer's refusals.
  const std::string path = temp_path("labels.json");
  write_sections(path, s);
  CHECK(read_sections<3>(path).sections[0].labels == std::vector<int>{1, 2, 2, 3});
  Sections<3> bad = s;
  bad.sections[0].labels.pop_back();
  CHECK(has(input_error([&] { to_json(bad); }), "section 0: 3 labels for 4 contours"));
  bad.sections[0].labels = {1, -1, 2, 3};
  CHECK(has(input_error([&] { to_json(bad); }), "section 0, contour 1: label -1 cannot be written"));
}

// Surface normals: one per contour point, in the contour's object; written back and read bit for
// bit, refused where a .csl file would lose them.
TEST_CASE("sections_io: JSON surface normals round trip; bad ones name the contour") {
  Sections<3> s = sample_3d();
  for (const Points<3>& C : s.sections[0].contours) {
    Points<3> G(C.rows(), 3);
    for (Eigen::Index i = 0; i < C.rows(); ++i) G.row(i) = Vec<3>(0.6, -0.8 * double(i % 2), 0.1 * double(i)).normalized().transpose();
    s.sections[0].surface_normals.push_back(G);
  }
  const std::string text = to_json(s);
  CHECK(has(text, "{\"points\": [["));
  CHECK(has(text, "\"normals\": [["));
  const AnySections r = parse_sections_json(text, "n.json");
  REQUIRE(r.s3.sections.size() == 2);
  CHECK(r.s3.sections[1].surface_normals.empty());
  REQUIRE(r.s3.sections[0].surface_normals.size() == 2);
  for (std::size_t c = 0; c < 2; ++c) {
    CHECK(r.s3.sections[0].contours[c] == s.sections[0].contours[c]);
    CHECK(r.s3.sections[0].surface_normals[c] == s.sections[0].surface_normals[c]);
  }
  CHECK(r.s3.sections[0].labels.empty());
  // With labels too; normals are read as written (validate_sections makes them unit).
  const AnySections l = parse_sections_json(
      json3("{\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], \"contours\": [{\"label\": 2, "
            "\"points\": [[0,0,0],[1,0,0],[0,1,0]], \"normals\": [[0,-3,-4],[2,0,0],[1,1,0]]}]}"),
      "l.json");
  CHECK(l.s3.sections[0].labels == std::vector<int>{2});
  CHECK(l.s3.sections[0].surface_normals[0].row(0) == Eigen::RowVector3d(0, -3, -4));
  CHECK(l.s3.sections[0].surface_normals[0].row(1) == Eigen::RowVector3d(2, 0, 0));

  auto err = [](const std::string& contours) {
    return input_error([&] {
      parse_sections_json(json3("{\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], \"contours\": [" + contours + "]}"),
                          "bad.json");
    });
  };
  const std::string tri = "[[0,0,0],[1,0,0],[0,1,0]]";
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": [[0,-1,0],[1,0,0]]}"),
            "bad.json: section 0, contour 0: has 2 normals for 3 points"));
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": [[0,-1,0],[0,0,0],[1,1,0]]}"),
            "section 0, contour 0: the normal at point 1 is zero"));
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": [[0,-1,0],[1,0,1e999],[1,1,0]]}"),
            "normal 1[2] is not a finite number"));
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": \"up\"}"), "\"normals\" must be an array"));
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": [[0,-1],[1,0],[1,1]]}"), "normal 0 has 2 numbers"));
  CHECK(has(err("{\"points\": " + tri + ", \"normals\": [[0,-1,0],[1,0,0],[1,1,0]]}, " + tri),
            "section 0, contour 1: has no \"normals\" but the section's first contours have them"));
  CHECK(has(err(tri + ", {\"points\": " + tri + ", \"normals\": [[0,-1,0],[1,0,0],[1,1,0]]}"),
            "section 0, contour 1: has \"normals\" but the section's first contours have none"));

  CHECK(has(input_error([&] { write_sections(temp_path("normals.csl"), s); }), "a .csl file holds no surface normals"));
  Sections<3> bad = s;
  bad.sections[0].surface_normals[1].conservativeResize(1, 3);
  CHECK(has(input_error([&] { to_json(bad); }), "section 0, contour 1: 1 surface normals for 4 points"));
}

TEST_CASE("sections_io: JSON labels round trip in 2D; label 0 is refused there") {
  Sections<2> s;
  Section<2> a;
  a.origin = Vec<2>(0, 0.5);
  a.normal = Vec<2>(0, 1);
  Points<2> i1(2, 2), i2(2, 2), i3(2, 2);
  i1 << -1, 0.5, 0, 0.5;   // intervals of labels 1 and 4 sharing an end, then 1 again
  i2 << 0, 0.5, 0.25, 0.5;
  i3 << 2, 0.5, 3, 0.5;
  a.contours = {i1, i2, i3};
  a.labels = {1, 4, 1};
  s.sections.push_back(a);
  const AnySections r = parse_sections_json(to_json(s), "l2.json");
  REQUIRE(r.dimension == 2);
  CHECK(r.s2.sections.at(0).labels == std::vector<int>{1, 4, 1});
  CHECK(r.s2.sections[0].contours.at(1) == i2);
  s.sections[0].labels = {1, 0, 1};
  CHECK(has(input_error([&] { to_json(s); }), "section 0, contour 1: label 0 cannot be written"));
  const std::string m = input_error([] {
    parse_sections_json("{\"dimension\": 2, \"sections\": [{\"origin\": [0, 0], \"normal\": [0, 1], \"contours\": "
                        "[[[0, 0], [1, 0]], {\"points\": [[2, 0], [3, 0]], \"label\": 0}]}]}", "z.json");
  });
  CHECK(has(m, "z.json: section 0, contour 1"));
  CHECK(has(m, "label 0: must be an integer of at least 1"));
}

TEST_CASE("sections_io: JSON label 1, given or not, reads as no labels; one other label fills every section") {
  // Objects without "label" and with "label": 1, beside arrays: as a file without labels.
  AnySections r = parse_sections_json(
      with_contours(kTriangle + ", {\"points\": " + kTriangle + "}, {\"label\": 1, \"points\": " + kTriangle + "}"), "d.json");
  REQUIRE(r.s3.sections.at(0).contours.size() == 3);
  CHECK(r.s3.sections[0].labels.empty());
  CHECK(r.s3.sections[0].contours[1] == r.s3.sections[0].contours[0]);
  // A written Sections whose labels are all 1 reads back without them.
  Sections<3> ones = labelled_3d();
  ones.sections[0].labels = {1, 1, 1, 1};
  r = parse_sections_json(to_json(ones), "ones.json");
  for (const Section<3>& sec : r.s3.sections) CHECK(sec.labels.empty());
  // Label 0 (a hole of the outside) is a label: the file has labels, every section gets them.
  const std::string two = json3("{\"origin\": [0, 0, 0], \"normal\": [0, 0, 1], \"contours\": [" + kTriangle +
                                "]}, {\"origin\": [0, 0, 1], \"normal\": [0, 0, 1], \"contours\": [{\"label\": 0, "
                                "\"points\": [[0,0,1],[1,0,1],[0,1,1]]}]}");
  r = parse_sections_json(two, "two.json");
  CHECK(r.s3.sections.at(0).labels == std::vector<int>{1});
  CHECK(r.s3.sections.at(1).labels == std::vector<int>{0});
}

TEST_CASE("sections_io: bad JSON labels name the file, the section, the contour and the problem") {
  auto err = [](const std::string& contours) { return input_error([&] { parse_sections_json(with_contours(contours), "in.json"); }); };
  const std::string second = kTriangle + ", {\"points\": " + kTriangle + ", \"label\": ";
  std::string m;
  m = err(second + "-1}");
  CHECK(has(m, "in.json: section 0, contour 1: label -1: must be an integer of at least 0"));
  m = err(second + "1.5}");
  CHECK(has(m, "section 0, contour 1: label must be an integer of at least 0, not 1.5"));
  m = err(second + "2.0}");
  CHECK(has(m, "contour 1: label must be an integer"));
  m = err(second + "\"2\"}");
  CHECK(has(m, "contour 1: label must be an integer of at least 0, not string"));
  m = err(second + "true}");
  CHECK(has(m, "not boolean"));
  m = err(second + "null}");
  CHECK(has(m, "not null"));
  m = err(second + "3000000000}");
  CHECK(has(m, "contour 1: label 3000000000 is too large"));
  m = err(second + "1e999}");
  CHECK(has(m, "contour 1: label is not a finite number (1e999)"));
  m = err(kTriangle + ", {\"label\": 2}");
  CHECK(has(m, "section 0, contour 1: missing field \"points\""));
  m = err(kTriangle + ", {\"label\": 2, \"points\": 7}");
  CHECK(has(m, "section 0, contour 1: \"points\" must be an array of points, not number"));
  m = err(kTriangle + ", 5");
  CHECK(has(m, "section 0, contour 1: a contour must be an array of points or an object"));
  m = err(kTriangle + ", {\"label\": 2, \"points\": [[0,0,0],[1,0],[0,1,0]]}");
  CHECK(has(m, "section 0, contour 1"));
  CHECK(has(m, "point 1 has 2 numbers"));
}

TEST_CASE("sections_io: CSL with 3 labels: materials, their holes and a plane of one label") {
  // Plane 1: a body (label 1) around an organ (2) with a hole (written with label 7: a hole takes
  // its parent's label), and a lesion (3) beside the organ; plane 2: label 1 only. The header
  // declares 5 labels: an upper bound.
  const std::string csl =
      "CSLC\n2 5\n\n"
      "1 16 4 0 0 1 0\n"
      "0 0 0\n10 0 0\n10 10 0\n0 10 0\n"
      "1 1 0\n5 1 0\n5 5 0\n1 5 0\n"
      "2 2 0\n2 3 0\n3 3 0\n3 2 0\n"
      "7 7 0\n8 7 0\n8 8 0\n7 8 0\n"
      "4 1 0 1 2 3\n4 2 4 5 6 7\n4h1 7 8 9 10 11\n4 3 12 13 14 15\n\n"
      "2 3 1 0 0 1 -1\n0 0 1\n1 0 1\n0 1 1\n3 1 0 1 2\n";
  std::vector<std::string> warnings;
  const Sections<3> s = parse_csl(csl, "m.csl", [&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.empty());
  REQUIRE(s.sections.size() == 2);
  CHECK(s.sections[0].labels == std::vector<int>{1, 2, 2, 3});
  CHECK(s.sections[1].labels == std::vector<int>{1});   // filled for every section
  const Section<3>& a = s.sections[0];
  CHECK(test::label_at(a, Vec<3>(0.5, 9, 0)) == 1);
  CHECK(test::label_at(a, Vec<3>(4, 4, 0)) == 2);
  CHECK(test::label_at(a, Vec<3>(2.5, 2.5, 0)) == 1);   // in the organ's hole: the body
  CHECK(test::label_at(a, Vec<3>(7.5, 7.5, 0)) == 3);
  CHECK(test::label_at(a, Vec<3>(11, 5, 0)) == 0);
}

TEST_CASE("sections_io: a CSL header with 20 labels whose components use label 1 reads as binary") {
  const std::string csl =
      "CSLC\n1 20\n1 8 2 0 0 1 0\n0 0 0\n4 0 0\n4 4 0\n0 4 0\n1 1 0\n1 3 0\n3 3 0\n3 1 0\n4 1 0 1 2 3\n4h0 1 4 5 6 7\n";
  std::vector<std::string> warnings;
  const Sections<3> s = parse_csl(csl, "b.csl", [&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.empty());
  REQUIRE(s.sections.size() == 1);
  CHECK(s.sections[0].contours.size() == 2);
  CHECK(s.sections[0].labels.empty());
  // A hole whose written label is not 1 takes its parent's: still binary.
  const Sections<3> h = parse_csl("CSLC\n1 3\n1 8 2 0 0 1 0\n0 0 0\n4 0 0\n4 4 0\n0 4 0\n1 1 0\n1 3 0\n3 3 0\n3 1 0\n"
                                  "4 1 0 1 2 3\n4h0 2 4 5 6 7\n", "h.csl");
  CHECK(h.sections.at(0).labels.empty());
}

TEST_CASE("sections_io: CSL label 0 components are holes (one warning), labels beyond the header warn, negative ones are refused") {
  const std::string head = "1 12 3 0 0 1 0\n0 0 0\n4 0 0\n4 4 0\n0 4 0\n1 1 0\n1 3 0\n3 3 0\n3 1 0\n"
                           "6 6 0\n7 6 0\n7 7 0\n6 7 0\n";
  std::vector<std::string> warnings;
  auto warn = [&](const std::string& w) { warnings.push_back(w); };
  Sections<3> s = parse_csl("CSLC\n1 2\n" + head + "4 1 0 1 2 3\n4 0 4 5 6 7\n4 0 8 9 10 11\n", "z.csl", warn);
  REQUIRE(warnings.size() == 1);
  CHECK(warnings[0] == "z.csl: 2 components have label 0, the outside: they are read as holes");
  CHECK(s.sections.at(0).labels == std::vector<int>{1, 0, 0});
  CHECK(test::label_at(s.sections[0], Vec<3>(2, 2, 0)) == 0);     // the label-0 square inside: a hole
  CHECK(test::label_at(s.sections[0], Vec<3>(0.5, 0.5, 0)) == 1);
  CHECK(test::label_at(s.sections[0], Vec<3>(6.5, 6.5, 0)) == 0);   // alone: nothing
  warnings.clear();
  s = parse_csl("CSLC\n1 3\n" + head + "4 1 0 1 2 3\n4 2 4 5 6 7\n4 9 8 9 10 11\n", "big.csl", warn);
  REQUIRE(warnings.size() == 1);
  CHECK(has(warnings[0], "big.csl: 1 component has a label beyond the header's 3 labels (0 to 2), up to 9"));
  CHECK(s.sections.at(0).labels == std::vector<int>{1, 2, 9});
  const std::string m = input_error([&] { parse_csl("CSLC\n1 3\n" + head + "4 1 0 1 2 3\n4 -2 4 5 6 7\n4 1 8 9 10 11\n", "n.csl"); });
  CHECK(has(m, "n.csl: section 0 (plane 1), contour 1"));
  CHECK(has(m, "label -2 is negative"));
}

TEST_CASE("sections_io: writing CSL with labels: each contour's label, holes of the ring around them; read back the same") {
  // A body (1) > an organ (2) > a cavity (label 2: a hole, the body returns) > a core (label 1:
  // a hole of the cavity, so the organ returns) > a zero (label 0: a hole, the body returns);
  // a lesion (3) beside the organ, and a label 0 square where the outside is.
  Section<3> sec;
  sec.normal = Vec<3>(0, 0, 1);
  sec.origin = Vec<3>(0, 0, 0);
  sec.contours = {square(0, 0, 10, 0), square(-3, 0, 6, 0), square(-3, 0, 4, 0), reversed(square(-3, 0, 2, 0)),
                  square(-3, 0, 1, 0), square(7, 7, 1, 0), square(20, 0, 1, 0)};
  sec.labels = {1, 2, 2, 1, 0, 3, 0};
  Sections<3> s;
  s.sections.push_back(sec);
  const std::string text = to_csl(s);
  CHECK(has(text, "CSLC\n1 4\n"));
  // The cavity is a hole of the organ; the core (inside the cavity, label 1) a hole of the body;
  // the zero, where the organ is, a hole of the organ; the outside's zero stays 0.
  CHECK(has(text, "\n4 1 0 1 2 3\n4 2 4 5 6 7\n4h1 2 8 9 10 11\n4h0 1 12 13 14 15\n4h1 2 16 17 18 19\n"
                  "4 3 20 21 22 23\n4 0 24 25 26 27\n"));
  std::vector<std::string> warnings;
  const Sections<3> r = parse_csl(text, "w.csl", [&](const std::string& w) { warnings.push_back(w); });
  CHECK(warnings.size() == 1);   // the outside's zero
  REQUIRE(r.sections.size() == 1);
  REQUIRE(r.sections[0].contours.size() == 7);
  for (std::size_t c = 0; c < 7; ++c) CHECK(same_ring(r.sections[0].contours[c], sec.contours[c], 1e-12));
  for (double x = -10.75; x < 22; x += 0.5)
    for (double y = -10.75; y < 10; y += 0.5) {
      INFO("at ", x, ", ", y);
      CHECK(test::label_at(r.sections[0], Vec<3>(x, y, 0)) == test::label_at(sec, Vec<3>(x, y, 0)));
    }
  // Holes clockwise, components counter-clockwise.
  const bool hole[7] = {false, false, true, true, true, false, false};
  for (std::size_t c = 0; c < 7; ++c) CHECK((area_vector(r.sections[0].contours[c]).z() < 0) == hole[c]);
  // Labels whose count is not the contours', or negative, are refused.
  s.sections[0].labels.pop_back();
  CHECK(has(input_error([&] { to_csl(s); }), "section 0: 6 labels for 7 contours"));
  s.sections[0].labels = {1, 2, 2, 1, 0, 3, -4};
  CHECK(has(input_error([&] { to_csl(s); }), "section 0, contour 6: label -4 cannot be written"));
}

TEST_CASE("sections_io: CSL write then read keeps the labels of materials side by side") {
  const Sections<3> s = labelled_3d();
  const Sections<3> r = parse_csl(to_csl(s), "r.csl");
  REQUIRE(r.sections.size() == 3);
  CHECK(r.sections[0].labels == std::vector<int>{1, 2, 2, 3});
  CHECK(r.sections[1].labels.empty());
  CHECK(r.sections[2].labels == std::vector<int>{1});
  // A Sections whose labels are all 1 writes a binary file.
  Sections<3> ones = labelled_3d();
  ones.sections[0].labels = {1, 1, 1, 1};
  const std::string text = to_csl(ones);
  CHECK(has(text, "CSLC\n3 2\n"));
  const Sections<3> b = parse_csl(text, "b.csl");
  for (const Section<3>& sec : b.sections) CHECK(sec.labels.empty());
}
