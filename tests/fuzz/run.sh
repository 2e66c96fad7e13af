#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz/ into build-fuzz/ and runs each one for
# FUZZ_SECONDS (default 150) seconds. New corpus entries are kept in build-fuzz/corpus/<name>/,
# crashes, leaks and timeouts in build-fuzz/crashes/<name>/, each run's log in build-fuzz/logs/.
# The library's sources (every include/xsr/**/*.cpp but the OpenCL evaluator) are compiled into
# build-fuzz/obj/lib/ (not part of the CMake targets) and archived; a source is recompiled only
# when it or a header is newer than its object (after a change of flags here, remove
# build-fuzz/obj).
#
# Environment: FUZZ_SECONDS (per harness), FUZZ_HARNESSES (default "json csl wkt rtstruct mesh reconstruct"),
# CXX (default clang++), FUZZ_BUILD (default build-fuzz), FUZZ_BUILD_ONLY=1 to only build,
# FUZZ_KEEP_GOING=1 to keep fuzzing after a crash (libFuzzer's fork mode, one worker) so that a
# known open finding does not end a harness's run early.
# Compiles take /tmp/xsr-build.lock when flock is there, so one compile runs at a time on a
# shared machine. Exit status: 0 when every harness ran clean, 1 when one found something, 2
# for a usage error (an unknown harness, no library sources).
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
CXX="${CXX:-clang++}"
OUT="${FUZZ_BUILD:-build-fuzz}"
SECONDS_EACH="${FUZZ_SECONDS:-150}"
HARNESSES="${FUZZ_HARNESSES:-json csl wkt rtstruct mesh reconstruct}"

LOCK=()
if command -v flock > /dev/null; then LOCK=(flock /tmp/xsr-build.lock); fi

SAN=(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
FLAGS=(-std=c++17 -O1 -g -Iinclude -I/usr/include/eigen3 -DCGAL_DISABLE_ROUNDING_MATH_CHECK
       -Wno-unused-command-line-argument -Wno-psabi)
# DCMTK (dcmdata and what it needs) and zlib for the RT Structure Set reader
# (io/sections_rtstruct.cpp), which every harness's archive member io/sections_io.o refers to.
LIBS=(-lgmp -lmpfr -lpolyclipping -ldcmdata -loflog -lofstd -lz -lpthread)

# The library: every source under include/xsr/ (the folders by stage) but the OpenCL evaluator;
# XSR_WITH_OPENCL stays undefined, so the library's own stub refuses the opencl backend and no
# OpenCL header or generated kernel header is needed. The objects go into one static archive and
# each harness links only the members it needs.
mapfile -t LIB_SOURCES < <(find include/xsr -name '*.cpp' ! -name 'evaluate_opencl.cpp' | sort)
(( ${#LIB_SOURCES[@]} > 0 )) || { echo "no library sources under include/xsr" >&2; exit 2; }

mkdir -p "$OUT/obj" "$OUT/logs"
newest_header="$(ls -t $(find include/xsr tests/fuzz -name '*.h') | head -n 1)"

# Compiles src into obj unless obj is newer than src and every header.
compile() {
  local src="$1" obj="$2"
  shift 2
  if [[ -f "$obj" && "$obj" -nt "$src" && "$obj" -nt "$newest_header" ]]; then
    return 0
  fi
  echo "compiling $src"
  mkdir -p "$(dirname "$obj")"
  "${LOCK[@]}" "$CXX" "${FLAGS[@]}" "${SAN[@]}" "$@" -c "$src" -o "$obj"
}

for h in $HARNESSES; do
  [[ -f "tests/fuzz/fuzz_$h.cpp" ]] || { echo "unknown harness '$h'" >&2; exit 2; }
done

# include/xsr/io/mesh_io.cpp -> $OUT/obj/lib/io/mesh_io.o; the archive is rebuilt when an object
# is newer, or when the list of sources changed (a source added, removed or renamed).
objs=()
for src in "${LIB_SOURCES[@]}"; do
  obj="$OUT/obj/lib/${src#include/xsr/}"
  obj="${obj%.cpp}.o"
  compile "$src" "$obj" -fsanitize=fuzzer-no-link
  objs+=("$obj")
done
lib="$OUT/obj/libxsr_fuzz.a"
list="$OUT/obj/lib_sources.txt"
rearchive=0
[[ -f "$lib" ]] || rearchive=1
[[ -f "$list" && "$(cat "$list")" == "$(printf '%s\n' "${LIB_SOURCES[@]}")" ]] || rearchive=1
for o in "${objs[@]}"; do [[ "$o" -nt "$lib" ]] && rearchive=1; done
if (( rearchive )); then
  echo "archiving $lib"
  rm -f "$lib"
  ar qcs "$lib" "${objs[@]}"   # q: two sources of one name in different folders both stay
  printf '%s\n' "${LIB_SOURCES[@]}" > "$list"
fi

for h in $HARNESSES; do
  compile "tests/fuzz/fuzz_$h.cpp" "$OUT/obj/fuzz_$h.o" -fsanitize=fuzzer-no-link
  bin="$OUT/fuzz_$h"
  relink=0
  [[ -f "$bin" ]] || relink=1
  for o in "$lib" "$OUT/obj/fuzz_$h.o"; do [[ "$o" -nt "$bin" ]] && relink=1; done
  if (( relink )); then
    echo "linking $bin"
    "${LOCK[@]}" "$CXX" "${SAN[@]}" -fsanitize=fuzzer "$OUT/obj/fuzz_$h.o" "$lib" "${LIBS[@]}" -o "$bin"
  fi
done
[[ "${FUZZ_BUILD_ONLY:-0}" == 1 ]] && exit 0

status=0
summary=()
for h in $HARNESSES; do
  corpus="$OUT/corpus/$h"
  crashes="$OUT/crashes/$h"
  log="$OUT/logs/$h.log"
  mkdir -p "$corpus" "$crashes"
  echo "fuzzing $h for ${SECONDS_EACH}s (log: $log)"
  # New inputs go to the first corpus directory; the seeds in tests/fuzz/corpus are only read.
  extra=()
  [[ "${FUZZ_KEEP_GOING:-0}" == 1 ]] && extra=(-fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1)
  set +e
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}" \
    "$OUT/fuzz_$h" -max_total_time="$SECONDS_EACH" -timeout=10 -rss_limit_mb=2048 -max_len=4096 \
    -print_final_stats=1 "${extra[@]}" -artifact_prefix="$crashes/" "$corpus" "tests/fuzz/corpus/$h" > "$log" 2>&1
  rc=$?
  set -e
  execs="$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)"
  # Fork mode prints no final stats; its status lines start with the total run count.
  [[ -n "$execs" ]] || execs="$(grep -oE '^#[0-9]+' "$log" | tail -n 1 | tr -d '#')"
  cov="$(grep -o 'cov: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)"
  ft="$(grep -o 'ft: [0-9]*' "$log" | tail -n 1 | cut -d' ' -f2)"
  found="$(find "$crashes" -type f | wc -l)"
  line="$h: exit $rc, ${execs:-?} runs, cov ${cov:-?}, ft ${ft:-?}, corpus $(ls "$corpus" | wc -l), artifacts in $crashes: $found"
  summary+=("$line")
  echo "  $line"
  if (( rc != 0 || found > 0 )); then
    status=1
    grep -m 3 -E 'ERROR|SUMMARY|property failed|runtime error|terminate' "$log" | sed 's/^/    /' || true
  fi
done
echo "summary:"
printf '  %s\n' "${summary[@]}"
exit $status
