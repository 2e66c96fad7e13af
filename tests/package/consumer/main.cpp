// Built against the installed package: reconstructs a sphere of radius 1 from three orthogonal
// circles, writes it, reads it back and checks its volume. Exit status 0 when all hold.
#include <xsr/xsr.h>

#include <cmath>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 2) return 2;
  const double pi = std::acos(-1.0);
  xsr::Sections<3> sections;
  for (int axis = 0; axis < 3; ++axis) {
    xsr::Section<3> s;
    s.origin = xsr::Vec<3>::Zero();
    s.normal = xsr::Vec<3>::Unit(axis);
    const xsr::Vec<3> u = xsr::Vec<3>::Unit((axis + 1) % 3), v = xsr::Vec<3>::Unit((axis + 2) % 3);
    xsr::Points<3> circle(48, 3);
    for (int i = 0; i < 48; ++i) {
      const double t = 2 * pi * i / 48;
      circle.row(i) = (std::cos(t) * u + std::sin(t) * v).transpose();
    }
    s.contours.push_back(circle);
    sections.sections.push_back(s);
  }
  xsr::Options options;
  options.resolution = 32;
  const xsr::Result<3> r = xsr::reconstruct(sections, options);
  xsr::write_mesh(argv[1], r.V, r.F);
  const xsr::TriangleMesh back = xsr::read_mesh(argv[1]);

  // The one check that needs nothing but the arrays: the enclosed volume (divergence theorem);
  // the test suite checks closedness and orientation.
  double volume = 0;
  for (int f = 0; f < r.F.rows(); ++f) {
    const Eigen::Vector3d a = r.V.row(r.F(f, 0)), b = r.V.row(r.F(f, 1)), c = r.V.row(r.F(f, 2));
    volume += a.dot(b.cross(c)) / 6;
  }
  // Three circles bound no more than the sphere and no less than their octahedral hull.
  const double sphere = 4.0 / 3.0 * pi;
  const bool plausible = volume > 0.4 * sphere && volume < 1.1 * sphere;
  std::cout << r.V.rows() << " vertices, " << r.F.rows() << " triangles, volume " << volume << " (sphere " << sphere
            << "), read back " << back.F.rows() << " triangles\n";
  return plausible && back.F.rows() == r.F.rows() ? 0 : 1;
}
