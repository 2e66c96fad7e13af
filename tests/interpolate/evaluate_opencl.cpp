// The OpenCL backend against the CPU oracle (docs/performance.md): same fields at every grid point, same
// extracted curves and meshes.
//
// Tolerance: |opencl - cpu| <= 1e-9 * (1 + max|f_cpu|) at every grid point. Both backends run
// the same double-precision formulas (mvc_element.h and mvc_element4.h, compiled once as C++ and
// once as OpenCL C, with FP contraction off on the device) in the same order; what remains are
// last-bit differences of the device's cos (in the lift; the arctangent is mvc_element.h's own,
// sqrt and division are correctly rounded on both), i.e. a few ulps per term amplified at most by
// the condition of the normalisation.
// Those stay orders of magnitude below 1e-9 relative; a wrong index, a lost simplex or a missing
// early exit changes the field by far more than that.
// Positions of extracted vertices: a crossing moves by about (field difference) / |grad F|, and
// F is a signed-distance interpolant (|grad F| near 1 at its zero set), so they are compared
// within 100 times the field tolerance (covers gradients down to 0.01).
//
// A build without OpenCL (XSR_WITH_OPENCL off) checks instead that the backend is refused as an
// InputError naming the option "backend".
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>
#include <set>
#include <string>

#include "analytic_sections.h"
#include "mesh_checks.h"
#include "test_meshes.h"
#include "xsr/core/error.h"
#include "xsr/extract/marching_cubes.h"
#include "xsr/extract/marching_squares.h"
#include "xsr/io/mesh_io.h"
#include "xsr/interpolate/evaluate_grid.h"
#include "xsr/interpolate/evaluator.h"
#include "xsr/interpolate/mean_value_coordinates.h"
#include "xsr/reconstruct.h"
#include "xsr/eval/shapes_2.h"
#include "xsr/eval/slice.h"

using namespace xsr;

namespace {

Sections<2> disc_sections() {
  Sections<2> S;
  const Vec<2> c(0.1, -0.2);
  for (const auto& h : test::random_hyperplanes<2>(5, 11, 0.6))
    S.sections.push_back(test::disc_section(c, 1.0, Vec<2>(-h.offset() * h.normal()), h.normal()));
  return S;
}

// The option an InputError names ("" for another exception or none).
template <class F>
std::string refused_option(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.where;
  } catch (...) {
    return "(not an InputError)";
  }
  return "";
}

}  // namespace

#ifndef XSR_WITH_OPENCL

TEST_CASE("without OpenCL the opencl backend is an InputError naming the backend") {
  CHECK(!built_with_opencl());
  CHECK(list_opencl_devices().empty());
  Options o;
  o.resolution = 16;
  o.backend = Backend::opencl;
  const Sections<2> S = disc_sections();
  CHECK(refused_option([&] { reconstruct<2>(S, o); }) == "backend");
  CHECK(refused_option([&] { sample_field<2>(S, o); }) == "backend");
  Grid<3> g = make_grid<3>(Box<3>(Vec<3>::Zero(), Vec<3>::Ones()), 2);
  std::vector<CellBatch> none;
  CHECK(refused_option([&] { evaluate_points<3>({}, none, g, 1e-12, o); }) == "backend");
  // also where every cell goes across parallel lines, so that no cell would reach the backend
  Sections<2> stack;
  for (double y : {-0.3, 0.3}) stack.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, Vec<2>(0, y), Vec<2>(0, 1)));
  o.interpolation = Interpolation::across;
  CHECK(refused_option([&] { reconstruct<2>(stack, o); }) == "backend");
  // the CPU backend of the same build works
  o.backend = Backend::cpu;
  CHECK(refused_option([&] { reconstruct<2>(S, o); }) == "");
}

#else

namespace {

constexpr double relative_tolerance = 1e-9;

template <int D>
double max_abs(const Grid<D>& g) {
  double m = 0.0;
  for (double v : g.values)   // the stored samples
    if (std::isfinite(v)) m = std::max(m, std::abs(v));
  return m;
}

// Checks the fields agree point by point; returns the absolute tolerance used.
template <int D>
double check_same_field(const Grid<D>& cpu, const Grid<D>& cl) {
  REQUIRE(cpu.valid());
  REQUIRE(cl.valid());
  REQUIRE(cl.count() == cpu.count());
  const double tol = relative_tolerance * (1.0 + max_abs(cpu));
  std::int64_t bad = 0, nan_mismatch = 0, inside = 0, sign_mismatch = 0, side_only_mismatch = 0;
  double worst = 0.0;
  for (std::int64_t i = 0; i < cpu.count(); ++i) {
    const double a = cpu.value(i), b = cl.value(i);
    if (std::isnan(a) || std::isnan(b)) {
      nan_mismatch += std::isnan(a) != std::isnan(b);
      continue;
    }
    // Sparse sampling: both must have evaluated the same samples.
    if (std::isinf(a) || std::isinf(b)) {
      side_only_mismatch += a != b;
      inside += a >= 0.0;
      continue;
    }
    worst = std::max(worst, std::abs(a - b));
    bad += !(std::abs(a - b) <= tol);
    inside += a >= 0.0;
    sign_mismatch += (a >= 0.0) != (b >= 0.0);
  }
  MESSAGE("max |opencl - cpu| = " << worst << " (tolerance " << tol << ", " << cpu.count() << " points)");
  CHECK(nan_mismatch == 0);
  CHECK(side_only_mismatch == 0);
  CHECK(bad == 0);
  // The comparison of extracted shapes below needs both an inside and an outside.
  CHECK(inside > 0);
  CHECK(inside < cpu.count());
  // Equal classification makes the extractions comparable element by element.
  CHECK(sign_mismatch == 0);
  return tol;
}

void check_same_ring(const Polygon2::ring_type& a, const Polygon2::ring_type& b, double tol) {
  REQUIRE(a.size() == b.size());
  double worst = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    worst = std::max({worst, std::abs(a[i].x() - b[i].x()), std::abs(a[i].y() - b[i].y())});
  CHECK(worst <= tol);
}

void check_same_curves(const Grid<2>& cpu, const Grid<2>& cl, double field_tol) {
  const MultiPolygon2 a = marching_squares(cpu), b = marching_squares(cl);
  CHECK(!a.empty());
  REQUIRE(a.size() == b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    REQUIRE(a[k].inners().size() == b[k].inners().size());
    check_same_ring(a[k].outer(), b[k].outer(), 100 * field_tol);
    for (std::size_t h = 0; h < a[k].inners().size(); ++h)
      check_same_ring(a[k].inners()[h], b[k].inners()[h], 100 * field_tol);
  }
}

int euler_characteristic(const TriangleMesh& m) {
  std::set<std::pair<int, int>> edges;
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 0; j < 3; ++j) {
      const int u = m.F(f, j), v = m.F(f, (j + 1) % 3);
      edges.insert({std::min(u, v), std::max(u, v)});
    }
  return int(m.V.rows()) - int(edges.size()) + int(m.F.rows());
}

void check_same_mesh(const Grid<3>& cpu, const Grid<3>& cl, double field_tol) {
  const TriangleMesh a = marching_cubes(cpu), b = marching_cubes(cl);
  CHECK(a.F.rows() > 0);
  REQUIRE(a.V.rows() == b.V.rows());
  REQUIRE(a.F.rows() == b.F.rows());
  CHECK(euler_characteristic(a) == euler_characteristic(b));
  CHECK((a.F.array() == b.F.array()).all());   // welded by grid edge: same classification, same connectivity
  CHECK((a.V - b.V).cwiseAbs().maxCoeff() <= 100 * field_tol);
}

template <int D>
Options options_for(Backend backend, int resolution, Interpolation how) {
  Options o;
  o.resolution = resolution;
  o.backend = backend;
  o.interpolation = how;
  return o;
}

// Reconstructs with both backends and compares the fields; returns the field tolerance.
template <int D>
double compare_backends(const Sections<D>& S, int resolution, Interpolation how, Grid<D>& cpu, Grid<D>& cl) {
  const Result<D> a = reconstruct<D>(S, options_for<D>(Backend::cpu, resolution, how));
  const Result<D> b = reconstruct<D>(S, options_for<D>(Backend::opencl, resolution, how));
  CHECK(b.timings.evaluate.device.rfind("opencl", 0) == 0);   // really evaluated by OpenCL
  CHECK(a.timings.evaluate.device.rfind("cpu", 0) == 0);
  MESSAGE("cpu " << a.timings.to_json());
  MESSAGE("opencl " << b.timings.to_json());
  cpu = a.grid;
  cl = b.grid;
  return check_same_field<D>(cpu, cl);
}

Sections<3> sphere_sections() {
  Sections<3> S;
  const Vec<3> c(0.05, -0.1, 0.02);
  for (const auto& h : test::random_hyperplanes<3>(4, 7, 0.5))
    S.sections.push_back(test::sphere_section(c, 1.0, Vec<3>(-h.offset() * h.normal()), h.normal(), 40));
  return S;
}

}  // namespace

TEST_CASE("an OpenCL device with double precision is listed") {
  CHECK(built_with_opencl());
  const auto devices = list_opencl_devices();
  for (const auto& d : devices) MESSAGE(d);
  REQUIRE_MESSAGE(!devices.empty(), "no OpenCL device: install an ICD such as pocl-opencl-icd");
  bool fp64 = false;
  for (const auto& d : devices) fp64 = fp64 || d.find("(double: yes)") != std::string::npos;
  CHECK(fp64);
}

TEST_CASE("OpenCL and CPU agree on single cells, points on vertices, edges and faces included") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (Interpolation how : {Interpolation::hermite, Interpolation::linear}) {
    CAPTURE(int(how));
    // 3D: the unit cube; a grid of spacing 1/4 over it hits its corners, edges and faces.
    CellBoundary<3> c3;
    test::cube(c3.V, c3.F);
    c3.f.resize(8);
    c3.G.resize(8, 3);
    for (int i = 0; i < 8; ++i) {
      c3.f[i] = u(rng);
      c3.G.row(i) << u(rng), u(rng), u(rng);
    }
    // Without far-field records (every triangle exact, one point per work item) and with them
    // (the far passes, then four points per work item: lanes on a corner, an edge or a face
    // take the scalar path), at the default tolerance and at one so loose that the cube's own
    // triangles take the midpoint and 7-point rules at the farther points (too loose for the
    // corners: there a rule replaces a triangle at its own vertex).
    Grid<3> g3 = make_grid<3>(Box<3>(Vec<3>(-1.0, -1.0, -1.0), Vec<3>(2.0, 2.0, 2.0)), 13);
    CellBatch b3;
    b3.cell = 0;
    for (std::int64_t i = 0; i < g3.count(); ++i) {
      const Vec<3> x = g3.point(i);
      if ((x.array() >= 0.0).all() && (x.array() <= 1.0).all()) b3.points.push_back(i);
    }
    REQUIRE(b3.points.size() == 125);
    // And with corner copies (CellBoundary::copy_start): every triangle corner at corners 0 and
    // 5 takes a gradient of its own, so the lift groups each vertex with its copies.
    CellBoundary<3> copied = c3;
    {
      std::vector<CornerCopy<3>> copies;
      for (int p : {0, 5})
        for (int t = 0; t < copied.F.rows(); ++t)
          for (int j = 0; j < 3; ++j)
            if (copied.F(t, j) == p) {
              const double gx = u(rng), gy = u(rng), gz = u(rng);
              copies.push_back({p, t, j, Vec<3>(gx, gy, gz)});
            }
      append_corner_copies(copied, copies);
    }
    for (const bool copies : {false, true})
    for (double tolerance : {-1.0, Options().far_field_tolerance, 3.0}) {
      CAPTURE(copies);
      CAPTURE(tolerance);
      CellBoundary<3> c = copies ? copied : c3;
      if (tolerance >= 0.0) c.far = far_records(c.V, c.F);
      Options o;
      o.interpolation = how;
      o.far_field_tolerance = std::max(tolerance, 0.0);
      std::vector<CellBatch> v3{b3}, cl3{b3};
      evaluate_points<3>({c}, v3, g3, 1e-12, o);
      o.backend = Backend::opencl;
      EvaluateStats st;
      evaluate_points<3>({c}, cl3, g3, 1e-12, o, &st);
      CHECK(st.device.rfind("opencl", 0) == 0);
      CHECK(st.points == std::int64_t(b3.points.size()));
      double m3 = 0.0;
      for (double v : v3[0].values) m3 = std::max(m3, std::abs(v));
      const double tol3 = relative_tolerance * (1.0 + m3);
      REQUIRE(cl3[0].values.size() == b3.points.size());
      for (std::size_t i = 0; i < b3.points.size(); ++i) CHECK(std::abs(v3[0].values[i] - cl3[0].values[i]) <= tol3);
      // At the corners both return the vertex value exactly (the XSR_ON_ELEMENT path).
      for (int m = 0; m < 8 && tolerance <= Options().far_field_tolerance; ++m) {
        const Eigen::Vector3i ijk(4 + 4 * (m & 1), 4 + 4 * ((m >> 1) & 1), 4 + 4 * ((m >> 2) & 1));
        const auto at = std::find(b3.points.begin(), b3.points.end(), g3.index(ijk)) - b3.points.begin();
        REQUIRE(at < std::ptrdiff_t(b3.points.size()));
        CHECK(cl3[0].values[std::size_t(at)] == doctest::Approx(c3.f[m]).epsilon(1e-12));
      }
    }
    Options o;
    o.interpolation = how;

    // 2D: the unit square with its side midpoints as vertices, counter-clockwise.
    CellBoundary<2> c2;
    c2.V.resize(8, 2);
    c2.V << 0, 0, 0.5, 0, 1, 0, 1, 0.5, 1, 1, 0.5, 1, 0, 1, 0, 0.5;
    c2.F.resize(8, 2);
    for (int i = 0; i < 8; ++i) c2.F.row(i) << i, (i + 1) % 8;
    c2.f.resize(8);
    c2.G.resize(8, 2);
    for (int i = 0; i < 8; ++i) {
      c2.f[i] = u(rng);
      c2.G.row(i) << u(rng), u(rng);
    }
    Grid<2> g2 = make_grid<2>(Box<2>(Vec<2>::Zero(), Vec<2>::Ones()), 9);
    CellBatch b2;
    b2.cell = 0;
    for (std::int64_t i = 0; i < g2.count(); ++i) b2.points.push_back(i);
    std::vector<CellBatch> v2{b2}, cl2{b2};
    o.backend = Backend::cpu;
    evaluate_points<2>({c2}, v2, g2, 1e-12, o);
    o.backend = Backend::opencl;
    evaluate_points<2>({c2}, cl2, g2, 1e-12, o);
    double m2 = 0.0;
    for (double v : v2[0].values) m2 = std::max(m2, std::abs(v));
    const double tol2 = relative_tolerance * (1.0 + m2);
    for (std::int64_t i = 0; i < g2.count(); ++i) CHECK(std::abs(v2[0].values[i] - cl2[0].values[i]) <= tol2);
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector2i ij(int(std::lround(8 * c2.V(i, 0))), int(std::lround(8 * c2.V(i, 1))));
      CHECK(cl2[0].values[g2.index(ij)] == doctest::Approx(c2.f[i]).epsilon(1e-12));
    }
  }
}

TEST_CASE("OpenCL and CPU agree in 2D: disc and flower sections, Hermite and linear") {
  Grid<2> cpu, cl;
  SUBCASE("disc, hermite") {
    const double tol = compare_backends<2>(disc_sections(), 160, Interpolation::hermite, cpu, cl);
    check_same_curves(cpu, cl, tol);
  }
  SUBCASE("disc, linear") {
    const double tol = compare_backends<2>(disc_sections(), 120, Interpolation::linear, cpu, cl);
    check_same_curves(cpu, cl, tol);
  }
  SUBCASE("flower, hermite") {
    const MultiPolygon2 flower = flower_shape(5, 360);
    const Sections<2> S = slice_polygon(flower, random_planes<2>(Box<2>(Vec<2>(-1.4, -1.4), Vec<2>(1.4, 1.4)), 9, 4));
    const double tol = compare_backends<2>(S, 160, Interpolation::hermite, cpu, cl);
    check_same_curves(cpu, cl, tol);
  }
}

TEST_CASE("OpenCL and CPU agree in 3D: sphere sections") {
  Grid<3> cpu, cl;
  SUBCASE("hermite") {
    const double tol = compare_backends<3>(sphere_sections(), 36, Interpolation::hermite, cpu, cl);
    check_same_mesh(cpu, cl, tol);
  }
  SUBCASE("linear") {
    const double tol = compare_backends<3>(sphere_sections(), 24, Interpolation::linear, cpu, cl);
    check_same_mesh(cpu, cl, tol);
  }
}

// Interpolation::across reads two face simplices per point from bucket tables, on the CPU
// whatever the backend: --backend opencl gives the CPU's field, and a warning says so.
TEST_CASE("interpolation across runs on the CPU with --backend opencl") {
  Sections<3> S;
  const Vec<3> c(0.05, -0.1, 0.02);
  for (double z : {-0.5, 0.0, 0.5}) S.sections.push_back(test::sphere_section(c, 1.0, Vec<3>(0, 0, z), Vec<3>(0, 0, 1), 40));
  S.sections.push_back(test::sphere_section(c, 1.0, Vec<3>(0, 0, 0.8), Vec<3>(0.2, 0, 1), 40));   // the top slab only
  const Result<3> cpu = reconstruct<3>(S, options_for<3>(Backend::cpu, 32, Interpolation::across));
  const Result<3> cl = reconstruct<3>(S, options_for<3>(Backend::opencl, 32, Interpolation::across));
  CHECK(cl.timings.evaluate.device.rfind("cpu", 0) == 0);
  CHECK(test::count_containing(cl.warnings, "evaluated on the CPU") == 1);   // and says so
  REQUIRE(cpu.grid.count() == cl.grid.count());
  for (std::int64_t i = 0; i < cpu.grid.count(); ++i) {
    const double a = cpu.grid.value(i), b = cl.grid.value(i);
    if (!(a == b || (std::isnan(a) && std::isnan(b)))) { CHECK(a == b); break; }
  }
  CHECK(cl.F.rows() == cpu.F.rows());
}

// Seed 5: with seeds 1-4 and 6-8 mesh_cell_boundaries currently refuses the femur's sections
// ("face mesh: vertices ... coincide"), which is not what this file tests.
TEST_CASE("OpenCL and CPU agree in 3D: femur.off cut by 7 random planes") {
  const std::string path = std::string(XSR_DATA_DIR) + "/meshes/femur.off";
  REQUIRE_MESSAGE(std::ifstream(path).good(), path << " is missing (make data unpacks it)");
  const TriangleMesh femur = read_mesh(path);
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  const Sections<3> S = slice_mesh(femur, random_planes<3>(box, 7, 5));
  Grid<3> cpu, cl;
  const double tol = compare_backends<3>(S, 32, Interpolation::hermite, cpu, cl);
  check_same_mesh(cpu, cl, tol);
}

// The library reads no environment variable (XSR_OPENCL_DEVICE is the command line's): the
// device is Options::device only.
TEST_CASE("an invalid OpenCL device is an InputError") {
  const Sections<2> S = disc_sections();
  Options o = options_for<2>(Backend::opencl, 16, Interpolation::hermite);
  for (const char* bad : {"99:0", "0:99", "zero", "1", ":0", "0:-1", "42:0", "x:y"}) {
    CAPTURE(bad);
    o.device = bad;
    CHECK(refused_option([&] { reconstruct<2>(S, o); }) == "device");
  }
  // A valid one works (the first listed device, when it has doubles).
  const auto devices = list_opencl_devices();
  REQUIRE(!devices.empty());
  if (devices[0].find("(double: yes)") != std::string::npos) {
    o.device = devices[0].substr(0, devices[0].find(' '));
    CHECK_NOTHROW(reconstruct<2>(S, o));
  }
}

#endif  // XSR_WITH_OPENCL
