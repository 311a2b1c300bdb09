/* test_linearization_accuracy.c - accuracy of the linearizations against
 * the nonlinear stepper on the frame of MODEL.md 6.2 (cases/frame6/case1-3)
 * and variants of Case III: braces, actuator lag, passive Coulomb friction
 * (rigid and braced, amplitude iteration), each under the hysteretic,
 * viscous and causal linearizations where they apply.
 *
 * This is a MEASUREMENT, not a check against an exact answer: the
 * equivalent linearization is an approximation, and the numbers here are
 * what docs/linearization.md reports. The bounds checked are regression
 * guards (labelled so): loose envelopes around the measured values, so a
 * change that makes a linearization markedly worse is noticed.
 *
 * By default it runs the shared El Centro record of the cases (Caltech
 * S00E). With MHF_ACCURACY_TABLE=FILE it runs every record of
 * ../shared/data/records and writes the markdown tables to FILE.
 * Skips when the records are absent. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/case.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"
#include "mhf/record.h"
#include "mhf/response.h"
#include "mhf/stepper.h"

typedef struct rec_spec {
  const char *label, *file;
  mhf_record_format format;
  double dt, scale;
  int column;
} rec_spec;

static const rec_spec records[] = {
    {"El Centro 1940 S00E (Caltech; the cases' record)", "elcentro_1940_s00e_caltech_m_s2.txt",
     MHF_RECORD_SINGLE, 0.02, 100.0, 0},
    {"El Centro 1940 NS (Chopra)", "elcentro_1940_ns_chopra.AT2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"El Centro 1940 180 (PEER)", "I-ELC180.AT2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"El Centro 1940 180 (NGA RSN6)", "RSN6_IMPVALL.I_I-ELC180.AT2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"Northridge 1994 Arleta 360", "ARL360.at2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"Loma Prieta 1989 Corralitos 000", "RSN753_LOMAP_CLS000.AT2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"San Fernando 1971 Pacoima 164", "RSN77_SFERN_PUL164.AT2", MHF_RECORD_AT2, 0, 980.665, 0},
    {"Kobe 1995 JMA NS", "kobe_1995_jma_fn_fp_cm_s2.txt", MHF_RECORD_AUTO, 0.005, 1.0, 1},
};

enum { V_PLAIN, V_BRACE, V_BRACE_IGNORED, V_LAG, V_COULOMB, V_COULOMB_BRACE };

typedef struct variant {
  const char *name, *case_file;
  int kind;  /* V_* */
  double p;  /* brace k_b / (mu g), tau, or mu N (coulomb) */
  double kb; /* coulomb: brace stiffness */
  mhf_linearization lin;
  double ratio; /* coulomb: amplitude ratio */
  /* regression guards on the default record (set at the measured value
   * plus ~0.05): |peak ratio - 1| of the roof and of the first damper's
   * deformation, and nrms of the roof */
  double guard_peak, guard_nrms;
} variant;

#define H MHF_LINEARIZATION_HYSTERETIC
#define V MHF_LINEARIZATION_VISCOUS
#define C MHF_LINEARIZATION_CAUSAL

static const variant variants[] = {
    {"Case I (bare frame)", "case1.yaml", V_PLAIN, 0, 0, H, 0, 0.005, 0.005},
    {"Case II, ideal MHF", "case2.yaml", V_PLAIN, 0, 0, H, 0, 0.1, 0.15},
    {"Case II, ideal MHF", "case2.yaml", V_PLAIN, 0, 0, V, 0, 0.1, 0.15},
    {"Case II, ideal MHF", "case2.yaml", V_PLAIN, 0, 0, C, 0, 0.1, 0.15},
    {"Case III, ideal MHF", "case3.yaml", V_PLAIN, 0, 0, H, 0, 0.15, 0.3},
    {"Case III, ideal MHF", "case3.yaml", V_PLAIN, 0, 0, V, 0, 0.15, 0.3},
    {"Case III, ideal MHF", "case3.yaml", V_PLAIN, 0, 0, C, 0, 0.1, 0.3},
    {"Case III, brace k_b = 5 mu g", "case3.yaml", V_BRACE, 5, 0, H, 0, 0.12, 0.35},
    {"Case III, brace k_b = 5 mu g, brace ignored", "case3.yaml", V_BRACE_IGNORED, 5, 0, H, 0, 0.22,
     0.3},
    {"Case III, brace k_b = 1.5 mu g", "case3.yaml", V_BRACE, 1.5, 0, H, 0, 0.3, 0.65},
    {"Case III, brace k_b = 1.5 mu g, brace ignored", "case3.yaml", V_BRACE_IGNORED, 1.5, 0, H, 0,
     0.26, 0.6},
    {"Case III, lag tau = 0.05 s", "case3.yaml", V_LAG, 0.05, 0, H, 0, 0.15, 0.3},
    {"Case III, lag tau = 0.2 s", "case3.yaml", V_LAG, 0.2, 0, H, 0, 0.15, 0.3},
    {"Coulomb mu N = 100 kN, rigid", "case3.yaml", V_COULOMB, 100, 0, H, 0.65, 0.1, 0.55},
    {"Coulomb mu N = 100 kN, rigid", "case3.yaml", V_COULOMB, 100, 0, H, 0.5, 0.16, 0.45},
    {"Coulomb mu N = 100 kN, rigid", "case3.yaml", V_COULOMB, 100, 0, H, 0.8, 0.1, 0.65},
    {"Coulomb mu N = 100 kN, rigid", "case3.yaml", V_COULOMB, 100, 0, V, 0.65, 0.1, 0.55},
    {"Coulomb mu N = 100 kN, brace 500 kN/cm", "case3.yaml", V_COULOMB_BRACE, 100, 500, H, 0.65,
     0.14, 0.56},
    {"SDOF alpha 0.05", "../sdof/alpha_0.05.yaml", V_PLAIN, 0, 0, H, 0, 0.08, 0.1},
    {"SDOF alpha 0.05", "../sdof/alpha_0.05.yaml", V_PLAIN, 0, 0, C, 0, 0.08, 0.1},
    {"SDOF alpha 0.15", "../sdof/alpha_0.15.yaml", V_PLAIN, 0, 0, H, 0, 0.08, 0.2},
    {"SDOF alpha 0.15", "../sdof/alpha_0.15.yaml", V_PLAIN, 0, 0, V, 0, 0.08, 0.2},
    {"SDOF alpha 0.15", "../sdof/alpha_0.15.yaml", V_PLAIN, 0, 0, C, 0, 0.08, 0.2},
    {"SDOF alpha 0.30", "../sdof/alpha_0.30.yaml", V_PLAIN, 0, 0, H, 0, 0.18, 0.3},
    {"SDOF alpha 0.30", "../sdof/alpha_0.30.yaml", V_PLAIN, 0, 0, C, 0, 0.11, 0.3},
    {"SDOF alpha 0.50", "../sdof/alpha_0.50.yaml", V_PLAIN, 0, 0, H, 0, 0.31, 0.45},
    {"SDOF alpha 0.50", "../sdof/alpha_0.50.yaml", V_PLAIN, 0, 0, C, 0, 0.23, 0.4},
};

static const char *lin_name(mhf_linearization k) {
  return k == V ? "viscous" : k == C ? "causal" : "hysteretic";
}

static void nrms(const double *a, const double *b, size_t nt, size_t stride, size_t off,
                 double *out) {
  double sd = 0, sb = 0;
  for (size_t k = 0; k < nt; k++) {
    double x = a[k * stride + off], y = b[k * stride + off];
    sd += (x - y) * (x - y);
    sb += y * y;
  }
  *out = sb > 0 ? sqrt(sd / sb) : 0.0;
}

typedef struct result {
  double roof, drift1, force1, worst_disp, nrms_roof, nrms_force1, precursor;
  int iters, converged;
} result;

static int run_one(const char *case_path, const rec_spec *rs, const char *recdir, const variant *v,
                   result *res) {
  char path[4096];
  mhf_error err;
  const char *dirs[1] = {recdir};
  mhf_case_options co = {dirs, 1};
  mhf_case *cs = NULL;
  if (mhf_case_read(case_path, &co, &cs, &err)) {
    printf("cannot read %s: %s\n", case_path, err.message);
    return -1;
  }
  snprintf(path, sizeof path, "%s/%s", recdir, rs->file);
  mhf_record_options ro = {rs->format, rs->dt, rs->scale, rs->column};
  mhf_record *rec = NULL;
  if (mhf_record_read(path, &ro, &rec, &err)) {
    printf("cannot read %s: %s\n", path, err.message);
    mhf_case_destroy(cs);
    return -1;
  }
  mhf_model *m = cs->model; /* modified in place: the nonlinear model */
  mhf_model *ml = NULL;     /* the model the linearization sees */
  for (size_t j = 0; j < m->nd; j++) {
    mhf_damper *d = &m->dampers[j];
    switch (v->kind) {
    case V_BRACE:
    case V_BRACE_IGNORED:
      d->brace_stiffness = v->p * d->mu * d->gain;
      break;
    case V_LAG:
      d->tau = v->p;
      break;
    case V_COULOMB:
    case V_COULOMB_BRACE:
      d->law = MHF_LAW_COULOMB;
      d->gain = v->p / d->mu;
      d->brace_stiffness = v->kb;
      break;
    }
  }
  ml = mhf_model_copy(m, &err);
  if (v->kind == V_BRACE_IGNORED)
    for (size_t j = 0; j < ml->nd; j++)
      ml->dampers[j].brace_stiffness = 0;
  mhf_linear_options lo = {v->lin, 1, 0, 0};
  mhf_linear *L = mhf_linear_create(ml, &lo, &err);
  mhf_stepper *st = mhf_stepper_create(m, NULL, &err);
  if (!L || !st) {
    printf("plan failed: %s\n", err.message);
    return -1;
  }
  /* duration as `mhf run`: the record plus the decay of the slowest mode
   * of the model without the amplitude-dependent dampers */
  double duration = mhf_default_duration(L, rec);
  mhf_excitation ex = {rec->a, rec->npts, rec->dt};
  mhf_history *hn = NULL, *hl = NULL;
  mhf_stepper_stats ss;
  memset(&ss, 0, sizeof ss);
  int rc = mhf_stepper_run(st, &ex, NULL, NULL, duration, &hn, &ss, &err);
  mhf_response_options rop = {.duration = duration, .pad = -1, .dt = rec->dt};
  mhf_linear_iteration it = {v->ratio, 1e-4, 100, 0.5};
  mhf_linear_iteration_info ii = {0, 1, 0, 0};
  if (!rc)
    rc = mhf_linear_iterate(L, rec, NULL, NULL, &rop, &it, &hl, NULL, &ii, &err);
  if (rc) {
    printf("run failed: %s\n", err.message);
    return -1;
  }
  size_t n = m->n, nd = m->nd, nt = hl->nt < hn->nt ? hl->nt : hn->nt;
  double *pk = calloc(4 * (n + nd), sizeof(double));
  double *dl = pk, *al = dl + n, *ddl = al + n, *fl = ddl + nd;
  double *dn = fl + nd, *an = dn + n, *ddn = an + n, *fn = ddn + nd;
  mhf_history_peaks(hl, dl, al, ddl, fl);
  mhf_history_peaks(hn, dn, an, ddn, fn);
  res->roof = dl[n - 1] / dn[n - 1];
  res->drift1 = ddl[0] / ddn[0];
  res->force1 = fn[0] > 0 ? fl[0] / fn[0] : NAN;
  res->worst_disp = 1.0;
  for (size_t i = 0; i < n; i++)
    if (fabs(dl[i] / dn[i] - 1) > fabs(res->worst_disp - 1))
      res->worst_disp = dl[i] / dn[i];
  nrms(hl->y, hn->y, nt, n, n - 1, &res->nrms_roof);
  if (fn[0] > 0)
    nrms(hl->f, hn->f, nt, nd, 0, &res->nrms_force1);
  else
    res->nrms_force1 = NAN;
  res->iters = ii.iterations;
  res->converged = ii.converged;
  res->precursor = NAN;
  if (v->lin != V) {
    mhf_response_options pop = {.duration = duration, .pad = -1, .dt = rec->dt};
    double fr;
    if (mhf_linear_precursor(L, rec, &pop, 0, &fr, NULL, &err) == MHF_OK)
      res->precursor = fr;
  }
  free(pk);
  mhf_history_destroy(hl);
  mhf_history_destroy(hn);
  mhf_stepper_destroy(st);
  mhf_linear_destroy(L);
  mhf_model_destroy(ml);
  mhf_record_destroy(rec);
  mhf_case_destroy(cs);
  return 0;
}

static void fmt(char *b, size_t n, double v, const char *f) {
  if (isnan(v))
    snprintf(b, n, "-");
  else
    snprintf(b, n, f, v);
}

int main(void) {
  const char *recdir = mhf_test_records_dir();
  if (!recdir)
    mhf_test_skip("../shared/data/records is absent");
  const char *table = getenv("MHF_ACCURACY_TABLE");
  size_t nrec = table ? sizeof records / sizeof *records : 1;
  FILE *out = table ? fopen(table, "w") : stdout;
  if (!out) {
    printf("cannot write %s\n", table);
    return 1;
  }
  size_t nv = sizeof variants / sizeof *variants;
  for (size_t r = 0; r < nrec; r++) {
    fprintf(out, "\n#### %s\n\n", records[r].label);
    fprintf(out,
            "| model | linearization | roof peak | first damper deformation peak | first "
            "damper force peak | worst floor peak | nrms roof | nrms first damper force | "
            "precursor |\n");
    fprintf(out, "|---|---|---|---|---|---|---|---|---|\n");
    for (size_t k = 0; k < nv; k++) {
      const variant *v = &variants[k];
      char cpath[4096], lname[64];
      snprintf(cpath, sizeof cpath, "%s/cases/frame6/%s", MHF_TEST_SOURCE_DIR, v->case_file);
      result res;
      if (run_one(cpath, &records[r], recdir, v, &res)) {
        check_true("run", 0);
        continue;
      }
      if (v->kind == V_COULOMB || v->kind == V_COULOMB_BRACE)
        snprintf(lname, sizeof lname, "%s, ratio %.2g (%d it.%s)", lin_name(v->lin), v->ratio,
                 res.iters, res.converged ? "" : ", NOT converged");
      else
        snprintf(lname, sizeof lname, "%s", lin_name(v->lin));
      char b[7][32];
      fmt(b[0], 32, res.roof, "%.3f");
      fmt(b[1], 32, res.drift1, "%.3f");
      fmt(b[2], 32, res.force1, "%.3f");
      fmt(b[3], 32, res.worst_disp, "%.3f");
      fmt(b[4], 32, res.nrms_roof, "%.3f");
      fmt(b[5], 32, res.nrms_force1, "%.3f");
      fmt(b[6], 32, res.precursor, "%.2g");
      fprintf(out, "| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", v->name, lname, b[0], b[1],
              b[2], b[3], b[4], b[5], b[6]);
      fflush(out);
      if (r == 0) {
        char what[256];
        snprintf(what, sizeof what,
                 "regression guard, %s, %s: |y6 peak ratio - 1| = %.3g and |s1a deformation "
                 "ratio - 1| = %.3g within %.2g",
                 v->name, lname, fabs(res.roof - 1), fabs(res.drift1 - 1), v->guard_peak);
        check_true(what,
                   fabs(res.roof - 1) <= v->guard_peak && fabs(res.drift1 - 1) <= v->guard_peak);
        snprintf(what, sizeof what, "regression guard, %s, %s: nrms y6", v->name, lname);
        check_le(what, res.nrms_roof, v->guard_nrms);
        if (v->kind == V_COULOMB || v->kind == V_COULOMB_BRACE)
          check_true("amplitude iteration converged", res.converged);
        if (v->lin == C) {
          snprintf(what, sizeof what, "%s: the causal linearization has no precursor", v->name);
          check_le(what, res.precursor, 1e-6);
        }
      }
    }
  }
  if (table)
    fclose(out);
  return mhf_test_summary();
}
