/* svgcont: contour charts (stub). */
#include "err.h"
#include "svgplot.h"

void
svgp_contour(const struct svgp_opts *o, struct csv_reader *r,
    struct csv_reader *ov, FILE *out)
{
	(void)o; (void)r; (void)ov; (void)out;
	die("contour charts are not written yet");
}

void
svgp_surface(const struct svgp_opts *o, struct csv_reader *r, FILE *out)
{
	(void)o; (void)r; (void)out;
	die("surface charts are not written yet");
}
