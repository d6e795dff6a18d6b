#!/bin/sh
# Reproducibility: every output of TOOL is byte-identical across two runs,
# across -j values (tools with threads), and under another locale
# (de_DE, comma decimal, compiled into $B/loc by the case's skip) and other
# time zones.  Prints one line per comparison.
# usage: sh repro.sh TOOL   (run by tests/matrix/repro-TOOL/cmd)
set -u
tool=$1
PE=$DATA/paper-engine
pts=$PWD/points.csv
printf 'n_rpm,pe_kw,bsfc_g_kwh\n1500,647,206.5\n1000,50,300\n1200,300,210\n1400,500,205\n' >"$pts"

# The runs of each tool: one command per line, $J standing for the
# thread option where the tool has one.
case $tool in
eta-calc) runs='eta-calc -e $PE/engine.conf $PE/universal.csv
eta-calc -e $PE/engine.conf --normalize n_rpm,pe_kw --norm-out norm.csv $PE/universal.csv'
	threads= ;;
mvem-sim) runs='mvem-sim --load-char $J -e $PE/engine.conf --eta const:0.45 $pts
mvem-sim --build-map -e $PE/engine.conf $PE/universal.csv'
	threads="-j1 -j2 -j4" ;;
svg-plot) runs='svg-plot line -x n_rpm -y pe_kw,bsfc_g_kwh $PE/universal.csv
svg-plot contour $PE/universal.csv'
	threads= ;;
rf-train) runs='rf-train -x n_rpm,pe_kw -y eta_i -n 20 $J -o model.rf $tr
rf-train -x n_rpm,pe_kw -y eta_i -n 10 $J --holdout 0.2 --cv 3 $tr
rf-train -x n_rpm,pe_kw -y eta_i $J --sweep minleaf=1:4 -n 10 $tr'
	threads="-j1 -j2 -j3 -j8" ;;
rf-predict) runs='rf-predict -m $mod $J --spread --quantiles 0.1,0.9 $tr
rf-predict -m $mod $J --eval $tr'
	threads="-j1 -j2 -j8" ;;
bsfc-grid) runs='bsfc-grid -e $PE/engine.conf -m $mod
bsfc-grid -e $PE/engine.conf -m $mod --optimum
bsfc-grid -e $PE/engine.conf --measured $PE/universal.csv --matrix'
	threads= ;;
*) echo "repro: unknown tool '$tool'" >&2; exit 2 ;;
esac

# a training table (eta-calc's output) and a model for the tools using one
tr=$PWD/train.csv mod=$PWD/eta.rf
case $tool in rf-*|bsfc-grid)
	LC_ALL=C eta-calc -e "$PE/engine.conf" "$PE/universal.csv" >"$tr"
	LC_ALL=C rf-train -x n_rpm,pe_kw -y eta_i -n 10 -o "$mod" "$tr" >/dev/null ;;
esac

# run ENV... : every run of the tool, its stdout and files into dir $out
go() {
	rm -rf "$out" && mkdir -p "$out" && (
		cd "$out" && k=0
		echo "$runs" | while IFS= read -r cmd; do
			k=$((k + 1))
			env "$@" sh -c "PE=$PE pts=$pts tr=$tr mod=$mod J='$J'; $cmd" >"stdout-$k" 2>"stderr-$k"
			echo "exit $?" >>"stdout-$k"
		done)
}

J=${threads%% *}
out=ref go LC_ALL=C TZ=UTC
for f in ref/stdout-*; do
	[ "$(tail -n 1 "$f")" = "exit 0" ] ||
	    echo "not ok $tool: run ${f#ref/stdout-} failed: $(head -n 1 "ref/stderr-${f#ref/stdout-}")"
done
out=again go LC_ALL=C TZ=UTC
if diff -r ref again >/dev/null; then echo "ok $tool: two runs identical"
else echo "not ok $tool: two runs differ"; fi
out=loc go LOCPATH=$B/loc LC_ALL=de_DE.UTF-8 LANG=de_DE.UTF-8 TZ=Asia/Kathmandu
if diff -r ref loc >/dev/null; then echo "ok $tool: de_DE locale, TZ=Asia/Kathmandu identical"
else echo "not ok $tool: de_DE locale or TZ changes the output"; fi
out=tz go LC_ALL=C TZ=America/St_Johns
if diff -r ref tz >/dev/null; then echo "ok $tool: TZ=America/St_Johns identical"
else echo "not ok $tool: TZ changes the output"; fi
for J in ${threads#* }; do
	out=j go LC_ALL=C TZ=UTC
	if diff -r ref j >/dev/null; then echo "ok $tool: $J identical to ${threads%% *}"
	else echo "not ok $tool: $J differs from ${threads%% *}"; fi
done
