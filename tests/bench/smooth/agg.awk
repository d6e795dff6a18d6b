# agg.awk: held-out relative errors of eta_i per method, from the map's
# data ("x1 x2 y") and prediction lines "method,rep,row,pred".
# Prints "method mean_pct p95_pct max_pct n"; p95 is the value at rank
# ceil(0.95 n) of the n sorted errors (every row once per repetition).
FNR == NR { y[FNR - 1] = $3; next }
{
	split($0, a, ",")
	k = a[1]
	e = a[4] - y[a[3]]
	e = (e < 0 ? -e : e) / y[a[3]]
	if (!(k in n))
		order[++nk] = k
	n[k]++
	s[k] += e
	v[k, n[k]] = e
	if (e > mx[k])
		mx[k] = e
}
END {
	for (j = 1; j <= nk; j++) {
		k = order[j]
		m = n[k]
		for (i = 1; i <= m; i++)
			w[i] = v[k, i]
		isort(w, m)
		r = int(0.95 * m)
		if (r < 0.95 * m)
			r++
		printf "%s %.3f %.2f %.2f %d\n", k, 100 * s[k] / m,
		    100 * w[r], 100 * mx[k], m
	}
}
function isort(w, m,    i, j, t) {
	for (i = 2; i <= m; i++) {
		t = w[i]
		for (j = i - 1; j >= 1 && w[j] > t; j--)
			w[j + 1] = w[j]
		w[j + 1] = t
	}
}
