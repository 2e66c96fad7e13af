#include "xsr/io/write_nrrd.h"

#include <fstream>
#include <iomanip>
#include <stdexcept>

namespace xsr {

template <int D>
void write_nrrd(const std::string& path, const Grid<D>& g) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw std::runtime_error(path + ": cannot be written");
  o << "NRRD0004\n# xsr: the reconstruction's field, >= 0 inside\ntype: double\ndimension: " << D
    << "\nsizes:";
  for (int a = 0; a < D; ++a) o << ' ' << g.size[a];
  o << std::setprecision(17) << "\nspace dimension: " << D << "\nspace directions:";
  for (int a = 0; a < D; ++a) {
    o << " (";
    for (int b = 0; b < D; ++b) o << (b ? "," : "") << (a == b ? g.spacing : 0.0);
    o << ")";
  }
  o << "\nspace origin: (";
  for (int a = 0; a < D; ++a) o << (a ? "," : "") << g.origin[a];
  o << ")\nendian: little\nencoding: raw\n\n";
  o.write(reinterpret_cast<const char*>(g.values.data()), std::streamsize(g.values.size() * sizeof(double)));
  if (!o) throw std::runtime_error(path + ": write failed");
}

template void write_nrrd<2>(const std::string&, const Grid<2>&);
template void write_nrrd<3>(const std::string&, const Grid<3>&);

}  // namespace xsr
