// Every option of a reconstruction, each with its default written once. The command line binds
// its flags onto these fields and the Python module takes them as keyword arguments, so a
// default lives here and nowhere else. docs/options.md lists them with their flags.
#pragma once
#include <cstddef>
#include <functional>
#include <string>

namespace xsr {

// Values at the face vertices (docs/method.md): the signed distance to all contours, ±1 (Bermano
// et al.), or the distance to the vertex's own hyperplane's contours (Sharma & Anton).
enum class Field { sdf, chi, local };
// Gradients at the face vertices. zero: 0 away from the contours, the in-plane inward normal on
// them (the reference implementation); distance: the distance field's gradient away from the
// contours, the in-plane normal on them; surface: on the contours the surface's own normal,
// tilted out of the plane by the slope that the other sections show, and away from them the
// mean of the nearest contour points' normals (docs/method.md), so the surface need not meet
// every plane at a right angle.
enum class Gradient { zero, distance, surface };
// Inside a cell: Hermite mean-value interpolation (smooth), plain mean-value (linear), or across:
// in every cell with a face on a cutting plane, the cubic Hermite interpolant along the cell's
// direction between the faces below and above the point (hermite_across.h; always on the CPU),
// Hermite mean-value in a cell without one.
enum class Interpolation { hermite, linear, across };
// Where the grid is evaluated.
enum class Backend { cpu, opencl };
// Which grid samples are evaluated: those near the zero set and the contours (sparse; the
// others keep only their side) or every one (dense, the reference). docs/performance.md.
enum class Sampling { sparse, dense };
// How the zero set becomes a curve or a surface (docs/method.md). conforming: it holds every input
// exactly. 2D: each cell on its own, from a Delaunay triangulation of its boundary vertices and
// its grid samples, so the curve has a vertex at every interval end and crosses no line
// elsewhere; 3D: the grid cubes that a plane touches are cut by their planes and meshed piece by
// piece, so every contour is a chain of output edges and no plane is crossed elsewhere. grid:
// marching squares / cubes on the grid alone (a contour or interval narrower than a spacing can
// vanish).
enum class Extraction { conforming, grid };

// Called with each warning (usable but suspicious data) as it arises.
using WarningCallback = std::function<void(const std::string& message)>;
// Called as a long stage advances: its name ("interpolation") and the fraction done, in [0, 1].
using ProgressCallback = std::function<void(const std::string& stage, double fraction)>;

struct Options {
  int resolution = 128;                  // grid samples along the domain's longest side (>= 2)
  Field field = Field::sdf;              // values at the face vertices
  Gradient gradient = Gradient::distance;  // gradients at the face vertices (see Gradient)
  Interpolation interpolation = Interpolation::hermite;
  Backend backend = Backend::cpu;
  Sampling sampling = Sampling::sparse;  // evaluate near the surface only, or every sample
  Extraction extraction = Extraction::conforming;  // hold every interval end / contour exactly, or marching squares / cubes (one label only)
  bool keep_unsupported = false;         // conforming: keep components through no interval end / contour (else dropped, warned)
  double remesh = 0.0;                   // 3D: target edge length of an isotropic remeshing that keeps the contours; 0 = none
  double far_field_tolerance = 0.7;      // 3D: triangles smaller than this times their distance take a quadrature rule; 0 = exact
  std::string device;                    // OpenCL "platform:device" (indices); "" = the first device with double precision
  int threads = 0;                       // CPU threads, 0 = every core (at most 1024)
  double spacing = 0.0;                  // face-mesh spacing in world units, 0 = automatic
  double domain_scale = 1.1;             // domain: the contours' box scaled by this (>= 1); a stack closes about halfway to its side
  double max_memory_mib = 8192;          // largest grid storage, MiB; estimated before anything is allocated, enforced while sampling
  std::size_t max_cells = 500000;        // most cells the hyperplanes may cut the domain into
  double plane_tolerance = 1e-6;         // × domain diagonal: contour points this close lie on their plane
  double partition_tolerance = 1e-9;     // × domain diagonal: arrangement vertices this close lie on a hyperplane
  double snap = 1e-7;                    // × domain diagonal: contour points this close to an arrangement edge join it
  double contour_tolerance = 0.0;        // 3D: × domain diagonal: each contour thinned (Douglas–Peucker) to within this of it; 0 = every point kept
  ProgressCallback progress;             // none by default
  WarningCallback warning;               // none by default: warnings are collected in Result::warnings
};

// Throws InputError naming the field (as in Options) for a value out of range.
void check_options(const Options& options);

// The names used by the command line and Python ("sdf", "opencl", ...). InputError for others.
Field parse_field(const std::string& name);
Gradient parse_gradient(const std::string& name);
Interpolation parse_interpolation(const std::string& name);
Backend parse_backend(const std::string& name);
Sampling parse_sampling(const std::string& name);
Extraction parse_extraction(const std::string& name);
std::string to_string(Field value);
std::string to_string(Gradient value);
std::string to_string(Interpolation value);
std::string to_string(Backend value);
std::string to_string(Sampling value);
std::string to_string(Extraction value);

// The number of threads that Options::threads stands for.
int thread_count(int requested);

}  // namespace xsr
