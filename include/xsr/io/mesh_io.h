// Triangle mesh files: .off .obj .ply .stl, chosen by extension (case-insensitive). OFF and PLY
// are read by xsr's own readers (mesh_formats.h), OBJ and STL by CGAL's polygon-soup reader;
// every format is written by CGAL.
#pragma once
#include <string>
#include "xsr/core/error.h"
#include "xsr/core/types.h"
#include "xsr/options.h"

namespace xsr {

// Reads a polygon mesh file into a TriangleMesh (V #V by 3, F #F by 3, N #V by 3 vertex normals
// when the file carries them, else empty). Every file is read as a polygon soup, so the vertex
// and face lists are kept as written whatever the topology (non-manifold meshes, STL soups);
// polygons with more than three corners are triangulated.
// Throws InputError when the file is missing or unreadable, has an unknown extension, holds no
// triangle, has a face of fewer than three vertices, a polygon with two corners at one point or
// one that cannot be triangulated, a non-finite coordinate or one beyond 1e15, a face index out
// of range, or (OFF, PLY) announces more than it holds; binary OFF is refused.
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
