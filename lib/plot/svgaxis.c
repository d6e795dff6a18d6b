/* svgaxis: nice-number ticks, axis drawing, labels from column names. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "svg.h"
#include "svgaxis.h"

#define GRID	"stroke=\"#e4e4e4\" stroke-width=\"1\""
#define TICK	"stroke=\"#222222\" stroke-width=\"1\""
#define TICKLAB	"fill=\"#222222\""

static void set_exp10(struct svg_axis *a);
static void append(char *buf, size_t size, const char *s);
static int take_word(char *s, const char *w);
static const char *unit_of(const char *col, size_t *len);
static char *col_label(char *buf, size_t size, const char *col,
    int withmod);

double
svg_nice(double x, int round)
{
	double e = floor(log10(x)), f = x / pow(10, e), nf;

	if (round)
		nf = f < 1.5 ? 1 : f < 3 ? 2 : f < 7 ? 5 : 10;
	else
		nf = f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10;
	return nf * pow(10, e);
}

/* Tick labels of very small or large values get a common power of ten. */
static void
set_exp10(struct svg_axis *a)
{
	double m = fmax(fabs(a->lo), fabs(a->hi));
	int e;

	a->exp10 = 0;
	if (!(m > 0))
		return;
	e = (int)floor(log10(m) + 1e-9);
	if (e <= -3 || e >= 6)
		a->exp10 = e;
}

void
svg_axis_auto(struct svg_axis *a, double min, double max, int nticks)
{
	if (isnan(min) || isnan(max)) {
		min = 0;
		max = 1;
	}
	if (min == max) {
		double d = min == 0 ? 1 : fabs(min) * 0.1;

		min -= d;
		max += d;
	}
	if (nticks < 2)
		nticks = 2;
	a->step = svg_nice((max - min) / (nticks - 1), 1);
	a->lo = floor(min / a->step + 1e-9) * a->step;
	a->hi = ceil(max / a->step - 1e-9) * a->step;
	set_exp10(a);
}

void
svg_axis_fixed(struct svg_axis *a, double lo, double hi, int nticks)
{
	if (!(hi > lo)) {
		svg_axis_auto(a, lo, hi, nticks);
		return;
	}
	if (nticks < 2)
		nticks = 2;
	a->lo = lo;
	a->hi = hi;
	a->step = svg_nice((hi - lo) / (nticks - 1), 1);
	set_exp10(a);
}

double
svg_axis_map(const struct svg_axis *a, double v)
{
	return a->p0 + (v - a->lo) / (a->hi - a->lo) * (a->p1 - a->p0);
}

size_t
svg_axis_ticks(const struct svg_axis *a, double *t, size_t max)
{
	double k0 = ceil(a->lo / a->step - 1e-9);
	double k1 = floor(a->hi / a->step + 1e-9), k;
	size_t n = 0;

	for (k = k0; k <= k1 && n < max; k++)
		t[n++] = k * a->step;
	return n;
}

char *
svg_tick_label(char *buf, const struct svg_axis *a, double v)
{
	double scale = pow(10, a->exp10), q;
	int d = (int)-floor(log10(a->step / scale) + 1e-9);

	if (d < 0)
		d = 0;
	q = pow(10, d);
	v = round(v / scale * q) / q;
	return num_format(buf, v == 0 ? 0 : v, 0);
}

static void
append(char *buf, size_t size, const char *s)
{
	size_t n = strlen(buf);

	if (n + 1 < size)
		snprintf(buf + n, size - n, "%s", s);
}

/* The axis title with " (×10^k)" in superscript digits when needed. */
char *
svg_axis_title(char *buf, size_t size, const struct svg_axis *a,
    const char *title)
{
	static const char *const sup[10] = { "\u2070", "\u00b9", "\u00b2",
		"\u00b3", "\u2074", "\u2075", "\u2076", "\u2077", "\u2078",
		"\u2079" };
	char digits[16];
	int e = a->exp10;
	size_t i;

	snprintf(buf, size, "%s", title);
	if (e == 0)
		return buf;
	append(buf, size, " (\u00d710");
	if (e < 0)
		append(buf, size, "\u207b");
	snprintf(digits, sizeof digits, "%d", e < 0 ? -e : e);
	for (i = 0; digits[i] != '\0'; i++)
		append(buf, size, sup[digits[i] - '0']);
	append(buf, size, ")");
	return buf;
}

double
svg_axis_label_width(const struct svg_axis *a)
{
	double t[64], w = 0;
	char buf[NUM_BUFSZ];
	size_t i, n = svg_axis_ticks(a, t, 64);

	for (i = 0; i < n; i++)
		w = fmax(w, svg_text_width(svg_tick_label(buf, a, t[i]), 12, 0));
	return w;
}

void
svg_axis_draw(FILE *fp, const struct svg_axis *a, int which,
    double x0, double y0, double x1, double y1, int labels,
    const char *title)
{
	double t[64], p;
	char buf[NUM_BUFSZ], tbuf[512];
	size_t i, n = svg_axis_ticks(a, t, 64);

	for (i = 0; i < n; i++) {
		p = svg_axis_map(a, t[i]);
		if (which == 'x') {
			svg_line(fp, p, y0, p, y1, GRID);
			svg_line(fp, p, y1, p, y1 + 5, TICK);
		} else {
			svg_line(fp, x0, p, x1, p, GRID);
			svg_line(fp, x0 - 5, p, x0, p, TICK);
		}
		if (!labels)
			continue;
		svg_tick_label(buf, a, t[i]);
		if (which == 'x')
			svg_text(fp, p, y1 + 19, 'm', 12, 0, TICKLAB, 0, buf);
		else
			svg_text(fp, x0 - 8, p + 4, 'e', 12, 0, TICKLAB, 0, buf);
	}
	if (title == NULL || !labels)
		return;
	svg_axis_title(tbuf, sizeof tbuf, a, title);
	if (which == 'x')
		svg_text(fp, (x0 + x1) / 2, y1 + 42, 'm', 14, 0, TICKLAB, 1,
		    tbuf);
	else
		svg_text(fp, x0 - svg_axis_label_width(a) - 20, (y0 + y1) / 2, 'm',
		    14, -90, TICKLAB, 1, tbuf);
}

/* Units by column-name suffix, longest first where one ends another. */
static const char *const units[][2] = {
	{ "_g_kwh", "g/kWh" }, { "_kg_h", "kg/h" }, { "_kg_s", "kg/s" },
	{ "_rpm", "r/min" }, { "_kw", "kW" }, { "_nm", "N m" },
	{ "_bar", "bar" }, { "_kpa", "kPa" }, { "_mpa", "MPa" },
	{ "_pct", "%" }, { "_c", "\u00b0C" }, { "_k", "K" }, { "_s", "s" },
	{ "_m", "m" }
};

/* Whole base names (after the unit and modifiers are taken off). */
static const char *const names[][2] = {
	{ "eta_i", "\u03b7_i" }, { "eta_e", "\u03b7_e" },
	{ "eta_m", "\u03b7_m" }, { "eta", "\u03b7" }, { "lambda", "\u03bb" },
	{ "oob_mse", "OOB MSE" }, { "mse", "MSE" }, { "rmse", "RMSE" },
	{ "mae", "MAE" }, { "trees", "number of trees" },
	{ "minleaf", "minimum leaf size" }, { "n", "n" }, { "n_line", "n" }, { "pe", "P_e" },
	{ "pf", "P_f" }, { "pi", "P_i" }, { "bsfc", "BSFC" },
	{ "fmep", "FMEP" }, { "bmep", "BMEP" }, { "torque", "torque" },
	{ "p_im", "p_im" }, { "t_im", "T_im" }, { "p_em", "p_em" },
	{ "t_em", "T_em" }, { "n_tc", "n_tc" }, { "mf", "fuel flow" },
	{ "t", "t" }
};

static const char *const modifiers[][2] = {
	{ "pred", "predicted" }, { "meas", "measured" },
	{ "sim", "simulated" }, { "norm", "normalised" }
};

#define NELEM(a) (sizeof (a) / sizeof (a)[0])

/* Remove the word w from the '_'-separated name s if present (1). */
static int
take_word(char *s, const char *w)
{
	size_t n = strlen(w), len;
	char *p;

	for (p = s; (p = strstr(p, w)) != NULL; p++) {
		if ((p != s && p[-1] != '_') || (p[n] != '_' && p[n] != '\0'))
			continue;
		if (p != s)
			p--, n++;	/* take the '_' before it */
		else if (p[n] == '_')
			n++;		/* or the one after it */
		len = strlen(p + n);
		memmove(p, p + n, len + 1);
		return 1;
	}
	return 0;
}

/* The unit of col and, in *len, the length of its suffix ("_rpm"). */
static const char *
unit_of(const char *col, size_t *len)
{
	size_t i, n = strlen(col), k;

	for (i = 0; i < NELEM(units); i++) {
		k = strlen(units[i][0]);
		if (n <= k || strcmp(col + n - k, units[i][0]) != 0)
			continue;
		/* eta_m, eta_e: efficiencies, not metres */
		if (n - k == 3 && strncmp(col, "eta", 3) == 0)
			return NULL;
		*len = k;
		return units[i][1];
	}
	return NULL;
}

const char *
svg_col_unit(const char *col)
{
	size_t len;

	return unit_of(col, &len);
}

char *
svg_col_label(char *buf, size_t size, const char *col)
{
	return col_label(buf, size, col, 1);
}

char *
svg_col_quantity(char *buf, size_t size, const char *col)
{
	return col_label(buf, size, col, 0);
}

/* The label of col, with its modifier word when withmod is set. */
static char *
col_label(char *buf, size_t size, const char *col, int withmod)
{
	char base[128], *p;
	const char *unit, *mod = NULL;
	size_t i, len = 0;

	snprintf(base, sizeof base, "%s", col);
	for (i = 0; i < NELEM(modifiers) && mod == NULL; i++)
		if (take_word(base, modifiers[i][0]))
			mod = modifiers[i][1];
	unit = unit_of(base, &len);
	if (unit != NULL)
		base[strlen(base) - len] = '\0';
	buf[0] = '\0';
	if (mod != NULL && withmod) {
		append(buf, size, mod);
		append(buf, size, " ");
	}
	for (i = 0; i < NELEM(names); i++)
		if (strcmp(base, names[i][0]) == 0)
			break;
	if (i < NELEM(names))
		append(buf, size, names[i][1]);
	else {
		for (p = base; *p != '\0'; p++)
			if (*p == '_')
				*p = ' ';
		append(buf, size, base);
	}
	if (unit != NULL) {
		append(buf, size, " [");
		append(buf, size, unit);
		append(buf, size, "]");
	}
	return buf;
}
