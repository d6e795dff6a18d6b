# paper-truth.awk: a synthetic paper engine whose noise-free truth is
# known, made to data/README's recipe for data/paper-engine/universal.csv
# (whose own generator is not shipped): indicated efficiency a smooth,
# asymmetric bowl over speed and load (0.488 at 1330 r/min and 48 % load,
# lower at low speed, a drop at very low load, about 0.37 to 0.49), the
# full-load curve of data/paper-engine/full-load.csv.
# usage: awk -v mode=points -v seed=S -f paper-truth.awk
#   the 290-point design (15 speeds 800..1500 step 50 x 19 loads 10..100 %
#   step 5, and 5 overload points at 1500 r/min up to 800 kW):
#   n_rpm,torque_nm,pe_kw,eta_i at the true points, then the scatter to
#   add (columns dn_rpm, dtorque_rel, dbsfc_rel: 2 r/min, 0.2 %, 0.4 %,
#   Gaussian, seeded)
# usage: awk -F, -v mode=eta -f paper-truth.awk grid.csv
#   appends eta_true to rows with n_rpm and pe_kw columns (bsfc-grid's)
function tmax(n) {
	return n >= 1200 ? 4118.9 : 4118.9 * (1 - 0.25 * ((1200 - n) / 400) ^ 1.3)
}
function eta(n, t,    s, l, a, b) {
	s = (n - 1330) / 400
	l = t / tmax(n)
	a = 0.025 * s * s * (s < 0 ? 1.5 : 1)
	b = 0.12 * (l - 0.48) ^ 2 * (l < 0.48 ? 1.3 : 1)
	return 0.488 - a - b - 0.03 * exp(-(l - 0.1) / 0.08)
}
function gauss() {
	return sqrt(-2 * log(1 - rand())) * cos(6.283185307179586 * rand())
}
function point(n, t,    pe) {
	pe = t * n * 6.283185307179586 / 60000
	printf "%.6f,%.6f,%.6f,%.17g,%.6f,%.8f,%.8f\n", n, t, pe, eta(n, t),
	    2 * gauss(), 0.002 * gauss(), 0.004 * gauss()
}
BEGIN {
	if (mode == "points") {
		points()
		exit
	}
}
function points(    n, k, w) {
	srand(seed)
	print "n_rpm,torque_nm,pe_kw,eta_i,dn_rpm,dtorque_rel,dbsfc_rel"
	for (n = 800; n <= 1500; n += 50)
		for (k = 2; k <= 20; k++)
			point(n, tmax(n) * k / 20)
	w = 60000 / (6.283185307179586 * 1500)	# N m per kW
	for (k = 1; k <= 5; k++)
		point(1500, (647 + k * (800 - 647) / 5) * w)
}
mode == "eta" && FNR == 1 {
	for (i = 1; i <= NF; i++)
		c[$i] = i
	print $0 ",eta_true"
	next
}
mode == "eta" {
	n = $c["n_rpm"]
	t = $c["pe_kw"] * 60000 / (6.283185307179586 * n)
	printf "%s,%.17g\n", $0, eta(n, t)
}
