// The pipeline up to the face data, for tests that look at what the interpolation is given.
#pragma once
#include <string>
#include <vector>
#include "xsr/field/boundary_field.h"
#include "xsr/partition/cell_boundaries.h"
#include "xsr/partition/partition_domain.h"

namespace xsr::test {

struct FaceData {
  Partition<3> P;       // the sections' planes cutting their default domain
  CellBoundaries<3> B;  // every cell's face meshes
  BoundaryField<3> F;   // values and gradients at the face vertices
};

// Warnings are dropped: the tests that call this check the data themselves.
inline FaceData face_data(const Sections<3>& S, const Options& o = {}) {
  std::vector<Hyperplane<3>> cuts;
  for (const auto& s : S.sections) cuts.push_back(s.hyperplane());
  FaceData d;
  d.P = partition_domain<3>(default_domain(S, o.domain_scale), cuts, o);
  d.B = mesh_cell_boundaries<3>(d.P, S, o, [](const std::string&) {});
  d.F = boundary_field<3>(d.P, d.B, S, o, [](const std::string&) {});
  return d;
}

}  // namespace xsr::test
