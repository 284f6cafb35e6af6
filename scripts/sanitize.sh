#!/usr/bin/env bash
# Builds the whole project and its tests with AddressSanitizer (leaks included) and
# UndefinedBehaviorSanitizer in build-asan/ and runs the CTest suite there. Any sanitizer
# report aborts the test that caused it, so the run fails.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DNEEDLEPLAN_SANITIZE=address,undefined \
  -DNEEDLEPLAN_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build build-asan -j"$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:strict_init_order=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-asan --output-on-failure -j"$(nproc)"
