#include "xsr/extract/conforming_extraction.h"

#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <doctest/doctest.h>
#include <algorithm>
#include <array>
#include <set>
#include <cmath>
#include <string>
#include <vector>

#include "../analytic_sections.h"
#include "../mesh_checks.h"
#include "../test_meshes.h"
#include "xsr/eval/metrics.h"
#include "xsr/eval/slice.h"
#include "xsr/eval/surface_mesh.h"
#include "xsr/io/mesh_io.h"
#include "xsr/reconstruct.h"

using namespace xsr;

namespace {

// How many interval ends of S are no vertex of r (within eps).
int missing_ends(const Sections<2>& S, const Result<2>& r, double eps) {
  int missing = 0;
  for (const auto& s : S.sections)
    for (const auto& P : s.contours)
      for (int e = 0; e < 2; ++e) {
        double best = 1e300;
        for (int v = 0; v < r.V.rows(); ++v) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
        missing += best > eps;
      }
  return missing;
}

}  // namespace

// The disc through four lines, and a fifth line near its rim whose interval is about a tenth of
// a grid spacing long.
TEST_CASE("conforming_extraction_2: a disc from lines has a vertex at every interval end and crosses no line elsewhere") {
  for (int res : {8, 32, 256}) {
    CAPTURE(res);
    const double spacing = 2.0 * 1.1 / (res - 1), half = 0.05 * spacing;
    Sections<2> S;
    for (const auto& [o, n] : std::vector<std::pair<Vec<2>, Vec<2>>>{{{0, 0.1}, {0, 1}},
                                                                    {{0.2, 0}, {1, 0.1}},
                                                                    {{0, 0}, {1, 1}},
                                                                    {{0, 0.97}, {0, 1}},
                                                                    {{std::sqrt(1 - half * half), 0}, {1, 0}}}) {
      Section<2> s = test::disc_section(Vec<2>::Zero(), 1.0, o, n);
      if (!s.contours.empty()) S.sections.push_back(s);
    }
    REQUIRE(S.sections.size() == 5);
    Options o;
    o.resolution = res;
    const Result<2> r = reconstruct<2>(S, o);
    Options grid = o;
    grid.extraction = Extraction::grid;
    // Marching squares alone misses the interval ends (what this extraction is for).
    CHECK(missing_ends(S, reconstruct<2>(S, grid), 1e-9 * r.domain.diagonal().norm()) > 0);
    REQUIRE(r.V.rows() > 0);
    const double eps = 1e-9 * r.domain.diagonal().norm();
    for (const auto& s : S.sections) {
      const Hyperplane<2> h = s.hyperplane();
      for (const auto& P : s.contours)
        for (int e = 0; e < 2; ++e) {
          double best = 1e300;
          for (int v = 0; v < r.V.rows(); ++v) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
          CHECK(best <= eps);
        }
      // Every output vertex on the line is an interval end; no output edge crosses the line.
      for (int v = 0; v < r.V.rows(); ++v) {
        if (std::abs(h.signedDistance(r.V.row(v).transpose())) > eps) continue;
        double best = 1e300;
        for (const auto& P : s.contours)
          for (int e = 0; e < 2; ++e) best = std::min(best, (r.V.row(v) - P.row(e)).norm());
        CHECK(best <= eps);
      }
      for (int e = 0; e < r.E.rows(); ++e) {
        const double da = h.signedDistance(r.V.row(r.E(e, 0)).transpose()), db = h.signedDistance(r.V.row(r.E(e, 1)).transpose());
        CHECK_FALSE(((da > eps && db < -eps) || (da < -eps && db > eps)));
      }
    }
    // The disc, and at the finer grids a thin lens around the short interval (the reconstructed
    // rim passes inside it): each passes through interval ends.
    CHECK(r.polygons.size() >= 1);
    for (const auto& poly : r.polygons) {
      int ends = 0;
      for (const auto& q : poly.outer())
        for (const auto& s : S.sections)
          for (const auto& P : s.contours)
            for (int e = 0; e < 2; ++e) ends += std::hypot(q.x() - P(e, 0), q.y() - P(e, 1)) <= eps;
      CHECK(ends >= 2);
    }
  }
}

// Where two lines' sections disagree at their crossing (one holds the point inside an interval,
// the other, empty, says outside) the votes cancel: the curve passes beside that point, and the
// pieces around it never touch there (found by the reconstruct fuzz harness).
TEST_CASE("conforming_extraction_2: lines that disagree at their crossing give valid polygons") {
  Sections<2> S;
  auto line = [](Vec<2> o, Vec<2> n, std::vector<std::array<double, 4>> intervals) {
    Section<2> s;
    s.origin = o;
    s.normal = n;
    for (const auto& i : intervals) {
      Points<2> P(2, 2);
      P << i[0], i[1], i[2], i[3];
      s.contours.push_back(P);
    }
    return s;
  };
  S.sections = {line({0, 0}, {1, 1}, {{-1, 1, -0.5, 0.5}, {0.5, -0.5, 1, -1}}),
                line({0, 0.2}, {0, 1}, {{-1, 0.2, 1, 0.2}}), line({0, 0.9}, {0, 1}, {})};
  for (int res = 8; res <= 12; ++res) {
    CAPTURE(res);
    Options o;
    o.resolution = res;
    const Result<2> r = reconstruct<2>(S, o);
    std::string why;
    CHECK_MESSAGE(bg::is_valid(r.polygons, why), why);
    CHECK(!r.polygons.empty());
  }
}

// ---- 3D -------------------------------------------------------------------------------------

namespace {

// Under AddressSanitizer (make test's sanitized subset) the finest grids are left out: they
// test the same code, ten times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr bool sanitized = true;
#else
constexpr bool sanitized = false;
#endif

bool self_intersects(const TriangleMesh& m) { return CGAL::Polygon_mesh_processing::does_self_intersect(to_surface_mesh(m)); }

// Reconstructs S with the conforming extraction and checks every promise; returns the mesh.
TriangleMesh check_conforming_3(const Sections<3>& S, int resolution, bool check_self_intersection = true,
                                Sampling sampling = Sampling::sparse) {
  Options o;
  o.resolution = resolution;
  o.sampling = sampling;
  std::vector<std::string> warnings;
  o.warning = [&](const std::string& w) { warnings.push_back(w); };
  const Result<3> r = reconstruct<3>(S, o);
  for (const auto& w : warnings) CHECK_MESSAGE(w.find("marching cubes instead") == std::string::npos, w);
  const TriangleMesh m = test::mesh_of(r);
  CHECK(test::closed_oriented_manifold(m));
  const double eps = 1e-9 * r.domain.diagonal().norm();
  const test::PlaneContact c = test::plane_contact(m, S, eps);
  CHECK(c.crossing_edges == 0);
  CHECK(c.off_contour == 0);
  CHECK(c.flat_triangles == 0);
  CHECK(c.missing_points == 0);
  CHECK(c.uncovered_segments == 0);
  if (check_self_intersection) CHECK_FALSE(self_intersects(m));
  return m;
}

Sections<3> sphere_slices(const std::vector<Section<3>>& planes, double r = 1.0) { return slice_mesh(test::icosphere(4, r), planes); }


}  // namespace

TEST_CASE("conforming_extraction_3: a sphere through oblique planes holds every contour, crosses no plane elsewhere") {
  std::vector<Section<3>> planes;
  for (const auto& h : test::random_hyperplanes<3>(5, 3, 0.4)) planes.push_back(test::plane_through(-h.offset() * h.normal(), h.normal()));
  const Sections<3> S = sphere_slices(planes);
  for (int res : {8, 17, 48, 256}) {
    if (sanitized && res > 48) continue;
    CAPTURE(res);
    const TriangleMesh m = check_conforming_3(S, res, res < 256);
    CHECK(test::euler_characteristic(m) == 2);
    CHECK(test::mesh_volume(m) > 0.0);
  }
  check_conforming_3(S, 17, true, Sampling::dense);
  // Marching cubes on the same input misses contour points.
  Options o;
  o.resolution = 17;
  o.extraction = Extraction::grid;
  o.warning = [](const std::string&) {};
  const Result<3> g = reconstruct<3>(S, o);
  CHECK(test::plane_contact(test::mesh_of(g), S, 1e-9 * g.domain.diagonal().norm()).missing_points > 0);
}

TEST_CASE("conforming_extraction_3: the surface does not depend on the thread count (one part or three)") {
  std::vector<Section<3>> planes;
  for (const auto& h : test::random_hyperplanes<3>(5, 3, 0.4)) planes.push_back(test::plane_through(-h.offset() * h.normal(), h.normal()));
  const Sections<3> S = sphere_slices(planes);
  ConformingStats stats;
  TriangleMesh one;
  for (int threads : {1, 3}) {
    CAPTURE(threads);
    Options o;
    o.resolution = 128;
    o.threads = threads;
    o.warning = [](const std::string&) {};
    Result<3> r = sample_field<3>(S, o);
    const TriangleMesh m = conforming_extraction_3(S, r.grid, false, o.warning, &stats, threads);
    if (threads == 1) {
      one = m;
      continue;
    }
    REQUIRE(stats.cut_cubes >= 4096);   // so that 3 threads make 3 parts
    CHECK(m.V == one.V);
    CHECK(m.F == one.F);
  }
}

TEST_CASE("conforming_extraction_3: three and four planes through one grid cube, and planes through grid points") {
  SUBCASE("planes meeting inside one cube") {
    const Vec<3> c(0.13, -0.07, 0.05);
    const Sections<3> S = sphere_slices({test::plane_through(c, {1, 0.2, 0.1}), test::plane_through(c, {0.1, 1, -0.3}), test::plane_through(c, {-0.2, 0.3, 1}), test::plane_through(c, {1, 1, 1})});
    for (int res : {8, 13, 31}) {
      CAPTURE(res);
      check_conforming_3(S, res);
    }
  }
  SUBCASE("axis planes through rows of grid points") {
    // Spacing 0.1 at resolution 23: z = 0 and x = 0.3 are grid planes. (Radius 0.93: no contour
    // point on a grid line.)
    Sections<3> S = sphere_slices({test::plane_through({0, 0, 0}, {0, 0, 1}), test::plane_through({0.3, 0, 0}, {1, 0, 0}), test::plane_through({0, -0.2, 0}, {0, 1, 0.3})}, 0.93);
    S.domain = Box<3>(Vec<3>::Constant(-1.1), Vec<3>::Constant(1.1));
    check_conforming_3(S, 23);
  }
  SUBCASE("contour points on grid points and on grid lines") {
    // Radius 1: the sphere's mesh has points at (+-1, 0, 0), grid points here, on the plane z = 0.
    Sections<3> S = sphere_slices({test::plane_through({0, 0, 0}, {0, 0, 1}), test::plane_through({0.3, 0, 0}, {1, 0, 0}), test::plane_through({0, -0.2, 0}, {0, 1, 0.3})});
    S.domain = Box<3>(Vec<3>::Constant(-1.1), Vec<3>::Constant(1.1));
    check_conforming_3(S, 23);
  }
}

TEST_CASE("conforming_extraction_3: a contour a tenth of a spacing wide is held") {
  const int res = 24;
  const double spacing = 2.2 / (res - 1), rho = 0.05 * spacing, d = std::sqrt(1.0 - rho * rho);
  Sections<3> S = sphere_slices({test::plane_through({0, 0, 0.1}, {0.2, 0.1, 1}), test::plane_through({d, 0, 0}, {1, 0, 0})});
  S.domain = Box<3>(Vec<3>::Constant(-1.1), Vec<3>::Constant(1.1));
  REQUIRE(S.sections[1].contours.size() == 1);
  check_conforming_3(S, res);
}

// Analytic contours: a torus's exact circles (as polygons) on parallel planes across its ring.
TEST_CASE("conforming_extraction_3: a torus from parallel planes, analytic contours") {
  const double R = 1.0, r = 0.4;
  Sections<3> S;
  for (double z : {-0.3, -0.15, 0.0, 0.15, 0.3}) {
    Section<3> s = test::plane_through({0, 0, z}, {0, 0.05, 1});
    for (double rho : {R + std::sqrt(r * r - z * z), R - std::sqrt(r * r - z * z)}) {
      Points<3> P(48, 3);
      for (int i = 0; i < 48; ++i) {
        const double t = 2 * M_PI * i / 48;
        P.row(i) << rho * std::cos(t), rho * std::sin(t), z - 0.05 * rho * std::sin(t);   // on the tilted plane
      }
      s.contours.push_back(P);
    }
    S.sections.push_back(s);
  }
  for (int res : {8, 24, 64}) {
    CAPTURE(res);
    check_conforming_3(S, res);
  }
}

TEST_CASE("conforming_extraction_3: components through no contour are dropped, or kept on request" * doctest::skip(sanitized)) {
  const TriangleMesh femur = read_mesh(std::string(XSR_DATA_DIR) + "/meshes/femur.off");
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  const Sections<3> S = slice_mesh(femur, random_planes<3>(box, 10, 2));
  Options o;
  o.resolution = 96;
  std::vector<std::string> warnings;
  o.warning = [&](const std::string& w) { warnings.push_back(w); };
  const Result<3> dropped = reconstruct<3>(S, o);
  REQUIRE(test::count_containing(warnings, "pass through no contour") == 1);
  CHECK(unsupported_components_3(test::mesh_of(dropped), S) == 0);
  o.keep_unsupported = true;
  const Result<3> kept = reconstruct<3>(S, o);
  CHECK(unsupported_components_3(test::mesh_of(kept), S) >= 1);
  CHECK(kept.F.rows() > dropped.F.rows());
}

TEST_CASE("conforming_extraction_3: femur.off cut by 7 random planes, resolutions 32 and 96") {
  const TriangleMesh femur = read_mesh(std::string(XSR_DATA_DIR) + "/meshes/femur.off");
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  const Sections<3> S = slice_mesh(femur, random_planes<3>(box, 7, 5));
  for (int res : {32, 96}) {
    if (sanitized && res > 32) continue;
    CAPTURE(res);
    check_conforming_3(S, res, res == 32);
  }
}

// Two crossings on one edge of a grid face are joined by a chord bent into the face. A chord of
// another pair that leaves the same edge at a shallow angle passes close beside them, and a bend
// as deep as a quarter of the way to the face's centre crossed it: the surface crossed itself
// there (before the bends were kept clear: 16 of 30 of the meshes' spread, parallel and random
// sets at resolutions 48 and 96, the hand cut by 7 random planes with seed 1 at 32 among them).
// Each loop of the zero set on a piece's faces is meshed on its own. With 60 random planes the
// femur has a piece whose two loops pass a hundredth of a spacing apart on one grid face: one a
// fan, the other two triangles, and they crossed (seed 2: 4 pairs of triangles). A loop whose
// triangles cross another's now takes another way (the other diagonal, or a fan around another
// point), the first that crosses no other.
TEST_CASE("conforming_extraction_3: the loops of one piece do not cross each other" * doctest::skip(sanitized)) {
  const TriangleMesh femur = read_mesh(std::string(XSR_DATA_DIR) + "/meshes/femur.off");
  Box<3> box;
  for (int i = 0; i < femur.V.rows(); ++i) box.extend(femur.V.row(i).transpose());
  check_conforming_3(slice_mesh(femur, random_planes<3>(box, 60, 2)), 96);
}

TEST_CASE("conforming_extraction_3: bent chords keep the surface from crossing itself") {
  for (const std::string name : {"hand", "bunny00", "elephant"}) {
    const TriangleMesh mesh = read_mesh(std::string(XSR_DATA_DIR) + "/meshes/" + name + ".off");
    Box<3> box;
    for (int i = 0; i < mesh.V.rows(); ++i) box.extend(mesh.V.row(i).transpose());
    for (unsigned seed : {1u, 2u, 3u}) {
      CAPTURE(name);
      CAPTURE(seed);
      check_conforming_3(slice_mesh(mesh, random_planes<3>(box, 7, seed)), 32);
    }
  }
}
