// Reconstructs two materials at once from sections built in code: a ball of radius 0.5
// (label 2) inside a shell of outer radius 1 (label 1), cut by five parallel planes and one
// oblique plane. Each plane's contours carry their labels; the result holds one closed mesh per
// label, and the two share the core's surface exactly.
//   sphere_in_shell [RESOLUTION] [OUTPUT_PREFIX]
// Prints each label's triangle count and volume (the shell's is 4/3 pi 0.875 = 3.67, the
// core's 4/3 pi 0.125 = 0.52) and writes PREFIX_label<K>.off when a prefix is given.
// Uses only <xsr/xsr.h>: copy it as the start of your own program.
#include <xsr/xsr.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>

namespace {

// The circle where the plane (origin o, unit normal n) cuts the sphere of radius r about the
// origin, as a closed polygon of 64 points (#P by 3); empty when it misses.
xsr::Points<3> circle(const xsr::Vec<3>& o, const xsr::Vec<3>& n, double r) {
  const double d = n.dot(o), rho2 = r * r - d * d;
  if (rho2 <= 0) return {};
  const xsr::Vec<3> u = n.unitOrthogonal(), v = n.cross(u), c = d * n;
  xsr::Points<3> P(64, 3);
  for (int i = 0; i < 64; ++i) {
    const double t = 2 * std::acos(-1.0) * i / 64;
    P.row(i) = (c + std::sqrt(rho2) * (std::cos(t) * u + std::sin(t) * v)).transpose();
  }
  return P;
}

// A mesh's volume (outward triangles): the divergence theorem.
double volume(const Eigen::MatrixXd& V, const Eigen::MatrixXi& F) {
  double sum = 0;
  for (int f = 0; f < F.rows(); ++f) {
    const Eigen::Vector3d a = V.row(F(f, 0)), b = V.row(F(f, 1)), c = V.row(F(f, 2));
    sum += a.dot(b.cross(c)) / 6.0;
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  xsr::Sections<3> sections;
  std::vector<std::pair<xsr::Vec<3>, xsr::Vec<3>>> planes;
  for (double z : {-0.7, -0.35, 0.0, 0.35, 0.7}) planes.push_back({xsr::Vec<3>(0, 0, z), xsr::Vec<3>::UnitZ()});
  planes.push_back({xsr::Vec<3>(0.1, 0, 0), xsr::Vec<3>(1, 0.2, 0.1).normalized()});
  for (const auto& [o, n] : planes) {
    xsr::Section<3> s;
    s.origin = o;
    s.normal = n;
    for (const auto& [radius, label] : {std::pair<double, int>{1.0, 1}, {0.5, 2}}) {
      const xsr::Points<3> c = circle(o, n, radius);
      if (c.rows() == 0) continue;
      s.contours.push_back(c);   // inside the shell's contour, the core's: the innermost gives the label
      s.labels.push_back(label);
    }
    sections.sections.push_back(s);
  }
  xsr::Options options;
  options.resolution = argc > 1 ? std::atoi(argv[1]) : 64;
  try {
    const xsr::Result<3> result = xsr::reconstruct(sections, options);
    for (const auto& m : result.materials) {
      std::cout << "label " << m.label << ": " << m.F.rows() << " triangles, volume " << volume(m.V, m.F) << "\n";
      if (argc > 2) xsr::write_mesh(std::string(argv[2]) + "_label" + std::to_string(m.label) + ".off", m.V, m.F, m.N);
    }
    for (const std::string& w : result.warnings) std::cerr << "warning: " << w << "\n";
  } catch (const xsr::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
