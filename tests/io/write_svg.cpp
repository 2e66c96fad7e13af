#include <doctest/doctest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include "scratch_dir.h"
#include "xsr/io/shape_wkt.h"
#include "xsr/io/write_svg.h"

using namespace xsr;

namespace {
Sections<2> two_lines() {
  Sections<2> s;
  Section<2> h;   // y = 0.5, interval x in [0, 1]
  h.origin = Vec<2>(0, 0.5);
  h.normal = Vec<2>(0, 1);
  Points<2> iv(2, 2);
  iv << 0, 0.5, 1, 0.5;
  h.contours.push_back(iv);
  s.sections.push_back(h);
  Section<2> d;   // the diagonal x = y, no interval
  d.normal = Vec<2>(1, -1).normalized();
  s.sections.push_back(d);
  return s;
}
std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto p = s.find(part); p != std::string::npos; p = s.find(part, p + 1)) ++n;
  return n;
}
}  // namespace

TEST_CASE("write_svg: the figure has every layer, sized by the domain's aspect ratio") {
  const MultiPolygon2 rec = parse_wkt("POLYGON((0 0,1 0,1 1,0 1,0 0),(0.4 0.4,0.4 0.6,0.6 0.6,0.6 0.4,0.4 0.4))", "r");
  const MultiPolygon2 ref = parse_wkt("POLYGON((0 0,1.1 0,1 1,0 1,0 0))", "ref");
  SvgOptions o;
  o.reference = &ref;
  o.width_px = 424;
  o.margin_px = 12;
  o.title = "a < b & c";
  const Box<2> dom(Vec<2>(-1, -0.5), Vec<2>(3, 1.5));   // 4 by 2
  const std::string svg = svg_figure(rec, two_lines(), dom, o);
  CHECK(svg.rfind("<?xml", 0) == 0);
  CHECK(svg.find("version=\"1.1\"") != std::string::npos);
  CHECK(svg.find("width=\"424.000\" height=\"224.000\"") != std::string::npos);   // 400x200 + margins
  CHECK(svg.find("<title>a &lt; b &amp; c</title>") != std::string::npos);
  CHECK(svg.find("id=\"reconstruction\"") != std::string::npos);
  CHECK(svg.find("fill-rule=\"evenodd\"") != std::string::npos);
  CHECK(count(svg, " Z ") == 2 + 1);                                 // outer + hole, and the reference
  CHECK(svg.find("stroke-dasharray") != std::string::npos);        // the reference is dashed
  // Two cutting lines, one interval with two end dots.
  const auto lines_at = svg.find("id=\"cutting-lines\"");
  const auto intervals_at = svg.find("id=\"intervals\"");
  REQUIRE(lines_at != std::string::npos);
  REQUIRE(intervals_at != std::string::npos);
  CHECK(count(svg.substr(lines_at, svg.find("</g>", lines_at) - lines_at), "<line") == 2);
  CHECK(count(svg.substr(intervals_at), "<line") == 1);
  CHECK(count(svg.substr(intervals_at), "<circle") == 2);
}

TEST_CASE("write_svg: y points up and lines are clipped to the domain") {
  const Box<2> dom(Vec<2>(0, 0), Vec<2>(1, 1));
  SvgOptions o;
  o.width_px = 110;
  o.margin_px = 5;   // 100 px for one world unit
  const std::string svg = svg_figure(MultiPolygon2(), two_lines(), dom, o);
  // The diagonal x = y runs from the world's (0, 0) (image bottom left) to (1, 1) (top right).
  CHECK(svg.find("<line x1=\"5.000\" y1=\"105.000\" x2=\"105.000\" y2=\"5.000\"/>") != std::string::npos);
  // The horizontal line y = 0.5 spans the domain's width exactly.
  CHECK(svg.find("<line x1=\"5.000\" y1=\"55.000\" x2=\"105.000\" y2=\"55.000\"/>") != std::string::npos);
  CHECK(svg.find("id=\"reconstruction\"") == std::string::npos);   // nothing to fill
  CHECK(svg.find("id=\"reference\"") == std::string::npos);
}

TEST_CASE("write_svg: writes the same document to a file") {
  const Box<2> dom(Vec<2>(0, 0), Vec<2>(1, 1));
  const xsr::test::ScratchDir dir("xsr_tests_write_svg");
  const auto path = (dir.path() / "figure.svg").string();
  write_svg(path, MultiPolygon2(), two_lines(), dom);
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  CHECK(ss.str() == svg_figure(MultiPolygon2(), two_lines(), dom));
  CHECK_THROWS(svg_figure(MultiPolygon2(), two_lines(), Box<2>()));
}
