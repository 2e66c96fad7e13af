#include "xsr/core/error.h"

#include <cstdio>

namespace xsr {

void print_warning(const std::string& m) { std::fprintf(stderr, "warning: %s\n", m.c_str()); }

}  // namespace xsr
