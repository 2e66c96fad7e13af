// Reconstructs a closed surface from a sections file and writes it as a mesh:
//   reconstruct_file INPUT.json|INPUT.csl OUTPUT.off [RESOLUTION]
// Uses only <xsr/xsr.h>: copy it as the start of your own program.
#include <xsr/xsr.h>

#include <cstdlib>
#include <iostream>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: reconstruct_file INPUT.json|INPUT.csl OUTPUT.off [RESOLUTION]\n";
    return 2;
  }
  try {
    const xsr::Sections<3> sections = xsr::read_sections<3>(argv[1]);
    xsr::Options options;
    if (argc > 3) options.resolution = std::atoi(argv[3]);
    options.warning = [](const std::string& m) { std::cerr << "warning: " << m << "\n"; };
    const xsr::Result<3> result = xsr::reconstruct(sections, options);
    xsr::write_mesh(argv[2], result.V, result.F);
    std::cout << argv[2] << ": " << result.V.rows() << " vertices, " << result.F.rows() << " triangles, "
              << result.timings.total << " s\n";
  } catch (const xsr::InputError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
