// xsr_bench (Google Benchmark): the interpolation throughput of both backends on one input, in
// (grid point x boundary simplex) pairs per second, and the whole reconstruction time
// (xsr::reconstruct: validation, field, interpolation, extraction) of the thesis's femur
// (7 random planes, seed 1) at resolutions 64, 128 and 250 (docs/performance.md).
//
//   xsr_bench [FEMUR.off] [--seed=S] [--threads=N] [--benchmark_filter=...]
// --threads: the CPU backend's threads (default: every core); PoCL's are set by its own
// POCL_MAX_PTHREAD_COUNT.
// FEMUR.off defaults to $XSR_DATA_DIR/meshes/femur.off, else build/data/meshes/femur.off
// (make bench runs it from the repository root). Without a usable OpenCL device the OpenCL
// benchmarks report the error and are skipped.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <string>

#include "xsr/partition/cell_boundaries.h"
#include "xsr/core/error.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/io/mesh_io.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/reconstruct.h"
#include "xsr/eval/slice.h"

using namespace xsr;

namespace {

int cpu_threads = 0;   // --threads

// The femur's sections and, for the throughput benchmark, the evaluator's input at one
// resolution (everything sample_field<3> does before interpolation).
struct Input {
  Sections<3> sections;
  std::vector<CellBoundary<3>> cells;
  std::vector<CellBatch> batches;
  Grid<3> grid;
  double eps = 0.0;
  std::int64_t pairs = 0, points = 0;
};

std::unique_ptr<Input> load(const std::string& path, int resolution, unsigned seed) {
  auto in = std::make_unique<Input>();
  const TriangleMesh femur = read_mesh(path);
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  in->sections = slice_mesh(femur, random_planes<3>(box, 7, seed));

  const Options o;
  const Box<3> domain = default_domain(in->sections, o.domain_scale);
  std::vector<Hyperplane<3>> cuts;
  for (const auto& s : in->sections.sections) cuts.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(domain, cuts, o);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, in->sections, o);
  const BoundaryField<3> field = boundary_field<3>(P, B, in->sections, o);
  in->cells = cell_boundaries_with_field<3>(B, field);
  in->grid = make_grid<3>(domain, resolution);
  in->batches = batch_points<3>(P, in->grid, {}, 0);
  in->eps = 1e-12 * domain.diagonal().norm();   // as sample_field<3>
  for (const auto& b : in->batches) {
    in->points += std::int64_t(b.points.size());
    in->pairs += std::int64_t(b.points.size()) * in->cells[b.cell].F.rows();
  }
  return in;
}

// Builds the OpenCL program outside the timed loops (it is cached per process).
bool opencl_ready(std::string& why) {
  try {
    Grid<3> g = make_grid<3>(Box<3>(Vec<3>::Zero(), Vec<3>::Ones()), 2);
    Options o;
    o.backend = Backend::opencl;
    std::vector<CellBatch> none;
    evaluate_points<3>({}, none, g, 1e-12, o);
    return true;
  } catch (const std::exception& e) {
    why = e.what();
    return false;
  }
}

void interpolation(benchmark::State& state, const Input* in, Backend backend) {
  std::string why;
  if (backend == Backend::opencl && !opencl_ready(why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  Options o;
  o.backend = backend;
  o.threads = cpu_threads;
  std::vector<CellBatch> batches = in->batches;
  EvaluateStats st;
  // One untimed run: PoCL compiles a kernel's work-group code at its first launch.
  evaluate_points<3>(in->cells, batches, in->grid, in->eps, o, &st);
  for (auto _ : state) {
    evaluate_points<3>(in->cells, batches, in->grid, in->eps, o, &st);
    benchmark::DoNotOptimize(batches[0].values.data());
  }
  state.counters["pairs/s"] = benchmark::Counter(double(in->pairs), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs"] = double(in->pairs);
  state.counters["points"] = double(in->points);
  state.SetLabel(st.device);
}

void reconstruction(benchmark::State& state, const Input* in, Backend backend, int resolution) {
  std::string why;
  if (backend == Backend::opencl && !opencl_ready(why)) {
    state.SkipWithError(why.c_str());
    return;
  }
  Options o;
  o.resolution = resolution;
  o.backend = backend;
  o.threads = cpu_threads;
  Timings t;
  for (auto _ : state) {
    const Result<3> r = reconstruct<3>(in->sections, o);
    benchmark::DoNotOptimize(r.F.data());
    t = r.timings;
  }
  state.counters["interpolation_s"] = t.interpolation;
  state.counters["extraction_s"] = t.extraction;
  state.counters["pairs/s"] = t.interpolation > 0 ? double(t.evaluate.pairs) / t.interpolation : 0.0;
  state.counters["points"] = double(t.evaluate.points);
  state.counters["cells"] = t.cells;
  state.SetLabel(t.evaluate.device);
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  std::string path;
  unsigned seed = 1;   // the planes of docs/performance.md
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    try {
      if (a.rfind("--seed=", 0) == 0) seed = unsigned(std::stoul(a.substr(7)));
      else if (a.rfind("--threads=", 0) == 0) cpu_threads = std::stoi(a.substr(10));
      else if (a[0] != '-') path = a;
    } catch (const std::exception&) {
      std::fprintf(stderr, "xsr_bench: %s: not a number\n", a.c_str());
      return 2;
    }
  }
  if (path.empty()) {
    const char* dir = std::getenv("XSR_DATA_DIR");
    path = dir ? std::string(dir) + "/meshes/femur.off" : "build/data/meshes/femur.off";
  }
  if (!std::ifstream(path).good()) {
    std::fprintf(stderr, "xsr_bench: %s not found (pass the femur's path, or run make data)\n", path.c_str());
    return 2;
  }
  std::unique_ptr<Input> in;
  try {
    in = load(path, 32, seed);   // the throughput input: 32 samples along the femur, ~5e7 pairs
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xsr_bench: %s\n", e.what());
    return 1;
  }
  for (Backend b : {Backend::cpu, Backend::opencl})
    benchmark::RegisterBenchmark(("interpolation/" + to_string(b)).c_str(), interpolation, in.get(), b)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(1.0);
  for (int resolution : {64, 128, 250})
    for (Backend b : {Backend::cpu, Backend::opencl})
      benchmark::RegisterBenchmark(("reconstruct/" + to_string(b) + "/" + std::to_string(resolution)).c_str(),
                                   reconstruction, in.get(), b, resolution)
          ->Unit(benchmark::kSecond)
          ->UseRealTime()
          ->Iterations(1);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
