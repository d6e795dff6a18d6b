#!/bin/sh
# Valgrind memcheck on a sample of tool runs: zero errors and zero leaks.
# A run that succeeds must free everything (nothing in use at exit); a run
# that ends on a data or usage error (die, exit 1 or 2) may leave blocks
# that are still reachable, but nothing lost.  Tools not built are
# skipped, saying so; without valgrind the whole script skips.
# usage: sh tests/valgrind.sh [-b builddir]
set -u
cd "$(dirname "$0")/.." || exit 1
B=build
[ "${1:-}" = -b ] && B=$2
if ! command -v valgrind >/dev/null 2>&1; then
	echo "valgrind: SKIP: valgrind not found; no memcheck runs"
	exit 0
fi
make -s B="$B" >/dev/null || { echo "valgrind: FAIL: build"; exit 1; }
LC_ALL=C TZ=UTC
export LC_ALL TZ
D=data
PE=$D/paper-engine
TNO=$D/tno-40t
work=$(mktemp -d "${TMPDIR:-/tmp}/mvem-vg.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
n=0 fail=0 skipped=

# vg STATUS STDIN TOOL ARGS...: run TOOL under memcheck, expecting STATUS.
vg() {
	want=$1 in=$2 tool=$3
	shift 3
	if [ ! -x "$B/bin/$tool" ]; then
		case " $skipped " in *" $tool "*) ;; *) skipped="$skipped $tool" ;; esac
		return
	fi
	n=$((n + 1))
	if [ "$want" = 0 ]; then
		kinds=all
	else
		kinds=definite,indirect,possible
	fi
	valgrind -q --error-exitcode=99 --leak-check=full \
	    --show-leak-kinds="$kinds" --errors-for-leak-kinds="$kinds" \
	    --log-file="$work/vg.log" "$B/bin/$tool" "$@" <"$in" \
	    >"$work/out" 2>"$work/err"
	st=$?
	if [ "$st" != "$want" ] || [ -s "$work/vg.log" ]; then
		echo "valgrind: FAIL: $tool $* (exit $st, expected $want)"
		sed 's/^/valgrind:   /' "$work/vg.log" | head -n 30
		fail=$((fail + 1))
	else
		echo "valgrind: ok: $tool $*"
	fi
}

bad() {	# write a small table with a bad row into $work/NAME
	printf 'n_rpm,pe_kw,bsfc_g_kwh\n1500,647,206.5\n%s\n' "$2" >"$work/$1"
}
bad nonnum.csv '1000,x,210'
bad ragged.csv '1000,300'
printf 'cylinders = 8\nbogus_key = 1\n' >"$work/unknown.conf"

N=/dev/null
vg 0 $N eta-calc -e $PE/engine.conf $PE/universal.csv
vg 0 $N eta-calc -e $TNO/engine.conf -p 6 $TNO/universal.csv
vg 0 $PE/universal.csv eta-calc -e $PE/engine.conf --normalize n_rpm,pe_kw \
    --norm-out "$work/norm.csv" -
vg 0 $N eta-calc --help
vg 1 $N eta-calc -e $PE/engine.conf "$work/nonnum.csv"
vg 1 $N eta-calc -e $PE/engine.conf "$work/ragged.csv"
vg 1 $N eta-calc -e "$work/unknown.conf" $PE/universal.csv
vg 1 $N eta-calc -e $PE/engine.conf --speed nope $PE/universal.csv
vg 2 $N eta-calc --bogus

# the other tools, on a small training table and model made here
eta="$work/eta.csv" m="$work/m.rf"
"$B/bin/eta-calc" -e $PE/engine.conf $PE/universal.csv | head -n 61 >"$eta"
[ -x "$B/bin/rf-train" ] && "$B/bin/rf-train" -x n_rpm,pe_kw -y eta_i -n 5 \
    -o "$m" "$eta" >/dev/null
printf 'mvem-rf-model 1\ninputs 2\n' >"$work/trunc.rf"
printf 't_s,n_set_rpm,load_nm\n0,1500,1000\n0.5,1500,1500\n' >"$work/scn.csv"
printf 't_s,n_set_rpm,load_nm\n1,1500,1000\n0,1500,1000\n' >"$work/back.csv"
vg 0 $N rf-train -x n_rpm,pe_kw -y eta_i -n 4 -j 2 -o "$work/out.rf" "$eta"
vg 0 $N rf-train -x n_rpm,pe_kw -y eta_i -n 4 --holdout 0.2 --cv 2 "$eta"
vg 1 $N rf-train -x n_rpm,nope -y eta_i -o "$work/no.rf" "$eta"
vg 0 $N rf-predict -m "$m" --spread --quantiles 0.1,0.9 -j 2 "$eta"
vg 0 $N rf-predict -m "$m" --eval "$eta"
vg 1 $N rf-predict -m "$work/trunc.rf" "$eta"
vg 1 $N rf-predict -m "$m" "$work/nonnum.csv"
vg 0 $N bsfc-grid -e $PE/engine.conf -m "$m" --speed 800:1500:100 --power 50:650:100
vg 0 $N bsfc-grid -e $PE/engine.conf --measured $PE/universal.csv --optimum
vg 1 $N bsfc-grid -e "$work/unknown.conf" -m "$m"
vg 0 "$work/scn.csv" mvem-sim -e $PE/engine.conf --eta const:0.45 --interval 0.25
vg 0 "$work/scn.csv" mvem-sim -e $PE/engine.conf --eta rf:"$m" --interval 0.25
vg 1 "$work/back.csv" mvem-sim -e $PE/engine.conf --eta const:0.45
vg 0 $N svg-plot line -x n_rpm -y pe_kw,bsfc_g_kwh $PE/universal.csv
vg 0 $N svg-plot contour $PE/universal.csv
vg 1 $N svg-plot line -x n_rpm -y pe_kw "$work/ragged.csv"

[ -n "$skipped" ] && echo "valgrind: SKIP: not built:$skipped"
echo "valgrind: $n runs, $fail failed"
[ $fail -eq 0 ]
