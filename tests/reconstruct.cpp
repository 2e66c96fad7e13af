// End to end: sections of known shapes -> reconstruct (validation, field, extraction) -> the metrics of docs/metrics.md.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>

#include "analytic_sections.h"
#include "mesh_checks.h"
#include "xsr/eval/metrics.h"
#include "xsr/reconstruct.h"
#include "xsr/eval/shapes_2.h"
#include "xsr/eval/slice.h"

using namespace xsr;

namespace {
Section<2> line(const Vec<2>& origin, double angle) {
  Section<2> s;
  s.origin = origin;
  s.normal = Vec<2>(-std::sin(angle), std::cos(angle));
  return s;
}

struct Result2 { Metrics2 m; double section_error, spacing; bool valid; };
Result2 run_2d(const MultiPolygon2& shape, const std::vector<Section<2>>& lines, int resolution,
               Field field = Field::sdf) {
  const Sections<2> S = slice_polygon(shape, lines);
  Options o;
  o.resolution = resolution;
  o.field = field;
  const Result<2> R = reconstruct<2>(S, o);
  const MultiPolygon2& rec = R.polygons;
  return {metrics_2(shape, rec), section_error_2(rec, S), R.grid.spacing, bg::is_valid(rec)};
}
// The unit sphere cut by three planes and the unit disc by three lines, none through the centre.
Sections<3> three_sphere_cuts() {
  Sections<3> S;
  for (const auto& [p, n] : std::vector<std::pair<Vec<3>, Vec<3>>>{
           {{0, 0, 0.1}, {0, 0, 1}}, {{0.05, 0, 0}, {1, 0, 0}}, {{0.3, 0.3, 0}, {1, 1, 0.3}}})
    S.sections.push_back(test::sphere_section(Vec<3>(0, 0, 0), 1.0, p, n, 32));
  return S;
}
Sections<2> three_disc_cuts() {
  Sections<2> S;
  for (double angle : {0.1, 1.2, 2.3}) {
    const Vec<2> n(std::cos(angle), std::sin(angle));
    S.sections.push_back(test::disc_section(Vec<2>(0, 0), 1.0, 0.2 * n, n));
  }
  return S;
}
// Ra's field is R1's times a at every grid point (sparse sampling: the same samples settled to
// the same side), within 1e-12 of the domain's diagonal.
template <class R>
void check_same_field(const R& R1, const R& Ra, double a = 1.0) {
  REQUIRE(R1.grid.count() == Ra.grid.count());
  double worst = 0.0;
  int nan_mismatch = 0, side_mismatch = 0;
  for (std::int64_t i = 0; i < R1.grid.count(); ++i) {
    const double v1 = R1.grid.value(i), va = Ra.grid.value(i) / a;
    if (std::isnan(v1) != std::isnan(va)) ++nan_mismatch;
    else if (std::isinf(v1) || std::isinf(va)) side_mismatch += v1 != va;
    else if (!std::isnan(v1)) worst = std::max(worst, std::abs(va - v1));
  }
  CHECK(nan_mismatch == 0);
  CHECK(side_mismatch == 0);
  CHECK(worst <= 1e-12 * R1.domain.diagonal().norm());
}
}  // namespace

// Bounds are regression guards, not the thesis's figures (our shapes and lines differ from its
// Tables 6.1-6.2): each is the value measured at resolution 256 (docs/2d/results_2d.md) with about
// 20 % headroom. Losing one unsampled petal lobe of the flower costs about 4 % of ΔÂ and
// d̂_H jumps by the lobe's depth, so a lost or spurious piece fails them. The thesis's claim is
// also checked where it holds on our data: sdf+hermite is more accurate than chi (Bermano et al.).
TEST_CASE("2D end to end: the flower from eight radial lines") {
  std::vector<Section<2>> lines;
  for (int k = 0; k < 8; ++k) lines.push_back(line({0, 0}, M_PI * k / 8));
  const Result2 r = run_2d(flower_shape(6), lines, 256);
  CHECK(r.valid);
  CHECK(r.section_error <= r.spacing);   // R ∩ line = the intervals within one grid spacing
  CHECK(r.m.sym_diff < 0.22);            // measured 0.186
  CHECK(r.m.hausdorff < 0.045);          // measured 0.0365
  const Result2 chi = run_2d(flower_shape(6), lines, 256, Field::chi);
  CHECK(r.m.sym_diff < chi.m.sym_diff);
  CHECK(r.m.hausdorff < chi.m.hausdorff);
}

TEST_CASE("2D end to end: the triangle from five lines") {
  const std::vector<Section<2>> lines = {line({0.5, 0.04}, 0.02), line({0.3, 0.62}, -0.08), line({0.2, 0.3}, 1.25),
                                         line({0.75, 0.2}, 2.1), line({0.5, 0.3}, -0.5)};
  const Result2 r = run_2d(triangle_shape(), lines, 256);
  CHECK(r.valid);
  CHECK(r.section_error <= r.spacing);
  CHECK(r.m.sym_diff < 0.22);            // measured 0.179
  CHECK(r.m.hausdorff < 0.11);           // measured 0.090
}

namespace {
struct Result3 { TriangleMesh mesh; Metrics3 m; double section_error, spacing; };
Result3 run_3d(const TriangleMesh& shape, const std::vector<Section<3>>& planes, int resolution) {
  const Sections<3> S = slice_mesh(shape, planes);
  Options o;
  o.resolution = resolution;
  const Result<3> R = reconstruct<3>(S, o);
  Result3 r;
  r.mesh = test::mesh_of(R);
  r.m = metrics_3(shape, r.mesh);
  r.section_error = section_error_3(r.mesh, S);
  r.spacing = R.grid.spacing;
  return r;
}
std::vector<Section<3>> planes_of(const std::vector<std::pair<Vec<3>, Vec<3>>>& list) {
  std::vector<Section<3>> p;
  for (auto& [o, n] : list) {
    Section<3> s;
    s.origin = o;
    s.normal = n.normalized();
    p.push_back(s);
  }
  return p;
}
}  // namespace

// Bounds: a sphere seen through three nearly orthogonal planes and two oblique ones is nearly
// determined: between the contours the surface is interpolated, so the volume errs by a few %
// (measured 0.971 at resolution 48) and d̂_H by a few grid spacings over the diagonal
// (measured 0.034; one spacing is 1.2 % of the diagonal, the bound allows 3.5 of them).
// Section error: within one grid spacing.
TEST_CASE("3D end to end: a sphere from five planes is closed and meets every contour") {
  TriangleMesh sphere;
  {
    // a fine UV sphere of radius 1 (outward)
    const int n = 48, m = 24;
    sphere.V.resize(n * (m - 1) + 2, 3);
    for (int i = 0; i < n; ++i)
      for (int j = 1; j < m; ++j) {
        const double u = 2 * M_PI * i / n, v = M_PI * j / m;
        sphere.V.row(i * (m - 1) + j - 1) << std::sin(v) * std::cos(u), std::sin(v) * std::sin(u), std::cos(v);
      }
    const int top = n * (m - 1), bottom = top + 1;
    sphere.V.row(top) << 0, 0, 1;
    sphere.V.row(bottom) << 0, 0, -1;
    std::vector<Eigen::Vector3i> F;
    for (int i = 0; i < n; ++i) {
      const int i2 = (i + 1) % n;
      F.push_back({top, i * (m - 1), i2 * (m - 1)});
      for (int j = 0; j + 1 < m - 1; ++j) {
        const int a = i * (m - 1) + j, b = i2 * (m - 1) + j;
        F.push_back({a, a + 1, b + 1});
        F.push_back({a, b + 1, b});
      }
      F.push_back({bottom, i2 * (m - 1) + m - 2, i * (m - 1) + m - 2});
    }
    sphere.F.resize(F.size(), 3);
    for (std::size_t f = 0; f < F.size(); ++f) sphere.F.row(f) = F[f].transpose();
  }
  REQUIRE(test::mesh_volume(sphere) > 0);
  const auto planes = planes_of({{{0, 0, 0.1}, {0, 0, 1}}, {{0.05, 0, 0}, {1, 0, 0}}, {{0, -0.1, 0}, {0, 1, 0}},
                                 {{0.3, 0.3, 0}, {1, 1, 0.3}}, {{-0.2, 0, 0.3}, {-0.5, 0.4, 1}}});
  const Result3 r = run_3d(sphere, planes, 48);
  CHECK(test::closed_oriented_manifold(r.mesh));
  CHECK(test::euler_characteristic(r.mesh) == 2);
  CHECK(r.section_error <= r.spacing);
  CHECK(r.m.volume_ratio == doctest::Approx(1.0).epsilon(0.05));
  CHECK(r.m.hausdorff < 0.042);
}

// Bounds: a torus (R = 1, r = 0.35) through its equator plane and four meridian planes 45
// degrees apart: genus 1 must survive and every contour be met. Between the meridians the tube
// is interpolated from circles 45 degrees apart and thins there (measured V̂ 0.767, d̂_H
// 0.043 at resolution 64): the bounds allow that and fail when a piece of tube is lost (V̂ drops
// by 1/8 per lost eighth) or the hole closes (genus).
TEST_CASE("3D end to end: a torus from five planes keeps its genus and meets every contour") {
  const TriangleMesh torus = test::torus_mesh(1.0, 0.35, 96, 32);
  const auto planes = planes_of({{{0, 0, 0.02}, {0, 0, 1}}, {{0.01, 0, 0}, {1, 0, 0}}, {{0, 0.01, 0}, {0, 1, 0}},
                                 {{0, 0, 0}, {1, 1, 0}}, {{0, 0, 0}, {1, -1, 0}}});
  const Result3 r = run_3d(torus, planes, 64);
  CHECK(test::closed_oriented_manifold(r.mesh));
  CHECK(test::euler_characteristic(r.mesh) == 0);
  CHECK(r.section_error <= r.spacing);
  CHECK(r.m.volume_ratio > 0.7);
  CHECK(r.m.volume_ratio < 1.05);
  CHECK(r.m.hausdorff < 0.052);
}

// No absolute length hides anywhere in the pipeline: the same sections scaled by a power of two
// (exact in floating point, so any difference comes from a threshold that is not relative) give
// the same field scaled by the same factor, at every grid point, down to tiny and up to large
// units of length.
TEST_CASE("reconstruction does not depend on the unit of length") {
  auto scaled = [](auto S, double a) {
    for (auto& s : S.sections) {
      s.origin *= a;
      for (auto& c : s.contours) c *= a;
    }
    return S;
  };
  Options o;
  o.resolution = 24;
  const Sections<3> S3 = three_sphere_cuts();
  const Sections<2> S2 = three_disc_cuts();
  const Result<3> R3 = reconstruct<3>(S3, o);
  const Result<2> R2 = reconstruct<2>(S2, o);
  for (double a : {std::ldexp(1.0, -70), std::ldexp(1.0, 40)}) {
    CAPTURE(a);
    check_same_field(R3, reconstruct<3>(scaled(S3, a), o), a);
  }
  // 2D down to 2^-30: its polygons need a span of 1e-12 (validate_sections).
  for (double a : {std::ldexp(1.0, -30), std::ldexp(1.0, 40)}) {
    CAPTURE(a);
    check_same_field(R2, reconstruct<2>(scaled(S2, a), o), a);
  }
}

// Nor on where it lies: the same sections moved far from the origin (survey coordinates, a
// shape 2 wide some 3e8 away, where the coordinates' rounding is 1e-8 of the shape) give the
// same field at every grid point and the same output moved back. The coordinates are multiples
// of 2^-24, so the move is exact: any difference comes from the computation. Before the method
// ran about the domain's centre, the 3D face meshes failed here ("vertices coincide").
TEST_CASE("reconstruction does not depend on where the shape lies") {
  auto quantised = [](auto S) {
    auto q = [](auto& M) { M = (M * 0x1p24).array().round().matrix() * 0x1p-24; };
    for (auto& s : S.sections) {
      q(s.origin);
      for (auto& c : s.contours) q(c);
    }
    return S;
  };
  auto moved = [](auto S, const auto& t) {
    for (auto& s : S.sections) {
      s.origin += t;
      for (auto& c : s.contours) c.rowwise() += t.transpose();
    }
    return S;
  };
  auto compare = [](const auto& R0, const auto& Rt, const auto& t) {
    REQUIRE(R0.grid.count() == Rt.grid.count());
    CHECK((Rt.grid.origin - t - R0.grid.origin).norm() <= 1e-7);
    int differ = 0;
    for (std::int64_t i = 0; i < R0.grid.count(); ++i) {
      const double a = R0.grid.value(i), b = Rt.grid.value(i);
      differ += !(a == b || (std::isnan(a) && std::isnan(b)));
    }
    CHECK(differ == 0);
    REQUIRE(R0.V.rows() == Rt.V.rows());
    REQUIRE(R0.V.rows() > 0);
    CHECK((Rt.V.rowwise() - t.transpose() - R0.V).cwiseAbs().maxCoeff() <= 1e-7);   // the rounding of 3e8
  };
  Options o;
  o.resolution = 24;
  const Sections<3> S3 = quantised(three_sphere_cuts());
  const Sections<2> S2 = quantised(three_disc_cuts());
  const Vec<3> t3(0x1p28, -3 * 0x1p26, 0x1p27);
  const Vec<2> t2(-0x1p28, 0x1p27);
  compare(reconstruct<3>(S3, o), reconstruct<3>(moved(S3, t3), o), t3);
  compare(reconstruct<2>(S2, o), reconstruct<2>(moved(S2, t2), o), t2);
}

// Nor on the order of the sections in the file. Three ways it did:
// - 2D: an arrangement vertex on a symmetry line of the lines is as near to two interval ends,
//   and the first in the file gave it its gradient (three lines through a disc, back to front:
//   fields 2.5e-3 apart);
// - 3D: the face meshes' interior points lie on a lattice laid from each face's box, and one
//   column of it lay exactly at the clearance from a face side along the box, so rounding, which
//   followed the order in which the cuts made the face, kept or dropped that column (here:
//   fields 0.05 apart);
// - 3D: where two sections' contours cross their common line a little apart, the later one's
//   crossing moved to the earlier one's for the extraction (here: meshes 1.1e-3 apart).
TEST_CASE("reconstruction does not depend on the order of the sections") {
  auto reversed = [](auto S) {
    std::reverse(S.sections.begin(), S.sections.end());
    return S;
  };
  Options o;
  o.resolution = 32;
  Sections<3> S3 = three_sphere_cuts();
  for (const auto& [p, n] : std::vector<std::pair<Vec<3>, Vec<3>>>{{{0, 0.1, 0}, {0.2, 1, 0}}, {{0, 0, -0.5}, {0.1, 0.1, 1}}})
    S3.sections.push_back(test::sphere_section(Vec<3>(0, 0, 0), 1.0, p, n, 32));
  const Result<3> R3 = reconstruct<3>(S3, o), R3r = reconstruct<3>(reversed(S3), o);
  check_same_field(R3, R3r);
  // The same surface (its vertices need not come in the same order).
  const Metrics3 m = metrics_3(test::mesh_of(R3), test::mesh_of(R3r));
  CHECK(m.hausdorff <= 1e-12);
  CHECK(m.volume_ratio == doctest::Approx(1.0).epsilon(1e-12));
  const Sections<2> S2 = three_disc_cuts();
  const Result<2> R2 = reconstruct<2>(S2, o), R2r = reconstruct<2>(reversed(S2), o);
  check_same_field(R2, R2r);
  CHECK(metrics_2(R2.polygons, R2r.polygons).hausdorff <= 1e-12);
}

// Beyond a stack's outermost plane no section says where the shape ends; the domain does. Its
// sides carry minus the distance to the nearest contour and the plane the in-plane distance, so
// the field crosses zero about halfway between them (docs/options.md, domain_scale). A sphere
// and a disc of radius 1 cut by four parallel hyperplanes at ±0.2 and ±0.6, two domain scales:
// how far the output reaches beyond ±0.6, over the margin the scale leaves there.
TEST_CASE("a stack closes about halfway between its outermost plane and the domain's side") {
  auto reach = [](const auto& R, int axis) {
    return std::array<double, 2>{-0.6 - R.V.col(axis).minCoeff(), R.V.col(axis).maxCoeff() - 0.6};
  };
  for (double scale : {1.3, 1.6}) {
    CAPTURE(scale);
    Options o;
    o.resolution = 96;
    o.domain_scale = scale;
    Sections<3> S3;
    Sections<2> S2;
    for (double z : {-0.6, -0.2, 0.2, 0.6}) {
      S3.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0, 0, z), Vec<3>(0, 0, 1)));
      S2.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, Vec<2>(0, z), Vec<2>(0, 1)));
    }
    const double margin = 0.6 * (scale - 1);   // the contours span [-0.6, 0.6] along the stack
    for (const auto& ends : {reach(reconstruct<3>(S3, o), 2), reach(reconstruct<2>(S2, o), 1)})
      for (double beyond : ends) {
        CAPTURE(beyond / margin);
        CHECK(beyond > 0.4 * margin);
        CHECK(beyond < 0.6 * margin);
      }
  }
}

// One section alone says nothing of the shape's thickness across it, and its contours' box is
// flat when the section lies along an axis. The domain keeps max(domain_scale - 1, 0.1) of the
// contours' longest side across it (docs/options.md), so the grid has layers on both sides and the
// output closes around the contour, about halfway to the domain's sides, with a warning that the
// domain decided it and no other. The same for a section tilted by 1e-3 rad, whose box is nearly
// as flat.
TEST_CASE("a single section gives a closed thin shape around its contour") {
  Options o;
  o.resolution = 48;
  for (double tilt : {0.0, 1e-3}) {
    CAPTURE(tilt);
    const Vec<3> n3(0, std::sin(tilt), std::cos(tilt));
    Sections<3> S3;
    S3.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>::Zero(), n3));
    const Result<3> R3 = reconstruct<3>(S3, o);
    REQUIRE(R3.warnings.size() == 1);   // that the domain decides the thickness
    CHECK(R3.warnings[0].find("one section alone") != std::string::npos);
    CHECK(R3.domain.sizes()[2] >= 0.1 * 2.0 - 1e-12);   // the contour spans 2 across x and y
    const TriangleMesh m = test::mesh_of(R3);
    CHECK(test::closed_oriented_manifold(m));
    CHECK(test::euler_characteristic(m) == 2);
    CHECK(section_error_3(m, S3) <= R3.grid.spacing);
    // the domain reaches 0.1 beyond the plane on each side, the lens about halfway
    for (double beyond : {-m.V.col(2).minCoeff(), m.V.col(2).maxCoeff()}) {
      CAPTURE(beyond);
      CHECK(beyond > 0.4 * 0.1);
      CHECK(beyond < 0.6 * 0.1);
    }

    const Vec<2> n2(std::sin(tilt), std::cos(tilt));
    Sections<2> S2;
    S2.sections.push_back(test::disc_section(Vec<2>::Zero(), 1.0, Vec<2>::Zero(), n2));
    const Result<2> R2 = reconstruct<2>(S2, o);
    REQUIRE(R2.warnings.size() == 1);
    CHECK(R2.warnings[0].find("one section alone") != std::string::npos);
    REQUIRE(R2.polygons.size() == 1);
    CHECK(bg::is_valid(R2.polygons));
    CHECK(section_error_2(R2.polygons, S2) <= R2.grid.spacing);
    Box<2> b;
    for (const auto& p : R2.polygons[0].outer()) b.extend(Vec<2>(p.x(), p.y()));
    for (double beyond : {-b.min()[1], b.max()[1]}) {
      CAPTURE(beyond);
      CHECK(beyond > 0.4 * 0.1);
      CHECK(beyond < 0.6 * 0.1);
    }
  }
  // domain_scale sets the thickness as it sets how far a stack reaches: the domain then reaches
  // 0.4 beyond the plane on each side (2 * (1.4 - 1) / 2), the lens about halfway.
  o.domain_scale = 1.4;
  Sections<3> S3;
  S3.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>::Zero(), Vec<3>(0, 0, 1)));
  const Result<3> R3 = reconstruct<3>(S3, o);
  CHECK(R3.domain.sizes()[2] == doctest::Approx(0.8));
  const TriangleMesh m = test::mesh_of(R3);
  CHECK(test::closed_oriented_manifold(m));
  CHECK(section_error_3(m, S3) <= R3.grid.spacing);
  for (double beyond : {-m.V.col(2).minCoeff(), m.V.col(2).maxCoeff()}) {
    CAPTURE(beyond);
    CHECK(beyond > 0.4 * 0.4);
    CHECK(beyond < 0.6 * 0.4);
  }
}
