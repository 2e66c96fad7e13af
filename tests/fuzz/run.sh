#!/usr/bin/env bash
# Builds the libFuzzer harnesses of tests/fuzz/ into build-fuzz/ and runs each one for
# FUZZ_SECONDS (default 150) seconds. New corpus entries are kept in build-fuzz/corpus/<name>/,
# crashes, leaks and timeouts in build-fuzz/crashes/<name>/, each run's log in build-fuzz/logs/.
# The library sources a harness needs are compiled into build-fuzz/obj/ (not part of the CMake
# targets) and recompiled only when a source or a header is newer than its object (after a change
# of flags here, remove build-fuzz/obj).
#
# Environment: FUZZ_SECONDS (per harness), FUZZ_HARNESSES (default "json csl wkt reconstruct"),
# CXX (default clang++), FUZZ_BUILD (default build-fuzz), FUZZ_BUILD_ONLY=1 to only build,
# FUZZ_KEEP_GOING=1 to keep fuzzing after a crash (libFuzzer's fork mode, one worker) so that a
# known open finding does not end a harness's run early.
# Compiles take /tmp/xsr-build.lock when flock is there, so one compile runs at a time on a
# shared machine. Exit status: 0 when every harness ran clean, 1 when one found something.
set -euo pipefail

ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cd "$ROOT"
CXX="${CXX:-clang++}"
OUT="${FUZZ_BUILD:-build-fuzz}"
SECONDS_EACH="${FUZZ_SECONDS:-150}"
HARNESSES="${FUZZ_HARNESSES:-json csl wkt reconstruct}"

LOCK=()
if command -v flock > /dev/null; then LOCK=(flock /tmp/xsr-build.lock); fi

SAN=(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
FLAGS=(-std=c++17 -O1 -g -Iinclude -I/usr/include/eigen3 -DCGAL_DISABLE_ROUNDING_MATH_CHECK
       -Wno-unused-command-line-argument)
LIBS=(-lgmp -lmpfr -lpthread)

# Library sources (include/xsr/<name>.cpp) each harness links.
declare -A NEEDS=(
  [json]="error sections_io validate_sections"
  [csl]="error sections_io validate_sections"
  [wkt]="error shape_wkt"
  [reconstruct]="error sections_io validate_sections reconstruct partition_domain cell_boundaries
                 boundary_field evaluate_grid marching_squares marching_cubes"
)

mkdir -p "$OUT/obj" "$OUT/logs"
newest_header="$(ls -t include/xsr/*.h tests/fuzz/*.h | head -n 1)"

# Compiles src into obj unless obj is newer than src and every header.
compile() {
  local src="$1" obj="$2"
  shift 2
  if [[ -f "$obj" && "$obj" -nt "$src" && "$obj" -nt "$newest_header" ]]; then
    return 0
  fi
  echo "compiling $src"
  "${LOCK[@]}" "$CXX" "${FLAGS[@]}" "${SAN[@]}" "$@" -c "$src" -o "$obj"
}

for h in $HARNESSES; do
  [[ -n "${NEEDS[$h]:-}" ]] || { echo "unknown harness '$h'" >&2; exit 2; }
  objs=()
  for name in ${NEEDS[$h]}; do
    compile "include/xsr/$name.cpp" "$OUT/obj/$name.o" -fsanitize=fuzzer-no-link
    objs+=("$OUT/obj/$name.o")
  done
  compile "tests/fuzz/fuzz_$h.cpp" "$OUT/obj/fuzz_$h.o" -fsanitize=fuzzer-no-link
  bin="$OUT/fuzz_$h"
  relink=0
  [[ -f "$bin" ]] || relink=1
  for o in "${objs[@]}" "$OUT/obj/fuzz_$h.o"; do [[ "$o" -nt "$bin" ]] && relink=1; done
  if (( relink )); then
    echo "linking $bin"
    "${LOCK[@]}" "$CXX" "${SAN[@]}" -fsanitize=fuzzer "$OUT/obj/fuzz_$h.o" "${objs[@]}" "${LIBS[@]}" -o "$bin"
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
