// The gradients at the face vertices compared (Options::gradient zero, distance, surface) on
// meshes of Debian's libcgal-demo cut by stacks of parallel planes across their longest axis
// (10 and 20 planes) and by planes spread over them (12): volume and area ratios, Hausdorff
// distance and the mean normal angle against the original (docs/metrics.md).
//
//   gradients_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]
//
// Writes OUT_DIR/<mesh>_<cut>_<gradient>.off and OUT_DIR/gradients_3d.md.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {
// k planes perpendicular to the box's longest axis, evenly spaced inside it.
std::vector<Section<3>> parallel_stack(const Box<3>& box, int k) {
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  std::vector<Section<3>> planes(k);
  for (int i = 0; i < k; ++i) {
    planes[i].normal = Vec<3>::Unit(axis);
    planes[i].origin = box.center();
    planes[i].origin[axis] = box.min()[axis] + (i + 0.5) * box.sizes()[axis] / k;
  }
  return planes;
}
}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: gradients_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]\n";
    return 2;
  }
  const std::string dir = argv[1], out = argv[2];
  const int resolution = argc > 3 ? std::atoi(argv[3]) : 96;
  std::vector<std::string> meshes = {"femur", "hand", "bunny00", "elephant", "eight"};
  if (argc > 4) meshes.assign(argv + 4, argv + argc);
  const Gradient gradients[] = {Gradient::zero, Gradient::distance, Gradient::surface};

  std::ofstream table(out + "/gradients_3d.md");
  table << "# The gradients at the face vertices on meshes of libcgal-demo\n\n"
           "Written by `examples3d/gradients_3d.cpp` (`make experiments`), resolution "
        << resolution
        << ": parallel stacks of 10 and 20 planes across the longest axis and 12 spread planes; V̂, Â, "
           "d̂_H and the normal angle against the original as in `docs/metrics.md`; seconds for the "
           "whole reconstruction.\n\n"
           "| mesh | cut | gradient | V̂ | Â | d̂_H | normal angle (°) | normal consistency | seconds |\n"
           "|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  // surface against distance, per mesh and cut
  std::string summary =
      "\n`surface` against `distance`:\n\n"
      "| mesh | cut | normal angle (°) | change | d̂_H | change |\n|---|---|---|---:|---|---:|\n";
  for (const std::string& name : meshes) {
    const TriangleMesh original = read_mesh(dir + "/" + name + ".off");
    Box<3> box;
    for (int i = 0; i < original.V.rows(); ++i) box.extend(original.V.row(i).transpose());
    const std::pair<std::string, std::vector<Section<3>>> cuts[] = {{"parallel10", parallel_stack(box, 10)},
                                                                    {"parallel20", parallel_stack(box, 20)},
                                                                    {"spread12", spread_planes<3>(box, 12, 1)}};
    for (const auto& [cut, planes] : cuts) {
      const Sections<3> S = slice_mesh(original, planes);
      Metrics3 by_distance;
      for (const Gradient g : gradients) {
        Options o;
        o.resolution = resolution;
        o.gradient = g;
        const Result<3> R = reconstruct<3>(S, o);
        write_mesh(out + "/" + name + "_" + cut + "_" + to_string(g) + ".off", R.V, R.F, R.N);
        TriangleMesh mesh;
        mesh.V = R.V;
        mesh.F = R.F;
        const Metrics3 e = metrics_3(original, mesh);
        char row[320];
        std::snprintf(row, sizeof row, "| %s | %s | %s | %.4f | %.4f | %.4f | %.1f | %.4f | %.1f |\n", name.c_str(),
                      cut.c_str(), to_string(g).c_str(), e.volume_ratio, e.area_ratio, e.hausdorff, e.normal_angle,
                      e.normal_consistency, R.timings.total);
        table << row << std::flush;
        std::cout << row << std::flush;
        if (g == Gradient::distance) by_distance = e;
        if (g == Gradient::surface) {
          const Metrics3& d = by_distance;
          std::snprintf(row, sizeof row, "| %s | %s | %.1f → %.1f | %+.0f %% | %.4f → %.4f | %+.0f %% |\n", name.c_str(),
                        cut.c_str(), d.normal_angle, e.normal_angle, 100 * (e.normal_angle / d.normal_angle - 1),
                        d.hausdorff, e.hausdorff, 100 * (e.hausdorff / d.hausdorff - 1));
          summary += row;
        }
      }
    }
  }
  table << summary;
  return 0;
}
