// Partition of the domain box into convex cells by cutting hyperplanes (docs/method.md).
// The box's 2·D sides and the cutting hyperplanes are treated alike; cells are the non-empty
// sign vectors of the arrangement. Vertices are shared between cells by identity (global ids):
// a vertex is classified once against each hyperplane, and the point where an edge crosses a
// hyperplane is created once for that edge, so neighbouring cells can never disagree.
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>
#include "xsr/core/types.h"
#include "xsr/options.h"

namespace xsr {

template <int D>
struct Partition {
  // A (D-1)-dimensional face of a cell on hyperplane `plane`. D = 3: a convex polygon, vertices
  // counter-clockwise seen from outside the cell. D = 2: an edge vertices[0] -> vertices[1] with
  // the cell on its left.
  struct Face {
    int plane = -1;
    std::vector<int> vertices;
  };
  struct Cell {
    std::vector<Face> faces;
    // The cell's side of each cutting hyperplane, packed as in `keys`: bit k set, the side its
    // normal points to (sign(k) = +1), clear, the other (-1).
    std::vector<std::uint64_t> key;
    int sign(int cut) const { return (key[std::size_t(cut / 64)] >> (cut % 64)) & 1 ? 1 : -1; }
  };

  Box<D> domain;
  double tolerance = 1e-9;                      // Options::partition_tolerance
  // Hyperplanes 0 .. 2D-1 are the box sides (2a: x_a = min, 2a+1: x_a = max, outward normals);
  // hyperplane 2D + k is cutting hyperplane k.
  std::vector<Hyperplane<D>> hyperplanes;
  std::vector<Vec<D>> vertices;                 // arrangement vertices
  std::vector<std::vector<int>> vertex_planes;  // sorted ids of the hyperplanes through each vertex
  std::vector<Cell> cells;

  static constexpr int first_cut = 2 * D;
  int cut_count() const { return int(hyperplanes.size()) - first_cut; }
  bool is_cut(int plane) const { return plane >= first_cut; }
  double tolerance_length() const;              // tolerance in world units

  // The cell containing x, found from x's signs against the cutting hyperplanes (x on a
  // hyperplane counts as on its positive side); the nearest cell if rounding left x outside all.
  int locate(const Vec<D>& x) const;
  // Cell index by sign vector (packed bits, key_words() words), -1 if no such cell.
  int find(const std::vector<std::uint64_t>& key) const;
  int find(const std::uint64_t* key) const;
  std::vector<std::uint64_t> key_of(const Vec<D>& x) const;
  int key_words() const { return (cut_count() + 63) / 64; }

  // Volume (D = 3) or area (D = 2) of a cell.
  double cell_measure(int cell) const;
  // The cell's vertex ids (each once).
  std::vector<int> cell_vertices(int cell) const;

  // filled by partition_domain: every cell's sign vector, key_words() words per row, rows sorted
  // (one flat array: locating a point reads no pointer), and the cell of each row
  std::vector<std::uint64_t> keys;
  std::vector<int> key_cells;
};

// Uses options.partition_tolerance and refuses more than options.max_cells cells (InputError).
template <int D>
Partition<D> partition_domain(const Box<D>& domain, const std::vector<Hyperplane<D>>& cuts,
                              const Options& options = {});

// Sorted lists of hyperplane ids (Partition::vertex_planes): the ids in both, and adding one.
std::vector<int> common_planes(const std::vector<int>& a, const std::vector<int>& b);
void add_plane(std::vector<int>& planes, int plane);

}  // namespace xsr
