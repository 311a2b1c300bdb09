/* suite_io.c - the files of `mhf suite` (docs/suites.md): one small file a
 * run (runs/<record>@<intensity>/<method>.run, written atomically as the
 * run ends: what --resume and `mhf suite merge` read back), the suite's
 * description (runs/suite.meta), suite.csv, suite.json and the table.
 * Numbers are written in shortest round-trip form, so a value read back
 * from a run file has the bits it was computed with: the outputs of a
 * resumed, sharded or MPI run are those of a serial one, byte for byte. */
#include <errno.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "suite.h"
#include "tool.h"

void suite_meta_free(suite_meta *m) {
  free(m->dampers);
  free(m->intens);
  free(m->records);
  m->dampers = NULL, m->intens = NULL, m->records = NULL;
}

void suite_run_free(suite_run *r) {
  free(r->error);
  free(r->warnings);
  free(r->v);
  memset(r, 0, sizeof *r);
}

static void intensity_text(double x, char *buf) {
  mhf__dtoa(x, buf);
}

void suite_run_dir(const char *dir, const suite_meta *m, size_t r, size_t i, char *buf,
                   size_t len) {
  char x[MHF__DTOA_SIZE];
  intensity_text(m->intens[i], x);
  snprintf(buf, len, "%s/runs/%s@%s", dir, m->records[r], x);
}

static void run_path(const char *dir, const suite_meta *m, size_t idx, char *buf, size_t len) {
  size_t k = idx % m->nm, i = idx / m->nm % m->ni, r = idx / m->nm / m->ni;
  char d[4400];
  suite_run_dir(dir, m, r, i, d, sizeof d);
  snprintf(buf, len, "%s/%s.run", d, mhf_suite_method_name(m->methods[k]));
}

/* a text on one line: newlines become spaces */
static void put_line(FILE *fp, const char *key, const char *text) {
  fprintf(fp, "%s ", key);
  for (const char *p = text; *p; p++)
    fputc(*p == '\n' || *p == '\r' ? ' ' : *p, fp);
  fputc('\n', fp);
}

static void put_values(FILE *fp, const char *key, const double *v, size_t n) {
  fputs(key, fp);
  for (size_t k = 0; k < n; k++) {
    fputc(' ', fp);
    mhf__put_double(fp, v[k]);
  }
  fputc('\n', fp);
}

void suite_run_format(FILE *fp, const suite_meta *m, const suite_run *run) {
  fprintf(fp, "mhf-suite-run 1\nhash %016" PRIx64 "\nstatus %s\n", run->hash,
          run->ok ? "ok" : "error");
  if (!run->ok)
    put_line(fp, "error", run->error ? run->error : "");
  for (const char *w = run->warnings; w && *w;) {
    const char *e = strchr(w, '\n');
    size_t l = e ? (size_t)(e - w) : strlen(w);
    fprintf(fp, "warning %.*s\n", (int)l, w);
    w += l + (e ? 1 : 0);
  }
  if (run->ok) {
    put_values(fp, "peak", run->v, m->lay.nv);
    put_values(fp, "rms", run->v + m->lay.nv, m->lay.nv);
  }
  fputs("end\n", fp);
}

int suite_run_write(const char *dir, const suite_meta *m, size_t idx, const suite_run *run,
                    mhf_error *err) {
  char path[4600];
  run_path(dir, m, idx, path, sizeof path);
  char *slash = strrchr(path, '/');
  *slash = '\0';
  mkdir(path, 0777); /* runs/ exists; this run's folder may not yet */
  *slash = '/';
  mhf__afile f;
  int rc = mhf__atomic_open(&f, path, err);
  if (rc)
    return rc;
  suite_run_format(f.fp, m, run);
  return mhf__atomic_commit(&f, err);
}

/* n numbers after the key; 0 when exactly n finite ones */
static int get_values(const char *s, double *v, size_t n) {
  for (size_t k = 0; k < n; k++) {
    size_t used = 0;
    while (*s == ' ')
      s++;
    if (mhf__parse_double(s, &v[k], &used) != 0 || !isfinite(v[k]))
      return -1;
    s += used;
  }
  while (*s == ' ')
    s++;
  return *s == '\0' ? 0 : -1;
}

static int append_text(char **dst, const char *text) {
  size_t a = *dst ? strlen(*dst) : 0, b = strlen(text);
  char *p = realloc(*dst, a + b + 2);
  if (!p)
    return -1;
  if (a)
    p[a++] = '\n';
  memcpy(p + a, text, b + 1);
  *dst = p;
  return 0;
}

int suite_run_load(const char *dir, const suite_meta *m, size_t idx, suite_run *run) {
  char path[4600];
  run_path(dir, m, idx, path, sizeof path);
  char *text = NULL;
  size_t len = 0;
  memset(run, 0, sizeof *run);
  if (mhf__read_file(path, 16u << 20, &text, &len, NULL))
    return -1;
  int rc = suite_run_parse(text, m, run);
  free(text);
  return rc;
}

int suite_run_parse(char *text, const suite_meta *m, suite_run *run) {
  memset(run, 0, sizeof *run);
  int status = -1, end = 0, bad = 0, have_hash = 0, np = 0, nr = 0;
  char *save = NULL;
  if (!(run->v = calloc(2 * m->lay.nv + 1, sizeof(double))))
    bad = 1;
  int first = 1;
  for (char *ln = strtok_r(text, "\n", &save); ln && !bad; ln = strtok_r(NULL, "\n", &save)) {
    char *sp = strchr(ln, ' ');
    const char *val = sp ? sp + 1 : "";
    if (sp)
      *sp = '\0';
    if (first) {
      bad = strcmp(ln, "mhf-suite-run") != 0 || strcmp(val, "1") != 0;
      first = 0;
    } else if (strcmp(ln, "hash") == 0) {
      char *e;
      run->hash = strtoull(val, &e, 16);
      have_hash = *val && !*e;
    } else if (strcmp(ln, "status") == 0)
      status = strcmp(val, "ok") == 0 ? 1 : strcmp(val, "error") == 0 ? 0 : -1;
    else if (strcmp(ln, "error") == 0)
      bad = append_text(&run->error, val);
    else if (strcmp(ln, "warning") == 0)
      bad = append_text(&run->warnings, val);
    else if (strcmp(ln, "peak") == 0)
      bad = get_values(val, run->v, m->lay.nv), np = 1;
    else if (strcmp(ln, "rms") == 0)
      bad = get_values(val, run->v + m->lay.nv, m->lay.nv), nr = 1;
    else if (strcmp(ln, "end") == 0) {
      end = 1;
      break;
    } else
      bad = 1;
  }
  if (bad || !end || !have_hash || status < 0 || (status == 1 && (!np || !nr)) ||
      (status == 0 && !run->error)) {
    suite_run_free(run);
    return -1;
  }
  run->ok = status;
  if (!run->ok) {
    free(run->v);
    run->v = NULL;
  }
  run->done = 1;
  return 0;
}

/* ---- the suite's description ---- */

int suite_meta_write(const char *dir, const suite_meta *m, mhf_error *err) {
  char path[4200];
  snprintf(path, sizeof path, "%s/runs/suite.meta", dir);
  mhf__afile f;
  int rc = mhf__atomic_open(&f, path, err);
  if (rc)
    return rc;
  FILE *fp = f.fp;
  fprintf(fp, "mhf-suite-meta 1\nhash %016" PRIx64 "\n", m->hash);
  put_line(fp, "suite", m->suite);
  put_line(fp, "case", m->casename);
  put_line(fp, "unit_force", m->unit[0]);
  put_line(fp, "unit_length", m->unit[1]);
  put_line(fp, "unit_time", m->unit[2]);
  fprintf(fp, "n %zu\nnd %zu\n", m->n, m->nd);
  for (size_t j = 0; j < m->nd; j++)
    put_line(fp, "damper", m->dampers[j]);
  for (size_t k = 0; k < m->nm; k++)
    put_line(fp, "method", mhf_suite_method_name(m->methods[k]));
  for (size_t i = 0; i < m->ni; i++)
    put_values(fp, "intensity", &m->intens[i], 1);
  for (size_t r = 0; r < m->nr; r++)
    put_line(fp, "record", m->records[r]);
  fprintf(fp, "drifts %d\nbaseline %d\n", m->drifts, m->baseline);
  put_values(fp, "gravity", &m->gravity, 1);
  put_values(fp, "rmr", &m->rmr, 1);
  fprintf(fp, "shard %d %d\nend\n", m->shard_i, m->shard_n);
  return mhf__atomic_commit(&f, err);
}

static int grow(void **p, size_t count, size_t size) {
  void *q = realloc(*p, (count + 1) * size);
  if (!q)
    return -1;
  *p = q;
  return 0;
}

static int meta_line(suite_meta *m, const char *key, const char *val) {
  double x;
  if (strcmp(key, "hash") == 0) {
    char *e;
    m->hash = strtoull(val, &e, 16);
    return *e ? -1 : 0;
  }
  struct {
    const char *key;
    char *dst;
    size_t len;
  } texts[] = {{"suite", m->suite, sizeof m->suite},
               {"case", m->casename, sizeof m->casename},
               {"unit_force", m->unit[0], MHF_UNIT_MAX},
               {"unit_length", m->unit[1], MHF_UNIT_MAX},
               {"unit_time", m->unit[2], MHF_UNIT_MAX}};
  for (size_t k = 0; k < sizeof texts / sizeof *texts; k++)
    if (strcmp(key, texts[k].key) == 0) {
      snprintf(texts[k].dst, texts[k].len, "%s", val);
      return 0;
    }
  if (strcmp(key, "n") == 0)
    return sscanf(val, "%zu", &m->n) == 1 ? 0 : -1;
  if (strcmp(key, "nd") == 0)
    return sscanf(val, "%zu", &m->nd) == 1 ? 0 : -1;
  if (strcmp(key, "damper") == 0) {
    size_t c = 0;
    while (m->dampers && c < m->nd && m->dampers[c][0])
      c++;
    if (c >= m->nd)
      return -1;
    snprintf(m->dampers[c], MHF_NAME_MAX, "%s", val);
    return 0;
  }
  if (strcmp(key, "method") == 0) {
    for (int k = 0; k < MHF_SUITE_NMETHODS; k++)
      if (strcmp(val, mhf_suite_method_name((mhf_suite_method)k)) == 0 &&
          m->nm < MHF_SUITE_NMETHODS) {
        m->methods[m->nm++] = (mhf_suite_method)k;
        return 0;
      }
    return -1;
  }
  if (strcmp(key, "intensity") == 0) {
    if (get_values(val, &x, 1) || grow((void **)&m->intens, m->ni, sizeof(double)))
      return -1;
    m->intens[m->ni++] = x;
    return 0;
  }
  if (strcmp(key, "record") == 0) {
    if (grow((void **)&m->records, m->nr, sizeof *m->records))
      return -1;
    snprintf(m->records[m->nr++], MHF_SUITE_NAME_MAX, "%s", val);
    return 0;
  }
  if (strcmp(key, "drifts") == 0)
    return sscanf(val, "%d", &m->drifts) == 1 ? 0 : -1;
  if (strcmp(key, "baseline") == 0)
    return sscanf(val, "%d", &m->baseline) == 1 ? 0 : -1;
  if (strcmp(key, "gravity") == 0)
    return get_values(val, &m->gravity, 1);
  if (strcmp(key, "rmr") == 0)
    return get_values(val, &m->rmr, 1);
  if (strcmp(key, "shard") == 0)
    return sscanf(val, "%d %d", &m->shard_i, &m->shard_n) == 2 ? 0 : -1;
  return -1;
}

int suite_meta_read(const char *dir, suite_meta *m, mhf_error *err) {
  char path[4200];
  snprintf(path, sizeof path, "%s/runs/suite.meta", dir);
  memset(m, 0, sizeof *m);
  struct stat st;
  if (stat(path, &st) != 0)
    return -1;
  char *text = NULL;
  size_t len = 0;
  if (mhf__read_file(path, 64u << 20, &text, &len, err))
    return -2;
  char *save = NULL;
  long line = 0;
  int bad = 0, end = 0;
  for (char *ln = strtok_r(text, "\n", &save); ln && !bad && !end;
       ln = strtok_r(NULL, "\n", &save)) {
    line++;
    char *sp = strchr(ln, ' ');
    const char *val = sp ? sp + 1 : "";
    if (sp)
      *sp = '\0';
    if (line == 1)
      bad = strcmp(ln, "mhf-suite-meta") != 0 || strcmp(val, "1") != 0;
    else if (strcmp(ln, "end") == 0)
      end = 1;
    else {
      if (strcmp(ln, "damper") == 0 && !m->dampers &&
          !(m->dampers = calloc(m->nd + 1, sizeof *m->dampers)))
        bad = 1;
      bad = bad || meta_line(m, ln, val);
    }
  }
  free(text);
  if (bad || !end || m->nm == 0 || m->ni == 0 || m->nr == 0 || (m->nd && !m->dampers)) {
    suite_meta_free(m);
    mhf_error_set(err, MHF_EINPUT, path, line, 1,
                  "not a suite description written by mhf "
                  "suite (malformed at this line)");
    return -2;
  }
  mhf_suite_layout_make(&m->lay, m->n, m->nd, m->drifts);
  return 0;
}

/* ---- suite.csv ---- */

static void write_csv(FILE *fp, const suite_meta *m, const suite_run *runs) {
  fputs("record,intensity,method,status", fp);
  for (size_t i = 0; i < m->n; i++)
    fprintf(fp, ",y%zu", i + 1);
  for (size_t i = 0; i < m->n; i++)
    fprintf(fp, ",a%zu", i + 1);
  for (size_t j = 0; j < m->nd; j++)
    fprintf(fp, ",d_%s", m->dampers[j]);
  for (size_t j = 0; j < m->nd; j++)
    fprintf(fp, ",f_%s", m->dampers[j]);
  fputs(",base_shear", fp);
  for (size_t i = 0; m->drifts && i < m->n; i++)
    fprintf(fp, ",drift%zu", i + 1);
  fputc('\n', fp);
  for (size_t r = 0; r < m->nr; r++)
    for (size_t i = 0; i < m->ni; i++)
      for (size_t k = 0; k < m->nm; k++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        fprintf(fp, "%s,", m->records[r]);
        mhf__put_double(fp, m->intens[i]);
        fprintf(fp, ",%s,%s", mhf_suite_method_name(m->methods[k]), u->ok ? "ok" : "error");
        for (size_t q = 0; q < m->lay.nv; q++) {
          fputc(',', fp);
          if (u->ok)
            mhf__put_double(fp, u->v[q]);
        }
        fputc('\n', fp);
      }
}

/* ---- suite.json ---- */

static void json_key_values(FILE *fp, const suite_meta *m, const double *v, mhf_suite_key k) {
  if (k == MHF_SUITE_BASE_SHEAR)
    cli_json_num(fp, v[m->lay.off[k]]);
  else
    cli_json_vec(fp, v + m->lay.off[k], m->lay.len[k]);
}

static int key_used(const suite_meta *m, int k) {
  return k != MHF_SUITE_DRIFT || m->drifts;
}

static void json_values(FILE *fp, const suite_meta *m, const double *v) {
  fputc('{', fp);
  for (int k = 0; k < MHF_SUITE_NKEYS; k++) {
    if (!key_used(m, k))
      continue;
    fprintf(fp, "%s\"%s\": ", k ? ", " : "", mhf_suite_key_name((mhf_suite_key)k));
    json_key_values(fp, m, v, (mhf_suite_key)k);
  }
  fputc('}', fp);
}

static void json_intensity_key(FILE *fp, double x) {
  char b[MHF__DTOA_SIZE];
  intensity_text(x, b);
  fprintf(fp, "\"%s\"", b);
}

static void json_runs(FILE *fp, const suite_meta *m, const suite_run *runs) {
  fputs(",\n  \"runs\": [", fp);
  int first = 1;
  for (size_t r = 0; r < m->nr; r++)
    for (size_t i = 0; i < m->ni; i++)
      for (size_t k = 0; k < m->nm; k++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        fputs(first ? "\n    {\"record\": " : ",\n    {\"record\": ", fp);
        first = 0;
        cli_json_str(fp, m->records[r]);
        fputs(", \"intensity\": ", fp);
        cli_json_num(fp, m->intens[i]);
        fprintf(fp, ", \"method\": \"%s\", \"status\": \"%s\"",
                mhf_suite_method_name(m->methods[k]), u->ok ? "ok" : "error");
        if (!u->ok) {
          fputs(", \"error\": ", fp);
          cli_json_str(fp, u->error ? u->error : "");
          fputs(", \"peaks\": null, \"rms\": null}", fp);
          continue;
        }
        fputs(",\n     \"peaks\": ", fp);
        json_values(fp, m, u->v);
        fputs(",\n     \"rms\": ", fp);
        json_values(fp, m, u->v + m->lay.nv);
        fputc('}', fp);
      }
  fputs("\n  ]", fp);
}

/* the statistics of one key over the ok runs of method k at intensity i */
static void json_stat_key(FILE *fp, const suite_meta *m, const suite_run *runs, size_t i, size_t k,
                          mhf_suite_key key, double *x, double *scratch) {
  size_t len = m->lay.len[key], off = m->lay.off[key];
  mhf_suite_stat *st = calloc(len ? len : 1, sizeof *st);
  if (!st)
    return;
  size_t count = 0;
  for (size_t e = 0; e < len; e++) {
    count = 0;
    for (size_t r = 0; r < m->nr; r++) {
      const suite_run *u = &runs[suite_index(m, r, i, k)];
      if (u->ok)
        x[count++] = u->v[off + e];
    }
    mhf_suite_statistics(x, count, scratch, &st[e]);
  }
  fprintf(fp, "{\"count\": %zu", count);
  static const char *const names[] = {"median", "log_std", "mean", "min", "max"};
  for (int q = 0; q < 5; q++) {
    fprintf(fp, ", \"%s\": ", names[q]);
    if (key != MHF_SUITE_BASE_SHEAR)
      fputc('[', fp);
    for (size_t e = 0; e < len; e++) {
      double v = q == 0   ? st[e].median
                 : q == 1 ? st[e].log_std
                 : q == 2 ? st[e].mean
                 : q == 3 ? st[e].min
                          : st[e].max;
      if (e)
        fputs(", ", fp);
      cli_json_num(fp, v);
    }
    if (key != MHF_SUITE_BASE_SHEAR)
      fputc(']', fp);
  }
  fputc('}', fp);
  free(st);
}

static void json_statistics(FILE *fp, const suite_meta *m, const suite_run *runs, double *x,
                            double *scratch) {
  fputs(",\n  \"statistics\": {", fp);
  for (size_t k = 0; k < m->nm; k++) {
    fprintf(fp, "%s\n    \"%s\": {", k ? "," : "", mhf_suite_method_name(m->methods[k]));
    for (size_t i = 0; i < m->ni; i++) {
      fputs(i ? ",\n      " : "\n      ", fp);
      json_intensity_key(fp, m->intens[i]);
      fputs(": {", fp);
      int first = 1;
      for (int key = 0; key < MHF_SUITE_NKEYS; key++) {
        if (!key_used(m, key))
          continue;
        fprintf(fp, "%s\"%s\": ", first ? "" : ",\n        ",
                mhf_suite_key_name((mhf_suite_key)key));
        first = 0;
        json_stat_key(fp, m, runs, i, k, (mhf_suite_key)key, x, scratch);
      }
      fputc('}', fp);
    }
    fputc('}', fp);
  }
  fputs("\n  }", fp);
}

static int method_at(const suite_meta *m, mhf_suite_method which) {
  for (size_t k = 0; k < m->nm; k++)
    if (m->methods[k] == which)
      return (int)k;
  return -1;
}

static void json_accuracy(FILE *fp, const suite_meta *m, const suite_run *runs, double *x,
                          double *scratch) {
  int kl = method_at(m, MHF_SUITE_LINEAR), kn = method_at(m, MHF_SUITE_NONLINEAR);
  fputs(",\n  \"accuracy\": {", fp);
  for (size_t i = 0; kl >= 0 && kn >= 0 && i < m->ni; i++) {
    fputs(i ? ",\n    " : "\n    ", fp);
    json_intensity_key(fp, m->intens[i]);
    fputs(": {", fp);
    int first = 1;
    for (int key = 0; key < MHF_SUITE_NKEYS; key++) {
      if (!key_used(m, key))
        continue;
      size_t len = m->lay.len[key], off = m->lay.off[key];
      fprintf(fp, "%s\"%s\": {", first ? "" : ",\n      ", mhf_suite_key_name((mhf_suite_key)key));
      first = 0;
      static const char *const names[] = {"ratio_median", "ratio_min", "ratio_max"};
      for (int q = 0; q < 3; q++) {
        fprintf(fp, "%s\"%s\": ", q ? ", " : "", names[q]);
        if (key != MHF_SUITE_BASE_SHEAR)
          fputc('[', fp);
        for (size_t e = 0; e < len; e++) {
          size_t count = 0;
          for (size_t r = 0; r < m->nr; r++) {
            const suite_run *a = &runs[suite_index(m, r, i, (size_t)kl)];
            const suite_run *b = &runs[suite_index(m, r, i, (size_t)kn)];
            if (a->ok && b->ok && b->v[off + e] != 0)
              x[count++] = a->v[off + e] / b->v[off + e];
          }
          mhf_suite_stat st;
          mhf_suite_statistics(x, count, scratch, &st);
          if (e)
            fputs(", ", fp);
          cli_json_num(fp, q == 0 ? st.median : q == 1 ? st.min : st.max);
        }
        if (key != MHF_SUITE_BASE_SHEAR)
          fputc(']', fp);
      }
      fputc('}', fp);
    }
    fputc('}', fp);
  }
  fputs(kl >= 0 && kn >= 0 ? "\n  }" : "}", fp);
}

/* which criteria the suite can give (J1 J2 J3 J4 J5 J6 J11 J12) */
static void criteria_used(const suite_meta *m, int *use) {
  int base = m->baseline != MHF_SUITE_BASELINE_NONE;
  for (int j = 0; j < MHF_SUITE_NJ; j++)
    use[j] = base;
  use[0] = use[3] = base && m->drifts;
  use[6] = m->gravity > 0;
}

/* J of run (r, i) of method k into J; 0 when it and its baseline are ok */
static int run_criteria(const suite_meta *m, const suite_run *runs, size_t r, size_t i, size_t k,
                        double *J) {
  const suite_run *u = &runs[suite_index(m, r, i, k)];
  if (!u->ok)
    return -1;
  const double *bp = NULL, *br = NULL;
  if (m->baseline != MHF_SUITE_BASELINE_NONE) {
    int b = -1;
    for (size_t q = 0; q < m->nm; q++) {
      mhf_suite_method want = m->baseline == MHF_SUITE_BASELINE_UNCONTROLLED ? MHF_SUITE_BASELINE
                              : m->methods[k] == MHF_SUITE_LINEAR ? MHF_SUITE_BASELINE_LINEAR
                                                                  : MHF_SUITE_BASELINE_NONLINEAR;
      if (m->methods[q] == want)
        b = (int)q;
    }
    if (b < 0)
      return -1;
    const suite_run *bu = &runs[suite_index(m, r, i, (size_t)b)];
    if (!bu->ok)
      return -1;
    bp = bu->v, br = bu->v + m->lay.nv;
  }
  double weight = m->gravity > 0 ? m->gravity * m->rmr : 0.0;
  mhf_suite_criteria(&m->lay, u->v, u->v + m->lay.nv, bp, br, weight, J);
  return 0;
}

static void json_criteria(FILE *fp, const suite_meta *m, const suite_run *runs) {
  int use[MHF_SUITE_NJ];
  criteria_used(m, use);
  fputs(",\n  \"criteria\": {", fp);
  int firstm = 1;
  for (size_t k = 0; k < m->nm; k++) {
    if (m->methods[k] != MHF_SUITE_LINEAR && m->methods[k] != MHF_SUITE_NONLINEAR)
      continue;
    double Jmax[MHF_SUITE_NJ], J[MHF_SUITE_NJ];
    for (int j = 0; j < MHF_SUITE_NJ; j++)
      Jmax[j] = NAN;
    for (size_t r = 0; r < m->nr; r++)
      for (size_t i = 0; i < m->ni; i++)
        if (run_criteria(m, runs, r, i, k, J) == 0)
          for (int j = 0; j < MHF_SUITE_NJ; j++)
            if (!isnan(J[j]) && (isnan(Jmax[j]) || J[j] > Jmax[j]))
              Jmax[j] = J[j];
    fprintf(fp, "%s\n    \"%s\": {", firstm ? "" : ",", mhf_suite_method_name(m->methods[k]));
    firstm = 0;
    for (int j = 0; j < MHF_SUITE_NJ; j++)
      if (use[j]) {
        fprintf(fp, "\"%s\": ", mhf_suite_criterion_name((size_t)j));
        cli_json_num(fp, Jmax[j]);
        fputs(", ", fp);
      }
    fputs("\"per_run\": [", fp);
    int first = 1;
    for (size_t r = 0; r < m->nr; r++)
      for (size_t i = 0; i < m->ni; i++) {
        if (run_criteria(m, runs, r, i, k, J))
          continue;
        fputs(first ? "\n      {\"record\": " : ",\n      {\"record\": ", fp);
        first = 0;
        cli_json_str(fp, m->records[r]);
        fputs(", \"intensity\": ", fp);
        cli_json_num(fp, m->intens[i]);
        for (int j = 0; j < MHF_SUITE_NJ; j++)
          if (use[j]) {
            fprintf(fp, ", \"%s\": ", mhf_suite_criterion_name((size_t)j));
            cli_json_num(fp, J[j]);
          }
        fputc('}', fp);
      }
    fputs(first ? "]}" : "\n    ]}", fp);
  }
  fputs(firstm ? "}" : "\n  }", fp);
}

static void json_failed(FILE *fp, const suite_meta *m, const suite_run *runs) {
  fputs(",\n  \"failed\": [", fp);
  int first = 1;
  for (size_t r = 0; r < m->nr; r++)
    for (size_t i = 0; i < m->ni; i++)
      for (size_t k = 0; k < m->nm; k++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        if (u->ok)
          continue;
        fputs(first ? "\n    {\"record\": " : ",\n    {\"record\": ", fp);
        first = 0;
        cli_json_str(fp, m->records[r]);
        fputs(", \"intensity\": ", fp);
        cli_json_num(fp, m->intens[i]);
        fprintf(fp, ", \"method\": \"%s\", \"error\": ", mhf_suite_method_name(m->methods[k]));
        cli_json_str(fp, u->error ? u->error : "");
        fputc('}', fp);
      }
  fputs(first ? "]" : "\n  ]", fp);
}

static void json_warn(FILE *fp, int *first, const char *text) {
  fputs(*first ? "\n    " : ",\n    ", fp);
  *first = 0;
  cli_json_str(fp, text);
}

static void json_warnings(FILE *fp, const suite_meta *m, const suite_run *runs) {
  fputs(",\n  \"warnings\": [", fp);
  int first = 1, use[MHF_SUITE_NJ];
  criteria_used(m, use);
  int has_case = method_at(m, MHF_SUITE_LINEAR) >= 0 || method_at(m, MHF_SUITE_NONLINEAR) >= 0;
  if (has_case && m->baseline == MHF_SUITE_BASELINE_NONE)
    json_warn(fp, &first,
              "baseline: none: the criteria J1-J6 and J12 need a baseline and are "
              "left out");
  else if (has_case && !m->drifts)
    json_warn(fp, &first, "the criteria J1 and J4 need criteria.storey_heights and are left out");
  if (has_case && !use[6])
    json_warn(fp, &first, "the criterion J11 needs criteria.gravity and is left out");
  for (size_t r = 0; r < m->nr; r++)
    for (size_t i = 0; i < m->ni; i++)
      for (size_t k = 0; k < m->nm; k++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        for (const char *w = u->warnings; w && *w;) {
          const char *e = strchr(w, '\n');
          size_t l = e ? (size_t)(e - w) : strlen(w);
          char buf[1400], x[MHF__DTOA_SIZE];
          intensity_text(m->intens[i], x);
          snprintf(buf, sizeof buf, "%s@%s %s: %.*s", m->records[r], x,
                   mhf_suite_method_name(m->methods[k]), (int)(l < 1200 ? l : 1200), w);
          json_warn(fp, &first, buf);
          w += l + (e ? 1 : 0);
        }
      }
  fputs(first ? "]" : "\n  ]", fp);
}

static void write_json(FILE *fp, const suite_meta *m, const suite_run *runs, double *x,
                       double *scratch) {
  fputs("{\n  \"suite\": ", fp);
  cli_json_str(fp, m->suite);
  fputs(",\n  \"case\": ", fp);
  cli_json_str(fp, m->casename);
  fprintf(fp, ",\n  \"n\": %zu,\n  \"dampers\": [", m->n);
  for (size_t j = 0; j < m->nd; j++) {
    fputs(j ? ", " : "", fp);
    cli_json_str(fp, m->dampers[j]);
  }
  fputs("],\n  \"units\": ", fp);
  cli_json_units(fp, m->unit[0], m->unit[1], m->unit[2]);
  fputs(",\n  \"methods\": [", fp);
  for (size_t k = 0; k < m->nm; k++)
    fprintf(fp, "%s\"%s\"", k ? ", " : "", mhf_suite_method_name(m->methods[k]));
  fputs("],\n  \"intensities\": ", fp);
  cli_json_vec(fp, m->intens, m->ni);
  json_runs(fp, m, runs);
  json_statistics(fp, m, runs, x, scratch);
  json_accuracy(fp, m, runs, x, scratch);
  json_criteria(fp, m, runs);
  json_failed(fp, m, runs);
  json_warnings(fp, m, runs);
  fputs("\n}\n", fp);
}

/* criteria.csv: each run's criteria (what --plot and mhf plot draw) */
static void write_criteria_csv(FILE *fp, const suite_meta *m, const suite_run *runs) {
  int use[MHF_SUITE_NJ];
  criteria_used(m, use);
  fputs("method,record,intensity", fp);
  for (int j = 0; j < MHF_SUITE_NJ; j++)
    if (use[j])
      fprintf(fp, ",%s", mhf_suite_criterion_name((size_t)j));
  fputc('\n', fp);
  double J[MHF_SUITE_NJ];
  for (size_t k = 0; k < m->nm; k++) {
    if (m->methods[k] != MHF_SUITE_LINEAR && m->methods[k] != MHF_SUITE_NONLINEAR)
      continue;
    for (size_t r = 0; r < m->nr; r++)
      for (size_t i = 0; i < m->ni; i++) {
        if (run_criteria(m, runs, r, i, k, J))
          continue;
        fprintf(fp, "%s,%s,", mhf_suite_method_name(m->methods[k]), m->records[r]);
        mhf__put_double(fp, m->intens[i]);
        for (int j = 0; j < MHF_SUITE_NJ; j++)
          if (use[j]) {
            fputc(',', fp);
            if (isfinite(J[j]))
              mhf__put_double(fp, J[j]);
          }
        fputc('\n', fp);
      }
  }
}

int suite_write_outputs(const char *dir, const suite_meta *m, const suite_run *runs,
                        mhf_error *err) {
  char path[3][4200];
  snprintf(path[0], sizeof path[0], "%s/suite.csv", dir);
  snprintf(path[1], sizeof path[1], "%s/suite.json", dir);
  snprintf(path[2], sizeof path[2], "%s/criteria.csv", dir);
  mhf__afile f[3];
  memset(f, 0, sizeof f);
  double *x = malloc(2 * (m->nr + 1) * sizeof(double));
  if (!x)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
  int rc = mhf__atomic_open(&f[0], path[0], err);
  if (!rc)
    rc = mhf__atomic_open(&f[1], path[1], err);
  if (!rc)
    rc = mhf__atomic_open(&f[2], path[2], err);
  if (!rc) {
    write_csv(f[0].fp, m, runs);
    write_json(f[1].fp, m, runs, x, x + m->nr + 1);
    write_criteria_csv(f[2].fp, m, runs);
    /* the renames as one step: a signal waits until all are in place */
    rc = cli_commit_files(f, 3, err);
  }
  for (int k = 0; k < 3; k++)
    mhf__atomic_abort(&f[k]);
  free(x);
  return rc;
}

/* ---- the table ---- */

void suite_print_table(const suite_meta *m, const suite_run *runs) {
  double *x = malloc(2 * (m->nr + 1) * sizeof(double));
  if (!x)
    return;
  int use[MHF_SUITE_NJ];
  criteria_used(m, use);
  printf("%s: %s, %zu records x %zu intensities, %zu runs\n\n", m->suite, m->casename, m->nr, m->ni,
         suite_nruns(m));
  printf("  %-9s %-19s %4s %13s %13s", "intensity", "method", "ok", "median y", "max y");
  for (int j = 0; j < MHF_SUITE_NJ; j++)
    if (use[j])
      printf(" %6s", mhf_suite_criterion_name((size_t)j));
  printf("\n");
  size_t top = m->lay.off[MHF_SUITE_DISPLACEMENT] + m->n - 1;
  for (size_t i = 0; i < m->ni; i++)
    for (size_t k = 0; k < m->nm; k++) {
      size_t count = 0;
      for (size_t r = 0; r < m->nr; r++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        if (u->ok)
          x[count++] = u->v[top];
      }
      mhf_suite_stat st;
      mhf_suite_statistics(x, count, x + m->nr + 1, &st);
      char xi[MHF__DTOA_SIZE];
      intensity_text(m->intens[i], xi);
      printf("  %-9s %-19s %4zu %13.6g %13.6g", xi, mhf_suite_method_name(m->methods[k]), count,
             st.median, st.max);
      if (m->methods[k] == MHF_SUITE_LINEAR || m->methods[k] == MHF_SUITE_NONLINEAR) {
        double Jmax[MHF_SUITE_NJ], J[MHF_SUITE_NJ];
        for (int j = 0; j < MHF_SUITE_NJ; j++)
          Jmax[j] = NAN;
        for (size_t r = 0; r < m->nr; r++)
          if (run_criteria(m, runs, r, i, k, J) == 0)
            for (int j = 0; j < MHF_SUITE_NJ; j++)
              if (!isnan(J[j]) && (isnan(Jmax[j]) || J[j] > Jmax[j]))
                Jmax[j] = J[j];
        for (int j = 0; j < MHF_SUITE_NJ; j++)
          if (use[j])
            printf(" %6.3f", Jmax[j]);
      }
      printf("\n");
    }
  printf("\n  y: the top DOF's peak displacement (%s); J: the largest over the records\n",
         m->unit[1]);
  free(x);
}
