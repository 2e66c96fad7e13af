// A regular grid of samples over a box: `resolution` samples along the longest side, the same
// spacing on every axis (docs/method.md), stored sparsely in blocks of 8^D samples.
//
// Sparse sampling (docs/performance.md) evaluates the field only near its zero set. A block
// that holds evaluated samples is stored (8^D doubles, x fastest inside the block); every other
// block stores nothing and all its samples have the block's sign. Inside a stored block, a
// sample the sampler proved to lie on one side without evaluating it holds +inf (inside) or
// -inf (outside). So value() is defined everywhere: a number near the zero set, ±inf away from
// it, NaN where the interpolant has no value. Dense sampling stores every block.
#pragma once
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>
#include "xsr/core/types.h"

namespace xsr {

template <int D>
struct Grid {
  using Index = Eigen::Matrix<int, D, 1>;
  static constexpr int block_side = 8;                                   // samples per block side
  static constexpr int block_samples = D == 2 ? 64 : 512;                // samples per block

  Vec<D> origin = Vec<D>::Zero();   // position of sample (0, ..., 0)
  double spacing = 1.0;
  Index size = Index::Ones();       // samples per axis
  std::vector<std::int32_t> slot;   // per block (x fastest): its first sample in `values` / block_samples, or -1
  std::vector<std::int8_t> sign;    // per block that is not stored: +1 inside, -1 outside
  std::vector<double> values;       // the stored blocks' samples

  std::int64_t count() const {
    std::int64_t n = 1;
    for (int a = 0; a < D; ++a) n *= size[a];
    return n;
  }
  // Samples, x fastest over the whole grid: the identity of a sample.
  std::int64_t index(const Index& ijk) const {
    std::int64_t i = 0;
    for (int a = D - 1; a >= 0; --a) i = i * size[a] + ijk[a];
    return i;
  }
  Index coords(std::int64_t i) const {
    Index ijk;
    for (int a = 0; a < D; ++a) { ijk[a] = int(i % size[a]); i /= size[a]; }
    return ijk;
  }
  Vec<D> point(const Index& ijk) const { return origin + spacing * ijk.template cast<double>(); }
  Vec<D> point(std::int64_t i) const { return point(coords(i)); }

  // Blocks per axis, and the block of a sample.
  Index blocks() const {
    Index b;
    for (int a = 0; a < D; ++a) b[a] = (size[a] + block_side - 1) / block_side;
    return b;
  }
  std::int64_t block_count() const { return std::int64_t(blocks().prod()); }
  std::int64_t block_of(const Index& ijk) const {
    const Index nb = blocks();
    std::int64_t b = 0;
    for (int a = D - 1; a >= 0; --a) b = b * nb[a] + ijk[a] / block_side;
    return b;
  }
  static int local(const Index& ijk) {
    int l = 0;
    for (int a = D - 1; a >= 0; --a) l = l * block_side + ijk[a] % block_side;
    return l;
  }

  // Every block not stored and outside: the state before sampling.
  void clear() {
    slot.assign(std::size_t(block_count()), -1);
    sign.assign(slot.size(), -1);
    values.clear();
  }
  // Every block stored, every sample `fill` (dense sampling; tests that write samples).
  void store_all(double fill = 0.0) {
    clear();
    for (std::size_t b = 0; b < slot.size(); ++b) slot[b] = std::int32_t(b);
    values.assign(slot.size() * block_samples, fill);
  }
  bool valid() const { return std::int64_t(slot.size()) == block_count() && sign.size() == slot.size(); }
  std::int64_t stored_blocks() const { return std::int64_t(values.size() / block_samples); }

  // The sample's value: a number, ±inf (its side only) or NaN.
  double value(const Index& ijk) const {
    const std::int64_t b = block_of(ijk);
    const std::int32_t s = slot[std::size_t(b)];
    if (s < 0) return sign[std::size_t(b)] * std::numeric_limits<double>::infinity();
    return values[std::size_t(s) * block_samples + std::size_t(local(ijk))];
  }
  double value(std::int64_t i) const { return value(coords(i)); }
  // Stores the sample's block if needed (its samples take the block's sign), then sets it.
  void set(const Index& ijk, double v) { values[std::size_t(store(block_of(ijk))) * block_samples + local(ijk)] = v; }
  void set(std::int64_t i, double v) { set(coords(i), v); }
  // Stores block b (if not yet) and returns its slot.
  std::int32_t store(std::int64_t b) {
    std::int32_t& s = slot[std::size_t(b)];
    if (s < 0) {
      if (values.size() / block_samples >= std::size_t(std::numeric_limits<std::int32_t>::max()))
        throw std::length_error("grid: too many stored blocks");
      s = std::int32_t(values.size() / block_samples);
      values.resize(values.size() + block_samples, sign[std::size_t(b)] * std::numeric_limits<double>::infinity());
    }
    return s;
  }
  // All samples, x fastest (count() doubles).
  std::vector<double> dense() const {
    std::vector<double> out(static_cast<std::size_t>(count()));
    for (std::int64_t i = 0; i < count(); ++i) out[std::size_t(i)] = value(i);
    return out;
  }
};

// The grid over `box` with `resolution` samples along its longest side (resolution >= 2);
// the samples span the box, centred on it. Nothing is stored: every sample is outside.
template <int D>
Grid<D> make_grid(const Box<D>& box, int resolution) {
  Grid<D> g;
  const Vec<D> sz = box.sizes();
  g.spacing = sz.maxCoeff() / double(resolution - 1);
  for (int a = 0; a < D; ++a) g.size[a] = std::max(2, int(std::floor(sz[a] / g.spacing + 1e-9)) + 1);
  const Vec<D> span = g.spacing * (g.size.template cast<double>() - Vec<D>::Ones());
  g.origin = box.center() - 0.5 * span;
  g.clear();
  return g;
}

}  // namespace xsr
