/* rfrec: input rows kept as text, so that the tools can pass them through. */
#include <stdlib.h>
#include <string.h>

#include "csv.h"
#include "err.h"
#include "rfcli.h"

void
rf_recs_add(struct rf_recs *s, const struct csv_reader *r)
{
	size_t j;

	s->ncols = csv_ncols(r);
	if (s->n == s->cap) {
		s->cap = s->cap * 2 + 256;
		s->off = ereallocarray(s->off, s->cap, s->ncols *
		    sizeof(*s->off));
	}
	for (j = 0; j < s->ncols; j++) {
		const char *f = csv_field(r, j);
		size_t k = strlen(f) + 1;

		if (s->bufcap - s->len < k) {
			s->bufcap = (s->bufcap + k) * 2;
			s->buf = erealloc(s->buf, s->bufcap);
		}
		memcpy(s->buf + s->len, f, k);
		s->off[s->n * s->ncols + j] = s->len;
		s->len += k;
	}
	s->n++;
}

const char *
rf_recs_field(const struct rf_recs *s, size_t i, size_t j)
{
	return s->buf + s->off[i * s->ncols + j];
}

void
rf_recs_clear(struct rf_recs *s)
{
	s->n = 0;
	s->len = 0;
}

void
rf_recs_free(struct rf_recs *s)
{
	free(s->off);
	free(s->buf);
	memset(s, 0, sizeof(*s));
}
