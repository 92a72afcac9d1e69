#!/usr/bin/env bash
# The README's test command: installs the dependencies, checks the formatting, builds with
# warnings as errors, runs clang-tidy's bug checks (.clang-tidy) and the whole ctest suite,
# installs the library into a scratch prefix and builds and runs examples/ against the
# installed tree (CMake package and pkg-config), then builds and runs the suite again under
# AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
bash scripts/check-format.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSABOT_WERROR=ON
cmake --build build -j"$jobs"
bash scripts/check-tidy.sh build
(cd build && ctest --output-on-failure -j"$jobs")

# the installed library, used as a C caller would: examples/ against a scratch prefix
prefix=$(mktemp -d)
trap 'rm -rf "$prefix" build-examples' EXIT
cmake --install build --prefix "$prefix" >/dev/null
cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build-examples -j"$jobs"
build-examples/run_design designs/conventional.yaml | grep -q '^contact_time_s'
cc -std=c11 -Wall -Wextra -Werror examples/run_design.c -o build-examples/run_design_pc \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs --static sabot-kernel)
build-examples/run_design_pc designs/lift.yaml | grep -q '^separation_distance_m'
echo "examples: run_design built against the installed tree (CMake package and pkg-config) and ran"

if [ "${SABOT_SKIP_SANITIZE:-0}" != "1" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSABOT_WERROR=ON -DSABOT_SANITIZE=ON
  cmake --build build-asan -j"$jobs"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 SABOT_SANITIZED=1 \
     ctest --output-on-failure -j"$jobs")
fi
