/* record.c - ground-motion record readers (see mhf/record.h and docs/records.md).
 *
 * The ground acceleration a_g(t) of MODEL.md (E1) comes from a file in one of
 * the formats below. Everything happens on the text in memory: the file is
 * split into lines (LF, CRLF or CR), comment lines (`#`, `%`) are dropped,
 * the data lines are cut into fields and the fields are parsed as numbers by
 * our own grammar check followed by strtod under a private "C" locale
 * (uselocale), so the process locale (a decimal comma, say) never changes the
 * result and NaN, Inf and hex floats are refused.
 *
 * Interpretation (AT2 header, stream of values, table with a time column,
 * CSV) is decided after tokenising, from the header line and the column
 * counts; docs/records.md states the rules.
 */
#include "mhf/record.h"

#include <errno.h>
#include <stdarg.h>
#include <stdint.h>
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* Lines searched for the AT2 NPTS/DT header (the standard files have it on line 4). */
#define RD_AT2_HEADER_LINES 8
/* A token longer than this is refused (no real record needs it). */
#define RD_TOKEN_MAX 96
/* Largest record file read (1e8 values of 20 characters). */
#define RD_FILE_MAX ((size_t)1 << 31)
/* Upper bound on the numbers held while parsing (all columns of a table). */
#define RD_VALUES_MAX ((size_t)MHF_RECORD_NPTS_MAX * 8)

/* ---- characters (no <ctype.h>: it follows the process locale) ---------- */

static int rd_digit(char c) {
  return c >= '0' && c <= '9';
}
static int rd_space(char c) {
  return c == ' ' || c == '\t' || c == '\f' || c == '\v';
}
static int rd_alpha(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z');
}
static char rd_lower(char c) {
  return (c >= 'A' && c <= 'Z') ? (char)(c - 'A' + 'a') : c;
}

/* ---- lines ---------------------------------------------------------------- */

typedef struct rd_line {
  const char *s; /* first character (no line terminator)   */
  size_t n;      /* length                                  */
  long no;       /* 1-based line number                     */
} rd_line;

typedef struct rd_cursor {
  const char *p, *end;
  long no;
} rd_cursor;

static void rd_cursor_init(rd_cursor *c, const char *text, size_t len) {
  c->p = text;
  c->end = text + len;
  c->no = 0;
  /* a UTF-8 byte-order mark is not data */
  if (len >= 3 && (unsigned char)text[0] == 0xEF && (unsigned char)text[1] == 0xBB &&
      (unsigned char)text[2] == 0xBF)
    c->p += 3;
}

static int rd_next_line(rd_cursor *c, rd_line *l) {
  if (c->p >= c->end)
    return 0;
  const char *q = c->p;
  while (q < c->end && *q != '\n' && *q != '\r')
    q++;
  l->s = c->p;
  l->n = (size_t)(q - c->p);
  l->no = ++c->no;
  if (q < c->end) {
    if (*q == '\r' && q + 1 < c->end && q[1] == '\n')
      q += 2;
    else
      q++;
  }
  c->p = q;
  return 1;
}

enum { RD_BLANK, RD_COMMENT, RD_DATA };

static int rd_classify(const rd_line *l) {
  size_t i = 0;
  while (i < l->n && rd_space(l->s[i]))
    i++;
  if (i == l->n)
    return RD_BLANK;
  if (l->s[i] == '#' || l->s[i] == '%')
    return RD_COMMENT;
  return RD_DATA;
}

/* ---- numbers -------------------------------------------------------------- */

/* Length of the longest prefix of s[0..n) that is a decimal number
 *   [+-] (digits [. digits*] | . digits) [(e|E|d|D) [+-] digits]
 * (D is the Fortran double-precision exponent); 0 if there is none. */
static size_t rd_scan_number(const char *s, size_t n) {
  size_t i = 0, nd = 0;
  if (i < n && (s[i] == '+' || s[i] == '-'))
    i++;
  while (i < n && rd_digit(s[i]))
    i++, nd++;
  if (i < n && s[i] == '.') {
    i++;
    while (i < n && rd_digit(s[i]))
      i++, nd++;
  }
  if (nd == 0)
    return 0;
  if (i < n && (s[i] == 'e' || s[i] == 'E' || s[i] == 'd' || s[i] == 'D')) {
    size_t j = i + 1;
    if (j < n && (s[j] == '+' || s[j] == '-'))
      j++;
    size_t k = j;
    while (k < n && rd_digit(s[k]))
      k++;
    if (k > j)
      i = k;
  }
  return i;
}

enum { RD_NUM_OK, RD_NUM_SYNTAX, RD_NUM_NONFINITE, RD_NUM_RANGE, RD_NUM_LONG };

/* s[0..n) must be exactly one number. The caller has switched the thread to
 * the C locale, so strtod reads '.' as the decimal point. */
static int rd_parse_number(const char *s, size_t n, double *v) {
  if (n == 0 || rd_scan_number(s, n) != n) {
    size_t i = (n > 0 && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
    if (n - i >= 3) {
      char a = rd_lower(s[i]), b = rd_lower(s[i + 1]), c = rd_lower(s[i + 2]);
      if ((a == 'n' && b == 'a' && c == 'n') || (a == 'i' && b == 'n' && c == 'f'))
        return RD_NUM_NONFINITE;
    }
    return RD_NUM_SYNTAX;
  }
  if (n >= RD_TOKEN_MAX)
    return RD_NUM_LONG;
  char buf[RD_TOKEN_MAX];
  for (size_t i = 0; i < n; i++)
    buf[i] = (s[i] == 'd' || s[i] == 'D') ? 'e' : s[i];
  buf[n] = '\0';
  errno = 0;
  char *end = NULL;
  double x = strtod(buf, &end);
  if (end != buf + n)
    return RD_NUM_SYNTAX;
  if (!isfinite(x))
    return RD_NUM_RANGE;
  (void)errno; /* ERANGE on underflow: a tiny value is still a value */
  *v = x;
  return RD_NUM_OK;
}

/* Copy a token into buf for a message, replacing control bytes, shortened. */
static const char *rd_show(const char *s, size_t n, char *buf, size_t len) {
  size_t m = n < len - 4 ? n : len - 4, i;
  for (i = 0; i < m; i++) {
    unsigned char c = (unsigned char)s[i];
    buf[i] = (c < 32 || c == 127) ? '?' : (char)c;
  }
  if (m < n) {
    memcpy(buf + i, "...", 3);
    i += 3;
  }
  buf[i] = '\0';
  return buf;
}

/* ---- parse state ------------------------------------------------------------ */

typedef struct rd_row {
  long line;    /* line number                 */
  size_t first; /* index of its first value    */
  size_t n;     /* number of values            */
} rd_row;

typedef struct rd_ctx {
  const char *name; /* for messages, "" if none */
  mhf_error *err;
  const mhf_record_options *opt;
  double *v; /* every number, in reading order */
  long *col; /* its 1-based column           */
  size_t nv, capv;
  rd_row *rows;
  size_t nrows, caprows;
} rd_ctx;

static int rd_fail(rd_ctx *c, int code, long line, long col, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

static int rd_fail(rd_ctx *c, int code, long line, long col, const char *fmt, ...) {
  char msg[MHF_ERROR_MESSAGE_MAX];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return mhf_error_set(c->err, code, c->name, line, col, "%s", msg);
}

static int rd_reserve_values(rd_ctx *c, size_t want) {
  if (want <= c->capv)
    return MHF_OK;
  size_t cap = c->capv ? c->capv : 1024;
  while (cap < want)
    cap *= 2;
  double *v = realloc(c->v, cap * sizeof *v);
  if (!v)
    return rd_fail(c, MHF_ENOMEM, 0, 0, "out of memory holding %zu values", want);
  c->v = v;
  long *col = realloc(c->col, cap * sizeof *col);
  if (!col)
    return rd_fail(c, MHF_ENOMEM, 0, 0, "out of memory holding %zu values", want);
  c->col = col;
  c->capv = cap;
  return MHF_OK;
}

static int rd_push_value(rd_ctx *c, double x, long line, long col) {
  if (c->nv >= RD_VALUES_MAX)
    return rd_fail(c, MHF_EINPUT, line, col, "more than %zu numbers: not a record", RD_VALUES_MAX);
  if (c->nv == c->capv) {
    int rc = rd_reserve_values(c, c->nv + 1);
    if (rc)
      return rc;
  }
  c->v[c->nv] = x;
  c->col[c->nv] = col;
  c->nv++;
  return MHF_OK;
}

static int rd_push_row(rd_ctx *c, long line, size_t first) {
  if (c->nrows == c->caprows) {
    size_t cap = c->caprows ? 2 * c->caprows : 1024;
    rd_row *r = realloc(c->rows, cap * sizeof *r);
    if (!r)
      return rd_fail(c, MHF_ENOMEM, line, 0, "out of memory holding %zu rows", cap);
    c->rows = r;
    c->caprows = cap;
  }
  c->rows[c->nrows].line = line;
  c->rows[c->nrows].first = first;
  c->rows[c->nrows].n = 0;
  c->nrows++;
  return MHF_OK;
}

/* ---- fields ------------------------------------------------------------------ */

typedef struct rd_fields {
  const char *s;
  size_t n, pos;
  char delim; /* ',' or ';' for delimited lines; 0: runs of blanks/tabs */
  int done;
} rd_fields;

static void rd_fields_init(rd_fields *f, const rd_line *l, char delim) {
  f->s = l->s;
  f->n = l->n;
  f->pos = 0;
  f->delim = delim;
  f->done = 0;
}

/* Next field: 1 and (*fs, *fn, *fcol 1-based) or 0 at the end of the line.
 * Delimited lines: fields are trimmed and may be "quoted"; an empty field is
 * returned as *fn == 0 (the caller reports it), except trailing ones. */
static int rd_next_field(rd_fields *f, const char **fs, size_t *fn, long *fcol) {
  if (f->done)
    return 0;
  if (!f->delim) {
    while (f->pos < f->n && rd_space(f->s[f->pos]))
      f->pos++;
    if (f->pos >= f->n) {
      f->done = 1;
      return 0;
    }
    size_t b = f->pos;
    while (f->pos < f->n && !rd_space(f->s[f->pos]))
      f->pos++;
    *fs = f->s + b;
    *fn = f->pos - b;
    *fcol = (long)b + 1;
    return 1;
  }
  /* delimited: stop if everything left is blanks and empty fields */
  size_t k = f->pos;
  while (k < f->n && (rd_space(f->s[k]) || f->s[k] == f->delim))
    k++;
  if (k >= f->n) {
    f->done = 1;
    return 0;
  }
  size_t b = f->pos, e = b;
  while (e < f->n && f->s[e] != f->delim)
    e++;
  f->pos = e + 1;
  size_t tb = b, te = e;
  while (tb < te && rd_space(f->s[tb]))
    tb++;
  while (te > tb && rd_space(f->s[te - 1]))
    te--;
  if (te - tb >= 2 && f->s[tb] == '"' && f->s[te - 1] == '"')
    tb++, te--;
  *fs = f->s + tb;
  *fn = te - tb;
  *fcol = (long)(tb < f->n ? tb : b) + 1;
  return 1;
}

/* Delimiter of a data line: ';' when present (such files may hold decimal
 * commas, refused with a clear message), else ',', else blanks and tabs. */
static char rd_detect_delim(const rd_line *l) {
  if (memchr(l->s, ';', l->n))
    return ';';
  if (memchr(l->s, ',', l->n))
    return ',';
  return 0;
}

static int rd_bad_token(rd_ctx *c, int why, long line, long col, const char *s, size_t n,
                        char delim) {
  char show[48];
  rd_show(s, n, show, sizeof show);
  switch (why) {
  case RD_NUM_NONFINITE:
    return rd_fail(c, MHF_EINPUT, line, col,
                   "'%s' is not a finite number (NaN and Inf are refused)", show);
  case RD_NUM_RANGE:
    return rd_fail(c, MHF_EINPUT, line, col, "'%s' is out of the range of a double", show);
  case RD_NUM_LONG:
    return rd_fail(c, MHF_EINPUT, line, col, "number '%s' is longer than %d characters", show,
                   RD_TOKEN_MAX - 1);
  default:
    if (n == 0)
      return rd_fail(c, MHF_EINPUT, line, col, "empty field");
    if (delim == ';' && memchr(s, ',', n))
      return rd_fail(c, MHF_EINPUT, line, col,
                     "not a number: '%s' (a decimal comma? numbers use '.' whatever the locale)",
                     show);
    return rd_fail(c, MHF_EINPUT, line, col, "not a number: '%s'", show);
  }
}

/* Parse every field of a data line as a number into a new row. */
static int rd_parse_row(rd_ctx *c, const rd_line *l, char delim) {
  int rc = rd_push_row(c, l->no, c->nv);
  if (rc)
    return rc;
  rd_fields f;
  rd_fields_init(&f, l, delim);
  const char *fs;
  size_t fn;
  long fcol;
  while (rd_next_field(&f, &fs, &fn, &fcol)) {
    double x = 0;
    int why = rd_parse_number(fs, fn, &x);
    if (why != RD_NUM_OK)
      return rd_bad_token(c, why, l->no, fcol, fs, fn, delim);
    if ((rc = rd_push_value(c, x, l->no, fcol)))
      return rc;
  }
  c->rows[c->nrows - 1].n = c->nv - c->rows[c->nrows - 1].first;
  return MHF_OK;
}

/* 1 when no field of the line is a number (a header row of column names). */
static int rd_is_name_row(const rd_line *l, char delim) {
  rd_fields f;
  rd_fields_init(&f, l, delim);
  const char *fs;
  size_t fn;
  long fcol;
  int any = 0;
  while (rd_next_field(&f, &fs, &fn, &fcol)) {
    double x;
    if (fn == 0 || rd_parse_number(fs, fn, &x) != RD_NUM_SYNTAX)
      return 0;
    if (fn >= 3 && (rd_lower(fs[0]) == 'n' || rd_lower(fs[0]) == 'i')) {
      /* "nan"/"inf" would be a bad number, not a name */
      char a = rd_lower(fs[0]), b = rd_lower(fs[1]), d = rd_lower(fs[2]);
      if ((a == 'n' && b == 'a' && d == 'n') || (a == 'i' && b == 'n' && d == 'f'))
        return 0;
    }
    any = 1;
  }
  return any;
}

/* ---- text search helpers ------------------------------------------------- */

/* Position of word w (lower case) in s[0..n), case-insensitive, not inside a
 * longer word of letters; (size_t)-1 if absent. */
static size_t rd_find_word(const char *s, size_t n, const char *w) {
  size_t m = strlen(w);
  for (size_t i = 0; i + m <= n; i++) {
    size_t k = 0;
    while (k < m && rd_lower(s[i + k]) == w[k])
      k++;
    if (k < m)
      continue;
    if (i > 0 && rd_alpha(s[i - 1]))
      continue;
    if (i + m < n && rd_alpha(s[i + m]))
      continue;
    return i;
  }
  return (size_t)-1;
}

static size_t rd_skip_blanks(const char *s, size_t n, size_t i) {
  while (i < n && rd_space(s[i]))
    i++;
  return i;
}

/* Parse the number at s[i..n) (longest valid prefix); returns its length, 0 if none. */
static size_t rd_number_at(const char *s, size_t n, size_t i, double *v) {
  size_t m = rd_scan_number(s + i, n - i);
  if (m == 0 || rd_parse_number(s + i, m, v) != RD_NUM_OK)
    return 0;
  return m;
}

/* ---- AT2 header -------------------------------------------------------------- */

typedef struct rd_at2 {
  double npts_d; /* as written, checked before use */
  double dt;
  long line, npts_col, dt_col;
} rd_at2;

/* One of
 *   NPTS=  1559, DT= .02000 SEC        (old PEER)
 *   NPTS=3309, DT=0.0050SEC            (no spaces)
 *   NPTS=   5372, DT=   .0100 SEC,     (NGA-West2)
 *   3930 0.00500 NPTS, DT              (numbers first, then the words)
 * Returns 1 and fills h, 0 when the line is not of this kind. */
static int rd_at2_header(const rd_line *l, rd_at2 *h) {
  const char *s = l->s;
  size_t n = l->n;
  size_t p = rd_find_word(s, n, "npts");
  size_t q = rd_find_word(s, n, "dt");
  if (p == (size_t)-1 || q == (size_t)-1)
    return 0;
  h->line = l->no;
  /* keyed form: NPTS [=:] int ... DT [=:] number */
  size_t i = rd_skip_blanks(s, n, p + 4);
  if (i < n && (s[i] == '=' || s[i] == ':'))
    i = rd_skip_blanks(s, n, i + 1);
  size_t j = rd_skip_blanks(s, n, q + 2);
  if (j < n && (s[j] == '=' || s[j] == ':'))
    j = rd_skip_blanks(s, n, j + 1);
  double a, b;
  size_t ma = rd_number_at(s, n, i, &a);
  size_t mb = rd_number_at(s, n, j, &b);
  if (ma && mb) {
    h->npts_d = a;
    h->dt = b;
    h->npts_col = (long)i + 1;
    h->dt_col = (long)j + 1;
    return 1;
  }
  /* numbers first: two numbers, then the words NPTS and DT in that order */
  i = rd_skip_blanks(s, n, 0);
  ma = rd_number_at(s, n, i, &a);
  if (!ma)
    return 0;
  j = i + ma;
  if (j < n && s[j] == ',')
    j++;
  j = rd_skip_blanks(s, n, j);
  mb = rd_number_at(s, n, j, &b);
  if (!mb || j + mb > p || p > q)
    return 0;
  h->npts_d = a;
  h->dt = b;
  h->npts_col = (long)i + 1;
  h->dt_col = (long)j + 1;
  return 1;
}

/* ---- dt stated in a comment (a hint, see docs/records.md) ------------------ */

/* After a dt value at s[i..n): an optional unit that means seconds. */
static int rd_unit_is_seconds(const char *s, size_t n, size_t i, int required) {
  i = rd_skip_blanks(s, n, i);
  if (i >= n || !rd_alpha(s[i]))
    return !required;
  size_t b = i;
  while (i < n && rd_alpha(s[i]))
    i++;
  size_t m = i - b;
  char w[8] = {0};
  if (m >= sizeof w)
    return 0;
  for (size_t k = 0; k < m; k++)
    w[k] = rd_lower(s[b + k]);
  return !strcmp(w, "s") || !strcmp(w, "sec") || !strcmp(w, "secs") || !strcmp(w, "second") ||
         !strcmp(w, "seconds");
}

/* "dt = 0.005", "dt: 0.005 s", "spacing of 0.02 sec", "time step 0.01 s". */
static int rd_comment_dt(const rd_line *l, double *dt, long *col) {
  const char *s = l->s;
  size_t n = l->n;
  double v;
  size_t p = rd_find_word(s, n, "dt");
  if (p != (size_t)-1) {
    size_t i = rd_skip_blanks(s, n, p + 2);
    if (i < n && (s[i] == '=' || s[i] == ':')) {
      i = rd_skip_blanks(s, n, i + 1);
      size_t m = rd_number_at(s, n, i, &v);
      if (m && v > 0 && rd_unit_is_seconds(s, n, i + m, 0)) {
        *dt = v;
        *col = (long)i + 1;
        return 1;
      }
    }
  }
  static const char *const lead[][2] = {{"spacing", "of"}, {"time", "step"}};
  for (size_t k = 0; k < 2; k++) {
    p = rd_find_word(s, n, lead[k][0]);
    if (p == (size_t)-1)
      continue;
    size_t i = rd_skip_blanks(s, n, p + strlen(lead[k][0]));
    size_t w = strlen(lead[k][1]);
    if (i + w > n)
      continue;
    size_t t = 0;
    while (t < w && rd_lower(s[i + t]) == lead[k][1][t])
      t++;
    if (t < w)
      continue;
    i = rd_skip_blanks(s, n, i + w);
    if (i < n && (s[i] == '=' || s[i] == ':'))
      i = rd_skip_blanks(s, n, i + 1);
    size_t m = rd_number_at(s, n, i, &v);
    if (m && v > 0 && rd_unit_is_seconds(s, n, i + m, 1)) {
      *dt = v;
      *col = (long)i + 1;
      return 1;
    }
  }
  return 0;
}

/* ---- building the record --------------------------------------------------- */

static int rd_dt_agree(double a, double b) {
  return fabs(a - b) <= MHF_RECORD_DT_RTOL * fabs(b);
}

/* Copy values v[first + k*stride], k < npts, scaled, into a new record. */
static int rd_make(rd_ctx *c, size_t first, size_t stride, size_t npts, double dt,
                   mhf_record_format fmt, mhf_record_dt_source src, double t0, mhf_record **out) {
  if (npts > MHF_RECORD_NPTS_MAX)
    return rd_fail(c, MHF_EINPUT, 0, 0, "%zu samples is more than the %d allowed", npts,
                   MHF_RECORD_NPTS_MAX);
  double scale = c->opt->scale == 0 ? 1.0 : c->opt->scale;
  mhf_record *r = mhf_record_create(npts, dt, c->err);
  if (!r)
    return c->err ? c->err->code : MHF_ENOMEM;
  for (size_t k = 0; k < npts; k++) {
    size_t idx = first + k * stride;
    double x = c->v[idx] * scale;
    if (!isfinite(x)) {
      /* find the line of value idx: rows are in order */
      size_t lo = 0, hi = c->nrows;
      while (hi - lo > 1) {
        size_t mid = lo + (hi - lo) / 2;
        if (c->rows[mid].first <= idx)
          lo = mid;
        else
          hi = mid;
      }
      long line = c->nrows ? c->rows[lo].line : 0;
      mhf_record_destroy(r);
      return rd_fail(c, MHF_EINPUT, line, c->col[idx], "value %.17g times scale %.17g overflows",
                     c->v[idx], scale);
    }
    r->a[k] = x;
  }
  r->format = fmt;
  r->dt_source = src;
  r->t0 = t0;
  snprintf(r->path, sizeof r->path, "%s", c->name);
  *out = r;
  return MHF_OK;
}

typedef struct rd_hint {
  int have;
  double dt;
  long line, col;
} rd_hint;

/* dt for data without a time column: options, else a comment, else an error. */
static int rd_dt_plain(rd_ctx *c, const rd_hint *h, const char *what, double *dt,
                       mhf_record_dt_source *src) {
  double odt = c->opt->dt;
  if (odt > 0) {
    if (h->have && !rd_dt_agree(odt, h->dt))
      return rd_fail(c, MHF_EINPUT, h->line, h->col,
                     "dt %.17g was given but a comment in the file states dt %.17g", odt, h->dt);
    *dt = odt;
    *src = MHF_RECORD_DT_OPTION;
    return MHF_OK;
  }
  if (h->have) {
    *dt = h->dt;
    *src = MHF_RECORD_DT_COMMENT;
    return MHF_OK;
  }
  return rd_fail(c, MHF_EINPUT, 0, 0,
                 "%s does not state the sample step: give dt (the dt option; in a case, "
                 "excitation.ground.dt)",
                 what);
}

/* Is column tc (0-based) of the table strictly increasing? Returns 1, or 0
 * and the first row where it does not increase in *bad. */
static int rd_increasing(const rd_ctx *c, size_t tc, size_t *bad) {
  for (size_t k = 1; k < c->nrows; k++) {
    if (!(c->v[c->rows[k].first + tc] > c->v[c->rows[k - 1].first + tc])) {
      *bad = k;
      return 0;
    }
  }
  return 1;
}

/* Check that column 0 is a uniform time; dt from it. */
static int rd_time_column(rd_ctx *c, double *dt, double *t0) {
  size_t n = c->nrows;
  const double *v = c->v;
  double ta = v[c->rows[0].first], tb = v[c->rows[1].first];
  double ref = tb - ta;
  for (size_t k = 1; k < n; k++) {
    double t1 = v[c->rows[k].first], tp = v[c->rows[k - 1].first];
    double step = t1 - tp;
    double tol = MHF_RECORD_DT_RTOL * ref + 16 * 2.220446049250313e-16 * fabs(t1);
    if (!(fabs(step - ref) <= tol))
      return rd_fail(c, MHF_EINPUT, c->rows[k].line, c->col[c->rows[k].first],
                     "time %.17g: the step %.17g departs from %.17g (the first step) by more than "
                     "%g relative: the samples must be uniformly spaced",
                     t1, step, ref, MHF_RECORD_DT_RTOL);
  }
  *t0 = ta;
  *dt = (v[c->rows[n - 1].first] - ta) / (double)(n - 1);
  if (c->opt->dt > 0 && !rd_dt_agree(c->opt->dt, *dt))
    return rd_fail(c, MHF_EINPUT, c->rows[1].line, c->col[c->rows[1].first],
                   "dt %.17g was given but the time column has dt %.17g", c->opt->dt, *dt);
  return MHF_OK;
}

/* ---- the AT2 path ---------------------------------------------------------- */

static int rd_read_at2(rd_ctx *c, const char *text, size_t len, const rd_line *hl,
                       mhf_record **out) {
  rd_at2 h;
  if (!rd_at2_header(hl, &h))
    return rd_fail(c, MHF_EINPUT, hl->no, 1,
                   "AT2 header line without NPTS and DT values (expected e.g. 'NPTS=  1559, DT= "
                   ".02000 SEC')");
  if (!(h.npts_d >= 1) || h.npts_d != floor(h.npts_d))
    return rd_fail(c, MHF_EINPUT, h.line, h.npts_col, "NPTS %.17g is not a positive whole number",
                   h.npts_d);
  if (h.npts_d > MHF_RECORD_NPTS_MAX)
    return rd_fail(c, MHF_EINPUT, h.line, h.npts_col, "NPTS %.17g is more than the %d allowed",
                   h.npts_d, MHF_RECORD_NPTS_MAX);
  if (!(h.dt > 0))
    return rd_fail(c, MHF_EINPUT, h.line, h.dt_col, "DT %.17g must be positive", h.dt);
  size_t npts = (size_t)h.npts_d;
  if (c->opt->dt > 0 && !rd_dt_agree(c->opt->dt, h.dt))
    return rd_fail(c, MHF_EINPUT, h.line, h.dt_col,
                   "dt %.17g was given but the header has DT %.17g", c->opt->dt, h.dt);
  if (c->opt->column > 1)
    return rd_fail(c, MHF_EUSAGE, 0, 0, "column %d: an AT2 file has a single series",
                   c->opt->column);
  /* reserve for NPTS values, but never more than the text can hold (a
   * number and a separator take two bytes at least): a wrong NPTS in a small
   * file must not allocate much */
  int rc = rd_reserve_values(c, npts < len / 2 + 1 ? npts : len / 2 + 1);
  if (rc)
    return rc;
  rd_cursor cur;
  rd_line l;
  rd_cursor_init(&cur, text, len);
  while (rd_next_line(&cur, &l) && l.no < hl->no)
    ;
  long last = hl->no;
  while (rd_next_line(&cur, &l)) {
    if (rd_classify(&l) != RD_DATA)
      continue;
    if ((rc = rd_parse_row(c, &l, 0)))
      return rc;
    last = l.no;
  }
  if (c->nv != npts)
    return rd_fail(c, MHF_EINPUT, c->nv < npts ? last : h.line, c->nv < npts ? 0 : h.npts_col,
                   "the header states NPTS = %zu but the file holds %zu values%s", npts, c->nv,
                   c->nv < npts ? " (truncated?)" : "");
  return rd_make(c, 0, 1, npts, h.dt, MHF_RECORD_AT2, MHF_RECORD_DT_HEADER, 0.0, out);
}

/* ---- the column path ------------------------------------------------------- */

static int rd_check_table(rd_ctx *c, size_t ncols) {
  for (size_t k = 0; k < c->nrows; k++)
    if (c->rows[k].n != ncols)
      return rd_fail(c, MHF_EINPUT, c->rows[k].line, 0,
                     "%zu values on this line but %zu on line %ld: every row of a table must "
                     "have the same number of columns",
                     c->rows[k].n, ncols, c->rows[0].line);
  return MHF_OK;
}

static int rd_not_time(rd_ctx *c, size_t bad, int have_dt) {
  return rd_fail(c, MHF_EINPUT, c->rows[bad].line, c->col[c->rows[bad].first],
                 "2 columns but column 1 is not an increasing time (%.17g after %.17g): if every "
                 "column holds values, choose one with the column option%s (or use format "
                 "'single' to read the numbers in order)",
                 c->v[c->rows[bad].first], c->v[c->rows[bad - 1].first],
                 have_dt ? "" : " and give dt");
}

/* The format of a file read with format auto and no value column: csv
 * when delimited, two-column for two columns, else a stream of values (a
 * fixed count per line except a shorter last line), refused when it looks
 * like a table whose first column is time. */
static int rd_auto_format(rd_ctx *c, int csv, size_t ncols, mhf_record_format *fmt) {
  if (csv)
    *fmt = MHF_RECORD_CSV;
  else if (ncols == 2)
    *fmt = MHF_RECORD_TWO_COLUMN;
  else {
    /* a stream of values, a fixed count per line except a shorter last line */
    for (size_t k = 0; k + 1 < c->nrows; k++)
      if (c->rows[k].n != ncols)
        return rd_fail(c, MHF_EINPUT, c->rows[k].line, 0,
                       "%zu values on this line but %zu on line %ld (only the last line of a "
                       "stream of values may be shorter; use format 'single' to accept any "
                       "count per line)",
                       c->rows[k].n, ncols, c->rows[0].line);
    if (c->nrows && c->rows[c->nrows - 1].n > ncols)
      return rd_fail(c, MHF_EINPUT, c->rows[c->nrows - 1].line, 0,
                     "%zu values on the last line but %zu on line %ld", c->rows[c->nrows - 1].n,
                     ncols, c->rows[0].line);
    if (ncols >= 3 && c->nrows >= 3) {
      /* a table whose first column is time would be misread as a stream */
      size_t full = c->rows[c->nrows - 1].n == ncols ? c->nrows : c->nrows - 1;
      int inc = full >= 3;
      for (size_t k = 1; k < full && inc; k++)
        inc = c->v[c->rows[k].first] > c->v[c->rows[k - 1].first];
      if (inc)
        return rd_fail(c, MHF_EINPUT, c->rows[0].line, 0,
                       "%zu columns whose first column increases like a time: choose the value "
                       "column with the column option (or use format 'single' to read the "
                       "numbers in order)",
                       ncols);
    }
    *fmt = MHF_RECORD_SINGLE;
  }
  return 0;
}

static int rd_read_columns(rd_ctx *c, const char *text, size_t len, mhf_record **out) {
  const mhf_record_options *o = c->opt;
  rd_cursor cur;
  rd_line l;
  rd_hint hint = {0, 0, 0, 0};
  rd_cursor_init(&cur, text, len);
  int rc, seen_data = 0, tabbed = 0;
  char delim = 0;
  while (rd_next_line(&cur, &l)) {
    int kind = rd_classify(&l);
    if (kind == RD_BLANK)
      continue;
    if (kind == RD_COMMENT) {
      double dt;
      long col;
      if (rd_comment_dt(&l, &dt, &col)) {
        if (!hint.have) {
          hint.have = 1;
          hint.dt = dt;
          hint.line = l.no;
          hint.col = col;
        } else if (!rd_dt_agree(dt, hint.dt)) {
          return rd_fail(c, MHF_EINPUT, l.no, col,
                         "this comment states dt %.17g but line %ld states dt %.17g", dt, hint.line,
                         hint.dt);
        }
      }
      continue;
    }
    if (!seen_data) {
      delim = rd_detect_delim(&l);
      if (c->nrows == 0 && rd_is_name_row(&l, delim)) {
        seen_data = 1; /* a header row of names: the delimiter comes from the data */
        continue;
      }
      tabbed = memchr(l.s, '\t', l.n) != NULL;
      seen_data = 2;
    } else if (seen_data == 1) {
      delim = rd_detect_delim(&l);
      tabbed = memchr(l.s, '\t', l.n) != NULL;
      seen_data = 2;
    }
    if ((rc = rd_parse_row(c, &l, delim)))
      return rc;
  }
  if (c->nv == 0)
    return rd_fail(c, MHF_EINPUT, 0, 0, "no data values in the file");

  size_t ncols = c->rows[0].n;
  int csv = delim != 0 || tabbed;
  mhf_record_format fmt = o->format;
  double dt = 0, t0 = 0;
  mhf_record_dt_source src = MHF_RECORD_DT_OPTION;
  size_t bad = 0;

  if (o->column > 0) {
    /* a table: one value column; column 1 is time when it is one */
    size_t vc = (size_t)o->column;
    if ((rc = rd_check_table(c, ncols)))
      return rc;
    if (vc > ncols)
      return rd_fail(c, MHF_EINPUT, c->rows[0].line, 0,
                     "column %zu was asked for but the file has %zu column%s", vc, ncols,
                     ncols == 1 ? "" : "s");
    int timed = 0;
    if (fmt == MHF_RECORD_TWO_COLUMN) {
      if (vc == 1)
        return rd_fail(c, MHF_EUSAGE, 0, 0, "two-column format: column 1 is time, not values");
      if (c->nrows >= 2 && !rd_increasing(c, 0, &bad))
        return rd_not_time(c, bad, hint.have || o->dt > 0);
      timed = c->nrows >= 2;
    } else if (fmt != MHF_RECORD_SINGLE && vc > 1 && c->nrows >= 2) {
      timed = rd_increasing(c, 0, &bad);
    }
    if (timed) {
      if ((rc = rd_time_column(c, &dt, &t0)))
        return rc;
      src = MHF_RECORD_DT_TIME_COLUMN;
    } else if ((rc = rd_dt_plain(c, &hint, "a column of values", &dt, &src))) {
      return rc;
    }
    if (fmt == MHF_RECORD_AUTO)
      fmt = csv ? MHF_RECORD_CSV : timed ? MHF_RECORD_TWO_COLUMN : MHF_RECORD_SINGLE;
    return rd_make(c, vc - 1, ncols, c->nrows, dt, fmt, src, t0, out);
  }

  if (fmt == MHF_RECORD_AUTO && (rc = rd_auto_format(c, csv, ncols, &fmt)))
    return rc;

  switch (fmt) {
  case MHF_RECORD_SINGLE:
    if ((rc = rd_dt_plain(c, &hint, "a single-column file", &dt, &src)))
      return rc;
    return rd_make(c, 0, 1, c->nv, dt, MHF_RECORD_SINGLE, src, 0.0, out);
  case MHF_RECORD_TWO_COLUMN:
  case MHF_RECORD_CSV:
    if (fmt == MHF_RECORD_TWO_COLUMN && ncols != 2)
      return rd_fail(c, MHF_EINPUT, c->rows[0].line, 0,
                     "two-column format but the first data line has %zu value%s", ncols,
                     ncols == 1 ? "" : "s");
    if ((rc = rd_check_table(c, ncols)))
      return rc;
    if (ncols == 1) {
      if ((rc = rd_dt_plain(c, &hint, "a one-column file", &dt, &src)))
        return rc;
      return rd_make(c, 0, 1, c->nrows, dt, fmt, src, 0.0, out);
    }
    if (ncols > 2)
      return rd_fail(c, MHF_EINPUT, c->rows[0].line, 0,
                     "%zu columns: choose the value column with the column option", ncols);
    if (c->nrows >= 2) {
      if (!rd_increasing(c, 0, &bad))
        return rd_not_time(c, bad, hint.have || o->dt > 0);
      if ((rc = rd_time_column(c, &dt, &t0)))
        return rc;
      src = MHF_RECORD_DT_TIME_COLUMN;
    } else {
      t0 = c->v[0];
      if ((rc = rd_dt_plain(c, &hint, "a one-row time/value file", &dt, &src)))
        return rc;
    }
    return rd_make(c, 1, 2, c->nrows, dt, fmt, src, t0, out);
  default:
    return rd_fail(c, MHF_EINTERNAL, 0, 0, "unexpected record format %d", (int)fmt);
  }
}

/* ---- public ------------------------------------------------------------------ */

static int rd_parse(rd_ctx *c, const char *text, size_t len, mhf_record **out) {
  const mhf_record_options *o = c->opt;
  rd_cursor cur;
  rd_line l;
  rd_cursor_init(&cur, text, len);
  int any = 0, have_word = 0;
  rd_line word = {NULL, 0, 0};
  if (o->format == MHF_RECORD_AUTO || o->format == MHF_RECORD_AT2) {
    /* the first line that reads as an NPTS/DT header; a line that only has
     * the word NPTS is reported if no line reads */
    while (rd_next_line(&cur, &l) && l.no <= RD_AT2_HEADER_LINES) {
      int kind = rd_classify(&l);
      any |= kind != RD_BLANK;
      if (kind != RD_DATA || rd_find_word(l.s, l.n, "npts") == (size_t)-1)
        continue;
      rd_at2 h;
      if (rd_at2_header(&l, &h))
        return rd_read_at2(c, text, len, &l, out);
      if (!have_word) {
        have_word = 1;
        word = l;
      }
    }
    if (have_word)
      return rd_read_at2(c, text, len, &word, out);
    if (o->format == MHF_RECORD_AT2)
      return rd_fail(c, MHF_EINPUT, 0, 0,
                     "%s: no NPTS/DT header line in the first %d lines (an AT2 file has 4 header "
                     "lines, NPTS and DT on the 4th)",
                     any ? "not an AT2 file" : "empty file", RD_AT2_HEADER_LINES);
  }
  return rd_read_columns(c, text, len, out);
}

int mhf_record_parse(const char *name, const char *text, size_t len, const mhf_record_options *opt,
                     mhf_record **out, mhf_error *err) {
  mhf_record_options def = {MHF_RECORD_AUTO, 0.0, 1.0, 0};
  const mhf_record_options *o = opt ? opt : &def;
  const char *nm = name ? name : "";
  if (!out)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_parse: out is NULL");
  *out = NULL;
  if (!text && len > 0)
    return mhf_error_set(err, MHF_EUSAGE, nm, 0, 0, "mhf_record_parse: text is NULL");
  if ((int)o->format < MHF_RECORD_AUTO || (int)o->format > MHF_RECORD_CSV)
    return mhf_error_set(err, MHF_EUSAGE, nm, 0, 0, "unknown record format %d", (int)o->format);
  if (!(o->dt >= 0) || !isfinite(o->dt))
    return mhf_error_set(err, MHF_EUSAGE, nm, 0, 0, "dt %g: must be positive (or 0: from the file)",
                         o->dt);
  if (!isfinite(o->scale))
    return mhf_error_set(err, MHF_EUSAGE, nm, 0, 0, "scale %g is not finite", o->scale);
  if (o->column < 0)
    return mhf_error_set(err, MHF_EUSAGE, nm, 0, 0, "column %d: must be 1 or more (0: default)",
                         o->column);
  if (len == 0)
    return mhf_error_set(err, MHF_EINPUT, nm, 0, 0, "empty file");

  /* numbers are read in the C locale whatever the process (thread) locale */
  locale_t cloc = newlocale(LC_ALL_MASK, "C", (locale_t)0);
  if (cloc == (locale_t)0)
    return mhf_error_set(err, MHF_ENOMEM, nm, 0, 0, "cannot create the C locale");
  locale_t old = uselocale(cloc);

  rd_ctx c;
  memset(&c, 0, sizeof c);
  c.name = nm;
  c.err = err;
  c.opt = o;
  int rc = rd_parse(&c, text, len, out);
  free(c.v);
  free(c.col);
  free(c.rows);

  uselocale(old);
  freelocale(cloc);
  return rc;
}

int mhf_record_read(const char *path, const mhf_record_options *opt, mhf_record **out,
                    mhf_error *err) {
  if (!out)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_read: out is NULL");
  *out = NULL;
  if (!path || !path[0])
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_read: no path");
  struct stat st;
  if (stat(path, &st) == 0 && S_ISDIR(st.st_mode))
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "is a folder, not a record file");
  /* a device or a pipe could be read forever (/dev/zero): regular files only,
   * and of a size a record can have */
  if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "is not a regular file (a device or a pipe?)");
  if (stat(path, &st) == 0 && (uintmax_t)st.st_size > RD_FILE_MAX)
    return mhf_error_set(err, MHF_EINPUT, path, 0, 0,
                         "the file is larger than %zu bytes: not a record", (size_t)RD_FILE_MAX);
  FILE *f = fopen(path, "rb");
  if (!f)
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
  size_t cap = 1 << 16, len = 0;
  char *buf = malloc(cap);
  if (!buf) {
    fclose(f);
    return mhf_error_set(err, MHF_ENOMEM, path, 0, 0, "out of memory reading the file");
  }
  for (;;) {
    if (len == cap) {
      if (cap >= RD_FILE_MAX) { /* it grew while being read */
        free(buf);
        fclose(f);
        return mhf_error_set(err, MHF_EINPUT, path, 0, 0,
                             "the file is larger than %zu bytes: not a record",
                             (size_t)RD_FILE_MAX);
      }
      char *nb = realloc(buf, cap * 2);
      if (!nb) {
        free(buf);
        fclose(f);
        return mhf_error_set(err, MHF_ENOMEM, path, 0, 0, "out of memory reading the file");
      }
      buf = nb;
      cap *= 2;
    }
    size_t got = fread(buf + len, 1, cap - len, f);
    len += got;
    if (got == 0)
      break;
  }
  int bad = ferror(f);
  fclose(f);
  if (bad) {
    free(buf);
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "read error");
  }
  int rc = mhf_record_parse(path, buf, len, opt, out, err);
  free(buf);
  return rc;
}

int mhf_record_format_parse(const char *s) {
  static const struct {
    const char *name;
    mhf_record_format f;
  } names[] = {{"auto", MHF_RECORD_AUTO},
               {"at2", MHF_RECORD_AT2},
               {"single", MHF_RECORD_SINGLE},
               {"two-column", MHF_RECORD_TWO_COLUMN},
               {"two_column", MHF_RECORD_TWO_COLUMN},
               {"csv", MHF_RECORD_CSV}};
  if (!s)
    return -1;
  for (size_t k = 0; k < sizeof names / sizeof names[0]; k++) {
    const char *a = s, *b = names[k].name;
    while (*a && *b && rd_lower(*a) == *b)
      a++, b++;
    if (!*a && !*b)
      return (int)names[k].f;
  }
  return -1;
}

const char *mhf_record_format_name(mhf_record_format f) {
  switch (f) {
  case MHF_RECORD_AUTO:
    return "auto";
  case MHF_RECORD_AT2:
    return "at2";
  case MHF_RECORD_SINGLE:
    return "single";
  case MHF_RECORD_TWO_COLUMN:
    return "two-column";
  case MHF_RECORD_CSV:
    return "csv";
  }
  return "unknown";
}

/* Join dir and name into buf; 0 if it does not fit. */
static int rd_join(char *buf, size_t len, const char *dir, const char *name) {
  int m;
  if (!dir || !dir[0])
    m = snprintf(buf, len, "%s", name);
  else if (dir[strlen(dir) - 1] == '/')
    m = snprintf(buf, len, "%s%s", dir, name);
  else
    m = snprintf(buf, len, "%s/%s", dir, name);
  return m >= 0 && (size_t)m < len;
}

static int rd_is_file(const char *p) {
  struct stat st;
  return stat(p, &st) == 0 && !S_ISDIR(st.st_mode);
}

int mhf_record_resolve(const char *name, const char *base_dir, const char *const *dirs,
                       size_t ndirs, char *resolved, size_t len, mhf_error *err) {
  if (!name || !name[0])
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "empty record name");
  if (!resolved || len == 0)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_record_resolve: no output buffer");
  resolved[0] = '\0';
  char tried[MHF_ERROR_MESSAGE_MAX];
  size_t nt = 0;
  tried[0] = '\0';
  char cand[MHF_RECORD_PATH_MAX];
  size_t ncand = name[0] == '/' ? 1 : 1 + (dirs ? ndirs : 0);
  for (size_t k = 0; k < ncand; k++) {
    const char *dir = name[0] == '/' ? NULL : k == 0 ? base_dir : dirs[k - 1];
    if (k > 0 && (!dir || !dir[0]))
      continue; /* an empty search folder adds nothing to the case folder */
    if (!rd_join(cand, sizeof cand, dir, name))
      continue;
    if (rd_is_file(cand)) {
      int m = snprintf(resolved, len, "%s", cand);
      if (m < 0 || (size_t)m >= len)
        return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0,
                             "record path '%s' is longer than the %zu bytes given for it", cand,
                             len);
      return MHF_OK;
    }
    struct stat cst;
    int dir_there = stat(cand, &cst) == 0 && S_ISDIR(cst.st_mode);
    int m = snprintf(tried + nt, sizeof tried - nt, "%s%s%s", nt ? ", " : "", cand,
                     dir_there ? " (a folder)" : "");
    if (m > 0)
      nt = nt + (size_t)m < sizeof tried ? nt + (size_t)m : sizeof tried - 1;
  }
  return mhf_error_set(err, MHF_EIO, NULL, 0, 0, "record '%s' not found; tried: %s", name,
                       nt ? tried : "(no place)");
}

mhf_record *mhf_record_create(size_t npts, double dt, mhf_error *err) {
  if (!(dt > 0) || !isfinite(dt)) {
    mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "record dt %g must be positive and finite", dt);
    return NULL;
  }
  if (npts > MHF_RECORD_NPTS_MAX) {
    mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "%zu samples is more than the %d allowed", npts,
                  MHF_RECORD_NPTS_MAX);
    return NULL;
  }
  mhf_record *r = calloc(1, sizeof *r);
  if (!r) {
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory allocating a record");
    return NULL;
  }
  if (npts) {
    r->a = calloc(npts, sizeof *r->a);
    if (!r->a) {
      free(r);
      mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory allocating %zu samples", npts);
      return NULL;
    }
  }
  r->npts = npts;
  r->dt = dt;
  r->format = MHF_RECORD_AUTO;
  r->dt_source = MHF_RECORD_DT_OPTION;
  r->t0 = 0.0;
  return r;
}

void mhf_record_destroy(mhf_record *r) {
  if (!r)
    return;
  free(r->a);
  free(r);
}
