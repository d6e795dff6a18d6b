/* mvemss: steady states of the engine model by Newton's method. */
#include <math.h>
#include <string.h>

#include "lsq.h"
#include "mvemint.h"
#include "mvemss.h"
#include "mvemsrc.h"
#include "num.h"
#include "stats.h"

#define SS_MAXU 5		/* unknowns: p_im, p_em, omega_tc, W_c, q */
#define SS_TOL 1e-10		/* largest scaled residual accepted */
#define SS_ITER 40		/* Newton iterations before the march */
#define SS_MARCH_S 300.0	/* longest march [s] */

/* One solve: the model, the inputs it is evaluated with, the scales. */
struct ss_ctx {
	struct mvem_par par;	/* the caller's, lags off */
	struct mvem_in in;	/* MVEM_FUEL; q_fix_pu from z in SPEED */
	enum mvem_mode mode;	/* what the caller asked for */
	int limited;		/* SPEED: the fuel sits on its limit */
	double n_rpm, p_dem_w;
	double w_ref, p_ref;	/* residual scales */
	size_t nu;		/* unknowns: 3 to 5 */
	size_t iw, iq;		/* the places of W_c (a flow state) and of
				   q (SPEED), or 0 where it is no unknown */
	double typ[SS_MAXU], min[SS_MAXU];	/* unknowns' scales, floors */
	double x[MVEM_NX];	/* the state of the last evaluation */
};

static double fuel_limit(const struct mvem_par *p, const struct mvem_out *o,
    int *which);
static void eval(struct ss_ctx *c, const double *z, double *r,
    struct mvem_out *o);
static int newton(struct ss_ctx *c, double *z, struct mvem_out *o);
static int march(const struct mvem_par *p, const struct mvem_in *in,
    double *x, int *limiter);
static void to_z(const struct ss_ctx *c, const double *x, double *z);
static void unknowns(struct ss_ctx *c, const struct mvem_par *p);
static void finish(const struct ss_ctx *c, const double *z, double *x,
    struct mvem_out *o);

/* The fuel limit [p.u.] of mvem.c's fuel(): full-load curve and smoke. */
static double
fuel_limit(const struct mvem_par *p, const struct mvem_out *o, int *which)
{
	double qmax = stats_interp(p->qmax->x, p->qmax->y, p->qmax->n,
	    o->n_rpm);
	double qsmoke = o->w_e * p->k_smoke / (o->n_rpm > 1 ? o->n_rpm : 1);

	*which = qmax <= qsmoke ? MVEM_LIM_QMAX : MVEM_LIM_SMOKE;
	return qmax < qsmoke ? qmax : qsmoke;
}

/* The scaled balances r at the unknowns z. */
static void
eval(struct ss_ctx *c, const double *z, double *r, struct mvem_out *o)
{
	double dx[MVEM_NX];
	int which;

	c->x[MVEM_WE] = c->n_rpm * NUM_PI / 30;
	c->x[MVEM_PIM] = z[0];
	c->x[MVEM_PEM] = z[1];
	c->x[MVEM_WTC] = z[2];
	if (c->iq)
		c->in.q_fix_pu = z[c->iq];
	if (c->iw)
		c->x[MVEM_WCS] = z[c->iw];
	c->x[MVEM_XI] = c->x[MVEM_QACT] = c->in.q_fix_pu;
	mvem_deriv(&c->par, &c->in, c->x, dx, o);
	r[0] = (o->w_c - o->w_e) / c->w_ref;
	r[1] = (o->w_e + o->mf_kg_s - o->w_t - o->w_wg) / c->w_ref;
	r[2] = (o->p_t_w - o->p_c_w) / c->p_ref;
	if (c->iw)
		r[c->iw] = o->pi_gap;
	if (c->iq)
		r[c->iq] = c->limited ? z[c->iq] - fuel_limit(&c->par, o,
		    &which) : (o->pe_w - c->p_dem_w) / c->par.p_r_w;
}

/*
 * Damped Newton from z: a forward-difference Jacobian, the step halved
 * until the residual falls, the unknowns kept above z_min.  Returns the
 * iterations on convergence, -1 when it stalls.
 */
static int
newton(struct ss_ctx *c, double *z, struct mvem_out *o)
{
	double r[SS_MAXU], rt[SS_MAXU], jac[SS_MAXU * SS_MAXU];
	double zt[SS_MAXU], d[SS_MAXU], f0, ft, lam, h;
	struct mvem_out ot;
	size_t i, j, n = c->nu;
	int it, k;

	eval(c, z, r, o);
	f0 = lsq_sumsq(r, n);
	for (it = 0; it < SS_ITER; it++) {
		for (i = 0; i < n && fabs(r[i]) < SS_TOL; i++)
			;
		if (i == n)
			return it;
		for (j = 0; j < n; j++) {
			memcpy(zt, z, n * sizeof(double));
			h = 1e-7 * (fabs(z[j]) > c->typ[j] ? fabs(z[j]) :
			    c->typ[j]);
			zt[j] += h;
			eval(c, zt, rt, &ot);
			for (i = 0; i < n; i++)
				jac[i * n + j] = (rt[i] - r[i]) / h;
		}
		for (i = 0; i < n; i++)
			d[i] = -r[i];
		if (lsq_solve_square(jac, d, n) != 0)
			return -1;
		for (lam = 1, k = 0; k < 30; k++, lam /= 2) {
			for (i = 0; i < n; i++) {
				zt[i] = z[i] + lam * d[i];
				if (zt[i] < c->min[i])
					zt[i] = c->min[i];
			}
			eval(c, zt, rt, &ot);
			ft = lsq_sumsq(rt, n);
			if (isfinite(ft) && ft < (1 - 1e-4 * lam) * f0)
				break;
		}
		if (k == 30)
			return -1;
		memcpy(z, zt, n * sizeof(double));
		memcpy(r, rt, n * sizeof(double));
		*o = ot;
		f0 = ft;
	}
	return -1;
}

/*
 * March the model (with its lags and limiters) from x until the state
 * is steady to 1e-6 over a 3 s window, or for SS_MARCH_S; the limiters
 * active at the end into *limiter.  0 when it leaves the domain even at
 * the smallest step.
 */
static int
march(const struct mvem_par *p, const struct mvem_in *in, double *x,
    int *limiter)
{
	struct mvem_sim s;
	double old[MVEM_NX], t_next = 3, h = MVEM_H_STEADY;
	int i, ok;

	mvem_sim_init(&s, p, in, x, h, in->p_dem_kw);
	memcpy(old, s.x, sizeof(old));
	while (s.t_s < SS_MARCH_S) {
		if (mvem_step(&s) != NULL) {
			/* too large a step for this engine's fastest mode:
			 * start again with a quarter of it */
			if ((h /= 4) < 1e-4)
				return 0;
			mvem_sim_init(&s, p, in, x, h, in->p_dem_kw);
			t_next = 3;
			continue;
		}
		if (s.t_s < t_next - 1e-9)
			continue;
		for (ok = 1, i = 1; i <= MVEM_WTC; i++)
			if (fabs(s.x[i] - old[i]) > 1e-6 * fabs(s.x[i]))
				ok = 0;
		if (ok)
			break;
		memcpy(old, s.x, sizeof(old));
		t_next += 3;
	}
	memcpy(x, s.x, sizeof(s.x));
	*limiter = s.out.limiter;
	return 1;
}

static void
to_z(const struct ss_ctx *c, const double *x, double *z)
{
	z[0] = x[MVEM_PIM];
	z[1] = x[MVEM_PEM];
	z[2] = x[MVEM_WTC];
	if (c->iw)
		z[c->iw] = x[MVEM_WCS];
	if (c->iq)
		z[c->iq] = x[MVEM_XI];
}

/* The solution into the caller's state, lags at their steady values. */
static void
finish(const struct ss_ctx *c, const double *z, double *x,
    struct mvem_out *o)
{
	int which;

	x[MVEM_WE] = c->n_rpm * NUM_PI / 30;
	x[MVEM_PIM] = z[0];
	x[MVEM_PEM] = z[1];
	x[MVEM_WTC] = z[2];
	x[MVEM_XI] = x[MVEM_QACT] = c->iq ? z[c->iq] : c->in.q_fix_pu;
	if (c->iw)
		x[MVEM_WCS] = z[c->iw];
	x[MVEM_TEMD] = o->t_em;
	o->q_cmd_pu = o->q_pu;
	if (c->mode == MVEM_SPEED) {
		o->t_load_nm = o->t_e_nm;
		o->limiter = 0;
		if (c->limited) {
			(void)fuel_limit(&c->par, o, &which);
			o->limiter = which;
		}
	}
}

double
mvem_steady_residual(const struct mvem_out *o)
{
	double w = o->w_e + o->mf_kg_s, pc = o->p_c_w, r, m;

	if (!(w > 1e-6))
		w = 1e-6;
	if (!(pc > 1))
		pc = 1;
	m = fabs(o->w_c - o->w_e) / w;
	r = fabs(o->w_e + o->mf_kg_s - o->w_t - o->w_wg) / w;
	m = r > m ? r : m;
	r = fabs(o->p_t_w - o->p_c_w) / pc;
	m = r > m ? r : m;
	r = fabs(o->pi_gap);	/* the flow state on its speed line */
	return r > m ? r : m;
}

/* The unknowns of a solve: the flow state's and the fuel's places. */
static void
unknowns(struct ss_ctx *c, const struct mvem_par *p)
{
	static const double typ[3] = { 1e5, 1e5, 1e3 };
	static const double min[3] = { 0.25e5, 0.25e5, 50 };

	memcpy(c->typ, typ, sizeof(typ));
	memcpy(c->min, min, sizeof(min));
	c->nu = 3;
	c->iw = c->iq = 0;
	if (p->c_state) {
		c->iw = c->nu++;
		c->typ[c->iw] = 0.1;
		c->min[c->iw] = 0;
	}
	if (c->mode == MVEM_SPEED) {
		c->iq = c->nu++;
		c->typ[c->iq] = 0.1;
		c->min[c->iq] = 0;
	}
}

int
mvem_steady_solve(const struct mvem_par *p, const struct mvem_in *in,
    double *x, struct mvem_out *o)
{
	struct ss_ctx c;
	double z[SS_MAXU], z0[SS_MAXU], r[SS_MAXU], xm[MVEM_NX];
	struct mvem_out o0;
	int it, which, lim = 0;

	memset(&c, 0, sizeof(c));
	c.par = *p;
	c.par.act_tau_s = c.par.tem_tau_s = 0;
	c.in = *in;
	c.mode = in->mode;
	c.in.mode = MVEM_FUEL;
	c.in.fuel_cut = 0;
	c.n_rpm = in->n_set_rpm;
	c.p_dem_w = in->p_dem_kw * 1e3;
	unknowns(&c, p);
	if (in->mode == MVEM_SPEED && mvem_src_uses_power(in->src))
		c.in.eta_hold = mvem_src_eta(in->src, NUM_NAN, c.n_rpm,
		    in->p_dem_kw);
	if (!c.iq)
		c.in.q_fix_pu = in->q_fix_pu;
	memcpy(c.x, x, sizeof(c.x));
	to_z(&c, x, z);
	if (c.iq && !(z[c.iq] > 0))
		z[c.iq] = 0.1;
	memcpy(z0, z, sizeof(z));
	/* scales from the start: flows over the exhaust flow, power over
	 * the compressor's (at least 1 % of rated brake power) */
	c.w_ref = c.p_ref = 1;
	eval(&c, z, r, &o0);
	c.w_ref = o0.w_e + o0.mf_kg_s > 1e-4 ? o0.w_e + o0.mf_kg_s : 1e-4;
	c.p_ref = o0.p_c_w > 0.01 * p->p_r_w ? o0.p_c_w : 0.01 * p->p_r_w;
	it = newton(&c, z, o);
	if (c.iq && it >= 0 && z[c.iq] > fuel_limit(&c.par, o, &which)) {
		/* the demanded power is out of reach: the fuel at its
		 * limit, as the model's limiters would hold it */
		c.limited = 1;
		z[c.iq] = fuel_limit(&c.par, o, &which);
		it = newton(&c, z, o);
	}
	if (it < 0) {
		/* march the full model from the start, then polish: on
		 * the fuel limit where the march ended on it */
		memcpy(xm, x, sizeof(xm));
		xm[MVEM_WE] = c.n_rpm * NUM_PI / 30;
		if (c.iq)
			xm[MVEM_XI] = xm[MVEM_QACT] = z0[c.iq];
		if (!march(p, in, xm, &lim))
			return -1;
		to_z(&c, xm, z);
		c.limited = c.iq && (lim & (MVEM_LIM_QMAX |
		    MVEM_LIM_SMOKE));
		if (c.limited)
			z[c.iq] = xm[MVEM_XI];
		it = newton(&c, z, o);
		if (it < 0)
			return -1;
		it += SS_ITER;
	}
	if (c.iq && z[c.iq] < 0)
		return -1;
	finish(&c, z, x, o);
	return it;
}
