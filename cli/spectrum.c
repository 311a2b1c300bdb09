/* spectrum.c - `mhf spectrum`: response spectra of the friction-damped
 * oscillator over period (docs/design.md): spectrum.csv, spectrum.json and
 * the pictures; over a suite of records also spectrum_stats.csv (the
 * median and log standard deviation over the records). Each point is
 * mhf_spectrum_point on one (record, intensity); --jobs runs points in
 * threads, each point making its own plans, so the results do not depend
 * on the number of threads. */
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/design.h"
#include "plot.h"
#include "tool.h"

static const char *spectrum_help =
    "usage: mhf spectrum SPEC [-o DIR] [--records DIR]... [--jobs N] [--plot]\n"
    "\n"
    "Response spectra of a unit-mass oscillator with one friction damper (mhf: alpha =\n"
    "mu g / (m omega^2); coulomb: slip force / (m PGA)) over period, by the equivalent\n"
    "linear system and by the nonlinear stepper: spectrum.csv (period, parameter, method,\n"
    "sd, psv, psa, sa, force, ratio) and spectrum.json. With `excitation: suite: FILE`,\n"
    "one row per record and intensity too and spectrum_stats.csv (median and log_std\n"
    "over the records). SPEC keys: docs/design.md.\n"
    "\n"
    "  -o, --output DIR   output folder (default out/<SPEC file stem>)\n"
    "  --records DIR      a folder to look for records in (repeatable; then MHF_RECORDS)\n"
    "  --jobs N           points computed in N threads (default 1)\n"
    "  --plot             also draw spectrum_sd, spectrum_psa, spectrum_sa and\n"
    "                     spectrum_ratio (PNG and SVG) into DIR\n";

typedef struct pt {
  mhf_spectrum_value lin, nl;
  int rc;
  int noload; /* the run's record could not be loaded (its error is the run's) */
  mhf_error err;
  mhf_warnings *warn; /* the point's warnings, when it has any (owned) */
} pt;

typedef struct job {
  const mhf_spectrum_spec *s;
  pt *pts;
  size_t npts;
  atomic_size_t next;
  atomic_int failed;
} job;

static void *work(void *arg) {
  job *jb = arg;
  for (;;) {
    size_t i = atomic_fetch_add(&jb->next, 1);
    if (i >= jb->npts || atomic_load(&jb->failed))
      return NULL;
    const mhf_spectrum_spec *s = jb->s;
    size_t per = s->nperiods * s->nparams, j = i / per, kq = i % per;
    const mhf_spectrum_run *u = &s->runs[j];
    pt *p = &jb->pts[i];
    if (!u->rec) { /* a suite's record that could not be loaded */
      p->rc = u->err.code ? u->err.code : MHF_EINPUT;
      p->noload = 1;
      continue;
    }
    mhf_oscillator o;
    mhf_spectrum_run_oscillator(s, j, kq / s->nparams, kq % s->nparams, &o);
    mhf_warnings w;
    w.n = 0;
    p->rc = mhf_spectrum_point(&o, u->rec, s->duration, s->methods, &p->lin, &p->nl, &w, &p->err);
    if (w.n > 0 && (p->warn = malloc(sizeof w)))
      *p->warn = w;
    if (!p->rc) {
      const double *v[2] = {&p->lin.sd, &p->nl.sd};
      for (int m = 0; m < 2; m++)
        for (int q = 0; q < 5; q++)
          if ((s->methods & (1 << m)) && !isfinite(v[m][q])) {
            p->rc = mhf_error_set(&p->err, MHF_ENUMERIC, NULL, 0, 0,
                                  "the %s response at period %g, parameter %g is not finite",
                                  m ? "nonlinear" : "linear", o.period, o.parameter);
            break;
          }
    }
    if (p->rc && !s->suite) /* one record: the first failure ends the spectrum */
      atomic_store(&jb->failed, 1);
  }
}

/* The points' warnings, grouped by their text without its numbers (the
 * same warning at several periods): how many points, the first one's text
 * and point. */
typedef struct warn_sum {
  size_t n;
  char text[MHF_WARN_MAX][MHF_WARN_LEN], key[MHF_WARN_MAX][MHF_WARN_LEN];
  size_t points[MHF_WARN_MAX], first[MHF_WARN_MAX];
} warn_sum;

static void warn_key(const char *t, char *key) {
  size_t k = 0;
  for (; *t && k + 1 < MHF_WARN_LEN; t++)
    if (!((*t >= '0' && *t <= '9') || *t == '.'))
      key[k++] = *t;
  key[k] = '\0';
}

static void sum_warnings(const pt *pts, size_t npts, warn_sum *ws) {
  ws->n = 0;
  char key[MHF_WARN_LEN];
  for (size_t i = 0; i < npts; i++)
    for (size_t k = 0; pts[i].warn && k < pts[i].warn->n; k++) {
      warn_key(pts[i].warn->text[k], key);
      size_t q = 0;
      while (q < ws->n && strcmp(ws->key[q], key) != 0)
        q++;
      if (q == ws->n) {
        if (ws->n == MHF_WARN_MAX)
          continue;
        snprintf(ws->text[q], MHF_WARN_LEN, "%s", pts[i].warn->text[k]);
        snprintf(ws->key[q], MHF_WARN_LEN, "%s", key);
        ws->points[q] = 0;
        ws->first[q] = i;
        ws->n++;
      }
      ws->points[q]++;
    }
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* the value of key c (sd, psv, psa, sa, force, ratio) of a point by method m */
static double value_of(const pt *p, int m, int c) {
  const mhf_spectrum_value *v = m ? &p->nl : &p->lin;
  const double x[5] = {v->sd, v->psv, v->psa, v->sa, v->force};
  if (c < 5)
    return x[c];
  return m == 0 && p->nl.sd > 0 ? p->lin.sd / p->nl.sd : NAN;
}

static void put_opt(FILE *fp, double x) {
  if (isfinite(x))
    mhf__put_double(fp, x);
}

/* spectrum.csv: [record,intensity,]period,parameter,method,sd,psv,psa,sa,force,ratio;
 * the points that failed are left out (spectrum.json lists them) */
static void write_csv(FILE *fp, const mhf_spectrum_spec *s, const pt *pts) {
  if (s->suite)
    fputs("record,intensity,", fp);
  fputs("period,parameter,method,sd,psv,psa,sa,force,ratio\n", fp);
  int both = s->methods == (MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR);
  size_t per = s->nperiods * s->nparams;
  for (size_t j = 0; j < s->nruns; j++)
    for (size_t k = 0; k < s->nperiods; k++)
      for (size_t q = 0; q < s->nparams; q++) {
        const pt *p = &pts[j * per + k * s->nparams + q];
        for (int m = 0; m < 2 && !p->rc; m++) {
          if (!(s->methods & (1 << m)))
            continue;
          if (s->suite) {
            fputs(s->suite->records[s->runs[j].record].name, fp);
            fputc(',', fp);
            mhf__put_double(fp, s->suite->intensities[s->runs[j].intensity]);
            fputc(',', fp);
          }
          mhf__put_double(fp, s->periods[k]);
          fputc(',', fp);
          mhf__put_double(fp, s->params[q]);
          fputs(m ? ",nonlinear" : ",linear", fp);
          for (int c = 0; c < 5; c++) {
            fputc(',', fp);
            mhf__put_double(fp, value_of(p, m, c));
          }
          fputc(',', fp);
          if (both && m == 0)
            put_opt(fp, value_of(p, 0, 5));
          fputc('\n', fp);
        }
      }
}

/* The statistics over the suite's records of key c at (period k,
 * parameter q, method m, intensity i): the points that succeeded. */
static void stat_of(const mhf_spectrum_spec *s, const pt *pts, size_t k, size_t q, int m, size_t i,
                    int c, double *x, double *scratch, mhf_suite_stat *st) {
  size_t ni = s->suite->nintensities, per = s->nperiods * s->nparams, cnt = 0;
  for (size_t r = 0; r < s->suite->nrecords; r++) {
    const pt *p = &pts[(r * ni + i) * per + k * s->nparams + q];
    double v = p->rc ? NAN : value_of(p, m, c);
    if (isfinite(v))
      x[cnt++] = v;
  }
  mhf_suite_statistics(x, cnt, scratch, st);
}

static const char *const key_names[] = {"sd", "psv", "psa", "sa", "force", "ratio"};

/* spectrum_stats.csv: period,parameter,method,intensity,key,median,log_std */
static void write_stats(FILE *fp, const mhf_spectrum_spec *s, const pt *pts, double *x,
                        double *scratch) {
  fputs("period,parameter,method,intensity,key,median,log_std\n", fp);
  int both = s->methods == (MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR);
  for (size_t k = 0; k < s->nperiods; k++)
    for (size_t q = 0; q < s->nparams; q++)
      for (int m = 0; m < 2; m++) {
        if (!(s->methods & (1 << m)))
          continue;
        for (size_t i = 0; i < s->suite->nintensities; i++)
          for (int c = 0; c < (both && m == 0 ? 6 : 5); c++) {
            mhf_suite_stat st;
            stat_of(s, pts, k, q, m, i, c, x, scratch, &st);
            mhf__put_double(fp, s->periods[k]);
            fputc(',', fp);
            mhf__put_double(fp, s->params[q]);
            fputs(m ? ",nonlinear," : ",linear,", fp);
            mhf__put_double(fp, s->suite->intensities[i]);
            fprintf(fp, ",%s,", key_names[c]);
            put_opt(fp, st.median);
            fputc(',', fp);
            put_opt(fp, st.log_std);
            fputc('\n', fp);
          }
      }
}

/* a suite excitation: the suite, its intensities and each run's record */
static void write_json_suite(FILE *js, const mhf_spectrum_spec *s) {
  const mhf_suite *su = s->suite;
  fputs("{\"kind\": \"suite\", \"suite\": ", js);
  cli_json_str(js, s->suite_path);
  fputs(", \"name\": ", js);
  cli_json_str(js, su->name);
  fputs(", \"intensities\": ", js);
  cli_json_vec(js, su->intensities, su->nintensities);
  fputs(",\n    \"records\": [", js);
  for (size_t r = 0; r < su->nrecords; r++) {
    const mhf_suite_record *sr = &su->records[r];
    fputs(r ? ",\n      {\"name\": " : "\n      {\"name\": ", js);
    cli_json_str(js, sr->name);
    if (sr->synthetic)
      fputs(", \"synthetic\": true", js);
    else {
      fputs(", \"record\": ", js);
      cli_json_str(js, sr->record);
    }
    fputs(", \"runs\": [", js);
    for (size_t i = 0; i < su->nintensities; i++) {
      const mhf_spectrum_run *u = &s->runs[r * su->nintensities + i];
      cli_json_field(js, i ? ", {\"intensity\": " : "{\"intensity\": ", su->intensities[i]);
      if (u->rec) {
        if (u->rec->path[0]) {
          fputs(", \"path\": ", js);
          cli_json_str(js, u->rec->path);
        }
        fprintf(js, ", \"npts\": %zu", u->rec->npts);
        cli_json_field(js, ", \"dt\": ", u->rec->dt);
        cli_json_field(js, ", \"pga\": ", u->pga);
      } else
        fputs(", \"status\": \"error\"", js);
      fputc('}', js);
    }
    fputs("]}", js);
  }
  fputs("]}", js);
}

/* the runs whose record could not be loaded (once a run) and the points
 * that failed */
static void write_json_failed(FILE *js, const mhf_spectrum_spec *s, const pt *pts) {
  size_t per = s->nperiods * s->nparams, nf = 0;
  fputs(",\n  \"failed\": [", js);
  for (size_t i = 0; i < s->nruns * per; i++) {
    const pt *p = &pts[i];
    const mhf_spectrum_run *u = &s->runs[i / per];
    if (!p->rc || (p->noload && i % per))
      continue;
    char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
    mhf_error_format(p->noload ? &u->err : &p->err, buf, sizeof buf);
    fputs(nf++ ? ",\n    {\"record\": " : "\n    {\"record\": ", js);
    cli_json_str(js, s->suite->records[u->record].name);
    cli_json_field(js, ", \"intensity\": ", s->suite->intensities[u->intensity]);
    if (!p->noload) {
      cli_json_field(js, ", \"period\": ", s->periods[(i % per) / s->nparams]);
      cli_json_field(js, ", \"parameter\": ", s->params[i % s->nparams]);
    }
    fputs(", \"error\": ", js);
    cli_json_str(js, buf);
    fputc('}', js);
  }
  fputs("]", js);
}

static void write_json(FILE *js, const mhf_spectrum_spec *s, const pt *pts, double *scratch,
                       const warn_sum *ws) {
  fputs("{\n  \"name\": ", js);
  cli_json_str(js, s->name);
  fputs(",\n  \"units\": ", js);
  cli_json_units(js, s->unit_force, s->unit_length, s->unit_time);
  fputs(",\n  \"excitation\": ", js);
  if (s->suite)
    write_json_suite(js, s);
  else {
    fputs("{\"kind\": ", js);
    cli_json_str(js, s->excitation == MHF_EXCITATION_SYNTHETIC ? "synthetic" : "ground");
    if (s->record->path[0]) {
      fputs(", \"record\": ", js);
      cli_json_str(js, s->record->path);
    }
    fprintf(js, ", \"npts\": %zu", s->record->npts);
    cli_json_field(js, ", \"dt\": ", s->record->dt);
    cli_json_field(js, ", \"pga\": ", s->pga);
    fputc('}', js);
  }
  fputs(",\n  \"spectrum\": {\"periods\": ", js);
  if (s->periods_log) {
    cli_json_field(js, "{\"from\": ", s->periods_from);
    cli_json_field(js, ", \"to\": ", s->periods_to);
    fprintf(js, ", \"count\": %zu, \"spacing\": \"log\"}", s->nperiods);
  } else
    fputs("\"list\"", js);
  fputs(",\n    \"grid\": ", js);
  cli_json_vec(js, s->periods, s->nperiods);
  cli_json_field(js, ",\n    \"damping\": ", s->damping);
  fputs(", \"law\": ", js);
  cli_json_str(js, s->law == MHF_SPECTRUM_COULOMB ? "coulomb" : "mhf");
  fputs(s->law == MHF_SPECTRUM_COULOMB ? ", \"slip_ratio\": " : ", \"alpha\": ", js);
  cli_json_vec(js, s->params, s->nparams);
  cli_json_field(js, ", \"brace_ratio\": ", s->brace_ratio);
  cli_json_field(js, ", \"tau\": ", s->tau);
  fputs(", \"method\": ", js);
  cli_json_str(js, s->methods == 1 ? "linear" : s->methods == 2 ? "nonlinear" : "both");
  fputs(", \"duration\": ", js);
  if (s->duration > 0)
    cli_json_num(js, s->duration);
  else
    fputs("\"record\"", js);
  fputs("},\n  \"ratio\": [", js);
  int both = s->methods == (MHF_DESIGN_LINEAR | MHF_DESIGN_NONLINEAR);
  size_t per = s->nperiods * s->nparams;
  for (size_t q = 0; both && q < s->nparams; q++) {
    size_t m = 0;
    double worst = NAN;
    for (size_t k = 0; k < s->nperiods * s->nruns; k++) {
      const pt *p = &pts[(k / s->nperiods) * per + (k % s->nperiods) * s->nparams + q];
      if (p->rc || !(p->nl.sd > 0))
        continue;
      double r = p->lin.sd / p->nl.sd;
      scratch[m++] = r;
      if (isnan(worst) || fabs(log(r)) > fabs(log(worst)))
        worst = r;
    }
    qsort(scratch, m, sizeof(double), cmp_double);
    double med = m == 0  ? NAN
                 : m % 2 ? scratch[m / 2]
                         : 0.5 * (scratch[m / 2 - 1] + scratch[m / 2]);
    fputs(q ? ",\n    " : "\n    ", js);
    cli_json_field(js, "{\"parameter\": ", s->params[q]);
    cli_json_field(js, ", \"worst\": ", worst);
    cli_json_field(js, ", \"median\": ", med);
    cli_json_field(js, ", \"min\": ", m ? scratch[0] : NAN);
    cli_json_field(js, ", \"max\": ", m ? scratch[m - 1] : NAN);
    fputc('}', js);
  }
  fputs("],\n  \"warnings\": [", js);
  for (size_t q = 0; q < ws->n; q++) {
    size_t i = ws->first[q];
    fputs(q ? ",\n    {\"text\": " : "\n    {\"text\": ", js);
    cli_json_str(js, ws->text[q]);
    fprintf(js, ", \"points\": %zu, \"first\": {", ws->points[q]);
    if (s->suite) {
      const mhf_spectrum_run *u = &s->runs[i / per];
      fputs("\"record\": ", js);
      cli_json_str(js, s->suite->records[u->record].name);
      cli_json_field(js, ", \"intensity\": ", s->suite->intensities[u->intensity]);
      fputs(", ", js);
    }
    cli_json_field(js, "\"period\": ", s->periods[(i % per) / s->nparams]);
    cli_json_field(js, ", \"parameter\": ", s->params[i % s->nparams]);
    fputs("}}", js);
  }
  fputs("]", js);
  if (s->suite)
    write_json_failed(js, s, pts);
  fputs("\n}\n", js);
}

/* spectrum_sd, _psa, _sa, _ratio: one line per parameter (linear solid,
 * nonlinear points) against the period, log axis */
static int draw(const char *dir, const mhf_spectrum_spec *s, const pt *pts, const char *name) {
  size_t np = s->nperiods, nq = s->nparams;
  double *buf = malloc((3 * np + 1) * sizeof(double));
  plot_series *ser = calloc(2 * nq + 1, sizeof *ser);
  char(*labels)[64] = calloc(2 * nq + 1, sizeof *labels);
  if (!buf || !ser || !labels) {
    free(buf), free(ser), free(labels);
    fprintf(stderr, "mhf: out of memory drawing the spectra\n");
    return 1;
  }
  double *vals = malloc((2 * nq * np + 1) * sizeof(double));
  if (!vals) {
    free(buf), free(ser), free(labels);
    return 1;
  }
  const char *pname = s->law == MHF_SPECTRUM_COULOMB ? "slip ratio" : "alpha";
  static const char *const base[] = {"spectrum_sd", "spectrum_psa", "spectrum_sa",
                                     "spectrum_ratio"};
  char ylab[4][128];
  snprintf(ylab[0], sizeof ylab[0], "peak relative displacement sd (%s)", s->unit_length);
  snprintf(ylab[1], sizeof ylab[1], "pseudo-acceleration psa = omega^2 sd (%s/%s^2)",
           s->unit_length, s->unit_time);
  snprintf(ylab[2], sizeof ylab[2], "true peak absolute acceleration sa (%s/%s^2)", s->unit_length,
           s->unit_time);
  snprintf(ylab[3], sizeof ylab[3], "linear sd / nonlinear sd");
  int both = s->methods == 3, code = 0;
  for (int c = 0; c < 4 && !code; c++) {
    if (c == 3 && !both)
      break;
    size_t ns = 0;
    for (size_t q = 0; q < nq; q++)
      for (int m = 0; m < 2; m++) {
        if (c == 3 && m == 1)
          continue;
        if (c < 3 && !(s->methods & (1 << m)))
          continue;
        double *y = vals + (2 * q + (size_t)m) * np;
        for (size_t k = 0; k < np; k++) {
          const pt *p = &pts[k * nq + q];
          const mhf_spectrum_value *v = m ? &p->nl : &p->lin;
          y[k] = c == 0         ? v->sd
                 : c == 1       ? v->psa
                 : c == 2       ? v->sa
                 : p->nl.sd > 0 ? p->lin.sd / p->nl.sd
                                : NAN;
        }
        snprintf(labels[ns], sizeof labels[ns], "%s %g%s", pname, s->params[q],
                 c == 3 ? ""
                 : m    ? " nonlinear"
                        : " linear");
        ser[ns] = (plot_series){
            s->periods, y, np, labels[ns], plot_series_color((int)q), m ? PLOT_POINTS : PLOT_LINE};
        ns++;
      }
    char path[4200], title[320];
    snprintf(path, sizeof path, "%s/%s", dir, base[c]);
    snprintf(title, sizeof title, "%s: %s", name,
             c == 0   ? "displacement spectrum"
             : c == 1 ? "pseudo-acceleration spectrum"
             : c == 2 ? "absolute acceleration spectrum (true)"
                      : "linear over nonlinear");
    char xl[64];
    snprintf(xl, sizeof xl, "period (%s)", s->unit_time);
    plot_chart ch = {title, xl, ylab[c], 1, 0, 0};
    if (plot_chart_write(path, &ch, ser, ns))
      code = 1;
  }
  free(vals), free(buf), free(ser), free(labels);
  return code;
}

/* A suite's pictures: the median over the records at intensity 1 (else
 * the suite's first), drawn as a one-record spectrum. */
static int draw_suite(const char *dir, const mhf_spectrum_spec *s, const pt *pts) {
  const mhf_suite *su = s->suite;
  size_t per = s->nperiods * s->nparams, id = 0;
  for (size_t i = 0; i < su->nintensities; i++)
    if (su->intensities[i] == 1.0)
      id = i;
  pt *med = calloc(per, sizeof *med);
  double *x = malloc((2 * su->nrecords + 1) * sizeof(double));
  if (!med || !x) {
    free(med), free(x);
    fprintf(stderr, "mhf: out of memory drawing the spectra\n");
    return 1;
  }
  for (size_t k = 0; k < s->nperiods; k++)
    for (size_t q = 0; q < s->nparams; q++) {
      pt *p = &med[k * s->nparams + q];
      for (int m = 0; m < 2; m++) {
        mhf_spectrum_value *v = m ? &p->nl : &p->lin;
        double *dst[5] = {&v->sd, &v->psv, &v->psa, &v->sa, &v->force};
        for (int c = 0; c < 5; c++) {
          mhf_suite_stat st;
          stat_of(s, pts, k, q, m, id, c, x, x + su->nrecords, &st);
          *dst[c] = st.median;
        }
      }
    }
  char name[400];
  snprintf(name, sizeof name, "%s, median of %zu records at intensity %g", s->name, su->nrecords,
           su->intensities[id]);
  int code = draw(dir, s, med, name);
  free(med), free(x);
  return code;
}

/* stderr: each record that could not be loaded (its FILE:LINE:COL, once),
 * each point that failed, and how many: the number of failed points */
static size_t report_failed(const mhf_spectrum_spec *s, const pt *pts) {
  size_t per = s->nperiods * s->nparams, bad = 0;
  for (size_t j = 0; j < s->nruns; j++) {
    const mhf_spectrum_run *u = &s->runs[j];
    const char *rname = s->suite->records[u->record].name;
    if (!u->rec) {
      if (u->intensity == 0) {
        char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
        mhf_error_format(&u->err, buf, sizeof buf);
        fprintf(stderr, "mhf: %s\n", buf);
      }
      bad += per;
      continue;
    }
    for (size_t i = 0; i < per; i++) {
      const pt *p = &pts[j * per + i];
      if (!p->rc)
        continue;
      char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
      mhf_error_format(&p->err, buf, sizeof buf);
      fprintf(stderr, "mhf: %s@%g period %g, parameter %g: %s\n", rname,
              s->suite->intensities[u->intensity], s->periods[i / s->nparams],
              s->params[i % s->nparams], buf);
      bad++;
    }
  }
  if (bad)
    fprintf(stderr, "mhf: spectrum: %zu of %zu points failed (spectrum.json lists them)\n", bad,
            s->nruns * per);
  return bad;
}

int cmd_spectrum(int argc, char **argv) {
  cli_common c;
  memset(&c, 0, sizeof c);
  int plot = 0;
  long jobs = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(spectrum_help, stdout);
      return 0;
    } else if (strcmp(a, "--plot") == 0) {
      plot = 1;
    } else if (strcmp(a, "--jobs") == 0 || strncmp(a, "--jobs=", 7) == 0) {
      const char *v = a[6] == '=' ? a + 7 : (++i < argc ? argv[i] : NULL);
      char *end = NULL;
      jobs = v ? strtol(v, &end, 10) : 0;
      if (!v || !*v || *end || jobs < 1 || jobs > 256)
        return cli_usage_error("spectrum: --jobs needs a whole number from 1 to 256");
    } else {
      int rc = cli_common_arg(&c, "spectrum", 1, argc, argv, &i);
      if (rc)
        return rc;
    }
  }
  if (!c.case_path)
    return cli_usage_error("spectrum: which SPEC file? (mhf spectrum SPEC; mhf spectrum --help)");
  cli_add_env_dirs(&c);
  mhf_case_options opt = {c.record_dirs, c.nrecord_dirs, 0};
  mhf_error err;
  mhf_error_clear(&err);
  mhf_spectrum_spec *s = NULL;
  int code = 0;
  pt *pts = NULL;
  double *scratch = NULL;
  mhf__afile files[3];
  memset(files, 0, sizeof files);
  if (mhf_spectrum_read(c.case_path, &opt, &s, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  char outbuf[4096];
  if (!c.out_dir) {
    cli_default_out(c.case_path, outbuf, sizeof outbuf);
    c.out_dir = outbuf;
  }
  size_t per = s->nperiods * s->nparams, npts = s->nruns * per;
  pts = calloc(npts, sizeof *pts);
  scratch = malloc((2 * s->nperiods * s->nruns + 1) * sizeof(double));
  if (!pts || !scratch) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    code = cli_fail(&err);
    goto done;
  }
  job jb;
  jb.s = s, jb.pts = pts, jb.npts = npts;
  atomic_init(&jb.next, 0);
  atomic_init(&jb.failed, 0);
  if ((size_t)jobs > npts)
    jobs = (long)npts;
  pthread_t th[256];
  long made = 0;
  for (long t = 1; t < jobs; t++)
    if (pthread_create(&th[made], NULL, work, &jb) == 0)
      made++;
  work(&jb);
  for (long t = 0; t < made; t++)
    pthread_join(th[t], NULL);
  for (size_t i = 0; i < npts && !s->suite; i++)
    if (pts[i].rc) {
      code = cli_fail(&pts[i].err);
      goto done;
    }
  size_t nfiles = s->suite ? 3 : 2;
  if ((code = cli_make_dir(c.out_dir)))
    goto done;
  char path[3][4200];
  snprintf(path[0], sizeof path[0], "%s/spectrum.csv", c.out_dir);
  snprintf(path[1], sizeof path[1], "%s/spectrum.json", c.out_dir);
  snprintf(path[2], sizeof path[2], "%s/spectrum_stats.csv", c.out_dir);
  for (size_t k = 0; k < nfiles; k++) {
    char ra[4200], rb[4200];
    if ((realpath(path[k], ra) && realpath(c.case_path, rb) && strcmp(ra, rb) == 0) ||
        (s->suite && realpath(path[k], ra) && realpath(s->suite_path, rb) && strcmp(ra, rb) == 0) ||
        (s->record && s->record->path[0] && realpath(path[k], ra) &&
         realpath(s->record->path, rb) && strcmp(ra, rb) == 0)) {
      code = cli_usage_error("%s: refusing to overwrite an input file", path[k]);
      goto done;
    }
    if (mhf__atomic_open(&files[k], path[k], &err)) {
      code = cli_fail(&err);
      goto done;
    }
  }
  write_csv(files[0].fp, s, pts);
  warn_sum ws;
  sum_warnings(pts, npts, &ws);
  write_json(files[1].fp, s, pts, scratch, &ws);
  if (s->suite)
    write_stats(files[2].fp, s, pts, scratch, scratch + s->suite->nrecords);
  if (cli_commit_files(files, nfiles, &err))
    code = cli_fail(&err);
  if (code)
    goto done;
  if (s->suite)
    printf("%s: suite %s, %zu records x %zu intensities\n", s->name, s->suite->name,
           s->suite->nrecords, s->suite->nintensities);
  printf("%s: %zu periods from %.6g to %.6g %s, %zu %s values, %s\n", s->name, s->nperiods,
         s->periods[0], s->periods[s->nperiods - 1], s->unit_time, s->nparams,
         s->law == MHF_SPECTRUM_COULOMB ? "slip-ratio" : "alpha",
         s->methods == 3   ? "linear and nonlinear"
         : s->methods == 1 ? "linear"
                           : "nonlinear");
  for (size_t q = 0; q < ws.n; q++) {
    char where[MHF_SUITE_NAME_MAX + 64] = "";
    if (s->suite) {
      const mhf_spectrum_run *u = &s->runs[ws.first[q] / per];
      snprintf(where, sizeof where, "record %s at intensity %g, ",
               s->suite->records[u->record].name, s->suite->intensities[u->intensity]);
    }
    fprintf(stderr, "mhf: warning: %zu point%s (the first at %speriod %g, parameter %g): %s\n",
            ws.points[q], ws.points[q] == 1 ? "" : "s", where,
            s->periods[(ws.first[q] % per) / s->nparams], s->params[ws.first[q] % s->nparams],
            ws.text[q]);
  }
  printf("wrote %s\n", c.out_dir);
  if (s->suite && report_failed(s, pts))
    code = 1;
  if (plot && (s->suite ? draw_suite(c.out_dir, s, pts) : draw(c.out_dir, s, pts, s->name)))
    code = 1;
done:
  for (int k = 0; k < 3; k++)
    mhf__atomic_abort(&files[k]);
  for (size_t i = 0; pts && i < s->nruns * s->nperiods * s->nparams; i++)
    free(pts[i].warn);
  free(pts);
  free(scratch);
  mhf_spectrum_destroy(s);
  free(c.env_dirs);
  return code;
}
