/* mvemint: fixed-step RK4 for the engine model, domain checks, steady state. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "err.h"
#include "mvemint.h"
#include "mvemsrc.h"
#include "num.h"

/* Normalising scales of the states (mvem(7), Steady states). */
static const double scale[MVEM_NX] = { 157, 3e5, 3e5, 6500, 1, 1, 1000, 1 };

static int is_steady(const struct mvem_sim *s, const double *x_old,
    const struct mvem_steady *c);
static void hold_eta(struct mvem_sim *s);
static const char *domain(const struct mvem_sim *s);
static int run_steady(struct mvem_sim *s, const struct mvem_steady *c);

/* Evaluate the forest once for the coming step (mvem(7), E8). */
static void
hold_eta(struct mvem_sim *s)
{
	double n_rpm, pe_kw;

	if (!mvem_src_uses_power(s->in.src))
		return;
	if (s->in.mode == MVEM_FREE) {
		n_rpm = s->x[MVEM_WE] * 30 / NUM_PI;
		pe_kw = s->pe_prev_kw;
	} else {
		n_rpm = s->in.n_set_rpm;
		pe_kw = s->in.mode == MVEM_SPEED ? s->in.p_dem_kw :
		    s->pe_prev_kw;
	}
	/* the forest is constant on the cell of its threshold grid that
	 * held the last query: inside it, keep the prediction */
	if (n_rpm > s->eta_lo[0] && n_rpm <= s->eta_hi[0] &&
	    pe_kw > s->eta_lo[1] && pe_kw <= s->eta_hi[1])
		return;
	s->in.eta_hold = mvem_src_eta_box(s->in.src, n_rpm, pe_kw, s->eta_lo,
	    s->eta_hi, &s->memo);
}

void
mvem_sim_init(struct mvem_sim *s, const struct mvem_par *p,
    const struct mvem_in *in, const double *x0, double h_s,
    double pe_hint_kw)
{
	double x[MVEM_NX];

	memcpy(x, x0, sizeof(x));	/* x0 may point into s */
	memset(s, 0, sizeof(*s));
	s->p = p;
	s->in = *in;
	memcpy(s->x, x, sizeof(s->x));
	s->h_s = h_s;
	s->pe_prev_kw = pe_hint_kw;
	s->eta_lo[0] = s->eta_lo[1] = s->eta_hi[0] = s->eta_hi[1] = NUM_NAN;
	rf_memo_clear(&s->memo);
	hold_eta(s);
	mvem_deriv(p, &s->in, s->x, s->dx, &s->out);
	s->in_dx = s->in;
	s->pe_prev_kw = s->out.pe_w / 1e3;
}

/* NULL when the state is physical, else what is wrong. */
static const char *
domain(const struct mvem_sim *s)
{
	const double *x = s->x;
	int i;

	for (i = 0; i < MVEM_NX; i++)
		if (!isfinite(x[i]))
			return "the state is no longer finite";
	if (x[MVEM_PIM] < 0.2e5 || x[MVEM_PEM] < 0.2e5)
		return "a manifold pressure fell below 0.2 bar";
	if (x[MVEM_PIM] > 20e5 || x[MVEM_PEM] > 20e5)
		return "a manifold pressure rose above 20 bar";
	if (x[MVEM_WTC] < 0 || x[MVEM_WTC] > 4 * s->p->c_wn)
		return "the turbocharger speed left [0, 4 w_N]";
	if (!isfinite(s->out.t_em) || s->out.t_em > 2500)
		return "the exhaust temperature rose above 2500 K";
	return NULL;
}

const char *
mvem_step(struct mvem_sim *s)
{
	double k[4][MVEM_NX], xs[MVEM_NX], h = s->h_s;
	int i, j;
	static const double c[3] = { 0.5, 0.5, 1 };

	hold_eta(s);
	memcpy(k[0], s->dx, sizeof(k[0]));
	/* new inputs (a ramp changes them every step): the air path of x
	 * under the old ones still holds when the crank speed is the same,
	 * and all but the crank's balance when only the load moved */
	if (!mvem_same_in(&s->in, &s->in_dx)) {
		if (mvem_same_but_load(&s->in, &s->in_dx))
			mvem_deriv_load(s->p, &s->in, s->x, k[0], &s->out);
		else if (mvem_same_air(&s->in, &s->in_dx))
			mvem_deriv_inputs(s->p, &s->in, s->x, k[0], &s->out);
		else
			mvem_deriv(s->p, &s->in, s->x, k[0], NULL);
	}
	for (j = 0; j < 3; j++) {
		for (i = 0; i < MVEM_NX; i++)
			xs[i] = s->x[i] + c[j] * h * k[j][i];
		mvem_deriv(s->p, &s->in, xs, k[j + 1], NULL);
	}
	for (i = 0; i < MVEM_NX; i++)
		s->x[i] += h / 6 * (k[0][i] + 2 * k[1][i] + 2 * k[2][i] +
		    k[3][i]);
	if (s->x[MVEM_WE] < 0)
		s->x[MVEM_WE] = 0;
	s->t_s += h;
	mvem_deriv(s->p, &s->in, s->x, s->dx, &s->out);
	s->in_dx = s->in;
	s->pe_prev_kw = s->out.pe_w / 1e3;
	return domain(s);
}

void
mvem_state_text(const struct mvem_sim *s, const char *msg, char *buf,
    size_t n)
{
	char b[6][NUM_BUFSZ];

	snprintf(buf, n, "t = %s s: %s (n = %s r/min, p_im = %s bar, "
	    "p_em = %s bar, n_tc = %s r/min, x_I = %s)",
	    num_format(b[0], s->t_s, 6), msg,
	    num_format(b[1], s->x[MVEM_WE] * 30 / NUM_PI, 6),
	    num_format(b[2], s->x[MVEM_PIM] / 1e5, 6),
	    num_format(b[3], s->x[MVEM_PEM] / 1e5, 6),
	    num_format(b[4], s->x[MVEM_WTC] * 30 / NUM_PI, 6),
	    num_format(b[5], s->x[MVEM_XI], 6));
}

void
mvem_steady_default(struct mvem_steady *c)
{
	c->window_s = 3;
	c->tol_dx = 2e-5;
	c->tol_rate = 1e-5;
	c->t_max_s = 200;
}

/* The criterion at the current state against x_old (one window ago). */
static int
is_steady(const struct mvem_sim *s, const double *x_old,
    const struct mvem_steady *c)
{
	int i;

	for (i = 0; i < MVEM_NX; i++)
		if (fabs(s->x[i] - x_old[i]) / scale[i] > c->tol_dx ||
		    fabs(s->dx[i]) / scale[i] > c->tol_rate)
			return 0;
	return 1;
}

int
mvem_run_steady(struct mvem_sim *s, const struct mvem_steady *c)
{
	int r = run_steady(s, c);
	char msg[400];

	if (r < 0) {
		mvem_state_text(s, s->bad, msg, sizeof(msg));
		die("%s", msg);
	}
	return r;
}

int
mvem_run_steady_quiet(struct mvem_sim *s, const struct mvem_steady *c)
{
	return run_steady(s, c) > 0;
}

/* mvem_run_steady without dying: -1 when the state leaves the domain
 * (s->bad says how). */
static int
run_steady(struct mvem_sim *s, const struct mvem_steady *c)
{
	double x_old[MVEM_NX], t0 = s->t_s, t_next;

	memcpy(x_old, s->x, sizeof(x_old));
	t_next = t0 + c->window_s;
	while (s->t_s - t0 < c->t_max_s) {
		if ((s->bad = mvem_step(s)) != NULL)
			return -1;
		if (s->t_s >= t_next - 1e-9) {
			if (is_steady(s, x_old, c))
				return 1;
			memcpy(x_old, s->x, sizeof(x_old));
			t_next += c->window_s;
		}
	}
	return 0;
}

void
mvem_warm_start(double a, const double *xa, double b, const double *xb,
    double c, double *x)
{
	static const double lo[MVEM_NX] = { 0, 0.5e5, 0.5e5, 100, 0, 0, 200,
	    0 };
	double f;
	int k;

	if (!(b > a))
		return;
	f = (c - b) / (b - a);
	if (f > 2)
		f = 2;
	for (k = 1; k < MVEM_NX; k++) {
		x[k] = xb[k] + f * (xb[k] - xa[k]);
		if (x[k] < lo[k])
			x[k] = lo[k];
	}
}
