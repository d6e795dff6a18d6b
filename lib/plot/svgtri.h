/* svgtri: Delaunay triangulation of scattered points, and its trimming. */
#ifndef SVGTRI_H
#define SVGTRI_H

#include <stddef.h>

/* "No vertex": a removed triangle, or the 4th corner of a triangle. */
#define SVG_NOVERT ((size_t)-1)

/* An edge (a, b), a < b, of cell or segment `seg`, at its place `end`. */
struct svg_edge {
	size_t a, b, seg;
	int end;
};

/* Sort edges by (a, b), then seg and end, so shared edges are adjacent. */
void svg_edges_sort(struct svg_edge *e, size_t n);

/*
 * Delaunay triangulation (Bowyer-Watson) of the n points (u[i], v[i]),
 * which should be scaled to about [0, 1]; duplicate points are used
 * once.  Returns the number of triangles and sets *tri to a malloc'ed
 * array of vertex index triples.  O(n^2): meant for measured maps of
 * hundreds to a few thousand points.
 */
size_t svg_delaunay(const double *u, const double *v, size_t n,
    size_t (**tri)[3]);

/*
 * Remove, pass after pass, triangles on the boundary whose outer edge is
 * long (over 2.5 times the median edge) or which are flat against it,
 * since a convex hull bridges gaps and concave parts that hold no data.
 * Returns the number of triangles kept (compacted at the front of tri).
 */
size_t svg_tri_trim(const double *u, const double *v, size_t (*tri)[3],
    size_t nt);

#endif
