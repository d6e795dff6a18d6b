#!/bin/sh
# rf.sh: the forest against scikit-learn and ranger, side by side in one run.
# usage: make bench BENCH=rf   (or sh tests/bench/rf.sh with B and TOP set)
# Environment: RF_BENCH_REPS (3) repetitions with seeds 1, 2, ...: times
# are medians, errors are means over the seeds;
# RF_BENCH_SETS (paper surf friedman big) data sets (set but empty: none);
# RF_BENCH_BIG=1 runs
# the references on the 1,000,000-row set too (minutes, gigabytes);
# RF_BENCH_THREADS ("1 2"); RF_BENCH_PAPER_SEEDS (1000) seeds on the paper
# set, whose test set is small (see run).  Installs nothing: see the message printed
# when a reference is missing.  Memory is the peak resident size of one
# fit (each tool reads VmHWM after its first fit: what a single training
# run needs, without the allocator's fragmentation over repetitions);
# peak_all_MB is the whole process's (/usr/bin/time), for reference.
# The last table times rf-predict from the command line beside
# scikit-learn (RF_BENCH_CLI, see there).
set -u
B=${B:-build}
TOP=${TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
REPS=${RF_BENCH_REPS:-3}
SETS=${RF_BENCH_SETS-paper surf friedman big}
THREADS=${RF_BENCH_THREADS:-1 2}
BIG=${RF_BENCH_BIG:-0}
PAPER_SEEDS=${RF_BENCH_PAPER_SEEDS:-1000}
PY=/usr/bin/python3
D=$TOP/tests/bench/rf
work=$(mktemp -d "${TMPDIR:-/tmp}/rf-bench.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
PATH=$B/bin:$PATH
export PATH LC_ALL=C

cc -O2 -std=c11 $(for p in base forest engine mvem plot; do printf -- "-I%s/lib/%s " "$TOP" $p; done) -o "$work/rfbench" "$D/rfbench.c" \
    "$B/libmvem.a" -lm -lpthread || exit 1
have_sk=0 have_ranger=0
$PY -c 'import sklearn' 2>/dev/null && have_sk=1
Rscript -e 'library(ranger)' >/dev/null 2>&1 && have_ranger=1
if [ $have_sk = 0 ] || [ $have_ranger = 0 ]; then
	echo "# missing references: install them with"
	echo "#   apt-get update && apt-get install -y r-cran-ranger python3-sklearn"
	echo "# (Debian's scikit-learn runs under /usr/bin/python3)"
fi
memtime=
[ -x /usr/bin/time ] && memtime="/usr/bin/time -f %M -o $work/mem"

# Data: NAME.train.csv, NAME.test.csv (inputs..., target) and NAME.query.csv
# (100,000 rows of inputs).
gen_paper() {
	eta-calc -e "$TOP/data/paper-engine/engine.conf" \
	    "$TOP/data/paper-engine/universal.csv" |
	    rf-train -x n_rpm,pe_kw -y eta_i -n 1 --holdout 0.2 \
	    --split-out "$work/paper.split.csv" >/dev/null
	awk -F, -v out="$work/paper" '
	    /^#/ { next }
	    !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1
		print "n_rpm,pe_kw,eta_i" > (out ".train.csv")
		print "n_rpm,pe_kw,eta_i" > (out ".test.csv"); next }
	    { f = $c["set"] == "test" ? ".test.csv" : ".train.csv"
		print $c["n_rpm"] "," $c["pe_kw"] "," $c["eta_i"] > (out f) }
	' "$work/paper.split.csv"
	awk 'BEGIN { srand(11); print "n_rpm,pe_kw"
	    for (i = 0; i < 100000; i++)
		printf "%.3f,%.3f\n", 800 + 700 * rand(), 26 + 774 * rand() }' \
	    >"$work/paper.query.csv"
}

# A smooth efficiency-like surface of two inputs with noise.
gen_surface() {	# name rows
	awk -v n="$2" 'BEGIN { srand(42); print "x1,x2,y"
	    for (i = 0; i < n; i++) { a = rand(); b = rand()
		z = sqrt(-2 * log(rand() + 1e-300)) * cos(6.283185307 * rand())
		y = 0.45 - 0.05 * (a - 0.6)^2 - 0.08 * (b - 0.7)^2
		y += 0.02 * a * b + 0.005 * z
		printf "%.6f,%.6f,%.8f\n", 600 + 900 * a, 20 + 780 * b, y } }' \
	    >"$work/$1.all.csv"
	split_set "$1" "$2" 2
}

# Friedman #1: 10 uniform inputs, 5 of them noise.
gen_friedman() {
	awk 'BEGIN { srand(7); printf "x1"; for (j = 2; j <= 10; j++)
		printf ",x%d", j; print ",y"
	    for (i = 0; i < 100000; i++) { for (j = 1; j <= 10; j++) x[j] = rand()
		z = sqrt(-2 * log(rand() + 1e-300)) * cos(6.283185307 * rand())
		for (j = 1; j <= 10; j++) printf "%.6f,", x[j]
		y = 10 * sin(3.141592653589793 * x[1] * x[2])
		y += 20 * (x[3] - 0.5)^2 + 10 * x[4] + 5 * x[5] + z
		printf "%.6f\n", y } }' \
	    >"$work/friedman.all.csv"
	split_set friedman 100000 10
}

split_set() {	# name rows inputs: first 80 % train, rest test
	ntr=$(($2 * 4 / 5 + 1))
	head -n "$ntr" "$work/$1.all.csv" >"$work/$1.train.csv"
	{ head -n 1 "$work/$1.all.csv"; tail -n +"$((ntr + 1))" "$work/$1.all.csv"; } \
	    >"$work/$1.test.csv"
	cut -d, -f1-"$3" "$work/$1.all.csv" | head -n 100001 >"$work/$1.query.csv"
}

# run TOOL NAME THREADS MTRY [compile]: one line "key=value ..." plus peak_kb.
# The paper's small set gets RF_BENCH_PAPER_SEEDS (1000) seeds: on its 58
# test rows the test MSE of one seed varies by some 10 %, so 100 seeds
# still leave a standard error of 1 % on each tool's mean, half the
# accuracy target; 1000 leave 0.3 %.  test_se in the table is that error.
run() {
	tool=$1 name=$2 th=$3 mtry=$4 reps=$REPS
	[ "$name" = paper ] && [ "$reps" -lt "$PAPER_SEEDS" ] && reps=$PAPER_SEEDS
	args="$work/$name.train.csv $work/$name.test.csv $work/$name.query.csv 100 $th $reps $mtry"
	case $tool in
	ours|compiled) cmd="$work/rfbench $args $work/m.rf ${5:-}" ;;
	sklearn) cmd="$PY $D/sk.py $args $work/m.pkl" ;;
	ranger) cmd="Rscript $D/ranger.R $args $work/m.rds" ;;
	esac
	: >"$work/mem"
	line=$($memtime $cmd 2>"$work/err" | tail -n 1)
	[ -n "$line" ] || { echo "# $tool $name failed: $(tail -n 1 "$work/err")"; return; }
	echo "data=$name tool=$tool threads=$th $line peak_kb=$(tail -n 1 "$work/mem")"
}

for s in $SETS; do
	case $s in
	paper) gen_paper; mtry=1 ;;
	surf) gen_surface surf 100000; mtry=1 ;;
	friedman) gen_friedman; mtry=3 ;;
	big) gen_surface big 1000000; mtry=1 ;;
	esac
	for th in $THREADS; do
		run ours $s $th $mtry
		[ $s = paper ] && run compiled $s $th $mtry compile
		[ $s = big ] && [ "$BIG" != 1 ] && continue
		[ $have_sk = 1 ] && run sklearn $s $th $mtry
		[ $have_ranger = 1 ] && run ranger $s $th $mtry
	done
done >"$work/results"

# The table, then the ratios against the faster reference of each row.
awk '
function v(line, key,   i, a, n, kv) {
	n = split(line, a, " ")
	for (i = 1; i <= n; i++) { split(a[i], kv, "="); if (kv[1] == key) return kv[2] }
	return ""
}
/^#/ { print; next }
{ r[NR] = $0; k = v($0, "data") " " v($0, "threads"); t = v($0, "tool")
  rows[k] = rows[k] " " NR; if (t != "ours" && t != "compiled") {
	if (!(k in bt) || v($0, "train_cpu_s") < bt[k]) bt[k] = v($0, "train_cpu_s")
	if (!(k in btw) || v($0, "train_s") < btw[k]) btw[k] = v($0, "train_s")
	if (!(k in bp) || v($0, "predict_s") < bp[k]) bp[k] = v($0, "predict_s")
	if (!(k in bm) || v($0, "fit_peak_kb") < bm[k]) bm[k] = v($0, "fit_peak_kb")
	if (t == "ranger") rs[k] = v($0, "model_bytes")
	if (!(k in bo) || v($0, "oob_mse") < bo[k]) bo[k] = v($0, "oob_mse")
	if (!(k in bte) || v($0, "test_mse") < bte[k]) {
		bte[k] = v($0, "test_mse"); bse[k] = v($0, "test_se") } } }
END {
	printf "%-8s %-8s %2s %9s %9s %9s %9s %8s %8s %8s %11s %11s %9s\n", "data", "tool",
	    "j", "train_s", "train_cpu", "pred_s", "pred_cpu", "peak_MB", "all_MB",
	    "model_MB", "oob_mse", "test_mse", "test_se"
	for (i = 1; i <= NR; i++) if (i in r) { l = r[i]
		printf "%-8s %-8s %2s %9.4f %9.4f %9.4f %9.4f %8.1f %8.1f %8.1f %11.5g %11.5g %9.2g\n",
		    v(l, "data"), v(l, "tool"), v(l, "threads"), v(l, "train_s"),
		    v(l, "train_cpu_s"), v(l, "predict_s"), v(l, "predict_cpu_s"),
		    v(l, "fit_peak_kb") / 1024, v(l, "peak_kb") / 1024,
		    v(l, "model_bytes") / 1048576,
		    v(l, "oob_mse"), v(l, "test_mse"), v(l, "test_se") }
	print ""
	print "ratios, faster reference / ours (train: CPU time; predict: wall time of 100,000 rows);"
	print "memory, model, oob and test: ours / the smaller reference (test: +- one standard error of the seeds):"
	for (i = 1; i <= NR; i++) if ((i in r) && v(r[i], "tool") ~ /^(ours|compiled)$/) {
		l = r[i]; k = v(l, "data") " " v(l, "threads"); if (!(k in bt)) continue
		rt = v(l, "test_mse") / bte[k]
		printf "%-8s %-8s j=%s train %.1fx (wall %.1fx)  predict %.1fx  memory %.2f  model/ranger %.2f  oob %.3f  test %.3f +- %.3f\n",
		    v(l, "data"), v(l, "tool"), v(l, "threads"),
		    bt[k] / v(l, "train_cpu_s"), btw[k] / v(l, "train_s"),
		    bp[k] / v(l, "predict_s"), v(l, "fit_peak_kb") / bm[k],
		    (k in rs) ? v(l, "model_bytes") / rs[k] : 0,
		    v(l, "oob_mse") / bo[k], rt,
		    rt * sqrt((v(l, "test_se") / v(l, "test_mse"))^2 + (bse[k] / bte[k])^2) }
}' "$work/results"

# rf-predict from the command line (issue 13), RF_BENCH_CLI (paper surf40k
# friedman): each forest trained once (100 trees, seed 1), then
# RF_BENCH_CLI_REPS (5) rounds side by side of rf-predict (default: the
# compiled table when it fits), rf-predict --no-compile and scikit-learn,
# each on 100,000 query rows, one thread.  rf-predict's times are whole
# runs (process start, model load, CSV in and out); scikit-learn's are its
# predict on rows in memory (the issue's yardstick) and, as cli, the same
# way a command line goes (pickle load, CSV in, predict, CSV out).
# The rounds interleave the tools, so that a shared machine's load falls
# on all alike.  Medians of wall and CPU (user + system) seconds.  surf40k is the issue's
# forest: 40,000 training rows of the surface, 2 inputs, minimum leaf 1.
CLI_SETS=${RF_BENCH_CLI:-paper surf40k friedman}
CLI_REPS=${RF_BENCH_CLI_REPS:-5}

clock() {	# name tool cmd...: one line "name tool wall cpu"; cmd's
	n=$1 t=$2	# output is dropped
	shift 2
	/usr/bin/time -f "%e %U %S" -o "$work/clock" "$@" >/dev/null 2>&1 ||
	    return 1
	awk -v n="$n" -v t="$t" '{ print n, t, $1, $2 + $3 }' "$work/clock"
}

cli_set() {	# name mtry
	[ -f "$work/$1.train.csv" ] || case $1 in
	paper) gen_paper ;;
	friedman) gen_friedman ;;
	surf40k) gen_surface surf40k 50000
		awk 'BEGIN { srand(11); print "x1,x2"
		    for (i = 0; i < 100000; i++)
			printf "%.6f,%.6f\n", 600 + 900 * rand(), 20 + 780 * rand() }' \
		    >"$work/surf40k.query.csv" ;;
	esac
	cols=$(head -n 1 "$work/$1.train.csv" | sed 's/,[^,]*$//')
	y=$(head -n 1 "$work/$1.train.csv" | sed 's/.*,//')
	rf-train -x "$cols" -y "$y" --mtry "$2" -s 1 --no-importance \
	    -o "$work/cli.rf" "$work/$1.train.csv" >/dev/null || return 1
	rf-predict -m "$work/cli.rf" "$work/$1.query.csv" 2>"$work/e" >"$work/a" ||
	    { sed "s/^/# $1: /" "$work/e"; return 1; }
	rf-predict --no-compile -m "$work/cli.rf" "$work/$1.query.csv" 2>/dev/null \
	    >"$work/b"
	cmp -s "$work/a" "$work/b" || echo "# $1: --no-compile's output differs"
	[ $have_sk = 1 ] && { $PY "$D/skcli.py" fit "$work/$1.train.csv" 100 \
	    "$2" "$work/cli.pkl" || return 1; }
	r=0
	while [ $r -lt "$CLI_REPS" ]; do
		clock "$1" rf-predict rf-predict -m "$work/cli.rf" -j 1 \
		    "$work/$1.query.csv" || echo "# $1: rf-predict failed"
		clock "$1" no-compile rf-predict --no-compile -m "$work/cli.rf" \
		    -j 1 "$work/$1.query.csv" ||
		    echo "# $1: rf-predict --no-compile failed"
		[ $have_sk = 1 ] && $PY "$D/skcli.py" time "$work/cli.pkl" \
		    "$work/$1.query.csv" "$work/c" | awk -v n="$1" '{
		    for (i = 1; i <= NF; i++) { split($i, kv, "="); v[kv[1]] = kv[2] }
		    print n, "sk-predict", v["predict_s"], v["predict_cpu_s"]
		    print n, "sk-cli", v["cli_s"], v["cli_cpu_s"] }'
		r=$((r + 1))
	done
}

echo
echo "rf-predict, 100,000 rows, 1 thread ($CLI_REPS rounds side by side; medians):"
[ $have_sk = 1 ] || echo "# scikit-learn is missing: its rows are skipped (see above)"
if [ ! -x /usr/bin/time ]; then
	echo "# skipped: no /usr/bin/time to measure CPU time"
else
	for s in $CLI_SETS; do
		case $s in friedman) mtry=3 ;; *) mtry=1 ;; esac
		cli_set $s $mtry || echo "# $s failed"
	done >"$work/cli"
	awk '
	/^#/ { print; next }
	{ k = $1 " " $2; n[k]++; w[k, n[k]] = $3; c[k, n[k]] = $4
	  if (!($1 in seen)) { seen[$1] = 1; sets[++ns] = $1 } }
	function med(a, k,   i, j, t, v, m) {
		m = n[k]; for (i = 1; i <= m; i++) v[i] = a[k, i]
		for (i = 2; i <= m; i++) for (j = i; j > 1 && v[j - 1] > v[j]; j--) {
			t = v[j]; v[j] = v[j - 1]; v[j - 1] = t }
		return v[int((m + 1) / 2)]
	}
	END {
		printf "%-9s %-11s %8s %8s\n", "data", "tool", "wall_s", "cpu_s"
		split("rf-predict no-compile sk-predict sk-cli", tools, " ")
		for (i = 1; i <= ns; i++) for (j = 1; j <= 4; j++) {
			k = sets[i] " " tools[j]; if (!(k in n)) continue
			mw[k] = med(w, k); mc[k] = med(c, k)
			printf "%-9s %-11s %8.3f %8.3f\n", sets[i], tools[j], mw[k], mc[k] }
		print ""
		print "ratios (wall, cpu): x faster than rf-predict; no-compile/rf-predict >= 1 means the default is no slower:"
		for (i = 1; i <= ns; i++) { d = sets[i] " rf-predict"
			printf "%-9s no-compile/rf-predict %.2f, %.2f", sets[i],
			    mw[sets[i] " no-compile"] / mw[d], mc[sets[i] " no-compile"] / mc[d]
			if ((sets[i] " sk-predict") in mw)
				printf "  sk-predict/rf-predict %.2f, %.2f  sk-cli/rf-predict %.2f, %.2f",
				    mw[sets[i] " sk-predict"] / mw[d], mc[sets[i] " sk-predict"] / mc[d],
				    mw[sets[i] " sk-cli"] / mw[d], mc[sets[i] " sk-cli"] / mc[d]
			printf "\n" }
	}' "$work/cli"
fi
