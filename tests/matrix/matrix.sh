#!/bin/sh
# The bad-input matrix: run TOOL against every malformed-input class and
# print one line per cell, "ok TOOL CLASS: outcome" when the outcome is
# the expected one (tests/matrix/cells), else "not ok ...".  On an error
# every cell also requires: no core dump (status < 128), exactly one line
# on stderr naming the file (and the line where one is expected), no file
# left behind in the working directory, and an empty stdout unless the
# tool streams (its man page says rows before an error are written).
# usage: sh matrix.sh TOOL   (run by tests/matrix/TOOL/cmd, PATH set)
set -u
tool=$1
here=$(cd "$(dirname "$0")" && pwd)
DATA=${DATA:-$here/../../data}
PE=$DATA/paper-engine
work=$(mktemp -d "${TMPDIR:-/tmp}/mvem-matrix.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM

# Per tool: the valid table (header, row 2, row 3), the fields of speed,
# power and BSFC (0: none), whether it streams, and how to run it on a
# table ($1) in the current directory; whether it passes input columns
# through.
streams=0 passes=0 fspeed=1 fpower=2 fbsfc=3 engine= model= scenario=0 more=
M="-m m.rf"	# model option, for the tools that read one
case $tool in
eta-calc)
	hdr=n_rpm,pe_kw,bsfc_g_kwh row2=1500,647,206.5 row3=1000,300,210
	streams=1 passes=1 engine=1
	run() { eta-calc -e e.conf "$1"; } ;;
mvem-sim)
	hdr=t_s,n_set_rpm,load_nm row2=0,1500,1000 row3=0.5,1500,1200
	fspeed=2 fpower=3 fbsfc=0 engine=1 scenario=1
	model=1
	run() {
		case $class in
		model-*) mvem-sim -e e.conf --eta rf:m.rf --interval 0.25 "$1" ;;
		*) mvem-sim -e e.conf --eta const:0.45 --interval 0.25 "$1" ;;
		esac; } ;;
svg-plot)
	hdr=n_rpm,pe_kw,bsfc_g_kwh row2=1500,647,206.5 row3=1000,300,210
	run() { svg-plot line -x n_rpm -y pe_kw "$1"; } ;;
rf-train)
	hdr=n_rpm,pe_kw,bsfc_g_kwh row2=1500,647,206.5 row3=1000,300,210
	more="1200,400,205"
	run() { rf-train -x n_rpm,pe_kw -y bsfc_g_kwh -n 2 -o out.rf "$1"; } ;;
rf-predict)	# rows inside the envelope of the model (first rows of the map)
	hdr=n_rpm,pe_kw,bsfc_g_kwh row2=800,100,250 row3=850,200,220
	streams=1 passes=1 model=1 fbsfc=0
	run() { rf-predict -m m.rf "$1"; } ;;
bsfc-grid)	# the table is a measured map: two points on each of two lines
	hdr=n_rpm,pe_kw,bsfc_g_kwh row2=1500,647,206.5 row3=1500,300,210
	more="1000,300,210
1000,200,220"
	engine=1 model=1
	run() {
		case $class in
		model-*) bsfc-grid -e e.conf -m m.rf --speed 800:850:50 \
		    --power 100:200:100 ;;
		*) bsfc-grid -e e.conf --measured "$1" --speed 1000:1500:250 \
		    --power 200:600:200 ;;
		esac; } ;;
*)
	echo "matrix: unknown tool '$tool'" >&2
	exit 2 ;;
esac

# field N of a comma list replaced by text
subst() {	# list n text
	echo "$1" | awk -F, -v OFS=, -v n="$2" -v t="$3" '{ $n = t; print }'
}

# Write the input of class $1 to in.csv (and e.conf); echo the class's
# line of interest for messages.
make_input() {
	cp "$PE/engine.conf" e.conf && cp "$PE/full-load.csv" .
	[ -z "$model" ] || cp "$work/m.rf" m.rf
	case $1 in
	empty) : >in.csv ;;
	header-only) echo "$hdr" >in.csv ;;
	missing-column) printf '%s\n%s\n' "$(subst "$hdr" $fspeed zz)" "$row2" >in.csv ;;
	duplicate-column)
		c=$(echo "$hdr" | cut -d, -f$fspeed)
		v=$(echo "$row2" | cut -d, -f$fspeed)
		printf '%s,%s\n%s,%s\n' "$hdr" "$c" "$row2" "$v" >in.csv ;;
	ragged-row) printf '%s\n%s\n%s\n' "$hdr" "$row2" "${row3%,*}" >in.csv
		extra ;;
	unterminated-quote) printf '%s\n%s\n"%s\n' "$hdr" "$row2" "$row3" >in.csv ;;
	embedded-nul) printf '%s\n%s\n%s\0%s\n' "$hdr" "$row2" "${row3%,*}" \
	    "${row3##*,}" >in.csv; extra ;;
	non-numeric) bad $fspeed abc ;;
	overflow) bad $fspeed 1e999 ;;
	nan) bad $fspeed NaN ;;
	inf) bad $fspeed inf ;;
	negative-speed) bad $fspeed -1000 ;;
	zero-speed) bad $fspeed 0 ;;
	zero-power) bad $fpower 0 ;;
	negative-power) bad $fpower -300 ;;
	zero-bsfc) bad $fbsfc 0 ;;
	huge-line)	# a 10 MB pass-through field
		[ -f "$work/10mb" ] || head -c 10000000 /dev/zero | tr '\0' x >"$work/10mb"
		{ printf '%s,note\n%s,a\n%s,' "$hdr" "$row2" "$row3"
		  cat "$work/10mb"; echo
		  [ -z "$more" ] || echo "$more" | sed 's/$/,b/'; } >in.csv ;;
	crlf-bom) good; mv in.csv lf.csv
		{ printf '\357\273\277'; sed 's/$/\r/' lf.csv; } >in.csv ;;
	engine-unknown-key) good; echo "bogus_key = 1" >>e.conf ;;
	engine-missing-key) good; grep -v '^lhv_kj_kg' "$PE/engine.conf" >e.conf ;;
	engine-out-of-range) good
		sed 's/^lhv_kj_kg *=.*/lhv_kj_kg = 5/' "$PE/engine.conf" >e.conf ;;
	time-backwards) printf '%s\n%s\n%s\n' "$hdr" "$(subst "$row2" 1 1)" \
	    "$(subst "$row3" 1 0)" >in.csv ;;
	model-other-version) good
		sed '1s/^\(mvem-rf-model\) [0-9]*$/\1 999/' "$work/m.rf" >m.rf ;;
	model-truncated) good ;;	# see truncations()
	esac
}
good() { printf '%s\n%s\n%s\n' "$hdr" "$row2" "$row3" >in.csv; extra; }
extra() { [ -z "$more" ] || echo "$more" >>in.csv; }
bad() {	# field text: row 3 with field replaced
	[ "$1" = 0 ] && { good; return; }
	printf '%s\n%s\n%s\n' "$hdr" "$row2" "$(subst "$row3" "$1" "$2")" >in.csv
	extra
}

# The file a class's message must name, and the line (- for none).
where() {
	case $1 in
	engine-unknown-key) echo "e.conf $(wc -l <e.conf)" ;;
	engine-out-of-range) echo "e.conf $(grep -n '^lhv_kj_kg' e.conf | cut -d: -f1)" ;;
	engine-missing-key) echo "e.conf -" ;;
	empty) echo "in.csv 1" ;;
	model-*) echo "m.rf -" ;;
	header-only|missing-column|duplicate-column) echo "in.csv -" ;;
	*) echo "in.csv 3" ;;
	esac
}

# Run one cell; print its outcome as "exit S[, message at FILE:L]..."
cell() {	# class expected
	class=$1 want=$2	# class is seen by run()
	rm -rf "$work/c" && mkdir "$work/c" && cd "$work/c" || exit 1
	make_input "$class"
	ls >"$work/before"
	run in.csv >"$work/out" 2>"$work/err"
	st=$?
	ls >"$work/after"
	set -- $(where "$class")
	file=$1 line=$2
	got="exit $st"
	why=
	if [ $st -ge 128 ]; then
		why="$why, killed by a signal"
	elif [ $st -ne 0 ]; then
		nl=$(wc -l <"$work/err")
		first=$(head -n 1 "$work/err")
		case $first in
		"$tool: $file:"[0-9]*": "*)
			l=${first#"$tool: $file:"}; l=${l%%:*}
			[ "$file" = e.conf ] && [ "$l" = "$line" ] && l="<its line>"
			got="$got, message at $file:$l" ;;
		"$tool: $file: "*) got="$got, message names $file" ;;
		*) got="$got, message '$(echo "$first" | cut -c1-60)'" ;;
		esac
		[ "$nl" -eq 1 ] || why="$why, $nl lines on stderr"
		[ -s "$work/out" ] && [ $streams = 0 ] && why="$why, partial stdout"
		cmp -s "$work/before" "$work/after" || why="$why, file left behind"
	else
		case $class in
		crlf-bom) run lf.csv >"$work/lf.out" 2>/dev/null
			cmp -s "$work/out" "$work/lf.out" || why="$why, output differs from LF input" ;;
		huge-line) [ $passes = 0 ] || [ "$(wc -c <"$work/out")" -gt 10000000 ] ||
			why="$why, the 10 MB field is not in the output" ;;
		esac
	fi
	case $want in
	1:F) exp="exit 1, message names $file" ;;
	1:L) exp="exit 1, message at $file:$line"
	     [ "$file" = e.conf ] && exp="exit 1, message at $file:<its line>"
	     [ "$line" = - ] && exp="exit 1, message names $file" ;;
	*) exp=$want ;;
	esac
	cd "$work"
	if [ "$got" = "$exp" ] && [ -z "$why" ]; then
		echo "ok $tool $class: $got"
	else
		echo "not ok $tool $class: $got$why; expected $exp"
	fi
}

# Every truncation of the model at a multiple of 10 bytes is refused: exit
# 1, one message naming the model, nothing on stdout.
truncations() {
	size=$(wc -c <"$work/m.rf")
	k=10 n=0 bad=
	rm -rf "$work/c" && mkdir "$work/c" && cd "$work/c" || exit 1
	class=model-truncated
	make_input model-truncated
	while [ $k -lt "$size" ]; do
		head -c $k "$work/m.rf" >m.rf
		run in.csv >"$work/out" 2>"$work/err"
		st=$?
		n=$((n + 1))
		l1= l2=
		{ IFS= read -r l1; IFS= read -r l2; } <"$work/err"
		case $st:$l1:$l2 in
		"1:$tool: m.rf: "*:) [ -s "$work/out" ] || { k=$((k + 10)); continue; } ;;
		esac
		bad="at $k bytes: exit $st, $l1"
		break
	done
	cd "$work"
	if [ -z "$bad" ]; then
		echo "ok $tool model-truncated: every tenth byte refused"
	else
		echo "not ok $tool model-truncated: $bad"
	fi
}

# The model of the model cells: one small tree of eta_i(n_rpm, pe_kw)
# on the first 24 rows of the paper engine's map.
if [ -n "$model" ]; then
	eta-calc -e "$PE/engine.conf" "$PE/universal.csv" | head -n 25 >"$work/t.csv"
	rf-train -x n_rpm,pe_kw -y eta_i -n 1 -o "$work/m.rf" "$work/t.csv" \
	    >/dev/null || exit 1
fi

classes="empty header-only missing-column duplicate-column ragged-row
unterminated-quote embedded-nul non-numeric overflow nan inf negative-speed
zero-speed zero-power negative-power zero-bsfc huge-line crlf-bom"
[ -n "$engine" ] && classes="$classes engine-unknown-key engine-missing-key
engine-out-of-range"
[ $scenario = 1 ] && classes="$classes time-backwards"
[ -n "$model" ] && classes="$classes model-other-version model-truncated"
for c in $classes; do
	want=$(awk -v t="$tool" -v c="$c" '$1 == t && $2 == c { print $3; exit }' \
	    "$here/cells")
	case $want in
	"") want="1:L" ;;		# the default: an error at its place
	n/a) echo "ok $tool $c: n/a"; continue ;;
	ok) want="exit 0" ;;
	esac
	if [ "$c" = model-truncated ]; then
		truncations
	else
		cell "$c" "$want"
	fi
done
