// Fixed-size Eigen types shared by every stage; D is 2 (lines, polygons) or 3 (planes, meshes).
#pragma once
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace xsr {

// The largest coordinate magnitude xsr accepts in any input (sections, domains, planes, meshes,
// WKT shapes): products of a few coordinates stay far from overflow, and Boost.Geometry's WKT
// validity check stays exact. Larger inputs are refused (rescale them).
constexpr double max_coordinate = 1e15;

template <int D> using Vec = Eigen::Matrix<double, D, 1>;
template <int D> using Hyperplane = Eigen::Hyperplane<double, D>;
template <int D> using Box = Eigen::AlignedBox<double, D>;
// #P by D point lists (contours, polylines).
template <int D> using Points = Eigen::Matrix<double, Eigen::Dynamic, D, (D == 1 ? Eigen::ColMajor : Eigen::RowMajor)>;

// A closed triangle mesh: V is #V by 3, F is #F by 3 (counter-clockwise seen from outside),
// N is #V by 3 unit vertex normals or empty.
struct TriangleMesh {
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> V;
  Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor> F;
  Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor> N;
};

}  // namespace xsr
