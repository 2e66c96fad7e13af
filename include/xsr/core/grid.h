// A regular grid of samples over a box: `resolution` samples along the longest side, the same
// spacing on every axis (docs/method.md). Values are stored with x varying fastest.
#pragma once
#include <cstdint>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

template <int D>
struct Grid {
  Vec<D> origin = Vec<D>::Zero();                     // position of sample (0, ..., 0)
  double spacing = 1.0;
  Eigen::Matrix<int, D, 1> size = Eigen::Matrix<int, D, 1>::Ones();  // samples per axis
  std::vector<double> values;                         // size.prod() samples, x fastest

  std::int64_t count() const {
    std::int64_t n = 1;
    for (int a = 0; a < D; ++a) n *= size[a];
    return n;
  }
  std::int64_t index(const Eigen::Matrix<int, D, 1>& ijk) const {
    std::int64_t i = 0;
    for (int a = D - 1; a >= 0; --a) i = i * size[a] + ijk[a];
    return i;
  }
  Eigen::Matrix<int, D, 1> coords(std::int64_t i) const {
    Eigen::Matrix<int, D, 1> ijk;
    for (int a = 0; a < D; ++a) { ijk[a] = int(i % size[a]); i /= size[a]; }
    return ijk;
  }
  Vec<D> point(const Eigen::Matrix<int, D, 1>& ijk) const { return origin + spacing * ijk.template cast<double>(); }
  Vec<D> point(std::int64_t i) const { return point(coords(i)); }
  double& operator()(const Eigen::Matrix<int, D, 1>& ijk) { return values[index(ijk)]; }
  double operator()(const Eigen::Matrix<int, D, 1>& ijk) const { return values[index(ijk)]; }
};

// The grid over `box` with `resolution` samples along its longest side (resolution >= 2);
// the samples span the box, centred on it. Values are left empty.
template <int D>
Grid<D> make_grid(const Box<D>& box, int resolution) {
  Grid<D> g;
  const Vec<D> sz = box.sizes();
  g.spacing = sz.maxCoeff() / double(resolution - 1);
  for (int a = 0; a < D; ++a) g.size[a] = std::max(2, int(std::floor(sz[a] / g.spacing + 1e-9)) + 1);
  const Vec<D> span = g.spacing * (g.size.template cast<double>() - Vec<D>::Ones());
  g.origin = box.center() - 0.5 * span;
  return g;
}

}  // namespace xsr
