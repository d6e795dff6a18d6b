#!/bin/sh
# layers: the library's architecture, checked.
# usage: sh tests/layers.sh includes [top]
#        sh tests/layers.sh modules [builddir]
#
# includes: every #include "x.h" in lib/<part>/ must name a header of the
# same part or of a part below it; exits 1 naming each include that
# crosses, a header name found in two parts or in none.  The parts, each
# with the parts below it (the ones it may use):
#
#   base     -                     err, opt, num, csv, conf, ofile, ...
#   forest   base                  the trees, the model file, prediction
#   engine   base forest           engine definitions, efficiencies, BSFC
#   mvem     base forest engine    the dynamic engine model
#   plot     base                  the SVG writer and the charts
#
# modules: from the library's object files (nm), which module uses which
# other module's symbols; prints every circle of modules that depend on
# each other, directly or around a loop, with the symbols of each step.
# Exits 1 on a circle with a step (a module using another's symbols) that
# is not between the two modules of a pair of ALLOW below (a line "fail:
# circle ..." names the circle and those steps), and on a pair of ALLOW
# that is in no circle any more ("fail: allowed pair ..."), so that the
# list shrinks as the circles go and a circle once gone cannot come back.
# LAYERS_ALLOW, when set (even empty), replaces ALLOW (the script's own
# tests use it).
set -u

BELOW='base:;forest:base;engine:base forest;mvem:base forest engine;plot:base'

# The allow-list: circles known and being removed, one pair of modules
# that depend on each other a line.  The check reports them and does not
# fail on a step between the two (either way); take a pair's line out
# when its circle is gone (the check fails until you do).  Empty: the
# library has no circle, and none may come back.
ALLOW=''

includes() {	# top
	cd "$1" || return 1
	for f in lib/*/*.[ch] lib/*/*.def; do
		[ -f "$f" ] && echo "$f"
	done | awk -v parts="$BELOW" '
	BEGIN {
		np = split(parts, pl, ";")
		for (i = 1; i <= np; i++) {
			split(pl[i], kv, ":")
			below[kv[1]] = " " kv[2] " "
		}
	}
	{
		split($0, p, "/")
		if (!(p[2] in below)) {
			printf "%s: part %s is not in the list of parts\n", $0, p[2]
			bad = 1
		}
		if (!(p[3] in owner))
			owner[p[3]] = p[2]
		else if (owner[p[3]] != p[2]) {
			printf "%s: header name %s is also in lib/%s/\n", $0, p[3], owner[p[3]]
			bad = 1
		}
		list[++n] = $0
	}
	END {
		for (i = 1; i <= n; i++)
			check(list[i])
		exit bad
	}
	function check(f,	p, s, h, line, may) {
		split(f, p, "/")
		while ((getline s < f) > 0) {
			line++
			if (s !~ /^[ \t]*#[ \t]*include[ \t]*"/)
				continue
			h = s
			sub(/^[^"]*"/, "", h)
			sub(/".*/, "", h)
			if (!(h in owner)) {
				printf "%s:%d: includes \"%s\", a header of no part\n", f, line, h
				bad = 1
			} else if (owner[h] != p[2] && index(below[p[2]], " " owner[h] " ") == 0) {
				may = below[p[2]] == "  " ? "" : " and" substr(below[p[2]], 1, length(below[p[2]]) - 1)
				printf "%s:%d: includes %s/%s, but %s may use only itself%s\n", f, line,
				    owner[h], h, p[2], may
				bad = 1
			}
		}
		close(f)
	}'
}

modules() {	# builddir
	if ! command -v nm >/dev/null 2>&1; then
		echo "skip: no nm on this machine"
		return 0
	fi
	for o in "$1"/lib/*/*.o; do
		[ -f "$o" ] && break
		echo "no object files in $1/lib" >&2
		return 1
	done
	allow=$(printf '%s\n' "${LAYERS_ALLOW-$ALLOW}" | tr '\n' ';')
	out=$(for o in "$1"/lib/*/*.o; do
		m=${o#"$1"/lib/}
		nm -P -g "$o" | awk -v m="${m%.o}" '{ print m, $1, $2 }'
	done | sort -u | awk -v allow="$allow" '
	# lines: module symbol type, sorted
	!($1 in mods) { mods[$1] = 1; name[++n] = $1 }
	$3 == "U" { un++; um[un] = $1; us[un] = $2; next }
	$3 ~ /^[TDBRCVWGS]$/ { def[$2] = $1 }
	END {
		np = split(allow, al, ";")
		for (i = 1; i <= np; i++)
			if (split(al[i], pr, " ") == 2) {
				pa[++na] = pr[1]
				pb[na] = pr[2]
				allowed[pr[1], pr[2]] = allowed[pr[2], pr[1]] = 1
			}
		for (u = 1; u <= un; u++) {
			if (!(us[u] in def) || def[us[u]] == um[u])
				continue
			e = um[u] SUBSEP def[us[u]]
			edge[e] = edge[e] " " us[u]
			reach[e] = 1
		}
		closure(reach)
		for (i = 1; i <= n; i++)
			if (!(name[i] in done) && (name[i], name[i]) in reach)
				circle(name[i])
		print "~\t2" (circles + 0) " circle(s) between library modules"
		for (i = 1; i <= na; i++)
			if (!((pa[i], pb[i]) in reach && (pb[i], pa[i]) in reach))
				print "~\t3fail: allowed pair " pa[i] " " pb[i] \
				    ": in no circle any more; take it out of " \
				    "ALLOW in tests/layers.sh"
	}
	# Transitive closure of the relation r (Warshall).
	function closure(r,	i, j, k) {
		for (k = 1; k <= n; k++)
			for (i = 1; i <= n; i++)
				if ((name[i], name[k]) in r)
					for (j = 1; j <= n; j++)
						if ((name[k], name[j]) in r)
							r[name[i], name[j]] = 1
	}
	# One circle: the modules that a reaches and that reach a, each step
	# printed with the circle as its sort key; a failure when a step is
	# not between the two modules of an allowed pair.
	function circle(a,	j, b, key, e, ab, member) {
		for (j = 1; j <= n; j++) {
			b = name[j]
			if ((a, b) in reach && (b, a) in reach) {
				done[b] = member[b] = 1
				key = key " " b
			}
		}
		print key "\t0circle:" key
		for (e in edge) {
			split(e, ab, SUBSEP)
			if (!(ab[1] in member && ab[2] in member))
				continue
			print key "\t1  " ab[1] " -> " ab[2] ":" edge[e]
			if (!(e in allowed))
				print "~\t4fail: circle" key ": the step " ab[1] \
				    " -> " ab[2] " is in no pair of ALLOW " \
				    "(tests/layers.sh)"
		}
		circles++
	}' | sort | sed 's/^[^	]*	[01234]//')
	printf '%s\n' "$out"
	case $out in
	fail:*|*"
fail:"*) return 1 ;;
	esac
}

case ${1:-} in
includes) includes "${2:-$(cd "$(dirname "$0")/.." && pwd)}" ;;
modules) modules "${2:-build}" ;;
*) echo "usage: sh tests/layers.sh includes [top] | modules [builddir]" >&2; exit 2 ;;
esac
