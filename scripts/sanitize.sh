#!/usr/bin/env bash
# Builds the whole project and its tests with sanitizers and runs the CTest suite there; any
# sanitizer report fails the test that caused it, so the run fails.
#   scripts/sanitize.sh          AddressSanitizer (leaks included) and UndefinedBehaviorSanitizer,
#                                in build-asan/;
#   scripts/sanitize.sh thread   ThreadSanitizer, in build-tsan/: data races between the search's
#                                workers and between solve() and a thread reading the planner's
#                                progress properties (OMPL's Benchmark does that). It builds and
#                                runs the suites whose code runs threads (search, property,
#                                planners, state spaces, validity, the library API), less the slowest tests
#                                that only compare results (the examples through two entry points,
#                                the obstacle and random-problem batteries): under TSan those take
#                                over ten minutes and add no interleaving the others lack; the
#                                plain and AddressSanitizer runs cover everything.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:-address}
case "$mode" in
  address)
    dir=build-asan
    sanitizers=address,undefined
    export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_init_order=1
    export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
    exclude=''
    targets=()
    ;;
  thread)
    dir=build-tsan
    sanitizers=thread
    # OMPL itself is not instrumented: its own synchronisation is invisible to TSan, which the
    # suppressions file names (tests/tsan.supp, with the reason for each entry).
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/tsan.supp"
    exclude='ExamplePlans|^Obstacles\.|^RandomProblems\.'
    targets=(test_search test_property test_planners test_statespaces test_validity test_reliability)
    ;;
  *)
    echo "usage: scripts/sanitize.sh [address|thread]" >&2
    exit 2
    ;;
esac
# -O1 -g1: AddressSanitizer's recommended level, and line tables are all a report's stack trace
# needs; together they compile in about 60 % of RelWithDebInfo's -O2 -g time, which is most of
# this script's run. The property battery runs a quarter of its normal cases here: the plain
# build runs all of them, and a quarter still covers every kind of problem it draws.
export NEEDLEPLAN_PROPERTY_CASES=${NEEDLEPLAN_PROPERTY_CASES:-250}
launcher=()
command -v ccache > /dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S . -B "$dir" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO='-O1 -g1 -DNDEBUG' \
  -DNEEDLEPLAN_SANITIZE="$sanitizers" \
  -DNEEDLEPLAN_BUILD_BENCHMARKS=OFF "${launcher[@]}" > /dev/null
if [ ${#targets[@]} -eq 0 ]; then
  cmake --build "$dir" -j"$(nproc)"
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)"
else
  cmake --build "$dir" -j"$(nproc)" --target "${targets[@]}"
  labels=$(IFS='|'; echo "^(${targets[*]})\$")
  ctest --test-dir "$dir" --output-on-failure -j"$(nproc)" -L "$labels" -E "$exclude"
fi
