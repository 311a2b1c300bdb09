/* spec.c - spectrum files (SPEC, docs/design.md) -> mhf_spectrum_spec,
 * with the case reader's rigour (case/case_yaml.h): unknown keys are
 * errors with a "did you mean", every error names FILE:LINE:COL, the
 * excitation is a case's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libfyaml.h>

#include "base/util.h"
#include "case/case_yaml.h"
#include "mhf/design.h"
#include "mhf/suite.h"

#define SPEC_MAX_POINTS 100000

#define FAILAT(c, l, ...) \
  mhf_error_set((c)->err, MHF_EINPUT, (c)->file, (l).line, (l).col, __VA_ARGS__)

/* A positive (or non-negative) number. */
static int get_num(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                   int positive, double *out) {
  int rc = mhf__yaml_number(c, n, at, what, out);
  if (rc)
    return rc;
  if (positive ? !(*out > 0) : !(*out >= 0))
    return FAILAT(c, mhf__yaml_loc(n, at), "%s must be %s, not %.17g", what,
                  positive ? "> 0" : ">= 0", *out);
  return MHF_OK;
}

/* A number or a list of numbers (each checked), into a new array. */
static int get_list(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                    int positive, int increasing, double **out, size_t *count) {
  int cnt = mhf__yaml_seq_count(n);
  size_t m = cnt < 0 ? 1 : (size_t)cnt;
  if (cnt == 0)
    return FAILAT(c, mhf__yaml_loc(n, at), "%s is an empty list", what);
  if (m > SPEC_MAX_POINTS)
    return FAILAT(c, mhf__yaml_loc(n, at), "%s has %zu entries (at most %d)", what, m,
                  SPEC_MAX_POINTS);
  double *v = malloc(m * sizeof(double));
  if (!v)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  for (size_t k = 0; k < m; k++) {
    struct fy_node *item = cnt < 0 ? n : mhf__yaml_seq_item(n, (int)k);
    char w[96];
    snprintf(w, sizeof w, cnt < 0 ? "%s" : "%s entry %zu", what, k + 1);
    int rc = get_num(c, item, at, w, positive, &v[k]);
    if (!rc && increasing && k > 0 && !(v[k] > v[k - 1]))
      rc = FAILAT(c, mhf__yaml_loc(item, at), "%s must increase: %.17g follows %.17g", what, v[k],
                  v[k - 1]);
    if (rc) {
      free(v);
      return rc;
    }
  }
  *out = v;
  *count = m;
  return MHF_OK;
}

static int parse_periods(const mhf__yctx *c, struct fy_node *n, mhf__yloc at,
                         mhf_spectrum_spec *s) {
  if (mhf__yaml_seq_count(n) >= 0 || fy_node_get_type(n) == FYNT_SCALAR) {
    s->periods_log = 0;
    return get_list(c, n, at, "spectrum.periods", 1, 1, &s->periods, &s->nperiods);
  }
  static const char *const keys[] = {"from", "to", "count", NULL};
  mhf__ykeyval kv[3];
  int rc = mhf__yaml_mapping(c, n, at, "spectrum.periods", keys, kv);
  if (rc)
    return rc;
  for (int k = 0; k < 3; k++)
    if (!kv[k].val)
      return FAILAT(c, at,
                    "spectrum.periods: missing required key '%s' (or give a list of periods)",
                    kv[k].key);
  double from, to, count;
  if ((rc = get_num(c, kv[0].val, kv[0].at, "spectrum.periods.from", 1, &from)) ||
      (rc = get_num(c, kv[1].val, kv[1].at, "spectrum.periods.to", 1, &to)) ||
      (rc = mhf__yaml_integer(c, kv[2].val, kv[2].at, "spectrum.periods.count", 1, SPEC_MAX_POINTS,
                              &count)))
    return rc;
  if (count > 1 ? !(to > from) : to != from)
    return FAILAT(c, mhf__yaml_loc(kv[1].val, kv[1].at),
                  "spectrum.periods.to (%.17g) must be above from (%.17g)%s", to, from,
                  count > 1 ? "" : " or equal to it with count 1");
  size_t m = (size_t)count;
  if (!(s->periods = malloc(m * sizeof(double))))
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  for (size_t k = 0; k < m; k++)
    s->periods[k] = m == 1 ? from : from * pow(to / from, (double)k / (double)(m - 1));
  s->periods[0] = from;
  s->periods[m - 1] = to;
  s->nperiods = m;
  s->periods_log = 1;
  s->periods_from = from;
  s->periods_to = to;
  return MHF_OK;
}

static int one_of(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                  const char *const *names, size_t nn, int *out) {
  char buf[64];
  int rc = mhf__yaml_text(c, n, at, what, buf, sizeof buf);
  if (rc)
    return rc;
  for (size_t k = 0; k < nn; k++)
    if (strcmp(buf, names[k]) == 0) {
      *out = (int)k;
      return MHF_OK;
    }
  const char *best = mhf__closest(buf, names, nn);
  return FAILAT(c, mhf__yaml_loc(n, at), "%s: unknown value '%s'%s%s%s", what, buf,
                best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
}

static int parse_spectrum(const mhf__yctx *c, struct fy_node *n, mhf__yloc at,
                          mhf_spectrum_spec *s) {
  static const char *const keys[] = {"periods",     "damping", "law",    "alpha",    "slip_ratio",
                                     "brace_ratio", "tau",     "method", "duration", NULL};
  enum { K_PER, K_DAMP, K_LAW, K_ALPHA, K_SLIP, K_BRACE, K_TAU, K_METHOD, K_DUR };
  mhf__ykeyval kv[9];
  int rc = mhf__yaml_mapping(c, n, at, "spectrum", keys, kv);
  if (rc)
    return rc;
  if (!kv[K_PER].val)
    return FAILAT(c, at, "spectrum: missing required key 'periods'");
  if ((rc = parse_periods(c, kv[K_PER].val, kv[K_PER].at, s)))
    return rc;
  s->damping = 0.05;
  if (kv[K_DAMP].val &&
      (rc = get_num(c, kv[K_DAMP].val, kv[K_DAMP].at, "spectrum.damping", 0, &s->damping)))
    return rc;
  if (s->damping >= 1)
    return FAILAT(c, mhf__yaml_loc(kv[K_DAMP].val, kv[K_DAMP].at),
                  "spectrum.damping is a ratio below 1, not %.17g", s->damping);
  int law = 0;
  static const char *const laws[] = {"mhf", "coulomb"};
  if (kv[K_LAW].val && (rc = one_of(c, kv[K_LAW].val, kv[K_LAW].at, "spectrum.law", laws, 2, &law)))
    return rc;
  s->law = (mhf_spectrum_law)law;
  int pk = law ? K_SLIP : K_ALPHA, other = law ? K_ALPHA : K_SLIP;
  if (kv[other].val)
    return FAILAT(c, kv[other].at, "spectrum.%s is for law %s; law %s takes spectrum.%s",
                  kv[other].key, law ? "mhf" : "coulomb", laws[law], kv[pk].key);
  if (!kv[pk].val)
    return FAILAT(c, at, "spectrum: missing required key '%s' (law %s)", kv[pk].key, laws[law]);
  char what[64];
  snprintf(what, sizeof what, "spectrum.%s", kv[pk].key);
  if ((rc = get_list(c, kv[pk].val, kv[pk].at, what, 0, 0, &s->params, &s->nparams)))
    return rc;
  if (s->nperiods * s->nparams > SPEC_MAX_POINTS)
    return FAILAT(c, at, "spectrum: %zu periods x %zu parameters is more than %d points",
                  s->nperiods, s->nparams, SPEC_MAX_POINTS);
  if (kv[K_BRACE].val && (rc = get_num(c, kv[K_BRACE].val, kv[K_BRACE].at, "spectrum.brace_ratio",
                                       0, &s->brace_ratio)))
    return rc;
  if (kv[K_TAU].val && (rc = get_num(c, kv[K_TAU].val, kv[K_TAU].at, "spectrum.tau", 0, &s->tau)))
    return rc;
  s->methods = MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR;
  if (kv[K_METHOD].val) {
    static const char *const ms[] = {"linear", "nonlinear", "both"};
    int mm = 0; /* (set by one_of on success) */
    if ((rc = one_of(c, kv[K_METHOD].val, kv[K_METHOD].at, "spectrum.method", ms, 3, &mm)))
      return rc;
    s->methods = mm + 1;
  }
  if (kv[K_DUR].val && !mhf__yaml_is(kv[K_DUR].val, "record")) {
    if ((rc = get_num(c, kv[K_DUR].val, kv[K_DUR].at, "spectrum.duration (seconds, or record)", 1,
                      &s->duration)))
      return rc;
    if (s->duration > 1e6)
      return FAILAT(c, mhf__yaml_loc(kv[K_DUR].val, kv[K_DUR].at),
                    "spectrum.duration of %.17g s is absurd (at most 1e6)", s->duration);
  }
  return MHF_OK;
}

static int parse_units(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, mhf_spectrum_spec *s) {
  static const char *const keys[] = {"force", "length", "time", NULL};
  mhf__ykeyval kv[3];
  int rc = mhf__yaml_mapping(c, n, at, "units", keys, kv);
  char *dst[3] = {s->unit_force, s->unit_length, s->unit_time};
  for (int k = 0; k < 3 && !rc; k++)
    if (kv[k].val)
      rc = mhf__yaml_text(c, kv[k].val, kv[k].at, kv[k].key, dst[k], MHF_UNIT_MAX);
  return rc;
}

static double pga_of(const mhf_record *r) {
  double pga = 0.0;
  for (size_t k = 0; k < r->npts; k++)
    pga = fmax(pga, fabs(r->a[k]));
  return pga;
}

/* Load every record of the suite at every intensity, as `mhf suite` does:
 * a record that cannot be loaded keeps its error in its runs. */
static int load_runs(const mhf__yctx *c, mhf__yloc at, mhf_spectrum_spec *s) {
  const mhf_suite *su = s->suite;
  size_t nr = su->nrecords, ni = su->nintensities;
  if (!(s->runs = calloc(nr * ni, sizeof *s->runs)))
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  s->nruns = nr * ni;
  const char *const *dirs = c->opt ? c->opt->record_dirs : NULL;
  size_t ndirs = c->opt ? c->opt->nrecord_dirs : 0;
  for (size_t r = 0; r < nr; r++)
    for (size_t i = 0; i < ni; i++) {
      mhf_spectrum_run *u = &s->runs[r * ni + i];
      u->record = r, u->intensity = i;
      mhf_error_clear(&u->err);
      if (mhf_suite_record_load(su, r, su->intensities[i], dirs, ndirs, &u->rec, &u->err))
        continue;
      u->pga = pga_of(u->rec);
      if (!(u->pga > 0)) {
        const mhf_suite_record *sr = &su->records[r];
        mhf_error_set(&u->err, MHF_EINPUT, sr->where, sr->line, sr->col,
                      "record %s: zero everywhere: nothing would move", sr->name);
        mhf_record_destroy(u->rec);
        u->rec = NULL;
      }
    }
  for (size_t j = 0; j < s->nruns && !s->record; j++)
    if (s->runs[j].rec)
      s->record = s->runs[j].rec, s->pga = s->runs[j].pga;
  (void)at;
  return MHF_OK;
}

/* excitation.suite: PATH (relative to the SPEC file) */
static int parse_suite(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *dir,
                       mhf_spectrum_spec *s) {
  char buf[MHF_RECORD_PATH_MAX];
  int rc = mhf__yaml_text(c, n, at, "excitation.suite", buf, sizeof buf);
  if (rc)
    return rc;
  mhf__yloc l = mhf__yaml_loc(n, at);
  if (!buf[0])
    return FAILAT(c, l, "excitation.suite is empty (the path of a suite file)");
  int w = buf[0] == '/' || strcmp(dir, ".") == 0
              ? snprintf(s->suite_path, sizeof s->suite_path, "%s", buf)
              : snprintf(s->suite_path, sizeof s->suite_path, "%s/%s", dir, buf);
  if (w < 0 || (size_t)w >= sizeof s->suite_path)
    return FAILAT(c, l, "excitation.suite: the path is too long");
  mhf_error e2;
  mhf_error_clear(&e2);
  rc = mhf_suite_read(s->suite_path, &s->suite, &e2);
  if (rc && e2.line == 0) /* cannot be read: point at the key */
    return FAILAT(c, l, "excitation.suite %s: %s", s->suite_path, e2.message);
  if (rc)
    return mhf_error_set(c->err, rc, e2.file, e2.line, e2.col, "%s", e2.message);
  s->excitation = MHF_EXCITATION_NONE;
  return load_runs(c, at, s);
}

/* The excitation: a case's ground or synthetic, or a suite's records. */
static int parse_excitation(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *dir,
                            mhf_spectrum_spec *s) {
  static const char *const keys[] = {"ground", "synthetic", "suite", NULL};
  mhf__ykeyval kv[3];
  int rc = mhf__yaml_mapping(c, n, at, "excitation", keys, kv);
  if (rc)
    return rc;
  if (kv[2].val && (kv[0].val || kv[1].val))
    return FAILAT(c, kv[2].at,
                  "excitation.suite: give exactly one of ground, synthetic or suite (not %s too)",
                  kv[0].val ? "ground" : "synthetic");
  if (kv[2].val)
    return parse_suite(c, kv[2].val, kv[2].at, dir, s);
  mhf_case *cs = calloc(1, sizeof *cs);
  if (!cs || !(cs->model = mhf_model_create(1, 0, c->err))) {
    free(cs);
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  }
  rc = mhf__yaml_excitation(c, n, at, cs, dir);
  if (!rc && cs->model->r[0] != 1.0)
    rc = FAILAT(c, at,
                "excitation: a spectrum's oscillator takes the ground motion as it is: no "
                "'direction' (scale the record instead)");
  if (!rc) {
    s->record = cs->record;
    s->excitation = cs->excitation;
    s->synthetic = cs->synthetic;
    cs->record = NULL;
  }
  mhf_case_destroy(cs);
  if (rc)
    return rc;
  s->pga = pga_of(s->record);
  if (!(s->pga > 0))
    return FAILAT(c, at, "excitation: the record is zero everywhere: nothing would move");
  if (!(s->runs = calloc(1, sizeof *s->runs)))
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  s->nruns = 1;
  s->runs[0].rec = s->record; /* borrowed */
  s->runs[0].pga = s->pga;
  mhf_error_clear(&s->runs[0].err);
  return MHF_OK;
}

static int build(const mhf__yctx *c, struct fy_node *root, const char *dir, mhf_spectrum_spec *s) {
  mhf__yloc top = {1, 1};
  if (!root)
    return FAILAT(c, top, "the spectrum file is empty");
  static const char *const keys[] = {"name", "units", "excitation", "spectrum", NULL};
  mhf__ykeyval kv[4];
  int rc = mhf__yaml_mapping(c, root, top, "the spectrum file", keys, kv);
  if (rc)
    return rc;
  if (kv[0].val && (rc = mhf__yaml_text(c, kv[0].val, kv[0].at, "name", s->name, sizeof s->name)))
    return rc;
  if (kv[1].val && (rc = parse_units(c, kv[1].val, kv[1].at, s)))
    return rc;
  if (!kv[2].val)
    return FAILAT(c, top, "the spectrum file: missing required key 'excitation'");
  if (!kv[3].val)
    return FAILAT(c, top, "the spectrum file: missing required key 'spectrum'");
  if ((rc = parse_spectrum(c, kv[3].val, kv[3].at, s)))
    return rc;
  if ((rc = parse_excitation(c, kv[2].val, kv[2].at, dir, s)))
    return rc;
  if (!s->name[0]) {
    const char *b = strrchr(c->file, '/');
    snprintf(s->name, sizeof s->name, "%s", b ? b + 1 : c->file);
    char *dot = strrchr(s->name, '.');
    if (dot && dot != s->name)
      *dot = '\0';
  }
  return MHF_OK;
}

int mhf_spectrum_parse(const char *name, const char *dir, const char *text, size_t len,
                       const mhf_case_options *opt, mhf_spectrum_spec **out, mhf_error *err) {
  *out = NULL;
  mhf_error_clear(err);
  struct fy_document *doc = NULL;
  int rc = mhf__yaml_load(name, text, len, &doc, err);
  if (rc)
    return rc;
  mhf_spectrum_spec *s = calloc(1, sizeof *s);
  if (!s) {
    fy_document_destroy(doc);
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  }
  snprintf(s->path, sizeof s->path, "%s", name);
  snprintf(s->unit_force, MHF_UNIT_MAX, "force");
  snprintf(s->unit_length, MHF_UNIT_MAX, "length");
  snprintf(s->unit_time, MHF_UNIT_MAX, "s");
  mhf__yctx c = {name, err, opt};
  rc = build(&c, mhf__yaml_root(doc), dir ? dir : ".", s);
  fy_document_destroy(doc);
  if (rc) {
    mhf_spectrum_destroy(s);
    return rc;
  }
  *out = s;
  return MHF_OK;
}

int mhf_spectrum_read(const char *path, const mhf_case_options *opt, mhf_spectrum_spec **out,
                      mhf_error *err) {
  *out = NULL;
  mhf_error_clear(err);
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, 64u << 20, &text, &len, err);
  if (rc)
    return rc;
  char dir[MHF_RECORD_PATH_MAX];
  mhf__dirname(path, dir, sizeof dir);
  rc = mhf_spectrum_parse(path, dir, text, len, opt, out, err);
  free(text);
  return rc;
}

void mhf_spectrum_destroy(mhf_spectrum_spec *s) {
  if (!s)
    return;
  if (s->suite)
    for (size_t j = 0; j < s->nruns; j++)
      mhf_record_destroy(s->runs[j].rec);
  else
    mhf_record_destroy(s->record);
  free(s->runs);
  mhf_suite_destroy(s->suite);
  free(s->periods);
  free(s->params);
  free(s);
}
