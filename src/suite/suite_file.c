/* suite_file.c - the suite file (YAML) -> mhf_suite (mhf/suite.h,
 * docs/suites.md). Read with the case reader's rigour: unknown keys are
 * errors with a "did you mean", every scalar is read from its token so
 * that every error names FILE:LINE:COL, numbers in the C locale. The
 * records may also come from a CSV file (a header row, then one record a
 * row), whose errors name that file. */
#include <ctype.h>
#include <libfyaml.h>
#include <math.h>
#include <stdbool.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/util.h"
#include "case/case_yaml.h"
#include "mhf/suite.h"

#define SUITE_MAX_BYTES (16u << 20)
/* about 4.4 kB a record (its path): 100000 records hold 0.45 GB */
#define SUITE_MAX_RECORDS 100000
#define SUITE_MAX_INTENSITIES 1000

/* the case reader's YAML pieces (case/case_yaml.h): locations, scalars and
 * mappings read with the same checks and messages as a case file's */
typedef mhf__yloc loc;
typedef mhf__yctx ctx;
typedef mhf__ykeyval keyval;

#define FAIL(c, l, ...) \
  mhf_error_set((c)->err, MHF_EINPUT, (c)->file, (l).line, (l).col, __VA_ARGS__)

static loc node_loc(struct fy_node *n, loc fallback) {
  return mhf__yaml_loc(n, fallback);
}

static int scalar_text(ctx *c, struct fy_node *n, loc at, const char *what, char *buf, size_t len) {
  return mhf__yaml_text(c, n, at, what, buf, len);
}

/* a finite number from text (the C locale); -1 with *why set otherwise */
static int parse_num(const char *s, double *out) {
  while (isspace((unsigned char)*s))
    s++;
  double v;
  size_t used = 0;
  if (!*s || mhf__parse_double(s, &v, &used) != 0)
    return -1;
  const char *e = s + used;
  while (isspace((unsigned char)*e))
    e++;
  if (*e || !isfinite(v))
    return -1;
  *out = v;
  return 0;
}

static int get_number(ctx *c, struct fy_node *n, loc at, const char *what, double *out) {
  char buf[128];
  int rc = scalar_text(c, n, at, what, buf, sizeof buf);
  if (rc)
    return rc;
  if (parse_num(buf, out))
    return FAIL(c, node_loc(n, at), "%s must be a finite number, not '%s'", what, buf);
  return MHF_OK;
}

static int get_positive(ctx *c, struct fy_node *n, loc at, const char *what, double *out) {
  int rc = get_number(c, n, at, what, out);
  if (rc == MHF_OK && !(*out > 0))
    return FAIL(c, node_loc(n, at), "%s must be > 0, not %.17g", what, *out);
  return rc;
}

/* The pairs of mapping n with keys in `keys` (NULL-terminated) into out[]
 * (val NULL when absent); an unknown key is an error (libfyaml refuses a
 * key given twice). */
static int mapping(ctx *c, struct fy_node *n, loc at, const char *what, const char *const *keys,
                   keyval *out) {
  return mhf__yaml_mapping(c, n, at, what, keys, out);
}

/* record names become file names (runs/<name>@<intensity>/) */
static int valid_name(const char *s) {
  if (!*s || *s == '.')
    return 0;
  for (; *s; s++)
    if (!isalnum((unsigned char)*s) && !strchr("._+-", *s))
      return 0;
  return 1;
}

static void file_stem(const char *path, char *out, size_t len) {
  const char *b = strrchr(path, '/');
  snprintf(out, len, "%s", b ? b + 1 : path);
  char *dot = strrchr(out, '.');
  if (dot && dot != out)
    *dot = '\0';
}

/* the record options of a list entry or a CSV row, from text */
static int set_format(ctx *c, loc l, const char *f, mhf_suite_record *r) {
  int fmt = mhf_record_format_parse(f);
  if (fmt < 0) {
    static const char *const fmts[] = {"auto", "at2", "single", "two-column", "csv"};
    const char *best = mhf__closest(f, fmts, 5);
    return FAIL(c, l,
                "unknown record format '%s'%s%s%s (one of auto, at2, single, two-column, csv)", f,
                best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
  }
  r->opt.format = (mhf_record_format)fmt;
  return MHF_OK;
}

static int check_value(ctx *c, loc l, const char *key, double v, mhf_suite_record *r) {
  if (strcmp(key, "dt") == 0) {
    if (!(v > 0))
      return FAIL(c, l, "records: dt must be > 0, not %.17g", v);
    r->opt.dt = v;
  } else if (strcmp(key, "scale") == 0) {
    if (v == 0)
      return FAIL(c, l, "records: scale must not be zero");
    r->opt.scale = v;
  } else { /* column */
    if (v != floor(v) || v < 1 || v > 1000)
      return FAIL(c, l, "records: column must be a whole number from 1 to 1000, not %.17g", v);
    r->opt.column = (int)v;
  }
  return MHF_OK;
}

static int parse_synthetic(ctx *c, struct fy_node *n, loc at, mhf_suite_record *r) {
  static const char *const keys[] = {"model",    "pga",    "duration", "dt",     "seed",
                                     "omega_g",  "zeta_g", "omega_f",  "zeta_f", "t_rise",
                                     "t_strong", "decay",  NULL};
  keyval kv[12];
  int rc = mapping(c, n, at, "records[].synthetic", keys, kv);
  if (rc)
    return rc;
  mhf_synthetic *p = &r->synth;
  mhf_synthetic_defaults(p);
  if (kv[0].val) {
    char m[32];
    if ((rc = scalar_text(c, kv[0].val, kv[0].at, "synthetic.model", m, sizeof m)))
      return rc;
    if (strcmp(m, "kanai-tajimi") == 0)
      p->model = MHF_SYNTH_KANAI_TAJIMI;
    else if (strcmp(m, "clough-penzien") == 0)
      p->model = MHF_SYNTH_CLOUGH_PENZIEN;
    else
      return FAIL(c, node_loc(kv[0].val, at),
                  "unknown synthetic model '%s' (kanai-tajimi or clough-penzien)", m);
  }
  double *dst[] = {&p->pga,     &p->duration, &p->dt,     NULL,         &p->omega_g, &p->zeta_g,
                   &p->omega_f, &p->zeta_f,   &p->t_rise, &p->t_strong, &p->decay};
  for (int k = 1; k <= 11; k++) {
    if (!kv[k].val || k == 4)
      continue;
    char w[64];
    snprintf(w, sizeof w, "synthetic.%s", kv[k].key);
    if ((rc = get_number(c, kv[k].val, kv[k].at, w, dst[k - 1])))
      return rc;
    if (k <= 8 ? !(*dst[k - 1] > 0) : *dst[k - 1] < 0)
      return FAIL(c, node_loc(kv[k].val, at), "%s must be %s 0, not %.17g", w,
                  k <= 8 ? ">" : ">=", *dst[k - 1]);
  }
  if (kv[4].val) {
    double s;
    if ((rc = get_number(c, kv[4].val, kv[4].at, "synthetic.seed", &s)))
      return rc;
    if (s != floor(s) || s < 0 || s > 9007199254740991.0)
      return FAIL(c, node_loc(kv[4].val, at), "synthetic.seed must be a whole number >= 0");
    p->seed = (uint64_t)s;
  }
  if (p->duration / p->dt > MHF_SYNTHETIC_NPTS_MAX)
    return FAIL(c, at, "synthetic: duration / dt = %.3g samples is too many (at most %d)",
                p->duration / p->dt, MHF_SYNTHETIC_NPTS_MAX);
  r->synthetic = 1;
  snprintf(r->name, sizeof r->name, "synthetic-%llu", (unsigned long long)p->seed);
  return MHF_OK;
}

static int parse_entry(ctx *c, struct fy_node *n, loc at, mhf_suite_record *r) {
  static const char *const keys[] = {"name",  "record", "format",    "dt",
                                     "scale", "column", "synthetic", NULL};
  keyval kv[7];
  int rc = mapping(c, n, at, "records[]", keys, kv);
  if (rc)
    return rc;
  r->where = c->file;
  r->line = at.line, r->col = at.col;
  if ((kv[1].val != NULL) + (kv[6].val != NULL) != 1)
    return FAIL(c, at, "records[]: an entry needs exactly one of 'record' or 'synthetic'");
  if (kv[6].val) {
    for (int k = 2; k <= 5; k++)
      if (kv[k].val)
        return FAIL(c, kv[k].at,
                    "records[]: '%s' belongs to a record file, not a synthetic "
                    "motion",
                    kv[k].key);
    if ((rc = parse_synthetic(c, kv[6].val, kv[6].at, r)))
      return rc;
  } else {
    if ((rc = scalar_text(c, kv[1].val, kv[1].at, "records[].record", r->record, sizeof r->record)))
      return rc;
    if (!r->record[0])
      return FAIL(c, node_loc(kv[1].val, at), "records[].record is empty");
    file_stem(r->record, r->name, sizeof r->name);
    if (kv[2].val) {
      char f[32];
      if ((rc = scalar_text(c, kv[2].val, kv[2].at, "records[].format", f, sizeof f)) ||
          (rc = set_format(c, node_loc(kv[2].val, at), f, r)))
        return rc;
    }
    for (int k = 3; k <= 5; k++) {
      double v;
      if (kv[k].val && ((rc = get_number(c, kv[k].val, kv[k].at, kv[k].key, &v)) ||
                        (rc = check_value(c, node_loc(kv[k].val, at), kv[k].key, v, r))))
        return rc;
    }
  }
  if (kv[0].val &&
      (rc = scalar_text(c, kv[0].val, kv[0].at, "records[].name", r->name, sizeof r->name)))
    return rc;
  if (!valid_name(r->name))
    return FAIL(c, kv[0].val ? node_loc(kv[0].val, at) : at,
                "record name '%s' must be letters, digits, '.', '_', '+' or '-' (not starting "
                "with '.'): it names the record's folder in runs/",
                r->name);
  return MHF_OK;
}

/* ---- records from a CSV file ---- */

/* one CSV field starting at *p (no quotes), trimmed; *p moves past the comma */
static void csv_field(const char **p, const char *end, char *buf, size_t len) {
  const char *a = *p, *e = a;
  while (e < end && *e != ',')
    e++;
  const char *b = e;
  while (a < b && isspace((unsigned char)*a))
    a++;
  while (b > a && isspace((unsigned char)b[-1]))
    b--;
  size_t l = (size_t)(b - a) < len - 1 ? (size_t)(b - a) : len - 1;
  memcpy(buf, a, l);
  buf[l] = '\0';
  *p = e < end ? e + 1 : end + 1;
}

static const char *const csv_cols[] = {"name", "record", "format", "dt", "scale", "column"};

/* the header row: which column is which */
static int csv_header(ctx *c, const char *q, const char *le, long line, int *map, int *ncol) {
  const char *ls = q;
  char field[128];
  int have_record = 0;
  while (q <= le) {
    loc l = {line, 1 + (long)(q - ls)};
    csv_field(&q, le, field, sizeof field);
    int k = 0;
    while (k < 6 && strcmp(field, csv_cols[k]) != 0)
      k++;
    if (k == 6) {
      const char *best = mhf__closest(field, csv_cols, 6);
      return FAIL(c, l,
                  "unknown column '%s' in the records CSV%s%s%s (name, record, format, "
                  "dt, scale, column)",
                  field, best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
    for (int j = 0; j < *ncol; j++)
      if (map[j] == k)
        return FAIL(c, l, "column '%s' is given twice in the records CSV", field);
    map[(*ncol)++] = k;
    have_record |= k == 1;
  }
  if (!have_record)
    return FAIL(c, ((loc){line, 1}), "the records CSV needs a 'record' column");
  return MHF_OK;
}

/* one data row into r */
static int csv_row(ctx *c, const char *q, const char *le, long line, const int *map, int ncol,
                   mhf_suite_record *r) {
  const char *ls = q;
  char field[MHF_RECORD_PATH_MAX];
  int named = 0, rc = MHF_OK;
  memset(r, 0, sizeof *r);
  r->where = c->file;
  r->line = line, r->col = 1;
  for (int k = 0; k < ncol && rc == MHF_OK; k++) {
    loc l = {line, 1 + (long)(q - ls)};
    if (q > le)
      return FAIL(c, l, "records CSV: the row has %d fields, the header %d", k, ncol);
    csv_field(&q, le, field, sizeof field);
    int key = map[k];
    double v;
    if (!field[0])
      continue;
    if (key == 0) {
      if (strlen(field) >= sizeof r->name)
        return FAIL(c, l, "records CSV: the name is too long (at most %zu characters)",
                    sizeof r->name - 1);
      memcpy(r->name, field, strlen(field) + 1);
      named = 1;
    } else if (key == 1)
      snprintf(r->record, sizeof r->record, "%s", field);
    else if (key == 2)
      rc = set_format(c, l, field, r);
    else if (parse_num(field, &v))
      rc = FAIL(c, l, "records: %s must be a finite number, not '%s'", csv_cols[key], field);
    else
      rc = check_value(c, l, csv_cols[key], v, r);
  }
  if (rc)
    return rc;
  if (q <= le)
    return FAIL(c, ((loc){line, 1 + (long)(q - ls)}),
                "records CSV: the row has more fields "
                "than the header's %d",
                ncol);
  if (!r->record[0])
    return FAIL(c, ((loc){line, 1}), "records CSV: the row has no record file");
  if (!named)
    file_stem(r->record, r->name, sizeof r->name);
  if (!valid_name(r->name))
    return FAIL(c, ((loc){line, 1}),
                "record name '%s' must be letters, digits, '.', '_', '+' "
                "or '-' (not starting with '.')",
                r->name);
  return MHF_OK;
}

static int csv_records(ctx *yc, const char *csv_path, mhf_suite *s) {
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(csv_path, SUITE_MAX_BYTES, &text, &len, yc->err);
  if (rc)
    return rc;
  ctx cc = {s->records_csv, yc->err, NULL};
  const char *z = memchr(text, 0, len); /* it would end a field silently */
  if (z) {
    long zl = 1, zc = 1;
    for (const char *q = text; q < z; q++)
      zl += *q == '\n', zc = *q == '\n' ? 1 : zc + 1;
    free(text);
    return FAIL(&cc, ((loc){zl, zc}), "the records CSV contains a NUL byte: not a text file");
  }
  int map[6], ncol = 0;
  const char *p = text, *end = text + len;
  long line = 0;
  size_t cap = 0;
  while (p < end && rc == MHF_OK) {
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    const char *q = p, *le = eol ? eol : end;
    p = eol ? eol + 1 : end;
    if (le > q && le[-1] == '\r')
      le--;
    line++;
    const char *t = q;
    while (t < le && isspace((unsigned char)*t))
      t++;
    if (t == le || *t == '#')
      continue;
    if (ncol == 0) {
      rc = csv_header(&cc, q, le, line, map, &ncol);
      continue;
    }
    if (s->nrecords >= SUITE_MAX_RECORDS) {
      rc = FAIL(&cc, ((loc){line, 1}), "more than %d records", SUITE_MAX_RECORDS);
      break;
    }
    if (s->nrecords == cap) {
      size_t nc = cap ? 2 * cap : 64;
      mhf_suite_record *nr = realloc(s->records, nc * sizeof *nr);
      if (!nr) {
        rc = mhf_error_set(cc.err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
        break;
      }
      s->records = nr, cap = nc;
    }
    if ((rc = csv_row(&cc, q, le, line, map, ncol, &s->records[s->nrecords])) == MHF_OK)
      s->nrecords++;
  }
  if (rc == MHF_OK && ncol == 0)
    rc = FAIL(&cc, ((loc){1, 1}), "the records CSV is empty (a header row is needed)");
  free(text);
  return rc;
}

/* ---- the suite file ---- */

/* path relative to the suite's folder (absolute paths as they are) */
static int rel_path(ctx *c, struct fy_node *n, loc at, const char *what, const char *dir, char *out,
                    size_t len) {
  char buf[MHF_RECORD_PATH_MAX];
  int rc = scalar_text(c, n, at, what, buf, sizeof buf);
  if (rc)
    return rc;
  if (!buf[0])
    return FAIL(c, node_loc(n, at), "%s is empty", what);
  int w = buf[0] == '/' || strcmp(dir, ".") == 0 ? snprintf(out, len, "%s", buf)
                                                 : snprintf(out, len, "%s/%s", dir, buf);
  if (w < 0 || (size_t)w >= len)
    return FAIL(c, node_loc(n, at), "%s: the path is too long", what);
  return MHF_OK;
}

typedef struct name_ref {
  const char *name;
  size_t k;
} name_ref;

static int cmp_name_ref(const void *a, const void *b) {
  const name_ref *x = a, *y = b;
  int d = strcmp(x->name, y->name);
  return d ? d : (x->k > y->k) - (x->k < y->k);
}

/* Every record name once. Sorted, not pairwise (a CSV of 100000 records
 * took 40 s pairwise): the error names the first record (in file order)
 * whose name an earlier one has, and the first of those. */
static int unique_names(ctx *c, const mhf_suite *s) {
  name_ref *r = malloc(s->nrecords * sizeof *r);
  if (!r)
    return mhf_error_set(c->err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  for (size_t k = 0; k < s->nrecords; k++)
    r[k].name = s->records[k].name, r[k].k = k;
  qsort(r, s->nrecords, sizeof *r, cmp_name_ref);
  size_t i = SIZE_MAX, j = 0;
  for (size_t k = 1; k < s->nrecords; k++)
    if (strcmp(r[k].name, r[k - 1].name) == 0 && (k == 1 || strcmp(r[k - 1].name, r[k - 2].name)) &&
        r[k].k < i)
      i = r[k].k, j = r[k - 1].k; /* the second of a group, after the group's first */
  free(r);
  if (i == SIZE_MAX)
    return MHF_OK;
  const mhf_suite_record *a = &s->records[i];
  return mhf_error_set(c->err, MHF_EINPUT, a->where, a->line, a->col,
                       "record name '%s' is used twice (also at line %ld): give each "
                       "record its own name",
                       a->name, s->records[j].line);
}

static int parse_records(ctx *c, keyval *kv, mhf_suite *s) {
  struct fy_node *n = kv->val;
  if (fy_node_get_type(n) == FYNT_SCALAR) {
    int rc = rel_path(c, n, kv->at, "records (a CSV file)", s->dir, s->records_csv,
                      sizeof s->records_csv);
    if (rc)
      return rc;
    mhf_error e2;
    mhf_error_clear(&e2);
    ctx c2 = {c->file, &e2, NULL};
    rc = csv_records(&c2, s->records_csv, s);
    if (rc && !e2.file[0]) {
      loc l = node_loc(n, kv->at);
      return mhf_error_set(c->err, rc, c->file, l.line, l.col, "records CSV %s: %s", s->records_csv,
                           e2.message);
    }
    if (rc && e2.line == 0) { /* cannot be read: point at the key */
      loc l = node_loc(n, kv->at);
      return mhf_error_set(c->err, rc, c->file, l.line, l.col, "records CSV %s: %s", e2.file,
                           e2.message);
    }
    if (rc)
      return mhf_error_set(c->err, rc, e2.file, e2.line, e2.col, "%s", e2.message);
  } else {
    if (fy_node_get_type(n) != FYNT_SEQUENCE)
      return FAIL(c, node_loc(n, kv->at),
                  "records must be a list of records or the path of a "
                  "CSV file");
    int cnt = fy_node_sequence_item_count(n);
    if (cnt > SUITE_MAX_RECORDS)
      return FAIL(c, kv->at, "more than %d records", SUITE_MAX_RECORDS);
    s->records = calloc(cnt > 0 ? (size_t)cnt : 1, sizeof *s->records);
    if (!s->records)
      return mhf_error_set(c->err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    void *it = NULL;
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(n, &it))) {
      int rc = parse_entry(c, item, node_loc(item, kv->at), &s->records[s->nrecords]);
      if (rc)
        return rc;
      s->nrecords++;
    }
  }
  if (s->nrecords == 0)
    return FAIL(c, kv->at, "records: the suite has no records");
  return unique_names(c, s);
}

/* a list of numbers (or one number) into a new array */
static int number_list(ctx *c, keyval *kv, const char *what, size_t max, double **out,
                       size_t *count) {
  struct fy_node *n = kv->val;
  size_t cnt = fy_node_get_type(n) == FYNT_SEQUENCE ? (size_t)fy_node_sequence_item_count(n) : 1;
  if (fy_node_get_type(n) == FYNT_MAPPING)
    return FAIL(c, kv->at, "%s must be a list of numbers", what);
  if (cnt == 0 || cnt > max)
    return FAIL(c, kv->at, "%s must hold 1 to %zu numbers, not %zu", what, max, cnt);
  *out = calloc(cnt, sizeof(double));
  if (!*out)
    return mhf_error_set(c->err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  *count = cnt;
  if (fy_node_get_type(n) == FYNT_SCALAR)
    return get_positive(c, n, kv->at, what, *out);
  void *it = NULL;
  struct fy_node *item;
  for (size_t k = 0; (item = fy_node_sequence_iterate(n, &it)); k++) {
    int rc = get_positive(c, item, kv->at, what, &(*out)[k]);
    if (rc)
      return rc;
  }
  return MHF_OK;
}

static int parse_criteria(ctx *c, keyval *top, mhf_suite *s) {
  static const char *const keys[] = {"storey_heights", "gravity", NULL};
  keyval kv[2];
  int rc = mapping(c, top->val, top->at, "criteria", keys, kv);
  if (rc)
    return rc;
  if (kv[0].val) {
    loc l = node_loc(kv[0].val, kv[0].at);
    s->line_heights = l.line, s->col_heights = l.col;
    if ((rc = number_list(c, &kv[0], "criteria.storey_heights", 100000, &s->storey_heights,
                          &s->nheights)))
      return rc;
  }
  if (kv[1].val && (rc = get_positive(c, kv[1].val, kv[1].at, "criteria.gravity", &s->gravity)))
    return rc;
  return MHF_OK;
}

static int build(ctx *c, struct fy_node *root, mhf_suite *s) {
  loc top = {1, 1};
  static const char *const keys[] = {"name",     "case",     "records",  "intensities",
                                     "duration", "baseline", "criteria", NULL};
  enum { K_NAME, K_CASE, K_REC, K_INT, K_DUR, K_BASE, K_CRIT };
  keyval kv[7];
  if (!root)
    return FAIL(c, top, "the suite file is empty");
  int rc = mapping(c, root, top, "the suite file", keys, kv);
  if (rc)
    return rc;
  if (!kv[K_CASE].val)
    return FAIL(c, top, "the suite file: missing required key 'case'");
  if (!kv[K_REC].val)
    return FAIL(c, top, "the suite file: missing required key 'records'");
  if (kv[K_NAME].val) {
    if ((rc = scalar_text(c, kv[K_NAME].val, kv[K_NAME].at, "name", s->name, sizeof s->name)))
      return rc;
  } else
    file_stem(s->path, s->name, sizeof s->name);
  loc cl = node_loc(kv[K_CASE].val, kv[K_CASE].at);
  s->line_case = cl.line, s->col_case = cl.col;
  if ((rc = rel_path(c, kv[K_CASE].val, kv[K_CASE].at, "case", s->dir, s->case_path,
                     sizeof s->case_path)))
    return rc;
  if ((rc = parse_records(c, &kv[K_REC], s)))
    return rc;
  if (kv[K_INT].val) {
    if ((rc = number_list(c, &kv[K_INT], "intensities", SUITE_MAX_INTENSITIES, &s->intensities,
                          &s->nintensities)))
      return rc;
    for (size_t i = 0; i < s->nintensities; i++)
      for (size_t j = 0; j < i; j++)
        if (s->intensities[i] == s->intensities[j])
          return FAIL(c, kv[K_INT].at, "intensities: %.17g is given twice", s->intensities[i]);
  } else {
    if (!(s->intensities = malloc(sizeof(double))))
      return mhf_error_set(c->err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    s->intensities[0] = 1.0, s->nintensities = 1;
  }
  if (kv[K_DUR].val &&
      (rc = get_positive(c, kv[K_DUR].val, kv[K_DUR].at, "duration", &s->duration)))
    return rc;
  if (kv[K_BASE].val) {
    char b[MHF_RECORD_PATH_MAX];
    s->line_baseline = kv[K_BASE].at.line;
    if ((rc = scalar_text(c, kv[K_BASE].val, kv[K_BASE].at, "baseline", b, sizeof b)))
      return rc;
    if (strcmp(b, "uncontrolled") == 0)
      s->baseline = MHF_SUITE_BASELINE_UNCONTROLLED;
    else if (strcmp(b, "none") == 0)
      s->baseline = MHF_SUITE_BASELINE_NONE;
    else {
      s->baseline = MHF_SUITE_BASELINE_CASE;
      if ((rc = rel_path(c, kv[K_BASE].val, kv[K_BASE].at, "baseline", s->dir, s->baseline_path,
                         sizeof s->baseline_path)))
        return rc;
    }
  }
  if (kv[K_CRIT].val && (rc = parse_criteria(c, &kv[K_CRIT], s)))
    return rc;
  return MHF_OK;
}

int mhf_suite_read(const char *path, mhf_suite **out, mhf_error *err) {
  *out = NULL;
  mhf_error_clear(err);
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, SUITE_MAX_BYTES, &text, &len, err);
  if (rc)
    return rc;
  /* the case reader's text checks and limits (UTF-8: libfyaml loops
   * forever on some invalid bytes after a '%' directive; nesting, list
   * lengths, aliases, one document) before the document is built */
  struct fy_document *doc = NULL;
  if ((rc = mhf__yaml_load_kind(path, "suite", text, len, &doc, err))) {
    free(text);
    return rc;
  }
  mhf_suite *s = calloc(1, sizeof *s);
  if (!s) {
    fy_document_destroy(doc);
    free(text);
    return mhf_error_set(err, MHF_ENOMEM, path, 0, 0, "out of memory");
  }
  snprintf(s->path, sizeof s->path, "%s", path);
  mhf__dirname(path, s->dir, sizeof s->dir);
  ctx c = {s->path, err, NULL};
  rc = build(&c, fy_document_root(doc), s);
  fy_document_destroy(doc); /* its nodes point into text */
  free(text);
  if (rc) {
    mhf_suite_destroy(s);
    return rc;
  }
  *out = s;
  return MHF_OK;
}

void mhf_suite_destroy(mhf_suite *s) {
  if (!s)
    return;
  free(s->records);
  free(s->intensities);
  free(s->storey_heights);
  free(s);
}

int mhf_suite_check(const mhf_suite *s, const mhf_case *cs, mhf_error *err) {
  if (s->storey_heights && s->nheights != cs->model->n)
    return mhf_error_set(err, MHF_EINPUT, s->path, s->line_heights, s->col_heights,
                         "criteria.storey_heights has %zu values but the case has %zu DOFs "
                         "(one height a storey: DOF k is floor k)",
                         s->nheights, cs->model->n);
  return MHF_OK;
}
