#!/bin/sh
# smooth.sh: smooth forests against the best smoothers on the shipped real
# maps, side by side in one run: 5 x 5-fold cross-validation of eta_i
# (inputs n_rpm, pe_kw), the same folds for every method.
# usage: make bench BENCH=smooth   (or sh tests/bench/smooth.sh, B and TOP set)
# Environment: SMOOTH_BENCH_MAPS (all four) map names; SMOOTH_BENCH_REFS
# (1) 0 skips the references; SMOOTH_BENCH_TRUTH and SMOOTH_BENCH_BIG (1)
# 0 skip the paper-engine truth and the large surface; SMOOTHCV_SEED
# (1000) the first forest's seed of the cross-validation (the folds stay).
# Installs nothing:
# see the message printed when a reference is missing.
# Methods: the paper's forest (plain), rf-train --smooth (the library
# call rf-train makes: rf_smooth_train of the mixed forest, 300 trees),
# smooth:P:n=100 (what --smooth was before: 100 trees, the forest of lower
# OOB MSE of the two below), smooth:t
# the same without the forest of the trend's residuals (what --smooth
# was before it), smooth:V the mean of the two forests --smooth chooses
# between (not in rf-train: a model of one forest), smooth:b on the
# best-split forest (what --smooth was before the mixed forest, and
# --smooth --split best is),
# smooth:r and smooth:h on random-split and on honest trees, the single
# variants, scikit-learn's GaussianProcessRegressor (constant x
# anisotropic Matern 5/2 + white noise, 5 restarts) and R mgcv's
# gam(y ~ s(n, p), method = "REML").  Errors are |pred - y| / y of each
# held-out row, once per repetition: the mean, p95 and max in %; the
# "# where" lines split the mean by load and speed (where.awk).  Then the
# paper engine against its truth (paper-truth.awk) and the 80,000-row
# surface.
set -u
B=${B:-build}
TOP=${TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
MAPS=${SMOOTH_BENCH_MAPS:-tno-40t generic_40t_long_haul_truck generic_12t_delivery_truck demo_12t_engine}
REFS=${SMOOTH_BENCH_REFS:-1}
PY=/usr/bin/python3
D=$TOP/tests/bench/smooth
work=$(mktemp -d "${TMPDIR:-/tmp}/smooth-bench.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
PATH=$B/bin:$PATH
export PATH LC_ALL=C

cc -O2 -std=c11 $(for p in base forest engine mvem plot; do printf -- "-I%s/lib/%s " "$TOP" $p; done) \
    -o "$work/smoothcv" "$D/smoothcv.c" "$B/libmvem.a" -lm -lpthread || exit 1
have_gp=0 have_gam=0
if [ "$REFS" = 1 ]; then
	[ -x $PY ] && $PY -c 'import sklearn' 2>/dev/null && have_gp=1
	command -v Rscript >/dev/null 2>&1 && Rscript -e 'library(mgcv)' >/dev/null 2>&1 && have_gam=1
	[ $have_gp = 0 ] && echo "# skipped: the GP reference (scikit-learn under $PY not found)"
	[ $have_gam = 0 ] && echo "# skipped: the GAM reference (R with mgcv not found)"
	if [ $have_gp = 0 ] || [ $have_gam = 0 ]; then
		echo "# install them with"
		echo "#   apt-get update && apt-get install -y python3-sklearn r-cran-mgcv"
	fi
else
	echo "# references skipped (SMOOTH_BENCH_REFS=0)"
fi

# map name -> engine definition and universal characteristic
files() {
	case $1 in
	tno-40t) conf=$TOP/data/tno-40t/engine.conf uni=$TOP/data/tno-40t/universal.csv ;;
	*) conf=$TOP/data/vecto/$1.conf uni=$TOP/data/vecto/$1-universal.csv ;;
	esac
}

METHODS="plain smooth:P:n=100 smooth:b smooth:t smooth smooth:V smooth:r smooth:h local-linear local-quadratic leaf-linear:l=5"
printf '%-30s %6s %-22s %8s %7s %7s\n' map points method mean_pct p95_pct max_pct
for map in $MAPS; do
	files "$map"
	eta-calc -e "$conf" "$uni" | awk -F, '
	    /^#/ { next }
	    !h { for (i = 1; i <= NF; i++) c[$i] = i; h = 1; next }
	    { print $c["n_rpm"], $c["pe_kw"], $c["eta_i"] }' > "$work/$map.txt" || exit 1
	npts=$(wc -l < "$work/$map.txt" | tr -d ' ')
	"$work/smoothcv" "$work/$map.txt" "$work/$map.folds" $METHODS > "$work/$map.pred" || exit 1
	[ $have_gp = 1 ] && { $PY "$D/gp.py" "$work/$map.txt" "$work/$map.folds" >> "$work/$map.pred" || exit 1; }
	[ $have_gam = 1 ] && { Rscript "$D/gam.R" "$work/$map.txt" "$work/$map.folds" >> "$work/$map.pred" || exit 1; }
	awk -f "$D/agg.awk" "$work/$map.txt" "$work/$map.pred" > "$work/$map.agg"
	awk -v map="$map" -v n="$npts" '{ printf "%-30s %6s %-22s %8s %7s %7s\n", map, n, $1, $2, $3, $4 }' "$work/$map.agg"
	# where the errors sit: by load and speed, held-out mean in %
	awk -v methods=plain,smooth:P:n=100,smooth:t,smooth,gp,gam -f "$D/where.awk" "$work/$map.txt" "$work/$map.pred"
	# the target: rf-train --smooth no worse than the better smoother
	awk -v map="$map" '
	    { mean[$1] = $2; p95[$1] = $3 }
	    END {
		bm = 1e9; bp = 1e9
		if ("gp" in mean) { bm = mean["gp"]; bp = p95["gp"] }
		if ("gam" in mean) { if (mean["gam"] < bm) bm = mean["gam"]; if (p95["gam"] < bp) bp = p95["gam"] }
		if (bm == 1e9) { printf "# %s: no reference to compare with\n", map; exit }
		printf "# %s: smooth %.3f %% vs best reference %.3f %% (%s), p95 %.2f vs %.2f (%s)\n", map,
		    mean["smooth"], bm, mean["smooth"] <= bm ? "reached" : sprintf("short by %.3f", mean["smooth"] - bm),
		    p95["smooth"], bp, p95["smooth"] <= bp ? "reached" : sprintf("short by %.2f", p95["smooth"] - bp)
	    }' "$work/$map.agg"
done

# The synthetic paper engine against its noise-free truth: a map made to
# data/README's recipe (paper-truth.awk: the shipped map's own generator
# is not in the repository), scattered as the shipped one (2 r/min, 0.2 %
# torque, 0.4 % BSFC), five scatter seeds; each forest's BSFC from
# bsfc-grid over the envelope from 10 % load (the map's lowest; below it
# the forests extrapolate) and over the whole envelope, against the truth
# at the same grid points.  Target: mean <= 0.30 % from 10 % load.
# SMOOTH_BENCH_TRUTH=0 skips it.
if [ "${SMOOTH_BENCH_TRUTH:-1}" = 1 ]; then
	E=$TOP/data/paper-engine/base.conf
	printf '%-22s %-24s %9s %8s %9s %8s\n' set method mean_pct max_pct \
	    mean_all max_all
	for opt in plain --smooth+--split+best --smooth; do
		o=; [ "$opt" = plain ] || o=$(echo "$opt" | tr + ' ')
		for seed in 1 2 3 4 5; do
			awk -v mode=points -v seed=$seed -f "$D/paper-truth.awk" |
			    eta-calc -e "$E" --inverse | awk -F, -f "$D/scatter.awk" |
			    eta-calc -e "$E" > "$work/pt.csv" || exit 1
			rf-train -x n_rpm,pe_kw -y eta_i $o -o "$work/pt.rf" \
			    "$work/pt.csv" > /dev/null || exit 1
			for lo in 0.1 0; do
				bsfc-grid -e "$E" -m "$work/pt.rf" --min-load $lo \
				    2>/dev/null | awk -F, -v mode=eta \
				    -f "$D/paper-truth.awk" | awk -F, 'NR == 1 {
				    print "n_rpm,pe_kw,bsfc_pred,eta_i"; next }
				    { print $1 "," $2 "," $4 "," $5 }' |
				    eta-calc -e "$E" --inverse | awk -F, -v lo=$lo '
				    NR > 1 { e = ($3 - $NF) / $NF; e = e < 0 ? -e : e
					s += e; n++; if (e > m) m = e }
				    END { printf "%s %.6f %.6f\n", lo, s / n, m }'
			done
		done | awk -v m="$opt" '
		    { s[$1] += $2; if ($3 > x[$1]) x[$1] = $3; n[$1]++ }
		    END { printf "%-22s %-24s %9.3f %8.2f %9.3f %8.2f\n",
			"paper-truth (5 seeds)", m, 100 * s[0.1] / n[0.1],
			100 * x[0.1], 100 * s[0] / n[0], 100 * x[0] }'
	done
fi

# The large synthetic surface of the rf bench (80,000 training rows, 20,000
# test rows): test MSE and times of the plain forest and rf-train --smooth,
# one run each (SMOOTH_BENCH_BIG=0 skips it).
[ "${SMOOTH_BENCH_BIG:-1}" = 1 ] || exit 0
awk -v n=100000 'BEGIN { srand(42); print "x1,x2,y"
    for (i = 0; i < n; i++) { a = rand(); b = rand()
	z = sqrt(-2 * log(rand() + 1e-300)) * cos(6.283185307 * rand())
	y = 0.45 - 0.05 * (a - 0.6)^2 - 0.08 * (b - 0.7)^2
	y += 0.02 * a * b + 0.005 * z
	printf "%.6f,%.6f,%.8f\n", 600 + 900 * a, 20 + 780 * b, y } }' > "$work/surf.csv"
head -n 80001 "$work/surf.csv" > "$work/surf.train.csv"
{ head -n 1 "$work/surf.csv"; tail -n +80002 "$work/surf.csv"; } > "$work/surf.test.csv"
printf '%-10s %-24s %14s %8s %9s\n' set method test_mse train_s predict_s
for opt in plain --smooth+--split+best --smooth; do
	o=; [ "$opt" = plain ] || o=$(echo "$opt" | tr + ' ')
	t0=$(date +%s.%N)
	rf-train -x x1,x2 -y y --no-importance -o "$work/surf.rf" $o "$work/surf.train.csv" > "$work/surf.rep" || exit 1
	t1=$(date +%s.%N)
	rf-predict -m "$work/surf.rf" --eval "$work/surf.test.csv" > "$work/surf.eval" 2>/dev/null || exit 1
	t2=$(date +%s.%N)
	awk -F, -v m="$opt" -v a="$t0" -v b="$t1" -v c="$t2" '$1 == "mse" { mse = $2 }
	    END { printf "%-10s %-24s %14.6g %8.2f %9.2f\n", "surf-80k", m, mse, b - a, c - b }' "$work/surf.eval"
	grep -E '^smooth,' "$work/surf.rep" | sed 's/^/# chosen: /'
done
