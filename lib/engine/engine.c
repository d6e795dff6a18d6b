/* engine: definitions, full-load curves, friction (Eq. 11-13), Eq. 3-4. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "conf.h"
#include "csv.h"
#include "engine.h"
#include "err.h"
#include "num.h"
#include "stats.h"
#include "vecto.h"

const struct eng_keyinfo eng_keys[ENG_NKEYS] = {
#define K(key, type, unit, min, max, group, desc) \
	{ #key, ENG_##type, unit, min, max, ENG_##group, desc },
#include "engkeys.def"
#undef K
};

static enum eng_key find_key(const char *key);
static void parse_value(struct eng *e, enum eng_key k, const char *v,
    const char *where, long line);
static void parse_curve(struct eng *e, enum eng_key k, const char *v,
    const char *where, long line);
static void apply_sets(struct eng *e, const char *const *set, size_t nset);
static void read_curve_file(struct eng *e, const struct conf *c,
    enum eng_key file, enum eng_key scol, const char *sdef,
    enum eng_key tcol, const char *tdef, double sign,
    struct eng_curve *out);
static void read_full_load(struct eng *e, const struct conf *c);
static void full_load_point(struct eng_full_load *fl, double n_rpm,
    double torque_nm, double pe_kw);
static void derive(struct eng *e, const struct conf *c);
static const char *str_or(const struct eng *e, enum eng_key k,
    const char *def);

static enum eng_key
find_key(const char *key)
{
	int k;

	for (k = 0; k < ENG_NKEYS; k++)
		if (strcmp(eng_keys[k].key, key) == 0)
			return (enum eng_key)k;
	return ENG_NKEYS;
}

/* Parse "x:y x:y ..." (blanks or commas between pairs). */
static void
parse_curve(struct eng *e, enum eng_key k, const char *v, const char *where,
    long line)
{
	struct eng_curve *cv = &e->curve[k];
	char *s = estrdup(v), *tok, *colon;
	double x, y;

	for (tok = strtok(s, " \t,"); tok != NULL; tok = strtok(NULL, " \t,")) {
		if ((colon = strchr(tok, ':')) == NULL)
			die_at(where, line, "%s: expected 'x:y' pairs, "
			    "found '%s'", eng_keys[k].key, tok);
		*colon = '\0';
		if (num_parse(tok, &x) != NUM_OK ||
		    num_parse(colon + 1, &y) != NUM_OK)
			die_at(where, line, "%s: invalid number in "
			    "pair '%s:%s'", eng_keys[k].key, tok, colon + 1);
		if (cv->n > 0 && x <= cv->x[cv->n - 1])
			die_at(where, line, "%s: x values must "
			    "increase", eng_keys[k].key);
		cv->x = ereallocarray(cv->x, cv->n + 1, sizeof(double));
		cv->y = ereallocarray(cv->y, cv->n + 1, sizeof(double));
		cv->x[cv->n] = x;
		cv->y[cv->n] = y;
		cv->n++;
	}
	free(s);
	if (cv->n == 0)
		die_at(where, line, "%s: empty curve", eng_keys[k].key);
}

/* Parse v into key k; errors name `where` and `line` (0: none). */
static void
parse_value(struct eng *e, enum eng_key k, const char *v, const char *where,
    long line)
{
	const struct eng_keyinfo *ki = &eng_keys[k];
	char lo[NUM_BUFSZ], hi[NUM_BUFSZ];
	double x;
	long n;

	switch (ki->type) {
	case ENG_STR:
		free(e->str[k]);
		e->str[k] = estrdup(v);
		return;
	case ENG_CURVE:
		free(e->curve[k].x);
		free(e->curve[k].y);
		memset(&e->curve[k], 0, sizeof(e->curve[k]));
		parse_curve(e, k, v, where, line);
		return;
	case ENG_INT:
		if (num_parse_long(v, (long)ki->min, (long)ki->max, &n) != 0)
			die_at(where, line, "%s: '%s' is not an integer "
			    "from %ld to %ld", ki->key, v, (long)ki->min,
			    (long)ki->max);
		e->num[k] = (double)n;
		return;
	case ENG_NUM:
		if (num_parse(v, &x) != NUM_OK)
			die_at(where, line, "%s: invalid number '%s'",
			    ki->key, v);
		if (x < ki->min || x > ki->max)
			die_at(where, line, "%s: %s %s is out of the "
			    "range %s to %s", ki->key, v, ki->unit,
			    num_format(lo, ki->min, 0), num_format(hi, ki->max, 0));
		e->num[k] = x;
		return;
	}
}

static const char *
str_or(const struct eng *e, enum eng_key k, const char *def)
{
	return e->set[k] ? e->str[k] : def;
}

/*
 * Read a speed/torque table from a CSV file named by key `file`, or from
 * a VECTO .vfld as it is shipped (full-load and drag torque); torque is
 * multiplied by sign (the drag curve is stored as positive friction).
 */
static void
read_curve_file(struct eng *e, const struct conf *c, enum eng_key file,
    enum eng_key scol, const char *sdef, enum eng_key tcol, const char *tdef,
    double sign, struct eng_curve *out)
{
	char *path = conf_path(c, e->str[file]);
	struct csv_reader *r;
	enum vecto_kind kind;
	size_t is, it;
	double n, t;

	if (!vecto_kind_of(path, &kind))
		r = csv_open(path, ',', 1);
	else if (kind == VECTO_FLD)
		r = vecto_open(path, kind);
	else
		die_at(e->path, e->line[file], "%s: '%s' is a VECTO fuel map, "
		    "not a .vfld curve", eng_keys[file].key, e->str[file]);
	is = csv_col(r, str_or(e, scol, sdef));
	it = csv_col(r, str_or(e, tcol, tdef));
	while (csv_read(r)) {
		n = csv_num(r, is);
		t = csv_num(r, it);
		if (isnan(n) || isnan(t))
			die_at(csv_name(r), csv_line(r), "missing value");
		if (out->n > 0 && n <= out->x[out->n - 1])
			die_at(csv_name(r), csv_line(r), "speed must increase");
		out->x = ereallocarray(out->x, out->n + 1, sizeof(double));
		out->y = ereallocarray(out->y, out->n + 1, sizeof(double));
		out->x[out->n] = n;
		out->y[out->n] = sign * t;
		out->n++;
	}
	if (out->n == 0)
		die_at(csv_name(r), 0, "no data rows");
	csv_close(r);
	free(path);
}

/* Work out the quantities every tool uses and check their consistency. */
static void
derive(struct eng *e, const struct conf *c)
{
	const char *fr = str_or(e, ENG_K_friction, "quadratic");

	e->cylinders = (int)e->num[ENG_K_cylinders];
	e->strokes = (int)eng_get_or(e, ENG_K_strokes, 4);
	if (e->strokes != 2 && e->strokes != 4)
		die_at(e->path, e->line[ENG_K_strokes], "strokes: must be 2 or 4");
	e->lhv_kj_kg = e->num[ENG_K_lhv_kj_kg];
	if (e->set[ENG_K_displacement_m3])
		e->vd_m3 = e->num[ENG_K_displacement_m3];
	else if (e->set[ENG_K_bore_m] && e->set[ENG_K_stroke_m])
		e->vd_m3 = e->cylinders * NUM_PI / 4 * e->num[ENG_K_bore_m] *
		    e->num[ENG_K_bore_m] * e->num[ENG_K_stroke_m];
	else
		die_at(e->path, 0, "missing key 'bore_m' and 'stroke_m', or "
		    "'displacement_m3'");
	if (strcmp(fr, "quadratic") == 0) {
		e->friction = ENG_FRICTION_QUADRATIC;
		if (!e->set[ENG_K_fmep_c0_mpa] || !e->set[ENG_K_fmep_c1_mpa_rpm] ||
		    !e->set[ENG_K_fmep_c2_mpa_rpm2])
			die_at(e->path, 0, "friction = quadratic needs "
			    "fmep_c0_mpa, fmep_c1_mpa_rpm and fmep_c2_mpa_rpm2");
	} else if (strcmp(fr, "drag") == 0) {
		e->friction = ENG_FRICTION_DRAG;
		if (!e->set[ENG_K_drag_curve])
			die_at(e->path, e->line[ENG_K_friction],
			    "friction = drag needs drag_curve");
		read_curve_file(e, c, ENG_K_drag_curve, ENG_K_drag_speed_column,
		    "n_rpm", ENG_K_drag_torque_column, "torque_drag_nm", -1,
		    &e->drag);
	} else {
		die_at(e->path, e->line[ENG_K_friction], "friction: '%s' is "
		    "not 'quadratic' or 'drag'", fr);
	}
	if (e->set[ENG_K_full_load_curve])
		read_full_load(e, c);
}

/* The full_load_curve file: speed and torque, as every curve file. */
static void
read_full_load(struct eng *e, const struct conf *c)
{
	struct eng_curve cv = { NULL, NULL, 0 };
	size_t i;

	read_curve_file(e, c, ENG_K_full_load_curve,
	    ENG_K_full_load_speed_column, "n_rpm",
	    ENG_K_full_load_torque_column, "torque_max_nm", 1, &cv);
	for (i = 0; i < cv.n; i++)
		eng_full_load_add(&e->full_load, cv.x[i], cv.y[i]);
	free(cv.x);
	free(cv.y);
}

/* The --set overrides "key=value", after the file, before the checks. */
static void
apply_sets(struct eng *e, const char *const *set, size_t nset)
{
	size_t i;

	for (i = 0; i < nset; i++) {
		char *s = estrdup(set[i]), *eq = strchr(s, '='), *key, *val;
		enum eng_key k;

		if (eq == NULL)
			die("--set: expected key=value, not '%s'", set[i]);
		*eq = '\0';
		key = conf_trim(s);
		val = conf_trim(eq + 1);
		if ((k = find_key(key)) == ENG_NKEYS)
			die("--set: unknown key '%s'", key);
		if (*val == '\0')
			die("--set: %s: empty value", key);
		parse_value(e, k, val, "--set", 0);
		e->set[k] = 1;
		e->line[k] = 0;
		free(s);
	}
}

struct eng *
eng_load(const char *path)
{
	return eng_load_set(path, NULL, 0);
}

struct eng *
eng_load_set(const char *path, const char *const *set, size_t nset)
{
	struct conf *c = conf_read(path);
	struct eng *e = ecalloc(1, sizeof *e);
	size_t i;
	int k;

	e->path = estrdup(path);
	for (i = 0; i < c->n; i++) {
		enum eng_key key = find_key(c->e[i].key);

		if (key == ENG_NKEYS)
			die_at(path, c->e[i].line, "unknown key '%s'",
			    c->e[i].key);
		e->set[key] = 1;
		e->line[key] = c->e[i].line;
		parse_value(e, key, c->e[i].value, path, c->e[i].line);
	}
	apply_sets(e, set, nset);
	for (k = 0; k < ENG_NKEYS; k++)
		if (eng_keys[k].group == ENG_CORE && !e->set[k])
			die_at(path, 0, "missing key '%s'", eng_keys[k].key);
	derive(e, c);
	conf_free(c);
	return e;
}

void
eng_check_sets(const char *const *set, size_t nset)
{
	struct eng *e = ecalloc(1, sizeof *e);

	apply_sets(e, set, nset);
	eng_free(e);
}

void
eng_free(struct eng *e)
{
	int k;

	if (e == NULL)
		return;
	for (k = 0; k < ENG_NKEYS; k++) {
		free(e->str[k]);
		free(e->curve[k].x);
		free(e->curve[k].y);
	}
	free(e->drag.x);
	free(e->drag.y);
	eng_full_load_free(&e->full_load);
	free(e->path);
	free(e);
}

void
eng_require_group(const struct eng *e, enum eng_group g, const char *who)
{
	int k;

	for (k = 0; k < ENG_NKEYS; k++)
		if (eng_keys[k].group == g && !e->set[k])
			die_at(e->path, 0, "missing key '%s' (needed by %s)",
			    eng_keys[k].key, who);
}

double
eng_get(const struct eng *e, enum eng_key k)
{
	if (!e->set[k])
		die_at(e->path, 0, "missing key '%s'", eng_keys[k].key);
	return e->num[k];
}

double
eng_get_or(const struct eng *e, enum eng_key k, double def)
{
	return e->set[k] ? e->num[k] : def;
}

#define REVS(e) ENG_REVS(e)

double
eng_friction_kw(const struct eng *e, double n_rpm)
{
	/* Eq. 13 */
	return NUM_PI * n_rpm * eng_friction_torque_nm(e, n_rpm) / 30 / 1e3;
}

double
eng_bmep_bar(const struct eng *e, double pe_kw, double n_rpm)
{
	return pe_kw * 1e3 * 60 * REVS(e) / (e->vd_m3 * n_rpm) / 1e5;
}

double
eng_eta_e(const struct eng *e, double bsfc_g_kwh)
{
	return 3.6e6 / (bsfc_g_kwh * e->lhv_kj_kg);
}

double
eng_eta_i(const struct eng *e, double n_rpm, double pe_kw, double bsfc_g_kwh)
{
	double pf = eng_friction_kw(e, n_rpm);

	/* Eq. 4; 3.6e6 because BSFC is in g/kWh and Hu in kJ/kg */
	return 3.6e6 * (pe_kw + pf) / (bsfc_g_kwh * pe_kw * e->lhv_kj_kg);
}

double
eng_bsfc(const struct eng *e, double n_rpm, double pe_kw, double eta_i)
{
	double pf = eng_friction_kw(e, n_rpm);

	return 3.6e6 * (pe_kw + pf) / (eta_i * pe_kw * e->lhv_kj_kg);
}

double
eng_power_kw(double torque_nm, double n_rpm)
{
	return torque_nm * n_rpm * NUM_PI / 30 / 1e3;
}

double
eng_torque_nm(double pe_kw, double n_rpm)
{
	return pe_kw * 1e3 * 30 / (NUM_PI * n_rpm);
}

static void
full_load_point(struct eng_full_load *fl, double n_rpm, double torque_nm,
    double pe_kw)
{
	fl->n_rpm = ereallocarray(fl->n_rpm, fl->n + 1, sizeof(double));
	fl->torque_nm = ereallocarray(fl->torque_nm, fl->n + 1,
	    sizeof(double));
	fl->pe_kw = ereallocarray(fl->pe_kw, fl->n + 1, sizeof(double));
	fl->n_rpm[fl->n] = n_rpm;
	fl->torque_nm[fl->n] = torque_nm;
	fl->pe_kw[fl->n] = pe_kw;
	fl->n++;
}

void
eng_full_load_add(struct eng_full_load *fl, double n_rpm, double torque_nm)
{
	full_load_point(fl, n_rpm, torque_nm, eng_power_kw(torque_nm, n_rpm));
}

void
eng_full_load_add_kw(struct eng_full_load *fl, double n_rpm, double pe_kw)
{
	full_load_point(fl, n_rpm, eng_torque_nm(pe_kw, n_rpm), pe_kw);
}

void
eng_full_load_copy(struct eng_full_load *dst, const struct eng_full_load *src)
{
	size_t i;

	for (i = 0; i < src->n; i++)
		full_load_point(dst, src->n_rpm[i], src->torque_nm[i],
		    src->pe_kw[i]);
}

void
eng_full_load_free(struct eng_full_load *fl)
{
	free(fl->n_rpm);
	free(fl->torque_nm);
	free(fl->pe_kw);
	memset(fl, 0, sizeof *fl);
}

double
eng_full_load_at_kw(const struct eng_full_load *fl, double n_rpm)
{
	if (fl->n == 0 || n_rpm < fl->n_rpm[0] * (1 - ENG_FULL_LOAD_TOL) ||
	    n_rpm > fl->n_rpm[fl->n - 1] * (1 + ENG_FULL_LOAD_TOL))
		return NUM_NAN;
	return eng_power_kw(stats_interp(fl->n_rpm, fl->torque_nm, fl->n,
	    n_rpm), n_rpm);
}

int
eng_full_load_inside(const struct eng_full_load *fl, double n_rpm,
    double pe_kw, double min_load)
{
	double full;

	if (fl->n == 0)
		return pe_kw > 0;
	full = eng_full_load_at_kw(fl, n_rpm);
	return pe_kw > 0 && pe_kw <= full * (1 + ENG_FULL_LOAD_TOL) &&
	    (min_load <= 0 || pe_kw >= min_load * full *
	    (1 - ENG_FULL_LOAD_TOL));
}

double
eng_full_load_kw(const struct eng *e, double n_rpm)
{
	return eng_full_load_at_kw(&e->full_load, n_rpm);
}

double
eng_crank_torque_nm(double force_n, double crank_radius_m, double rod_ratio,
    double theta)
{
	double s = sin(theta);

	/* Eq. 12 */
	return force_n * crank_radius_m * (s + rod_ratio * sin(2 * theta) /
	    (2 * sqrt(1 - rod_ratio * rod_ratio * s * s)));
}
