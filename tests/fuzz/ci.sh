#!/bin/sh
# CI's short fuzz pass: build every libFuzzer target (tests/fuzz/fuzz.mk),
# replay the regression inputs of tests/fuzz/regress/NAME, then fuzz each
# target for FUZZ_SECONDS (default 20) from its seeds.  Fails on any
# crash, leak, timeout, out-of-memory or sanitizer report; skips, saying
# so, when clang or its libFuzzer runtime is missing.
# usage: sh tests/fuzz/ci.sh [target ...]
set -u
cd "$(dirname "$0")/../.." || exit 1
secs=${FUZZ_SECONDS:-20}
FZ=build-fuzz
opts="-max_len=4096 -timeout=5 -rss_limit_mb=2048"

if ! command -v clang >/dev/null 2>&1; then
	echo "fuzz: SKIP: clang not found; no fuzz targets were run"
	exit 0
fi
work=$(mktemp -d "${TMPDIR:-/tmp}/mvem-fuzz.XXXXXX") || exit 1
trap 'rm -rf "$work"' EXIT INT TERM
printf 'int LLVMFuzzerTestOneInput(const unsigned char *d, unsigned long n)\n{ return d == 0 && n > 0; }\n' >"$work/probe.c"
if ! clang -fsanitize=fuzzer,address,undefined -o "$work/probe" "$work/probe.c" \
    >"$work/probe.log" 2>&1; then
	echo "fuzz: SKIP: clang cannot link -fsanitize=fuzzer (no libFuzzer runtime):"
	sed 's/^/fuzz:   /' "$work/probe.log" | head -n 3
	exit 0
fi
targets=${*:-$(ls tests/fuzz/fuzz-*.c | sed 's|.*/fuzz-||; s|\.c$||')}
echo "fuzz: building $(echo $targets) with $(clang --version | head -n 1)"
if ! make -s fuzz-build $(for t in $targets; do echo "$FZ/seeds/$t.stamp $FZ/$t.dict"; done) \
    >"$work/build.log" 2>&1; then
	cat "$work/build.log"
	echo "fuzz: FAIL: build"
	exit 1
fi
fail=0
for t in $targets; do
	bin=$FZ/fuzz-$t
	reg=tests/fuzz/regress/$t
	nreg=0
	if [ -d "$reg" ] && [ -n "$(ls "$reg")" ]; then
		nreg=$(ls "$reg" | wc -l)
		if ! "$bin" $opts "$reg"/* >"$work/$t.replay" 2>&1; then
			tail -n 30 "$work/$t.replay"
			echo "fuzz: FAIL: $t: a regression input fails again"
			fail=1
			continue
		fi
	fi
	mkdir -p "$work/corpus-$t"
	"$bin" $opts -max_total_time="$secs" -print_final_stats=1 \
	    -dict="$FZ/$t.dict" -artifact_prefix="$work/" \
	    "$work/corpus-$t" "$FZ/seeds/$t" >"$work/$t.log" 2>&1
	st=$?
	runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/$t.log")
	cov=$(grep -o 'cov: [0-9]*' "$work/$t.log" | tail -n 1)
	if [ $st -ne 0 ] || grep -q 'ERROR: \|runtime error:' "$work/$t.log"; then
		grep -v '^#[0-9]' "$work/$t.log" | tail -n 40
		for a in "$work"/crash-* "$work"/leak-* "$work"/timeout-* "$work"/oom-*; do
			[ -f "$a" ] && echo "fuzz: input (base64): $(base64 -w0 <"$a")"
		done
		echo "fuzz: FAIL: $t (exit $st) after ${runs:-?} runs"
		fail=1
	else
		echo "fuzz: ok: $t: $nreg regression inputs, $runs runs in ${secs}s, $cov"
	fi
done
[ $fail -eq 0 ] && echo "fuzz: passed"
exit $fail
