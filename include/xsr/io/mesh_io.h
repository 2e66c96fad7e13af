// Triangle mesh files through CGAL's mesh I/O: .off .obj .ply .stl, chosen by extension
// (case-insensitive).
#pragma once
#include <string>
#include "xsr/core/error.h"
#include "xsr/core/types.h"
#include "xsr/options.h"

namespace xsr {

// Reads a polygon mesh file into a TriangleMesh (V #V by 3, F #F by 3, N #V by 3 vertex normals
// when the file carries them, else empty). Polygons with more than three corners are
// triangulated. Files that are not a clean polygon mesh (non-manifold, STL soups) are read as a
// polygon soup, so the vertex/face lists are kept as written.
// Throws InputError when the file is missing or unreadable, has an unknown extension, holds no
// triangle, has a face of fewer than three vertices, a non-finite coordinate or a face index out
// of range, or announces more than it holds (check_mesh_counts: OFF and PLY counts; binary OFF is
// refused).
TriangleMesh read_mesh(const std::string& path);

// Writes m by the extension of path (.off .obj .ply .stl; ASCII, 17 digits so a round trip is
// exact up to decimal conversion). When m.N has one row per vertex it is written as vertex
// normals where the format holds them: NOFF for .off, "vn" for .obj, nx ny nz for .ply; .stl
// stores face normals only (computed by CGAL from the triangles).
// Throws InputError for an unknown extension or an F index out of range, std::runtime_error
// when the file cannot be written. A non-manifold mesh is written as a soup, without normals
// (a warning says so).
void write_mesh(const std::string& path, const Eigen::MatrixXd& V, const Eigen::MatrixXi& F,
                const Eigen::MatrixXd& N = Eigen::MatrixXd(), const WarningCallback& warn = print_warning);
void write_mesh(const std::string& path, const TriangleMesh& m, const WarningCallback& warn = print_warning);

}  // namespace xsr
