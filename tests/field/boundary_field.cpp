// Gradients at the face vertices: Gradient::surface tilts the contour gradient out of the plane
// by the slope the other sections show, and takes the gradient away from the contours from the
// nearest contour points' normals, so the surface no longer meets every plane at a right angle
// (the "ribbed" look of stacks of parallel planes). Measured against the analytic normals of a
// sphere, an ellipsoid and a torus, away from the planes, where the two gradients differ in
// what they leave to interpolation.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <tuple>

#include "mesh_checks.h"
#include "analytic_sections.h"
#include "face_data.h"
#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/field/boundary_field.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/partition/partition_domain.h"
#include "xsr/reconstruct.h"
#include "xsr/sections/surface_normals.h"

using namespace xsr;

namespace {

using Normal = std::function<Vec<3>(const Vec<3>&)>;   // the analytic outward normal near a point

struct Shape {
  std::string name;
  std::function<Sections<3>(const std::vector<Section<3>>&)> cut;   // its exact contours on planes
  Normal normal;
  double volume;
};

// The ellipsoid x²/a² + y²/b² + z²/c² = 1 is the unit sphere scaled by (a, b, c): a plane's
// contour is the unit sphere's on the plane mapped back, sampled finely.
Shape ellipsoid(double a, double b, double c) {
  const Vec<3> s(a, b, c);
  auto cut = [s](const std::vector<Section<3>>& planes) {
    Sections<3> S;
    for (const Section<3>& p : planes) {
      // the plane n·x = n·o in unit-sphere coordinates y = x / s: (n ∘ s)·y = n·o
      const Vec<3> m = p.normal.cwiseProduct(s);
      const double d = p.normal.dot(p.origin) / m.norm();
      Section<3> unit = test::sphere_section(Vec<3>::Zero(), 1.0, d * m.normalized(), m, 256);
      Section<3> q = p;
      for (auto& contour : unit.contours) q.contours.push_back(contour * s.asDiagonal());
      S.sections.push_back(q);
    }
    return S;
  };
  return {"ellipsoid", cut, [s](const Vec<3>& p) { return Vec<3>(p.cwiseQuotient(s.cwiseProduct(s)).normalized()); },
          4.0 / 3.0 * M_PI * a * b * c};
}

Shape sphere() {
  Shape s = ellipsoid(1, 1, 1);
  s.name = "sphere";
  return s;
}

// The torus around the z axis with radii R = 1 and r = 0.35, its contours cut from a fine mesh.
Shape torus() {
  const TriangleMesh mesh = test::torus_mesh(1.0, 0.35, 128, 48);
  auto normal = [](const Vec<3>& p) {
    const Vec<3> c = Vec<3>(p.x(), p.y(), 0).normalized();   // the tube's centre circle
    return Vec<3>((p - c).normalized());
  };
  return {"torus", [mesh](const std::vector<Section<3>>& planes) { return slice_mesh(mesh, planes); }, normal,
          2 * M_PI * M_PI * 1.0 * 0.35 * 0.35};
}
const Box<3> torus_box(Vec<3>(-1.35, -1.35, -0.35), Vec<3>(1.35, 1.35, 0.35));

// Mean angle (degrees) between the output's normals and the analytic normal, over the output's
// vertices farther than `clear` from every plane, each weighted by a third of the area of its
// triangles. The output's vertex normals are the field's central differences (marching_cubes):
// they show the field's shape without the facets' noise.
double angle_between_planes(const TriangleMesh& m, const Normal& normal, const std::vector<Section<3>>& planes,
                            double clear) {
  Eigen::VectorXd area = Eigen::VectorXd::Zero(m.V.rows());
  for (int f = 0; f < m.F.rows(); ++f) {
    const Vec<3> a = m.V.row(m.F(f, 0)), b = m.V.row(m.F(f, 1)), c = m.V.row(m.F(f, 2));
    for (int k = 0; k < 3; ++k) area[m.F(f, k)] += (b - a).cross(c - a).norm() / 6;
  }
  double angle = 0, total = 0;
  for (int i = 0; i < m.V.rows(); ++i) {
    const Vec<3> x = m.V.row(i);
    bool away = true;
    for (const auto& p : planes) away = away && std::abs(p.normal.normalized().dot(x - p.origin)) > clear;
    if (!away) continue;
    angle += area[i] * std::acos(std::clamp(Vec<3>(m.N.row(i)).normalized().dot(normal(x)), -1.0, 1.0));
    total += area[i];
  }
  return total > 0 ? angle / total * 180 / M_PI : 0;
}

struct Run {
  double angle, volume_error, section_error, spacing;
  bool closed;
};

// The sections' surface normals from the shape's analytic normal at each contour point.
void give_normals(Sections<3>& S, const Normal& normal) {
  for (Section<3>& sec : S.sections) {
    sec.surface_normals.clear();
    for (const Points<3>& C : sec.contours) {
      Points<3> G(C.rows(), 3);
      for (Eigen::Index i = 0; i < C.rows(); ++i) G.row(i) = normal(C.row(i).transpose()).transpose();
      sec.surface_normals.push_back(G);
    }
  }
}

Run run(const Shape& s, const std::vector<Section<3>>& planes, Gradient g, int resolution,
        Interpolation how = Interpolation::hermite, bool given_normals = false) {
  Sections<3> S = s.cut(planes);
  if (given_normals) give_normals(S, s.normal);
  Options o;
  o.resolution = resolution;
  o.gradient = g;
  o.interpolation = how;
  const Result<3> R = reconstruct<3>(S, o);
  const TriangleMesh m = test::mesh_of(R);
  Run r;
  r.spacing = R.grid.spacing;
  // Between the planes: farther than two grid spacings from each, or a quarter of the distance
  // between two parallel planes where that is less.
  double gap = std::numeric_limits<double>::infinity();
  for (const auto& p : planes)
    for (const auto& q : planes)
      if (&p != &q && std::abs(p.normal.normalized().dot(q.normal.normalized())) > 1 - 1e-12)
        gap = std::min(gap, std::abs(p.normal.normalized().dot(q.origin - p.origin)));
  r.angle = angle_between_planes(m, s.normal, planes, std::min(2 * R.grid.spacing, gap / 4));
  r.volume_error = std::abs(test::mesh_volume(m) / s.volume - 1);
  r.section_error = section_error_3(m, S);
  r.closed = test::closed_oriented_manifold(m);
  return r;
}

// k parallel planes across the box along `axis`, evenly spaced inside it.
std::vector<Section<3>> stack(const Box<3>& b, int axis, int k) {
  std::vector<Section<3>> planes;
  for (int i = 0; i < k; ++i) {
    Section<3> s;
    s.normal = Vec<3>::Unit(axis);
    s.origin = b.center();
    s.origin[axis] = b.min()[axis] + (i + 1) * b.sizes()[axis] / (k + 1);
    planes.push_back(s);
  }
  return planes;
}

struct Comparison {
  Run distance, surface;
};

Comparison compare(const Shape& s, const std::vector<Section<3>>& planes, const std::string& cut, int resolution) {
  const Comparison c{run(s, planes, Gradient::distance, resolution), run(s, planes, Gradient::surface, resolution)};
  const Run &d = c.distance, &u = c.surface;
  MESSAGE(s.name, " / ", cut, ": normal angle between the planes ", d.angle, " (distance) -> ", u.angle,
          " (surface) degrees; volume error ", d.volume_error, " -> ", u.volume_error, "; section error ",
          d.section_error, " -> ", u.section_error, " (grid spacing ", u.spacing, ")");
  CHECK(u.closed);
  CHECK(u.section_error <= u.spacing);   // still through the contours
  return c;
}


// The face data Gradient::surface gives the sections.
test::FaceData surface_data(const Sections<3>& S) {
  Options o;
  o.gradient = Gradient::surface;
  return test::face_data(S, o);
}

}  // namespace

// Parallel stacks, the case the surface gradient is for. Measured at resolution 48 (mean angle,
// distance -> surface): sphere 6 planes 13.0 -> 5.0 degrees, ellipsoid 8 planes 12.9 -> 5.1,
// volume errors 11.0 % -> 9.7 % and 7.2 % -> 5.8 %; the bounds are those with a little headroom.
TEST_CASE("surface gradient: parallel planes, a sphere and an ellipsoid") {
  for (const auto& [shape, size, k] : {std::make_tuple(sphere(), Vec<3>(1, 1, 1), 6),
                                       std::make_tuple(ellipsoid(1.0, 0.7, 1.4), Vec<3>(1.0, 0.7, 1.4), 8)}) {
    const Comparison c = compare(shape, stack(Box<3>(-size, size), 2, k), std::to_string(k) + " parallel planes", 48);
    CHECK(c.surface.angle <= 0.45 * c.distance.angle);
    CHECK(c.surface.volume_error <= c.distance.volume_error);
  }
}

// A torus cut across its ring by 10 planes, where the sections change shape fastest (two discs,
// a figure of eight, one oval): 13.7 -> 8.7 degrees, 1.6 times smaller, short of the 2 times
// of the sphere; with the torus's exact signed distance and gradient at every face vertex the
// same grid gives 6.1.
TEST_CASE("surface gradient: parallel planes across a torus") {
  const Comparison c = compare(torus(), stack(torus_box, 0, 10), "10 parallel planes across the ring", 48);
  CHECK(c.surface.angle <= 0.65 * c.distance.angle);   // 0.64
  CHECK(c.surface.volume_error <= c.distance.volume_error);
}

// Oblique sets: every section's contours show the slope (chords and, where contours cross,
// their tangents). Measured: sphere 7 spread planes 15.3 -> 7.5 degrees (2.0 times), ellipsoid
// 8 spread planes 14.9 -> 8.2 (1.8 times), torus 8 spread planes 20.7 -> 16.0 (1.3 times).
// The volume error is not compared with the distance gradient's here: that one is small by
// cancellation (0.97 % on the sphere: pinched at the planes, bulging between them); the sphere's
// exact signed distance at every face vertex gives 2.2 % on the same grid, and the surface
// gradient 1.6 %.
TEST_CASE("surface gradient: oblique planes") {
  const Comparison a = compare(sphere(), spread_planes<3>(Box<3>(Vec<3>::Constant(-1), Vec<3>::Constant(1)), 7, 3),
                               "7 spread planes", 48);
  CHECK(a.surface.angle <= 0.5 * a.distance.angle);   // 0.49
  CHECK(a.surface.volume_error <= 0.025);
  const Comparison b = compare(ellipsoid(1.0, 0.7, 1.4),
                               spread_planes<3>(Box<3>(Vec<3>(-1, -0.7, -1.4), Vec<3>(1, 0.7, 1.4)), 8, 3),
                               "8 spread planes", 48);
  CHECK(b.surface.angle <= 0.62 * b.distance.angle);   // 0.55
  const Comparison t = compare(torus(), spread_planes<3>(torus_box, 8, 3), "8 spread planes", 48);
  CHECK(t.surface.angle <= 0.85 * t.distance.angle);   // 0.77
  CHECK(t.surface.volume_error <= t.distance.volume_error);
}

TEST_CASE("surface gradient: a single plane keeps the in-plane normal") {
  // With nothing to learn the slope from, the field equals the distance gradient's.
  Section<3> p;
  p.normal = Vec<3>::UnitZ();
  const Sections<3> S = sphere().cut({p});
  Options o;
  o.resolution = 24;
  o.gradient = Gradient::distance;
  const Result<3> a = sample_field<3>(S, o);
  o.gradient = Gradient::surface;
  const Result<3> b = sample_field<3>(S, o);
  REQUIRE(a.grid.count() == b.grid.count());
  for (std::int64_t i = 0; i < a.grid.count(); ++i) CHECK(a.grid.value(i) == b.grid.value(i));
}

// The outermost section of a stack sees the slope from one side only. A bulb on a neck (the
// unit sphere cut at z = 0.6, then a cylinder of radius 0.3 cut at z = -1.2, -1.6, -2): the chord
// from the bulb's contour down to the narrower neck would tilt its normals upwards, opening the
// cap away from the stack, although the sphere closes above (its inward normal there points
// down, towards the centre). The outermost sections' normals never tilt away from the stack.
TEST_CASE("surface gradient: an outermost section's surface closes beyond it") {
  Sections<3> S;
  S.sections.push_back(test::sphere_section(Vec<3>::Zero(), 1.0, Vec<3>(0, 0, 0.6), Vec<3>::UnitZ()));
  for (const double z : {-1.2, -1.6, -2.0})
    S.sections.push_back(test::sphere_section(Vec<3>(0, 0, z), 0.3, Vec<3>(0, 0, z), Vec<3>::UnitZ()));
  const test::FaceData d = surface_data(S);
  const CellBoundaries<3>& B = d.B;
  const BoundaryField<3>& F = d.F;
  int top = 0, bottom = 0;
  for (std::size_t v = 0; v < B.vertices.size(); ++v) {
    if (!B.on_contour[v]) continue;
    const Vec<3>& x = B.vertices[v];
    CHECK(F.g[v].norm() == doctest::Approx(1.0));
    if (std::abs(x.z() - 0.6) < 1e-9) {   // above it nothing: no upward tilt
      ++top;
      CHECK(F.g[v].z() <= 1e-12);
    } else if (std::abs(x.z() + 2.0) < 1e-9) {   // below it nothing: no downward tilt
      ++bottom;
      CHECK(F.g[v].z() >= -1e-12);
    }
  }
  CHECK(top >= 16);
  CHECK(bottom >= 16);
}

// Three parallel sections of a flat ellipsoid (x² + y² + (z/0.3)² = 1), the middle one the
// widest: from its contour the chords to the two others both bend inwards, further (0.26) than
// the planes lie apart (0.2) at z = 0. The principal direction of those chords lies in the
// plane, which would make the surface lie in the plane there (|n·z| 0.98); the parabola through
// the three contours has its tangent along z, and the normal stays in the plane, as the
// ellipsoid's does at its equator. Off the equator (sections at z = -0.1, 0.1, 0.2) the normal
// at the middle one is within a few degrees of the ellipsoid's.
TEST_CASE("surface gradient: the widest of three parallel sections") {
  const Shape flat = ellipsoid(1.0, 1.0, 0.3);
  for (const auto& [levels, bound] : {std::make_tuple(std::array<double, 3>{-0.2, 0.0, 0.2}, 1.0),
                                      std::make_tuple(std::array<double, 3>{-0.1, 0.1, 0.2}, 8.0)}) {
    std::vector<Section<3>> planes(3);
    for (int i = 0; i < 3; ++i) {
      planes[std::size_t(i)].normal = Vec<3>::UnitZ();
      planes[std::size_t(i)].origin = Vec<3>(0, 0, levels[std::size_t(i)]);
    }
    const test::FaceData d = surface_data(flat.cut(planes));
    const CellBoundaries<3>& B = d.B;
    const BoundaryField<3>& F = d.F;
    int middle = 0;
    double worst = 0.0;
    for (std::size_t v = 0; v < B.vertices.size(); ++v) {
      const Vec<3>& x = B.vertices[v];
      if (!B.on_contour[v] || std::abs(x.z() - levels[1]) > 1e-9) continue;
      ++middle;
      const Vec<3> inward = -flat.normal(x);
      worst = std::max(worst, std::acos(std::clamp(F.g[v].normalized().dot(inward), -1.0, 1.0)) * 180 / M_PI);
    }
    MESSAGE("sections at z = ", levels[0], ", ", levels[1], ", ", levels[2], ": the middle contour's normals at most ",
            worst, " degrees from the ellipsoid's");
    CHECK(middle >= 64);
    CHECK(worst <= bound);
  }
}

// Between the planes the Hermite mean-value interpolant blends the first-order predictors of
// vertices up to a gap away, whose errors grow with the square of the distance; going across
// (Interpolation::across) takes the cubic along the stack's normal between the faces right
// below and above. Measured at resolution 48, mean angle with distance and hermite -> distance
// and across -> surface and across: sphere 6 planes 13.0 -> 5.5 -> 1.3 degrees, ellipsoid 8
// planes 12.9 -> 3.9 -> 0.63, torus 10 planes across the ring 13.7 -> 5.4 -> 2.9 (the surface
// gradient 1.9 times below the distance gradient there, 4.3 and 6.2 times on the others); volume
// errors 11.0 % -> 10.6 % -> 9.7 %, 7.2 % -> 6.2 % -> 5.6 %, 13.2 % -> 9.3 % -> 8.5 %.
TEST_CASE("interpolation across: parallel planes, a sphere, an ellipsoid and a torus") {
  for (const auto& [shape, box, k] : {std::make_tuple(sphere(), Box<3>(Vec<3>::Constant(-1), Vec<3>::Constant(1)), 6),
                                      std::make_tuple(ellipsoid(1.0, 0.7, 1.4), Box<3>(Vec<3>(-1, -0.7, -1.4), Vec<3>(1, 0.7, 1.4)), 8),
                                      std::make_tuple(torus(), torus_box, 10)}) {
    const auto planes = stack(box, shape.name == "torus" ? 0 : 2, k);
    const Run before = run(shape, planes, Gradient::distance, 48);
    const Run distance = run(shape, planes, Gradient::distance, 48, Interpolation::across);
    const Run surface = run(shape, planes, Gradient::surface, 48, Interpolation::across);
    MESSAGE(shape.name, " / ", k, " parallel planes: normal angle between the planes ", before.angle,
            " (distance, hermite) -> ", distance.angle, " (distance, across) -> ", surface.angle,
            " (surface, across) degrees; volume error ", before.volume_error, " -> ", distance.volume_error, " -> ",
            surface.volume_error, "; section error ", surface.section_error, " (grid spacing ", surface.spacing, ")");
    CHECK(surface.closed);
    CHECK(surface.section_error <= surface.spacing);   // still through the contours
    CHECK(surface.angle <= 0.25 * before.angle);     // 0.21 at most
    CHECK(surface.angle <= 0.55 * distance.angle);   // 0.53 at most
    CHECK(surface.volume_error <= distance.volume_error);
    CHECK(distance.volume_error <= before.volume_error);
  }
}

// Oblique sets: every cell goes across along the principal direction of its cutting faces
// (hermite_across.h), the cubic between the two faces a line along it meets. Measured at
// resolution 48, mean angle with distance and hermite -> surface and across: sphere 7 spread
// planes 15.3 -> 3.9 degrees, ellipsoid 8 spread planes 14.9 -> 2.1, torus 8 spread planes
// 20.7 -> 7.6 (0.25, 0.14 and 0.37 of it); volume errors 0.97 % -> 0.33 %, 0.79 % -> 0.22 %,
// 14.4 % -> 7.2 %.
TEST_CASE("interpolation across: oblique planes, a sphere, an ellipsoid and a torus") {
  for (const auto& [shape, box, k] : {std::make_tuple(sphere(), Box<3>(Vec<3>::Constant(-1), Vec<3>::Constant(1)), 7),
                                      std::make_tuple(ellipsoid(1.0, 0.7, 1.4), Box<3>(Vec<3>(-1, -0.7, -1.4), Vec<3>(1, 0.7, 1.4)), 8),
                                      std::make_tuple(torus(), torus_box, 8)}) {
    const auto planes = spread_planes<3>(box, k, 3);
    const Run before = run(shape, planes, Gradient::distance, 48);
    const Run surface = run(shape, planes, Gradient::surface, 48, Interpolation::across);
    MESSAGE(shape.name, " / ", k, " spread planes: normal angle between the planes ", before.angle,
            " (distance, hermite) -> ", surface.angle, " (surface, across) degrees; volume error ", before.volume_error,
            " -> ", surface.volume_error, "; section error ", surface.section_error, " (grid spacing ", surface.spacing, ")");
    CHECK(surface.closed);
    CHECK(surface.section_error <= surface.spacing);   // still through the contours
    CHECK(surface.angle <= 0.45 * before.angle);       // 0.37 at most
    CHECK(surface.volume_error <= before.volume_error);
  }
}

// Normals given with the sections (Section::surface_normals) take the estimate's place at the
// contours: the gradient there is the given normal's (its floor aside). With the shapes' exact
// normals the field follows them between the planes better than with the estimate, by a little:
// measured at resolution 48 (mean angle, surface estimated -> given), sphere 6 parallel planes
// 5.00 -> 4.62 degrees, 7 spread 7.55 -> 7.23, ellipsoid 8 parallel 5.13 -> 4.84, 8 spread
// 8.16 -> 7.87, torus 10 parallel across the ring 8.72 -> 8.61, the volume error lower on each.
// (Not the torus's 8 spread planes, 15.97 -> 16.09: what is left there lies on the domain's
// sides, docs/3d/gradients_tried.md.)
TEST_CASE("surface gradient: normals given with the sections") {
  const Shape ball = sphere();
  Sections<3> S = ball.cut(stack(Box<3>(Vec<3>::Constant(-1), Vec<3>::Constant(1)), 2, 6));
  give_normals(S, ball.normal);
  Options o;
  o.gradient = Gradient::surface;
  const test::FaceData d = test::face_data(S, o);
  int contour = 0;
  double worst = 0.0;
  for (std::size_t v = 0; v < d.B.vertices.size(); ++v) {
    if (!d.B.on_contour[v]) continue;
    ++contour;
    const Vec<3>& x = d.B.vertices[v];
    // Between two contour points the given normals are interpolated along the edge: within
    // half an edge's turn (360 / 256 degrees) of the sphere's normal at the point of the chord.
    worst = std::max(worst, std::acos(std::clamp(d.F.g[v].dot(-ball.normal(x)), -1.0, 1.0)) * 180 / M_PI);
  }
  MESSAGE("sphere / 6 parallel planes, normals given: contour gradients at most ", worst,
          " degrees from the sphere's inward normal");
  CHECK(contour >= 6 * 256);
  CHECK(worst <= 0.75);

  // Other gradients leave them out, and say so.
  o.gradient = Gradient::distance;
  o.resolution = 24;
  Sections<3> plain = S;
  for (auto& sec : plain.sections) sec.surface_normals.clear();
  const Result<3> a = sample_field<3>(plain, o), b = sample_field<3>(S, o);
  REQUIRE(a.grid.count() == b.grid.count());
  for (std::int64_t i = 0; i < a.grid.count(); ++i) CHECK(a.grid.value(i) == b.grid.value(i));
  CHECK(std::any_of(b.warnings.begin(), b.warnings.end(),
                    [](const std::string& w) { return w.find("only gradient 'surface' uses") != std::string::npos; }));
  // sample_field does not validate, but never reads normals that do not fit their contours.
  Sections<3> unfit = S;
  unfit.sections[2].surface_normals[0].conservativeResize(10, 3);
  for (const Gradient g : {Gradient::distance, Gradient::surface}) {
    o.gradient = g;
    CHECK_THROWS_WITH_AS(sample_field<3>(unfit, o), doctest::Contains("section 2: its surface normals do not match"),
                         InputError);
  }

  const Box<3> cube(Vec<3>::Constant(-1), Vec<3>::Constant(1)), egg(Vec<3>(-1, -0.7, -1.4), Vec<3>(1, 0.7, 1.4));
  for (const auto& [shape, planes, cut] :
       {std::make_tuple(sphere(), stack(cube, 2, 6), std::string("6 parallel planes")),
        std::make_tuple(sphere(), spread_planes<3>(cube, 7, 3), std::string("7 spread planes")),
        std::make_tuple(ellipsoid(1.0, 0.7, 1.4), stack(egg, 2, 8), std::string("8 parallel planes")),
        std::make_tuple(ellipsoid(1.0, 0.7, 1.4), spread_planes<3>(egg, 8, 3), std::string("8 spread planes")),
        std::make_tuple(torus(), stack(torus_box, 0, 10), std::string("10 parallel planes across the ring"))}) {
    const Run distance = run(shape, planes, Gradient::distance, 48);
    const Run estimate = run(shape, planes, Gradient::surface, 48);
    const Run given = run(shape, planes, Gradient::surface, 48, Interpolation::hermite, true);
    MESSAGE(shape.name, " / ", cut, ": normal angle between the planes ", distance.angle, " (distance) -> ",
            estimate.angle, " (surface, estimated) -> ", given.angle, " (surface, given) degrees; volume error ",
            distance.volume_error, " -> ", estimate.volume_error, " -> ", given.volume_error, "; section error ",
            given.section_error, " (grid spacing ", given.spacing, ")");
    CHECK(given.closed);
    CHECK(given.section_error <= given.spacing);
    CHECK(given.angle < estimate.angle);
    CHECK(given.volume_error <= estimate.volume_error);
  }
}

// The face-mesh vertices get their data on several threads, and the contour points their slope
// estimates: the data do not depend on how many (a torus cut by 7 parallel and 5 oblique planes,
// every field and gradient, 1 thread against 3).
TEST_CASE("boundary_field: the same data on one thread and on three") {
  std::vector<Section<3>> planes = stack(torus_box, 2, 7);
  for (const auto& h : test::random_hyperplanes<3>(5, 11, 0.5)) planes.push_back(test::plane_through(-h.offset() * h.normal(), h.normal()));
  const Sections<3> S = torus().cut(planes);
  for (Gradient g : {Gradient::distance, Gradient::surface})
    for (Field f : {Field::sdf, Field::local}) {
      CAPTURE(to_string(g));
      CAPTURE(int(f));
      Options o;
      o.gradient = g;
      o.field = f;
      o.threads = 1;
      const test::FaceData one = test::face_data(S, o);
      o.threads = 3;
      const test::FaceData three = test::face_data(S, o);
      REQUIRE(one.F.f.size() > 1000);
      CHECK(one.F.f == three.F.f);
      CHECK(one.F.g == three.F.g);
      CHECK(one.F.disagreements == three.F.disagreements);
    }
}
