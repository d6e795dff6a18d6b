/* engine: definitions, full-load curves, friction (Eq. 11-13), Eq. 3-4. */
#ifndef ENGINE_H
#define ENGINE_H

#include <stddef.h>

#include "num.h"
#include "stats.h"

/* One enumerator per key of lib/engkeys.def: ENG_K_bore_m, ... */
enum eng_key {
#define K(key, type, unit, min, max, group, desc) ENG_K_##key,
#include "engkeys.def"
#undef K
	ENG_NKEYS
};

enum eng_type { ENG_NUM, ENG_INT, ENG_STR, ENG_CURVE };
enum eng_group { ENG_CORE, ENG_OPT, ENG_MVEM };
enum eng_friction { ENG_FRICTION_QUADRATIC, ENG_FRICTION_DRAG };

/* The schema entry of a key, for documentation and --list-keys. */
struct eng_keyinfo {
	const char *key;
	enum eng_type type;
	const char *unit;
	double min, max;
	enum eng_group group;
	const char *desc;
};

extern const struct eng_keyinfo eng_keys[ENG_NKEYS];

/* A piecewise-linear table y(x), x strictly increasing, n >= 1. */
struct eng_curve {
	double *x, *y;
	size_t n;
};

/*
 * The one edge tolerance of a full-load curve, relative (0.001 %): a
 * speed this close beyond the curve's first or last point is on it, a
 * power this close above the curve (or below a minimum load) is inside.
 * It absorbs the rounding of a grid step or of a torque-to-power
 * conversion, so that a point exactly on the curve is never lost.
 */
#define ENG_FULL_LOAD_TOL 1e-5

/*
 * A full-load curve: points of speed, torque and brake power, speeds
 * strictly increasing; the torque is linear in speed between two points
 * (as VECTO reads a .vfld), so the power P = T n pi / 30e3 is quadratic
 * there.  n 0: no curve.  Zeroed before the first eng_full_load_add.
 */
struct eng_full_load {
	double *n_rpm;		/* speed of each point [r/min] */
	double *torque_nm;	/* full-load brake torque there [N m] */
	double *pe_kw;		/* its brake power [kW], as given or from
				   the torque */
	size_t n;
};

struct eng {
	char *path;			/* the file, for messages */
	unsigned char set[ENG_NKEYS];	/* key present in the file */
	long line[ENG_NKEYS];		/* its line */
	double num[ENG_NKEYS];		/* NUM and INT values */
	char *str[ENG_NKEYS];		/* STR values */
	struct eng_curve curve[ENG_NKEYS];	/* CURVE values */

	/* derived on load */
	int cylinders, strokes;
	double vd_m3;			/* total swept volume */
	double lhv_kj_kg;
	enum eng_friction friction;
	struct eng_curve drag;		/* friction torque (positive) vs r/min */
	struct eng_full_load full_load;	/* n 0: none */
};

/*
 * Read and validate an engine definition: unknown keys, values that are
 * not numbers or out of their range, missing CORE keys, and an
 * inconsistent friction model are errors naming file and line (die).
 * Curve files named in it are read relative to the file's directory.
 */
struct eng *eng_load(const char *path);

/*
 * As eng_load, then override keys with the nset strings "key=value" of
 * set (a value as in the file; a curve replaces the file's), checked as
 * the file's lines are, with errors naming "--set"; the checks of
 * missing keys and consistency come after the overrides.
 */
struct eng *eng_load_set(const char *path, const char *const *set, size_t nset);

/*
 * Check the nset overrides "key=value" of set as eng_load_set will take
 * them, without an engine file: the form, a known key, a value its key
 * takes (a number in range, an integer, x:y pairs).  Dies on the first
 * bad one with eng_load_set's message; a tool calls it on its options,
 * under opt_die_is_usage, before any file is read.
 */
void eng_check_sets(const char *const *set, size_t nset);

void eng_free(struct eng *e);

/* Die "FILE: missing key 'k' (needed by ...)" for each absent key of
 * the given group; `who` names the tool in the message. */
void eng_require_group(const struct eng *e, enum eng_group g,
    const char *who);

/* A NUM/INT key's value (die when absent). */
double eng_get(const struct eng *e, enum eng_key k);

/* A NUM/INT key's value, or def when absent. */
double eng_get_or(const struct eng *e, enum eng_key k, double def);

/*
 * Friction mean effective pressure [MPa] at speed n_rpm: Eq. 11,
 * pf = c0 + c1 n + c2 n^2, or from the motoring torque curve,
 * pf = T_drag * 2 pi (strokes/2) / Vd.
 */
static inline double eng_fmep_mpa(const struct eng *e, double n_rpm);

/* Cycle-mean friction torque [N m]: Tf = pf Vd / (2 pi strokes/2),
 * the crank-angle mean of Eq. 12 (pf Vd / 4 pi for a four-stroke).
 * Both inline: the engine model needs it at every evaluation. */
static inline double eng_friction_torque_nm(const struct eng *e,
    double n_rpm);

/* Revolutions per working cycle: 2 for a four-stroke, 1 for a two-stroke. */
#define ENG_REVS(e) ((e)->strokes / 2.0)

static inline double
eng_fmep_mpa(const struct eng *e, double n_rpm)
{
	if (e->friction == ENG_FRICTION_DRAG)
		return stats_interp(e->drag.x, e->drag.y, e->drag.n, n_rpm) *
		    2 * NUM_PI * ENG_REVS(e) / e->vd_m3 * 1e-6;
	/* Eq. 11 */
	return e->num[ENG_K_fmep_c0_mpa] + e->num[ENG_K_fmep_c1_mpa_rpm] * n_rpm
	    + e->num[ENG_K_fmep_c2_mpa_rpm2] * n_rpm * n_rpm;
}

static inline double
eng_friction_torque_nm(const struct eng *e, double n_rpm)
{
	if (e->friction == ENG_FRICTION_DRAG)
		return stats_interp(e->drag.x, e->drag.y, e->drag.n, n_rpm);
	return eng_fmep_mpa(e, n_rpm) * 1e6 * e->vd_m3 /
	    (2 * NUM_PI * ENG_REVS(e));
}

/* Friction power [kW], Eq. 13: Pf = pi n Tf / 30. */
double eng_friction_kw(const struct eng *e, double n_rpm);

/* Brake mean effective pressure [bar] of brake power pe_kw at n_rpm. */
double eng_bmep_bar(const struct eng *e, double pe_kw, double n_rpm);

/* Effective efficiency eta_e = 3.6e6 / (bsfc Hu), bsfc in g/kWh. */
double eng_eta_e(const struct eng *e, double bsfc_g_kwh);

/* Indicated efficiency, Eq. 4 with BSFC in g/kWh (hence 3.6e6):
 * eta_i = 3.6e6 (Pe + Pf) / (bsfc Pe Hu). */
double eng_eta_i(const struct eng *e, double n_rpm, double pe_kw,
    double bsfc_g_kwh);

/* Eq. 4 solved for BSFC [g/kWh]: 3.6e6 (Pe + Pf) / (eta_i Pe Hu). */
double eng_bsfc(const struct eng *e, double n_rpm, double pe_kw,
    double eta_i);

/* Brake power [kW] from torque [N m] and speed, and the reverse. */
double eng_power_kw(double torque_nm, double n_rpm);
double eng_torque_nm(double pe_kw, double n_rpm);

/*
 * Append a point given by its torque (eng_full_load_add) or by its power
 * (eng_full_load_add_kw) to fl; the other is worked out.  n_rpm must be
 * positive and above the last point's speed (the caller checks, to name
 * its file and line).
 */
void eng_full_load_add(struct eng_full_load *fl, double n_rpm,
    double torque_nm);
void eng_full_load_add_kw(struct eng_full_load *fl, double n_rpm,
    double pe_kw);

/* Append every point of src to dst (zeroed), to own a copy. */
void eng_full_load_copy(struct eng_full_load *dst,
    const struct eng_full_load *src);

/* Free the points of fl and zero it. */
void eng_full_load_free(struct eng_full_load *fl);

/*
 * Full-load brake power [kW] at n_rpm: the torque interpolated linearly
 * between the points around n_rpm, times the speed; within
 * ENG_FULL_LOAD_TOL beyond an end, the end's torque.  NaN when fl has no
 * points or n_rpm lies further outside.
 */
double eng_full_load_at_kw(const struct eng_full_load *fl, double n_rpm);

/*
 * 1 when brake power pe_kw at n_rpm lies inside the envelope: above 0,
 * at most the full-load power there and, when min_load > 0, at least
 * min_load times it, each to within ENG_FULL_LOAD_TOL; else 0 (also
 * beyond the curve's speeds).  A curve with no points (n 0) is no
 * envelope: every positive power is inside, whatever min_load.
 */
int eng_full_load_inside(const struct eng_full_load *fl, double n_rpm,
    double pe_kw, double min_load);

/* eng_full_load_at_kw of the definition's full_load_curve (NaN when it
 * has none). */
double eng_full_load_kw(const struct eng *e, double n_rpm);

/*
 * Instantaneous torque [N m] on the crank of a force force_n [N] along
 * one cylinder's axis at crank angle theta [rad], the paper's Eq. 12 (its
 * friction torque, of the friction force): F R (sin t + L sin 2t /
 * (2 sqrt(1 - L^2 sin^2 t))), with R the crank radius and L the
 * crank-to-rod ratio.
 */
double eng_crank_torque_nm(double force_n, double crank_radius_m,
    double rod_ratio, double theta);

#endif
