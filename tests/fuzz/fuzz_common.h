// Shared by the libFuzzer harnesses (tests/fuzz/run.sh builds them): a warning callback that
// silences warnings, and a broken property turned into a crash that libFuzzer records.
#pragma once
#include <cstdio>
#include <cstdlib>
#include <string>
#include "xsr/core/error.h"
#include "xsr/options.h"

namespace xsr_fuzz {

// Warnings are expected for hostile input; printing them would only slow the fuzzer down. Pass
// this to every stage that takes a WarningCallback (the default prints on stderr).
inline const xsr::WarningCallback quiet = [](const std::string&) {};

// A property the library promises that does not hold: abort, so the input is saved.
#define XSR_FUZZ_CHECK(cond)                                                             \
  do {                                                                                   \
    if (!(cond)) {                                                                       \
      std::fprintf(stderr, "%s:%d: property failed: %s\n", __FILE__, __LINE__, #cond);  \
      std::abort();                                                                      \
    }                                                                                    \
  } while (0)

}  // namespace xsr_fuzz
