#!/bin/sh
# Benchmark of number printing and reading: num_format against the
# printer it replaced (the first of %.15g, %.16g, %.17g that strtod
# reads back) on NUM_BENCH_N (10,000,000) random doubles, checked number
# for number and timed on a million; then eta-calc on a million rows,
# this build against the commit NUM_BENCH_REF (843a78b, the last with the
# old printer and reader) built in a temporary directory, side by side.
# usage: sh tests/bench/num.sh (from tests/bench/run: $B, $TOP set)
set -u
: "${B:=build}" "${TOP:=$(cd "$(dirname "$0")/../.." && pwd)}"
case $B in /*) ;; *) B=$TOP/$B ;; esac
N=${NUM_BENCH_N:-10000000}
REF=${NUM_BENCH_REF:-843a78b}
E=$TOP/data/paper-engine/engine.conf
w=$(mktemp -d "${TMPDIR:-/tmp}/num-bench.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT INT TERM
status=0

cc -O2 -std=c11 -I"$TOP/lib/base" -I"$TOP/tests/unit" -I"$TOP/tests/bench" \
    -o "$w/numbench" "$TOP/tests/bench/num/numbench.c" "$B/libmvem.a" \
    -lm -lpthread || exit 1
"$w/numbench" "$N" || status=1

echo
if ! command -v git > /dev/null 2>&1 ||
    ! git -C "$TOP" cat-file -e "$REF^{commit}" 2>/dev/null; then
	echo "eta-calc against $REF: skipped (no git, or no commit $REF here)"
	exit $status
fi
mkdir "$w/ref"
git -C "$TOP" archive "$REF" | tar -x -C "$w/ref" &&
    make -s -C "$w/ref" -j2 > /dev/null 2>&1 ||
    { echo "eta-calc against $REF: the reference does not build" >&2; exit 1; }
# a million rows of the paper's characteristic (its first four columns:
# speed, torque, power, BSFC), speeds jittered
awk -F, '/^#/ { next } !h { print $1 "," $2 "," $3 "," $4; h = 1; next }
    { a[n++] = $0 }
    END { srand(1); for (i = 0; i < 1000000; i++) { split(a[i % n], f, ",")
	printf "%.1f,%s,%s,%s\n", f[1] + rand() - 0.5, f[2], f[3], f[4] } }' \
    "$TOP/data/paper-engine/universal.csv" > "$w/in.csv"
# the reference's own engine definition for both: newer keys (the air
# path's) would be unknown to the old build
E=$w/ref/data/paper-engine/engine.conf
echo "eta-calc, 1,000,000 rows, medians of 3 runs, old ($REF) and new in turn"
for k in 1 2 3; do
	for v in old new; do
		bin=$B/bin/eta-calc
		[ $v = old ] && bin=$w/ref/build/bin/eta-calc
		/usr/bin/time -f "$v %e %U %S" -a -o "$w/times" \
		    "$bin" -e "$E" "$w/in.csv" > "$w/$v.csv" || exit 1
	done
done
cmp -s "$w/old.csv" "$w/new.csv" || { echo "eta-calc: outputs differ"; status=1; }
awk '{ wall[$1, ++n[$1]] = $2; cpu[$1, n[$1]] = $3 + $4 }
function med(a, v,   x, y, z) { x = a[v, 1]; y = a[v, 2]; z = a[v, 3]
	return x < y ? (y < z ? y : (x < z ? z : x)) : (x < z ? x : (y < z ? z : y)) }
END { printf "%-8s %9s %9s\n", "build", "wall_s", "cpu_s"
	printf "%-8s %9.2f %9.2f\n", "old", med(wall, "old"), med(cpu, "old")
	printf "%-8s %9.2f %9.2f\n", "new", med(wall, "new"), med(cpu, "new")
	printf "%-8s %9.2f %9.2f\n", "ratio", med(wall, "old") / med(wall, "new"),
	    med(cpu, "old") / med(cpu, "new") }' "$w/times"
exit $status
