# where.awk: where on the map the held-out errors sit, from the map's data
# ("x1 x2 y": speed, power, eta_i) and the prediction lines
# "method,rep,row,pred"; for the methods in -v methods (comma list).
# Load: the row's power over the most power measured within 7 % of its
# speed, in bins < 0.15, < 0.3, < 0.6, < 0.9, >= 0.9; speed: the lowest and
# highest fifth of the speed range and the rest.  Prints the mean relative
# error in % per bin, and the rows in each bin.
FNR == NR { n[FNR - 1] = $1; p[FNR - 1] = $2; y[FNR - 1] = $3; N = FNR; next }
!done { bins(); done = 1 }
{
	split($0, a, ",")
	k = a[1]; i = a[3]
	if (!(k in want))
		next
	e = a[4] - y[i]
	e = (e < 0 ? -e : e) / y[i]
	s[k, lb[i]] += e; c[k, lb[i]]++
	s[k, 5 + sb[i]] += e; c[k, 5 + sb[i]]++
}
function bins(    i, j, mx, f, lo, hi) {
	nm = split(methods, m, ",")
	for (j = 1; j <= nm; j++)
		want[m[j]] = 1
	lo = hi = n[0]
	for (i = 0; i < N; i++) {
		lo = n[i] < lo ? n[i] : lo
		hi = n[i] > hi ? n[i] : hi
	}
	for (i = 0; i < N; i++) {
		mx = 0
		for (j = 0; j < N; j++)
			if (n[j] > 0.93 * n[i] && n[j] < 1.07 * n[i] && p[j] > mx)
				mx = p[j]
		f = p[i] / mx
		lb[i] = f < 0.15 ? 0 : f < 0.3 ? 1 : f < 0.6 ? 2 : f < 0.9 ? 3 : 4
		sb[i] = n[i] < lo + 0.2 * (hi - lo) ? 0 : n[i] > hi - 0.2 * (hi - lo) ? 2 : 1
		rows[lb[i]]++
		rows[5 + sb[i]]++
	}
}
END {
	printf "# %-16s %9s %9s %9s %9s %9s | %9s %9s %9s\n", "where", "load<.15",
	    "<.3", "<.6", "<.9", ">=.9", "speed lo", "mid", "hi"
	printf "# %-16s", "rows"
	for (b = 0; b < 8; b++)
		printf " %9d%s", rows[b], b == 4 ? " |" : ""
	printf "\n"
	for (j = 1; j <= nm; j++) {
		printf "# %-16s", m[j]
		for (b = 0; b < 8; b++)
			printf " %9.3f%s", c[m[j], b] ? 100 * s[m[j], b] / c[m[j], b] : 0,
			    b == 4 ? " |" : ""
		printf "\n"
	}
}
