#!/bin/sh
# mvem-fit against the targets of issue 11: the paper engine fitted on a
# seeded 80 % of its 290 points, for several seeds; the held-out mean and
# largest relative errors per output (the targets: boost 1.5 / 4.5 %, air
# and lambda 2.0 / 6.0 %, exhaust temperature in kelvin 1.2 / 3.6 %,
# turbocharger speed 2.5 / 7.5 %), the fit's time on one core (target
# 10 s) and a load characteristic of about 100 points (target 0.1 s).
# Then the fuel-map regime on the four shipped fuel maps (targets: every
# map point converges; at full load lambda 1.3-2.4, boost below 4 bar,
# exhaust below 750 C, the compressor inside its map; Method 2 BSFC error
# at most 5 % at every point), with the paper's forest and with
# rf-train --smooth, both on the same seeded 80 % of the points, and
# (max all) both on all of them, as a shipped forest is.
set -u
PATH=$B/bin:$PATH
D=$TOP/data/paper-engine
work=$(mktemp -d "${TMPDIR:-/tmp}/mvem-bench-fit.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
printf '%-6s %-7s %10s %10s %10s %10s %10s\n' seed set boost air lambda t_em n_tc
for s in 20240101 1 2 3 4; do
	mvem-fit -j 1 -s $s --holdout 0.2 --report "$work/r.csv" -e "$D/base.conf" \
	    "$D/universal.csv" > /dev/null || exit 1
	for set in holdout fit; do
		awk -F, -v s=$s -v set=$set '{ v[$1] = $2 }
		END { printf "%-6s %-7s", s, set
			split("boost air lambda t_em n_tc", o, " ")
			for (k = 1; k <= 5; k++) printf " %4.2f/%4.2f", v[o[k] "_" set "_mean_pct"], v[o[k] "_" set "_max_pct"]
			printf "\n" }' "$work/r.csv"
	done
done
echo "# mean/max relative error in %; seed 20240101 is the shipped engine's"
t=$( { /usr/bin/time -f %U mvem-fit -j 1 --holdout 0.2 -e "$D/base.conf" "$D/universal.csv" > /dev/null; } 2>&1 | tail -n 1)
echo "fit of the paper engine, one thread: $t s of CPU"
awk -F, '/^#/ || NR % 3 == 0 || /^n_rpm/' "$D/universal.csv" > "$work/p.csv"
n=$(($(wc -l < "$work/p.csv") - 1))
t=$( { /usr/bin/time -f %e mvem-sim --load-char -e "$D/engine.conf" --eta const:0.45 \
    --speeds 800,850,900,950,1000,1050,1100,1150,1200,1250,1300,1350,1400,1450,1500 \
    "$work/p.csv" > /dev/null; } 2>&1 | tail -n 1)
echo "load characteristic of $n points: $t s wall"

echo
echo "fuel-map regime: Method 2 (forest in the loop, speed imposed) on every map point"
printf '%-34s %-6s %5s %5s %9s %9s %5s %9s %11s %6s %6s %6s %9s\n' engine forest pts conv \
    "max fit" "max held" ">5%" "max all" "lambda fl" "l >n_r" "p_im" "t_em" "mu fl"
grep -v '^#' "$TOP/data/engines.list" | grep -v '^paper-engine/' |
while read -r base pts out; do
	e=$TOP/data/$out u=$TOP/data/$pts
	eta-calc -e "$e" "$u" > "$work/eta.csv" 2> /dev/null || exit 1
	# every measured speed, rounded: one line each
	sp=$(awk -F, '/^#/ || /^n_rpm/ { next } { printf "%.0f\n", $1 }' "$u" |
	    sort -n -u | paste -s -d, -)
	fl=$(sed -n 's/^full_load_curve = \([^ #]*\).*/\1/p' "$e")
	fl=$(dirname "$e")/$fl
	nr=$(sed -n 's/^rated_speed_rpm = \([^ #]*\).*/\1/p' "$e")
	for kind in paper smooth; do
		opt=; [ $kind = smooth ] && opt=--smooth
		rf-train -x n_rpm,pe_kw -y eta_i --holdout 0.2 $opt -o "$work/f.rf" \
		    --split-out "$work/split.csv" "$work/eta.csv" > /dev/null || exit 1
		mvem-sim --load-char -e "$e" --eta "rf:$work/f.rf" --speeds "$sp" \
		    --speed-tol 0.5 "$work/split.csv" > "$work/lc.csv" 2> /dev/null
		# the forest of all the points: its largest error
		rf-train -x n_rpm,pe_kw -y eta_i $opt -o "$work/fa.rf" \
		    "$work/eta.csv" > /dev/null || exit 1
		mall=$(mvem-sim --load-char -e "$e" --eta "rf:$work/fa.rf" \
		    --speeds "$sp" --speed-tol 0.5 "$work/eta.csv" 2> /dev/null |
		    awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
		    { a = $c["err_pct"]; if (a < 0) a = -a; if (a > m) m = a }
		    END { printf "%.2f", m }')
		awk -F, -v name="${out%.conf}" -v kind=$kind -v fl="$fl" -v nr="$nr" -v mall="$mall" '
		# the full-load curve pe_max(n): a point within 10 % of it is
		# at full load (as mvem-fit takes it)
		function pmax(n,   j) { if (n <= cx[1]) return cy[1]
			for (j = 2; j <= nc_; j++) if (n <= cx[j])
				return cy[j-1] + (cy[j] - cy[j-1]) * (n - cx[j-1]) / (cx[j] - cx[j-1])
			return cy[nc_] }
		BEGIN { while ((getline l < fl) > 0) { if (l ~ /^#/) continue
			split(l, f, ","); if (f[1] == "n_rpm") { for (j = 1; j in f; j++) h[f[j]] = j; continue }
			nc_++; cx[nc_] = f[1]; cy[nc_] = f[h["pe_max_kw"]] } }
		NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; next }
		{ n++; if ($c["converged"] == 1) nc++
		  a = $c["err_pct"]; if (a < 0) a = -a; if (a > 5) over++
		  if ($c["set"] == "test") { if (a > mt) mt = a } else if (a > mf) mf = a
		  if ($c["p_im_bar"] > pim) pim = $c["p_im_bar"]
		  if ($c["t_em_c"] > tem) tem = $c["t_em_c"]
		  # full load up to the rated speed; above it, on the governor
		  # line, apart
		  if ($c["pe_kw"] >= 0.9 * pmax($c["n_rpm"])) {
			if ($c["n_rpm"] > 1.005 * nr) {
				if ($c["lambda"] > lgov) lgov = $c["lambda"]
				next
			}
			nfl++
			if ($c["lambda"] < lmin || nfl == 1) lmin = $c["lambda"]
			if ($c["lambda"] > lmax) lmax = $c["lambda"]
			if ($c["mu"] < mmin || nfl == 1) mmin = $c["mu"]
			if ($c["mu"] > mmax) mmax = $c["mu"] } }
		END {
		  printf "%-34s %-6s %5d %5d %8.2f%% %8.2f%% %5d %8s%% %5.2f-%-5.2f %6.2f %6.2f %6.0f %4.2f-%-4.2f\n",
		      name, kind, n, nc, mf, mt, over, mall, lmin, lmax, lgov, pim, tem, mmin, mmax }' "$work/lc.csv"
	done
done
echo "# lambda and mu over the full-load points (within 10 % of the curve) up to"
echo "# the rated speed; l >n_r the largest lambda at full load above it;"
echo "# p_im [bar] and t_em [C] the largest over the map; errors relative, in %;"
echo "# max all: the largest error with the forest grown on every map point"
