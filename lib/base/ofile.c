/* ofile: output files written atomically (temporary name, then rename). */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>	/* POSIX stat: is the path a device or a FIFO? */

#include "err.h"
#include "ofile.h"

#define MAXOPEN 4

static struct ofile *open_files[MAXOPEN];

static void remove_all(void);
static void forget(struct ofile *f);
static int special(const char *path);
static void remove_tmp(const char *tmp);

/* Cleanup run by die(): remove every temporary file still open. */
static void
remove_all(void)
{
	int i;

	for (i = 0; i < MAXOPEN; i++)
		if (open_files[i] != NULL) {
			if (open_files[i]->fp != NULL)
				fclose(open_files[i]->fp);
			remove_tmp(open_files[i]->tmp);
			open_files[i] = NULL;
		}
}

static void
forget(struct ofile *f)
{
	int i, left = 0;

	for (i = 0; i < MAXOPEN; i++) {
		if (open_files[i] == f)
			open_files[i] = NULL;
		left += open_files[i] != NULL;
	}
	if (!left)
		err_atexit_remove(remove_all);
	free(f->tmp);
	free(f->path);
	f->tmp = f->path = NULL;
	f->fp = NULL;
}

/* Remove the temporary file, if the output has one (not a device). */
static void
remove_tmp(const char *tmp)
{
	if (tmp != NULL)
		remove(tmp);
}

/* Whether path exists and is not a regular file (a device such as
 * /dev/null, a FIFO): renaming over it would replace it. */
static int
special(const char *path)
{
	struct stat st;

	return stat(path, &st) == 0 && !S_ISREG(st.st_mode) &&
	    !S_ISDIR(st.st_mode);
}

FILE *
ofile_open(struct ofile *f, const char *path)
{
	size_t n = strlen(path);
	int i, any = 0;

	for (i = 0; i < MAXOPEN; i++)
		any += open_files[i] != NULL;
	for (i = 0; i < MAXOPEN && open_files[i] != NULL; i++)
		;
	if (i == MAXOPEN)
		die("internal error: too many output files");
	f->path = estrdup(path);
	f->tmp = NULL;
	if (special(path)) {
		if ((f->fp = fopen(path, "wb")) == NULL)
			die("cannot open '%s':", path);
	} else {
		f->tmp = emalloc(n + 5);
		memcpy(f->tmp, path, n);
		memcpy(f->tmp + n, ".tmp", 5);
		if ((f->fp = fopen(f->tmp, "wb")) == NULL)
			die("cannot create '%s':", f->tmp);
	}
	open_files[i] = f;
	if (!any)
		err_atexit(remove_all);
	return f->fp;
}

void
ofile_commit(struct ofile *f)
{
	int bad = fflush(f->fp) != 0 || ferror(f->fp);

	if (fclose(f->fp) != 0)
		bad = 1;
	f->fp = NULL;
	if (bad) {
		int saved = errno ? errno : EIO;

		remove_tmp(f->tmp);
		forget(f);
		errno = saved;
		die("write error:");
	}
	if (f->tmp != NULL && rename(f->tmp, f->path) != 0) {
		int saved = errno;

		remove(f->tmp);
		forget(f);
		errno = saved;
		die("cannot rename to '%s':", f->path);
	}
	forget(f);
}

void
ofile_abort(struct ofile *f)
{
	if (f->fp != NULL)
		fclose(f->fp);
	f->fp = NULL;
	remove_tmp(f->tmp);
	forget(f);
}
