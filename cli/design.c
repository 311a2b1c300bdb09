/* design.c - `mhf design`: the factor on the MHF gains that meets a
 * target (docs/design.md): design.json, design.yaml (the case with the
 * designed gains, for `mhf run`), and with --sweep the trade-off curves
 * design_sweep.csv (and their pictures with --plot). */
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/design.h"
#include "plot.h"
#include "tool.h"

static const char *design_help =
    "usage: mhf design CASE --target KEY=VALUE [--records DIR]... [--suite SUITE]\n"
    "                  [--distribution as-given|uniform|stiffness] [--method linear|nonlinear]\n"
    "                  [--storey-heights H1,H2,...] [--sweep FROM:TO:COUNT] [-o DIR] [--plot]\n"
    "\n"
    "The smallest factor lambda >= 0 on the gains of the case's MHF dampers that meets the\n"
    "target, on the equivalent linear estimate (bracketed root search) or refined on the\n"
    "nonlinear stepper (within 0.5 %). Writes design.json and design.yaml (the case with\n"
    "the designed gains, ready for mhf run). An unreachable target: design.json with\n"
    "\"feasible\": false and what can be reached, exit 1.\n"
    "\n"
    "  --target KEY=VALUE  y<k> (peak displacement of DOF k), drift (largest peak\n"
    "                      interstorey drift ratio), a<k> (peak absolute acceleration),\n"
    "                      base_shear, zeta<r> (equivalent viscous ratio of mode r)\n"
    "  --distribution D    the shape of the gains: as-given (default), uniform, stiffness\n"
    "                      (g_i proportional to L_i K L_i^T: the same alpha per storey)\n"
    "  --method M          linear (default) or nonlinear\n"
    "  --storey-heights H  n heights, for drift (storey k between DOFs k-1 and k)\n"
    "  --sweep F:T:N       also write design_sweep.csv: N factors from F to T, both methods\n"
    "  -o, --output DIR    output folder (default out/<case file stem>_design)\n"
    "  --records DIR       a folder to look for records in (repeatable; then MHF_RECORDS)\n"
    "  --suite SUITE       the records of a suite file (mhf suite): the target applies to\n"
    "                      the median over its records at intensity 1 (else its first);\n"
    "                      drift takes the suite's criteria.storey_heights\n"
    "  --plot              draw the sweep's curves (PNG and SVG)\n";

static const char *dist_name[] = {"as-given", "uniform", "stiffness"};

static int parse_list(const char *v, double *out, size_t n, size_t *got) {
  size_t k = 0;
  const char *p = v;
  while (*p) {
    if (k >= n)
      return -1;
    size_t used = 0;
    if (mhf__parse_double(p, &out[k], &used) != 0 || used == 0 || !isfinite(out[k]) ||
        !(out[k] > 0))
      return -1;
    p += used;
    k++;
    if (*p == ',')
      p++;
    else if (*p)
      return -1;
  }
  *got = k;
  return 0;
}

typedef struct sweep {
  double from, to;
  long count;
} sweep;

/* design_sweep.csv: scale,method,y1..yn,a1..an,d_<name>...,f_<name>...,base_shear[,drift1..] */
static int write_sweep(FILE *fp, const mhf_design_problem *p, const sweep *sw, double *curves,
                       mhf_error *err) {
  const mhf_model *m = p->cs->model;
  size_t n = m->n, nd = m->nd;
  fputs("scale,method", fp);
  for (size_t i = 0; i < n; i++)
    fprintf(fp, ",y%zu", i + 1);
  for (size_t i = 0; i < n; i++)
    fprintf(fp, ",a%zu", i + 1);
  for (size_t j = 0; j < nd; j++)
    fprintf(fp, ",d_%s", m->dampers[j].name);
  for (size_t j = 0; j < nd; j++)
    fprintf(fp, ",f_%s", m->dampers[j].name);
  fputs(",base_shear", fp);
  for (size_t i = 0; p->storey_heights && i < n; i++)
    fprintf(fp, ",drift%zu", i + 1);
  fputc('\n', fp);
  mhf_design_response *r = mhf_design_response_create(n, nd, err);
  if (!r)
    return err->code;
  int rc = MHF_OK;
  for (long k = 0; k < sw->count && !rc; k++) {
    double s = sw->count == 1
                   ? sw->from
                   : sw->from + (sw->to - sw->from) * (double)k / (double)(sw->count - 1);
    for (int meth = 0; meth < 2 && !rc; meth++) {
      if ((rc = mhf_design_evaluate(p, s, meth ? MHF_DESIGN_NONLINEAR : MHF_DESIGN_LINEAR, r, err)))
        break;
      mhf__put_double(fp, s);
      fputs(meth ? ",nonlinear" : ",linear", fp);
      const double *cols[4] = {r->y, r->a, r->d, r->f};
      size_t len[4] = {n, n, nd, nd};
      for (int c = 0; c < 4; c++)
        for (size_t i = 0; i < len[c]; i++) {
          fputc(',', fp);
          mhf__put_double(fp, cols[c][i]);
        }
      fputc(',', fp);
      mhf__put_double(fp, r->base_shear);
      double dmax = 0.0, fmaxv = 0.0;
      for (size_t i = 0; p->storey_heights && i < n; i++) {
        fputc(',', fp);
        mhf__put_double(fp, r->drift[i]);
        dmax = fmax(dmax, r->drift[i]);
      }
      fputc('\n', fp);
      for (size_t j = 0; j < nd; j++)
        fmaxv = fmax(fmaxv, r->f[j]);
      /* curves: per method, per k: drift (or top y), top a, base shear, max force */
      double *cv = curves + ((size_t)meth * (size_t)sw->count + (size_t)k) * 4;
      cv[0] = p->storey_heights ? dmax : r->y[n - 1];
      cv[1] = r->a[n - 1];
      cv[2] = r->base_shear;
      cv[3] = fmaxv;
    }
  }
  mhf_design_response_destroy(r);
  return rc;
}

static int draw_sweep(const char *dir, const mhf_design_problem *p, const sweep *sw,
                      const double *curves) {
  size_t cnt = (size_t)sw->count, n = p->cs->model->n;
  double *x = malloc(cnt * sizeof(double)), *y = malloc(8 * cnt * sizeof(double));
  if (!x || !y) {
    free(x), free(y);
    return 1;
  }
  for (size_t k = 0; k < cnt; k++)
    x[k] = cnt == 1 ? sw->from : sw->from + (sw->to - sw->from) * (double)k / (double)(cnt - 1);
  const mhf_case *cs = p->cs;
  char ylab[4][160];
  if (p->storey_heights)
    snprintf(ylab[0], sizeof ylab[0], "largest peak interstorey drift ratio");
  else
    snprintf(ylab[0], sizeof ylab[0], "peak displacement y%zu (%s)", n, cs->unit_length);
  snprintf(ylab[1], sizeof ylab[1], "peak absolute acceleration a%zu (%s/%s^2)", n, cs->unit_length,
           cs->unit_time);
  snprintf(ylab[2], sizeof ylab[2], "peak base shear (%s)", cs->unit_force);
  snprintf(ylab[3], sizeof ylab[3], "largest peak damper force (%s)", cs->unit_force);
  static const char *const base[] = {"design_drift", "design_acceleration", "design_base_shear",
                                     "design_force"};
  int code = 0;
  for (int c = 0; c < 4; c++) {
    plot_series s[2];
    for (int m = 0; m < 2; m++) {
      double *yy = y + ((size_t)c * 2 + (size_t)m) * cnt;
      for (size_t k = 0; k < cnt; k++)
        yy[k] = curves[((size_t)m * cnt + k) * 4 + (size_t)c];
      s[m] = (plot_series){x,
                           yy,
                           cnt,
                           m ? "nonlinear" : "linear",
                           plot_series_color(m),
                           m ? PLOT_POINTS : PLOT_LINE};
    }
    char path[4200], title[320];
    snprintf(path, sizeof path, "%s/%s", dir, base[c]);
    snprintf(title, sizeof title, "%s: trade-off against the gain factor", cs->name);
    plot_chart ch = {title, "gain factor lambda", ylab[c], 0, 0, 0};
    if (plot_chart_write(path, &ch, s, 2))
      code = 1;
  }
  free(x), free(y);
  return code;
}

static void write_json(FILE *js, const mhf_design_problem *p, const mhf_design_result *res,
                       int method, int dist, const double *gains, const mhf_suite *su,
                       double intensity) {
  const mhf_model *m = p->cs->model;
  fputs("{\n  \"target\": {\"key\": ", js);
  cli_json_str(js, p->target.name);
  cli_json_field(js, ", \"value\": ", p->target.value);
  fputs("},\n  \"method\": ", js);
  cli_json_str(js, method == MHF_DESIGN_NONLINEAR ? "nonlinear" : "linear");
  fputs(",\n  \"distribution\": ", js);
  cli_json_str(js, dist_name[dist]);
  cli_json_field(js, ",\n  \"scale\": ", res->scale);
  fputs(",\n  \"gains\": {", js);
  int first = 1;
  for (size_t j = 0; j < m->nd; j++) {
    if (!(p->shape[j] > 0))
      continue;
    fputs(first ? "" : ", ", js);
    first = 0;
    cli_json_str(js, m->dampers[j].name);
    fputs(": ", js);
    cli_json_num(js, gains[j]);
  }
  cli_json_field(js, "},\n  \"achieved\": {\"linear\": ", res->achieved_linear);
  cli_json_field(js, ", \"nonlinear\": ", res->achieved_nonlinear);
  fprintf(js, "},\n  \"feasible\": %s", res->feasible ? "true" : "false");
  cli_json_field(js, ",\n  \"reachable\": [", res->reachable[0]);
  cli_json_field(js, ", ", res->reachable[1]);
  fprintf(js, "],\n  \"evaluations\": %d", res->evaluations);
  if (su) {
    fputs(",\n  \"suite\": {\"path\": ", js);
    cli_json_str(js, su->path);
    fputs(", \"name\": ", js);
    cli_json_str(js, su->name);
    cli_json_field(js, ", \"intensity\": ", intensity);
    fputs(", \"statistic\": \"median\", \"records\": [", js);
    for (size_t k = 0; k < su->nrecords; k++) {
      fputs(k ? ", " : "", js);
      cli_json_str(js, su->records[k].name);
    }
    fputs("]}", js);
  }
  fputs("\n}\n", js);
}

typedef struct design_args {
  cli_common c;
  const char *target, *heights, *suite;
  int dist, method, plot, has_sweep;
  sweep sw;
} design_args;

static int parse_args(design_args *d, int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *opts[] = {"--target",         "--distribution", "--method",
                          "--storey-heights", "--sweep",        "--suite"};
    int which = -1;
    const char *v = NULL;
    for (int k = 0; k < 6; k++) {
      size_t l = strlen(opts[k]);
      if (strncmp(a, opts[k], l) == 0 && (a[l] == '\0' || a[l] == '=')) {
        which = k;
        v = a[l] == '=' ? a + l + 1 : (++i < argc ? argv[i] : NULL);
        if (!v || !*v)
          return cli_usage_error("design: %s needs a value (mhf design --help)", opts[k]);
        break;
      }
    }
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(design_help, stdout);
      return -1;
    } else if (strcmp(a, "--plot") == 0) {
      d->plot = 1;
    } else if (which == 0) {
      d->target = v;
    } else if (which == 1) {
      int k = 0;
      while (k < 3 && strcmp(v, dist_name[k]) != 0)
        k++;
      if (k == 3)
        return cli_usage_error("design: --distribution is as-given, uniform or stiffness, not '%s'",
                               v);
      d->dist = k;
    } else if (which == 2) {
      if (strcmp(v, "linear") == 0)
        d->method = MHF_DESIGN_LINEAR;
      else if (strcmp(v, "nonlinear") == 0)
        d->method = MHF_DESIGN_NONLINEAR;
      else
        return cli_usage_error("design: --method is linear or nonlinear, not '%s'", v);
    } else if (which == 3) {
      d->heights = v;
    } else if (which == 4) {
      char *e1 = NULL, *e2 = NULL, *e3 = NULL;
      d->sw.from = strtod(v, &e1);
      d->sw.to = *e1 == ':' ? strtod(e1 + 1, &e2) : NAN;
      d->sw.count = e2 && *e2 == ':' ? strtol(e2 + 1, &e3, 10) : 0;
      if (!e3 || *e3 || !isfinite(d->sw.from) || !isfinite(d->sw.to) || d->sw.from < 0 ||
          d->sw.to < d->sw.from || d->sw.count < 1 || d->sw.count > 10000 ||
          (d->sw.count > 1 && !(d->sw.to > d->sw.from)))
        return cli_usage_error(
            "design: --sweep needs FROM:TO:COUNT (0 <= FROM < TO, COUNT 1 to "
            "10000), not '%s'",
            v);
      d->has_sweep = 1;
    } else if (which == 5) {
      d->suite = v;
    } else {
      int rc = cli_common_arg(&d->c, "design", 1, argc, argv, &i);
      if (rc)
        return rc;
    }
  }
  if (cli_common_need_case(&d->c, "design"))
    return 2;
  if (!d->target)
    return cli_usage_error("design: --target KEY=VALUE is required (mhf design --help)");
  return 0;
}

/* The intensity a suite design is made at: 1 when the suite lists it
 * (the records as scaled: what mhf run of each gives), else its first. */
static size_t design_intensity(const mhf_suite *su) {
  for (size_t i = 0; i < su->nintensities; i++)
    if (su->intensities[i] == 1.0)
      return i;
  return 0;
}

/* --suite: the suite checked against the case, its storey heights (when
 * --storey-heights is not given), duration and records loaded at the
 * design's intensity into p. A record that cannot be loaded is an error
 * (its FILE:LINE:COL): a median without it would not be the suite's. */
static int suite_setup(design_args *d, const mhf_suite *su, const mhf_case *cs,
                       mhf_design_problem *p, double *heights, mhf_record ***recs) {
  mhf_error err;
  mhf_error_clear(&err);
  if (mhf_suite_check(su, cs, &err))
    return cli_fail(&err);
  if (!d->heights && su->storey_heights) {
    memcpy(heights, su->storey_heights, cs->model->n * sizeof(double));
    p->storey_heights = heights;
  }
  if (!(*recs = calloc(su->nrecords + 1, sizeof **recs))) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    return cli_fail(&err);
  }
  double x = su->intensities[design_intensity(su)];
  for (size_t k = 0; k < su->nrecords; k++)
    if (mhf_suite_record_load(su, k, x, d->c.record_dirs, d->c.nrecord_dirs, &(*recs)[k], &err))
      return cli_fail(&err);
  p->records = (const mhf_record *const *)*recs;
  p->nrecords = su->nrecords;
  p->duration = su->duration;
  return 0;
}

/* design.yaml: the case's text with the designed gains and the record's
 * absolute path (the output folder is elsewhere) */
static int write_yaml(FILE *fp, const mhf_case *cs, const mhf_design_problem *p,
                      const double *gains, mhf_error *err) {
  char *text = NULL, *out = NULL;
  size_t len = 0, olen = 0;
  int rc = mhf__read_file(cs->path, 64u << 20, &text, &len, err);
  if (rc)
    return rc;
  char abs[PATH_MAX];
  const char *rp = NULL;
  if (cs->excitation == MHF_EXCITATION_GROUND && cs->record && realpath(cs->record->path, abs))
    rp = abs;
  rc = mhf_design_case_text(cs->path, text, len, cs->model, p->shape, gains, rp, &out, &olen, err);
  free(text);
  if (rc)
    return rc;
  fwrite(out, 1, olen, fp);
  free(out);
  return MHF_OK;
}

/* the renames as one step: a signal waits until the set is complete */
static int commit_files(mhf__afile *files, int nf) {
  mhf_error err;
  mhf_error_clear(&err);
  return cli_commit_files(files, (size_t)nf, &err) ? cli_fail(&err) : 0;
}

int cmd_design(int argc, char **argv) {
  design_args d;
  memset(&d, 0, sizeof d);
  d.method = MHF_DESIGN_LINEAR;
  int code = parse_args(&d, argc, argv);
  if (code)
    return code < 0 ? 0 : code;
  mhf_case *cs = NULL;
  mhf_suite *su = NULL;
  mhf_record **recs = NULL;
  if (d.suite) {
    mhf_error e0;
    mhf_error_clear(&e0);
    if (mhf_suite_read(d.suite, &su, &e0))
      return cli_fail(&e0);
    d.c.skip_record = 1; /* the suite's records replace the case's */
  }
  if ((code = cli_read_case(&d.c, &cs))) {
    mhf_suite_destroy(su);
    free(d.c.env_dirs);
    return code;
  }
  size_t n = cs->model->n, nd = cs->model->nd;
  mhf_error err;
  mhf_error_clear(&err);
  double *shape = calloc(nd + 1, sizeof(double)), *gains = calloc(nd + 1, sizeof(double));
  double *heights = calloc(n, sizeof(double)), *curves = NULL;
  mhf__afile files[3];
  memset(files, 0, sizeof files);
  mhf_design_problem p;
  memset(&p, 0, sizeof p);
  mhf_design_result res;
  memset(&res, 0, sizeof res);
  char outbuf[4096];
  if (!shape || !gains || !heights) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    code = cli_fail(&err);
    goto done;
  }
  if (mhf_design_target_parse(d.target, n, &p.target, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  if (su && (code = suite_setup(&d, su, cs, &p, heights, &recs)))
    goto done;
  if (p.target.key == MHF_TARGET_DRIFT && !d.heights && !p.storey_heights) {
    code = cli_usage_error(
        "design: --target drift needs the storey heights (--storey-heights "
        "H1,H2,...)");
    goto done;
  }
  if (d.heights) {
    size_t got = 0;
    if (parse_list(d.heights, heights, n, &got) || got != n) {
      code = cli_usage_error(
          "design: --storey-heights needs %zu heights > 0, comma-separated "
          "(one per storey), not '%s'",
          n, d.heights);
      goto done;
    }
    p.storey_heights = heights;
  }
  if (mhf_design_shape(cs->model, (mhf_distribution)d.dist, shape, &err)) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err.message);
    mhf_error_set(&err, err.code, cs->path, cs->line_dampers > 0 ? cs->line_dampers : 1, 1, "%s",
                  msg);
    code = cli_fail(&err);
    goto done;
  }
  p.cs = cs;
  p.shape = shape;
  if (mhf_design_solve(&p, d.method, &res, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  for (size_t j = 0; j < nd; j++)
    gains[j] = shape[j] > 0 ? res.scale * shape[j] : cs->model->dampers[j].gain;
  if (d.has_sweep && !(curves = calloc(8 * (size_t)d.sw.count, sizeof(double)))) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    code = cli_fail(&err);
    goto done;
  }

  if (!d.c.out_dir) {
    cli_default_out(d.c.case_path, outbuf, sizeof outbuf);
    strncat(outbuf, "_design", sizeof outbuf - strlen(outbuf) - 1);
    d.c.out_dir = outbuf;
  }
  if ((code = cli_make_dir(d.c.out_dir)))
    goto done;
  static const char *const names[] = {"design.json", "design.yaml", "design_sweep.csv"};
  int want[3] = {1, res.feasible, d.has_sweep};
  char path[3][4200];
  for (int k = 0; k < 3; k++) {
    snprintf(path[k], sizeof path[k], "%s/%s", d.c.out_dir, names[k]);
    if (!want[k])
      continue;
    if (cli_is_input(cs, path[k])) {
      code = cli_usage_error("%s: refusing to overwrite an input file", path[k]);
      goto done;
    }
    if (mhf__atomic_open(&files[k], path[k], &err)) {
      code = cli_fail(&err);
      goto done;
    }
  }
  write_json(files[0].fp, &p, &res, d.method, d.dist, gains, su,
             su ? su->intensities[design_intensity(su)] : 1.0);
  if ((res.feasible && write_yaml(files[1].fp, cs, &p, gains, &err)) ||
      (d.has_sweep && write_sweep(files[2].fp, &p, &d.sw, curves, &err))) {
    code = cli_fail(&err);
    goto done;
  }
  if ((code = commit_files(files, 3)))
    goto done;

  if (su)
    printf("%s: suite %s, the median of %zu records at intensity %g\n", cs->name, su->name,
           su->nrecords, su->intensities[design_intensity(su)]);
  printf("%s: target %s = %.6g, %s design, %s gains, %d responses\n", cs->name, p.target.name,
         p.target.value, d.method == MHF_DESIGN_NONLINEAR ? "nonlinear" : "linear",
         dist_name[d.dist], res.evaluations);
  if (!res.monotone)
    printf(
        "note: %s is not monotone in the gain factor; the smallest factor that meets the "
        "target is given\n",
        p.target.name);
  if (res.met_at_zero)
    printf("note: the target is met without the dampers (factor 0)\n");
  if (res.feasible)
    printf("factor %.9g (lock at %.6g): %s linear %.6g, nonlinear %.6g\n", res.scale,
           res.lock_scale, p.target.name, res.achieved_linear, res.achieved_nonlinear);
  for (size_t k = 0; res.feasible && k < res.warnings.n; k++)
    fprintf(stderr, "mhf: warning: %s\n", res.warnings.text[k]);
  printf("wrote %s\n", d.c.out_dir);
  if (d.plot && d.has_sweep && draw_sweep(d.c.out_dir, &p, &d.sw, curves))
    code = 1;
  int inside = p.target.value >= res.reachable[0] && p.target.value <= res.reachable[1];
  if (!res.feasible && inside) {
    fprintf(stderr,
            "mhf: design: %s = %g is not met within 0.5 %%: the response jumps across it (%s goes "
            "from %.6g to %.6g over factors 0 to %.6g; the closest, factor %.6g, gives %.6g)\n",
            p.target.name, p.target.value, p.target.name, res.reachable[0], res.reachable[1],
            res.lock_scale, res.scale,
            d.method == MHF_DESIGN_NONLINEAR ? res.achieved_nonlinear : res.achieved_linear);
    code = 1;
  } else if (!res.feasible) {
    fprintf(stderr,
            "mhf: design: %s = %g cannot be reached: %s goes from %.6g to %.6g over factors 0 "
            "to %.6g (every damper locked)\n",
            p.target.name, p.target.value, p.target.name, res.reachable[0], res.reachable[1],
            res.lock_scale);
    code = 1;
  }
done:
  for (int k = 0; k < 3; k++)
    mhf__atomic_abort(&files[k]);
  free(shape);
  free(gains);
  free(heights);
  free(curves);
  for (size_t k = 0; recs && k < su->nrecords; k++)
    mhf_record_destroy(recs[k]);
  free(recs);
  mhf_suite_destroy(su);
  mhf_case_destroy(cs);
  free(d.c.env_dirs);
  return code;
}
