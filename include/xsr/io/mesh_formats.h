// OFF and PLY, read by xsr itself (read_mesh calls these) where CGAL's readers trusted their
// input: a header or a face that claimed billions of items made them reserve gigabytes or loop
// for minutes on a file of a few bytes, vertex lines shorter than the header's variant or PLY
// properties of other types than expected read memory out of bounds, and binary OFF faces were
// misread.
#pragma once
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace xsr {

struct PolygonSoup {
  std::vector<std::array<double, 3>> points;          // #V
  std::vector<std::vector<std::size_t>> polygons;     // indices into points, in the file's order
  std::vector<std::array<double, 3>> normals;         // #V (nx, ny, nz) when the file has them, else empty
};

// An ASCII OFF file (`text`, the whole file; [ST][C][N]OFF): a header with the vertex, face and
// edge counts, then one vertex per line (x y z, then nx ny nz for NOFF; what follows is read
// past) and one face per line (its corner count, the indices, then what follows is read past);
// '#' starts a comment. Throws InputError naming the place for binary, homogeneous or
// n-dimensional OFF, a negative count, a file that ends before what its header announces, a line
// with a token that is not a finite number or with fewer numbers than it needs, and an index out
// of range.
PolygonSoup read_off(const std::string& path, const std::string& text);

// A PLY file (ASCII, binary little or big endian): the `vertex` element's x, y, z (and nx, ny,
// nz) of any numeric type, the `face` element's list `vertex_indices` (or `vertex_index`) of an
// integer type; other elements and properties are read past. Throws InputError naming the place
// for a malformed header, a count or list length beyond what the rest of the file holds, a value
// that is not of its property's type, a missing vertex or face element or property, and an index
// out of range.
PolygonSoup read_ply(const std::string& path, const std::string& text);

}  // namespace xsr
