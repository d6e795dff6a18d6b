/* vecto: the EU VECTO simulator's engine files read as house tables. */
#ifndef VECTO_H
#define VECTO_H

#include "csv.h"

/* What a VECTO file holds. */
enum vecto_kind {
	VECTO_MAP,	/* .vmap: speed [1/min], torque [N m], fuel [g/h] */
	VECTO_FLD	/* .vfld: speed, full-load torque, drag torque [N m] */
};

/*
 * 1 when path names a VECTO file by its extension (.vmap or .vfld, any
 * case), with the kind in *kind; else 0.
 */
int vecto_kind_of(const char *path, enum vecto_kind *kind);

/*
 * Open a VECTO file (path NULL or "-": stdin) as it is shipped: lines
 * starting with 'c' are comments (kept as the table's '#' comments), a
 * header line of any wording (a first field that is not a number) is
 * replaced by the house names, a UTF-8 BOM, CRLF and the empty trailing
 * fields some files carry (",,,") are accepted, columns after the
 * ones named below are ignored.  The reader then yields the columns
 * n_rpm, torque_nm, fuel_g_h (VECTO_MAP) or n_rpm, torque_max_nm,
 * torque_drag_nm (VECTO_FLD), the numbers as written.  A row with fewer
 * fields or a field that is not a number dies naming file and line.
 * The reader's lines are the file's, or one more in a file without a
 * header line (the house names are a line of their own).
 */
struct csv_reader *vecto_open(const char *path, enum vecto_kind kind);

#endif
