// xsr: reconstruct shapes from cross sections (DESIGN 3.3).
//   xsr reconstruct INPUT -o OUTPUT [options]
//   xsr slice SHAPE -o OUT (--random K | --spread K | --planes PLANES.json) [--seed S]
//   xsr eval REFERENCE RECONSTRUCTION [--sections INPUT]
//   xsr info --devices
// Exit status: 0 success, 2 bad usage or invalid input, 1 any other failure.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <sstream>

#include "xsr/core/error.h"
#include "xsr/extract/marching_cubes.h"
#include "xsr/extract/marching_squares.h"
#include "xsr/io/mesh_io.h"
#include "xsr/eval/metrics.h"
#include "xsr/interpolate/opencl_backend.h"
#include "xsr/reconstruct.h"
#include "xsr/io/sections_io.h"
#include "xsr/io/shape_wkt.h"
#include "xsr/eval/slice.h"
#include "xsr/sections/validate_sections.h"
#include "xsr/io/write_nrrd.h"
#include "xsr/io/write_svg.h"

using namespace xsr;

namespace {

std::string extension(const std::string& path) {
  const auto dot = path.find_last_of('.');
  const auto slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string e = path.substr(dot);
  for (auto& c : e) c = char(std::tolower(c));
  return e;
}
bool is_mesh(const std::string& e) { return e == ".off" || e == ".obj" || e == ".ply" || e == ".stl"; }

struct ReconstructArgs {
  std::string input, output, save_field, reference, backend, field = "sdf", interpolation = "hermite",
      gradient = "distance";
  int resolution = 128, threads = 0;
  double domain_scale = 1.1, spacing = 0.0, max_memory_mib = 8192, max_cells = 500000;
  bool quiet = false, timings = false;
};

double seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

template <int D>
bool has_contours(const Sections<D>& S) {
  for (const auto& s : S.sections)
    if (!s.contours.empty()) return true;
  return false;
}

void warn_empty(double spacing) {
  std::ostringstream m;
  m << "the reconstruction is empty although the sections have contours: the grid (spacing " << spacing
    << ") is too coarse for them; raise --resolution";
  warn(m.str());
}

template <int D>
int run_reconstruct(Sections<D> S, const ReconstructArgs& a, const ReconstructOptions& o) {
  const std::string ext = extension(a.output);
  if (D == 2 && ext != ".wkt" && ext != ".svg")
    throw InputError(a.output, "", "a 2D reconstruction is written as .wkt or .svg, not '" + ext + "'");
  if (D == 3 && !is_mesh(ext))
    throw InputError(a.output, "", "a 3D reconstruction is written as .off, .obj, .ply or .stl, not '" + ext + "'");
  MultiPolygon2 reference;
  if (!a.reference.empty()) {
    if (D != 2) throw InputError(a.reference, "", "--reference is for 2D figures");
    reference = read_wkt(a.reference);
  }
  merge_duplicate_sections<D>(S, a.input);
  validate_sections<D>(S, a.input);
  Reconstruction<D> R = reconstruct<D>(S, o);
  const auto t = std::chrono::steady_clock::now();
  if constexpr (D == 2) {
    const MultiPolygon2 shape = marching_squares(R.grid);
    R.timings.extraction = seconds(t);
    if (shape.empty() && has_contours(S)) warn_empty(R.grid.spacing);
    if (ext == ".wkt") write_wkt(shape, a.output);
    else {
      SvgOptions svg;
      if (!a.reference.empty()) svg.reference = &reference;
      write_svg(a.output, shape, S, R.domain, svg);
    }
  } else {
    const TriangleMesh mesh = marching_cubes(R.grid);
    R.timings.extraction = seconds(t);
    if (mesh.F.rows() == 0 && has_contours(S)) warn_empty(R.grid.spacing);
    write_mesh(mesh, a.output);
  }
  R.timings.total += R.timings.extraction;
  if (!a.save_field.empty()) write_nrrd<D>(R.grid, a.save_field);
  if (a.timings) std::cerr << R.timings.to_json(", \"backend\": \"" + to_string(o.evaluate.backend) + "\"") << "\n";
  if (!a.quiet)
    std::cerr << "wrote " << a.output << " (" << R.grid.size.transpose() << " grid, " << R.timings.cells
              << " cells, " << R.timings.total << " s)\n";
  return 0;
}

int reconstruct_command(const ReconstructArgs& a) {
  ReconstructOptions o;
  o.resolution = a.resolution;
  o.domain_scale = a.domain_scale;
  o.max_memory = a.max_memory_mib * double(1 << 20);
  o.field.field = parse_field_kind(a.field);
  o.field.gradient = parse_gradient_kind(a.gradient);
  o.face_mesh.spacing = a.spacing;
  if (!(a.max_cells >= 1.0 && a.max_cells <= 1e9))
    throw InputError("", "--max-cells", "must be between 1 and 1e9, got " + std::to_string(a.max_cells));
  o.partition.max_cells = std::size_t(a.max_cells);
  if (a.interpolation == "hermite") o.evaluate.interpolation = Interpolation::hermite;
  else if (a.interpolation == "linear") o.evaluate.interpolation = Interpolation::linear;
  else throw InputError("", "--interpolation", "unknown interpolation '" + a.interpolation + "' (expected hermite or linear)");
  std::string backend = a.backend;
  if (backend.empty() && std::getenv("XSR_BACKEND")) backend = std::getenv("XSR_BACKEND");
  o.evaluate.backend = parse_backend(backend.empty() ? "cpu" : backend);
  o.evaluate.threads = a.threads;
  o.evaluate.progress = !a.quiet;
  const AnySections s = read_sections(a.input);
  return s.dimension == 2 ? run_reconstruct<2>(s.s2, a, o) : run_reconstruct<3>(s.s3, a, o);
}

struct SliceArgs {
  std::string shape, output, planes;
  int random = 0, spread = 0;
  unsigned seed = 1;
};

int slice_command(const SliceArgs& a) {
  if (int(!a.planes.empty()) + int(a.random > 0) + int(a.spread > 0) != 1)
    throw InputError("", "slice", "give one of --random K, --spread K (K >= 1) or --planes PLANES.json");
  if (a.random > 10000 || a.spread > 10000)
    throw InputError("", a.random ? "--random" : "--spread", "at most 10000 planes (far more than a reconstruction can use)");
  if (extension(a.shape) == ".wkt") {
    const MultiPolygon2 shape = read_wkt(a.shape);
    std::vector<Section<2>> lines;
    if (!a.planes.empty()) lines = read_planes<2>(a.planes);
    else {
      bg::model::box<Point2> b;
      bg::envelope(shape, b);
      const Box<2> box(Vec<2>(b.min_corner().x(), b.min_corner().y()), Vec<2>(b.max_corner().x(), b.max_corner().y()));
      lines = a.random > 0 ? random_planes<2>(box, a.random, a.seed) : spread_planes<2>(box, a.spread, a.seed);
    }
    write_sections<2>(slice_polygon(shape, lines), a.output);
    return 0;
  }
  const TriangleMesh mesh = read_mesh(a.shape);
  std::vector<Section<3>> planes;
  if (!a.planes.empty()) planes = read_planes<3>(a.planes);
  else {
    Box<3> b;
    for (int i = 0; i < mesh.V.rows(); ++i) b.extend(mesh.V.row(i).transpose());
    planes = a.random > 0 ? random_planes<3>(b, a.random, a.seed) : spread_planes<3>(b, a.spread, a.seed);
  }
  write_sections<3>(slice_mesh(mesh, planes), a.output);
  return 0;
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(8);
  o << x;
  return o.str();
}

// The metrics name the reference's problem ("reference: zero volume"); prefix its path.
template <class F>
auto named(const std::string& ref, F metrics) {
  try {
    return metrics();
  } catch (const InputError& e) {
    throw InputError(ref + ": " + e.what());
  }
}

int eval_command(const std::string& ref, const std::string& rec, const std::string& sections) {
  if (extension(ref) == ".wkt") {
    const MultiPolygon2 A = read_wkt(ref), R = read_wkt(rec);
    const Metrics2 m = named(ref, [&] { return metrics_2(A, R); });
    std::cout << "{\"sym_diff\": " << number(m.sym_diff) << ", \"hausdorff\": " << number(m.hausdorff);
    if (!sections.empty()) std::cout << ", \"section_error\": " << number(section_error_2(R, read_sections_2(sections)));
    std::cout << "}\n";
    return 0;
  }
  const TriangleMesh A = read_mesh(ref), R = read_mesh(rec);
  const Metrics3 m = named(ref, [&] { return metrics_3(A, R); });
  std::cout << "{\"volume_ratio\": " << number(m.volume_ratio) << ", \"area_ratio\": " << number(m.area_ratio)
            << ", \"hausdorff\": " << number(m.hausdorff);
  if (!sections.empty()) std::cout << ", \"section_error\": " << number(section_error_3(R, read_sections_3(sections)));
  std::cout << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"xsr: smooth shapes from sparse, arbitrarily oriented cross sections"};
  app.require_subcommand(1);

  ReconstructArgs r;
  auto* rec = app.add_subcommand("reconstruct", "reconstruct a curve (2D) or surface (3D) from sections");
  rec->add_option("input", r.input, "sections file (.json or .csl)")->required();
  rec->add_option("-o,--output", r.output, "2D: .wkt or .svg; 3D: .off .obj .ply .stl")->required();
  rec->add_option("--resolution", r.resolution, "grid samples along the domain's longest side")->capture_default_str();
  rec->add_option("--backend", r.backend, "cpu or opencl (default: $XSR_BACKEND or cpu)");
  rec->add_option("--field", r.field, "sdf, chi or local")->capture_default_str();
  rec->add_option("--interpolation", r.interpolation, "hermite or linear")->capture_default_str();
  rec->add_option("--gradient", r.gradient, "off-contour gradient: zero or distance")->capture_default_str();
  rec->add_option("--save-field", r.save_field, "write the sampled field as NRRD");
  rec->add_option("--reference", r.reference, "2D: the original shape (.wkt), drawn dashed in the SVG");
  rec->add_option("--threads", r.threads, "CPU threads (0: every core)")->capture_default_str();
  rec->add_option("--domain-scale", r.domain_scale, "domain: the contours' box scaled by this")->capture_default_str();
  rec->add_option("--spacing", r.spacing, "face-mesh spacing in world units (0: automatic)")->capture_default_str();
  rec->add_option("--max-memory", r.max_memory_mib, "largest grid in MiB")->capture_default_str();
  rec->add_option("--max-cells", r.max_cells, "most cells the planes may cut the domain into")->capture_default_str();
  rec->add_flag("--timings", r.timings, "print seconds per stage as JSON on stderr");
  rec->add_flag("--quiet", r.quiet, "no progress or summary");

  SliceArgs s;
  auto* sl = app.add_subcommand("slice", "cut a shape (.wkt polygon or closed mesh) into sections");
  sl->add_option("shape", s.shape, "2D: .wkt; 3D: .off .obj .ply .stl")->required();
  sl->add_option("-o,--output", s.output, "sections file (.json, or .csl in 3D)")->required();
  sl->add_option("--random", s.random, "K random planes through the shape's box");
  sl->add_option("--spread", s.spread, "K planes spread over the shape: most across its longest axis");
  sl->add_option("--seed", s.seed, "random seed")->capture_default_str();
  sl->add_option("--planes", s.planes, "planes file {\"planes\": [{\"origin\": .., \"normal\": ..}]}");

  std::string ref, recon, sections;
  auto* ev = app.add_subcommand("eval", "compare a reconstruction with the original (DESIGN 3.4)");
  ev->add_option("reference", ref, "original shape (.wkt or mesh)")->required();
  ev->add_option("reconstruction", recon, "reconstruction (.wkt or mesh)")->required();
  ev->add_option("--sections", sections, "the input sections: also report section_error");

  bool devices = false;
  auto* info = app.add_subcommand("info", "what this build can use");
  info->add_flag("--devices", devices, "list the OpenCL platforms and devices");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  }
  try {
    if (*rec) return reconstruct_command(r);
    if (*sl) return slice_command(s);
    if (*ev) return eval_command(ref, recon, sections);
    if (*info) {
      const auto list = list_opencl_devices();
      if (list.empty()) std::cout << "no OpenCL platform\n";
      for (const auto& l : list) std::cout << l << "\n";
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
