#include "xsr/io/write_nrrd.h"

#include <fstream>
#include <iomanip>
#include <stdexcept>
#include <vector>

namespace xsr {

template <int D>
void write_nrrd(const std::string& path, const Grid<D>& g) {
  std::ofstream o(path, std::ios::binary);
  if (!o) throw std::runtime_error(path + ": cannot be written");
  o << "NRRD0004\n# xsr: the reconstruction's field, >= 0 inside; +inf/-inf: inside/outside, not evaluated\ntype: double\ndimension: " << D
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
  // Row by row (x fastest), so a sparse grid is never expanded in memory.
  std::vector<double> row(std::size_t(g.size[0]));
  for (std::int64_t r = 0; r < g.count() / g.size[0]; ++r) {
    for (int i = 0; i < g.size[0]; ++i) row[std::size_t(i)] = g.value(r * g.size[0] + i);
    o.write(reinterpret_cast<const char*>(row.data()), std::streamsize(row.size() * sizeof(double)));
  }
  if (!o) throw std::runtime_error(path + ": write failed");
}

template void write_nrrd<2>(const std::string&, const Grid<2>&);
template void write_nrrd<3>(const std::string&, const Grid<3>&);

}  // namespace xsr
