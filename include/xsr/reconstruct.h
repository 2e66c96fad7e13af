// The whole method up to the sampled field (DESIGN 1): partition the domain, mesh the cell
// boundaries, give their vertices values and gradients, interpolate on the grid. The zero level
// set of the result is the reconstruction (marching_squares / marching_cubes).
#pragma once
#include <string>
#include "xsr/boundary_field.h"
#include "xsr/evaluate_grid.h"
#include "xsr/grid.h"

namespace xsr {

// reconstruct<D> refuses (InputError naming the option) a resolution below 2, a domain_scale
// below 1, a max_memory that is not positive, threads outside [0, 1024], and a spacing that is
// negative, not finite or finer than 1e-4 of the domain's diagonal.
struct ReconstructOptions {
  int resolution = 128;                  // grid samples along the domain's longest side
  double domain_scale = 1.1;             // Ω: the contours' box scaled by this about its centre
  double max_memory = 8.0 * (1ull << 30);  // bytes the grid may take; larger grids are refused
  FieldOptions field;                    // sdf | chi | local, gradient choice
  FaceMeshOptions face_mesh;             // face-mesh spacing
  PartitionOptions partition;            // on-hyperplane tolerance
  EvaluateOptions evaluate;              // interpolation, backend, threads, progress
};

struct Timings {
  double partition = 0, face_meshes = 0, field = 0, interpolation = 0, extraction = 0, total = 0;
  int cells = 0;
  std::int64_t boundary_vertices = 0, boundary_simplices = 0;
  EvaluateStats evaluate;
  std::string to_json(const std::string& extra = "") const;   // one JSON object
};

template <int D>
struct Reconstruction {
  Box<D> domain;
  Grid<D> grid;                          // the sampled field F (f >= 0 inside)
  Timings timings;
};

// Memory the grid for these options would take, in bytes (checked before anything is allocated).
template <int D>
double grid_memory(const Box<D>& domain, int resolution);

// Validates nothing (see validate_sections); throws InputError for a bad resolution or a grid
// over options.max_memory.
template <int D>
Reconstruction<D> reconstruct(const Sections<D>& sections, const ReconstructOptions& options = {});

}  // namespace xsr
