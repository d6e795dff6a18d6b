/* derivbench: the engine model's cost per evaluation and per step, for tests/bench/mvem.sh. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "engine.h"
#include "median.h"
#include "mvem.h"
#include "mvemint.h"
#include "mvemsrc.h"

/*
 * usage: derivbench ENGINE SRC
 * From the steady state at 1500 r/min and 450 kW (generator load, the
 * crank free, efficiency source SRC as for mvem-sim --eta), times
 * mvem_deriv alone and whole mvem_step calls with a load that moves
 * every step (the scenarios' ramps), 5 rounds each.  Prints the CPU
 * nanoseconds per call (medians of the rounds) and what a 600 s run at
 * the default step and 10,000x real time leaves per evaluation.
 */

#define ROUNDS 5
#define EVALS 1000000
#define STEPS 200000

static volatile double sink;	/* keeps the timed loops alive */

static double time_deriv(const struct mvem_sim *s);
static double time_step(const struct mvem_sim *s0);

/* CPU ns per mvem_deriv at states around s's (one state component
 * nudged per call, as the RK stages move them). */
static double
time_deriv(const struct mvem_sim *s)
{
	double x[MVEM_NX], dx[MVEM_NX], sum = 0;
	clock_t t0;
	long i;

	memcpy(x, s->x, sizeof(x));
	t0 = clock();
	for (i = 0; i < EVALS; i++) {
		x[MVEM_PIM] = s->x[MVEM_PIM] * (1 + 1e-9 * (double)(i & 15));
		mvem_deriv(s->p, &s->in, x, dx, NULL);
		sum += dx[MVEM_WE];
	}
	sink = sum;
	return (double)(clock() - t0) / CLOCKS_PER_SEC * 1e9 / EVALS;
}

/* CPU ns per mvem_step from s0 with the load ramped by 1 W a step. */
static double
time_step(const struct mvem_sim *s0)
{
	struct mvem_sim *s = malloc(sizeof(*s));
	clock_t t0;
	long i;

	if (s == NULL)
		return 0;
	memcpy(s, s0, sizeof(*s));
	t0 = clock();
	for (i = 0; i < STEPS; i++) {
		s->in.load_val = s0->in.load_val + 1e-3 * (double)(i % 1000);
		if (mvem_step(s) != NULL)
			break;
	}
	sink = s->x[MVEM_WE];
	free(s);
	return (double)(clock() - t0) / CLOCKS_PER_SEC * 1e9 / STEPS;
}

int
main(int argc, char **argv)
{
	static struct mvem_sim s;
	struct eng *e;
	struct mvem_par par;
	struct mvem_in in;
	struct mvem_src *src;
	struct mvem_steady c;
	double x[MVEM_NX], td[ROUNDS], ts[ROUNDS], budget;
	int r;

	if (argc != 3) {
		fprintf(stderr, "usage: derivbench ENGINE SRC\n");
		return 2;
	}
	e = eng_load(argv[1]);
	mvem_par_init(&par, e);
	src = mvem_src_open(argv[2]);
	memset(&in, 0, sizeof(in));
	in.src = src;
	in.n_set_rpm = 1500;
	/* settled with the speed held (a cold engine would stall under the
	 * load), then with the crank free under the generator */
	in.mode = MVEM_SPEED;
	in.p_dem_kw = 450 / par.gen_eff;
	mvem_cold_state(&par, 1500, 0.5, x);
	mvem_steady_default(&c);
	mvem_sim_init(&s, &par, &in, x, MVEM_H_DEFAULT, in.p_dem_kw);
	mvem_run_steady(&s, &c);
	memcpy(x, s.x, sizeof(x));
	in.mode = MVEM_FREE;
	in.load = MVEM_LOAD_GENERATOR;
	in.load_val = 450;
	mvem_sim_init(&s, &par, &in, x, MVEM_H_DEFAULT, in.p_dem_kw);
	if (mvem_run_steady(&s, &c) != 1) {
		fprintf(stderr, "derivbench: no steady state\n");
		return 1;
	}
	for (r = 0; r < ROUNDS; r++) {
		td[r] = time_deriv(&s);
		ts[r] = time_step(&s);
	}
	/* 600 s at the default step in 60 ms: per step, four evaluations */
	budget = 0.06 / (600 / MVEM_H_DEFAULT) * 1e9;
	printf("%-8s %12.1f %12.1f %12.1f %12.1f\n", argv[2],
	    bench_median(td, ROUNDS), bench_median(ts, ROUNDS), budget,
	    budget / 4);
	mvem_src_free(src);
	mvem_par_free(&par);
	eng_free(e);
	return 0;
}
