// Shared by the libFuzzer harnesses (tests/fuzz/run.sh builds them): silences warnings and turns
// a broken property into a crash that libFuzzer records.
#pragma once
#include <cstdio>
#include <cstdlib>
#include "xsr/core/error.h"

namespace xsr_fuzz {

// Warnings are expected for hostile input; printing them would only slow the fuzzer down.
inline void quiet(const std::string&) {}
inline void silence_warnings() {
  static const bool once = (xsr::set_warning_sink(&quiet), true);
  (void)once;
}

// A property the library promises that does not hold: abort, so the input is saved.
#define XSR_FUZZ_CHECK(cond)                                                             \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #cond);  \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

}  // namespace xsr_fuzz
