// xsr_bench: how fast the field is sampled, and how that scales (docs/performance.md).
//
//   xsr_bench [--data=DIR] [--resolutions=64,128,250,512] [--dense-pairs=N] [--threads=N]
//             [--backends=cpu] [--inputs=femur,elephant,hand,femur-stack] [--far-field-tolerance=T]
//             [--seed=S] [--throughput]
//
// One Markdown table, one row per input, resolution and mode, every figure from this run:
//   dense        every sample, every triangle exact (the reference);
//   sparse       samples near the surface only (Options::sampling), every triangle exact;
//   sparse+far   sparse, with the far-field rules (Options::far_field_tolerance: the default,
//                or --far-field-tolerance);
//   sparse+across  on a stack of parallel planes only: sparse, Options::interpolation across
//                (another interpolant, so no error against dense is given).
// Columns: samples summed, (sample, simplex) pairs, interpolation seconds (wall), processor
// seconds of the whole call (every thread; steadier than wall time on a shared machine), grid
// storage (MiB), the ratios of the dense run's times to this row's (wall, processor), and the
// largest |F - F_exact| (× the domain's diagonal) over the samples both evaluated (against
// dense, else exact sparse), and the samples sparse sampling settled on the other side than
// dense's value (where dense ran).
// Dense and exact sparse runs whose pair count exceeds --dense-pairs (default 2.5e9) are not
// run: a dense time is then estimated from its count of pairs and the dense throughput
// measured on the same input at the last resolution where dense ran (so give --resolutions
// ascending), and marked "est.".
// The OpenCL program is built before the first row (once per process, not a cost per grid).
// Inputs (Debian's libcgal-demo meshes, make data): femur.off cut by 7 random planes,
// elephant.off by 20 random planes, hand.off by 60 planes spread along its length, femur.off by
// 20 parallel planes across its length (femur-stack).
// --throughput runs the Google Benchmark interpolation throughput instead (pairs per second of
// both backends on the femur at resolution 32).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <tuple>

#include "xsr/core/error.h"
#include "xsr/eval/slice.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/io/mesh_io.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {

int cpu_threads = 0;   // --threads
unsigned seed = 1;     // --seed
double far_tolerance = Options().far_field_tolerance;   // --far-field-tolerance

struct Input {
  std::string name;
  Sections<3> sections;
  bool stack = false;   // parallel planes: also the sparse+across row
};

enum class Planes { random, spread, parallel };

// The mesh cut by k planes: random, spread over its box, or parallel across its longest axis.
Input cut(const std::string& dir, const std::string& mesh, int k, Planes kind) {
  const TriangleMesh m = read_mesh(dir + "/meshes/" + mesh);
  Box<3> box;
  for (int i = 0; i < m.V.rows(); ++i) box.extend(m.V.row(i).transpose());
  std::vector<Section<3>> planes;
  if (kind == Planes::parallel) {
    int axis = 0;
    box.sizes().maxCoeff(&axis);
    planes.resize(std::size_t(k));
    for (int i = 0; i < k; ++i) {
      planes[std::size_t(i)].normal = Vec<3>::Unit(axis);
      planes[std::size_t(i)].origin = box.center();
      planes[std::size_t(i)].origin[axis] = box.min()[axis] + (i + 0.5) * box.sizes()[axis] / k;
    }
  } else {
    planes = kind == Planes::spread ? spread_planes<3>(box, k, seed) : random_planes<3>(box, k, seed);
  }
  const char* what[] = {" random", " spread", " parallel"};
  return {mesh + ", " + std::to_string(k) + what[int(kind)] + " planes", slice_mesh(m, planes), kind == Planes::parallel};
}

// The pairs dense sampling would sum (every sample against its cell's boundary, counted only)
// and the storage it would take.
std::int64_t dense_pairs(const Sections<3>& S, int resolution, double& mib) {
  const Options o;
  const Box<3> domain = default_domain(S, o.domain_scale);
  std::vector<Hyperplane<3>> cuts;
  for (const auto& s : S.sections) cuts.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(domain, cuts, o);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, S, o, [](const std::string&) {});
  Grid<3> g = make_grid<3>(domain, resolution);
  mib = (double(g.block_count()) * (Grid<3>::block_samples * sizeof(double) + 5.0)) / double(1 << 20);
  std::int64_t pairs = 0;
  for (const auto& b : batch_points<3>(P, g, {}, cpu_threads)) pairs += std::int64_t(b.points.size()) * B.cells[b.cell].size();
  return pairs;
}

double storage_mib(const Grid<3>& g) {
  return (double(g.values.size()) * sizeof(double) + double(g.slot.size()) * 5.0) / double(1 << 20);
}

// The largest |F - F_exact| over the samples both evaluated (× the diagonal), and the number of
// samples `g` settled (±inf) on the other side than exact's value.
std::pair<double, std::int64_t> compare(const Grid<3>& exact, const Grid<3>& g, double diagonal) {
  double worst = 0.0;
  std::int64_t wrong = 0;
  for (std::int64_t i = 0; i < g.count(); ++i) {
    const double a = exact.value(i), b = g.value(i);
    if (std::isfinite(a) && std::isfinite(b)) worst = std::max(worst, std::abs(a - b));
    else if (std::isfinite(a) && std::isinf(b)) wrong += (b > 0) != (a >= 0);
  }
  return {worst / diagonal, wrong};
}

struct Row {
  std::string mode, backend;
  std::int64_t points = 0, pairs = 0;
  double seconds = 0, mib = 0, error = -1;   // error < 0: no exact run to compare with
  double cpu = 0;                             // processor seconds of the whole call, all threads
  std::int64_t wrong = -1;                    // settled samples on the wrong side (< 0: not compared)
  bool estimated = false, failed = false;
  std::string why;
};

Result<3> run(const Sections<3>& S, int resolution, Sampling sampling, double far, Backend backend, Row& row,
              Interpolation how = Interpolation::hermite) {
  Options o;
  o.interpolation = how;
  o.resolution = resolution;
  o.sampling = sampling;
  o.far_field_tolerance = far;
  o.backend = backend;
  o.threads = cpu_threads;
  o.warning = [](const std::string&) {};
  timespec t0{}, t1{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t0);
  Result<3> r = sample_field<3>(S, o);
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t1);
  row.cpu = double(t1.tv_sec - t0.tv_sec) + 1e-9 * double(t1.tv_nsec - t0.tv_nsec);
  row.points = r.timings.evaluate.points;
  row.pairs = r.timings.evaluate.pairs;
  row.seconds = r.timings.interpolation;
  row.mib = storage_mib(r.grid);
  return r;
}

void print(const Input& in, int resolution, const Row& r, const Row& dense) {
  char line[512];
  if (r.failed) {
    std::snprintf(line, sizeof line, "| %s | %d | %s | %s | %s |||||||||\n", in.name.c_str(), resolution, r.mode.c_str(),
                  r.backend.c_str(), r.why.c_str());
  } else {
    char error[32] = "n/a", wrong[32] = "n/a";
    if (r.error >= 0) std::snprintf(error, sizeof error, "%.1e", r.error);
    if (r.wrong >= 0) std::snprintf(wrong, sizeof wrong, "%lld", static_cast<long long>(r.wrong));
    const char* est = r.estimated || dense.estimated ? " est." : "";
    std::snprintf(line, sizeof line, "| %s | %d | %s | %s | %s | %.3g | %.3g%s | %.3g%s | %.1f | %.1f%s | %.1f%s | %s | %s |\n",
                  in.name.c_str(), resolution, r.mode.c_str(), r.backend.c_str(),
                  r.estimated ? "" : std::to_string(r.points).c_str(), double(r.pairs), r.seconds,
                  r.estimated ? " est." : "", r.cpu, r.estimated ? " est." : "", r.mib, dense.seconds / r.seconds, est,
                  dense.cpu / r.cpu, est, error, wrong);
  }
  std::fputs(line, stdout);
  std::fflush(stdout);
}

int table(const std::string& dir, const std::vector<int>& resolutions, double dense_limit,
          const std::vector<Backend>& backends, const std::string& names) {
  std::vector<Input> inputs;
  const auto wanted = [&](const char* name) { return ("," + names + ",").find(std::string(",") + name + ",") != std::string::npos; };
  try {
    if (wanted("femur")) inputs.push_back(cut(dir, "femur.off", 7, Planes::random));
    if (wanted("elephant")) inputs.push_back(cut(dir, "elephant.off", 20, Planes::random));
    if (wanted("hand")) inputs.push_back(cut(dir, "hand.off", 60, Planes::spread));
    if (wanted("femur-stack")) inputs.push_back(cut(dir, "femur.off", 20, Planes::parallel));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xsr_bench: %s (run make data)\n", e.what());
    return 2;
  }
  // The OpenCL program is built (PoCL: loaded from its cache) once per process, at the first
  // evaluation: do that before the first timed row.
  if (std::find(backends.begin(), backends.end(), Backend::opencl) != backends.end() && !inputs.empty()) {
    Row warm{"", ""};
    try {
      run(inputs[0].sections, 8, Sampling::sparse, far_tolerance, Backend::opencl, warm);
    } catch (const std::exception&) {
      // the rows report it
    }
  }
  std::printf("| input | resolution | mode | backend | samples summed | pairs | interpolation s | cpu s | storage MiB | "
              "dense / this | dense / this, cpu | max abs(F - exact) / diagonal | wrong sides |\n"
              "|---|---:|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Input& in : inputs) {
    double dense_rate = 0.0, dense_cpu_rate = 0.0;   // exact pairs per second (wall, cpu), dense, on this input
    const double diagonal = default_domain(in.sections, Options().domain_scale).diagonal().norm();
    for (int res : resolutions) {
      Row dense{"dense", "cpu"};
      Result<3> exact;
      bool have_exact = false;
      double dense_mib = 0.0;
      const std::int64_t pairs = dense_pairs(in.sections, res, dense_mib);
      if (double(pairs) <= dense_limit) {
        exact = run(in.sections, res, Sampling::dense, 0.0, Backend::cpu, dense);
        dense.error = 0.0;
        dense.wrong = 0;
        dense_rate = double(dense.pairs) / dense.seconds;
        dense_cpu_rate = double(dense.pairs) / dense.cpu;
        have_exact = true;
      } else {
        dense.points = 0;
        dense.pairs = pairs;
        dense.seconds = double(pairs) / dense_rate;
        dense.cpu = double(pairs) / dense_cpu_rate;
        dense.estimated = true;
        dense.mib = dense_mib;
        dense.error = 0.0;
      }
      print(in, res, dense, dense);

      // The default (sparse + far field) on each backend, then exact sparse where affordable.
      std::vector<Row> fast_rows;
      Result<3> fast_cpu;
      for (Backend b : backends) {
        Row fast{"sparse+far", to_string(b)};
        try {
          Result<3> r = run(in.sections, res, Sampling::sparse, far_tolerance, b, fast);
          if (have_exact) std::tie(fast.error, fast.wrong) = compare(exact.grid, r.grid, diagonal);
          if (b == Backend::cpu) fast_cpu = std::move(r);
        } catch (const std::exception& e) {
          fast.failed = true;
          fast.why = e.what();
        }
        fast_rows.push_back(fast);
      }
      Row sparse{"sparse", "cpu"};
      if (!fast_rows.empty() && double(fast_rows[0].pairs) <= dense_limit) {
        const Result<3> sparse_exact = run(in.sections, res, Sampling::sparse, 0.0, Backend::cpu, sparse);
        if (have_exact) std::tie(sparse.error, sparse.wrong) = compare(exact.grid, sparse_exact.grid, diagonal);
        else
          for (Row& f : fast_rows)
            if (!f.failed && f.backend == "cpu") f.error = compare(sparse_exact.grid, fast_cpu.grid, diagonal).first;
        print(in, res, sparse, dense);
      }
      for (const Row& f : fast_rows) print(in, res, f, dense);
      if (in.stack) {
        Row across{"sparse+across", "cpu"};
        run(in.sections, res, Sampling::sparse, far_tolerance, Backend::cpu, across, Interpolation::across);
        print(in, res, across, dense);
      }
    }
  }
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  std::printf("\nPeak resident memory of the whole run: %.0f MiB. Errors of sparse+far rows without a dense run are "
              "against the exact sparse run (the same samples); 0 where neither ran.\n", double(u.ru_maxrss) / 1024.0);
  return 0;
}

// --throughput: pairs per second of both backends on the femur at resolution 32.
struct Throughput {
  std::vector<CellBoundary<3>> cells;
  std::vector<CellBatch> batches;
  Grid<3> grid;
  double eps = 0.0;
  std::int64_t pairs = 0, points = 0;
};

std::unique_ptr<Throughput> load(const Sections<3>& S, int resolution) {
  auto in = std::make_unique<Throughput>();
  const Options o;
  const Box<3> domain = default_domain(S, o.domain_scale);
  std::vector<Hyperplane<3>> cuts;
  for (const auto& s : S.sections) cuts.push_back(s.hyperplane());
  const Partition<3> P = partition_domain<3>(domain, cuts, o);
  const CellBoundaries<3> B = mesh_cell_boundaries<3>(P, S, o);
  const BoundaryField<3> field = boundary_field<3>(P, B, S, o);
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

void interpolation(benchmark::State& state, const Throughput* in, Backend backend) {
  Options o;
  o.backend = backend;
  o.threads = cpu_threads;
  o.far_field_tolerance = 0.0;   // the exact formula's throughput
  std::vector<CellBatch> batches = in->batches;
  EvaluateStats st;
  try {
    // One untimed run: PoCL compiles a kernel's work-group code at its first launch.
    evaluate_points<3>(in->cells, batches, in->grid, in->eps, o, &st);
  } catch (const std::exception& e) {
    state.SkipWithError(e.what());
    return;
  }
  for (auto _ : state) {
    evaluate_points<3>(in->cells, batches, in->grid, in->eps, o, &st);
    benchmark::DoNotOptimize(batches[0].values.data());
  }
  state.counters["pairs/s"] = benchmark::Counter(double(in->pairs), benchmark::Counter::kIsIterationInvariantRate);
  state.counters["pairs"] = double(in->pairs);
  state.counters["points"] = double(in->points);
  state.SetLabel(st.device);
}

std::vector<int> parse_list(const std::string& s) {
  std::vector<int> out;
  std::stringstream in(s);
  for (std::string item; std::getline(in, item, ',');) out.push_back(std::stoi(item));
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  const char* env = std::getenv("XSR_DATA_DIR");
  std::string dir = env ? env : "build/data";
  std::vector<int> resolutions = {64, 128, 250, 512};
  std::vector<Backend> backends = {Backend::cpu, Backend::opencl};
  double dense_limit = 2.5e9;
  bool throughput = false;
  std::string inputs = "femur,elephant,hand,femur-stack";
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    try {
      if (a.rfind("--seed=", 0) == 0) seed = unsigned(std::stoul(a.substr(7)));
      else if (a.rfind("--threads=", 0) == 0) cpu_threads = std::stoi(a.substr(10));
      else if (a.rfind("--data=", 0) == 0) dir = a.substr(7);
      else if (a.rfind("--resolutions=", 0) == 0) resolutions = parse_list(a.substr(14));
      else if (a.rfind("--dense-pairs=", 0) == 0) dense_limit = std::stod(a.substr(14));
      else if (a == "--backends=cpu") backends = {Backend::cpu};
      else if (a == "--throughput") throughput = true;
      else if (a.rfind("--inputs=", 0) == 0) inputs = a.substr(9);
      else if (a.rfind("--far-field-tolerance=", 0) == 0) far_tolerance = std::stod(a.substr(22));
      else {
        std::fprintf(stderr, "xsr_bench: unknown argument %s\n", a.c_str());
        return 2;
      }
    } catch (const std::exception&) {
      std::fprintf(stderr, "xsr_bench: %s: not a number\n", a.c_str());
      return 2;
    }
  }
  if (!throughput) return table(dir, resolutions, dense_limit, backends, inputs);

  std::unique_ptr<Throughput> in;
  try {
    in = load(cut(dir, "femur.off", 7, Planes::random).sections, 32);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "xsr_bench: %s\n", e.what());
    return 2;
  }
  for (Backend b : {Backend::cpu, Backend::opencl})
    benchmark::RegisterBenchmark(("interpolation/" + to_string(b)).c_str(), interpolation, in.get(), b)
        ->Unit(benchmark::kMillisecond)
        ->UseRealTime()
        ->MinTime(1.0);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
