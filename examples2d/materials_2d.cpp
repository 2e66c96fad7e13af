// Several labels (materials) in 2D: labelled intervals of shapes this program builds itself, two
// half-discs touching along a diameter (labels 1, 2) and a disc in an annulus (the annulus
// r 0.5–1 label 1, the disc r 0.5 label 2), cut by 8 parallel lines along x and by 10 spread lines
// (spread_planes, seed 1). Per label: ΔÂ and d̂_H against that label's shape (docs/metrics.md).
// Per run: the edges each pair of labels shares (the same two ends, reversed), the relative gap
// |Σ label areas − occupied area| / occupied area, the warnings and the seconds.
//
//   materials_2d OUT_DIR [RESOLUTION]
//
// Writes OUT_DIR/materials_2d_<case>_<cut>.svg (each label filled in its colour, the input
// intervals drawn in the colour of their label) and OUT_DIR/materials_2d.md.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {

// A ring of points (counter-clockwise) as a polygon.
Polygon2 polygon(const std::vector<Point2>& ring) {
  Polygon2 p;
  for (const Point2& q : ring) p.outer().push_back(q);
  p.outer().push_back(ring.front());
  bg::correct(p);
  return p;
}

MultiPolygon2 disc(double r, int m = 720) {
  std::vector<Point2> ring;
  for (int i = 0; i < m; ++i) ring.emplace_back(r * std::cos(2 * M_PI * i / m), r * std::sin(2 * M_PI * i / m));
  return {polygon(ring)};
}

// The half of the unit disc on the side x < 0 (left) or x > 0.
MultiPolygon2 half_disc(bool left, int m = 360) {
  std::vector<Point2> ring;
  for (int i = 0; i <= m; ++i) {
    const double t = M_PI / 2 + M_PI * i / m;   // from the top, down the left side
    ring.emplace_back((left ? 1 : -1) * std::cos(t), (left ? 1 : -1) * std::sin(t));
  }
  return {polygon(ring)};
}

MultiPolygon2 annulus(double r_in, double r_out) {
  MultiPolygon2 out;
  bg::difference(disc(r_out), disc(r_in), out);
  return out;
}

struct Shape {
  int label;
  std::string name;
  MultiPolygon2 shape;
};

// Every shape's intervals on every line, with their labels, sorted along each line.
Sections<2> labelled_sections(const std::vector<Shape>& shapes, const std::vector<Section<2>>& lines) {
  Sections<2> S;
  for (const Section<2>& line : lines) {
    Section<2> s = line;
    s.contours.clear();
    std::vector<std::pair<double, std::pair<Points<2>, int>>> iv;
    const Vec<2> dir(-s.normal.y(), s.normal.x());
    for (const Shape& sh : shapes) {
      const Sections<2> cut = slice_polygon(sh.shape, {line});
      for (const Points<2>& P : cut.sections[0].contours) iv.push_back({Vec<2>(P.row(0)).dot(dir), {P, sh.label}});
    }
    std::sort(iv.begin(), iv.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (const auto& [t, c] : iv) {
      s.contours.push_back(c.first);
      s.labels.push_back(c.second);
    }
    S.sections.push_back(s);
  }
  return S;
}

// k lines along x (across y), evenly spaced: each crosses both labels.
std::vector<Section<2>> parallel_lines(const Box<2>& box, int k) {
  std::vector<Section<2>> lines(static_cast<std::size_t>(k));
  for (int i = 0; i < k; ++i) {
    lines[std::size_t(i)].normal = Vec<2>::UnitY();
    lines[std::size_t(i)].origin = box.center();
    lines[std::size_t(i)].origin.y() = box.min().y() + (i + 0.5) * box.sizes().y() / k;
  }
  return lines;
}

double area(const MultiPolygon2& m) { return bg::area(m); }

// Edges of a label's polygons by their ends' coordinates (reversed: as the neighbour sees them).
std::multiset<std::array<double, 4>> edges(const MultiPolygon2& m, bool reversed) {
  std::multiset<std::array<double, 4>> out;
  auto ring = [&](const Polygon2::ring_type& r) {
    for (std::size_t i = 0; i + 1 < r.size(); ++i) {
      const Point2 &p = r[i], &q = r[i + 1];
      out.insert(reversed ? std::array<double, 4>{q.x(), q.y(), p.x(), p.y()}
                          : std::array<double, 4>{p.x(), p.y(), q.x(), q.y()});
    }
  };
  for (const Polygon2& p : m) {
    ring(p.outer());
    for (const auto& h : p.inners()) ring(h);
  }
  return out;
}

const char* colour(int label) {
  static const char* c[] = {"#888888", "#4e79a7", "#f28e2b", "#59a14f", "#e15759"};
  return c[std::size_t(std::clamp(label, 0, 4))];
}

// Each label's polygons filled in its colour, the lines thin and grey, the input intervals thick
// in their label's colour, the reference outlines dashed.
void write_figure(const std::string& path, const Result<2>& R, const Sections<2>& S, const std::vector<Shape>& shapes) {
  const Box<2>& box = R.domain;
  const double W = 480, s = W / box.sizes().x(), H = box.sizes().y() * s;
  auto X = [&](double x) { return (x - box.min().x()) * s; };
  auto Y = [&](double y) { return (box.max().y() - y) * s; };
  std::ofstream f(path);
  f << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << W << "\" height=\"" << H << "\" viewBox=\"0 0 " << W
    << " " << H << "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  auto path_of = [&](const MultiPolygon2& m) {
    std::ostringstream d;
    auto ring = [&](const Polygon2::ring_type& r) {
      for (std::size_t i = 0; i < r.size(); ++i) d << (i ? " L" : " M") << X(r[i].x()) << "," << Y(r[i].y());
      d << " Z";
    };
    for (const Polygon2& p : m) {
      ring(p.outer());
      for (const auto& h : p.inners()) ring(h);
    }
    return d.str();
  };
  for (const Material<2>& m : R.materials)
    f << "<path d=\"" << path_of(m.polygons) << "\" fill=\"" << colour(m.label)
      << "\" fill-opacity=\"0.45\" fill-rule=\"evenodd\" stroke=\"" << colour(m.label) << "\" stroke-width=\"1\"/>\n";
  for (const Shape& sh : shapes)
    f << "<path d=\"" << path_of(sh.shape) << "\" fill=\"none\" stroke=\"black\" stroke-width=\"0.6\" "
      << "stroke-dasharray=\"4 3\"/>\n";
  for (const Section<2>& sec : S.sections) {
    const Vec<2> dir(-sec.normal.y(), sec.normal.x());
    const double L = box.diagonal().norm();
    const Vec<2> a = sec.origin - L * dir, b = sec.origin + L * dir;
    f << "<line x1=\"" << X(a.x()) << "\" y1=\"" << Y(a.y()) << "\" x2=\"" << X(b.x()) << "\" y2=\"" << Y(b.y())
      << "\" stroke=\"#bbbbbb\" stroke-width=\"0.6\"/>\n";
    for (std::size_t c = 0; c < sec.contours.size(); ++c)
      f << "<line x1=\"" << X(sec.contours[c](0, 0)) << "\" y1=\"" << Y(sec.contours[c](0, 1)) << "\" x2=\""
        << X(sec.contours[c](1, 0)) << "\" y2=\"" << Y(sec.contours[c](1, 1)) << "\" stroke=\"" << colour(sec.label(c))
        << "\" stroke-width=\"3\"/>\n";
  }
  f << "</svg>\n";
}

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return "n/a";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}
std::string sci(double x) {
  char b[64];
  std::snprintf(b, sizeof b, "%.1e", x);
  return b;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: materials_2d OUT_DIR [RESOLUTION]\n";
    return 2;
  }
  const std::string out = argv[1];
  const int resolution = argc > 2 ? std::atoi(argv[2]) : 256;
  const std::vector<std::pair<std::string, std::vector<Shape>>> cases = {
      {"half-discs", {{1, "left half of the unit disc", half_disc(true)}, {2, "right half", half_disc(false)}}},
      {"disc in an annulus", {{1, "annulus r 0.5–1", annulus(0.5, 1.0)}, {2, "disc r 0.5", disc(0.5)}}}};

  std::ostringstream labels_table, runs_table, figures;
  double worst_gap = 0;
  std::string enclosed;
  bool one_polygon = true;   // every label one polygon
  labels_table << "| case | cut | label | shape | ΔÂ | d̂_H | rings |\n|---|---|---:|---|---:|---:|---:|\n";
  runs_table << "| case | cut | shared edges 1–2 | relative gap | warnings | seconds |\n|---|---|---:|---:|---:|---:|\n";
  for (const auto& [name, shapes] : cases) {
    Box<2> box(Vec<2>(-1, -1), Vec<2>(1, 1));
    const std::pair<std::string, std::vector<Section<2>>> cuts[] = {{"parallel8", parallel_lines(box, 8)},
                                                                    {"spread10", spread_planes<2>(box, 10, 1)}};
    for (const auto& [cut, lines] : cuts) {
      const Sections<2> S = labelled_sections(shapes, lines);
      Options o;
      o.resolution = resolution;
      std::vector<std::string> warnings;
      o.warning = [&](const std::string& w) { warnings.push_back(w); };
      Result<2> R;
      try {
        R = reconstruct<2>(S, o);
      } catch (const std::exception& e) {
        std::cout << name << ", " << cut << ": reconstruct failed: " << e.what() << "\n";
        runs_table << "| " << name << " | " << cut << " | **reconstruct failed**: " << e.what() << " | | | |\n";
        continue;
      }
      std::string stem = name;
      std::replace(stem.begin(), stem.end(), ' ', '_');
      write_figure(out + "/materials_2d_" + stem + "_" + cut + ".svg", R, S, shapes);
      double sum = 0;
      std::vector<MultiPolygon2> got;
      for (const Shape& sh : shapes) {
        const auto it = std::find_if(R.materials.begin(), R.materials.end(),
                                     [&](const Material<2>& m) { return m.label == sh.label; });
        const MultiPolygon2 m = it != R.materials.end() ? it->polygons : MultiPolygon2{};
        got.push_back(m);
        sum += area(m);
        std::size_t rings = 0;
        for (const Polygon2& p : m) rings += 1 + p.inners().size();
        one_polygon = one_polygon && m.size() == 1;
        const Metrics2 e = metrics_2(sh.shape, m);
        labels_table << "| " << name << " | " << cut << " | " << sh.label << " | " << sh.name << " | "
                     << fixed(e.sym_diff, 4) << " | " << fixed(e.hausdorff, 4) << " | " << rings << " |\n";
      }
      const auto a = edges(got[0], false), b = edges(got[1], true);
      std::size_t shared = 0;
      for (const auto& e : a) shared += b.count(e) > 0;
      if (name == "disc in an annulus")   // the disc's whole boundary is interface
        enclosed += std::string(enclosed.empty() ? "" : ", ") + cut + " " + std::to_string(shared) + " of " +
                    std::to_string(edges(got[1], false).size());
      worst_gap = std::max(worst_gap, std::abs(sum - area(R.polygons)) / area(R.polygons));
      figures << "![" << name << ", " << cut << "](materials_2d_" << stem << "_" << cut << ".svg)\n";
      const double occupied = area(R.polygons);
      runs_table << "| " << name << " | " << cut << " | " << shared << " | " << sci(std::abs(sum - occupied) / occupied)
                 << " | " << warnings.size() << " | " << fixed(R.timings.total, 2) << " |\n";
      std::cout << name << ", " << cut << ": " << R.materials.size() << " labels, " << shared << " shared edges, gap "
                << sci(std::abs(sum - occupied) / occupied) << ", " << warnings.size() << " warnings\n";
      for (const std::string& w : warnings) std::cout << "  warning: " << w << "\n";
    }
  }
  std::ofstream md(out + "/materials_2d.md");
  md << "# Several labels (materials) in 2D\n\n"
        "Produced by `examples2d/materials_2d.cpp` (`make experiments` runs it at resolution 256). Labelled "
        "intervals of two shapes the program builds: the unit disc's halves x < 0 (label 1) and x > 0 (label 2), "
        "touching along the diameter; a disc r 0.5 (label 2) in the annulus r 0.5–1 (label 1). Each line "
        "carries every shape's intervals (`slice_polygon`) with that shape's label, so intervals of different "
        "labels share an end where the line crosses an interface. Cuts: `parallel8`, 8 lines along x evenly "
        "spaced over [−1, 1]; `spread10`, `spread_planes` with 10 lines and seed 1. Per label: ΔÂ and d̂_H "
        "(`metrics_2`, docs/metrics.md) against that label's shape, and the rings (outer boundaries and holes) "
        "of its polygons. Per run: the edges the two labels share (the same two ends, in reverse order), the "
        "relative gap |Σ label areas − occupied area| / occupied area (0 up to rounding when the labels neither "
        "overlap nor leave holes), the warnings and the seconds of the reconstruction. Figures "
        "(`materials_2d_<case>_<cut>.svg`): each label filled in its colour, the input intervals thick in "
        "their label's colour, the lines thin and grey, the shapes dashed.\n\n"
     << (one_polygon ? "In every run each label is one polygon (the annulus with its hole), and the labels' "
                       "areas add up to "
                     : "Some labels come out as several polygons; the labels' areas add up to ")
     << "the occupied region's within "
     << sci(worst_gap) << " (relative); the disc's edges found reversed in the annulus: " << enclosed
     << ".\n\n" << figures.str() << "\nPer label:\n\n" << labels_table.str() << "\nPer run (resolution " << resolution << "):\n\n" << runs_table.str();
  std::cout << "wrote " << out << "/materials_2d.md\n";
  return 0;
}
