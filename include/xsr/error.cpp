#include "xsr/error.h"
#include <atomic>
#include <cstdio>

namespace xsr {
namespace {
void print_warning(const std::string& m) { std::fprintf(stderr, "warning: %s\n", m.c_str()); }
std::atomic<WarningSink> g_sink{&print_warning};
}  // namespace

void warn(const std::string& message) { g_sink.load()(message); }
WarningSink set_warning_sink(WarningSink sink) { return g_sink.exchange(sink ? sink : &print_warning); }

}  // namespace xsr
