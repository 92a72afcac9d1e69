#!/usr/bin/env bash
# The README's test command: installs the dependencies, checks the formatting, builds with
# warnings as errors, runs clang-tidy's bug checks (.clang-tidy) and the whole ctest suite,
# installs the library into a scratch prefix and builds and runs examples/ and the sabot program
# (app/) against the installed tree (CMake package and pkg-config), then builds and runs the
# suite again under AddressSanitizer + UndefinedBehaviorSanitizer.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
jobs=$(nproc)
# the report's browser checks (tests/cli_report.sh) fail here without chromium and tidy,
# instead of being skipped as on a developer's machine without them
export SABOT_REQUIRE_BROWSER=1
bash scripts/check-format.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DSABOT_WERROR=ON
cmake --build build -j"$jobs"
bash scripts/check-tidy.sh build
bash scripts/check-symbols.sh build
# the public headers compile as C++ (extern "C", C++23 for <stdatomic.h>)
printf '#include "sabot/sabot.h"\nint main() { return sb_version_number() > 0 ? 0 : 1; }\n' |
  g++ -std=c++23 -Wall -Wextra -Werror -fsyntax-only -Iinclude -Ibuild/include -x c++ -
(cd build && ctest --output-on-failure -j"$jobs")

# the installed library, used as a C caller would: examples/ against a scratch prefix, with the
# static libraries and with the shared ones (CMake package), and through pkg-config
prefix=$(mktemp -d)
trap 'rm -rf "$prefix" build-examples build-examples-shared' EXIT
cmake --install build --prefix "$prefix" >/dev/null
cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH="$prefix" >/dev/null
cmake --build build-examples -j"$jobs"
# (outputs into files, then grep: grep -q on a pipe ends its writer with SIGPIPE, which
# pipefail turns into a failure)
out_ex="$prefix/run_design.out"
build-examples/run_design designs/conventional.yaml >"$out_ex"
grep -q '^contact_time_s' "$out_ex"
cmake -S examples -B build-examples-shared -DCMAKE_PREFIX_PATH="$prefix" \
  -DSABOT_EXAMPLES_SHARED=ON >/dev/null
cmake --build build-examples-shared -j"$jobs"
ldd build-examples-shared/run_design >"$out_ex"
grep -q "$prefix/lib/libsabot_kernel.so" "$out_ex"
build-examples-shared/run_design designs/hvp016.yaml >"$out_ex"
grep -q '^contact_time_s' "$out_ex"
cc -std=c11 -Wall -Wextra -Werror examples/run_design.c -o build-examples/run_design_pc \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs sabot-kernel) \
  -Wl,-rpath,"$prefix/lib"
build-examples/run_design_pc designs/lift.yaml >"$out_ex"
grep -q '^separation_distance_m' "$out_ex"
echo "examples: run_design built against the installed tree (CMake package, static and shared; pkg-config) and ran"
# the sabot program itself from app/ against the installed tree (its public headers, its shared
# libraries, which export the public functions only, through pkg-config): a front end needs
# nothing the installation lacks. Its version and a run (summary and trajectory.csv, the
# summary's wall time aside) are the in-tree program's.
cc -std=c11 -Wall -Wextra -Werror -D_POSIX_C_SOURCE=200809L -D_XOPEN_SOURCE=700 -D_DEFAULT_SOURCE \
  -Iapp app/*.c -o build-examples/sabot_pc \
  $(PKG_CONFIG_PATH="$prefix/lib/pkgconfig" pkg-config --cflags --libs sabot jansson) -lm \
  -Wl,-rpath,"$prefix/lib"
ldd build-examples/sabot_pc >"$out_ex"
grep -q "$prefix/lib/libsabot.so" "$out_ex"
[ "$(build-examples/sabot_pc --version)" = "$(build/sabot --version)" ]
build-examples/sabot_pc run designs/lift.yaml --json --out "$prefix/run-pc" >"$prefix/run-pc.json"
build/sabot run designs/lift.yaml --json --out "$prefix/run-tree" >"$prefix/run-tree.json"
sed -i -E 's/"wall_time_s":[^,}]*,?//' "$prefix/run-pc.json" "$prefix/run-tree.json"
cmp "$prefix/run-pc.json" "$prefix/run-tree.json"
cmp "$prefix/run-pc/trajectory.csv" "$prefix/run-tree/trajectory.csv"
# campaign.h's MPI run reaches the program when the library has it (SABOT_HAVE_MPI, sabot.pc)
nm -D --defined-only "$prefix/lib/libsabot.so" >"$out_ex"
if grep -q ' sb_campaign_run_mpi$' "$out_ex"; then
  nm -D --undefined-only build-examples/sabot_pc >"$out_ex"
  grep -q ' sb_campaign_run_mpi$' "$out_ex"
fi
echo "sabot: the program built from app/ against the installed tree (pkg-config, shared) and ran as the in-tree one"
# the Python module from the installed tree (docs/python.md), by the system's Python: it loads
# the prefix's libraries and its run is the program's, byte for byte but the wall time
pydir=$(echo "$prefix"/lib/python3*/dist-packages)
if [ -f "$pydir/sabot/__init__.py" ] && /usr/bin/python3 -c 'import numpy' 2>/dev/null; then
  PYTHONPATH="$pydir" /usr/bin/python3 -c '
import sys, sabot
assert sabot.library_dir() == sys.argv[1], sabot.library_dir()
print(sabot.run("designs/lift.yaml").summary_text())' "$prefix/lib" >"$prefix/run-py.json"
  sed -i -E 's/"wall_time_s":[^,}]*,?//' "$prefix/run-py.json"
  cmp "$prefix/run-py.json" "$prefix/run-tree.json"
  echo "python: the module installed in $pydir ran as the in-tree program"
fi

if [ "${SABOT_SKIP_SANITIZE:-0}" != "1" ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Debug -DSABOT_WERROR=ON -DSABOT_SANITIZE=ON
  cmake --build build-asan -j"$jobs"
  (cd build-asan && ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1 SABOT_SANITIZED=1 \
     ctest --output-on-failure -j"$jobs")
fi
