/* bench_nonlinear.c - benchmarks of the nonlinear time-stepper (run by
 * bench/nonlinear.sh; lines "name,value,unit" on stdout, notes on stderr).
 *
 *  1. The six-storey frame, Case III (cases/frame6/case3.yaml, El Centro):
 *     60 s of response at dt = 0.001 s (60000 steps), plan + run + destroy
 *     of the stepper, CPU time of the process (so spinning BLAS threads
 *     count), median of the repeats after a warm-up. Self-checks: energy
 *     balance, and agreement with a run at dt / 10 (the stepper is second
 *     order, so that run is 100 times closer to the exact solution of the
 *     same model: it is the reference the SciPy peer is compared with too).
 *  2. n = 200 synthetic shear building, MHF dampers in every storey: full
 *     and reduced stepper (time, basis size, error of the reduced model
 *     against the full one). With a damper in every storey the static
 *     vectors span everything, so the reduced model is the full model in
 *     other coordinates (the check: error at rounding level).
 *  3. The same building with dampers in 7 storeys (the case the reduced
 *     option is for): full and reduced, error and speed-up.
 *
 * Usage: bench_nonlinear [--quick] --case FILE --records DIR [--dump FILE]
 *        [--only-frame6 | --no-n200]
 * --only-frame6 prints only the frame's time lines, CPU and wall (for a
 * second run with other BLAS threads); --no-n200 skips sections 2 and 3.
 * --dump writes the frame histories (mhf at dt/10 and at dt) for the SciPy
 * peer (bench/peer_scipy.py). Exit status 1 if a self-check failed.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "mhf/case.h"
#include "mhf/modal.h"
#include "mhf/stepper.h"

#define PI 3.14159265358979323846

static int g_failed = 0;

static double cpu_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
static double wall_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}
static int cmpd(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}
static double median(double *x, size_t n) {
  qsort(x, n, sizeof *x, cmpd);
  return n % 2 ? x[n / 2] : 0.5 * (x[n / 2 - 1] + x[n / 2]);
}

static void line(const char *name, double v, const char *unit) {
  printf("%s,%.6g,%s\n", name, v, unit);
  fflush(stdout);
}

static void check(int ok, const char *fmt, double a, double b) {
  if (!ok) {
    fprintf(stderr, "SELF-CHECK FAILED: ");
    fprintf(stderr, fmt, a, b);
    fprintf(stderr, "\n");
    g_failed = 1;
  }
}

static void die(const char *what, const mhf_error *e) {
  fprintf(stderr, "bench_nonlinear: %s: %s\n", what, e->message);
  exit(2);
}

/* One plan + run + destroy; times in seconds. */
typedef struct result {
  mhf_history *h;
  mhf_stepper_stats st;
  mhf_stepper_basis_info bi;
  double cpu, wall;
} result;

static void run_once(const mhf_model *m, const mhf_stepper_options *o, const mhf_excitation *ex,
                     double dur, result *r) {
  mhf_error e;
  double c0 = cpu_now(), w0 = wall_now();
  mhf_stepper *s = mhf_stepper_create(m, o, &e);
  if (!s)
    die("create", &e);
  memset(&r->st, 0, sizeof r->st);
  if (mhf_stepper_run(s, ex, NULL, NULL, dur, &r->h, &r->st, &e))
    die("run", &e);
  r->cpu = cpu_now() - c0;
  r->wall = wall_now() - w0;
  if (mhf_stepper_basis(s, ex, &r->bi, &e))
    die("basis", &e);
  mhf_stepper_destroy(s);
}

/* Warm-up, then `reps` timed runs; medians in *cpu, *wall (s); the last
 * run's result stays in *r (its history is the caller's). */
static void timed(const mhf_model *m, const mhf_stepper_options *o, const mhf_excitation *ex,
                  double dur, int reps, result *r, double *cpu, double *wall) {
  double c[64], w[64];
  if (reps > 64)
    reps = 64;
  run_once(m, o, ex, dur, r); /* warm-up */
  for (int k = 0; k < reps; k++) {
    mhf_history_destroy(r->h);
    run_once(m, o, ex, dur, r);
    c[k] = r->cpu;
    w[k] = r->wall;
  }
  *cpu = median(c, (size_t)reps);
  *wall = median(w, (size_t)reps);
}

/* max_t |a_j - b_j| / max_t |b_j| for column j of an nt x stride array */
static double hist_err(const double *a, const double *b, size_t nt, size_t stride, size_t j) {
  double d = 0, s = 0;
  for (size_t k = 0; k < nt; k++) {
    double x = a[k * stride + j], y = b[k * stride + j];
    if (!(fabs(x - y) <= d))
      d = fabs(x - y);
    if (fabs(y) > s)
      s = fabs(y);
  }
  return s > 0 ? d / s : d;
}

/* max over dampers of |peak_a - peak_b| / peak_b (deformation) */
static double peak_err(const mhf_history *a, const mhf_history *b) {
  size_t nd = a->nd;
  double *pa = malloc(2 * nd * sizeof(double)), *pb = pa + nd, w = 0;
  mhf_history_peaks(a, NULL, NULL, pa, NULL);
  mhf_history_peaks(b, NULL, NULL, pb, NULL);
  for (size_t j = 0; j < nd; j++) {
    double e = pb[j] > 0 ? fabs(pa[j] - pb[j]) / pb[j] : fabs(pa[j]);
    if (!(e <= w))
      w = e;
  }
  free(pa);
  return w;
}

/* ---------------------------------------------------------------------- */

static void bench_frame6(const char *case_path, const char *records, const char *dump, int quick,
                         int only) {
  mhf_case_options co = {&records, 1};
  mhf_case *cs;
  mhf_error e;
  if (mhf_case_read(case_path, &co, &cs, &e))
    die("case", &e);
  const mhf_model *m = cs->model;
  mhf_excitation ex = {cs->record->a, cs->record->npts, cs->record->dt};
  const double dur = 60.0, dt = 0.001;
  int reps = quick ? 7 : 15;
  mhf_stepper_options o = {.dt = dt};
  result r;
  double cpu, wall;
  timed(m, &o, &ex, dur, reps, &r, &cpu, &wall);
  double steps = (double)r.st.steps;
  check(r.st.steps == 60000, "frame6: %g steps, want %g", steps, 60000.0);
  if (only) {
    line("nonlinear_frame6_60s_ms", 1e3 * cpu, "ms");
    line("nonlinear_frame6_60s_wall_ms", 1e3 * wall, "ms");
    mhf_history_destroy(r.h);
    mhf_case_destroy(cs);
    return;
  }
  line("nonlinear_frame6_60s_ms", 1e3 * cpu, "ms");
  line("nonlinear_frame6_60s_wall_ms", 1e3 * wall, "ms");
  line("nonlinear_frame6_steps_per_s", steps / cpu, "steps/s");
  line("nonlinear_frame6_ns_per_step", 1e9 * cpu / steps, "ns");
  line("nonlinear_frame6_energy_balance", r.st.energy_balance_error, "1");
  /* energy balance at h = 0.001: 1.6e-5 measured (docs/stepper.md 6); 1e-4
   * leaves room for other records' strong phases but not for a broken step */
  check(r.st.energy_balance_error <= 1e-4, "frame6 energy balance %g > %g",
        r.st.energy_balance_error, 1e-4);

  /* reference: dt / 10 (second order: 100 times smaller error) */
  mhf_stepper_options of = {.dt = dt / 10};
  result rf;
  run_once(m, &of, &ex, dur, &rf);
  size_t n = m->n;
  double eroof = hist_err(r.h->y, rf.h->y, r.h->nt, n, n - 1);
  double epk = peak_err(r.h, rf.h);
  line("nonlinear_frame6_err_roof", eroof, "1");
  line("nonlinear_frame6_err_peak_deformation", epk, "1");
  /* measured 1.5e-4 (roof history) at h = 0.001; 2e-3 is what the
   * trapezoidal period error (w h)^2/12 of the first mode accumulates to
   * over 60 s (w1 ~ 6 rad/s: 3e-6 per radian, 360 radians ~ 1e-3) */
  check(eroof <= 2e-3, "frame6 roof history vs dt/10: %g > %g", eroof, 2e-3);

  /* automatic step (T_min / 100 of the frame): what a user gets by default */
  mhf_stepper_options oa = {0};
  result ra;
  double cpua, walla;
  timed(m, &oa, &ex, dur, reps, &ra, &cpua, &walla);
  line("nonlinear_frame6_auto_dt", ra.st.dt_step, "s");
  line("nonlinear_frame6_auto_60s_ms", 1e3 * cpua, "ms");
  line("nonlinear_frame6_auto_err_roof", hist_err(ra.h->y, rf.h->y, ra.h->nt, n, n - 1), "1");

  if (dump) {
    FILE *f = fopen(dump, "w");
    if (!f) {
      fprintf(stderr, "bench_nonlinear: cannot write %s\n", dump);
      exit(2);
    }
    fprintf(f,
            "# mhf frame6 case3, El Centro, outputs every %g s: t, y1..y6 at dt=%g (ref), "
            "y1..y6 at dt=%g; cpu_ms=%.6g\n",
            r.h->dt, dt / 10, dt, 1e3 * cpu);
    for (size_t k = 0; k < r.h->nt; k++) {
      fprintf(f, "%.6f", (double)k * r.h->dt);
      for (size_t i = 0; i < n; i++)
        fprintf(f, ",%.17g", rf.h->y[k * n + i]);
      for (size_t i = 0; i < n; i++)
        fprintf(f, ",%.17g", r.h->y[k * n + i]);
      fprintf(f, "\n");
    }
    fclose(f);
  }
  mhf_history_destroy(ra.h);
  mhf_history_destroy(rf.h);
  mhf_history_destroy(r.h);
  mhf_case_destroy(cs);
}

/* ---------------------------------------------------------------------- */
/* synthetic shear building                                                */

/* n storeys, floor mass 2.5, storey stiffness tapering linearly from k to
 * k/2 (k set so that a uniform chain would have period T1), modal damping
 * 2 %, MHF dampers (mu 0.2, brace cosine 0.8, mu g c^2 = 0.1 of the storey
 * stiffness) in the storeys listed. */
static mhf_model *shear_building(size_t n, const size_t *storeys, size_t nd, double T1) {
  mhf_error e;
  mhf_model *m = mhf_model_create(n, nd, &e);
  if (!m)
    die("model", &e);
  double mass = 2.5, w1 = 2 * PI / T1, k = mass * pow(w1 * (2.0 * (double)n + 1) / (2 * PI), 2);
  for (size_t i = 0; i < n; i++) {
    double ki = k * (1.0 - 0.5 * (double)i / (double)n);
    double kn = i + 1 < n ? k * (1.0 - 0.5 * (double)(i + 1) / (double)n) : 0.0;
    m->M[i + i * n] = mass;
    m->K[i + i * n] = ki + kn;
    if (i + 1 < n)
      m->K[i + (i + 1) * n] = m->K[i + 1 + i * n] = -kn;
  }
  mhf_modes *md = mhf_modes_create(m->K, m->M, n, &e);
  if (!md)
    die("modes", &e);
  double *z = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++)
    z[i] = 0.02;
  if (mhf_modes_damping(md, m->M, z, m->C, &e))
    die("damping", &e);
  free(z);
  mhf_modes_destroy(md);
  for (size_t j = 0; j < nd; j++) {
    size_t s = storeys[j];
    mhf_damper *d = &m->dampers[j];
    snprintf(d->name, sizeof d->name, "s%zu", s + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->count = 1;
    d->gain = 0.1 * k * (1.0 - 0.5 * (double)s / (double)n) / (0.2 * 0.64);
    d->L[s] = 0.8;
    if (s > 0)
      d->L[s - 1] = -0.8;
  }
  return m;
}

static void bench_n200(const char *tag, const size_t *storeys, size_t nd, const mhf_excitation *ex,
                       int quick) {
  const size_t n = 200;
  const double T1 = 1.0, dt = 0.001;
  double dur = quick ? 1.0 : 20.0;
  int reps = 5;
  mhf_model *m = shear_building(n, storeys, nd, T1);
  char name[128];
  mhf_stepper_options of = {.dt = dt}, orr = {.dt = dt, .reduced = 1};
  result rf, rr;
  double cf, wf, cr, wr;
  timed(m, &of, ex, dur, reps, &rf, &cf, &wf);
  timed(m, &orr, ex, dur, reps, &rr, &cr, &wr);
  double steps = (double)rf.st.steps;
  snprintf(name, sizeof name, "nonlinear_n200%s_full_ms", tag);
  line(name, 1e3 * cf, "ms");
  snprintf(name, sizeof name, "nonlinear_n200%s_full_us_per_step", tag);
  line(name, 1e6 * cf / steps, "us");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_ms", tag);
  line(name, 1e3 * cr, "ms");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_us_per_step", tag);
  line(name, 1e6 * cr / steps, "us");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_size", tag);
  line(name, (double)rr.bi.size, "coordinates");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_speedup", tag);
  line(name, cf / cr, "x");
  double eroof = hist_err(rr.h->y, rf.h->y, rf.h->nt, n, n - 1), epk = peak_err(rr.h, rf.h);
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_err_roof", tag);
  line(name, eroof, "1");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_err_peak_deformation", tag);
  line(name, epk, "1");
  snprintf(name, sizeof name, "nonlinear_n200%s_reduced_err_damper_energy", tag);
  line(name, fabs(rr.st.energy_dampers - rf.st.energy_dampers) / rf.st.energy_dampers, "1");
  fprintf(stderr,
          "n200%s: %zu dampers, %.0f s at dt = %g, basis %zu modes + %zu static = %zu, "
          "omega_max full %.1f reduced %.1f rad/s, energy balance full %.2g reduced %.2g\n",
          tag, nd, dur, dt, rr.bi.modes, rr.bi.statics, rr.bi.size, rf.bi.omega_max,
          rr.bi.omega_max, rf.st.energy_balance_error, rr.st.energy_balance_error);
  /* self-checks: both runs balance their energy (1e-3: the CLI's warning
   * level); a basis that spans everything runs the full model's stepper
   * (docs/stepper.md section 8: in the reduced coordinates it was 0.54-0.83
   * times as fast here, and its rounding-level differences had flipped a
   * stick decision late in the 20-s record, 2.5e-4 of the roof), so its
   * result is the full run's, bit for bit */
  check(rf.st.energy_balance_error <= 1e-3, "n200 full energy balance %g > %g",
        rf.st.energy_balance_error, 1e-3);
  check(rr.st.energy_balance_error <= 1e-3, "n200 reduced energy balance %g > %g",
        rr.st.energy_balance_error, 1e-3);
  if (rr.bi.size == n) {
    check(epk == 0, "n200 spanning basis: damper peak error %g, want %g", epk, 0.0);
    check(eroof == 0, "n200 spanning basis: roof error %g, want %g", eroof, 0.0);
  } else
    /* the bound the unit test states for the default criterion */
    check(eroof <= 3e-2, "n200 reduced roof error %g > %g", eroof, 3e-2);
  mhf_history_destroy(rf.h);
  mhf_history_destroy(rr.h);
  mhf_model_destroy(m);
}

int main(int argc, char **argv) {
  int quick = 0, only = 0, no_n200 = 0;
  const char *case_path = NULL, *records = NULL, *dump = NULL;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--quick"))
      quick = 1;
    else if (!strcmp(argv[i], "--only-frame6"))
      only = 1;
    else if (!strcmp(argv[i], "--no-n200"))
      no_n200 = 1;
    else if (!strcmp(argv[i], "--case") && i + 1 < argc)
      case_path = argv[++i];
    else if (!strcmp(argv[i], "--records") && i + 1 < argc)
      records = argv[++i];
    else if (!strcmp(argv[i], "--dump") && i + 1 < argc)
      dump = argv[++i];
    else {
      fprintf(stderr,
              "usage: bench_nonlinear [--quick] [--only-frame6 | --no-n200] --case FILE "
              "--records DIR [--dump FILE]\n");
      return 2;
    }
  }
  if (!case_path || !records) {
    fprintf(stderr, "bench_nonlinear: --case and --records are required\n");
    return 2;
  }
  bench_frame6(case_path, records, dump, quick, only);
  if (!only && !no_n200) {
    /* El Centro again, read through the case (same units: cm/s^2) */
    mhf_case_options co = {&records, 1};
    mhf_case *cs;
    mhf_error e;
    if (mhf_case_read(case_path, &co, &cs, &e))
      die("case", &e);
    mhf_excitation ex = {cs->record->a, cs->record->npts, cs->record->dt};
    size_t every[200], few[7];
    for (size_t i = 0; i < 200; i++)
      every[i] = i;
    for (size_t i = 0; i < 7; i++)
      few[i] = 33 * i; /* storeys 1, 34, 67, ..., 199 */
    bench_n200("", every, 200, &ex, quick);
    bench_n200("_few", few, 7, &ex, quick);
    mhf_case_destroy(cs);
  }
  return g_failed;
}
