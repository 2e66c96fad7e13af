// The thesis's 3D experiments (Section 6.2, Tables 6.7-6.8) and more shapes of Debian's
// libcgal-demo: each closed mesh is cut by planes spread over it (slice.h spread_planes, fixed
// seeds), reconstructed with
// sdf+hermite, sdf+linear, chi, local and sdf+hermite-g0 (gradient 0 off the contours), and
// compared with the original (docs/metrics.md).
//
//   thesis_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]
//
// MESH: some of femur, hand, bunny00, elephant, knot1, eight (each with its own plane count);
// other names are left out.
// Writes OUT_DIR/<mesh>_sections.json, OUT_DIR/<mesh>_<method>.off and OUT_DIR/results_3d.md.
#include <algorithm>
#include <cstdio>
#include <set>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>

#include "xsr/io/mesh_io.h"
#include "xsr/eval/metrics.h"
#include "xsr/reconstruct.h"
#include "xsr/io/sections_io.h"
#include "xsr/eval/slice.h"

using namespace xsr;

namespace {
// Euler characteristic V - E + F: 2 per sphere-like component, minus 2 per handle.
int euler_characteristic(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j)
      edges.insert({std::min(m.F(f, j), m.F(f, (j + 1) % 3)), std::max(m.F(f, j), m.F(f, (j + 1) % 3))});
  return int(m.V.rows()) - int(edges.size()) + int(m.F.rows());
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: thesis_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]\n";
    return 2;
  }
  const std::string dir = argv[1], out = argv[2];
  const int resolution = argc > 3 ? std::atoi(argv[3]) : 128;
  struct Case { std::string mesh; int planes; unsigned seed; };
  std::vector<Case> cases = {{"femur", 7, 1}, {"hand", 16, 1}, {"bunny00", 12, 1},
                             {"elephant", 12, 1}, {"knot1", 12, 1}, {"eight", 10, 1}};
  if (argc > 4) {
    std::vector<Case> chosen;
    for (int i = 4; i < argc; ++i)
      for (const auto& c : cases)
        if (c.mesh == argv[i]) chosen.push_back(c);
    cases = chosen;
  }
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

  std::ofstream table(out + "/results_3d.md");
  table << "| mesh | planes | method | V̂ | Â | d̂_H | section error / h | χ (original) | grid | seconds |\n"
           "|---|---:|---|---:|---:|---:|---:|---:|---|---:|\n";
  for (const auto& c : cases) {
    const TriangleMesh original = read_mesh(dir + "/" + c.mesh + ".off");
    Box<3> box;
    for (int i = 0; i < original.V.rows(); ++i) box.extend(original.V.row(i).transpose());
    const Sections<3> S = slice_mesh(original, spread_planes<3>(box, c.planes, c.seed));
    write_sections<3>(out + "/" + c.mesh + "_sections.json", S);
    for (const auto& m : methods) {
      Options o;
      o.resolution = resolution;
      o.field = m.field;
      o.gradient = m.gradient;
      o.interpolation = m.interpolation;
      o.warning = print_warning;
      const Result<3> R = reconstruct<3>(S, o);
      TriangleMesh mesh;
      mesh.V = R.V;
      mesh.F = R.F;
      mesh.N = R.N;
      write_mesh(out + "/" + c.mesh + "_" + m.name + ".off", mesh);
      const Metrics3 e = metrics_3(original, mesh);
      const double section = section_error_3(mesh, S);
      char row[320];
      std::snprintf(row, sizeof row, "| %s | %d | %s | %.4f | %.4f | %.4f | %.2f | %d (%d) | %dx%dx%d | %.1f |\n",
                    c.mesh.c_str(), c.planes, m.name, e.volume_ratio, e.area_ratio, e.hausdorff,
                    section / R.grid.spacing, euler_characteristic(mesh), euler_characteristic(original),
                    R.grid.size[0], R.grid.size[1], R.grid.size[2], R.timings.total);
      table << row << std::flush;
      std::cout << row << std::flush;
    }
  }
  return 0;
}
