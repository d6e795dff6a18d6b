#!/bin/sh
# Benchmark of svg-plot: wall and cpu seconds and peak memory of each
# chart type on large generated inputs (a million-row line and scatter,
# a 300 x 300 grid, Delaunay contours of 2000 and 5000 scattered points).
# usage: sh tests/bench/svg-plot.sh (from tests/bench/run: $B, $TOP set)
set -u
: "${B:=build}" "${TOP:=$(cd "$(dirname "$0")/../.." && pwd)}"
case $B in /*) ;; *) B=$TOP/$B ;; esac
PATH=$B/bin:$PATH
w=$(mktemp -d "${TMPDIR:-/tmp}/svg-bench.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT INT TERM

awk 'BEGIN { print "x,y"; for (i = 0; i < 1000000; i++)
    print i "," (i * 7919) % 1000 }' > "$w/line.csv"
awk 'BEGIN { print "x,y,z"; for (i = 0; i < 300; i++) for (j = 0; j < 300; j++)
    print i "," j "," sin(i / 30) * cos(j / 40) }' > "$w/grid.csv"
for n in 2000 5000; do
	awk -v n=$n 'BEGIN { srand(1); print "x,y,z"; for (i = 0; i < n; i++) {
	    x = rand(); y = rand(); print x "," y "," x * x + y } }' > "$w/sc$n.csv"
done

printf '%-34s %8s %8s %9s %10s\n' case wall_s cpu_s max_kb svg_bytes
run() {	# name command...
	name=$1
	shift
	/usr/bin/time -f '%e %U %S %M' -o "$w/time" "$@" > "$w/out.svg" ||
	    { echo "failed: $*" >&2; exit 1; }
	awk -v n="$name" -v b="$(wc -c < "$w/out.svg")" '{ printf "%-34s %8.2f %8.2f %9d %10d\n",
	    n, $1, $2 + $3, $4, b }' "$w/time"
}
run "line, 1e6 rows" svg-plot line -x x -y y "$w/line.csv"
run "scatter, 1e6 rows" svg-plot scatter -x x -y y "$w/line.csv"
run "contour, 300x300 grid" svg-plot contour -x x -y y -z z "$w/grid.csv"
run "surface, 300x300 grid" svg-plot surface -x x -y y -z z "$w/grid.csv"
run "contour, 2000 scattered" svg-plot contour -x x -y y -z z "$w/sc2000.csv"
run "contour, 5000 scattered" svg-plot contour -x x -y y -z z "$w/sc5000.csv"
run "contour, paper map (290 scattered)" svg-plot contour \
    "$TOP/data/paper-engine/universal.csv"
