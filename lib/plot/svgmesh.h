/* svgmesh: a z(x, y) table as a mesh of cells: a grid or a triangulation. */
#ifndef SVGMESH_H
#define SVGMESH_H

#include <stddef.h>

#include "csv.h"

#include "svgtri.h"

#define SVGM_NOVERT SVG_NOVERT

/*
 * Vertices (x, y, z) with z NaN where there is no value (outside the
 * envelope), and cells over them: quadrilaterals of grid points in
 * order around the cell, or triangles (v[3] == SVGM_NOVERT).
 */
struct svg_mesh {
	size_t nv;
	double *x, *y, *z;
	size_t nx, ny;		/* a grid: vertex i + j * nx; else 0, 0 */
	size_t ncell;
	size_t (*cell)[4];
	double xmin, xmax, ymin, ymax, zmin, zmax;	/* of the valid points */
};

/*
 * Read the columns xcol, ycol, zcol of every row of r; rows whose x or
 * y is missing are skipped; a row whose column `inside` (when r has that
 * column; NULL for none) is 0 has z NaN.  Build the mesh: a grid when
 * (distinct x) * (distinct y) <= 4 * rows, with a quad for every cell
 * whose four corners have z and a triangle where exactly three have;
 * else the Delaunay triangulation of the points with z, in coordinates
 * scaled to their extent, without long thin triangles on the hull.
 * Dies when fewer than three points have a z value.
 */
void svg_mesh_read(struct csv_reader *r, const char *xcol,
    const char *ycol, const char *zcol, const char *inside,
    struct svg_mesh *m);

/* Free the arrays of m. */
void svg_mesh_free(struct svg_mesh *m);

/*
 * Contour polylines of m at level: call fn(x, y, n, closed, arg) for
 * each polyline (data coordinates) of the iso-line z = level.  Grid
 * quads are cut by marching squares (saddles decided by the mean of the
 * corners), triangles linearly; pieces are joined across cells.
 */
void svg_mesh_contour(const struct svg_mesh *m, double level,
    void (*fn)(const double *x, const double *y, size_t n, int closed,
    void *arg), void *arg);

/*
 * The boundary of the region covered by cells: call fn for each edge of
 * a cell that no other cell shares, as a 2-point open polyline.
 */
void svg_mesh_outline(const struct svg_mesh *m,
    void (*fn)(const double *x, const double *y, size_t n, int closed,
    void *arg), void *arg);

#endif
