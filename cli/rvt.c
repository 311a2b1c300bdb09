/* rvt.c - `mhf rvt`: random vibration of the equivalent linear system under
 * the case's ground-motion PSD (mhf/stochastic.h): rvt.json, rvt.csv, a
 * table on stdout, and with --check N the Monte Carlo check on the stepper.
 * docs/stochastic.md. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/linear.h"
#include "mhf/stochastic.h"
#include "plot.h"
#include "tool.h"

static const char *rvt_help =
    "usage: mhf rvt CASE [-o DIR] [--records DIR]... [--peak-factor "
    "der-kiureghian|vanmarcke|davenport]\n"
    "             [--check N] [--jobs N] [--plot]\n"
    "\n"
    "RMS responses and expected peaks of the equivalent linear system (E10) under\n"
    "the stationary ground motion of the case's excitation.psd: spectral moments of\n"
    "every output by adaptive quadrature, rvt.json, rvt.csv (one-sided response\n"
    "PSDs on the quadrature's frequencies) and a table on stdout.\n"
    "\n"
    "  -o, --output DIR      output folder (default out/<case file stem>)\n"
    "  --records DIR         a folder to look for records and tables in (repeatable)\n"
    "  --peak-factor M       der-kiureghian (default), vanmarcke or davenport\n"
    "  --check N             Monte Carlo check: N stationary motions drawn from the PSD\n"
    "                        (seeds 1..N) through the linear (FFT) and the nonlinear\n"
    "                        (stepper) analyses; adds \"check\" to rvt.json\n"
    "  --jobs N              threads for --check (default 1)\n"
    "  --plot                also draw the PSDs (and the peaks of --check) into DIR\n";

/* the one place a linear plan of the case is made */
static mhf_linear *rvt_plan(const mhf_case *cs, mhf_linear_options *lo, mhf_error *err) {
  mhf_linear_options_from_case(cs, lo);
  lo->amplitude_dependent = 0;
  return mhf_linear_create(cs->model, lo, err);
}

static const char *const kind_key[5] = {"displacement", "absolute_acceleration",
                                        "damper_deformation", "damper_force", "base_shear"};

/* the outputs of one kind: first index and count */
static void kind_range(const mhf_rvt *r, int kind, size_t *first, size_t *count) {
  *first = mhf_rvt_index(r, kind, 0);
  *count = kind < 2 ? r->n : kind < 4 ? r->nd : 1;
}

/* "key": [v[first..first+count)] or a scalar for the base shear */
static void json_vals(FILE *fp, const char *key, const double *v, size_t first, size_t count,
                      int scalar, int comma) {
  fprintf(fp, "%s\"%s\": ", comma ? ", " : "", key);
  if (scalar)
    cli_json_num(fp, v[first]);
  else
    cli_json_vec(fp, v + first, count);
}

static void write_psd(FILE *fp, const mhf_case *cs, const mhf_rvt *r) {
  const mhf_psd *p = &cs->psd;
  fprintf(fp, "  \"psd\": {\"model\": ");
  cli_json_str(fp, mhf_psd_model_name(p->model));
  if (p->model <= MHF_PSD_WHITE)
    cli_json_field(fp, ", \"S0\": ", p->S0);
  if (p->model == MHF_PSD_KANAI_TAJIMI || p->model == MHF_PSD_CLOUGH_PENZIEN) {
    cli_json_field(fp, ", \"omega_g\": ", p->omega_g);
    cli_json_field(fp, ", \"zeta_g\": ", p->zeta_g);
  }
  if (p->model == MHF_PSD_CLOUGH_PENZIEN) {
    cli_json_field(fp, ", \"omega_f\": ", p->omega_f);
    cli_json_field(fp, ", \"zeta_f\": ", p->zeta_f);
  }
  if (p->cutoff > 0)
    cli_json_field(fp, ", \"cutoff\": ", p->cutoff);
  if (p->model == MHF_PSD_TABLE) {
    fprintf(fp, ", \"table\": ");
    cli_json_str(fp, p->source);
  }
  if (p->model == MHF_PSD_RECORD) {
    fprintf(fp, ", \"record\": ");
    cli_json_str(fp, p->source);
    double win[2] = {p->window_t0, p->window_t1};
    fprintf(fp, ", \"window\": ");
    cli_json_vec(fp, win, 2);
    cli_json_field(fp, ", \"window_mean_square\": ", p->window_ms);
  }
  cli_json_field(fp, ", \"duration\": ", p->duration);
  fprintf(fp, ", \"direction\": ");
  cli_json_vec(fp, cs->model->r, cs->model->n);
  cli_json_field(fp, ", \"variance\": ", r->ground_lambda[0]);
  cli_json_field(fp, ", \"rms\": ", sqrt(r->ground_lambda[0]));
  fprintf(fp, "},\n");
}

static void write_responses(FILE *fp, const mhf_rvt *r) {
  fprintf(fp, "  \"responses\": {\n");
  for (int kind = 0; kind < 5; kind++) {
    size_t first, count;
    kind_range(r, kind, &first, &count);
    int sc = kind == 4;
    fprintf(fp, "    \"%s\": {", kind_key[kind]);
    json_vals(fp, "rms", r->rms, first, count, sc, 0);
    json_vals(fp, "peak", r->peak, first, count, sc, 1);
    json_vals(fp, "peak_factor", r->peak_factor, first, count, sc, 1);
    json_vals(fp, "nu", r->nu, first, count, sc, 1);
    json_vals(fp, "delta", r->delta, first, count, sc, 1);
    fprintf(fp, ", \"lambda\": ");
    if (sc)
      cli_json_vec(fp, r->lambda + 3 * first, 3);
    else {
      fputc('[', fp);
      for (size_t k = 0; k < count; k++) {
        if (k)
          fprintf(fp, ", ");
        cli_json_vec(fp, r->lambda + 3 * (first + k), 3);
      }
      fputc(']', fp);
    }
    fprintf(fp, "}%s\n", kind < 4 ? "," : "");
  }
  fprintf(fp, "  },\n");
}

static void write_check_method(FILE *fp, const mhf_rvt *r, const mhf_montecarlo_stats *st) {
  const double *v[4] = {st->rms_mean, st->rms_stderr, st->peak_mean, st->peak_stderr};
  static const char *const key[4] = {"rms_mean", "rms_stderr", "peak_mean", "peak_stderr"};
  fputc('{', fp);
  for (int q = 0; q < 4; q++) {
    fprintf(fp, "%s\"%s\": {", q ? ", " : "", key[q]);
    for (int kind = 0; kind < 5; kind++) {
      size_t first, count;
      kind_range(r, kind, &first, &count);
      json_vals(fp, kind_key[kind], v[q], first, count, kind == 4, kind > 0);
    }
    fputc('}', fp);
  }
  fputc('}', fp);
}

static void write_check(FILE *fp, const mhf_rvt *r, const mhf_montecarlo *mc) {
  fprintf(fp, "  \"check\": {\"runs\": %zu, \"seeds\": [", mc->runs);
  for (size_t k = 0; k < mc->runs; k++)
    fprintf(fp, "%s%llu", k ? ", " : "", (unsigned long long)(mc->first_seed + k));
  fprintf(fp, "]");
  cli_json_field(fp, ", \"dt\": ", mc->dt);
  cli_json_field(fp, ", \"transient\": ", mc->transient);
  cli_json_field(fp, ", \"duration\": ", mc->duration);
  if (mc->has_linear) {
    fprintf(fp, ",\n    \"linear\": ");
    write_check_method(fp, r, &mc->linear);
  }
  if (mc->has_nonlinear) {
    fprintf(fp, ",\n    \"nonlinear\": ");
    write_check_method(fp, r, &mc->nonlinear);
  }
  fprintf(fp, "},\n");
}

static void write_json(FILE *fp, const mhf_case *cs, const mhf_rvt *r, const mhf_montecarlo *mc,
                       mhf_linearization kind, const mhf_warnings *warn) {
  fprintf(fp, "{\n  \"case\": ");
  cli_json_str(fp, cs->name);
  fprintf(fp, ",\n");
  write_psd(fp, cs, r);
  fprintf(fp, "  \"linearization\": \"%s\",\n", mhf_linearization_name(kind));
  fprintf(fp, "  \"peak_factor_method\": \"%s\",\n", mhf_peak_method_name(r->peak_method));
  cli_json_field(fp, "  \"duration\": ", r->duration);
  fprintf(fp, ",\n");
  write_responses(fp, r);
  fprintf(fp, "  \"quadrature\": {\"evaluations\": %zu, \"intervals\": %zu", r->evaluations,
          r->intervals);
  cli_json_field(fp, ", \"rel_error\": ", r->rel_error);
  fprintf(fp, ", \"converged\": %s},\n", r->converged ? "true" : "false");
  if (mc)
    write_check(fp, r, mc);
  fprintf(fp, "  \"warnings\": [");
  for (size_t k = 0; k < warn->n; k++) {
    fprintf(fp, "%s", k ? ", " : "");
    cli_json_str(fp, warn->text[k]);
  }
  fprintf(fp, "]\n}\n");
}

/* f_hz,G_ag,G_y1..G_yn,G_a1..G_an,G_d_<name>...,G_f_<name>...: one-sided
 * G(f) = 4 pi Phi(2 pi f) */
static void write_csv(FILE *fp, const mhf_model *m, const mhf_rvt *r) {
  size_t n = r->n, nd = r->nd, no = r->nout + 1;
  fprintf(fp, "f_hz,G_ag");
  for (size_t i = 0; i < n; i++)
    fprintf(fp, ",G_y%zu", i + 1);
  for (size_t i = 0; i < n; i++)
    fprintf(fp, ",G_a%zu", i + 1);
  for (size_t j = 0; j < nd; j++)
    fprintf(fp, ",G_d_%s", m->dampers[j].name);
  for (size_t j = 0; j < nd; j++)
    fprintf(fp, ",G_f_%s", m->dampers[j].name);
  fputc('\n', fp);
  for (size_t k = 0; k < r->nfreq; k++) {
    mhf__put_double(fp, r->w[k] / (2.0 * M_PI));
    const double *s = r->spec + k * no;
    for (size_t c = 0; c + 1 < no; c++) { /* every column but the base shear */
      fputc(',', fp);
      mhf__put_double(fp, 4.0 * M_PI * s[c]);
    }
    fputc('\n', fp);
  }
}

static void print_label(char *buf, size_t len, const mhf_model *m, int kind, size_t j) {
  static const char *const pre[4] = {"y", "a", "d_", "f_"};
  if (kind == 4)
    snprintf(buf, len, "base_shear");
  else if (kind < 2)
    snprintf(buf, len, "%s%zu", pre[kind], j + 1);
  else
    snprintf(buf, len, "%s%s", pre[kind], m->dampers[j].name);
}

static void print_table(const mhf_case *cs, const mhf_rvt *r, const mhf_montecarlo *mc) {
  const mhf_model *m = cs->model;
  printf("%s: RVT under the %s PSD (ground rms %.4g, duration %g s, %s peak factor)\n", cs->name,
         mhf_psd_model_name(cs->psd.model), sqrt(r->ground_lambda[0]), r->duration,
         mhf_peak_method_name(r->peak_method));
  printf("%-14s %12s %12s %8s", "output", "rms", "peak", "factor");
  if (mc)
    printf(" %12s %12s", mc->has_linear ? "mc_lin_peak" : "", "mc_nl_peak");
  printf("\n");
  for (int kind = 0; kind < 5; kind++) {
    size_t first, count;
    kind_range(r, kind, &first, &count);
    for (size_t j = 0; j < count; j++) {
      char lab[96];
      print_label(lab, sizeof lab, m, kind, j);
      size_t k = first + j;
      printf("%-14s %12.5g %12.5g %8.4f", lab, r->rms[k], r->peak[k], r->peak_factor[k]);
      if (mc)
        printf(" %12.5g %12.5g", mc->has_linear ? mc->linear.peak_mean[k] : NAN,
               mc->has_nonlinear ? mc->nonlinear.peak_mean[k] : NAN);
      printf("\n");
    }
  }
  printf("quadrature: %zu evaluations, %zu intervals, estimated relative error %.2g\n",
         r->evaluations, r->intervals, r->rel_error);
}

/* rvt_check.csv: every run's peaks (for the plot of their distribution) */
static void write_check_csv(FILE *fp, const mhf_model *m, const mhf_rvt *r,
                            const mhf_montecarlo *mc) {
  fprintf(fp, "seed");
  for (int meth = 0; meth < 2; meth++) {
    if (!(meth ? mc->has_nonlinear : mc->has_linear))
      continue;
    for (int kind = 0; kind < 5; kind++) {
      size_t first, count;
      kind_range(r, kind, &first, &count);
      for (size_t j = 0; j < count; j++) {
        char lab[96];
        print_label(lab, sizeof lab, m, kind, j);
        fprintf(fp, ",%s_peak_%s", meth ? "nl" : "lin", lab);
      }
    }
  }
  fputc('\n', fp);
  for (size_t k = 0; k < mc->runs; k++) {
    fprintf(fp, "%llu", (unsigned long long)(mc->first_seed + k));
    for (int meth = 0; meth < 2; meth++) {
      if (!(meth ? mc->has_nonlinear : mc->has_linear))
        continue;
      const double *pk = (meth ? mc->nonlinear.peaks : mc->linear.peaks) + k * mc->nout;
      for (size_t o = 0; o < mc->nout; o++) {
        fputc(',', fp);
        mhf__put_double(fp, pk[o]);
      }
    }
    fputc('\n', fp);
  }
}

typedef struct rvt_args {
  cli_common c;
  int peak, plot, jobs;
  size_t check;
} rvt_args;

static int parse_count(const char *opt, const char *s, double lo, double hi, double *v) {
  size_t used = 0;
  if (!s || mhf__parse_double(s, v, &used) != 0 || s[used] != '\0' || *v != floor(*v) || *v < lo ||
      *v > hi)
    return cli_usage_error("rvt: %s needs a whole number from %.0f to %.0f, not '%s'", opt, lo, hi,
                           s ? s : "");
  return 0;
}

static int rvt_parse(int argc, char **argv, rvt_args *a) {
  memset(a, 0, sizeof *a);
  a->jobs = 1;
  for (int i = 1; i < argc; i++) {
    const char *s = argv[i];
    double v;
    if (strcmp(s, "--help") == 0 || strcmp(s, "-h") == 0) {
      fputs(rvt_help, stdout);
      return -1;
    } else if (strcmp(s, "--peak-factor") == 0) {
      const char *m = ++i < argc ? argv[i] : "";
      if ((a->peak = mhf_peak_method_parse(m)) < 0)
        return cli_usage_error(
            "rvt: --peak-factor needs der-kiureghian, vanmarcke or davenport, "
            "not '%s'",
            m);
    } else if (strcmp(s, "--check") == 0) {
      if (parse_count(s, ++i < argc ? argv[i] : NULL, 2, 1e6, &v))
        return 2;
      a->check = (size_t)v;
    } else if (strcmp(s, "--jobs") == 0) {
      if (parse_count(s, ++i < argc ? argv[i] : NULL, 1, 64, &v))
        return 2;
      a->jobs = (int)v;
    } else if (strcmp(s, "--plot") == 0)
      a->plot = 1;
    else if (cli_common_arg(&a->c, "rvt", 1, argc, argv, &i))
      return 2;
  }
  return cli_common_need_case(&a->c, "rvt");
}

static int write_outputs(const char *dir, const mhf_case *cs, const mhf_rvt *r,
                         const mhf_montecarlo *mc, mhf_linearization kind,
                         const mhf_warnings *warn) {
  int code = cli_make_dir(dir);
  if (code)
    return code;
  char path[3][4200];
  snprintf(path[0], sizeof path[0], "%s/rvt.json", dir);
  snprintf(path[1], sizeof path[1], "%s/rvt.csv", dir);
  snprintf(path[2], sizeof path[2], "%s/rvt_check.csv", dir);
  int nf = mc ? 3 : 2;
  for (int k = 0; k < nf; k++)
    if (cli_is_input(cs, path[k]))
      return cli_usage_error("%s: refusing to overwrite an input file", path[k]);
  mhf__afile f[3];
  memset(f, 0, sizeof f);
  mhf_error err;
  mhf_error_clear(&err);
  for (int k = 0; k < nf; k++)
    if (mhf__atomic_open(&f[k], path[k], &err)) {
      for (int q = 0; q < k; q++)
        mhf__atomic_abort(&f[q]);
      return cli_fail(&err);
    }
  write_json(f[0].fp, cs, r, mc, kind, warn);
  write_csv(f[1].fp, cs->model, r);
  if (mc)
    write_check_csv(f[2].fp, cs->model, r, mc);
  for (int k = 0; k < nf; k++)
    if (mhf__atomic_commit(&f[k], &err)) {
      for (int q = k + 1; q < nf; q++)
        mhf__atomic_abort(&f[q]);
      return cli_fail(&err);
    }
  return 0;
}

/* --check: the Monte Carlo runs with the case's stepper settings */
static int run_check(const mhf_case *cs, const mhf_linear_options *lo, const rvt_args *a,
                     mhf_montecarlo **mc, mhf_error *err) {
  mhf_montecarlo_options mo;
  memset(&mo, 0, sizeof mo);
  mo.runs = a->check;
  mo.first_seed = 1;
  mo.jobs = a->jobs;
  mo.linear = 1;
  mo.nonlinear = 1;
  mo.transient = -1;
  mo.linear_options = *lo;
  mo.stepper.dt = cs->dt;
  mo.stepper.reduced = cs->stepper_reduced;
  mo.stepper.path = cs->stepper_path;
  return mhf_montecarlo_run(cs->model, &cs->psd, &mo, mc, err);
}

/* An input error without a place (the model or the PSD did not suit the
 * analysis) points at the case's excitation. */
static int fail_at_psd(mhf_error *err, const mhf_case *cs) {
  if ((err->code == MHF_EINPUT || err->code == MHF_EUNSUPPORTED) && !err->file[0]) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    mhf_error_set(err, err->code, cs->path, cs->line_excitation, 1, "%s", msg);
  }
  return cli_fail(err);
}

int cmd_rvt(int argc, char **argv) {
  rvt_args a;
  int code = rvt_parse(argc, argv, &a);
  if (code)
    return code < 0 ? 0 : code;
  mhf_case *cs = NULL;
  if ((code = cli_read_case(&a.c, &cs))) {
    free(a.c.env_dirs);
    return code;
  }
  char outbuf[4096];
  if (!a.c.out_dir) {
    cli_default_out(a.c.case_path, outbuf, sizeof outbuf);
    a.c.out_dir = outbuf;
  }
  mhf_error err;
  mhf_error_clear(&err);
  mhf_linear *L = NULL;
  mhf_rvt *r = NULL;
  mhf_montecarlo *mc = NULL;
  mhf_warnings warn = {0};
  mhf_linear_options lo;
  if (cs->excitation != MHF_EXCITATION_PSD) {
    mhf_error_set(&err, MHF_EINPUT, cs->path, cs->line_excitation ? cs->line_excitation : 1, 1,
                  "mhf rvt needs an excitation.psd (a stationary ground motion given by its "
                  "PSD); this case has %s",
                  cs->excitation == MHF_EXCITATION_NONE ? "no excitation" : "a time history");
    code = cli_fail(&err);
    goto done;
  }
  if (!(L = rvt_plan(cs, &lo, &err))) {
    if ((err.code == MHF_EUNSUPPORTED || err.code == MHF_EINPUT) && !err.file[0]) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err.message);
      mhf_error_set(&err, err.code, cs->path, cs->line_dampers ? cs->line_dampers : 1, 1, "%s",
                    msg);
    }
    code = cli_fail(&err);
    goto done;
  }
  for (size_t k = 0; k < L->warnings.n; k++)
    mhf_warnings_add(&warn, "%s", L->warnings.text[k]);
  if (cs->psd.duration_default)
    mhf_warnings_add(
        &warn, "excitation.psd gives no duration: the peak factors are for %g s (%s)",
        cs->psd.duration,
        cs->psd.model == MHF_PSD_RECORD ? "the record's 5-95 % Arias duration" : "the default");
  mhf_rvt_options ro = {(mhf_peak_method)a.peak, 0, 0, 1};
  if (mhf_rvt_compute(L, &cs->psd, &ro, &r, &err)) {
    code = fail_at_psd(&err, cs);
    goto done;
  }
  for (size_t k = 0; k < r->warnings.n; k++)
    mhf_warnings_add(&warn, "%s", r->warnings.text[k]);
  if (a.check) {
    if (run_check(cs, &lo, &a, &mc, &err)) {
      code = fail_at_psd(&err, cs);
      goto done;
    }
    for (size_t k = 0; k < mc->warnings.n; k++)
      mhf_warnings_add(&warn, "%s", mc->warnings.text[k]);
  }
  if ((code = write_outputs(a.c.out_dir, cs, r, mc, lo.kind, &warn)))
    goto done;
  print_table(cs, r, mc);
  for (size_t k = 0; k < warn.n; k++)
    fprintf(stderr, "mhf: warning: %s\n", warn.text[k]);
  if (a.plot)
    code = cli_plot_dir(a.c.out_dir);
done:
  mhf_montecarlo_destroy(mc);
  mhf_rvt_destroy(r);
  mhf_linear_destroy(L);
  mhf_case_destroy(cs);
  free(a.c.env_dirs);
  return code;
}
