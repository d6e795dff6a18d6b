/* ofile: output files written atomically (temporary name, then rename). */
#ifndef OFILE_H
#define OFILE_H

#include <stdio.h>

struct ofile {
	char *path;	/* final name */
	char *tmp;	/* path + ".tmp" while being written, or NULL:
			   written directly (a device or a FIFO) */
	FILE *fp;
};

/*
 * Open path for writing under the temporary name path.tmp; if the
 * program dies before ofile_commit, the temporary file is removed, so no
 * half-written file is ever left under either name.  A path that exists
 * and is neither a regular file nor a directory (/dev/null, a FIFO) is
 * written directly: renaming over it would replace the device.  At most
 * 4 files at once.  Dies when the file cannot be created.
 */
FILE *ofile_open(struct ofile *f, const char *path);

/* Flush, close (a write error dies and removes the file) and rename the
 * file to its final name. */
void ofile_commit(struct ofile *f);

/* Close and remove the temporary file without committing. */
void ofile_abort(struct ofile *f);

#endif
