#!/bin/sh
# report.sh: out/report.md from the outputs of `make figures`: the paper's
# numbers beside ours.  usage: sh data/report.sh OUTDIR > report.md
# Reads OUTDIR/paper-train.csv, tno-train.csv (rf-train key,value reports),
# paper-train-smooth.csv (rf-train --smooth's, when present),
# fig3.csv (trees,oob_mse), fig4.csv (minleaf,oob_mse) and, when present,
# OUTDIR/fig10-summary.csv (the engine model's errors), tno-fig10.csv
# (Fig. 10 on the TNO map) and fit-reports.csv (mvem-fit per engine).
#        sh data/report.sh -s MVEMSIM OUTDIR > fig10-summary.md
# The second form makes the Fig. 10 error table from OUTDIR/loadchar-map.csv,
# loadchar-rf.csv and, when present, loadchar-rf-smooth.csv with
# `mvem-sim --summary`.
set -eu
if [ "$1" = -s ]; then
	sim=$2 out=$3
	"$sim" --summary "$out/loadchar-map.csv" > "$out/summary-map.csv.tmp"
	"$sim" --summary "$out/loadchar-rf.csv" > "$out/summary-rf.csv.tmp"
	if [ -f "$out/loadchar-rf-smooth.csv" ]; then
		"$sim" --summary "$out/loadchar-rf-smooth.csv" > "$out/summary-rfs.csv.tmp"
	else
		: > "$out/summary-rfs.csv.tmp"
	fi
	cat <<EOF
## Engine model: BSFC on the load characteristics (Fig. 10)

**Data set: the SYNTHETIC paper-engine map** (speeds 800, 1000, 1200, 1400
and 1500 r/min).  mvem-sim runs each measured point to steady state with the
speed imposed and the governor holding the measured brake power.  Method 1
takes eta_i from the eta_i(lambda, n) map built from the forest's training
rows (\`mvem-sim --build-map\`, lambda from the test bed's measured
column, as a test bed's map is made), which in use meets the model's
lambda: they differ by the error of the air path mvem-fit calibrated.
Method 2 from the forest (rf:out/eta.rf), and beside it from the smooth
forest (rf:out/eta-smooth.rf, \`rf-train --smooth\` on the same split; the
paper's forest stays the one of the paper's numbers).  Error = 100 (simulated -
measured) / measured; "train" rows are the forest's training points,
"test" its held-out points.

The paper reports Method 2 within 5 % (worst case -1.45 %) and Method 1 up
to 5.96 %.

| n [r/min] | set | points | Method 1 mean abs. error [%] | Method 1 worst [%] | Method 2 mean abs. error [%] | Method 2 worst [%] | Method 2 smooth forest, mean abs. error [%] | Method 2 smooth forest, worst [%] |
|---|---|---|---|---|---|---|---|---|
EOF
	awk -F, -v a="$out/summary-map.csv.tmp" -v b="$out/summary-rfs.csv.tmp" '
		FNR == 1 { next }
		FILENAME == a { m[$1 "," $2] = $4; w[$1 "," $2] = $6; next }
		FILENAME == b { sm[$1 "," $2] = $4; sw[$1 "," $2] = $6; next }
		{ k = $1 "," $2
		  printf "| %s | %s | %d | %.2f | %+.2f | %.2f | %+.2f | %s | %s |\n", $1, $2, $3, m[k], w[k], $4, $6,
		      k in sm ? sprintf("%.2f", sm[k]) : "n/a", k in sw ? sprintf("%+.2f", sw[k]) : "n/a" }' \
	    "$out/summary-map.csv.tmp" "$out/summary-rfs.csv.tmp" "$out/summary-rf.csv.tmp"
	rm -f "$out/summary-map.csv.tmp" "$out/summary-rf.csv.tmp" "$out/summary-rfs.csv.tmp"
	for f in map rf rf-smooth; do
		[ -f "$out/loadchar-$f.csv" ] || continue
		awk -F, -v f=$f 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
			{ n++; if ($c["converged"] != 1) bad++; if ($c["limiter"] != "none") lim++ }
			END { printf "\n%s: %d points, %d not converged, %d with a limiter active.\n", \
			    f == "map" ? "Method 1" : f == "rf" ? "Method 2" : "Method 2 (smooth forest)", n, bad, lim }' "$out/loadchar-$f.csv"
	done
	exit 0
fi
out=$1

# value FILE KEY: the value of KEY in an rf-train report
value() {
	awk -F, -v k="$2" '$1 == k { print $2; found = 1 } END { if (!found) print "n/a" }' "$1"
}
# fmt X: four significant digits
fmt() {
	awk -v x="$1" 'BEGIN { if (x == "n/a") print x; else printf "%.4g\n", x }'
}

forest_table() {	# report-file label
	f=$1
	echo "| metric | ours, OOB on training rows | ours, held-out test rows | ours, training rows in-sample |"
	echo "|---|---|---|---|"
	for m in rmse mae r2 rel_mae; do
		case $m in
		rmse) name="RMSE (Eq. 6)" ;; mae) name="MAE" ;;
		r2) name="R2 (Eq. 7)" ;; rel_mae) name="relative MAE (Eq. 8)" ;;
		esac
		echo "| $name | $(fmt "$(value "$f" oob_$m)") | $(fmt "$(value "$f" test_$m)") | $(fmt "$(value "$f" train_$m)") |"
	done
	for m in rmse mae; do
		echo "| $m, normalised target (Eq. 5) | $(fmt "$(value "$f" oob_${m}_norm)") | $(fmt "$(value "$f" test_${m}_norm)") | $(fmt "$(value "$f" train_${m}_norm)") |"
	done
}

params() {
	f=$1
	echo "Rows: $(value "$f" rows) ($(value "$f" train_rows) training, $(value "$f" test_rows) test,"\
	    "seeded 8:2 split, seed $(value "$f" seed)).  Forest: $(value "$f" trees) trees,"\
	    "minleaf $(value "$f" min_leaf) (counting $(value "$f" leaf_rule)), mtry $(value "$f" mtry)"\
	    "of $(value "$f" inputs) inputs, bootstrap, target normalised by Eq. 5: $(value "$f" normalize)."
}

p=$out/paper-train.csv
cat <<HDR
# Reproduction report

Made by \`make figures\` from the data shipped in \`data/\`.  Wang, Li and Wu
(2024) publish their numbers but not their data.

## Random forest of the indicated efficiency, paper engine

**Data set: \`data/paper-engine/universal.csv\`, a SYNTHETIC stand-in for the
paper's unpublished test-bench map (Table 1 engine, 8 cylinders), not a
measurement.**  Inputs n_rpm and pe_kw, target eta_i from eta-calc
(Eq. 3-4, 11-13).

$(params "$p")

| metric | paper, training set | paper, test set | ours, OOB on training rows | ours, test rows |
|---|---|---|---|---|
| "MSE" as printed (read as RMSE, see below) | 0.0056 | 0.0059 | $(fmt "$(value "$p" oob_rmse)") | $(fmt "$(value "$p" test_rmse)") |
| MAE | 0.0038 | 0.0043 | $(fmt "$(value "$p" oob_mae)") | $(fmt "$(value "$p" test_mae)") |
| R2 | 0.9684 | 0.9612 | $(fmt "$(value "$p" oob_r2)") | $(fmt "$(value "$p" test_r2)") |

The paper's "MSE" values are larger than its MAE values, which is impossible
for a mean squared error of efficiencies near 0.45 unless it is a root mean
square error; we compare them with our RMSE.  The paper evaluates its
training set "using OOB estimation" (its Fig. 5), so our training column is
the OOB one.

All our metrics, in the target's units (eta_i) and normalised:

$(forest_table "$p")

HDR

awk -F, 'NR > 1 { t[NR - 1] = $1; e[NR - 1] = $2; n = NR - 1 }
	END {
		final = e[n]; k = n
		while (k > 1 && (e[k - 1] - final) ^ 2 <= (0.02 * final) ^ 2) k--
		printf "Parameter choice (Fig. 3): the OOB error stays within 2 %% of its "
		printf "%d-tree value (%.4g) from %d trees on; at 100 trees it is %.4g. ", t[n], final, t[k], e[100]
		printf "The paper saw its curve flatten at 80 trees and chose 100.\n"
	}' "$out/fig3.csv"
echo
awk -F, 'NR > 1 && (best == "" || $2 < best) { best = $2; at = $1 }
	NR == 2 { first = $2 }
	END {
		printf "Fig. 4: the OOB error is smallest at minleaf %d (%.4g; %.4g at minleaf 1). ", at, best, first
		printf "The paper found its minimum at minleaf 1 and chose 1.\n"
	}' "$out/fig4.csv"
echo

# kernel FILE: the kernel an rf-train --smooth report names, in words
kernel() {
	if [ "$(value "$1" bandwidth_n_rpm)" = n/a ]; then
		echo "no kernel"
	else
		echo "a kernel of sd $(value "$1" bandwidth_n_rpm) of the speed range and" \
		    "$(value "$1" bandwidth_pe_kw) of the power range"
	fi
}

s=$out/paper-train-smooth.csv
if [ -f "$s" ]; then
	cat <<SMOOTH

## The smooth forest beside the paper's forest, paper engine

The same rows and split, \`rf-train --smooth\`: 300 trees, best cuts in
the even ones and random cuts in the odd ones, grown on the residuals of a
quadratic trend unless the forest of the targets is clearly better on OOB
error, and what the forest returns at a point chosen on OOB error among
local linear and local quadratic fits on the forest's weights, with and
without a Gaussian kernel over the trees (see rf-train(1)).  Chosen:
$(value "$s" smooth), slope penalty $(value "$s" penalty), quadratic
penalty $(value "$s" penalty2), $(kernel "$s").  The paper's numbers above stay the paper's
forest's; Fig. 9 with the smooth forest is out/fig9-smooth.svg, and
Fig. 10 shows both.

| metric | paper's forest, OOB | smooth forest, OOB | paper's forest, test rows | smooth forest, test rows |
|---|---|---|---|---|
SMOOTH
	for m in rmse mae r2 rel_mae; do
		case $m in
		rmse) name="RMSE (Eq. 6)" ;; mae) name="MAE" ;;
		r2) name="R2 (Eq. 7)" ;; rel_mae) name="relative MAE (Eq. 8)" ;;
		esac
		echo "| $name | $(fmt "$(value "$p" oob_$m)") | $(fmt "$(value "$s" oob_$m)") | $(fmt "$(value "$p" test_$m)") | $(fmt "$(value "$s" test_$m)") |"
	done
fi

t=$out/tno-train.csv
cat <<TNO

## Random forest of the indicated efficiency, TNO test-bed map (measured)

**Data set: \`data/tno-40t/universal.csv\`, a steady-state fuel map measured on
a heavy-duty test bed at TNO (VECTO demo data, EUPL), friction from its
measured motoring-torque curve.**  Same settings as above.

$(params "$t")

$(forest_table "$t")
TNO

if [ -f "$out/fig10-summary.md" ]; then
	echo
	cat "$out/fig10-summary.md"
fi

# Fig. 10 on the measured TNO map (Method 2), when made
if [ -f "$out/tno-fig10.csv" ]; then
	cat <<TNOLC

## Engine model on the measured TNO map (Fig. 10, Method 2)

The TNO engine's air path is mvem-fit's scaled one (the map has no
air-path data); the forest is the one above, the smooth forest
\`rf-train --smooth\` on the same split.  BSFC error of the engine model
with the forest in the loop, speed imposed, on the speed lines with most
points (relative error in %):

TNOLC
	awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
	{ s = $c["set"]; n[s]++
	  e = $c["err_rf_pct"]; a = e < 0 ? -e : e; sum[s] += a; if (a > mx[s]) mx[s] = a
	  e = $c["err_rfs_pct"]; a = e < 0 ? -e : e; sums[s] += a; if (a > mxs[s]) mxs[s] = a }
	END { print "| set | points | forest: mean abs error % | forest: max abs error % | smooth forest: mean abs error % | smooth forest: max abs error % |"
	      print "| --- | ---: | ---: | ---: | ---: | ---: |"
	      split("train test", o, " ")
	      for (k = 1; k <= 2; k++) if ((s = o[k]) in n)
		printf "| %s | %d | %.2f | %.2f | %.2f | %.2f |\n", s == "test" ? "held out" : "trained on", n[s], sum[s] / n[s], mx[s], sums[s] / n[s], mxs[s] }' \
	    "$out/tno-fig10.csv"
fi

# The air path mvem-fit calibrated, per shipped engine, when made
if [ -f "$out/fit-reports.csv" ]; then
	cat <<FIT

## Air path calibrated by mvem-fit, every shipped engine

Mean (max) relative error in % of each output on the fitted and the
held-out points (20 % seeded hold-out, the rows rf-train holds out).  The
paper engine's air-path data are SYNTHETIC (an independent reference air
path with sensor scatter); the other engines have fuel maps only, so their
air path is scaled, not validated, and only the BSFC through the model's
fuel loop (Method 1 map of the fitted points) is compared.

FIT
	awk -F, 'NR == 1 { next }
	{ e = $1; if (!(e in seen)) { seen[e] = 1; order[++ne] = e }; v[e, $2] = $3 }
	END {
		split("boost air lambda t_em n_tc t_im bsfc", o, " ")
		printf "| engine | regime |"
		for (k = 1; k <= 7; k++) printf " %s fitted | %s held out |", o[k], o[k]
		printf "\n| --- | --- |"
		for (k = 1; k <= 7; k++) printf " ---: | ---: |"
		printf "\n"
		for (i = 1; i <= ne; i++) {
			e = order[i]
			printf "| %s | %s |", e, v[e, "regime"] ~ /measurements/ ? "fitted" : "scaled"
			for (k = 1; k <= 7; k++) for (s = 0; s < 2; s++) {
				set = s ? "holdout" : "fit"
				m = v[e, o[k] "_" set "_mean_pct"]
				printf " %s |", m == "" ? "" : sprintf("%.2f (%.1f)", m, v[e, o[k] "_" set "_max_pct"])
			}
			printf "\n"
		}
	}' "$out/fit-reports.csv"
fi
