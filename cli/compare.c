/* compare.c - `mhf compare`: a run of mhf against a history made by another
 * program (an OpenSees recorder, a CSV): peaks, their ratio, the normalised
 * RMS difference, the correlation and the lag that maximises it, per column
 * (docs/compare.md). comparison.json and a table on stdout.
 *
 * CLI-only: it reads text files the tool wrote and files of other tools, and
 * the comparison is a few sums; nothing in it is the model's. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "compare_read.h"
#include "plot.h"
#include "tool.h"

static const char *compare_help =
    "usage: mhf compare RUN_DIR OTHER [--format auto|csv|opensees] [--columns NAME=COL,...]\n"
    "                   [--time-column COL] [--scale X] [--source linear|nonlinear]\n"
    "                   [-o DIR] [--plot]\n"
    "\n"
    "Compare the histories of an mhf run (RUN_DIR/linear.csv or nonlinear.csv) with a\n"
    "history from another program: OTHER is interpolated linearly onto the run's time\n"
    "grid over the overlap of the two; per column: the peaks, their ratio (run / other),\n"
    "nrms = ||run - other|| / ||other||, the correlation and the lag within +-1 s that\n"
    "maximises it. Writes comparison.json (into RUN_DIR unless -o) and a table.\n"
    "\n"
    "  --format F        auto (default), csv (a header row of mhf names: t, y1, a1,\n"
    "                    d_<name>, f_<name>) or opensees (whitespace columns, no header;\n"
    "                    the first is the time, as a recorder with -time writes it)\n"
    "  --columns LIST    NAME=COL,...: mhf column NAME is OTHER's column COL (1-based, or\n"
    "                    a header name); default: the header's mhf names (csv), or\n"
    "                    y1, y2, ... for the columns after the time (opensees)\n"
    "  --time-column COL OTHER's time column (1-based number or header name; default t or\n"
    "                    the first); none: the rows are at the run's step from t = 0\n"
    "  --scale X         multiply OTHER's values (not its times) by X: its units to the case's\n"
    "  --source S        linear (default) or nonlinear: which history of the run\n"
    "  -o, --output DIR  where comparison.json (and the pictures) go (default RUN_DIR)\n"
    "  --plot            overlay the histories: compare_<name>.png and .svg\n";

#define CMP_LAG_MAX_S 1.0 /* the lag is sought within +-1 s */

/* One compared column. */
typedef struct cmp_col {
  char name[MHF_NAME_MAX + 8];
  size_t run_col, other_col;
  double peak_run, peak_other, ratio, nrms, corr, lag;
  double peak_other_samples; /* over OTHER's own samples in the overlap */
} cmp_col;

static double pearson(const double *x, const double *y, size_t m) {
  if (m < 2)
    return NAN;
  double mx = 0, my = 0;
  for (size_t k = 0; k < m; k++)
    mx += x[k], my += y[k];
  mx /= (double)m, my /= (double)m;
  double sxy = 0, sxx = 0, syy = 0;
  for (size_t k = 0; k < m; k++) {
    double a = x[k] - mx, b = y[k] - my;
    sxy += a * b, sxx += a * a, syy += b * b;
  }
  return sxx > 0 && syy > 0 ? sxy / sqrt(sxx * syy) : NAN;
}

/* The metrics of run samples r[0..m) against other o[0..m) on the same grid
 * (step dt): like is compared with like, whatever OTHER's own step. */
static void metrics(cmp_col *c, const double *r, const double *o, size_t m, double dt) {
  double pr = 0, po = 0, sd = 0, so = 0;
  for (size_t k = 0; k < m; k++) {
    pr = fmax(pr, fabs(r[k]));
    po = fmax(po, fabs(o[k]));
    sd += (r[k] - o[k]) * (r[k] - o[k]);
    so += o[k] * o[k];
  }
  c->peak_run = pr;
  c->peak_other = po;
  c->ratio = po > 0 ? pr / po : NAN;
  c->nrms = so > 0 ? sqrt(sd / so) : (sd > 0 ? INFINITY : 0.0);
  c->corr = pearson(r, o, m);
  /* lag: run(t) against other(t + s), s = j dt, |s| <= 1 s (s > 0: OTHER
   * lags the run); the first maximum scanning 0, +1, -1, +2, -2, ...
   * (ties: the smallest shift, the positive first) */
  double jd = floor(CMP_LAG_MAX_S / dt + 1e-9); /* clamped before the conversion: dt may be tiny */
  long jmax = jd < (double)m - 2 ? (long)jd : (long)m - 2;
  double best = -INFINITY;
  c->lag = 0;
  for (long q = 0; q <= 2 * jmax; q++) {
    long j = q == 0 ? 0 : (q % 2 ? (q + 1) / 2 : -(q / 2));
    size_t off = (size_t)labs(j), len = m - off;
    double v = j >= 0 ? pearson(r, o + off, len) : pearson(r + off, o, len);
    if (v > best) {
      best = v;
      c->lag = (double)j * dt;
    }
  }
  if (!(best > -INFINITY))
    c->lag = NAN;
}

/* The pairs NAME=COL of --columns into the columns of the run (rt) and OTHER
 * (ot). Returns the count, or -1 after printing the error (exit 2). */
static long map_columns(const char *spec, const cmp_table *rt, const cmp_table *ot, long tcol,
                        cmp_col *cols, size_t max) {
  long nc = 0;
  if (spec) {
    char buf[8192];
    if (snprintf(buf, sizeof buf, "%s", spec) >= (int)sizeof buf)
      return cli_usage_error("compare: --columns is too long"), -1;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
      char *eq = strchr(tok, '=');
      if (!eq || eq == tok || !eq[1])
        return cli_usage_error("compare: --columns wants NAME=COL pairs, not '%s'", tok), -1;
      *eq = '\0';
      long rc_ = cmp_table_col(rt, tok), oc = cmp_table_col(ot, eq + 1);
      if (rc_ < 0 || (rt->names && cmp_parse_num(tok, &(double){0}) == 0))
        return cli_usage_error("compare: the run has no column '%s' (%s)", tok, rt->path), -1;
      if (oc == -1 || oc == -2)
        return cli_usage_error("compare: OTHER has no column '%s'", eq + 1), -1;
      if ((size_t)oc >= ot->ncol) {
        mhf_error e;
        mhf_error_set(&e, MHF_EINPUT, ot->path, ot->line[0], 1,
                      "column %ld is out of range: the rows have %zu columns", oc + 1, ot->ncol);
        return cli_fail(&e), -1;
      }
      if (oc == tcol)
        return cli_usage_error("compare: OTHER's column %ld is its time column", oc + 1), -1;
      if ((size_t)nc >= max)
        return cli_usage_error("compare: too many columns"), -1;
      for (long k = 0; k < nc; k++)
        if (cols[k].run_col == (size_t)rc_)
          return cli_usage_error("compare: --columns names '%s' twice", tok), -1;
      snprintf(cols[nc].name, sizeof cols[nc].name, "%s", rt->names[rc_]);
      cols[nc].run_col = (size_t)rc_, cols[nc].other_col = (size_t)oc;
      nc++;
    }
    return nc;
  }
  if (ot->names) { /* the mhf names the header shares with the run */
    for (size_t c = 1; c < rt->ncol && (size_t)nc < max; c++) {
      long oc = cmp_table_col(ot, rt->names[c]);
      if (oc < 0 || oc == tcol)
        continue;
      snprintf(cols[nc].name, sizeof cols[nc].name, "%s", rt->names[c]);
      cols[nc].run_col = c, cols[nc].other_col = (size_t)oc;
      nc++;
    }
    return nc;
  }
  /* no header: y1, y2, ... for the columns after the time */
  for (size_t c = 0, k = 0; c < ot->ncol && (size_t)nc < max; c++) {
    if ((long)c == tcol)
      continue;
    char nm[32];
    snprintf(nm, sizeof nm, "y%zu", ++k);
    long r = cmp_table_col(rt, nm);
    if (r < 0)
      break;
    snprintf(cols[nc].name, sizeof cols[nc].name, "%s", nm);
    cols[nc].run_col = (size_t)r, cols[nc].other_col = c;
    nc++;
  }
  return nc;
}

static void json_num(FILE *fp, double v) {
  cli_json_num(fp, v);
}

static int write_json(const char *path, const char *run, const char *other, const char *source,
                      const char *format, double scale, double t0, double t1, size_t m,
                      const cmp_col *cols, size_t nc) {
  mhf__afile f;
  mhf_error err;
  mhf_error_clear(&err);
  if (mhf__atomic_open(&f, path, &err))
    return cli_fail(&err);
  FILE *fp = f.fp;
  fputs("{\n  \"run\": ", fp);
  cli_json_str(fp, run);
  fputs(",\n  \"other\": ", fp);
  cli_json_str(fp, other);
  fputs(",\n  \"source\": ", fp);
  cli_json_str(fp, source);
  fputs(",\n  \"format\": ", fp);
  cli_json_str(fp, format);
  cli_json_field(fp, ",\n  \"scale\": ", scale);
  cli_json_field(fp, ",\n  \"overlap\": [", t0);
  cli_json_field(fp, ", ", t1);
  fprintf(fp, "],\n  \"samples\": %zu,\n  \"columns\": {", m);
  for (size_t c = 0; c < nc; c++) {
    fputs(c ? ",\n    " : "\n    ", fp);
    cli_json_str(fp, cols[c].name);
    cli_json_field(fp, ": {\"peak_run\": ", cols[c].peak_run);
    cli_json_field(fp, ", \"peak_other\": ", cols[c].peak_other);
    cli_json_field(fp, ", \"ratio\": ", cols[c].ratio);
    cli_json_field(fp, ", \"nrms\": ", cols[c].nrms);
    cli_json_field(fp, ", \"correlation\": ", cols[c].corr);
    fputs(", \"lag_s\": ", fp);
    json_num(fp, cols[c].lag);
    cli_json_field(fp, ", \"peak_other_samples\": ", cols[c].peak_other_samples);
    fputc('}', fp);
  }
  fputs("}\n}\n", fp);
  if (mhf__atomic_commit(&f, &err))
    return cli_fail(&err);
  return 0;
}

/* OTHER's value of column oc interpolated linearly at time t (times tt,
 * increasing); *k is a moving search position. */
static double interp(const cmp_table *ot, const double *tt, size_t oc, double t, size_t *k) {
  size_t n = ot->nrow;
  while (*k + 2 < n && tt[*k + 1] <= t)
    (*k)++;
  if (n == 1)
    return ot->v[oc];
  double ta = tt[*k], tb = tt[*k + 1];
  double a = ot->v[*k * ot->ncol + oc], b = ot->v[(*k + 1) * ot->ncol + oc];
  double u = (t - ta) / (tb - ta);
  if (u <= 0)
    return a;
  if (u >= 1)
    return b;
  return a + u * (b - a);
}

static int draw(const char *dir, const cmp_col *c, const double *t, const double *r, size_t m,
                const double *to, const double *o, size_t mo, const char *other) {
  char base[4300];
  snprintf(base, sizeof base, "%s/compare_%s", dir, c->name);
  char title[160];
  snprintf(title, sizeof title, "%s: mhf against %.100s", c->name, other);
  plot_chart ch = {title, "t", c->name, 0, 0, 0};
  plot_series s[2] = {{t, r, m, "mhf", plot_series_color(0), PLOT_LINE},
                      {to, o, mo, "other", plot_series_color(1), PLOT_DASHED}};
  return plot_chart_write(base, &ch, s, 2) ? 1 : 0;
}

typedef struct cmp_args {
  const char *run_dir, *other, *format, *columns, *time_col, *source, *out_dir;
  double scale;
  int plot;
} cmp_args;

static int parse_args(int argc, char **argv, cmp_args *a) {
  memset(a, 0, sizeof *a);
  a->format = "auto", a->source = "linear", a->scale = 1.0;
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i], *nx = i + 1 < argc ? argv[i + 1] : NULL;
    const char **dst = NULL;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(compare_help, stdout);
      return -1;
    } else if (strcmp(s, "--plot") == 0) {
      a->plot = 1;
      continue;
    } else if (strcmp(s, "--format") == 0)
      dst = &a->format;
    else if (strcmp(s, "--columns") == 0)
      dst = &a->columns;
    else if (strcmp(s, "--time-column") == 0)
      dst = &a->time_col;
    else if (strcmp(s, "--source") == 0)
      dst = &a->source;
    else if (strcmp(s, "-o") == 0 || strcmp(s, "--output") == 0)
      dst = &a->out_dir;
    else if (strcmp(s, "--scale") == 0) {
      if (!nx || cmp_parse_num(nx, &a->scale) || a->scale == 0)
        return cli_usage_error("compare: --scale needs a finite non-zero number");
      i++;
      continue;
    } else if (s[0] == '-' && s[1])
      return cli_usage_error("compare: unknown option '%s' (mhf compare --help)", s);
    else if (!a->run_dir)
      a->run_dir = s;
    else if (!a->other)
      a->other = s;
    else
      return cli_usage_error("compare: one RUN_DIR and one OTHER ('%s' is extra)", s);
    if (dst) {
      if (!nx || !*nx)
        return cli_usage_error("compare: %s needs a value", s);
      *dst = nx;
      i++;
    }
  }
  if (!a->run_dir || !a->other)
    return cli_usage_error("compare: RUN_DIR and OTHER are needed (mhf compare --help)");
  if (strcmp(a->format, "auto") && strcmp(a->format, "csv") && strcmp(a->format, "opensees"))
    return cli_usage_error("compare: --format is auto, csv or opensees, not '%s'", a->format);
  if (strcmp(a->source, "linear") && strcmp(a->source, "nonlinear"))
    return cli_usage_error("compare: --source is linear or nonlinear, not '%s'", a->source);
  return 0;
}

int cmd_compare(int argc, char **argv) {
  cmp_args a;
  int code = parse_args(argc, argv, &a);
  if (code)
    return code < 0 ? 0 : code;
  char run_csv[4200], out_json[4300];
  snprintf(run_csv, sizeof run_csv, "%s/%s.csv", a.run_dir, a.source);
  cmp_table rt, ot;
  memset(&ot, 0, sizeof ot);
  mhf_error err;
  mhf_error_clear(&err);
  if (cmp_table_read(run_csv, 1, 1, &rt, &err))
    return cli_fail(&err);
  if (rt.ncol < 2 || strcmp(rt.names[0], "t") != 0) {
    mhf_error_set(&err, MHF_EINPUT, run_csv, rt.header_line, 1,
                  "not a history of mhf run (its first column is not t)");
    cmp_table_free(&rt);
    return cli_fail(&err);
  }
  int fcsv = strcmp(a.format, "csv") == 0, fos = strcmp(a.format, "opensees") == 0;
  double *tt = NULL, *bufs = NULL;
  cmp_col *cols = NULL;
  if (cmp_table_read(a.other, fcsv ? 1 : fos ? 0 : -1, fcsv ? 1 : fos ? 0 : -1, &ot, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  const char *format = ot.names ? "csv" : "opensees";
  long tcol = ot.names ? cmp_table_col(&ot, "t") : 0;
  if (tcol < 0)
    tcol = 0;
  if (a.time_col) {
    tcol = strcmp(a.time_col, "none") == 0 ? -1 : cmp_table_col(&ot, a.time_col);
    if (tcol < -1 || (tcol == -1 && strcmp(a.time_col, "none") != 0)) {
      code = cli_usage_error("compare: OTHER has no column '%s' (--time-column)", a.time_col);
      goto done;
    }
    if (tcol >= (long)ot.ncol) {
      mhf_error_set(&err, MHF_EINPUT, a.other, ot.line[0], 1,
                    "column %ld is out of range: the rows have %zu columns", tcol + 1, ot.ncol);
      code = cli_fail(&err);
      goto done;
    }
  }
  double dt = rt.nrow > 1 ? rt.v[rt.ncol] - rt.v[0] : 0.0;
  if (!(dt > 0)) {
    mhf_error_set(&err, MHF_EINPUT, run_csv, rt.line[0], 1, "the run has fewer than two rows");
    code = cli_fail(&err);
    goto done;
  }
  tt = malloc(ot.nrow * sizeof(double));
  cols = calloc(rt.ncol + 1, sizeof(cmp_col));
  if (!tt || !cols) {
    code = cli_usage_error("compare: out of memory");
    goto done;
  }
  if (cmp_other_times(&ot, tcol, dt, tt, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  long nc = map_columns(a.columns, &rt, &ot, tcol, cols, rt.ncol);
  if (nc < 0) {
    code = 2;
    goto done;
  }
  if (nc == 0) {
    mhf_error_set(&err, MHF_EINPUT, a.other, ot.names ? ot.header_line : ot.line[0], 1,
                  "no column to compare: name them with --columns NAME=COL (the run has %s, ...)",
                  rt.ncol > 1 ? rt.names[1] : "t");
    code = cli_fail(&err);
    goto done;
  }
  size_t r0, m;
  double t0, t1;
  if (cmp_overlap(&rt, &ot, tt, &r0, &m, &t0, &t1, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  if (!(bufs = malloc((3 * m + 2 * ot.nrow) * sizeof(double)))) {
    code = cli_usage_error("compare: out of memory");
    goto done;
  }
  double *tr = bufs, *r = bufs + m, *o = bufs + 2 * m, *to = bufs + 3 * m, *oo = to + ot.nrow;
  for (size_t k = 0; k < m; k++)
    tr[k] = rt.v[(r0 + k) * rt.ncol];
  const char *dir = a.out_dir ? a.out_dir : a.run_dir;
  if (a.out_dir && (code = cli_make_dir(a.out_dir)))
    goto done;
  for (long c = 0; c < nc; c++) {
    cmp_col *cc = &cols[c];
    size_t pos = 0, mo = 0;
    cc->peak_other_samples = 0;
    for (size_t k = 0; k < ot.nrow; k++) {
      double v = a.scale * ot.v[k * ot.ncol + cc->other_col];
      if (tt[k] >= t0 - 1e-9 * dt && tt[k] <= t1 + 1e-9 * dt) {
        cc->peak_other_samples = fmax(cc->peak_other_samples, fabs(v));
        to[mo] = tt[k], oo[mo++] = v;
      }
    }
    for (size_t k = 0; k < m; k++) {
      r[k] = rt.v[(r0 + k) * rt.ncol + cc->run_col];
      o[k] = a.scale * interp(&ot, tt, cc->other_col, tr[k], &pos);
    }
    metrics(cc, r, o, m, dt);
    if (a.plot && draw(dir, cc, tr, r, m, to, oo, mo, a.other))
      code = 1;
  }
  snprintf(out_json, sizeof out_json, "%s/comparison.json", dir);
  int wrc = write_json(out_json, a.run_dir, a.other, a.source, format, a.scale, t0, t1, m, cols,
                       (size_t)nc);
  if (wrc) {
    code = wrc;
    goto done;
  }
  printf("%s against %s (%s): overlap %.9g .. %.9g, %zu samples of %.6g\n", run_csv, a.other,
         format, t0, t1, m, dt);
  printf("\n  %-16s %14s %14s %10s %10s %12s %9s\n", "column", "peak_run", "peak_other", "ratio",
         "nrms", "correlation", "lag_s");
  for (long c = 0; c < nc; c++)
    printf("  %-16s %14.6g %14.6g %10.5f %10.5f %12.6f %9.4g\n", cols[c].name, cols[c].peak_run,
           cols[c].peak_other, cols[c].ratio, cols[c].nrms, cols[c].corr, cols[c].lag);
  printf("\nwrote %s\n", out_json);
done:
  free(bufs);
  free(cols);
  free(tt);
  cmp_table_free(&rt);
  cmp_table_free(&ot);
  return code;
}
