/* conf: reader of "key = value" files (engine definitions). */
#include <ctype.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "conf.h"
#include "err.h"

static char *read_line(FILE *fp, const char *path, long line, int *eof);
static void add_entry(struct conf *c, char *s, long line);

/* Read one line of any length; *eof is set when the file has ended. */
static char *
read_line(FILE *fp, const char *path, long line, int *eof)
{
	size_t len = 0, cap = 128;
	char *s = emalloc(cap);
	int ch;

	while ((ch = getc(fp)) != EOF && ch != '\n') {
		if (ch == '\0')
			die_at(path, line, "NUL byte in input");
		if (len + 1 >= cap)
			s = erealloc(s, cap *= 2);
		s[len++] = (char)ch;
	}
	if (ferror(fp))
		die("read error on %s:", path);
	*eof = ch == EOF && len == 0;
	if (len > 0 && s[len - 1] == '\r')
		len--;
	s[len] = '\0';
	return s;
}

char *
conf_trim(char *s)
{
	char *end;

	while (*s == ' ' || *s == '\t')
		s++;
	end = s + strlen(s);
	while (end > s && (end[-1] == ' ' || end[-1] == '\t'))
		*--end = '\0';
	return s;
}

static void
add_entry(struct conf *c, char *s, long line)
{
	char *eq, *key, *value, *p;

	if ((p = strchr(s, '#')) != NULL)
		*p = '\0';
	s = conf_trim(s);
	if (*s == '\0')
		return;
	if ((eq = strchr(s, '=')) == NULL)
		die_at(c->path, line, "expected 'key = value'");
	*eq = '\0';
	key = conf_trim(s);
	value = conf_trim(eq + 1);
	if (*key == '\0')
		die_at(c->path, line, "missing key before '='");
	for (p = key; *p != '\0'; p++)
		if (!islower((unsigned char)*p) && !isdigit((unsigned char)*p)
		    && *p != '_')
			die_at(c->path, line, "invalid key '%s'", key);
	if (*value == '\0')
		die_at(c->path, line, "%s: missing value", key);
	if (conf_get(c, key) != NULL)
		die_at(c->path, line, "%s: repeated key (first on line %ld)",
		    key, conf_get(c, key)->line);
	c->e = ereallocarray(c->e, c->n + 1, sizeof c->e[0]);
	c->e[c->n].key = estrdup(key);
	c->e[c->n].value = estrdup(value);
	c->e[c->n].line = line;
	c->n++;
}

struct conf *
conf_read(const char *path)
{
	struct conf *c = ecalloc(1, sizeof *c);
	FILE *fp;
	const char *slash;
	long line;
	int eof = 0;

	c->path = estrdup(path);
	slash = strrchr(path, '/');
	c->dir = estrdup(path);
	c->dir[slash ? (size_t)(slash - path + 1) : 0] = '\0';
	if ((fp = fopen(path, "rb")) == NULL)
		die("cannot open '%s':", path);
	for (line = 1; ; line++) {
		char *s = read_line(fp, path, line, &eof);

		if (eof) {
			free(s);
			break;
		}
		if (line == 1 && (unsigned char)s[0] == 0xEF &&
		    (unsigned char)s[1] == 0xBB && (unsigned char)s[2] == 0xBF)
			memmove(s, s + 3, strlen(s + 3) + 1);
		add_entry(c, s, line);
		free(s);
	}
	fclose(fp);
	return c;
}

const struct conf_entry *
conf_get(const struct conf *c, const char *key)
{
	size_t i;

	for (i = 0; i < c->n; i++)
		if (strcmp(c->e[i].key, key) == 0)
			return &c->e[i];
	return NULL;
}

char *
conf_path(const struct conf *c, const char *value)
{
	size_t nd = strlen(c->dir), nv = strlen(value);
	char *s;

	if (value[0] == '/')
		return estrdup(value);
	s = emalloc(nd + nv + 1);
	memcpy(s, c->dir, nd);
	memcpy(s + nd, value, nv + 1);
	return s;
}

void
conf_free(struct conf *c)
{
	size_t i;

	if (c == NULL)
		return;
	for (i = 0; i < c->n; i++) {
		free(c->e[i].key);
		free(c->e[i].value);
	}
	free(c->e);
	free(c->path);
	free(c->dir);
	free(c);
}
