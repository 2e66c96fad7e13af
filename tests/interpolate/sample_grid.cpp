// Sparse sampling against dense sampling (the reference): with exact summation
// (far_field_tolerance 0) the samples sparse sampling evaluates have the dense values to 1e-12
// relative, the samples it only classifies have the dense sign, and the extracted shapes agree
// (same components, symmetric Hausdorff distance under a quarter spacing). With the default
// far-field tolerance the values stay within far_field_error of the exact ones.
#include <doctest/doctest.h>

#include <fstream>

#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/io/mesh_io.h"
#include "xsr/xsr.h"

using namespace xsr;

namespace {

// The documented bound of the default far-field tolerance's field error, × the domain diagonal
// (docs/performance.md).
constexpr double far_field_error = 5e-5;

struct Comparison {
  std::int64_t summed = 0, classified = 0, wrong_side = 0, different = 0;
  std::int64_t unvalued_crossings = 0;   // sparse grid edges whose ends differ in sign, one with a side only
  double worst = 0.0;
};

// Sample by sample: sparse evaluated it (a number or NaN, equal to dense) or gave it a side
// (±inf, the side of dense's value); edge by edge: where the sign changes, both ends have values.
template <int D>
Comparison compare_fields(const Grid<D>& dense, const Grid<D>& sparse) {
  REQUIRE(dense.count() == sparse.count());
  Comparison c;
  double scale = 0.0;
  for (std::int64_t i = 0; i < dense.count(); ++i)
    if (std::isfinite(dense.value(i))) scale = std::max(scale, std::abs(dense.value(i)));
  for (std::int64_t i = 0; i < dense.count(); ++i) {
    const double d = dense.value(i), s = sparse.value(i);
    const auto p = sparse.coords(i);
    for (int a = 0; a < D; ++a) {
      auto q = p;
      if (++q[a] >= sparse.size[a]) continue;
      const double t = sparse.value(q);
      c.unvalued_crossings += (s >= 0.0) != (t >= 0.0) && (std::isinf(s) || std::isinf(t));
    }
    if (std::isinf(s)) {
      ++c.classified;
      c.wrong_side += (s > 0) != (d >= 0);
      continue;
    }
    ++c.summed;
    if (std::isnan(d) || std::isnan(s)) {
      c.different += std::isnan(d) != std::isnan(s);
      continue;
    }
    c.worst = std::max(c.worst, std::abs(d - s));
    c.different += !(std::abs(d - s) <= 1e-12 * (1.0 + scale));
  }
  return c;
}

int components(const TriangleMesh& m) {
  std::vector<int> parent(std::size_t(m.V.rows()));
  for (std::size_t i = 0; i < parent.size(); ++i) parent[i] = int(i);
  auto find = [&](int v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  for (int f = 0; f < m.F.rows(); ++f)
    for (int j = 1; j < 3; ++j) parent[find(m.F(f, j))] = find(m.F(f, 0));
  std::vector<char> used(parent.size());
  for (int f = 0; f < m.F.rows(); ++f) used[m.F(f, 0)] = 1;
  int n = 0;
  for (std::size_t v = 0; v < parent.size(); ++v) n += used[v] && find(int(v)) == int(v);
  return n;
}

void check_same_shape(const Result<3>& dense, const Result<3>& sparse) {
  const TriangleMesh md = test::mesh_of(dense), ms = test::mesh_of(sparse);
  REQUIRE(md.F.rows() > 0);
  REQUIRE(ms.F.rows() > 0);
  CHECK(test::closed_oriented_manifold(ms));
  CHECK(components(ms) == components(md));
  Box<3> box;
  for (int i = 0; i < md.V.rows(); ++i) box.extend(md.V.row(i).transpose());
  const Metrics3 m = metrics_3(md, ms, [](const std::string&) {});
  MESSAGE("Hausdorff(sparse, dense) = " << m.hausdorff * box.diagonal().norm() / dense.grid.spacing << " spacings");
  CHECK(m.hausdorff * box.diagonal().norm() < 0.25 * dense.grid.spacing);
}

// Reconstructs S densely and exactly (the reference), sparsely and exactly, and sparsely with the
// default far-field tolerance, and checks every property; returns the exact sparse run's share
// of samples summed.
double check_sparse_3(const Sections<3>& S, int resolution, Interpolation how = Interpolation::hermite,
                      Gradient gradient = Gradient::distance) {
  Options o;
  o.resolution = resolution;
  o.interpolation = how;
  o.gradient = gradient;
  o.far_field_tolerance = 0.0;
  o.sampling = Sampling::dense;
  const Result<3> dense = reconstruct<3>(S, o);
  o.sampling = Sampling::sparse;
  const Result<3> sparse = reconstruct<3>(S, o);
  const Comparison c = compare_fields<3>(dense.grid, sparse.grid);
  MESSAGE("resolution " << resolution << ": summed " << sparse.timings.evaluate.points << " of " << dense.grid.count()
                        << " samples, classified " << c.classified << ", wrong side " << c.wrong_side
                        << ", max |sparse - dense| " << c.worst);
  CHECK(c.different == 0);
  CHECK(c.wrong_side == 0);
  CHECK(c.unvalued_crossings == 0);
  CHECK(sparse.timings.evaluate.points < dense.timings.evaluate.points);
  check_same_shape(dense, sparse);

  o.far_field_tolerance = Options().far_field_tolerance;
  const Result<3> fast = reconstruct<3>(S, o);
  const Comparison f = compare_fields<3>(dense.grid, fast.grid);
  const double diagonal = dense.domain.diagonal().norm();
  MESSAGE("far-field tolerance " << o.far_field_tolerance << ": max |F - exact| = " << f.worst / diagonal
                                 << " diagonals, pairs " << fast.timings.evaluate.pairs << " (exact sparse "
                                 << sparse.timings.evaluate.pairs << ")");
  CHECK(f.worst <= far_field_error * diagonal);
  CHECK(f.unvalued_crossings == 0);
  check_same_shape(dense, fast);
  return double(sparse.timings.evaluate.points) / double(dense.grid.count());
}

// 2D: dense against sparse sampling, extracted from the samples alone (Extraction::grid): every
// property of compare_fields, and the same curves (the same samples at every crossing); returns
// the share of samples sparse sampling summed.
double check_sparse_2(const Sections<2>& S, int resolution) {
  Options o;
  o.resolution = resolution;
  o.extraction = Extraction::grid;
  o.sampling = Sampling::dense;
  const Result<2> dense = reconstruct<2>(S, o);
  o.sampling = Sampling::sparse;
  const Result<2> sparse = reconstruct<2>(S, o);
  const Comparison c = compare_fields<2>(dense.grid, sparse.grid);
  MESSAGE("summed " << sparse.timings.evaluate.points << " of " << dense.grid.count() << " samples");
  CHECK(c.different == 0);
  CHECK(c.wrong_side == 0);
  CHECK(c.unvalued_crossings == 0);
  REQUIRE(dense.V.rows() > 0);
  REQUIRE(sparse.V.rows() == dense.V.rows());
  CHECK((sparse.V - dense.V).cwiseAbs().maxCoeff() == 0.0);
  CHECK(sparse.E == dense.E);
  return double(sparse.timings.evaluate.points) / double(dense.grid.count());
}

}  // namespace

TEST_CASE("sparse sampling: a sphere cut by oblique planes") {
  Sections<3> S;
  for (const auto& h : test::random_hyperplanes<3>(5, 11))
    S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, -h.offset() * h.normal(), h.normal()));
  for (int resolution : {17, 48}) check_sparse_3(S, resolution);
}

TEST_CASE("sparse sampling: a torus cut by parallel and oblique planes") {
  const TriangleMesh torus = test::torus_mesh(1.0, 0.35, 96, 48);
  std::vector<Section<3>> planes;
  for (int k = -2; k <= 2; ++k) {
    Section<3> p;
    p.origin = Vec<3>(0, 0, 0.12 * k);
    p.normal = Vec<3>::UnitZ();
    planes.push_back(p);
  }
  Section<3> across;
  across.origin = Vec<3>(0.1, 0, 0);
  across.normal = Vec<3>(1, 0.2, 0.1).normalized();
  planes.push_back(across);
  // A thin tube: at this resolution most of its box lies within the band, so no share is asserted.
  check_sparse_3(slice_mesh(torus, planes), 64);
}

// Going across, the field is a cubic between two faces, not a blend: the sampling's slope bound
// must hold for it too. The torus's stack above, without and with its oblique plane (whose cells
// go across along their cutting faces' principal direction), the femur cut by 20 parallel
// planes and by 7 random ones, both with the surface gradient.
TEST_CASE("sparse sampling: interpolation across") {
  const TriangleMesh torus = test::torus_mesh(1.0, 0.35, 96, 48);
  std::vector<Section<3>> planes;
  for (int k = -2; k <= 2; ++k) planes.push_back(test::plane_through(Vec<3>(0, 0, 0.12 * k), Vec<3>::UnitZ()));
  check_sparse_3(slice_mesh(torus, planes), 64, Interpolation::across);
  planes.push_back(test::plane_through(Vec<3>(0.1, 0, 0), Vec<3>(1, 0.2, 0.1).normalized()));
  check_sparse_3(slice_mesh(torus, planes), 64, Interpolation::across);

  const std::string path = std::string(XSR_DATA_DIR) + "/meshes/femur.off";
  REQUIRE_MESSAGE(std::ifstream(path).good(), path << " is missing (make data unpacks it)");
  const TriangleMesh femur = read_mesh(path);
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  int axis = 0;
  box.sizes().maxCoeff(&axis);
  std::vector<Section<3>> stack;
  for (int i = 0; i < 20; ++i) {
    Vec<3> o = box.center();
    o[axis] = box.min()[axis] + (i + 0.5) * box.sizes()[axis] / 20;
    stack.push_back(test::plane_through(o, Vec<3>::Unit(axis)));
  }
  const double share = check_sparse_3(slice_mesh(femur, stack), 64, Interpolation::across, Gradient::surface);
  CHECK(share < 0.5);
  // Seed 5: as the random-plane test below.
  check_sparse_3(slice_mesh(femur, random_planes<3>(box, 7, 5)), 64, Interpolation::across, Gradient::surface);
}

TEST_CASE("sparse sampling: femur.off cut by 7 random planes") {
  const std::string path = std::string(XSR_DATA_DIR) + "/meshes/femur.off";
  REQUIRE_MESSAGE(std::ifstream(path).good(), path << " is missing (make data unpacks it)");
  const TriangleMesh femur = read_mesh(path);
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  // Seed 5: the sections the OpenCL consistency test uses (see there).
  const double share = check_sparse_3(slice_mesh(femur, random_planes<3>(box, 7, 5)), 64);
  CHECK(share < 0.5);
}

// A contour far narrower than a grid spacing, around a sample: dense sampling finds that sample
// inside, and so must sparse sampling, although every block corner near it is outside.
TEST_CASE("sparse sampling keeps a contour much smaller than a grid spacing") {
  Sections<3> S;
  S.domain = Box<3>(Vec<3>(-2, -2, -2), Vec<3>(2, 2, 2));   // resolution 41: spacing 0.1, samples at z = 0
  Section<3> z0 = test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>::Zero(), Vec<3>::UnitZ());
  const Section<3> tiny = test::sphere_section(Vec<3>(1.5, 1.5, 0), 0.02, Vec<3>::Zero(), Vec<3>::UnitZ(), 16);
  z0.contours.push_back(tiny.contours[0]);
  S.sections.push_back(z0);
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0.1, 0, 0), Vec<3>::UnitX()));
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0, -0.05, 0), Vec<3>::UnitY()));
  Options o;
  o.resolution = 41;
  o.far_field_tolerance = 0.0;
  o.warning = [](const std::string&) {};   // the tiny contour's warning
  o.sampling = Sampling::dense;
  const Result<3> dense = reconstruct<3>(S, o);
  o.sampling = Sampling::sparse;
  const Result<3> sparse = reconstruct<3>(S, o);
  REQUIRE(components(test::mesh_of(dense)) == 2);
  CHECK(components(test::mesh_of(sparse)) == 2);
  const Comparison c = compare_fields<3>(dense.grid, sparse.grid);
  CHECK(c.different == 0);
  CHECK(c.wrong_side == 0);
  CHECK(c.unvalued_crossings == 0);
  const Eigen::Vector3i at(35, 35, 20);   // (1.5, 1.5, 0)
  CHECK(std::isfinite(sparse.grid.value(at)));
  CHECK(sparse.grid.value(at) > 0);
}

TEST_CASE("sparse sampling in 2D: discs cut by lines") {
  Sections<2> S;
  for (const auto& h : test::random_hyperplanes<2>(6, 3)) {
    Section<2> s = test::disc_section(Vec<2>(0.2, 0), 0.8, -h.offset() * h.normal(), h.normal());
    S.sections.push_back(s);
  }
  CHECK(check_sparse_2(S, 200) < 0.5);
}

// A lone section in a domain a tenth as thick as it is wide: inside the contour the field falls
// from the plane's in-plane distance (up to 1) to minus the distance on the domain's sides, 0.1
// away, twenty times faster than the data's slope, so the slope bound settles blocks on the wrong
// side. The check beside the settled samples finds them from the contour's band and floods through.
// At resolution 64 two settled blocks of either side meet where the surface passes between them.
TEST_CASE("sparse sampling: a lone section in a thin domain, where the field outruns the slope bound") {
  Sections<3> S3;
  S3.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>::Zero(), Vec<3>(0, 0, 1)));
  S3.domain = Box<3>(Vec<3>(-1.1, -1.1, -0.1), Vec<3>(1.1, 1.1, 0.1));
  for (int resolution : {48, 64}) {
    CAPTURE(resolution);
    check_sparse_3(S3, resolution);
  }

  Sections<2> S2;
  S2.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, Vec<2>::Zero(), Vec<2>(0, 1)));
  S2.domain = Box<2>(Vec<2>(-1.1, -0.05), Vec<2>(1.1, 0.05));
  check_sparse_2(S2, 200);
}

TEST_CASE("sparse sampling: the memory limit is enforced") {
  Sections<3> S;
  for (const auto& h : test::random_hyperplanes<3>(3, 2))
    S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, -h.offset() * h.normal(), h.normal()));
  Options o;
  o.resolution = 1024;
  o.max_memory_mib = 16;
  try {
    reconstruct<3>(S, o);
    FAIL("expected an InputError");
  } catch (const InputError& e) {
    CHECK(e.where == "resolution");
    CHECK(std::string(e.what()).find("max_memory_mib") != std::string::npos);
  }
}

// Inputs where the slope bound with a factor of 1 left grid edges with a sign change unvalued
// (the sweep in sample_grid.h): the defaults on the bunny with 7 random planes, going across on
// the elephant with 7, the surface gradient on the femur with 7 and, going across, on the bunny
// with 12 spread planes.
TEST_CASE("sparse sampling: the inputs that a slope factor of 1 got wrong") {
  auto cut = [](const char* name, bool random, unsigned seed) {
    const std::string path = std::string(XSR_DATA_DIR) + "/meshes/" + name + ".off";
    REQUIRE_MESSAGE(std::ifstream(path).good(), path << " is missing (make data unpacks it)");
    const TriangleMesh m = read_mesh(path);
    Box<3> box;
    for (int i = 0; i < m.V.rows(); ++i) box.extend(m.V.row(i).transpose());
    return slice_mesh(m, random ? random_planes<3>(box, 7, seed) : spread_planes<3>(box, 12, seed));
  };
  check_sparse_3(cut("bunny00", true, 1), 64);
  check_sparse_3(cut("elephant", true, 3), 64, Interpolation::across);
  check_sparse_3(cut("femur", true, 3), 64, Interpolation::hermite, Gradient::surface);
  check_sparse_3(cut("bunny00", false, 2), 64, Interpolation::across, Gradient::surface);
}
