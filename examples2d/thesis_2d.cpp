// The thesis's 2D experiments (Section 6.1) with our own shapes: a triangle, a flower cut by
// eight equally spaced radial lines, a hand (10 lines) and a rabbit (11 lines). For each shape
// and method it writes a figure (SVG) and one row of a Markdown table of ΔÂ and d̂_H.
//
//   thesis_2d MESH_DIR OUT_DIR [--resolution N]
//
// MESH_DIR holds hand.off and bunny00.off (Debian's libcgal-demo); OUT_DIR receives
// OUT_DIR/<shape>.wkt, OUT_DIR/<shape>_sections.json, OUT_DIR/<shape>_<method>.svg and
// OUT_DIR/results_2d.md.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "xsr/io/mesh_io.h"
#include "xsr/eval/metrics.h"
#include "xsr/reconstruct.h"
#include "xsr/io/sections_io.h"
#include "xsr/io/shape_wkt.h"
#include "xsr/eval/shapes_2.h"
#include "xsr/eval/slice.h"
#include "xsr/io/write_svg.h"

using namespace xsr;

namespace {

struct Method {
  const char* name;
  Field field;
  Interpolation interpolation;
  Gradient gradient = Gradient::distance;
};
const Method methods[] = {{"sdf+hermite", Field::sdf, Interpolation::hermite},
                          {"sdf+linear", Field::sdf, Interpolation::linear},
                          {"chi", Field::chi, Interpolation::hermite},
                          {"local", Field::local, Interpolation::hermite},
                          {"sdf+hermite-g0", Field::sdf, Interpolation::hermite, Gradient::zero}};

Box<2> box_of(const MultiPolygon2& m) {
  bg::model::box<Point2> b;
  bg::envelope(m, b);
  return Box<2>(Vec<2>(b.min_corner().x(), b.min_corner().y()), Vec<2>(b.max_corner().x(), b.max_corner().y()));
}

Section<2> line(const Vec<2>& origin, double angle) {
  Section<2> s;
  s.origin = origin;
  s.normal = Vec<2>(-std::sin(angle), std::cos(angle));   // the line runs along `angle`
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: thesis_2d MESH_DIR OUT_DIR [--resolution N]\n";
    return 2;
  }
  const std::string meshes = argv[1], out = argv[2];
  const int resolution = argc >= 5 ? std::atoi(argv[4]) : 256;

  struct Case { std::string name; MultiPolygon2 shape; std::vector<Section<2>> lines; };
  std::vector<Case> cases;
  {
    Case c{"triangle", triangle_shape(), {}};
    // five lines across the triangle, one near each corner, none through a corner
    c.lines = {line({0.5, 0.04}, 0.02), line({0.3, 0.62}, -0.08), line({0.2, 0.3}, 1.25),
               line({0.75, 0.2}, 2.1), line({0.5, 0.3}, -0.5)};
    cases.push_back(c);
  }
  {
    Case c{"flower", flower_shape(6), {}};
    for (int k = 0; k < 8; ++k) c.lines.push_back(line({0, 0}, M_PI * k / 8));   // eight radial lines
    cases.push_back(c);
  }
  {
    Case c{"hand", mesh_silhouette(read_mesh(meshes + "/hand.off"), 0), {}};
    c.lines = spread_planes<2>(box_of(c.shape), 10, 1);
    cases.push_back(c);
  }
  {
    Case c{"rabbit", mesh_silhouette(read_mesh(meshes + "/bunny00.off"), 2), {}};
    c.lines = spread_planes<2>(box_of(c.shape), 11, 1);
    cases.push_back(c);
  }

  std::ofstream table(out + "/results_2d.md");
  table << "| shape | lines | method | ΔÂ (%) | d̂_H (%) | grid | seconds |\n|---|---:|---|---:|---:|---|---:|\n";
  for (const auto& c : cases) {
    const Sections<2> S = slice_polygon(c.shape, c.lines);
    write_wkt(out + "/" + c.name + ".wkt", c.shape);
    write_sections<2>(out + "/" + c.name + "_sections.json", S);
    for (const auto& m : methods) {
      Options o;
      o.resolution = resolution;
      o.field = m.field;
      o.gradient = m.gradient;
      o.interpolation = m.interpolation;
      o.warning = print_warning;
      const Result<2> R = reconstruct<2>(S, o);
      const MultiPolygon2& shape = R.polygons;
      const Metrics2 e = metrics_2(c.shape, shape);
      SvgOptions svg;
      svg.reference = &c.shape;
      svg.title = c.name + ", " + m.name;
      write_svg(out + "/" + c.name + "_" + m.name + ".svg", shape, S, R.domain, svg);
      char row[256];
      std::snprintf(row, sizeof row, "| %s | %zu | %s | %.2f | %.2f | %dx%d | %.2f |\n", c.name.c_str(),
                    c.lines.size(), m.name, 100 * e.sym_diff, 100 * e.hausdorff, R.grid.size[0], R.grid.size[1],
                    R.timings.total);
      table << row;
      std::cout << row << std::flush;
    }
  }
  return 0;
}
