// libFuzzer harness: the mesh reader (read_mesh: .obj and .stl through CGAL's readers, .off and
// .ply through xsr's own, and the checks around them). The first byte picks the extension, the
// rest is the file; read_mesh reads from a path, so each input is written to a file of this
// process.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include "fuzz_common.h"
#include "xsr/core/types.h"
#include "xsr/io/mesh_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const extensions[] = {"off", "obj", "ply", "stl"};
  const std::string path = "/tmp/xsr_fuzz_mesh_" + std::to_string(getpid()) + "." + extensions[data[0] % 4];
  std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(data + 1), std::streamsize(size - 1));
  struct Removed {   // the input file goes with the input, whatever path the run takes out
    const std::string& path;
    ~Removed() { std::remove(path.c_str()); }
  } removed{path};
  xsr::TriangleMesh m;
  try {
    m = xsr::read_mesh(path);
  } catch (const xsr::InputError&) {
    return 0;
  }
  // What the reader promises: triangles indexing existing vertices, finite coordinates within
  // the supported magnitude, normals either absent or one finite normal per vertex.
  XSR_FUZZ_CHECK(m.V.rows() > 0 && m.F.rows() > 0);
  XSR_FUZZ_CHECK(m.V.allFinite() && m.V.cwiseAbs().maxCoeff() <= xsr::max_coordinate);
  XSR_FUZZ_CHECK(m.F.minCoeff() >= 0 && m.F.maxCoeff() < m.V.rows());
  XSR_FUZZ_CHECK(m.N.rows() == 0 || (m.N.rows() == m.V.rows() && m.N.allFinite()));
  return 0;
}
