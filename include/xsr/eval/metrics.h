// Evaluation metrics of a reconstruction (docs/metrics.md, thesis §6): the same definitions in the
// benchmark, the tests and `xsr eval`.
#pragma once
#include <limits>
#include "xsr/core/error.h"
#include "xsr/core/geometry_2.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"
#include "xsr/core/types.h"

namespace xsr {

struct Metrics2 {
  double sym_diff = std::numeric_limits<double>::quiet_NaN();       // ΔÂ = area(A Δ R) / area(A)
  double hausdorff = std::numeric_limits<double>::quiet_NaN();      // d̂_H: boundaries' Hausdorff / diagonal of A's box
  double section_error = std::numeric_limits<double>::quiet_NaN();  // world units; NaN unless asked (section_error_2)
};

// ΔÂ and d̂_H of a reconstruction R against the reference A. The Hausdorff distance is the
// discrete one between both boundaries densified to a step of 1e-3 of A's diagonal (so it is
// exact up to half a step), taken both ways. An empty R gives ΔÂ = 1 and d̂_H = +inf.
// InputError if A has zero area.
Metrics2 metrics_2(const MultiPolygon2& reference, const MultiPolygon2& reconstruction);

// How far R ∩ line is from the input intervals, max over the lines of s (world units).
// Per line: R ∩ line is clipped to the line's chord through the domain (s.domain, else
// default_domain(s)); the error is the Hausdorff distance between the ends of those intervals
// and the ends of the input intervals (as points on the line). Our choice where one side has
// no interval and the other has some: the largest distance from those ends to the nearer end of
// the chord, i.e. as if the missing side's boundary lay on the domain's boundary (finite, and
// large exactly when the spurious or missing part reaches deep into the domain). 0 where both
// sides are empty.
double section_error_2(const MultiPolygon2& reconstruction, const Sections<2>& s);

struct Metrics3 {
  double volume_ratio = std::numeric_limits<double>::quiet_NaN();   // V̂ = V_R / V_O
  double area_ratio = std::numeric_limits<double>::quiet_NaN();     // Â = A_R / A_O
  double hausdorff = std::numeric_limits<double>::quiet_NaN();      // d̂_H: symmetric Hausdorff / diagonal of O's box
  double normal_angle = std::numeric_limits<double>::quiet_NaN();   // degrees: mean angle between R's and O's normals
  double normal_consistency = std::numeric_limits<double>::quiet_NaN();  // the mean cosine of that angle
  double section_error = std::numeric_limits<double>::quiet_NaN();  // world units; NaN unless asked (section_error_3)
};

// V̂, Â and d̂_H of a reconstruction R (V #V by 3, F #F by 3) against the reference O.
// Volumes and areas through CGAL PMP (a mesh that is not closed has volume_ratio NaN and a
// warning). d̂_H through PMP::approximate_symmetric_Hausdorff_distance (sequential), sampling
// each mesh with about one point per (2e-3 · diagonal)² of area (at least 1000, at most 2e5
// points, plus vertices and edges) with a fixed seed, so repeated runs agree (CGAL's default
// generator, from which it samples the edges, is seeded for the call and then put back).
// Normals: for each face of R, the face of O nearest its centroid; normal_angle is the mean
// angle between their normals (degrees) and normal_consistency its mean cosine, both weighted
// by R's face areas. They tell a smooth surface from a ribbed one of the same Hausdorff distance.
// InputError if either mesh is empty or non-manifold, or O has zero volume or area.
Metrics3 metrics_3(const TriangleMesh& reference, const TriangleMesh& reconstruction,
                   const WarningCallback& warn = print_warning);

// How far R ∩ Π is from the input contours, max over the planes of s (world units).
// Per plane: R is cut by Π triangle by triangle (vertices within 1e-12 of the diagonal of Π count
// as on it, so edges of R lying in Π are part of the cut; open pieces allowed), both the cut
// and the input contours are sampled at a step of 1e-3 of the domain's diagonal (s.domain,
// else default_domain(s)), and each sample's exact distance to the other side's segments gives
// the symmetric Hausdorff distance. One side empty, the other not: the largest in-plane
// distance from the non-empty side's samples to the boundary of Ω ∩ Π (the 3D form of
// section_error_2's choice). 0 where both sides are empty.
double section_error_3(const TriangleMesh& reconstruction, const Sections<3>& s);

// The components of R that no hyperplane of s cuts: such a component is not supported by the
// sections (nothing in the data says it is there). A component is cut by a hyperplane when its
// vertices lie on both sides of it or one lies on it (within 1e-9 of the domain's diagonal):
// a closed curve or surface that meets a hyperplane has vertices on both sides or on it.
// 2D: each polygon of R (outer ring and holes) is one component; 3D: the connected components
// of R's triangles (shared vertex indices).
int unsupported_components_2(const MultiPolygon2& reconstruction, const Sections<2>& s);
int unsupported_components_3(const TriangleMesh& reconstruction, const Sections<3>& s);

// Triangles of m whose smallest angle is below `degrees` (slivers; degenerate ones included).
int count_slivers(const TriangleMesh& m, double degrees = 10.0);

}  // namespace xsr
