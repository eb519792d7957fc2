#!/usr/bin/env bash
# The whole test suite, as CI runs it:
#   1. Release build (warnings as errors) and every test;
#   2. the same tests under AddressSanitizer + UndefinedBehaviorSanitizer;
#   3. install into a temporary prefix;
#   4. the libFuzzer harnesses of every input reader (clang, ASan + UBSan),
#      60 s over all input kinds (tools/scripts/fuzz.sh, docs/fuzzing.md);
#   5. the library alone (-DGRFT_BUILD_TOOLS=OFF): configure (tests on, so
#      their CMakeLists must not need the command), build, install, and
#      build a downstream project against that install that does
#      find_package(grft) and links grft::grft, then run it.
# With ccache on the PATH every build goes through it; the library-only build
# dir sits at the depth of build/release, so with CCACHE_BASEDIR at the repo
# root its compile lines are the release build's and its objects cache hits.
# Usage: bash tools/scripts/test-all.sh [--skip-asan] [--skip-fuzz]
set -euo pipefail
cd "$(dirname "$0")/../.."
jobs=$(nproc 2>/dev/null || echo 2)
if command -v ccache >/dev/null 2>&1; then
  export CMAKE_CXX_COMPILER_LAUNCHER="${CMAKE_CXX_COMPILER_LAUNCHER:-ccache}"
  export CCACHE_BASEDIR="$PWD"
  export CCACHE_NOHASHDIR=1
fi
# The DEM tests run 2 OpenMP threads; libgomp's default spin-waiting collapses
# when a runner is shared (a descheduled spinning thread stalls every barrier).
export OMP_WAIT_POLICY="${OMP_WAIT_POLICY:-passive}"

echo "== release build and tests"
cmake --preset release >/dev/null
cmake --build --preset release -j "$jobs"
ctest --preset release

skip_asan=0 skip_fuzz=0
for a in "$@"; do
  case "$a" in
    --skip-asan) skip_asan=1 ;;
    --skip-fuzz) skip_fuzz=1 ;;
    *) echo "test-all.sh: unknown option '$a' (--skip-asan, --skip-fuzz)" >&2; exit 2 ;;
  esac
done

if [ "$skip_asan" = 0 ]; then
  echo "== ASan + UBSan build and tests"
  cmake --preset asan >/dev/null
  cmake --build --preset asan -j "$jobs"
  ctest --preset asan
fi

prefix=$(mktemp -d)
trap 'rm -rf "$prefix"' EXIT
echo "== install"
cmake --install build/release --prefix "$prefix/full" >/dev/null
"$prefix/full/bin/grft" --version

if [ "$skip_fuzz" = 0 ]; then
  echo "== fuzz: every input reader, 60 s (tools/scripts/fuzz.sh)"
  # A fixed seed from the seeds alone: the same run on every machine (a
  # release run fuzzes longer with random seeds; docs/fuzzing.md).
  bash tools/scripts/fuzz.sh --seconds 60 --seed 1 --fresh
fi

echo "== library only (-DGRFT_BUILD_TOOLS=OFF): build, install, downstream find_package(grft) consumer"
rm -rf build/lib-only
cmake -S . -B build/lib-only -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRFT_WERROR=ON \
      -DGRFT_BUILD_TOOLS=OFF -DGRFT_BUILD_BENCHMARKS=OFF -DBUILD_TESTING=ON >/dev/null
cmake --build build/lib-only --target grft_libraries -j "$jobs"
cmake --install build/lib-only --prefix "$prefix/lib" >/dev/null
if [ -e "$prefix/lib/bin/grft" ]; then echo "library-only install has the command" >&2; exit 1; fi
cmake -S tests/consumer -B "$prefix/consumer" -G Ninja -DCMAKE_PREFIX_PATH="$prefix/lib" \
      -DGRFT_FITS_DIR="$PWD/fits" >/dev/null
cmake --build "$prefix/consumer"
ctest --test-dir "$prefix/consumer" --output-on-failure
echo "== all test stages passed"
