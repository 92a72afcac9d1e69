#!/usr/bin/env bash
# ThreadSanitizer job: builds build-tsan/ (RelWithDebInfo, -DSABOT_TSAN=ON: -fsanitize=thread)
# and runs the tests that run threads: the kernel's re-entrancy and the train table's shared
# nodes (test_kernel, test_train_table, test_invariants, test_bounds), the optimiser and
# campaign pool (test_optimizer, test_strategy, test_robust) and the campaigns of the command
# line on 2 jobs (cli_opt). Prints the number of ThreadSanitizer warnings and exits 1 on any
# (or on a failed test). Not part of scripts/test.sh. usage: bash scripts/tsan.sh [CTEST-REGEX]
set -euo pipefail
cd "$(dirname "$0")/.."
regex=${1:-'^(test_kernel|test_train_table|test_invariants|test_bounds|test_optimizer|test_strategy|test_robust|cli_opt)$'}
jobs=$(nproc)
build=build-tsan
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DSABOT_WERROR=ON -DSABOT_TSAN=ON \
  -DSABOT_MPI=OFF >/dev/null
cmake --build "$build" -j"$jobs" >/dev/null
logs=$(mktemp -d)
trap 'rm -rf "$logs"' EXIT
# each process writes its reports to its own file (log_path appends the pid); exitcode=0 so
# that a report does not fail the test by itself: the count below decides
status=0
(cd "$build" && TSAN_OPTIONS="log_path=$logs/tsan exitcode=0 halt_on_error=0 second_deadlock_stack=1" \
   SABOT_SANITIZED=1 ctest --output-on-failure -j"$jobs" -R "$regex") || status=$?
warnings=$(cat "$logs"/tsan.* 2>/dev/null | grep -c '^WARNING: ThreadSanitizer' || true)
if [ "$warnings" -gt 0 ]; then
  cat "$logs"/tsan.* | grep -A12 '^WARNING: ThreadSanitizer' | head -200
fi
echo "tsan: $warnings ThreadSanitizer warning(s) in the tests matching $regex"
[ "$status" -eq 0 ] || { echo "tsan: a test failed (ctest status $status)" >&2; exit 1; }
[ "$warnings" -eq 0 ]
