#!/bin/sh
# mvem-fit against the targets of issue 11: the paper engine fitted on a
# seeded 80 % of its 290 points, for several seeds; the held-out mean and
# largest relative errors per output (the targets: boost 1.5 / 4.5 %, air
# and lambda 2.0 / 6.0 %, exhaust temperature in kelvin 1.2 / 3.6 %,
# turbocharger speed 2.5 / 7.5 %), the fit's time on one core (target
# 10 s) and a load characteristic of about 100 points (target 0.1 s).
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
