#!/bin/sh
# Benchmark of mvem-sim: real-time factor (simulated s per wall s) at the
# default step with the map and with the forest, a 600 s scenario from
# the command line, the whole load-characteristic sweep of both methods,
# the model's cost per evaluation and per step (derivbench), and a
# profile when perf exists.
# usage: sh tests/bench/mvem.sh (from tests/bench/run: $B, $TOP set)
set -u
: "${B:=build}" "${TOP:=$(cd "$(dirname "$0")/../.." && pwd)}"
case $B in /*) ;; *) B=$TOP/$B ;; esac
PATH=$B/bin:$PATH
E=$TOP/data/paper-engine/engine.conf
w=$(mktemp -d "${TMPDIR:-/tmp}/mvem-bench.XXXXXX") || exit 1
trap 'rm -rf "$w"' EXIT INT TERM

# "wall cpu" seconds of a command (its stdout to /dev/null); cpu is user
# + system, which a busy shared machine does not inflate
wall() {
	/usr/bin/time -f '%e %U %S' -o "$w/time" "$@" > /dev/null ||
	    { echo "failed: $*" >&2; exit 1; }
	awk '{ printf "%.3f %.3f", $1, $2 + $3 }' "$w/time"
}

eta-calc -e "$E" "$TOP/data/paper-engine/universal.csv" > "$w/eta.csv"
have_rf=0
if command -v rf-train > /dev/null 2>&1; then
	rf-train -x n_rpm,pe_kw -y eta_i --holdout 0.2 -o "$w/eta.rf" \
	    --split-out "$w/split.csv" "$w/eta.csv" > /dev/null && have_rf=1
fi
[ $have_rf = 1 ] || cp "$w/eta.csv" "$w/split.csv"
mvem-sim --build-map -e "$E" "$w/split.csv" > "$w/map.csv"

# 2000 s of generator load changing every 10 s (the forest sees a new
# power every step), and a one-row scenario for the start-up cost.
awk 'BEGIN { print "t_s,n_set_rpm,load_kw"
	for (i = 0; i <= 200; i++) printf "%d,1500,%g\n", 10 * i,
	    150 + 300 * ((i * 37) % 11) / 10 }' > "$w/long.csv"
printf 't_s,n_set_rpm,load_kw\n0,1500,150\n' > "$w/short.csv"

srcs="map:$w/map.csv"
[ $have_rf = 1 ] && srcs="$srcs rf:$w/eta.rf"
echo "real-time factor at the default step, 2000 s of generator load steps"
echo "(start-up: loading and settling, from a one-row scenario, subtracted)"
printf '%-6s %9s %9s %9s %9s %9s %9s\n' source start_w start_c run_w \
    run_c rtf_wall rtf_cpu
for s in $srcs; do
	t_s=$(wall mvem-sim -e "$E" --eta "$s" --load-mode generator \
	    --interval 10 "$w/short.csv")
	t_l=$(wall mvem-sim -e "$E" --eta "$s" --load-mode generator \
	    --interval 10 "$w/long.csv")
	echo "${s%%:*} $t_s $t_l" | awk '{
	    dw = $4 - $2; dc = $5 - $3; if (dw <= 0) dw = 1e-3
	    if (dc <= 0) dc = 1e-3
	    printf "%-6s %9.3f %9.3f %9.3f %9.3f %9.0f %9.0f\n", $1, $2, $3,
	        $4, $5, 2000 / dw, 2000 / dc }'
done

# The whole command for 600 s (process start, model load, output): the
# issue's measure.  A run takes about 0.1 s, near the 0.01 s resolution
# of time(1): each sample times 5 runs in a row, the median of 5 samples
# divided by 5.
awk 'BEGIN { print "t_s,n_set_rpm,load_kw"
	for (i = 0; i <= 60; i++) printf "%d,1500,%g\n", 10 * i,
	    150 + 300 * ((i * 37) % 11) / 10 }' > "$w/600.csv"
echo
echo "600 s of generator load steps from the command line (per run:"
echo "median of 5 samples of 5 runs each)"
printf '%-6s %9s %9s %9s %9s\n' source wall_s cpu_s rtf_wall rtf_cpu
for s in $srcs; do
	for k in 1 2 3 4 5; do
		wall sh -c 'for i in 1 2 3 4 5; do mvem-sim "$@" || exit 1; done' \
		    sh -e "$E" --eta "$s" --load-mode generator "$w/600.csv"
		echo
	done > "$w/t600"
	wm=$(cut -d' ' -f1 "$w/t600" | sort -n | sed -n 3p)
	cm=$(cut -d' ' -f2 "$w/t600" | sort -n | sed -n 3p)
	echo "${s%%:*} $wm $cm" | awk '{ w = $2 > 0 ? $2 / 5 : 1e-3
	    c = $3 > 0 ? $3 / 5 : 1e-3
	    printf "%-6s %9.4f %9.4f %9.0f %9.0f\n", $1, w, c, 600 / w, 600 / c }'
done

echo
n=$(mvem-sim --load-char -e "$E" --eta const:0.45 "$w/split.csv" |
    awk 'END { print NR - 1 }')
printf 'load characteristics, %s points at 800 1000 1200 1400 1500 r/min\n' "$n"
printf '%-6s %9s %9s %9s %9s\n' source j1_wall j1_cpu j2_wall j2_cpu
for s in $srcs; do
	a=$(wall mvem-sim --load-char -e "$E" --eta "$s" "$w/split.csv")
	b=$(wall mvem-sim --load-char -j 2 -e "$E" --eta "$s" "$w/split.csv")
	echo "${s%%:*} $a $b" | awk '{ printf "%-6s %9s %9s %9s %9s\n", $1, $2, $3, $4, $5 }'
done

# The model's own cost: CPU ns per evaluation (mvem_deriv) and per step
# (mvem_step, the load moving every step) at 1500 r/min and 450 kW,
# beside what 600 s at 10,000x real time leaves: 60 ms for 120,000
# steps of four evaluations, were nothing else (start-up, output) to
# take any of it.
echo
echo "the model alone, CPU ns per call (medians of 5 rounds), and the"
echo "budget of 600 s at 10,000x real time"
if cc -O2 -std=c11 -ffp-contract=off $(for p in base forest engine mvem plot; do
    printf -- "-I%s/lib/%s " "$TOP" $p; done) -I"$TOP/tests/bench" \
    -o "$w/derivbench" "$TOP/tests/bench/mvem/derivbench.c" "$B/libmvem.a" \
    -lm -lpthread; then
	printf '%-8s %12s %12s %12s %12s\n' source deriv_ns step_ns \
	    step_budget eval_budget
	for s in $srcs const:0.45; do
		"$w/derivbench" "$E" "$s" | awk -v n="${s%%:*}" '{
		    printf "%-8s %12s %12s %12s %12s\n", n, $2, $3, $4, $5 }'
	done
else
	echo "# skipped: derivbench does not build"
fi

if command -v perf > /dev/null 2>&1; then
	for s in $srcs; do
		echo
		echo "profile (perf, self time), ${s%%:*}, 2000 s scenario:"
		perf record -q -o "$w/perf.data" mvem-sim -e "$E" --eta "$s" \
		    --load-mode generator --interval 10 "$w/long.csv" \
		    > /dev/null 2>&1 &&
		perf report -q -i "$w/perf.data" --no-children --stdio \
		    2>/dev/null | grep '%' | head -n 8
	done
fi
