// CGAL's Surface_mesh from a TriangleMesh, for the compiled parts that use CGAL on meshes
// (slicing, metrics). Include it only from .cpp files: it pulls in CGAL.
#pragma once
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Surface_mesh.h>

#include <string>
#include "xsr/core/types.h"

namespace xsr {

using SurfaceKernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using SurfaceMesh = CGAL::Surface_mesh<SurfaceKernel::Point_3>;

// InputError (where: "<what> face F") for a vertex index out of range, or a face that
// Surface_mesh refuses (non-manifold or inconsistently oriented).
SurfaceMesh to_surface_mesh(const TriangleMesh& m, const std::string& what = "mesh");

}  // namespace xsr
