# scatter.awk: paper-truth.awk's true points (with eta-calc --inverse's
# bsfc_g_kwh) as a test bed records them: speed, torque and BSFC with the
# scatter of the row's dn_rpm, dtorque_rel and dbsfc_rel; power from the
# recorded speed and torque.  Writes n_rpm,torque_nm,pe_kw,bsfc_g_kwh.
NR == 1 {
	for (i = 1; i <= NF; i++)
		c[$i] = i
	print "n_rpm,torque_nm,pe_kw,bsfc_g_kwh"
	next
}
{
	n = $c["n_rpm"] + $c["dn_rpm"]
	t = $c["torque_nm"] * (1 + $c["dtorque_rel"])
	printf "%.1f,%.1f,%.2f,%.2f\n", n, t, t * n * 6.283185307179586 / 60000,
	    $c["bsfc_g_kwh"] * (1 + $c["dbsfc_rel"])
}
