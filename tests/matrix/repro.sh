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
*) echo "repro: unknown tool '$tool'" >&2; exit 2 ;;
esac

# run ENV... : every run of the tool, its stdout and files into dir $out
go() {
	rm -rf "$out" && mkdir -p "$out" && (
		cd "$out" && k=0
		echo "$runs" | while IFS= read -r cmd; do
			k=$((k + 1))
			env "$@" sh -c "PE=$PE pts=$pts J='$J'; $cmd" >"stdout-$k" 2>"stderr-$k"
			echo "exit $?" >>"stdout-$k"
		done)
}

J=${threads%% *}
out=ref go LC_ALL=C TZ=UTC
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
