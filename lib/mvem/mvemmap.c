/* mvemmap: the Method 1 map from training rows. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mvemmap.h"
#include "mvemrun.h"
#include "mvemsrc.h"
#include "num.h"
#include "stats.h"
#include "table.h"

#define LINE_GAP_RPM 20		/* closer rows share a speed line */
#define PHI_LO100 15.0	/* phi grid of mvem(7), in hundredths */
#define PHI_STEP100 5.0
#define PHI_N 13

#define mp_point mvem_map_point

static int cmp_speed(const void *a, const void *b);
static int cmp_phi(const void *a, const void *b);
static void pchip_slopes(const double *x, const double *y, size_t n,
    double *d);
static size_t read_training(const struct mvem_run_opts *o,
    struct csv_reader *r, struct mp_point **pts, int *measured);
static void air_path_lambda(const struct mvem_run_opts *o,
    struct mp_point *pt, size_t n);
static void pchip_line(const struct mp_point *pt, size_t n, double *out);

static size_t
read_training(const struct mvem_run_opts *o, struct csv_reader *r,
    struct mp_point **pts, int *measured)
{
	const struct mvem_par *p = o->par;
	size_t cn = csv_col(r, MVEM_COL(o, "n_rpm", "1"));
	size_t cp = csv_col(r, MVEM_COL(o, "pe_kw", "2"));
	size_t cb = csv_col(r, MVEM_COL(o, "bsfc_g_kwh", "3"));
	size_t n = 0, cap = 0;
	long cs = csv_find(r, MVEM_COL(o, "set", "4"));
	long cl = o->header ? csv_find(r, "lambda") : -1;
	struct mp_point *pt = NULL, *q;
	double bsfc, lambda;

	while (csv_read(r)) {
		if (cs >= 0 && strcmp(csv_field(r, (size_t)cs), "train") != 0)
			continue;
		if (n == cap) {
			cap = cap ? 2 * cap : 64;
			pt = ereallocarray(pt, cap, sizeof(*pt));
			*pts = pt;	/* reachable if a later row dies */
		}
		q = &pt[n++];
		q->n_rpm = csv_num(r, cn);
		q->pe_kw = csv_num(r, cp);
		bsfc = csv_num(r, cb);
		if (!(q->n_rpm > 0 && q->pe_kw > 0 && bsfc > 0))
			die_at(csv_name(r), csv_line(r), "n_rpm, pe_kw and "
			    "bsfc_g_kwh must be positive numbers");
		/* the map's steps 1-2 (mvem(7); paper Eq. 4) */
		q->eta_i = eng_eta_i(p->eng, q->n_rpm, q->pe_kw, bsfc);
		if (!(q->eta_i > 0.01 && q->eta_i < 0.99))
			die_at(csv_name(r), csv_line(r), "indicated "
			    "efficiency %g outside (0.01, 0.99)", q->eta_i);
		q->q_pu = bsfc * q->pe_kw / 3.6e6 * 120 /
		    (p->z * q->n_rpm * p->q_r_kg);
		if (cl >= 0) {
			lambda = csv_num(r, (size_t)cl);
			if (!(lambda >= 1 && lambda <= 20))
				die_at(csv_name(r), csv_line(r), "lambda %g "
				    "outside [1, 20]", lambda);
			q->phi = 1 / lambda;
		}
	}
	*measured = cl >= 0;
	if (n == 0)
		die_at(csv_name(r), 0, "no training rows");
	*pts = pt;
	return n;
}

static int
cmp_speed(const void *a, const void *b)
{
	const struct mp_point *p = a, *q = b;

	if (p->n_rpm != q->n_rpm)
		return p->n_rpm < q->n_rpm ? -1 : 1;
	return (p->pe_kw > q->pe_kw) - (p->pe_kw < q->pe_kw);
}

static int
cmp_phi(const void *a, const void *b)
{
	const struct mp_point *p = a, *q = b;

	return (p->phi > q->phi) - (p->phi < q->phi);
}

/*
 * Step 3: lambda from the air path run at the point's speed and fuel
 * with its own eta_i, each point starting from the one before.
 */
static void
air_path_lambda(const struct mvem_run_opts *o, struct mp_point *pt,
    size_t n)
{
	struct mvem_src cs;
	struct mvem_in in;
	struct mvem_sim s;
	double x[MVEM_NX];
	char msg[400];
	size_t i;

	memset(&cs, 0, sizeof(cs));
	memset(&in, 0, sizeof(in));
	cs.kind = MVEM_SRC_CONST;
	in.mode = MVEM_FUEL;
	in.src = &cs;
	mvem_cold_state(o->par, pt[0].n_rpm, 0, x);
	for (i = 0; i < n; i++) {
		cs.c = pt[i].eta_i;
		in.n_set_rpm = pt[i].n_rpm;
		in.q_fix_pu = pt[i].q_pu;
		mvem_sim_init(&s, o->par, &in, x, o->h_s, pt[i].pe_kw);
		if (!mvem_run_steady(&s, &o->steady)) {
			mvem_state_text(&s, "no steady state", msg,
			    sizeof(msg));
			die("build-map: point at %g r/min, %g kW: %s",
			    pt[i].n_rpm, pt[i].pe_kw, msg);
		}
		pt[i].phi = s.out.mf_kg_s * o->par->afs / s.out.w_e;
		memcpy(x, s.x, sizeof(x));
	}
}

/* PCHIP slopes (Fritsch-Butland) of the n points (x[i], y[i]). */
static void
pchip_slopes(const double *x, const double *y, size_t n, double *d)
{
	double h0, h1, s0, s1, w0, w1;
	size_t i;

	d[0] = (y[1] - y[0]) / (x[1] - x[0]);
	d[n - 1] = (y[n - 1] - y[n - 2]) / (x[n - 1] - x[n - 2]);
	for (i = 1; i + 1 < n; i++) {
		h0 = x[i] - x[i - 1];
		h1 = x[i + 1] - x[i];
		s0 = (y[i] - y[i - 1]) / h0;
		s1 = (y[i + 1] - y[i]) / h1;
		w0 = 2 * h1 + h0;
		w1 = h1 + 2 * h0;
		d[i] = s0 * s1 <= 0 ? 0 : (w0 + w1) / (w0 / s0 + w1 / s1);
	}
}

/*
 * Step 4 along one line: eta_i over the phi grid by monotone cubic
 * Hermite interpolation, held at the ends; points at the same phi are
 * averaged.
 */
static void
pchip_line(const struct mp_point *pt, size_t n, double *out)
{
	double *x = emalloc(3 * n * sizeof(double)), *y = x + n, *d = y + n;
	double g, t, h, h00, h10, h01, h11;
	size_t i, m = 0, k, cnt = 0;

	for (i = 0; i < n; i++) {
		if (m > 0 && pt[i].phi - x[m - 1] < 1e-9) {
			y[m - 1] = (y[m - 1] * (double)cnt + pt[i].eta_i) /
			    (double)(cnt + 1);
			cnt++;
			continue;
		}
		x[m] = pt[i].phi;
		y[m++] = pt[i].eta_i;
		cnt = 1;
	}
	if (m > 1)
		pchip_slopes(x, y, m, d);
	for (k = 0; k < PHI_N; k++) {
		g = (PHI_LO100 + PHI_STEP100 * (double)k) / 100;
		if (m == 1 || g <= x[0] || g >= x[m - 1]) {
			out[k] = m == 1 || g <= x[0] ? y[0] : y[m - 1];
			continue;
		}
		i = stats_bracket(x, m, g);
		h = x[i + 1] - x[i];
		t = (g - x[i]) / h;
		h00 = (1 + 2 * t) * (1 - t) * (1 - t);
		h10 = t * (1 - t) * (1 - t);
		h01 = t * t * (3 - 2 * t);
		h11 = t * t * (t - 1);
		out[k] = h00 * y[i] + h10 * h * d[i] + h01 * y[i + 1] +
		    h11 * h * d[i + 1];
	}
	free(x);
}

struct table *
mvem_map_from_points(struct mvem_map_point *pt, size_t n,
    const struct mvem_run_opts *o)
{
	struct table *t;
	size_t a, b, nl = 0, i, k;
	double *col = emalloc(n * PHI_N * sizeof(double));
	double *speed = emalloc(n * sizeof(double));

	qsort(pt, n, sizeof(*pt), cmp_speed);
	for (a = 0; a < n; a = b, nl++) {
		speed[nl] = pt[a].n_rpm;
		for (b = a + 1; b < n && pt[b].n_rpm - pt[b - 1].n_rpm <=
		    LINE_GAP_RPM; b++)
			speed[nl] += pt[b].n_rpm;
		/* the mean speed of the line, to 10 r/min */
		speed[nl] = 10 * round(speed[nl] / (double)(b - a) / 10);
		if (o != NULL)
			air_path_lambda(o, pt + a, b - a);
		qsort(pt + a, b - a, sizeof(*pt), cmp_phi);
		pchip_line(pt + a, b - a, col + nl * PHI_N);
	}
	t = NULL;
	if (nl >= 2) {
		t = table_new("phi", PHI_N, nl);
		for (k = 0; k < PHI_N; k++)
			t->x[k] = (PHI_LO100 + PHI_STEP100 * (double)k) / 100;
		for (i = 0; i < nl; i++) {
			t->y[i] = speed[i];
			for (k = 0; k < PHI_N; k++)
				t->z[k * nl + i] = col[i * PHI_N + k];
		}
	}
	free(col);
	free(speed);
	return t;
}

void
mvem_build_map(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out)
{
	struct mp_point *pt;
	struct table *t;
	int measured;
	size_t n = read_training(o, r, &pt, &measured);

	warnx("build-map: lambda from %s", measured ? "the measured lambda "
	    "column (the test bed's own map)" : "the engine model's air "
	    "path at each point's speed and fuel");
	t = mvem_map_from_points(pt, n, measured ? NULL : o);
	if (t == NULL)
		die_at(csv_name(r), 0, "the map needs at least 2 speed lines");
	fprintf(out, "# eta_i over phi = 1/lambda (rows) and n_rpm (columns):"
	    " Method 1 (mvem(7))\n# built by mvem-sim --build-map from"
	    " %zu training rows of %s, lambda %s\n", n, csv_name(r),
	    measured ? "measured" : "from the engine model");
	table_write(t, out, o->digits);
	table_free(t);
	free(pt);
}
