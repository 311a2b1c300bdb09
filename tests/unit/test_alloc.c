/* test_alloc.c - allocation failures are handled (docs/robustness.md).
 *
 * The executable is linked with -Wl,--wrap=malloc,--wrap=calloc,
 * --wrap=realloc,--wrap=free,--wrap=fftw_malloc,--wrap=fftw_free
 * (tests/CMakeLists.txt), so every allocation libmhf (a static library)
 * makes goes through the wrappers below. For k = 1, 2, ... the k-th
 * allocation of a pipeline fails:
 *   mhf_case_parse (synthetic record) + mhf_case_read (a case file with a
 *   two-column record) + mhf_case_read of a case whose M, K and C are
 *   Matrix Market files and mhf_case_parse of a chain shorthand (parsed
 *   only) + mhf_record_parse in every format + mhf_linear_create
 *   + mhf_linear_response (ground and free vibration; a ten-storey chain's
 *   banded direct and modal responses with the output window in groups)
 *   + mhf_stepper_create
 *   + mhf_stepper_run (rigid, braced and lagged dampers) + the stochastic
 *   analysis (a psd case and a PSD table parsed, mhf_rvt_compute with
 *   the spectra kept, a two-run mhf_montecarlo_run; white and table
 *   synthetic motions),
 * until a run completes with no failure injected. Each run with a failure
 * must return MHF_ENOMEM with a message, and every run must give back all it
 * allocated (the wrappers keep a table of live blocks); under the
 * sanitizers AddressSanitizer also sees use-after-free and double frees on
 * those paths, and LeakSanitizer any leak the table cannot see.
 * Allocations inside shared libraries (libfyaml, LAPACK, FFTW's planner)
 * are not wrapped: this tests mhf's own handling. */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "harness.h"
#include "mhf/case.h"
#include "mhf/linear.h"
#include "mhf/record.h"
#include "mhf/response.h"
#include "mhf/stepper.h"
#include "mhf/stochastic.h"
#include "response/window.h"

/* ---- the wrappers ---------------------------------------------------- */

void *__real_malloc(size_t n);
void *__real_calloc(size_t m, size_t n);
void *__real_realloc(void *p, size_t n);
void __real_free(void *p);
void *__real_fftw_malloc(size_t n);
void __real_fftw_free(void *p);
void *__wrap_malloc(size_t n);
void *__wrap_calloc(size_t m, size_t n);
void *__wrap_realloc(void *p, size_t n);
void __wrap_free(void *p);
void *__wrap_fftw_malloc(size_t n);
void __wrap_fftw_free(void *p);

static long alloc_count; /* allocations seen in this run */
static long fail_at;     /* the one to fail (1-based); 0 = none */
static int injected;     /* a failure was injected in this run */
static int tracking;     /* count and track (only inside a run) */

/* live blocks: open addressing on the pointer (the pipeline holds a few
 * hundred at most) */
#define LIVE_SLOTS 65536
static void *live[LIVE_SLOTS];
static long nlive, live_overflow;

static size_t slot_of(const void *p) {
  uintptr_t h = (uintptr_t)p;
  h ^= h >> 17;
  h *= (uintptr_t)0xed5ad4bbu;
  h ^= h >> 11;
  return (size_t)(h % LIVE_SLOTS);
}

static void live_add(void *p) {
  if (!p || !tracking)
    return;
  size_t k = slot_of(p);
  for (size_t i = 0; i < LIVE_SLOTS; i++, k = (k + 1) % LIVE_SLOTS)
    if (!live[k] || live[k] == (void *)1) {
      live[k] = p;
      nlive++;
      return;
    }
  live_overflow++;
}

static void live_remove(void *p) {
  if (!p)
    return;
  size_t k = slot_of(p);
  for (size_t i = 0; i < LIVE_SLOTS && live[k]; i++, k = (k + 1) % LIVE_SLOTS)
    if (live[k] == p) {
      live[k] = (void *)1; /* tombstone */
      nlive--;
      return;
    }
  /* not ours (allocated before tracking or inside a shared library) */
}

static int fail_now(void) {
  if (!tracking)
    return 0;
  alloc_count++;
  if (fail_at && alloc_count == fail_at) {
    injected = 1;
    return 1;
  }
  return 0;
}

void *__wrap_malloc(size_t n) {
  if (fail_now())
    return NULL;
  void *p = __real_malloc(n);
  live_add(p);
  return p;
}

void *__wrap_calloc(size_t m, size_t n) {
  if (fail_now())
    return NULL;
  void *p = __real_calloc(m, n);
  live_add(p);
  return p;
}

void *__wrap_realloc(void *p, size_t n) {
  if (fail_now())
    return NULL; /* p stays valid, as realloc promises */
  void *q = __real_realloc(p, n);
  if (q) {
    live_remove(p);
    live_add(q);
  }
  return q;
}

void __wrap_free(void *p) {
  live_remove(p);
  __real_free(p);
}

void *__wrap_fftw_malloc(size_t n) {
  if (fail_now())
    return NULL;
  void *p = __real_fftw_malloc(n);
  live_add(p);
  return p;
}

void __wrap_fftw_free(void *p) {
  live_remove(p);
  __real_fftw_free(p);
}

/* ---- the pipeline ---------------------------------------------------- */

static const char *case_synthetic =
    "units: {force: kN, length: cm, time: s}\n"
    "structure:\n"
    "  mass: [1.0, 1.0]\n"
    "  stiffness: [[200, -100], [-100, 100]]\n"
    "  damping: {modal: 0.02}\n"
    "dampers:\n"
    "  - {name: a, law: mhf, mu: 0.2, gain: 10, L: {1: 1.0}}\n"
    "  - {name: b, law: mhf, mu: 0.2, gain: 10, L: {1: 1.0}}\n"
    "  - {name: c, law: reid, mu: 0.2, gain: 20, L: [-1, 1], tau: 0.02}\n"
    "  - {name: v, law: viscous, gain: 0.5, L: [0, 1]}\n"
    "  - {name: k, law: mhf, mu: 0.1, gain: 30, L: [0, 1], brace_stiffness: 300}\n"
    "excitation:\n"
    "  synthetic: {pga: 100, duration: 0.5, dt: 0.01, seed: 7}\n"
    "analysis: {duration: 1.0, pad: 0.5}\n";

static const char *case_free =
    "structure:\n"
    "  mass: [[2.0, 0.1], [0.1, 1.0]]\n"
    "  stiffness: [[300, -100], [-100, 100]]\n"
    "  damping: {rayleigh: {mass: 0.1, stiffness: 0.001}}\n"
    "dampers:\n"
    "  - {name: a, law: mhf, mu: 0.2, gain: 10, L: [1, 0], n_min: 0.5}\n"
    "  - {name: c, law: coulomb, mu: 0.2, gain: 5, L: [-1, 1]}\n"
    "initial: {displacement: [1, -1], velocity: [0, 2]}\n"
    "analysis: {duration: 1.0, output_dt: 0.01}\n";

static const char *case_psd =
    "structure:\n"
    "  mass: [1.0, 1.0]\n"
    "  stiffness: [[200, -100], [-100, 100]]\n"
    "  damping: {modal: 0.05}\n"
    "dampers:\n"
    "  - {name: a, law: mhf, mu: 0.2, gain: 10, L: {1: 1.0}}\n"
    "excitation:\n"
    "  psd: {model: kanai-tajimi, S0: 1, omega_g: 15, zeta_g: 0.6, duration: 2}\n";

/* record texts, one per format (with the dt option where needed) */
static const struct {
  mhf_record_format fmt;
  double dt;
  int column;
  const char *text;
} records[] = {
    {MHF_RECORD_AT2, 0, 0,
     "PEER\nTEST\nACCELERATION IN G\nNPTS=    6, DT= .0100 SEC\n  .1  .2  .3\n  .4  .5  .6\n"},
    {MHF_RECORD_SINGLE, 0, 0, "# dt = 0.02 s\n0.1\n0.2\n-0.1\n0.0\n"},
    {MHF_RECORD_TWO_COLUMN, 0, 0, "time acc\n0.00 0.1\n0.01 0.2\n0.02 0.3\n"},
    {MHF_RECORD_CSV, 0, 3, "t,ax,ay\n0.00,0.1,0.5\n0.01,0.2,0.6\n0.02,0.3,0.7\n"},
    {MHF_RECORD_AUTO, 0.01, 0, "0.1 0.2 0.3\n0.4 0.5\n"},
};

static char case_file[4096]; /* a case on disk with a ground record */
static char case_mm[4096];   /* a case on disk whose matrices are .mtx files beside it */

static const char *case_chain =
    "structure:\n"
    "  chain: {masses: [1, 2, 1.5], stiffnesses: [100, 200, 150]}\n"
    "  damping: {rayleigh: {mass: 0.1}}\n"
    "dampers:\n"
    "  - {law: coulomb, mu: 1, gain: 2, L: {1: 1}}\n"
    "initial: {displacement: [1, 0, 0]}\n";

/* the matrix files of case_mm, written by write_case_file */
static const struct {
  const char *name, *text;
} mm_files[] = {
    {"M.mtx", "%%MatrixMarket matrix array real general\n2 2\n2\n0\n0\n1\n"},
    {"K.mtx",
     "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n2 2 100\n1 1 300\n"
     "2 1 -100\n"},
    {"C.mtx",
     "%%MatrixMarket matrix coordinate real general\n2 2 4\n1 1 0.3\n1 2 -0.1\n"
     "2 1 -0.1\n2 2 0.1\n"},
};

/* One linear + nonlinear analysis of cs, as `mhf run` does it. */
static int analyse(const mhf_case *cs, mhf_error *err) {
  mhf_linear *lin = NULL;
  mhf_stepper *st = NULL;
  mhf_history *h = NULL;
  int rc = MHF_OK;
  lin = mhf_linear_create(cs->model, &(mhf_linear_options){.kind = cs->linearization}, err);
  if (!lin) {
    rc = err->code;
    if (rc != MHF_EUNSUPPORTED) /* coulomb: not linearized, go on */
      goto done;
    rc = MHF_OK;
  } else {
    mhf_response_options ro = {.duration = cs->duration, .pad = cs->pad, .dt = cs->output_dt};
    mhf_response_info info;
    rc = mhf_linear_response(lin, cs->record, cs->has_initial ? cs->y0 : NULL,
                             cs->has_initial ? cs->v0 : NULL, &ro, &h, &info, err);
    if (rc)
      goto done;
    mhf_history_destroy(h);
    h = NULL;
  }
  mhf_stepper_options so;
  memset(&so, 0, sizeof so);
  so.dt = cs->dt;
  so.output_dt = cs->output_dt;
  st = mhf_stepper_create(cs->model, &so, err);
  if (!st) {
    rc = err->code;
    goto done;
  }
  mhf_excitation ex = {cs->record ? cs->record->a : NULL, cs->record ? cs->record->npts : 0,
                       cs->record ? cs->record->dt : 0.0};
  double ed[8], sf[8];
  mhf_stepper_stats stats;
  memset(&stats, 0, sizeof stats);
  stats.energy_dissipated = ed;
  stats.stick_fraction = sf;
  rc = mhf_stepper_run(st, &ex, cs->has_initial ? cs->y0 : NULL, cs->has_initial ? cs->v0 : NULL,
                       cs->duration, &h, &stats, err);
done:
  mhf_history_destroy(h);
  mhf_stepper_destroy(st);
  mhf_linear_destroy(lin);
  return rc;
}

/* a chain of ten storeys: the banded direct solves and the modal solver,
 * the output window in groups (the budget lowered: chain_linear) */
static const char *case_chain10 =
    "structure:\n"
    "  chain: {masses: [1, 1, 1, 1, 1, 1, 1, 1, 1, 1],\n"
    "          stiffnesses: [100, 100, 100, 100, 100, 100, 100, 100, 100, 100]}\n"
    "  damping: {rayleigh: {mass: 0.05}}\n"
    "dampers:\n"
    "  - {name: a, law: mhf, mu: 0.2, gain: 10, L: {1: 1}, brace_stiffness: 300}\n"
    "  - {name: b, law: mhf, mu: 0.2, gain: 10, L: {1: 1}, brace_stiffness: 300}\n"
    "  - {name: v, law: viscous, gain: 0.5, L: {3: -1, 4: 1}}\n"
    "excitation:\n"
    "  synthetic: {pga: 100, duration: 2, dt: 0.01, seed: 3}\n"
    "analysis: {duration: 2.0, pad: 60}\n";

static int chain_linear(mhf_error *err) {
  mhf_case *cs = NULL;
  int rc = mhf_case_parse("chain10.yaml", NULL, case_chain10, strlen(case_chain10), NULL, &cs, err);
  if (rc)
    return rc;
  mhf_linear *lin = mhf_linear_create(cs->model, NULL, err);
  if (!lin) {
    mhf_case_destroy(cs);
    return err->code;
  }
  size_t saved = mhf__window_budget;
  mhf__window_budget = 1;
  for (int s = 0; s < 2 && rc == MHF_OK; s++) {
    mhf_response_options ro = {.duration = cs->duration,
                               .pad = cs->pad,
                               .solver = s ? MHF_SOLVER_MODAL : MHF_SOLVER_DIRECT};
    mhf_history *h = NULL;
    rc = mhf_linear_response(lin, cs->record, NULL, NULL, &ro, &h, NULL, err);
    mhf_history_destroy(h);
  }
  mhf__window_budget = saved;
  mhf_linear_destroy(lin);
  mhf_case_destroy(cs);
  return rc;
}

/* RVT and a short Monte Carlo check of a psd case; white and table motions. */
static int stochastic(mhf_error *err) {
  mhf_case *cs = NULL;
  int rc = mhf_case_parse("alloc.yaml", NULL, case_psd, strlen(case_psd), NULL, &cs, err);
  if (rc)
    return rc;
  mhf_linear *L = mhf_linear_create(cs->model, MHF_LINEARIZATION_HYSTERETIC, err);
  mhf_rvt *r = NULL;
  mhf_rvt_options ro = {MHF_PEAK_VANMARCKE, 1e-6, 0, 1};
  rc = L ? mhf_rvt_compute(L, &cs->psd, &ro, &r, err) : err->code;
  mhf_rvt_destroy(r);
  mhf_linear_destroy(L);
  mhf_montecarlo_options mo;
  memset(&mo, 0, sizeof mo);
  mo.runs = 2;
  mo.linear = mo.nonlinear = 1;
  mo.transient = 0.5;
  mhf_montecarlo *mc = NULL;
  if (!rc)
    rc = mhf_montecarlo_run(cs->model, &cs->psd, &mo, &mc, err);
  mhf_montecarlo_destroy(mc);
  static const char table[] = "f_hz,G\n0.5,0\n2,3\n8,0\n";
  mhf_psd p;
  memset(&p, 0, sizeof p);
  if (!rc)
    rc = mhf_psd_table_parse("t.csv", table, strlen(table), &p, err);
  mhf_synthetic sp;
  mhf_synthetic_defaults(&sp);
  sp.duration = 1.0;
  sp.model = MHF_SYNTH_TABLE;
  sp.pga = 0;
  sp.ntab = p.ntab;
  sp.tab_w = p.tab_w;
  sp.tab_phi = p.tab_phi;
  mhf_record *rec = NULL;
  if (!rc)
    rc = mhf_record_synthetic(&sp, &rec, err);
  mhf_record_destroy(rec);
  mhf_psd_clear(&p);
  mhf_case_destroy(cs);
  return rc;
}

/* The whole pipeline; the first failing status (and its message in err). */
static int pipeline(mhf_error *err) {
  mhf_case *cs = NULL;
  int rc;
  const char *cases[2] = {case_synthetic, case_free};
  for (int c = 0; c < 2; c++) {
    rc = mhf_case_parse("alloc.yaml", NULL, cases[c], strlen(cases[c]), NULL, &cs, err);
    if (rc)
      return rc;
    rc = analyse(cs, err);
    mhf_case_destroy(cs);
    cs = NULL;
    if (rc)
      return rc;
  }
  rc = mhf_case_read(case_file, NULL, &cs, err);
  if (rc)
    return rc;
  rc = analyse(cs, err);
  mhf_case_destroy(cs);
  if (rc)
    return rc;
  rc = mhf_case_read(case_mm, NULL, &cs, err);
  mhf_case_destroy(cs);
  if (rc)
    return rc;
  rc = mhf_case_parse("chain.yaml", NULL, case_chain, strlen(case_chain), NULL, &cs, err);
  mhf_case_destroy(cs);
  if (rc)
    return rc;
  if ((rc = chain_linear(err)))
    return rc;
  for (size_t k = 0; k < sizeof records / sizeof records[0]; k++) {
    mhf_record_options o = {records[k].fmt, records[k].dt, 1.0, records[k].column};
    mhf_record *r = NULL;
    rc = mhf_record_parse("alloc.rec", records[k].text, strlen(records[k].text), &o, &r, err);
    mhf_record_destroy(r);
    if (rc)
      return rc;
  }
  return stochastic(err);
}

static int write_case_file(void) {
  const char *tmp = getenv("TMPDIR");
  char dir[2048];
  snprintf(dir, sizeof dir, "%s/mhf_test_alloc_XXXXXX", tmp && *tmp ? tmp : "/tmp");
  if (!mkdtemp(dir))
    return -1;
  char rec[3072];
  snprintf(case_file, sizeof case_file, "%s/case.yaml", dir);
  snprintf(rec, sizeof rec, "%s/rec.txt", dir);
  FILE *f = fopen(rec, "w");
  if (!f)
    return -1;
  fputs("# t a\n0.00 0.0\n0.01 10.0\n0.02 -5.0\n0.03 3.0\n0.04 0.0\n", f);
  fclose(f);
  f = fopen(case_file, "w");
  if (!f)
    return -1;
  fputs(
      "structure: {mass: 1.0, stiffness: 39.478, damping: {modal: 0.05}}\n"
      "dampers:\n  - {law: mhf, mu: 0.2, gain: 10, L: [1]}\n"
      "excitation:\n  ground: {record: rec.txt, scale: 2}\n"
      "analysis: {duration: 0.5, pad: 0.5, linearization: viscous}\n",
      f);
  fclose(f);
  for (size_t k = 0; k < sizeof mm_files / sizeof *mm_files; k++) {
    char path[3072];
    snprintf(path, sizeof path, "%s/%s", dir, mm_files[k].name);
    if (!(f = fopen(path, "w")))
      return -1;
    fputs(mm_files[k].text, f);
    fclose(f);
  }
  snprintf(case_mm, sizeof case_mm, "%s/case_mm.yaml", dir);
  if (!(f = fopen(case_mm, "w")))
    return -1;
  fputs(
      "structure:\n  mass: {matrix_market: M.mtx}\n  stiffness: {matrix_market: K.mtx}\n"
      "  damping: {matrix: {matrix_market: C.mtx}}\n"
      "dampers:\n  - {law: mhf, mu: 0.2, gain: 10, L: [1, 0]}\n"
      "initial: {displacement: [1, 0]}\n",
      f);
  fclose(f);
  return 0;
}

static void remove_case_file(void) {
  char d[4096];
  snprintf(d, sizeof d, "%s", case_file);
  char *slash = strrchr(d, '/');
  if (!slash)
    return;
  char rec[4200];
  *slash = '\0';
  snprintf(rec, sizeof rec, "%s/rec.txt", d);
  remove(rec);
  remove(case_file);
  remove(case_mm);
  for (size_t k = 0; k < sizeof mm_files / sizeof *mm_files; k++) {
    snprintf(rec, sizeof rec, "%s/%s", d, mm_files[k].name);
    remove(rec);
  }
  rmdir(d);
}

int main(void) {
  if (write_case_file() != 0) {
    printf("FAIL: cannot write the scratch case file\n");
    return 1;
  }
  mhf_error err;

  /* the reference run: no failure */
  tracking = 1;
  alloc_count = 0;
  fail_at = 0;
  int rc = pipeline(&err);
  tracking = 0;
  long total = alloc_count;
  if (!check_true("the pipeline runs without a failure injected", rc == MHF_OK))
    printf("  status %d: %s\n", rc, err.message);
  if (total == 0) {
    remove_case_file();
    mhf_test_skip("no allocation went through the wrappers (libmhf not linked statically?)");
  }
  check_true("the reference run gives back every block", nlive == 0 && live_overflow == 0);
  printf("the pipeline makes %ld allocations\n", total);

  long bad_status = 0, leaks = 0, runs = 0;
  for (long k = 1;; k++) {
    memset(live, 0, sizeof live);
    nlive = 0;
    tracking = 1;
    alloc_count = 0;
    fail_at = k;
    injected = 0;
    mhf_error_clear(&err);
    rc = pipeline(&err);
    tracking = 0;
    if (!injected) {
      check_true("with the failure past the last allocation the pipeline succeeds", rc == MHF_OK);
      break;
    }
    runs++;
    if (rc != MHF_ENOMEM || err.code != MHF_ENOMEM || err.message[0] == '\0') {
      if (bad_status < 20)
        printf("FAIL: allocation %ld failing gives status %d (want %d, MHF_ENOMEM): %s\n", k, rc,
               MHF_ENOMEM, err.message);
      bad_status++;
    }
    if (nlive != 0) {
      if (leaks < 20)
        printf("FAIL: allocation %ld failing leaks %ld block(s) (status %d: %s)\n", k, nlive, rc,
               err.message);
      leaks++;
    }
  }
  char what[160];
  snprintf(what, sizeof what, "each of the %ld failed allocations gives MHF_ENOMEM", runs);
  check_true(what, bad_status == 0 && runs >= total);
  snprintf(what, sizeof what, "no run with a failed allocation leaks (%ld did)", leaks);
  check_true(what, leaks == 0 && live_overflow == 0);
  remove_case_file();
  return mhf_test_summary();
}
