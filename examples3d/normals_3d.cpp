// Sections that carry the shape's normals at their contour points: each mesh of Debian's
// libcgal-demo cut by stacks of parallel planes across its longest axis (10 and 20), sliced
// with the mesh's own normals (slice_mesh with normals, as `xsr slice --normals` writes them)
// and reconstructed with Gradient::surface, which takes them in place of its estimate; beside
// it the same sections without normals, with the default gradient (distance) and with the
// estimate. Mean normal angle and Hausdorff distance against the original (docs/metrics.md).
//
//   normals_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]
//
// Writes OUT_DIR/<mesh>_<cut>_normals{,_across,_distance,_estimated}.off (given normals with
// hermite and across; without them, distance and surface) and OUT_DIR/normals_3d.md.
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

Metrics3 reconstruct_and_measure(const TriangleMesh& original, const Sections<3>& S, Gradient g, Interpolation how,
                                 int resolution, const std::string& path = "") {
  Options o;
  o.resolution = resolution;
  o.gradient = g;
  o.interpolation = how;
  o.warning = [](const std::string&) {};   // the normals' warnings are the mesh's, counted by validate_sections
  const Result<3> R = reconstruct<3>(S, o);
  if (!path.empty()) write_mesh(path, R.V, R.F, R.N);
  TriangleMesh mesh;
  mesh.V = R.V;
  mesh.F = R.F;
  return metrics_3(original, mesh);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: normals_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]\n";
    return 2;
  }
  const std::string dir = argv[1], out = argv[2];
  const int resolution = argc > 3 ? std::atoi(argv[3]) : 96;
  std::vector<std::string> meshes = {"femur", "hand", "bunny00", "elephant", "eight"};
  if (argc > 4) meshes.assign(argv + 4, argv + argc);

  std::ofstream table(out + "/normals_3d.md");
  table << "# Normals given with the sections, on meshes of libcgal-demo\n\n"
           "Written by `examples3d/normals_3d.cpp` (`make experiments`), resolution "
        << resolution
        << ": parallel stacks of 10 and 20 planes across the longest axis, the sections sliced with the mesh's "
           "normals at their contour points (`xsr slice --normals`: area-weighted vertex normals interpolated over "
           "the nearest triangle). Mean normal angle and d̂_H against the original as in `docs/metrics.md`, and "
           "their change against `--gradient distance` with `--interpolation hermite` (the defaults, on the same "
           "sections without normals); `surface` without normals estimates them, with normals takes them.\n\n"
           "| mesh | cut | distance | surface, estimated | surface, given | given, across | d̂_H distance | "
           "estimated | given | given, across |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& name : meshes) {
    const TriangleMesh original = read_mesh(dir + "/" + name + ".off");
    Box<3> box;
    for (int i = 0; i < original.V.rows(); ++i) box.extend(original.V.row(i).transpose());
    for (const int k : {10, 20}) {
      const std::string cut = "parallel" + std::to_string(k);
      const std::vector<Section<3>> planes = parallel_planes<3>(box, k);
      const Sections<3> plain = slice_mesh(original, planes), given = slice_mesh(original, planes, true);
      const std::string stem = out + "/" + name + "_" + cut + "_normals";   // the meshes: stem + what
      const Metrics3 e[4] = {
          reconstruct_and_measure(original, plain, Gradient::distance, Interpolation::hermite, resolution,
                                  stem + "_distance.off"),
          reconstruct_and_measure(original, plain, Gradient::surface, Interpolation::hermite, resolution,
                                  stem + "_estimated.off"),
          reconstruct_and_measure(original, given, Gradient::surface, Interpolation::hermite, resolution, stem + ".off"),
          reconstruct_and_measure(original, given, Gradient::surface, Interpolation::across, resolution,
                                  stem + "_across.off")};
      auto change = [](double before, double after) { return 100 * (after / before - 1); };
      char row[400];
      std::snprintf(row, sizeof row,
                    "| %s | %s | %.1f | %.1f (%+.0f %%) | %.1f (%+.0f %%) | %.1f (%+.0f %%) | %.4f | %+.0f %% | %+.0f %% "
                    "| %+.0f %% |\n",
                    name.c_str(), cut.c_str(), e[0].normal_angle, e[1].normal_angle,
                    change(e[0].normal_angle, e[1].normal_angle), e[2].normal_angle,
                    change(e[0].normal_angle, e[2].normal_angle), e[3].normal_angle,
                    change(e[0].normal_angle, e[3].normal_angle), e[0].hausdorff, change(e[0].hausdorff, e[1].hausdorff),
                    change(e[0].hausdorff, e[2].hausdorff), change(e[0].hausdorff, e[3].hausdorff));
      table << row << std::flush;
      std::cout << row << std::flush;
    }
  }
  return 0;
}
