/* mvemfitpar: the fit's parameters and outputs (not for the tools). */
#ifndef MVEMFITPAR_H
#define MVEMFITPAR_H

#include "mvem.h"
#include "mvemfit.h"

/* A fit parameter: its engine.conf(5) key and the bounds the fit keeps it
 * in, in the key's unit. */
struct fit_par_info {
	enum eng_key key;
	double lo, hi;
};

/* Every fit parameter's key and bounds, by enum fit_par. */
extern const struct fit_par_info fit_par_info[FP_N];

/* The key of parameter k. */
enum eng_key fit_par_key(enum fit_par k);

/* Set the parameters v (engine-file units) into p, then its derived
 * constants (mvem_par_derive). */
void fit_set_par(struct mvem_par *p, const double *v);

/* The model's value of output k (SI) at a solved point. */
double fit_model_value(const struct fit_point *pt, const struct mvem_out *o,
    const double *x, int k);

/* The names of the outputs in reports: boost, air, lambda, ... */
extern const char *const fit_out_name[FO_N];

#endif
