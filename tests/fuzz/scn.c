/* scn: the static scenario reader of lib/mvem/mvemscn.c, reached by fuzz-scenario. */
#include "../../lib/mvem/mvemscn.c"

size_t fz_scenario_read(enum mvem_load load, struct csv_reader *r,
    double *t_last);

/*
 * Read a scenario from r as mvem-sim would in load mode `load`; return
 * its row count and the last time, after checking what the simulation
 * relies on: times finite, non-negative, non-decreasing and within the
 * default --max-time bound, set points
 * positive, loads non-negative.
 */
size_t
fz_scenario_read(enum mvem_load load, struct csv_reader *r, double *t_last)
{
	struct mvem_run_opts o;
	struct scn sc;
	struct mvem_in in;
	size_t i, n;

	memset(&o, 0, sizeof(o));
	o.load = load;
	o.max_time_s = MVEM_MAX_TIME_DEFAULT;
	read_scenario(&o, r, &sc);
	for (i = 0; i < sc.n_rows; i++)
		if (!isfinite(sc.t[i]) || sc.t[i] < 0 ||
		    sc.t[i] > MVEM_MAX_TIME_DEFAULT ||
		    (i > 0 && sc.t[i] < sc.t[i - 1]) || !(sc.n[i] > 0) ||
		    !(sc.load[i] >= 0) || !isfinite(sc.n[i]) ||
		    !isfinite(sc.load[i]))
			abort();
	memset(&in, 0, sizeof(in));
	inputs_at(&sc, sc.t[0], &in);
	inputs_at(&sc, (sc.t[0] + sc.t[sc.n_rows - 1]) / 2, &in);
	inputs_at(&sc, sc.t[sc.n_rows - 1] + 1, &in);
	*t_last = sc.t[sc.n_rows - 1];
	n = sc.n_rows;
	free(sc.t);
	free(sc.n);
	free(sc.load);
	return n;
}
