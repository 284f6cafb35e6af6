#!/bin/sh
# Plot smoke test: plan the paper's Examples 1 and 2 with the CLI (plan, damage map and the
# sampled tip path of --path), draw them with scripts/plot_results.py and check that the tip path
# has its header and points and that the three PNGs exist and really are PNG files.
# Usage (from CTest): sh check_plots.sh CLI_BINARY SOURCE_DIR WORK_DIR
set -eu

if [ "$#" -ne 3 ]; then
    echo "usage: sh check_plots.sh CLI_BINARY SOURCE_DIR WORK_DIR" >&2
    exit 2
fi
CLI=$1
SOURCE_DIR=$2
WORK_DIR=$3
PYTHON=/usr/bin/python3
PNG_SIGNATURE="89504e470d0a1a0a"

fail() {
    echo "check_plots: FAIL: $*" >&2
    exit 1
}

# check_png FILE: FILE exists, is non-empty and starts with the 8-byte PNG signature.
check_png() {
    [ -f "$1" ] || fail "$1 was not written"
    [ -s "$1" ] || fail "$1 is empty"
    signature=$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')
    [ "$signature" = "$PNG_SIGNATURE" ] \
        || fail "$1 does not start with the PNG signature (got $signature)"
    echo "check_plots: ok: $1 ($(wc -c <"$1") bytes, PNG signature)"
}

# check_path FILE: the CLI's tip path CSV, with its header and more than the port's row.
check_path() {
    [ -f "$1" ] || fail "$1 was not written"
    header=$(head -n 1 "$1")
    [ "$header" = "step,action,x,y,z,heading_x,heading_y,heading_z,bevel_x,bevel_y,bevel_z" ] \
        || fail "$1 has the header '$header'"
    rows=$(($(wc -l <"$1") - 1))
    [ "$rows" -gt 1 ] || fail "$1 has $rows points"
    echo "check_plots: ok: $1 ($rows tip points)"
}

# check_example NAME OUT_DIR: plan examples/NAME.json, plot it into OUT_DIR (with the Slicer
# files the CLI writes there, whose organ meshes the 3-D view draws), check the PNGs.
check_example() {
    problem="$SOURCE_DIR/examples/$1.json"
    out=$2
    mkdir -p "$out"
    for png in min_damage_map.png order_maps.png needle_path_3d.png; do
        rm -f "$out/$png"
    done
    echo "check_plots: planning $problem"
    rm -f "$out/path.csv"
    rm -rf "$out/slicer"
    "$CLI" plan "$problem" -o "$out/plan.json" --map "$out/map.csv" --path "$out/path.csv" --quiet \
        --slicer "$out/slicer" || fail "needleplan plan $problem exited with status $?"
    check_path "$out/path.csv"
    echo "check_plots: plotting into $out"
    "$PYTHON" "$SOURCE_DIR/scripts/plot_results.py" --problem "$problem" \
        --plan "$out/plan.json" --map "$out/map.csv" --path "$out/path.csv" --out "$out" \
        --slicer "$out/slicer" || fail "plot_results.py exited with status $? for $problem"
    for png in min_damage_map.png order_maps.png needle_path_3d.png; do
        check_png "$out/$png"
    done
}

# check_convergence_plot: plot_convergence.py draws a small CSV and refuses a broken one in one
# line (exit 1), not with a traceback.
check_convergence_plot() {
    csv="$WORK_DIR/convergence.csv"
    printf 'n12,norm,error,ports_left_out\n21,3.1,0.01,0\n31,3.05,0.004,0\n41,3.04,0,0\n' >"$csv"
    rm -f "$WORK_DIR/convergence.png"
    "$PYTHON" "$SOURCE_DIR/scripts/plot_convergence.py" "$csv" "$WORK_DIR/convergence.png" \
        || fail "plot_convergence.py exited with status $?"
    check_png "$WORK_DIR/convergence.png"
    printf 'n12,norm\n21,x\n' >"$WORK_DIR/broken.csv"
    for input in "$WORK_DIR/broken.csv" "$WORK_DIR/missing.csv"; do
        status=0
        "$PYTHON" "$SOURCE_DIR/scripts/plot_convergence.py" "$input" "$WORK_DIR/broken.png" \
            2>"$WORK_DIR/broken.err" || status=$?
        [ "$status" -eq 1 ] || fail "plot_convergence.py on $input: status $status, not 1"
        [ "$(wc -l <"$WORK_DIR/broken.err")" -eq 1 ] && grep -q "^plot_convergence.py: $input: " "$WORK_DIR/broken.err" \
            || fail "plot_convergence.py on $input: $(cat "$WORK_DIR/broken.err")"
    done
    echo "check_plots: ok: plot_convergence.py draws a CSV and refuses broken ones"
}

mkdir -p "$WORK_DIR"
check_convergence_plot
check_example paper_example1 "$WORK_DIR"
check_example paper_example2 "$WORK_DIR/example2"
check_example prostate_biopsy/problem "$WORK_DIR/prostate_biopsy"
[ -f "$WORK_DIR/prostate_biopsy/slicer/obstacle_1_urethra.ply" ] || fail "no organ meshes in the Slicer files"
echo "check_plots: all plots written and valid"
