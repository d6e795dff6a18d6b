/* rfreport: the key,value rows of rf-train's report and rf-predict --eval. */
#include <stdio.h>

#include "csv.h"
#include "rfcli.h"
#include "stats.h"

void
rf_put_kv(struct csv_writer *w, const char *key, const char *s, double x)
{
	csv_put_str(w, key);
	if (s != NULL)
		csv_put_str(w, s);
	else
		csv_put_num(w, x);
	csv_end_row(w);
}

void
rf_put_metrics(struct csv_writer *w, const char *prefix, const double *h,
    const double *y, size_t n, double ymin, double ymax)
{
	static const char *const names[] = { "n", "mse", "rmse", "mae", "r2",
	    "rel_mae", "mse_norm", "rmse_norm", "mae_norm" };
	struct stats_metrics s;
	double r = ymax - ymin > 0 ? ymax - ymin : 1, v[9];
	char key[64];
	size_t i;

	stats_metrics(h, y, n, &s);
	v[0] = (double)s.n;
	v[1] = s.mse;
	v[2] = s.rmse;
	v[3] = s.mae;
	v[4] = s.r2;
	v[5] = s.rel_mae;
	v[6] = s.mse / (r * r);		/* Eq. 5 scales errors by 1/r */
	v[7] = s.rmse / r;
	v[8] = s.mae / r;
	for (i = 0; i < 9; i++) {
		if (prefix != NULL)
			snprintf(key, sizeof(key), "%s_%s", prefix, names[i]);
		rf_put_kv(w, prefix != NULL ? key : names[i], NULL, v[i]);
	}
}
