// The thesis's 2D test shapes : analytic triangle and flower, and silhouettes of
// meshes (hand: hand.off along x, rabbit: bunny00.off along z). All results are valid
// Boost.Geometry multipolygons (counter-clockwise outer rings, closed rings).
#pragma once
#include "xsr/core/geometry_2.h"
#include "xsr/core/error.h"
#include "xsr/core/types.h"
#include "xsr/options.h"

namespace xsr {

// The triangle (0, 0), (1, 0), (0.3, 0.8): scalene, so no symmetry hides orientation errors.
MultiPolygon2 triangle_shape();

// The flower r(θ) = 1 + 0.35 cos(petals θ) centred at the origin, sampled at `samples` equally
// spaced angles (petals >= 1, samples >= 3; InputError otherwise). Star-shaped, so the ring is
// simple for every petal count.
MultiPolygon2 flower_shape(int petals = 6, int samples = 720);

// The silhouette of m (V #V by 3, F #F by 3) projected along `axis`: axis 0 keeps (y, z),
// 1 keeps (z, x), 2 keeps (x, y). It is the union of the projected triangles (degenerate ones
// dropped; on a closed, consistently oriented mesh only those facing +axis, which cover it),
// computed exactly by Boost.Polygon on coordinates snapped to 2^-25 of the bounding box;
// then polygons and holes smaller than 1e-4 of the total area are removed and the rings are
// simplified by 1e-4 of the bounding-box diagonal (kept unsimplified if that would make them
// invalid). bunny00.off (75k triangles) takes about a second. InputError for a bad axis or a
// mesh without a non-degenerate projected triangle.
MultiPolygon2 mesh_silhouette(const TriangleMesh& m, int axis, const WarningCallback& warn = print_warning);

}  // namespace xsr
