/* mvemscn: transient scenarios of the engine model (time series). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "err.h"
#include "mvemrun.h"
#include "mvemscn.h"
#include "mvemsrc.h"
#include "mvemss.h"
#include "num.h"
#include "progress.h"

/* The scenario table: inputs at times t_s, linear in between. */
struct scn {
	double *t, *n, *load;
	size_t n_rows;
	int load_nm;		/* the load column is load_nm (else kW) */
	size_t cur;		/* row of the last lookup */
};

static const char *const ts_cols[] = {
	"t_s", "n_set_rpm", "n_rpm", "load_nm", "pe_kw", "q_mg", "fuel_kg_h",
	"lambda", "eta_i", "p_im_bar", "p_em_bar", "t_em_c", "n_tc_rpm",
	"comp_kg_s", "air_kg_s", "bsfc_g_kwh", "limiter", NULL
};

static void read_scenario(const struct mvem_run_opts *o,
    struct csv_reader *r, struct scn *sc);
static void inputs_at(struct scn *sc, double t, struct mvem_in *in);
static void write_sample(struct csv_writer *w, const struct mvem_sim *s);
static double settle(const struct mvem_run_opts *o, struct mvem_in *in,
    double *x);
static const char *check_run(const struct mvem_sim *s);

static void
read_scenario(const struct mvem_run_opts *o, struct csv_reader *r,
    struct scn *sc)
{
	size_t ct = csv_col(r, MVEM_COL(o, "t_s", "1"));
	size_t cn = csv_col(r, MVEM_COL(o, "n_set_rpm", "2")), cap = 0;
	long kw = csv_find(r, MVEM_COL(o, "load_kw", "3"));
	long nm = o->header ? csv_find(r, "load_nm") : -1, cl;
	double t, n, l;

	memset(sc, 0, sizeof(*sc));
	if (o->load == MVEM_LOAD_PROPELLER)
		cl = -1;
	else if ((cl = kw >= 0 ? kw : nm) < 0)
		die("%s: column 'load_kw' or 'load_nm' not found in header",
		    csv_name(r));
	else if (kw < 0 && o->load == MVEM_LOAD_GENERATOR)
		die("%s: generator mode needs column 'load_kw'", csv_name(r));
	sc->load_nm = cl >= 0 && cl == nm;
	while (csv_read(r)) {
		t = csv_num(r, ct);
		n = csv_num(r, cn);
		l = cl >= 0 ? csv_num(r, (size_t)cl) : 1;
		if (!(t >= 0) || (sc->n_rows > 0 && t < sc->t[sc->n_rows - 1]))
			die_at(csv_name(r), csv_line(r), "field %zu (t_s): "
			    "time missing, negative or decreasing", ct + 1);
		if (t > o->max_time_s)
			die_at(csv_name(r), csv_line(r), "field %zu (t_s): "
			    "%g s is beyond the scenario bound of %g s "
			    "(--max-time raises it)", ct + 1, t, o->max_time_s);
		if (!(n > 0))
			die_at(csv_name(r), csv_line(r), "field %zu "
			    "(n_set_rpm): speed set point missing or not "
			    "positive", cn + 1);
		if (!(l >= 0))
			die_at(csv_name(r), csv_line(r), "field %ld (%s): load "
			    "missing or negative", cl + 1, csv_colname(r,
			    (size_t)cl));
		if (sc->n_rows == cap) {
			cap = cap ? 2 * cap : 16;
			sc->t = ereallocarray(sc->t, cap, sizeof(double));
			sc->n = ereallocarray(sc->n, cap, sizeof(double));
			sc->load = ereallocarray(sc->load, cap, sizeof(double));
		}
		sc->t[sc->n_rows] = t;
		sc->n[sc->n_rows] = n;
		sc->load[sc->n_rows++] = l;
	}
	if (sc->n_rows == 0)
		die("%s: the scenario has no rows", csv_name(r));
}

/* Set point and load at time t: linear between rows; at equal times the
 * later row holds (a step). */
static void
inputs_at(struct scn *sc, double t, struct mvem_in *in)
{
	size_t i = sc->cur;
	double f;

	while (i + 1 < sc->n_rows && sc->t[i + 1] <= t)
		i++;
	sc->cur = i;
	if (i + 1 == sc->n_rows || sc->t[i + 1] == sc->t[i]) {
		in->n_set_rpm = sc->n[i];
		in->load_val = sc->load[i];
		return;
	}
	f = (t - sc->t[i]) / (sc->t[i + 1] - sc->t[i]);
	in->n_set_rpm = sc->n[i] + f * (sc->n[i + 1] - sc->n[i]);
	in->load_val = sc->load[i] + f * (sc->load[i + 1] - sc->load[i]);
}

static void
write_sample(struct csv_writer *w, const struct mvem_sim *s)
{
	const struct mvem_out *o = &s->out;
	double v[] = {
		round(s->t_s * 1e9) / 1e9, s->in.n_set_rpm,
		s->x[MVEM_WE] * 30 / NUM_PI,
		o->t_load_nm, o->pe_w / 1e3, o->q_pu * s->p->q_r_kg * 1e6,
		o->mf_kg_s * 3600, o->lambda, o->eta_i, s->x[MVEM_PIM] / 1e5,
		s->x[MVEM_PEM] / 1e5, o->t_t - 273.15,
		s->x[MVEM_WTC] * 30 / NUM_PI, o->w_c, o->w_e, o->bsfc_g_kwh
	};

	csv_put_nums(w, v, sizeof(v) / sizeof(v[0]));
	csv_put_str(w, mvem_limiter_name(o->limiter));
	csv_end_row(w);
}

/* The state after settling at the first row's inputs; returns its brake
 * power [kW], the first power a forest is held at. */
static double
settle(const struct mvem_run_opts *o, struct mvem_in *in, double *x)
{
	struct mvem_sim s;
	struct mvem_in ss = *in;
	struct mvem_out out;
	double dx[MVEM_NX];

	/* the steady state with the speed held at the set point (Newton,
	 * mvemss.h), so that a load the cold engine could not carry while
	 * its turbocharger spools up does not stall the start; the march
	 * below then settles the governor */
	mvem_cold_state(o->par, in->n_set_rpm, 0.2, x);
	mvem_deriv(o->par, in, x, dx, &out);
	ss.mode = MVEM_SPEED;
	ss.p_dem_kw = out.t_load_nm * in->n_set_rpm * NUM_PI / 30 / 1e3;
	if (ss.p_dem_kw > 0 && mvem_steady_solve(o->par, &ss, x, &out) >= 0)
		x[MVEM_XI] = x[MVEM_QACT] = out.q_pu;
	else
		mvem_cold_state(o->par, in->n_set_rpm, 0.2, x);
	mvem_sim_init(&s, o->par, in, x, o->h_s, 0);
	if (!mvem_run_steady(&s, &o->steady))
		warnx("no steady state at the scenario's first row after "
		    "%g s; starting anyway", o->steady.t_max_s);
	memcpy(x, s.x, sizeof(s.x));
	return s.out.pe_w / 1e3;
}

/* NULL while running normally, else why the run ends. */
static const char *
check_run(const struct mvem_sim *s)
{
	double n = s->x[MVEM_WE] * 30 / NUM_PI;

	if (n < 0.5 * s->in.n_set_rpm)
		return "stall: speed below half the set point";
	if (n > s->p->n_trip_rpm)
		return "overspeed trip";
	return NULL;
}

void
mvem_scenario(const struct mvem_run_opts *o, struct csv_reader *r,
    FILE *out)
{
	struct scn sc;
	struct mvem_in in;
	struct mvem_sim s;
	struct csv_writer w;
	struct progress pg;
	double x[MVEM_NX], t0, pe_kw;
	long k, every = lround(o->interval_s / o->h_s);
	const char *bad;
	char msg[400];
	size_t i;

	read_scenario(o, r, &sc);
	memset(&in, 0, sizeof(in));
	in.mode = MVEM_FREE;
	in.src = o->src;
	in.load = o->load_dyno ? (sc.load_nm ? MVEM_LOAD_TORQUE :
	    MVEM_LOAD_POWER) : o->load;
	t0 = sc.t[0];
	inputs_at(&sc, t0, &in);
	pe_kw = settle(o, &in, x);
	mvem_sim_init(&s, o->par, &in, x, o->h_s, pe_kw);
	s.t_s = t0;
	csv_writer_init(&w, out, csv_delim(r), o->digits);
	for (i = 0; o->header && ts_cols[i] != NULL; i++)
		csv_put_str(&w, ts_cols[i]);
	if (o->header)
		csv_end_row(&w);
	write_sample(&w, &s);
	progress_start(&pg, o->progress);
	for (k = 1; s.t_s < sc.t[sc.n_rows - 1] - o->h_s / 2; k++) {
		inputs_at(&sc, s.t_s, &s.in);
		bad = mvem_step(&s);
		s.t_s = t0 + (double)k * o->h_s;
		if (bad == NULL)
			bad = check_run(&s);
		if (bad != NULL) {
			write_sample(&w, &s);
			progress_end(&pg);
			mvem_state_text(&s, bad, msg, sizeof(msg));
			die("%s", msg);
		}
		if (k % every == 0)
			write_sample(&w, &s);
		if (k % every == 0)
			progress_show(&pg, "t_s", (size_t)(s.t_s - t0), (size_t)
			    (sc.t[sc.n_rows - 1] - t0));
	}
	progress_end(&pg);
	free(sc.t);
	free(sc.n);
	free(sc.load);
}
