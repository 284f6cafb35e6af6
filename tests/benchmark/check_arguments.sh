#!/bin/sh
# Every benchmark program refuses a bad command line before doing any work: exit status 1 and a
# first line on stderr "PROGRAM: ..." that names what is wrong; never an abort (std::terminate).
# --help prints the usage and succeeds. Usage: check_arguments.sh BENCHMARK_DIR SOURCE_DIR
set -u
bin=$1
src=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0

# expect PROGRAM STATUS WORD ARGS...: runs PROGRAM ARGS in an empty directory; its status must be
# STATUS, and (for status 1) its stderr's first line must start with "PROGRAM: " and hold WORD.
expect() {
  program=$1 status=$2 word=$3
  shift 3
  (cd "$work" && "$bin/$program" "$@" > "$work/out" 2> "$work/err" < /dev/null)
  got=$?
  first=$(head -n 1 "$work/err")
  ok=1
  [ "$got" -eq "$status" ] || ok=0
  if [ "$status" -eq 1 ]; then
    case "$first" in "$program: "*"$word"*) ;; *) ok=0 ;; esac
  else
    grep -q -- "$word" "$work/out" || ok=0
  fi
  if [ "$ok" -eq 0 ]; then
    echo "FAIL: $program $* -> status $got (want $status), stderr: $first" >&2
    failures=$((failures + 1))
  fi
  if [ -n "$(ls -A "$work" | grep -v -x -e out -e err)" ]; then
    echo "FAIL: $program $* left files behind: $(ls -A "$work")" >&2
    failures=$((failures + 1))
    find "$work" -mindepth 1 ! -name out ! -name err -exec rm -rf {} +
  fi
}

example=$src/examples/paper_example1.json
for program in bounded_curvature_report convergence_study intermediate_turns_benchmark make_problem_suite \
  map_benchmark ompl_planner_benchmark order_search_benchmark planner_arena_benchmark prostate_biopsy_report \
  refinement_report; do
  expect "$program" 1 "--bogus-flag" --bogus-flag
  expect "$program" 0 "$program" --help
done
expect map_benchmark 1 "REPEATS" "$example" 0
expect map_benchmark 1 "REPEATS" "$example" 3x
expect map_benchmark 1 "/nonexistent/problem.json" /nonexistent/problem.json
expect map_benchmark 1 "unexpected argument '7'" "$example" 3 7
expect bounded_curvature_report 1 "CASES" "$example" many
expect prostate_biopsy_report 1 "'-1'" "$example" -1
expect prostate_biopsy_report 1 "THREADS" "$example" two
expect ompl_planner_benchmark 1 "REPEATS" 1.5
expect refinement_report 1 "CERTIFICATE_CELLS" 2 0
expect convergence_study 1 "'pattern' or 'tree'" out.csv trees
expect make_problem_suite 1 "missing OUT_DIR"
expect planner_arena_benchmark 1 "missing OUT_DIR" "$src/tests/benchmark/smoke.json"
expect planner_arena_benchmark 1 "/nonexistent/config.json" /nonexistent/config.json out
config=$(mktemp)  # outside the empty directory the programs run in
printf '{"problems": ["%s"], "planners": ["RRT"], "time_limit": 1, "runs": 1, "start_headings": "up"}\n' \
  "$example" > "$config"
expect planner_arena_benchmark 1 "start_headings must be" "$config" out
rm -f "$config"
expect order_search_benchmark 1 "--grid" --grid 0
expect order_search_benchmark 1 "--grid" --grid five
expect intermediate_turns_benchmark 1 "ports.grid" --grid 0
expect intermediate_turns_benchmark 1 "search.intermediate_turns" --turns 99

if [ "$failures" -gt 0 ]; then
  echo "$failures failures" >&2
  exit 1
fi
echo "every benchmark program refuses bad command lines cleanly"
