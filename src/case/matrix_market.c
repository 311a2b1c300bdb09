/* matrix_market.c - the strict Matrix Market reader (see matrix_market.h).
 *
 * The format (NIST, "The Matrix Market Exchange Formats"): a banner line
 * "%%MatrixMarket matrix FORMAT FIELD SYMMETRY", comment lines starting
 * with '%', a size line ("ROWS COLS NNZ" for coordinate, "ROWS COLS" for
 * array), then one entry a line: "I J VALUE" (1-based) for coordinate, one
 * value a line in column-major order for array (the lower triangle, column
 * by column, for a symmetric array). Blank lines and comment lines are
 * allowed anywhere after the banner. The text is read line by line into a
 * fixed buffer; the entry array is sized by what the rest of the file can
 * hold, never by the declared count alone.
 */
#include "case/matrix_market.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "base/util.h"

#define MM_LINE_MAX 1024

typedef struct cursor {
  const char *name;
  const char *t;
  size_t len, pos;
  long line; /* of the line last returned */
  mhf_error *err;
} cursor;

#define MM_FAIL(cu, col, ...) \
  mhf_error_set((cu)->err, MHF_EINPUT, (cu)->name, (cu)->line, (col), __VA_ARGS__)

/* The next line into buf (without its end of line). 1: a line, 0: the end
 * of the text, < 0: an error (set). */
static int next_line(cursor *cu, char *buf) {
  if (cu->pos >= cu->len)
    return 0;
  cu->line++;
  size_t k = 0;
  while (cu->pos < cu->len && cu->t[cu->pos] != '\n') {
    char ch = cu->t[cu->pos++];
    if (ch == '\0')
      return MM_FAIL(cu, (long)k + 1, "the file contains a NUL byte: not a text file");
    if (k == MM_LINE_MAX)
      return MM_FAIL(cu, MM_LINE_MAX + 1, "the line is longer than %d characters", MM_LINE_MAX);
    buf[k++] = ch;
  }
  if (cu->pos < cu->len)
    cu->pos++; /* the '\n' */
  if (k > 0 && buf[k - 1] == '\r')
    k--;
  buf[k] = '\0';
  return 1;
}

/* 1 when a line holds nothing but blanks, or is a comment */
static int skippable(const char *s) {
  while (*s == ' ' || *s == '\t')
    s++;
  return *s == '\0' || *s == '%';
}

/* The next blank-separated token of s from *at: its start (column *col,
 * 1-based) and length; 0 when there is none. */
static size_t token(const char *s, size_t *at, const char **tok, long *col) {
  size_t i = *at;
  while (s[i] == ' ' || s[i] == '\t')
    i++;
  size_t b = i;
  while (s[i] && s[i] != ' ' && s[i] != '\t')
    i++;
  *tok = s + b;
  *col = (long)b + 1;
  *at = i;
  return i - b;
}

/* A whole number of at most 15 digits (no sign) */
static int parse_count(const char *tok, size_t l, size_t *out) {
  if (l == 0 || l > 15)
    return -1;
  size_t v = 0;
  for (size_t k = 0; k < l; k++) {
    if (tok[k] < '0' || tok[k] > '9')
      return -1;
    v = v * 10 + (size_t)(tok[k] - '0');
  }
  *out = v;
  return 0;
}

static int parse_value(cursor *cu, const char *tok, size_t l, long col, double *out) {
  char word[32];
  size_t wl = l < sizeof word - 1 ? l : sizeof word - 1;
  for (size_t k = 0; k < wl; k++)
    word[k] = (char)tolower((unsigned char)tok[k]);
  word[wl] = '\0';
  const char *w = word + (word[0] == '+' || word[0] == '-');
  if (strcmp(w, "nan") == 0 || strcmp(w, "inf") == 0 || strcmp(w, "infinity") == 0)
    return MM_FAIL(cu, col, "the value must be a finite number, not '%.*s'", (int)l, tok);
  double v;
  size_t used = 0;
  if (mhf__parse_double(tok, &v, &used) != 0 || used != l)
    return MM_FAIL(cu, col, "the value must be a number, not '%.*s'", (int)(l > 40 ? 40 : l), tok);
  if (!isfinite(v))
    return MM_FAIL(cu, col, "the value '%.*s' is out of range (not a finite double)",
                   (int)(l > 40 ? 40 : l), tok);
  *out = v;
  return MHF_OK;
}

/* "%%MatrixMarket matrix FORMAT FIELD SYMMETRY" */
static int parse_banner(cursor *cu, char *buf, mhf__mm *m) {
  int r = next_line(cu, buf);
  if (r < 0)
    return r;
  if (r == 0) {
    cu->line = 1;
    return MM_FAIL(cu, 1,
                   "the file is empty: a Matrix Market file starts with "
                   "'%%%%MatrixMarket matrix coordinate real general'");
  }
  const char *tok[6];
  size_t tl[6], at = 0, nt = 0;
  long col[6];
  while (nt < 6 && (tl[nt] = token(buf, &at, &tok[nt], &col[nt])) > 0)
    nt++;
  if (nt == 0 || tl[0] != 14 || strncasecmp(tok[0], "%%MatrixMarket", 14) != 0)
    return MM_FAIL(cu, 1,
                   "not a Matrix Market file: the first line must start with "
                   "'%%%%MatrixMarket matrix'");
  if (nt < 5 || nt > 5)
    return MM_FAIL(cu, nt > 5 ? col[5] : 1,
                   "the banner must be '%%%%MatrixMarket matrix FORMAT FIELD SYMMETRY' "
                   "(%zu words after %%%%MatrixMarket, want 4)",
                   nt - 1);
  if (tl[1] != 6 || strncasecmp(tok[1], "matrix", 6) != 0)
    return MM_FAIL(cu, col[1], "only matrices are read, not '%.*s'", (int)tl[1], tok[1]);
  if (tl[2] == 10 && strncasecmp(tok[2], "coordinate", 10) == 0)
    m->array = 0;
  else if (tl[2] == 5 && strncasecmp(tok[2], "array", 5) == 0)
    m->array = 1;
  else
    return MM_FAIL(cu, col[2], "unknown format '%.*s' (coordinate or array)", (int)tl[2], tok[2]);
  int real = (tl[3] == 4 && strncasecmp(tok[3], "real", 4) == 0) ||
             (tl[3] == 6 && strncasecmp(tok[3], "double", 6) == 0);
  if (!real) {
    static const char *const other[] = {"integer", "pattern", "complex"};
    for (int k = 0; k < 3; k++)
      if (tl[3] == strlen(other[k]) && strncasecmp(tok[3], other[k], tl[3]) == 0)
        return MM_FAIL(cu, col[3],
                       "the field is '%s': only real matrices are read (write the header "
                       "'real' and every value as a number)",
                       other[k]);
    return MM_FAIL(cu, col[3], "unknown field '%.*s' (only real is read)", (int)tl[3], tok[3]);
  }
  if (tl[4] == 7 && strncasecmp(tok[4], "general", 7) == 0)
    m->symmetric = 0;
  else if (tl[4] == 9 && strncasecmp(tok[4], "symmetric", 9) == 0)
    m->symmetric = 1;
  else
    return MM_FAIL(cu, col[4], "the symmetry is '%.*s': only general and symmetric are read",
                   (int)(tl[4] > 40 ? 40 : tl[4]), tok[4]);
  return MHF_OK;
}

/* the size line: ROWS COLS [NNZ]; *declared = NNZ, or the number of values
 * of an array */
static int parse_size(cursor *cu, char *buf, size_t max_dim, mhf__mm *m, size_t *declared) {
  int r;
  while ((r = next_line(cu, buf)) == 1 && skippable(buf))
    ;
  if (r < 0)
    return r;
  if (r == 0)
    return MM_FAIL(cu, 1, "the file ends before its size line ('ROWS COLS%s')",
                   m->array ? "" : " ENTRIES");
  m->size_line = cu->line;
  size_t want = m->array ? 2 : 3, v[3] = {0, 0, 0}, at = 0;
  const char *names[3] = {"the number of rows", "the number of columns", "the number of entries"};
  for (size_t k = 0; k < want; k++) {
    const char *tok;
    long col;
    size_t l = token(buf, &at, &tok, &col);
    if (l == 0)
      return MM_FAIL(cu, col, "the size line must be 'ROWS COLS%s': %s is missing",
                     m->array ? "" : " ENTRIES", names[k]);
    if (parse_count(tok, l, &v[k]) != 0)
      return MM_FAIL(cu, col, "%s must be a whole number of at most 15 digits, not '%.*s'",
                     names[k], (int)(l > 40 ? 40 : l), tok);
  }
  const char *tok;
  long col;
  if (token(buf, &at, &tok, &col) > 0)
    return MM_FAIL(cu, col, "the size line has more than %zu numbers (%s format: 'ROWS COLS%s')",
                   want, m->array ? "array" : "coordinate", m->array ? "" : " ENTRIES");
  if (v[0] == 0 || v[1] == 0)
    return MM_FAIL(cu, 1, "the matrix is %zu x %zu: it has no entries", v[0], v[1]);
  if (v[0] > max_dim || v[1] > max_dim)
    return MM_FAIL(cu, 1, "the matrix is %zu x %zu: at most %zu rows and columns are supported",
                   v[0], v[1], max_dim);
  if (m->symmetric && v[0] != v[1])
    return MM_FAIL(cu, 1, "a symmetric matrix must be square, not %zu x %zu", v[0], v[1]);
  m->rows = v[0];
  m->cols = v[1];
  size_t places = m->symmetric ? v[0] * (v[0] + 1) / 2 : v[0] * v[1];
  if (m->array)
    *declared = places;
  else if (v[2] > places)
    return MM_FAIL(cu, 1, "%zu entries declared, but a %s %zu x %zu matrix has only %zu places",
                   v[2], m->symmetric ? "symmetric (lower triangle)" : "general", v[0], v[1],
                   places);
  else
    *declared = v[2];
  return MHF_OK;
}

/* one entry line of a coordinate file */
static int parse_coordinate(cursor *cu, const char *buf, const mhf__mm *m, mhf__mm_entry *e) {
  size_t at = 0, idx[2];
  const char *tok;
  long col;
  for (int k = 0; k < 2; k++) {
    size_t l = token(buf, &at, &tok, &col);
    const char *what = k == 0 ? "row" : "column";
    size_t lim = k == 0 ? m->rows : m->cols;
    if (l == 0)
      return MM_FAIL(cu, col, "the entry must be 'ROW COLUMN VALUE': the %s is missing", what);
    if (parse_count(tok, l, &idx[k]) != 0)
      return MM_FAIL(cu, col, "the %s index must be a whole number, not '%.*s'", what,
                     (int)(l > 40 ? 40 : l), tok);
    if (idx[k] < 1 || idx[k] > lim)
      return MM_FAIL(cu, col, "the %s index %zu is out of range (1 to %zu)", what, idx[k], lim);
  }
  size_t l = token(buf, &at, &tok, &col);
  if (l == 0)
    return MM_FAIL(cu, col, "the entry must be 'ROW COLUMN VALUE': the value is missing");
  int rc = parse_value(cu, tok, l, col, &e->val);
  if (rc)
    return rc;
  if (token(buf, &at, &tok, &col) > 0)
    return MM_FAIL(cu, col, "text after the entry's value: one entry a line ('ROW COLUMN VALUE')");
  if (m->symmetric && idx[0] < idx[1])
    return MM_FAIL(cu, 1,
                   "entry (%zu, %zu) is above the diagonal: a symmetric file holds the lower "
                   "triangle only (row >= column)",
                   idx[0], idx[1]);
  e->row = idx[0] - 1;
  e->col = idx[1] - 1;
  e->line = cu->line;
  return MHF_OK;
}

static int entry_order(const void *a, const void *b) {
  const mhf__mm_entry *x = a, *y = b;
  if (x->col != y->col)
    return x->col < y->col ? -1 : 1;
  if (x->row != y->row)
    return x->row < y->row ? -1 : 1;
  return 0;
}

/* the entries after the size line; `declared` of them */
static int parse_entries(cursor *cu, char *buf, mhf__mm *m, size_t declared) {
  /* each entry needs at least "1 1 1\n" (coordinate) or "1\n" (array):
   * no more can be in the rest of the file */
  size_t room = (cu->len - cu->pos) / (m->array ? 2 : 6) + 1;
  size_t cap = declared < room ? declared : room;
  m->e = malloc((cap ? cap : 1) * sizeof *m->e);
  if (!m->e)
    return mhf_error_set(cu->err, MHF_ENOMEM, cu->name, 0, 0, "out of memory");
  size_t got = 0, ai = 0, aj = 0; /* the next array place (row, column) */
  int r;
  while ((r = next_line(cu, buf)) == 1) {
    if (skippable(buf))
      continue;
    if (got == declared)
      return MM_FAIL(cu, 1, "more entries than the %zu the size line (line %ld) declares", declared,
                     m->size_line);
    if (!m->array) {
      if (got == cap) /* cannot happen: room bounds the entries the text holds */
        return MM_FAIL(cu, 1, "more entries than the file can hold");
      int rc = parse_coordinate(cu, buf, m, &m->e[m->nnz]);
      if (rc)
        return rc;
      m->nnz++;
    } else {
      size_t at = 0;
      const char *tok;
      long col;
      size_t l = token(buf, &at, &tok, &col);
      double v;
      int rc = parse_value(cu, tok, l, col, &v);
      if (rc)
        return rc;
      if (token(buf, &at, &tok, &col) > 0)
        return MM_FAIL(cu, col, "text after the value: an array file holds one value a line");
      if (v != 0 && m->nnz < cap)
        m->e[m->nnz++] = (mhf__mm_entry){ai, aj, v, cu->line};
      if (++ai == m->rows)
        aj++, ai = m->symmetric ? aj : 0;
    }
    got++;
  }
  if (r < 0)
    return r;
  if (got < declared)
    return MM_FAIL(cu, 1,
                   "the file ends after %zu of the %zu %s its size line (line %ld) declares: it "
                   "is truncated",
                   got, declared, m->array ? "values" : "entries", m->size_line);
  qsort(m->e, m->nnz, sizeof *m->e, entry_order);
  for (size_t k = 1; k < m->nnz; k++)
    if (m->e[k].row == m->e[k - 1].row && m->e[k].col == m->e[k - 1].col) {
      long a = m->e[k - 1].line, b = m->e[k].line;
      cu->line = a > b ? a : b;
      return MM_FAIL(cu, 1, "entry (%zu, %zu) is given twice: on lines %ld and %ld",
                     m->e[k].row + 1, m->e[k].col + 1, a < b ? a : b, a > b ? a : b);
    }
  return MHF_OK;
}

int mhf__mm_parse(const char *name, const char *text, size_t len, size_t max_dim, mhf__mm *out,
                  mhf_error *err) {
  memset(out, 0, sizeof *out);
  cursor cu = {name, text, len, 0, 0, err};
  char buf[MM_LINE_MAX + 1];
  size_t declared = 0;
  int rc = parse_banner(&cu, buf, out);
  if (!rc)
    rc = parse_size(&cu, buf, max_dim, out, &declared);
  if (!rc)
    rc = parse_entries(&cu, buf, out, declared);
  if (rc)
    mhf__mm_free(out);
  return rc;
}

int mhf__mm_read(const char *path, size_t max_dim, mhf__mm *out, mhf_error *err) {
  memset(out, 0, sizeof *out);
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, (size_t)1 << 30, &text, &len, err);
  if (rc)
    return rc;
  rc = mhf__mm_parse(path, text, len, max_dim, out, err);
  free(text);
  return rc;
}

int mhf__mm_check_symmetric(const mhf__mm *m, const char *name, double rel, mhf_error *err) {
  if (m->symmetric)
    return MHF_OK;
  double amax = 0;
  for (size_t k = 0; k < m->nnz; k++)
    amax = fmax(amax, fabs(m->e[k].val));
  if (m->rows != m->cols)
    return mhf_error_set(err, MHF_EINPUT, name, m->size_line, 1,
                         "the matrix is %zu x %zu: it must be square", m->rows, m->cols);
  for (size_t k = 0; k < m->nnz; k++) {
    const mhf__mm_entry *x = &m->e[k];
    if (x->row == x->col)
      continue;
    mhf__mm_entry key = {x->col, x->row, 0, 0};
    const mhf__mm_entry *y = bsearch(&key, m->e, m->nnz, sizeof *m->e, entry_order);
    double b = y ? y->val : 0;
    if (fabs(x->val - b) > rel * amax)
      return mhf_error_set(err, MHF_EINPUT, name, x->line, 1,
                           "the matrix is not symmetric: entry (%zu, %zu) = %.17g but (%zu, %zu) "
                           "= %.17g%s",
                           x->row + 1, x->col + 1, x->val, x->col + 1, x->row + 1, b,
                           y ? "" : " (not given)");
  }
  return MHF_OK;
}

void mhf__mm_to_dense(const mhf__mm *m, double *A) {
  memset(A, 0, m->rows * m->cols * sizeof *A);
  for (size_t k = 0; k < m->nnz; k++) {
    const mhf__mm_entry *x = &m->e[k];
    A[x->row + x->col * m->rows] = x->val;
    if (m->symmetric)
      A[x->col + x->row * m->rows] = x->val;
  }
}

void mhf__mm_free(mhf__mm *m) {
  if (!m)
    return;
  free(m->e);
  memset(m, 0, sizeof *m);
}
