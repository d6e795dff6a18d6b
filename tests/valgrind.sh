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

[ -n "$skipped" ] && echo "valgrind: SKIP: not built:$skipped"
echo "valgrind: $n runs, $fail failed"
[ $fail -eq 0 ]
