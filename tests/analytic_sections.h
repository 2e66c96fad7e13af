// Sections of analytic shapes for the tests: exact circles of a sphere, intervals of a disc.
#pragma once
#include <cmath>
#include <random>
#include "xsr/sections/sections.h"

namespace xsr::test {

// A section with no contours on the plane through o with normal n (normalised): cut a mesh
// with it (slice_mesh) or fill it.
inline Section<3> plane_through(const Vec<3>& o, const Vec<3>& n) {
  Section<3> s;
  s.origin = o;
  s.normal = n.normalized();
  return s;
}

// The contour of the sphere (centre c, radius r) on the plane (origin o, unit normal n), as a
// polygon of m points; empty when the plane misses it.
inline Section<3> sphere_section(const Vec<3>& c, double r, const Vec<3>& o, Vec<3> n, int m = 64) {
  n.normalize();
  Section<3> s;
  s.origin = o;
  s.normal = n;
  const double d = n.dot(c - o);
  if (std::abs(d) >= r) return s;
  const Vec<3> centre = c - d * n;
  const double rho = std::sqrt(r * r - d * d);
  const int a = std::abs(n.x()) < 0.6 ? 0 : 1;
  const Vec<3> u = n.cross(Vec<3>::Unit(a)).normalized(), v = n.cross(u);
  Points<3> P(m, 3);
  for (int i = 0; i < m; ++i) {
    const double t = 2 * M_PI * i / m;
    P.row(i) = (centre + rho * (std::cos(t) * u + std::sin(t) * v)).transpose();
  }
  s.contours.push_back(P);
  return s;
}

// The interval of the disc (centre c, radius r) on the line (origin o, unit normal n).
inline Section<2> disc_section(const Vec<2>& c, double r, const Vec<2>& o, Vec<2> n) {
  n.normalize();
  Section<2> s;
  s.origin = o;
  s.normal = n;
  const double d = n.dot(c - o);
  if (std::abs(d) >= r) return s;
  const Vec<2> foot = c - d * n, dir(-n.y(), n.x());
  const double half = std::sqrt(r * r - d * d);
  Points<2> P(2, 2);
  P.row(0) = (foot - half * dir).transpose();
  P.row(1) = (foot + half * dir).transpose();
  s.contours.push_back(P);
  return s;
}

template <int D>
std::vector<Hyperplane<D>> random_hyperplanes(int k, unsigned seed, double spread = 0.5) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(-spread, spread);
  std::vector<Hyperplane<D>> H;
  for (int i = 0; i < k; ++i) {
    Vec<D> n, o;
    for (int a = 0; a < D; ++a) { n[a] = g(rng); o[a] = u(rng); }
    H.push_back(Hyperplane<D>(n.normalized(), o));
  }
  return H;
}

}  // namespace xsr::test
