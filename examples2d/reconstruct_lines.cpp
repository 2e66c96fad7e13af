// Reconstructs a closed curve from cutting lines built in code: a disc of radius 1 cut by eight
// lines through its centre, each carrying the one interval where it crosses the disc.
//   reconstruct_lines [RESOLUTION]
// Prints the curve's vertex and edge counts and its area (about 0.98 pi: between the lines the
// curve is the method's guess, not the circle).
// Uses only <xsr/xsr.h>: copy it as the start of your own program.
#include <xsr/xsr.h>

#include <cmath>
#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  const double pi = std::acos(-1.0);
  xsr::Sections<2> sections;
  for (int k = 0; k < 8; ++k) {
    const double a = pi * k / 8;
    xsr::Section<2> line;
    line.origin = xsr::Vec<2>(0, 0);
    line.normal = xsr::Vec<2>(-std::sin(a), std::cos(a));   // the line runs along (cos a, sin a)
    xsr::Points<2> interval(2, 2);
    interval << -std::cos(a), -std::sin(a), std::cos(a), std::sin(a);
    line.contours.push_back(interval);
    sections.sections.push_back(line);
  }
  xsr::Options options;
  options.resolution = argc > 1 ? std::atoi(argv[1]) : 128;
  try {
    const xsr::Result<2> result = xsr::reconstruct(sections, options);
    double area = 0;   // edges have the interior on their left: the shoelace sum is the area
    for (int e = 0; e < result.E.rows(); ++e) {
      const auto p = result.V.row(result.E(e, 0)), q = result.V.row(result.E(e, 1));
      area += 0.5 * (p.x() * q.y() - q.x() * p.y());
    }
    std::cout << result.V.rows() << " vertices, " << result.E.rows() << " edges, area " << area << " (pi = " << pi
              << ")\n";
    for (const std::string& w : result.warnings) std::cerr << "warning: " << w << "\n";
  } catch (const xsr::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
