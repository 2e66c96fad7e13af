#include "xsr/eval/shapes_2.h"

#include <doctest/doctest.h>

#include <cmath>
#include <filesystem>
#include <vector>

#include "xsr/core/error.h"
#include "xsr/io/mesh_io.h"

namespace {

// An axis box mesh [0,sx]×[0,sy]×[0,sz], 12 outward triangles.
xsr::TriangleMesh box_mesh(double sx, double sy, double sz) {
  xsr::TriangleMesh m;
  m.V.resize(8, 3);
  for (int i = 0; i < 8; ++i) m.V.row(i) << (i & 1) * sx, ((i >> 1) & 1) * sy, ((i >> 2) & 1) * sz;
  m.F.resize(12, 3);
  m.F << 0, 2, 1, 1, 2, 3, 4, 5, 6, 5, 7, 6, 0, 1, 4, 1, 5, 4, 2, 6, 3, 3, 6, 7, 0, 4, 2, 2, 4, 6, 1, 3, 5, 3, 7, 5;
  return m;
}

// The meshes of Debian's libcgal-demo, unpacked by `make test` into the build tree.
std::string find_mesh(const std::string& name) { return std::string(XSR_DATA_DIR) + "/meshes/" + name; }

// Area covered by the projected triangles, counted on an n by n raster of cell centres: an
// estimate of the silhouette's area that shares no code with the polygon union.
double raster_area(const xsr::TriangleMesh& m, int ax, int ay, int n) {
  const double x0 = m.V.col(ax).minCoeff(), x1 = m.V.col(ax).maxCoeff();
  const double y0 = m.V.col(ay).minCoeff(), y1 = m.V.col(ay).maxCoeff();
  const double hx = (x1 - x0) / n, hy = (y1 - y0) / n;
  std::vector<char> hit(std::size_t(n) * std::size_t(n), 0);
  for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
    Eigen::Vector2d q[3];
    for (int k = 0; k < 3; ++k) q[k] = Eigen::Vector2d(m.V(m.F(f, k), ax), m.V(m.F(f, k), ay));
    auto cross = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); };
    const double area2 = cross(q[1] - q[0], q[2] - q[0]);
    if (area2 == 0) continue;
    const int i0 = std::max(0, int((std::min({q[0].x(), q[1].x(), q[2].x()}) - x0) / hx) - 1);
    const int i1 = std::min(n - 1, int((std::max({q[0].x(), q[1].x(), q[2].x()}) - x0) / hx) + 1);
    const int j0 = std::max(0, int((std::min({q[0].y(), q[1].y(), q[2].y()}) - y0) / hy) - 1);
    const int j1 = std::min(n - 1, int((std::max({q[0].y(), q[1].y(), q[2].y()}) - y0) / hy) + 1);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const Eigen::Vector2d p(x0 + (i + 0.5) * hx, y0 + (j + 0.5) * hy);
        const double a = cross(q[1] - q[0], p - q[0]) / area2, b = cross(q[2] - q[1], p - q[1]) / area2,
                     c = cross(q[0] - q[2], p - q[2]) / area2;
        if (a >= 0 && b >= 0 && c >= 0) hit[std::size_t(i) * std::size_t(n) + std::size_t(j)] = 1;
      }
  }
  double count = 0;
  for (char h : hit) count += h;
  return count * hx * hy;
}

}  // namespace

TEST_CASE("triangle_shape: a valid, counter-clockwise, scalene triangle") {
  const auto t = xsr::triangle_shape();
  CHECK(xsr::bg::is_valid(t));
  REQUIRE(t.size() == 1);
  REQUIRE(t[0].outer().size() == 4);
  CHECK(xsr::bg::area(t) > 0);  // positive area in a counter-clockwise model: the ring's order is right
  const auto& r = t[0].outer();
  const double a = xsr::bg::distance(r[0], r[1]), b = xsr::bg::distance(r[1], r[2]), c = xsr::bg::distance(r[2], r[0]);
  CHECK(std::abs(a - b) > 0.05);
  CHECK(std::abs(b - c) > 0.05);
  CHECK(std::abs(c - a) > 0.05);
}

TEST_CASE("flower_shape: valid, the analytic area, one bulge per petal") {
  for (int petals : {3, 6, 8}) {
    CAPTURE(petals);
    const int samples = 720;
    const auto f = xsr::flower_shape(petals, samples);
    CHECK(xsr::bg::is_valid(f));
    // ∫ r²/2 dθ for r = r0 + a cos(kθ) is π (r0² + a²/2); read r0 and a off the shape itself.
    const auto& ring = f[0].outer();
    std::vector<double> r;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) r.push_back(std::hypot(ring[i].x(), ring[i].y()));
    REQUIRE(int(r.size()) == samples);
    const double rmax = *std::max_element(r.begin(), r.end()), rmin = *std::min_element(r.begin(), r.end());
    const double r0 = (rmax + rmin) / 2, a = (rmax - rmin) / 2;
    CHECK(a > 0.1);
    CHECK(xsr::bg::area(f) == doctest::Approx(M_PI * (r0 * r0 + a * a / 2)).epsilon(1e-3));
    int maxima = 0;
    for (int i = 0; i < samples; ++i)
      maxima += r[std::size_t(i)] > r[std::size_t((i + samples - 1) % samples)] && r[std::size_t(i)] >= r[std::size_t((i + 1) % samples)];
    CHECK(maxima == petals);
    // Centred at the origin: the ring's centroid is there.
    xsr::Point2 c;
    xsr::bg::centroid(f, c);
    CHECK(std::hypot(c.x(), c.y()) < 1e-9);
  }
  CHECK_THROWS_AS(xsr::flower_shape(0), xsr::InputError);
  CHECK_THROWS_AS(xsr::flower_shape(5, 2), xsr::InputError);
}

TEST_CASE("mesh_silhouette: a box projects to the rectangle of the two kept axes") {
  const auto m = box_mesh(1, 2, 3);
  const auto x = xsr::mesh_silhouette(m, 0), y = xsr::mesh_silhouette(m, 1), z = xsr::mesh_silhouette(m, 2);
  for (const auto* s : {&x, &y, &z}) {
    CHECK(xsr::bg::is_valid(*s));
    CHECK(s->size() == 1);
    CHECK((*s)[0].inners().empty());
  }
  CHECK(xsr::bg::area(x) == doctest::Approx(6.0));  // (y, z)
  CHECK(xsr::bg::area(y) == doctest::Approx(3.0));  // (z, x)
  CHECK(xsr::bg::area(z) == doctest::Approx(2.0));  // (x, y)
  xsr::bg::model::box<xsr::Point2> bx;
  xsr::bg::envelope(x, bx);
  CHECK(bx.max_corner().x() == doctest::Approx(2.0));  // axis 0 keeps y as the first coordinate
  CHECK(bx.max_corner().y() == doctest::Approx(3.0));
  CHECK_THROWS_AS(xsr::mesh_silhouette(m, 3), xsr::InputError);
}

TEST_CASE("mesh_silhouette: a torus seen along its axis is a ring with one hole") {
  // Torus R = 2, r = 0.5 around z, built inline: the silhouette is the annulus 1.5 < ρ < 2.5.
  const int nu = 96, nv = 24;
  xsr::TriangleMesh m;
  m.V.resize(nu * nv, 3);
  m.F.resize(2 * nu * nv, 3);
  for (int i = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      const double u = 2 * M_PI * i / nu, w = 2 * M_PI * j / nv;
      m.V.row(i * nv + j) << (2 + 0.5 * std::cos(w)) * std::cos(u), (2 + 0.5 * std::cos(w)) * std::sin(u), 0.5 * std::sin(w);
    }
  auto id = [&](int i, int j) { return ((i + nu) % nu) * nv + (j + nv) % nv; };
  for (int i = 0, k = 0; i < nu; ++i)
    for (int j = 0; j < nv; ++j) {
      m.F.row(k++) << id(i, j), id(i + 1, j), id(i + 1, j + 1);
      m.F.row(k++) << id(i, j), id(i + 1, j + 1), id(i, j + 1);
    }
  const auto s = xsr::mesh_silhouette(m, 2);
  CHECK(xsr::bg::is_valid(s));
  REQUIRE(s.size() == 1);
  CHECK(s[0].inners().size() == 1);
  // Polygonal annulus: between the inscribed and circumscribed values for nu sides.
  const double exact = M_PI * (2.5 * 2.5 - 1.5 * 1.5);
  CHECK(xsr::bg::area(s) == doctest::Approx(exact).epsilon(0.01));
}

TEST_CASE("mesh_silhouette: the thesis's hand and rabbit are valid with the area of their projected triangles") {
  const std::pair<const char*, int> cases[] = {{"hand.off", 0}, {"bunny00.off", 2}};
  for (const auto& [name, axis] : cases) {
    CAPTURE(name);
    const std::string path = find_mesh(name);
    REQUIRE(std::filesystem::exists(path));
    const auto m = xsr::read_mesh(path);
    const auto s = xsr::mesh_silhouette(m, axis);
    CHECK(xsr::bg::is_valid(s));
    CHECK(!s.empty());
    const double raster = raster_area(m, (axis + 1) % 3, (axis + 2) % 3, 400);
    CHECK(xsr::bg::area(s) == doctest::Approx(raster).epsilon(0.01));
  }
}
