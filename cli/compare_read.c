/* compare_read.c - the history reader of `mhf compare` (compare_read.h).
 *
 * CLI-only, like compare.c, but apart from it so that the fuzz target
 * (tests/fuzz/fuzz_compare.c) builds it without the rest of the tool. */
#include "compare_read.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "tool.h"

void cmp_table_free(cmp_table *t) {
  if (t->names)
    for (size_t c = 0; c < t->ncol; c++)
      free(t->names[c]);
  free(t->names);
  free(t->v);
  free(t->line);
}

static int is_sep(char ch, int comma) {
  return comma ? ch == ',' : (ch == ' ' || ch == '\t');
}

/* The fields of one line (text NUL-terminated in place): starts and count. */
static size_t split(char *s, int comma, char **fld, size_t max) {
  size_t n = 0;
  if (comma) {
    for (char *p = s;; p++) {
      if (n < max)
        fld[n] = p;
      n++;
      p = strchr(p, ',');
      if (!p)
        break;
      *p = '\0';
    }
    for (size_t k = 0; k < n && k < max; k++) { /* trim */
      while (*fld[k] == ' ' || *fld[k] == '\t')
        fld[k]++;
      char *e = fld[k] + strlen(fld[k]);
      while (e > fld[k] && (e[-1] == ' ' || e[-1] == '\t'))
        *--e = '\0';
    }
    return n;
  }
  for (char *p = s; *p;) {
    while (is_sep(*p, 0))
      p++;
    if (!*p)
      break;
    if (n < max)
      fld[n] = p;
    n++;
    while (*p && !is_sep(*p, 0))
      p++;
    if (*p)
      *p++ = '\0';
  }
  return n;
}

int cmp_parse_num(const char *s, double *v) {
  size_t used;
  return mhf__parse_double(s, v, &used) == 0 && s[used] == '\0' && isfinite(*v) ? 0 : -1;
}

/* Read path as a table. comma: -1 auto (comma if the first line has one),
 * header: -1 auto (when the first field of the first line is not a number).
 * Lines that are empty or start with # or % are skipped. Errors name the
 * file, line and column (MHF_EINPUT), or MHF_EIO. */
int cmp_table_read(const char *path, int comma, int header, cmp_table *t, mhf_error *err) {
  memset(t, 0, sizeof *t);
  t->path = path;
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, CMP_MAX_BYTES, &text, &len, err);
  if (rc)
    return rc;
  char **fld = malloc(CMP_MAX_COLS * sizeof(char *));
  size_t cap = 0;
  if (!fld) {
    free(text);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  }
  long lineno = 0;
  char *next = text;
  while (next && *next) {
    char *s = next, *nl = strchr(s, '\n');
    next = nl ? nl + 1 : NULL;
    if (nl)
      *nl = '\0';
    lineno++;
    size_t L = strlen(s);
    if (L != (size_t)((nl ? nl : text + len) - s)) {
      rc = mhf_error_set(err, MHF_EINPUT, path, lineno, (long)L + 1, "a NUL byte: not a text file");
      goto done;
    }
    if (L && s[L - 1] == '\r')
      s[--L] = '\0';
    const char *q = s;
    while (*q == ' ' || *q == '\t')
      q++;
    if (!*q || *q == '#' || *q == '%')
      continue;
    if (comma < 0)
      comma = strchr(s, ',') != NULL;
    char *base = s;
    size_t nf = split(s, comma, fld, CMP_MAX_COLS);
    if (nf > CMP_MAX_COLS) {
      rc = mhf_error_set(err, MHF_EINPUT, path, lineno, 1, "more than %d columns", CMP_MAX_COLS);
      goto done;
    }
    if (t->ncol == 0 && !t->names) { /* the first line: a header? */
      double v;
      if (header < 0) /* a header starts with a name (t), a row with a number */
        header = cmp_parse_num(fld[0], &v) != 0;
      if (header) {
        if (!(t->names = calloc(nf, sizeof(char *)))) {
          rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
          goto done;
        }
        t->ncol = nf;
        t->header_line = lineno;
        for (size_t k = 0; k < nf; k++)
          if (!(t->names[k] = strdup(fld[k]))) {
            rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
            goto done;
          }
        continue;
      }
      t->ncol = nf;
    }
    if (nf != t->ncol) {
      long col = nf > t->ncol ? (long)(fld[t->ncol] - base) + 1 : (long)L + 1;
      rc = mhf_error_set(err, MHF_EINPUT, path, lineno, col,
                         "this row has %zu columns, the %s %zu (ragged rows)", nf,
                         t->names ? "header has" : "first row has", t->ncol);
      goto done;
    }
    if (t->nrow == cap) {
      size_t nc = cap ? 2 * cap : 1024;
      double *v = realloc(t->v, nc * t->ncol * sizeof(double));
      long *ln = v ? realloc(t->line, nc * sizeof(long)) : NULL;
      if (v)
        t->v = v;
      if (ln)
        t->line = ln;
      if (!v || !ln) {
        rc = mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
        goto done;
      }
      cap = nc;
    }
    for (size_t k = 0; k < nf; k++)
      if (cmp_parse_num(fld[k], &t->v[t->nrow * t->ncol + k])) {
        rc = mhf_error_set(err, MHF_EINPUT, path, lineno, (long)(fld[k] - base) + 1,
                           "'%.40s' is not a finite number", fld[k]);
        goto done;
      }
    t->line[t->nrow++] = lineno;
  }
  if (t->nrow == 0)
    rc = mhf_error_set(err, MHF_EINPUT, path, lineno > 0 ? lineno : 1, 1,
                       "no rows of numbers in the file");
done:
  free(fld);
  free(text);
  if (rc) {
    cmp_table_free(t);
    memset(t, 0, sizeof *t);
  }
  return rc;
}

/* Column by header name, or by 1-based number; -1 if none. */
long cmp_table_col(const cmp_table *t, const char *spec) {
  double v;
  if (cmp_parse_num(spec, &v) == 0) {
    if (v != floor(v) || v < 1 || v > 1e9)
      return -2;
    return (long)v - 1;
  }
  for (size_t c = 0; t->names && c < t->ncol; c++)
    if (strcmp(t->names[c], spec) == 0)
      return (long)c;
  return -1;
}

/* The overlap [t0, t1] of the run's grid (rows r0 .. r0 + m - 1) and OTHER. */
int cmp_overlap(const cmp_table *rt, const cmp_table *ot, const double *tt, size_t *r0, size_t *m,
                double *t0, double *t1, mhf_error *err) {
  double a = fmax(rt->v[0], tt[0]), b = fmin(rt->v[(rt->nrow - 1) * rt->ncol], tt[ot->nrow - 1]);
  double dt = rt->nrow > 1 ? rt->v[rt->ncol] - rt->v[0] : 1.0, tol = 1e-9 * dt;
  size_t k = 0;
  while (k < rt->nrow && rt->v[k * rt->ncol] < a - tol)
    k++;
  size_t e = k;
  while (e < rt->nrow && rt->v[e * rt->ncol] <= b + tol)
    e++;
  *r0 = k, *m = e - k, *t0 = a, *t1 = b;
  if (*m < 2) {
    return mhf_error_set(err, MHF_EINPUT, ot->path, ot->line[0], 1,
                         "no overlap with the run: OTHER spans [%.9g, %.9g], the run [%.9g, %.9g]",
                         tt[0], tt[ot->nrow - 1], rt->v[0], rt->v[(rt->nrow - 1) * rt->ncol]);
  }
  return 0;
}

/* OTHER's times (its time column, or the run's step from 0); they must increase. */
int cmp_other_times(const cmp_table *ot, long tcol, double dt, double *tt, mhf_error *err) {
  for (size_t k = 0; k < ot->nrow; k++) {
    tt[k] = tcol >= 0 ? ot->v[k * ot->ncol + (size_t)tcol] : (double)k * dt;
    if (k && !(tt[k] > tt[k - 1])) {
      return mhf_error_set(err, MHF_EINPUT, ot->path, ot->line[k], 1,
                           "the time %.9g does not increase (the row before: %.9g)", tt[k],
                           tt[k - 1]);
    }
  }
  return 0;
}
