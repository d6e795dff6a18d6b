/* test-svg: unit tests of the SVG writer, axes, labels and styles. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "num.h"
#include "svg.h"
#include "svgaxis.h"
#include "svgstyle.h"
#include "unit.h"

static char out[4096];

/* Run what the callers wrote into fp and return it as a string. */
static const char *
captured(FILE *fp)
{
	size_t n;

	rewind(fp);
	n = fread(out, 1, sizeof out - 1, fp);
	out[n] = '\0';
	fclose(fp);
	return out;
}

static void
test_numbers(void)
{
	FILE *fp = tmpfile();

	svg_num(fp, 1.005);
	fputc(' ', fp);
	svg_num(fp, -0.001);
	fputc(' ', fp);
	svg_num(fp, 0.1 + 0.2);
	fputc(' ', fp);
	svg_num(fp, 12345.678);
	fputc(' ', fp);
	svg_num(fp, num_missing());
	CHECK_STR(captured(fp), "1 0 0.3 12345.68 0", "svg_num rounds to 0.01");
}

static void
test_escape(void)
{
	FILE *fp = tmpfile();

	svg_esc(fp, "a<b & \"c\" 'd' >\x01 \xff \xce\xb7");
	CHECK_STR(captured(fp),
	    "a&lt;b &amp; &quot;c&quot; &apos;d&apos; &gt;? ? \xce\xb7",
	    "svg_esc escapes markup, keeps UTF-8, replaces bad bytes");
	fp = tmpfile();
	svg_text(fp, 1, 2, 'm', 12, 0, NULL, 1, "P_e [kW]");
	CHECK_STR(captured(fp), "<text x=\"1\" y=\"2\" font-size=\"12\" "
	    "text-anchor=\"middle\">P<tspan baseline-shift=\"sub\" "
	    "font-size=\"75%\">e</tspan> [kW]</text>\n",
	    "svg_text writes _e as a subscript");
}

static void
test_nice(void)
{
	struct svg_axis a;
	char buf[NUM_BUFSZ];
	double t[64];
	size_t n;

	CHECK(svg_nice(0.13, 1) == 0.1, "nice(0.13, round) = 0.1");
	CHECK(svg_nice(3.2, 0) == 5, "nice(3.2, ceil) = 5");
	CHECK(svg_nice(720, 1) == 1000, "nice(720, round) = 1000");
	svg_axis_auto(&a, 25.8, 600.3, 7);
	CHECK(a.lo == 0 && a.hi == 700 && a.step == 100,
	    "axis 25.8..600.3 -> 0..700 step 100");
	n = svg_axis_ticks(&a, t, 64);
	CHECK(n == 8 && t[7] == 700, "8 ticks 0..700");
	svg_axis_auto(&a, 0.3612, 0.4921, 7);
	CHECK_NEAR(a.step, 0.02, 1e-12, "axis 0.36..0.49 step 0.02");
	CHECK_STR(svg_tick_label(buf, &a, 3 * 0.1 + 0.08), "0.38",
	    "tick label rounds float noise");
	svg_axis_auto(&a, 2.1e-5, 1e-4, 6);
	CHECK(a.exp10 == -4, "tiny values get a power of ten");
	CHECK_STR(svg_tick_label(buf, &a, 6e-5), "0.6",
	    "tick label divided by 10^exp10");
	svg_axis_auto(&a, 5, 5, 6);
	CHECK(a.lo < 5 && a.hi > 5, "a zero-width range is widened");
	CHECK_STR(svg_axis_title(buf, sizeof buf, &(struct svg_axis){ 0, 1,
	    1, 0, 1, -5 }, "MSE"), "MSE (\u00d710\u207b\u2075)",
	    "axis title names the power of ten");
}

static void
test_labels(void)
{
	static const char *const cases[][2] = {
		{ "n_rpm", "n [r/min]" }, { "pe_kw", "P_e [kW]" },
		{ "bsfc_g_kwh", "BSFC [g/kWh]" }, { "eta_i", "\u03b7_i" },
		{ "eta_m", "\u03b7_m" }, { "oob_mse", "OOB MSE" },
		{ "eta_i_pred", "predicted \u03b7_i" },
		{ "bsfc_meas_g_kwh", "measured BSFC [g/kWh]" },
		{ "bsfc_sim_g_kwh", "simulated BSFC [g/kWh]" },
		{ "foo_thing", "foo thing" }, { "p_bar", "p [bar]" }, { "t_im_c", "T_im [\u00b0C]" },
		{ "minleaf", "minimum leaf size" },
		{ "bsfc_g_kwh_pred", "predicted BSFC [g/kWh]" },
		{ "n_line_rpm", "n [r/min]" }, { "rpm", "rpm" }
	};
	char buf[128], name[160];
	size_t i;

	for (i = 0; i < sizeof cases / sizeof cases[0]; i++) {
		snprintf(name, sizeof name, "label of %s", cases[i][0]);
		CHECK_STR(svg_col_label(buf, sizeof buf, cases[i][0]),
		    cases[i][1], name);
	}
	CHECK_STR(svg_col_quantity(buf, sizeof buf, "bsfc_pred_g_kwh"),
	    "BSFC [g/kWh]", "quantity drops 'predicted'");
	CHECK(svg_col_unit("eta_e") == NULL, "eta_e has no unit");
}

static void
test_styles(void)
{
	struct svg_style s;
	char buf[200];

	memset(&s, 0, sizeof s);
	s.marker = 2;
	s.line = SVG_SOLID;
	s.width_px = 1.5;
	memcpy(s.color, "#000000", 8);
	CHECK(svg_style_apply(&s, "markers,band,color=2,label=a, b") == NULL,
	    "style spec accepted");
	CHECK(s.line == SVG_NOLINE && s.marker == 2 && s.band,
	    "markers only, shape kept, band on");
	CHECK_STR(s.color, svg_palette(1), "color=2 is palette entry 2");
	CHECK_STR(s.label, "a, b", "label takes the rest");
	CHECK(svg_style_apply(&s, "dashed,color=#A0b1c2,width=2") == NULL &&
	    s.line == SVG_DASHED && s.marker == -1, "dashed only");
	CHECK_STR(svg_style_stroke(buf, sizeof buf, &s), "fill=\"none\" "
	    "stroke=\"#A0b1c2\" stroke-width=\"2\" stroke-linejoin=\"round\" "
	    "stroke-dasharray=\"7,4\"", "stroke attributes");
	CHECK(svg_style_apply(&s, "wiggly") != NULL, "unknown word refused");
	CHECK(svg_style_apply(&s, "color=#12") != NULL, "short colour refused");
	CHECK(svg_style_apply(&s, "line,,markers") != NULL,
	    "empty word refused");
}

static void
test_cmap(void)
{
	char buf[8];

	CHECK_STR(svg_cmap(buf, 0), "#440154", "colour map start");
	CHECK_STR(svg_cmap(buf, 1), "#fde725", "colour map end");
	CHECK_STR(svg_cmap(buf, 2), "#fde725", "colour map clamps");
	CHECK_STR(svg_cmap(buf, num_missing()), "#440154",
	    "colour map of NaN is the start");
}

int
main(void)
{
	test_numbers();
	test_escape();
	test_nice();
	test_labels();
	test_styles();
	test_cmap();
	return unit_done();
}
