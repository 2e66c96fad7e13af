// The gradients at the face vertices compared (Options::gradient zero, distance, surface), and
// the interpolation inside the cells (Options::interpolation hermite, across), on meshes of
// Debian's libcgal-demo cut by stacks of parallel planes across their longest axis (10 and 20
// planes) and by planes spread over them (12): volume and area ratios, Hausdorff distance and
// the mean normal angle against the original (docs/metrics.md). Beside them, CGAL's Poisson
// surface reconstruction from the same data: the contour points with the normals that
// Gradient::surface gives them.
//
//   gradients_3d MESH_DIR OUT_DIR [RESOLUTION [MESH ...]]
//
// Writes OUT_DIR/<mesh>_<cut>_<gradient>[_across].off, OUT_DIR/<mesh>_<cut>_poisson.off and
// OUT_DIR/gradients_3d.md.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/compute_average_spacing.h>
#include <CGAL/poisson_surface_reconstruction.h>
#include <CGAL/property_map.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/field/boundary_field.h"
#include "xsr/io/mesh_io.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {
// CGAL's Poisson reconstruction of the points where the face meshes meet the contours, with the
// outward normals Gradient::surface gives them there (the stages of reconstruct up to the
// boundary field). Empty if Poisson fails.
TriangleMesh poisson_from_contours(const Sections<3>& S, Options o) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  using PointNormal = std::pair<K::Point_3, K::Vector_3>;
  o.gradient = Gradient::surface;
  o.warning = [](const std::string&) {};
  std::vector<Hyperplane<3>> cuts;
  for (const auto& s : S.sections) cuts.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(default_domain(S, o.domain_scale), cuts, o);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, S, o, o.warning);
  const BoundaryField<3> F = boundary_field<3>(P, B, S, o, o.warning);
  std::vector<PointNormal> points;
  for (std::size_t v = 0; v < B.vertices.size(); ++v)
    if (B.on_contour[v]) {
      const Vec<3>& x = B.vertices[v];
      const Vec<3> n = -F.g[v].normalized();   // the field's gradient points inwards
      points.push_back({K::Point_3(x[0], x[1], x[2]), K::Vector_3(n[0], n[1], n[2])});
    }
  const CGAL::First_of_pair_property_map<PointNormal> point;
  const CGAL::Second_of_pair_property_map<PointNormal> normal;
  const double spacing = CGAL::compute_average_spacing<CGAL::Sequential_tag>(points, 6, CGAL::parameters::point_map(point));
  CGAL::Surface_mesh<K::Point_3> sm;
  TriangleMesh m;
  if (!CGAL::poisson_surface_reconstruction_delaunay(points.begin(), points.end(), point, normal, sm, spacing))
    return m;
  m.V.resize(Eigen::Index(sm.number_of_vertices()), 3);
  m.F.resize(Eigen::Index(sm.number_of_faces()), 3);
  for (auto v : sm.vertices()) m.V.row(v.idx()) << sm.point(v).x(), sm.point(v).y(), sm.point(v).z();
  int f = 0;
  for (auto face : sm.faces()) {
    int j = 0;
    for (auto h : CGAL::halfedges_around_face(sm.halfedge(face), sm)) m.F(f, j++) = int(sm.target(h).idx());
    ++f;
  }
  return m;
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
  // (gradient, interpolation) in the table's order
  const std::pair<Gradient, Interpolation> runs[] = {
      {Gradient::zero, Interpolation::hermite},     {Gradient::distance, Interpolation::hermite},
      {Gradient::surface, Interpolation::hermite},  {Gradient::distance, Interpolation::across},
      {Gradient::surface, Interpolation::across}};

  std::ofstream table(out + "/gradients_3d.md");
  table << "# The gradients at the face vertices on meshes of libcgal-demo\n\n"
           "Written by `examples3d/gradients_3d.cpp` (`make experiments`), resolution "
        << resolution
        << ": parallel stacks of 10 and 20 planes across the longest axis and 12 spread planes; V̂, Â, "
           "d̂_H and the normal angle against the original as in `docs/metrics.md`; seconds for the "
           "whole reconstruction.\n\n"
           "| mesh | cut | gradient | interpolation | V̂ | Â | d̂_H | normal angle (°) | normal consistency | seconds |\n"
           "|---|---|---|---|---:|---:|---:|---:|---:|---:|\n";
  // against distance with hermite (the defaults), per mesh and cut
  std::string summary =
      "\nAgainst `--gradient distance` with `--interpolation hermite` (the defaults): `surface` with `hermite`, "
      "`distance` with `across`, `surface` with `across`:\n\n"
      "| mesh | cut | normal angle (°) | surface | distance, across | surface, across | d̂_H | surface | distance, across "
      "| surface, across |\n|---|---|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  std::string poisson_rows =
      "\nCGAL's Poisson surface reconstruction (`poisson_surface_reconstruction_delaunay`, the average spacing of 6 "
      "neighbours) of the same contour points with the normals `surface` gives them; d̂_H and the normal angle "
      "against `distance` with `hermite` as above; seconds for the face data and Poisson (Poisson's Delaunay refinement is not "
      "deterministic: a few per cent from run to run):\n\n"
      "| mesh | cut | V̂ | Â | d̂_H | normal angle (°) | seconds |\n|---|---|---:|---:|---:|---:|---:|\n";
  for (const std::string& name : meshes) {
    const TriangleMesh original = read_mesh(dir + "/" + name + ".off");
    Box<3> box;
    for (int i = 0; i < original.V.rows(); ++i) box.extend(original.V.row(i).transpose());
    const std::pair<std::string, std::vector<Section<3>>> cuts[] = {{"parallel10", parallel_planes<3>(box, 10)},
                                                                    {"parallel20", parallel_planes<3>(box, 20)},
                                                                    {"spread12", spread_planes<3>(box, 12, 1)}};
    for (const auto& [cut, planes] : cuts) {
      const Sections<3> S = slice_mesh(original, planes);
      Metrics3 e[5];
      for (int r = 0; r < 5; ++r) {
        const auto [g, how] = runs[r];
        Options o;
        o.resolution = resolution;
        o.gradient = g;
        o.interpolation = how;
        const Result<3> R = reconstruct<3>(S, o);
        const std::string suffix = how == Interpolation::across ? "_across" : "";
        write_mesh(out + "/" + name + "_" + cut + "_" + to_string(g) + suffix + ".off", R.V, R.F, R.N);
        TriangleMesh mesh;
        mesh.V = R.V;
        mesh.F = R.F;
        e[r] = metrics_3(original, mesh);
        char row[320];
        std::snprintf(row, sizeof row, "| %s | %s | %s | %s | %.4f | %.4f | %.4f | %.1f | %.4f | %.1f |\n", name.c_str(),
                      cut.c_str(), to_string(g).c_str(), to_string(how).c_str(), e[r].volume_ratio, e[r].area_ratio,
                      e[r].hausdorff, e[r].normal_angle, e[r].normal_consistency, R.timings.total);
        table << row << std::flush;
        std::cout << row << std::flush;
      }
      auto change = [](double before, double after) { return 100 * (after / before - 1); };
      char row[400];
      std::snprintf(row, sizeof row,
                    "| %s | %s | %.1f | %.1f (%+.0f %%) | %.1f (%+.0f %%) | %.1f (%+.0f %%) | %.4f | %+.0f %% | %+.0f %% "
                    "| %+.0f %% |\n",
                    name.c_str(), cut.c_str(), e[1].normal_angle, e[2].normal_angle,
                    change(e[1].normal_angle, e[2].normal_angle), e[3].normal_angle,
                    change(e[1].normal_angle, e[3].normal_angle), e[4].normal_angle,
                    change(e[1].normal_angle, e[4].normal_angle), e[1].hausdorff, change(e[1].hausdorff, e[2].hausdorff),
                    change(e[1].hausdorff, e[3].hausdorff), change(e[1].hausdorff, e[4].hausdorff));
      summary += row;

      const auto t0 = std::chrono::steady_clock::now();
      const TriangleMesh poisson = poisson_from_contours(S, Options{});   // face data: no resolution
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      if (poisson.F.rows() == 0) {
        poisson_rows += "| " + name + " | " + cut + " | failed | | | | |\n";
        continue;
      }
      write_mesh(out + "/" + name + "_" + cut + "_poisson.off", poisson);
      const Metrics3 p = metrics_3(original, poisson);
      std::snprintf(row, sizeof row, "| %s | %s | %.4f | %.4f | %.4f (%+.0f %%) | %.1f (%+.0f %%) | %.1f |\n", name.c_str(),
                    cut.c_str(), p.volume_ratio, p.area_ratio, p.hausdorff, change(e[1].hausdorff, p.hausdorff),
                    p.normal_angle, change(e[1].normal_angle, p.normal_angle), seconds);
      poisson_rows += row;
    }
  }
  table << summary << poisson_rows;
  return 0;
}
