// xsr: reconstruct shapes from cross sections (docs/cli.md).
//   xsr reconstruct INPUT -o OUTPUT [--roi NAME|NUMBER] [options]
//   xsr slice SHAPE -o OUT (--random K | --spread K | --parallel K | --planes PLANES.json) [--seed S] [--normals]
//   xsr eval REFERENCE RECONSTRUCTION [--sections INPUT [--roi NAME|NUMBER]]
//   xsr info --devices
// Exit status: 0 success, 2 bad usage or invalid input, 1 any other failure.
// The reconstruct flags are bound straight onto xsr::Options, so their defaults are the
// library's; of the library and this tool, this file is the only place that reads the
// environment (XSR_BACKEND, XSR_OPENCL_DEVICE).
#include <CLI/CLI.hpp>

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <type_traits>
#include <utility>

#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/io/shape_wkt.h"
#include "xsr/io/text_io.h"
#include "xsr/io/write_nrrd.h"
#include "xsr/io/write_svg.h"
#include "xsr/xsr.h"

using namespace xsr;

namespace {

// Options fields (and the readers' `roi`) and their flags: library errors name the field, the
// user sees the flag.
const std::pair<const char*, const char*> option_flags[] = {
    {"roi", "--roi"},
    {"resolution", "--resolution"},       {"field", "--field"},
    {"gradient", "--gradient"},           {"interpolation", "--interpolation"},
    {"backend", "--backend"},             {"device", "--device"},
    {"sampling", "--sampling"},           {"far_field_tolerance", "--far-field-tolerance"},
    {"extraction", "--extraction"},       {"keep_unsupported", "--keep-unsupported"},
    {"remesh", "--remesh"},
    {"threads", "--threads"},             {"spacing", "--spacing"},
    {"domain_scale", "--domain-scale"},   {"max_memory_mib", "--max-memory"},
    {"max_cells", "--max-cells"},         {"plane_tolerance", "--plane-tolerance"},
    {"partition_tolerance", "--partition-tolerance"}, {"snap", "--snap"},
    {"contour_tolerance", "--contour-tolerance"}};

// A warning names options as Options does ("keep_unsupported keeps them"): here each name with
// an underscore, which no plain word has, becomes its flag.
std::string with_flag_names(std::string m) {
  for (const auto& [name, flag] : option_flags) {
    const std::string n = name;
    if (n.find('_') == std::string::npos) continue;
    auto word = [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; };
    for (std::size_t at = 0; (at = m.find(n, at)) != std::string::npos;) {
      const bool whole = (at == 0 || !word(m[at - 1])) && (at + n.size() == m.size() || !word(m[at + n.size()]));
      if (whole) {
        m.replace(at, n.size(), flag);
        at += std::string(flag).size();
      } else {
        at += n.size();
      }
    }
  }
  return m;
}

InputError with_flags(const InputError& e) {
  std::string where = e.where, problem = e.problem;
  for (const auto& [name, flag] : option_flags) {
    if (where == name) where = flag;
    const std::string paren = std::string("(") + name + ")";
    for (std::size_t at; (at = problem.find(paren)) != std::string::npos;)
      problem.replace(at, paren.size(), std::string("(") + flag + ")");
  }
  if (e.where.empty() && e.file.empty()) return InputError(problem);
  return InputError(e.file, where, problem);
}

using detail::extension;   // lower case, with its dot
bool is_mesh(const std::string& e) { return e == ".off" || e == ".obj" || e == ".ply" || e == ".stl"; }

// The library's errors about shapes and sections in memory name no file (the slicer's "section 3:
// the cut gives an open polyline", the metrics' "reference: zero volume"): file_of(where) names
// the file they came from, or "" where the problem is no file's (an option's).
template <class F, class File>
auto naming_file(F f, File file_of) {
  try {
    return f();
  } catch (const InputError& e) {
    if (!e.file.empty()) throw;
    throw InputError(file_of(e.where), e.where, e.problem);
  }
}

// An output's folder must exist before the work starts, not when its result is written.
void check_output_folder(const std::string& path, const char* flag) {
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  std::error_code ec;
  if (!folder.empty() && !std::filesystem::is_directory(folder, ec))
    throw InputError(path, flag, "its folder " + folder.string() + " does not exist");
  if (std::filesystem::is_directory(path, ec)) throw InputError(path, flag, "is a folder; give the file to write");
}

struct ReconstructArgs {
  std::string input, output, save_field, reference, roi;
  bool quiet = false, timings = false;
};

// An enum option given by name, parsed by the library (its error names the option).
template <class E>
CLI::Option* add_enum(CLI::App* app, const char* flag, E& value, E (*parse)(const std::string&), const char* help) {
  return app->add_option_function<std::string>(flag, [&value, parse](const std::string& s) { value = parse(s); }, help)
      ->default_str(to_string(value));
}

template <int D>
int run_reconstruct(const Sections<D>& S, const ReconstructArgs& a, const Options& o) {
  check_output_folder(a.output, "--output");
  const std::string ext = extension(a.output);
  if (D == 2 && ext != ".wkt" && ext != ".svg")
    throw InputError(a.output, "", "a 2D reconstruction is written as .wkt or .svg, not '" + ext + "'");
  if (D == 3 && !is_mesh(ext))
    throw InputError(a.output, "", "a 3D reconstruction is written as .off, .obj, .ply or .stl, not '" + ext + "'");
  if (!a.save_field.empty()) check_output_folder(a.save_field, "--save-field");
  MultiPolygon2 reference;
  if (!a.reference.empty()) {
    if (D != 2) throw InputError(a.reference, "", "--reference is for 2D figures");
    reference = read_wkt(a.reference);
  }
  // The pipeline's errors about sections are the input file's; those about options are not.
  const Result<D> R = naming_file([&] { return reconstruct<D>(S, o); }, [&](const std::string& where) {
    return where.rfind("section", 0) == 0 ? a.input : std::string();
  });
  // Several labels: OUTPUT holds them all (3D and .wkt: the boundary of their union; .svg: every
  // label in its colour) and OUTPUT_label<K>.<ext> each label's own shape.
  std::vector<std::string> written;
  const std::string stem = a.output.substr(0, a.output.size() - ext.size());
  if constexpr (D == 2) {
    SvgOptions svg;
    if (!a.reference.empty()) svg.reference = &reference;
    for (const auto& m : R.materials) svg.materials.emplace_back(m.label, m.polygons);
    auto write = [&](const std::string& path, const MultiPolygon2& shape, const SvgOptions& opt) {
      if (ext == ".wkt") write_wkt(path, shape);
      else write_svg(path, shape, S, R.domain, opt);
    };
    write(a.output, R.polygons, svg);
    for (const auto& m : R.materials) {
      SvgOptions one = svg;
      one.materials = {{m.label, m.polygons}};
      written.push_back(stem + "_label" + std::to_string(m.label) + ext);
      write(written.back(), m.polygons, one);
    }
  } else {
    write_mesh(a.output, R.V, R.F, R.N, o.warning);
    for (const auto& m : R.materials) {
      written.push_back(stem + "_label" + std::to_string(m.label) + ext);
      write_mesh(written.back(), m.V, m.F, m.N, o.warning);
    }
  }
  if (!a.save_field.empty()) write_nrrd<D>(a.save_field, R.grid);
  if (a.timings) {
    std::string json = R.timings.to_json();
    json.insert(json.size() - 1, ", \"backend\": \"" + to_string(o.backend) + "\"");
    std::cerr << json << "\n";
  }
  if (!a.quiet) {
    std::cerr << "wrote " << a.output << " (" << R.grid.size.transpose() << " grid, " << R.timings.cells
              << " cells, " << R.timings.total << " s)\n";
    for (std::size_t l = 0; l < written.size(); ++l)
      std::cerr << "wrote " << written[l] << " (label " << R.materials[l].label << ")\n";
  }
  return 0;
}

int reconstruct_command(const ReconstructArgs& a, Options o) {
  o.warning = [](const std::string& m) { std::cerr << "warning: " << with_flag_names(m) << "\n"; };
  if (!a.quiet && isatty(fileno(stderr)))
    o.progress = [](const std::string& stage, double fraction) {
      std::fprintf(stderr, "\r%s %3d%%%s", stage.c_str(), int(std::lround(100 * fraction)), fraction >= 1 ? "\n" : "");
    };
  const AnySections s = read_any_sections(a.input, o.warning, a.roi);
  return s.dimension == 2 ? run_reconstruct<2>(s.s2, a, o) : run_reconstruct<3>(s.s3, a, o);
}

// The most planes slice makes or reads, far more than a reconstruction can use.
constexpr int max_slice_planes = 10000;
const std::string too_many_planes =
    "at most " + std::to_string(max_slice_planes) + " planes (far more than a reconstruction can use)";

// The planes of a planes file, at most max_slice_planes of them.
template <int D>
std::vector<Section<D>> planes_file(const std::string& path) {
  std::vector<Section<D>> planes = read_planes<D>(path);
  if (planes.size() > std::size_t(max_slice_planes))
    throw InputError(path, "", std::to_string(planes.size()) + " planes: " + too_many_planes);
  return planes;
}

struct SliceArgs {
  std::string shape, output, planes;
  int random = 0, spread = 0, parallel = 0;
  unsigned seed = 1;
  bool normals = false;
};

int slice_command(const SliceArgs& a) {
  if (int(!a.planes.empty()) + int(a.random > 0) + int(a.spread > 0) + int(a.parallel > 0) != 1)
    throw InputError("", "slice", "give one of --random K, --spread K, --parallel K (K >= 1) or --planes PLANES.json");
  if (std::max({a.random, a.spread, a.parallel}) > max_slice_planes)
    throw InputError("", a.random ? "--random" : a.spread ? "--spread" : "--parallel", too_many_planes);
  check_output_folder(a.output, "--output");
  // The planes through the shape's box, as the flag says.
  const auto planes_in = [&a](const auto& box) {
    constexpr int D = std::decay_t<decltype(box)>::AmbientDimAtCompileTime;
    return a.random > 0 ? random_planes<D>(box, a.random, a.seed)
                        : a.spread > 0 ? spread_planes<D>(box, a.spread, a.seed) : parallel_planes<D>(box, a.parallel);
  };
  if (extension(a.shape) == ".wkt") {
    const MultiPolygon2 shape = read_wkt(a.shape);
    std::vector<Section<2>> lines;
    if (!a.planes.empty()) {
      lines = planes_file<2>(a.planes);
    } else {
      bg::model::box<Point2> b;
      bg::envelope(shape, b);
      const Box<2> box(Vec<2>(b.min_corner().x(), b.min_corner().y()), Vec<2>(b.max_corner().x(), b.max_corner().y()));
      lines = planes_in(box);
    }
    write_sections<2>(a.output, naming_file([&] { return slice_polygon(shape, lines, a.normals); },
                                            [&](const std::string&) { return a.shape; }));
    return 0;
  }
  const TriangleMesh mesh = read_mesh(a.shape);
  std::vector<Section<3>> planes;
  if (!a.planes.empty()) {
    planes = planes_file<3>(a.planes);
  } else {
    Box<3> b;
    for (int i = 0; i < mesh.V.rows(); ++i) b.extend(mesh.V.row(i).transpose());
    planes = planes_in(b);
  }
  write_sections<3>(a.output, naming_file([&] { return slice_mesh(mesh, planes, a.normals); },
                                          [&](const std::string&) { return a.shape; }));
  return 0;
}

std::string number(double x) {
  if (!std::isfinite(x)) return "null";
  std::ostringstream o;
  o.precision(8);
  o << x;
  return o.str();
}

int eval_command(const std::string& ref, const std::string& rec, const std::string& sections, const std::string& roi) {
  if (!roi.empty() && sections.empty()) throw InputError("", "--roi", "picks the ROI of --sections: give --sections too");
  // The metrics say which shape a problem is in ("reference: ...", "reconstruction face 3: ...").
  const auto file_of = [&](const std::string& where) { return where.rfind("reconstruction", 0) == 0 ? rec : ref; };
  std::ostringstream out;   // printed once everything is measured: no half a line on an error
  if (extension(ref) == ".wkt") {
    const MultiPolygon2 A = read_wkt(ref), R = read_wkt(rec);
    const Metrics2 m = naming_file([&] { return metrics_2(A, R); }, file_of);
    out << "{\"sym_diff\": " << number(m.sym_diff) << ", \"hausdorff\": " << number(m.hausdorff);
    if (!sections.empty()) {
      const Sections<2> S = read_sections<2>(sections, print_warning, roi);
      naming_file([&] {
        out << ", \"section_error\": " << number(section_error_2(R, S))
            << ", \"unsupported_components\": " << unsupported_components_2(R, S);
      }, file_of);
    }
  } else {
    const TriangleMesh A = read_mesh(ref), R = read_mesh(rec);
    const Metrics3 m = naming_file([&] { return metrics_3(A, R); }, file_of);
    out << "{\"volume_ratio\": " << number(m.volume_ratio) << ", \"area_ratio\": " << number(m.area_ratio)
        << ", \"hausdorff\": " << number(m.hausdorff) << ", \"normal_angle\": " << number(m.normal_angle)
        << ", \"normal_consistency\": " << number(m.normal_consistency) << ", \"slivers\": " << count_slivers(R);
    if (!sections.empty()) {
      const Sections<3> S = read_sections<3>(sections, print_warning, roi);
      naming_file([&] {
        out << ", \"section_error\": " << number(section_error_3(R, S))
            << ", \"unsupported_components\": " << unsupported_components_3(R, S);
      }, file_of);
    }
  }
  std::cout << out.str() << "}\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"xsr: smooth shapes from sparse, arbitrarily oriented cross sections"};
  app.require_subcommand(1);

  ReconstructArgs r;
  Options o;
  auto* rec = app.add_subcommand("reconstruct", "reconstruct a curve (2D) or surface (3D) from sections");
  rec->add_option("input", r.input, "sections file (.json, .csl, or .dcm: a DICOM RT Structure Set)")->required();
  rec->add_option("--roi", r.roi, "the ROI of a DICOM RT Structure Set, by name or number (default: every ROI, each a label, its number)");
  rec->add_option("-o,--output", r.output, "2D: .wkt or .svg; 3D: .off .obj .ply .stl (labelled contours: also OUTPUT_label<K> per label)")->required();
  rec->add_option("--resolution", o.resolution, "grid samples along the domain's longest side")->capture_default_str();
  add_enum(rec, "--backend", o.backend, &parse_backend, "cpu or opencl")->envname("XSR_BACKEND");
  rec->add_option("--device", o.device, "OpenCL device platform:device (default: the first with doubles)")
      ->envname("XSR_OPENCL_DEVICE");
  add_enum(rec, "--sampling", o.sampling, &parse_sampling,
           "sparse (evaluate near the surface only) or dense (every sample, the reference)");
  add_enum(rec, "--extraction", o.extraction, &parse_extraction,
           "conforming (the output holds every interval / contour exactly and crosses no line / plane elsewhere) or grid "
           "(marching squares / cubes); one label only: several labels are always extracted from the grid");
  rec->add_flag("--keep-unsupported", o.keep_unsupported,
                "conforming: keep the components through no interval end / contour (default: dropped with a warning)");
  rec->add_option("--remesh", o.remesh,
                  "3D, one label: remesh to this edge length (world units; CGAL isotropic remeshing, the contours kept; 0: none)")
      ->capture_default_str();
  rec->add_option("--far-field-tolerance", o.far_field_tolerance,
                  "3D: triangles smaller than this times their distance are summed by the far-field rule (0: exact)")
      ->capture_default_str();
  add_enum(rec, "--field", o.field, &parse_field, "sdf, chi or local");
  add_enum(rec, "--interpolation", o.interpolation, &parse_interpolation, "hermite, linear or across (cubic Hermite along each cell's direction, between the two faces a line meets)");
  add_enum(rec, "--gradient", o.gradient, &parse_gradient, "gradients at the face vertices: zero, distance or surface");
  rec->add_option("--threads", o.threads, "CPU threads (0: every core)")->capture_default_str();
  rec->add_option("--spacing", o.spacing, "face-mesh spacing in world units (0: automatic)")->capture_default_str();
  rec->add_option("--domain-scale", o.domain_scale, "domain: the contours' box scaled by this (a stack closes about halfway to its side)")->capture_default_str();
  rec->add_option("--max-memory", o.max_memory_mib, "largest grid storage in MiB (estimated first, enforced while sampling)")->capture_default_str();
  rec->add_option("--max-cells", o.max_cells, "most cells the planes may cut the domain into")->capture_default_str();
  rec->add_option("--plane-tolerance", o.plane_tolerance, "on-plane tolerance, relative to the domain's diagonal")
      ->capture_default_str();
  rec->add_option("--partition-tolerance", o.partition_tolerance, "arrangement tolerance, relative to the diagonal")
      ->capture_default_str();
  rec->add_option("--snap", o.snap, "contour-to-arrangement snapping distance, relative to the diagonal")
      ->capture_default_str();
  rec->add_option("--contour-tolerance", o.contour_tolerance,
                  "3D: thin each contour to within this of it, relative to the diagonal (0: every point kept)")
      ->capture_default_str();
  rec->add_option("--save-field", r.save_field, "write the sampled field as NRRD");
  rec->add_option("--reference", r.reference, "2D: the original shape (.wkt), drawn dashed in the SVG");
  rec->add_flag("--timings", r.timings, "print seconds per stage as JSON on stderr");
  rec->add_flag("--quiet", r.quiet, "no progress or summary");

  SliceArgs s;
  auto* sl = app.add_subcommand("slice", "cut a shape (.wkt polygon or closed mesh) into sections");
  sl->add_option("shape", s.shape, "2D: .wkt; 3D: .off .obj .ply .stl")->required();
  sl->add_option("-o,--output", s.output, "sections file (.json, or .csl in 3D)")->required();
  sl->add_option("--random", s.random, "K random planes through the shape's box");
  sl->add_option("--spread", s.spread, "K planes spread over the shape: most across its longest axis");
  sl->add_option("--parallel", s.parallel, "K parallel planes across the shape's longest axis, evenly spaced");
  sl->add_option("--seed", s.seed, "random seed")->capture_default_str();
  sl->add_option("--planes", s.planes, "planes file {\"planes\": [{\"origin\": .., \"normal\": ..}]}");
  sl->add_flag("--normals", s.normals, "write the shape's outward normal at every contour point (.json only)");

  std::string ref, recon, sections, eval_roi;
  auto* ev = app.add_subcommand("eval", "compare a reconstruction with the original (docs/metrics.md)");
  ev->add_option("reference", ref, "original shape (.wkt or mesh)")->required();
  ev->add_option("reconstruction", recon, "reconstruction (.wkt or mesh)")->required();
  ev->add_option("--sections", sections, "the input sections: also report section_error and unsupported_components");
  ev->add_option("--roi", eval_roi, "the ROI of --sections when it is a DICOM RT Structure Set (name or number)");

  bool devices = false;
  auto* info = app.add_subcommand("info", "what this build can use");
  info->add_flag("--devices", devices, "list the OpenCL platforms and devices");

  try {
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
    if (*rec) return reconstruct_command(r, o);
    if (*sl) return slice_command(s);
    if (*ev) return eval_command(ref, recon, sections, eval_roi);
    if (*info) {
      if (!built_with_opencl()) std::cout << "this build has no OpenCL (XSR_WITH_OPENCL=OFF)\n";
      const auto list = list_opencl_devices();
      if (built_with_opencl() && list.empty()) std::cout << "no OpenCL platform\n";
      for (const auto& l : list) std::cout << l << "\n";
      return 0;
    }
  } catch (const InputError& e) {
    std::cerr << "error: " << with_flags(e).what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 1;
}
