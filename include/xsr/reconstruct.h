// The whole method in one call: merge sections given twice, validate, partition the domain,
// mesh the cell faces, give their vertices values and gradients, interpolate on the grid, and
// extract the zero level set (docs/method.md).
#pragma once
#include <cstdint>
#include <string>
#include <vector>
#include <Eigen/Core>
#include "xsr/core/geometry_2.h"
#include "xsr/core/grid.h"
#include "xsr/options.h"
#include "xsr/sections/sections.h"

namespace xsr {

// What the evaluator did.
struct EvaluateStats {
  std::int64_t points = 0;   // grid points summed
  std::int64_t pairs = 0;    // (point, boundary simplex) pairs summed
  int threads = 0;           // CPU threads, or the OpenCL device's compute units
  std::string device;        // what evaluated them
};

// Seconds per stage, and the sizes that explain them.
struct Timings {
  double partition = 0, face_meshes = 0, field = 0, interpolation = 0, extraction = 0, total = 0;
  int cells = 0;
  std::int64_t boundary_vertices = 0, boundary_simplices = 0;
  EvaluateStats evaluate;
  std::string to_json() const;   // one JSON object
};

// The extracted shape: a closed curve (D = 2) or surface (D = 3).
template <int D> struct Extracted;
template <> struct Extracted<3> {
  Eigen::MatrixXd V;   // #V by 3 vertex positions
  Eigen::MatrixXi F;   // #F by 3 triangles, counter-clockwise seen from outside
  Eigen::MatrixXd N;   // #V by 3 unit outward vertex normals: the field's central differences at
                       // marching-cubes vertices, area-weighted triangle normals elsewhere (conforming
                       // pieces on the planes, remeshing, several labels)
};
template <> struct Extracted<2> {
  Eigen::MatrixXd V;         // #V by 2 vertex positions
  Eigen::MatrixXi E;         // #E by 2 boundary edges, the interior on their left
  MultiPolygon2 polygons;    // the same curves as valid polygons with holes
};

// One label's shape, when the sections use several labels (materials, docs/method.md).
template <int D>
struct Material : Extracted<D> {
  int label = 0;
};

template <int D>
struct Result : Extracted<D> {
  Box<D> domain;                      // Ω, the box that was partitioned and sampled
  Grid<D> grid;                       // the sampled field F (F >= 0 inside; ±inf: side only, see grid.h); several labels: the occupied region's
  // Labels given (some contour's label is not 1): one closed shape per label, in increasing
  // label order; two that touch share their interface (the same vertices), none overlaps
  // another, and the Extracted part above is the boundary of all of them together. Empty when
  // every contour has the default label 1.
  std::vector<Material<D>> materials;
  Timings timings;
  std::vector<std::string> warnings;  // every warning of the run, in order
};

// Runs the whole method. Throws InputError (naming the section, or the option as in Options)
// for invalid sections or options; warnings go to options.warning as they arise and all of them
// to Result::warnings.
template <int D>
Result<D> reconstruct(const Sections<D>& sections, const Options& options = {});

// The field only (no merging, validation, thinning or extraction), for callers who checked the sections
// themselves: the result's V, F, E stay empty. Labels are not read: the field is that of all the
// contours as one label (even-odd), not the occupied region's that reconstruct stores.
template <int D>
Result<D> sample_field(const Sections<D>& sections, const Options& options = {});


}  // namespace xsr
