#include "xsr/options.h"

#include <cmath>
#include <sstream>
#include <thread>

#include "xsr/core/error.h"

namespace xsr {
namespace {

[[noreturn]] void bad(const char* field, const std::string& problem, double got) {
  std::ostringstream m;
  m << problem << ", got " << got;
  throw InputError("", field, m.str());
}

// One table per enum: the names users type, in the order of the enum.
template <class E, std::size_t N>
E parse(const std::string& s, const char* field, const char* const (&names)[N]) {
  std::string expected;
  for (std::size_t i = 0; i < N; ++i) {
    if (s == names[i]) return E(i);
    expected += (i ? (i + 1 == N ? " or " : ", ") : "") + std::string(names[i]);
  }
  throw InputError("", field, "unknown value '" + s + "' (expected " + expected + ")");
}
const char* const field_names[] = {"sdf", "chi", "local"};
const char* const gradient_names[] = {"zero", "distance", "surface"};
const char* const interpolation_names[] = {"hermite", "linear", "across"};
const char* const backend_names[] = {"cpu", "opencl"};
const char* const sampling_names[] = {"sparse", "dense"};
const char* const extraction_names[] = {"conforming", "grid"};

}  // namespace

// Every option a caller can get wrong is refused by name, before any work: none is silently
// replaced by a default.
void check_options(const Options& o) {
  if (o.resolution < 2) bad("resolution", "must be an integer of at least 2", o.resolution);
  if (!(o.domain_scale >= 1.0) || !std::isfinite(o.domain_scale))
    bad("domain_scale", "must be a finite number of at least 1", o.domain_scale);
  if (!(o.max_memory_mib > 0.0)) bad("max_memory_mib", "must be a positive number of MiB", o.max_memory_mib);
  if (o.max_cells < 1 || o.max_cells > 1000000000) bad("max_cells", "must be between 1 and 1e9", double(o.max_cells));
  if (o.threads < 0 || o.threads > 1024) bad("threads", "must be between 0 (every core) and 1024", o.threads);
  if (!(o.spacing >= 0.0) || !std::isfinite(o.spacing)) bad("spacing", "must be a finite length, or 0 for automatic", o.spacing);
  if (!(o.remesh >= 0.0) || !std::isfinite(o.remesh)) bad("remesh", "must be a finite edge length, or 0 for none", o.remesh);
  if (!(o.far_field_tolerance >= 0.0 && o.far_field_tolerance <= 1.0))
    bad("far_field_tolerance", "must be in [0, 1] (0: every triangle exact)", o.far_field_tolerance);
  if (!(o.contour_tolerance >= 0.0 && o.contour_tolerance < 1e-2))
    bad("contour_tolerance", "must be a fraction of the domain's diagonal in [0, 0.01) (0: every contour point kept)",
        o.contour_tolerance);
  const std::pair<const char*, double> tolerances[] = {
      {"plane_tolerance", o.plane_tolerance}, {"partition_tolerance", o.partition_tolerance}, {"snap", o.snap}};
  for (const auto& [name, t] : tolerances)
    if (!(t > 0.0 && t < 1e-2)) bad(name, "must be a fraction of the domain's diagonal in (0, 0.01)", t);
  if (int(o.field) < 0 || int(o.field) > 2 || int(o.gradient) < 0 || int(o.gradient) > 2 ||
      int(o.interpolation) < 0 || int(o.interpolation) > 2 || int(o.backend) < 0 || int(o.backend) > 1 ||
      int(o.sampling) < 0 || int(o.sampling) > 1 || int(o.extraction) < 0 || int(o.extraction) > 1)
    throw InputError("", "options", "an enumeration holds a value outside its names");
}

Field parse_field(const std::string& s) { return parse<Field>(s, "field", field_names); }
Gradient parse_gradient(const std::string& s) { return parse<Gradient>(s, "gradient", gradient_names); }
Interpolation parse_interpolation(const std::string& s) {
  return parse<Interpolation>(s, "interpolation", interpolation_names);
}
Backend parse_backend(const std::string& s) { return parse<Backend>(s, "backend", backend_names); }
std::string to_string(Field v) { return field_names[int(v)]; }
std::string to_string(Gradient v) { return gradient_names[int(v)]; }
std::string to_string(Interpolation v) { return interpolation_names[int(v)]; }
std::string to_string(Backend v) { return backend_names[int(v)]; }
Sampling parse_sampling(const std::string& s) { return parse<Sampling>(s, "sampling", sampling_names); }
std::string to_string(Sampling v) { return sampling_names[int(v)]; }
Extraction parse_extraction(const std::string& s) { return parse<Extraction>(s, "extraction", extraction_names); }
std::string to_string(Extraction v) { return extraction_names[int(v)]; }

int thread_count(int requested) {
  if (requested > 0) return requested;
  const unsigned n = std::thread::hardware_concurrency();
  return n ? int(n) : 1;
}

}  // namespace xsr
