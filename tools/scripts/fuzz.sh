#!/usr/bin/env bash
# Fuzzes every reader of user input with libFuzzer (tests/fuzz/fuzz_readers.cpp;
# docs/fuzzing.md): builds the "fuzz" preset (clang, ASan + UBSan), assembles
# the seed corpora (the shipped files and tests/fuzz/corpus/KIND, the malformed
# inputs), then runs each input kind for its share of the time.
#
# Usage: bash tools/scripts/fuzz.sh [--seconds TOTAL] [--seed S] [--fresh] [--no-build] [KIND ...]
#   --seconds TOTAL  time for all kinds together (default 60, as in the test
#                    command; a release run: --seconds 3600)
#   --seed S         libFuzzer's seed (default: a random one per run); the test
#                    command passes --seed 1 --fresh so that its run is the same
#                    on every machine (a fixed sequence of inputs from the seeds)
#   --fresh          start from the seeds alone, in a temporary corpus, instead
#                    of build/fuzz/corpus (what a fresh CI machine has)
#   KIND             csv parameter-set rft3d-set scene medium swim-scene state
#                    lammps-forces lammps-log lammps-meta (default: all)
# Fails (exit 1) when any kind reports a finding; the input that caused it is
# kept as build/fuzz/findings/KIND-crash-... (or -leak-, -timeout-, -oom-).
# New interesting inputs accumulate in build/fuzz/corpus/KIND between runs.
set -euo pipefail
cd "$(dirname "$0")/../.."
root=$PWD
total=60
build=1
seed=0
fresh=0
kinds=()
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) total="$2"; shift 2 ;;
    --no-build) build=0; shift ;;
    --seed) seed="$2"; shift 2 ;;
    --fresh) fresh=1; shift ;;
    -h|--help) sed -n '2,15p' "$0"; exit 0 ;;
    -*) echo "fuzz.sh: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) kinds+=("$1"); shift ;;
  esac
done
all=(csv parameter-set rft3d-set scene medium swim-scene state lammps-forces lammps-log lammps-meta)
[ ${#kinds[@]} -eq 0 ] && kinds=("${all[@]}")
for k in "${kinds[@]}"; do
  case " ${all[*]} " in *" $k "*) ;; *) echo "fuzz.sh: unknown kind '$k' (known: ${all[*]})" >&2; exit 2 ;; esac
done

if [ "$build" = 1 ]; then
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz -j "$(nproc 2>/dev/null || echo 2)"
fi
exe=$root/build/fuzz/tests/fuzz/grft_fuzz
[ -x "$exe" ] || { echo "fuzz.sh: $exe not built (run without --no-build)" >&2; exit 2; }

out=$root/build/fuzz
seeds=$out/seeds
corpus=$out/corpus
if [ "$fresh" = 1 ]; then
  corpus=$(mktemp -d)
  trap 'rm -rf "$corpus"' EXIT
fi
rm -rf "$seeds"
mkdir -p "$seeds" "$out/findings"
for k in "${all[@]}"; do mkdir -p "$seeds/$k" "$corpus/$k"; done
for k in "${all[@]}"; do
  [ -d "$root/tests/fuzz/corpus/$k" ] && cp "$root/tests/fuzz/corpus/$k"/* "$seeds/$k/" 2>/dev/null || true
done
# The shipped files are the well-formed seeds.
find "$root/data" -name '*.csv' -exec cp -t "$seeds/csv/" {} +
for f in "$root"/fits/*.toml; do
  case "$f" in *rft3d*) cp "$f" "$seeds/rft3d-set/" ;; *) cp "$f" "$seeds/parameter-set/" ;; esac
done
cp "$root"/data/scenes/*.toml "$seeds/scene/"
cp "$root"/data/media/*.toml "$seeds/medium/"
cp "$root"/data/swimmers/*.toml "$seeds/swim-scene/"
# A bed written by grft's own writer (the harness makes it).
GRFT_FUZZ_KIND=state GRFT_FUZZ_WRITE_SEEDS="$seeds/state" "$exe"

n=${#kinds[@]}
per=$(( total / n )); [ "$per" -lt 1 ] && per=1
# The lammps-meta kind writes its input to a file: memory, not disk, if possible.
if [ -z "${TMPDIR:-}" ] && [ -d /dev/shm ] && [ -w /dev/shm ]; then export TMPDIR=/dev/shm; fi
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:abort_on_error=1}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
printf '%-14s %8s %12s %10s %8s  %s\n' kind seconds executions exec/s corpus result
failed=0
for k in "${kinds[@]}"; do
  log=$out/fuzz-$k.log
  rc=0
  GRFT_FUZZ_KIND=$k "$exe" "$corpus/$k" "$seeds/$k" \
    -max_total_time="$per" -timeout=10 -rss_limit_mb=2048 -max_len=65536 -seed="$seed" \
    -print_final_stats=1 -artifact_prefix="$out/findings/$k-" >"$log" 2>&1 || rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  units=$(ls "$corpus/$k" | wc -l)
  if [ "$rc" = 0 ]; then result=ok; else result="FINDING (exit $rc; log $log)"; failed=1; fi
  printf '%-14s %8s %12s %10s %8s  %s\n' "$k" "$per" "${execs:-?}" "${rate:-?}" "$units" "$result"
  if [ "$rc" != 0 ]; then
    grep -E 'grft fuzz finding|ERROR: |SUMMARY: |runtime error|Test unit written' "$log" | head -8 >&2 || true
  fi
done
if [ "$failed" = 1 ]; then
  echo "fuzz.sh: findings above; reproduce with GRFT_FUZZ_KIND=KIND $exe FILE (docs/fuzzing.md)" >&2
  exit 1
fi
