/* mvemfitint: what the parts of mvem-fit share (not for the tools). */
#ifndef MVEMFITINT_H
#define MVEMFITINT_H

#include <stddef.h>

#include "csv.h"
#include "mvemfit.h"
#include "mvemfitpar.h"

#define T0 273.15		/* 0 C in kelvin */

/* How a value in the engine file was obtained. */
enum fit_how {
	HOW_BASE,	/* given in the base file */
	HOW_DEFAULT,	/* a documented default */
	HOW_SCALED,	/* a scaling rule from the engine's size or map */
	HOW_STAGE,	/* a sub-model fit, then the whole-model fit */
	HOW_FITTED,	/* the whole-model fit */
	HOW_FIXED	/* --fix, or fixed by an identifiability rule */
};

/* The state of one calibration. */
struct fit {
	const struct mvem_fit_opts *o;
	struct eng *e;			/* base + every MVEM key */
	struct mvem_par par;		/* the model, current parameters */
	struct fit_point *pt;
	size_t npt, ntrain;
	int have[FO_NMEAS];		/* points carrying each measurement */
	int regime;			/* 1 air-path data, 2 fuel map only */
	int base_fall;			/* the base file sets wg_fall_* */
	double v0[FP_N], v[FP_N];	/* parameters: start and final */
	int free_[FP_N];		/* moved by the whole-model fit */
	const char *why_fixed[FP_N];	/* the rule that fixed it, or NULL */
	enum fit_how how[ENG_NKEYS];	/* for every key written */
	char *note[ENG_NKEYS];		/* the comment beside it */
	double *x;			/* npt x MVEM_NX steady states */
	struct mvem_out *out;		/* npt outputs */
	int *conv;			/* npt: 1 converged */
	double *target;			/* npt x FO_NMEAS: fitted values */
	/* errors: [set 0 train, 1 held out][output] */
	double err_mean[2][FO_N], err_max[2][FO_N], err_bias[2][FO_N];
	size_t err_n[2][FO_N];
	double size_air, size_pim;	/* fuel-map regime: the point of
					   most air the compressor is
					   sized for */
	double cost0, cost;
	int iters;
	size_t second;			/* full-load points with a second,
					   marched steady state */
	char *defaults[ENG_NKEYS];	/* "key=value" for eng_load_set */
	struct table *map;		/* Method 1 map for the BSFC check */
	int map_measured;		/* built from measured lambda */
	double *bsfc_sim;		/* npt, through the fuel loop */
};

/* Write the engine file (base keys, then every MVEM key with how it was
 * obtained) and, when asked, the report. */
void fit_write_engine(const struct fit *f, FILE *out);
void fit_write_report(const struct fit *f, FILE *out);

/* One row per point: measured and simulated outputs, in the columns'
 * units, and its set (train, test). */
void fit_write_points(const struct fit *f, FILE *out);

#endif
