/* mvemfit: calibrate the engine model's air path to measured points. */
#ifndef MVEMFIT_H
#define MVEMFIT_H

#include <stdint.h>
#include <stdio.h>

#include "engine.h"
#include "mvem.h"
#include "mvemsrc.h"

/* The measured outputs the fit compares with the model. */
enum fit_out {
	FO_PIM,		/* p_im_bar: boost [Pa] */
	FO_AIR,		/* air_kg_h: air flow [kg/s] */
	FO_LAMBDA,	/* lambda: excess-air ratio */
	FO_TEM,		/* t_em_c: exhaust before the turbine [K] */
	FO_NTC,		/* n_tc_rpm: turbocharger speed [rad/s] */
	FO_TIM,		/* t_im_c: intake manifold [K] */
	FO_PEM,		/* p_em_bar: exhaust manifold [Pa] */
	FO_NMEAS,	/* the air-path measurements end here */
	FO_BSFC = FO_NMEAS,	/* BSFC through the model's fuel loop */
	FO_N
};

/* The parameters the fit can move (engine.conf(5) keys). */
enum fit_par {
	FP_VE0, FP_VE1, FP_VE2,		/* volumetric efficiency */
	FP_COOL, FP_TCOOL,		/* charge-air cooler */
	FP_XIW, FP_XIQ,			/* wall-loss fraction */
	FP_PSI, FP_PSI1, FP_PSI2,	/* compressor head over speed */
	FP_A0, FP_A1, FP_A2,		/* compressor speed lines' flow */
	FP_MUS0, FP_MUS1, FP_CL,	/* the speed lines' left branch */
	FP_MUOPT, FP_NOPT, FP_QMU, FP_QN,	/* compressor efficiency */
	FP_AT, FP_TK, FP_ETAT, FP_BSR, FP_CM,	/* turbine */
	FP_WGA, FP_WGO, FP_WGF, FP_WGFALL,	/* wastegate */
	FP_N
};

/* One measured operating point. */
struct fit_point {
	double n_rpm, pe_kw, bsfc_g_kwh;
	double mf_kg_s, q_pu, eta_i;	/* fuel flow, p.u. fuel, Eq. 4 */
	double meas[FO_NMEAS];		/* SI as above; NaN: not measured */
	int train;			/* 1 fitted, 0 held out */
	long line;			/* its input line */
	struct mvem_src src;		/* const:eta_i for the fuel runs */
};

/* What mvem-fit was asked to do. */
struct mvem_fit_opts {
	const char *base;	/* -e: the engine file without an air path */
	const char *input;	/* points; NULL or "-": stdin */
	char delim;
	int header;
	double holdout;		/* fraction of points held out */
	uint64_t seed;
	int threads;
	const unsigned char *fixed;	/* [FP_N]: held at their start */
	const char *report;	/* --report FILE, or NULL */
	const char *points;	/* --points FILE, or NULL */
	int progress;		/* a line per stage on stderr */
};

/*
 * Parse the --fix list (comma-separated engine.conf keys of fit
 * parameters) into fixed[FP_N]; an unknown or unfittable key is a usage
 * error (opt_fail).
 */
void mvem_fit_parse_fix(const char *list, unsigned char *fixed);

/*
 * Run mvem-fit: read the base engine file and the points, calibrate the
 * air path (with air-path measurements: sub-model by sub-model, then the
 * whole model against all measurements; without them: scaling rules from
 * the fuel map), and write the complete engine file to out and the
 * report to o->report.  Nothing is written unless the whole fit
 * succeeds.  Dies naming file and line on bad input; the result is the
 * same for any thread count.
 */
void mvem_fit_run(const struct mvem_fit_opts *o, FILE *out);

#endif
