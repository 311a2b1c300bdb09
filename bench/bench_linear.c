/* bench_linear.c - benchmarks of the frequency-domain linear analysis.
 *
 *   bench_linear freq N NBINS REPEATS DIRECT_BINS [rayleigh] [noalone]
 *       E10 for the ground load at NBINS frequencies of a synthetic N-storey
 *       shear building with an MHF damper in every storey: per-frequency
 *       zsysv and zgesv (on DIRECT_BINS evenly spread bins, scaled to NBINS
 *       when fewer) against the modal solver (mhf_freq_response, forced
 *       modal: plan, verification and every bin), and the modal solver's
 *       essential work timed alone: its eigensolve (zgeev of the same
 *       matrix) and one ZGEMM of the same shape (not with `noalone`). C = 0
 *       (classical form) or, with `rayleigh`, Rayleigh C (the state-space
 *       form).
 *   bench_linear frame6 CASE RECORDS_DIR REPEATS [CSV]
 *       the linear time response of a case (mhf_linear_response) by
 *       auto, direct and modal, compute alone (case read and plan outside);
 *       CSV: also write the auto run's displacement histories (t, y1..yn)
 *       for the peer's self-check.
 *   bench_linear proc REPEATS -- CMD ARGS... [-- CMD2 ARGS...]
 *       CMD as a whole process (fork/exec, output to /dev/null): median
 *       wall time (ms); with CMD2 the two in turn, printed as "ms1,ms2".
 *
 * Monotonic clock, a warm-up, the median of REPEATS (>= 5) runs (freq:
 * in REPEATS rounds of direct, essential work and modal, a cheap modal
 * run and its essential work repeated up to 201 times); every
 * result is checked (modal against direct) so that a fast wrong answer
 * cannot look good. Prints `name,value,unit` lines.
 */
#include <complex.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "base/la.h"
#include "mhf/case.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/response.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static int cmp_d(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

static double median(double *v, size_t n) {
  qsort(v, n, sizeof *v, cmp_d);
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

static void die(const char *what, const mhf_error *e) {
  fprintf(stderr, "bench_linear: %s: %s\n", what, e ? e->message : "failed");
  exit(1);
}

/* ---- synthetic shear building ---- */
static unsigned long long rs = 0x2545f4914f6cdd1dULL;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0;
}

/* storey masses 1 +- 20 %, stiffness tapering with height, an MHF damper
 * in every storey with a gain of 5-25 % of the storey stiffness */
static mhf_model *shear(size_t n, int rayleigh) {
  mhf_model *m = mhf_model_create(n, n, NULL);
  double *k = malloc(n * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    m->M[i + i * n] = 1.0 + 0.4 * (rnd() - 0.5);
    k[i] = 2000.0 * (1.0 - 0.5 * (double)i / (double)n) * (1.0 + 0.2 * (rnd() - 0.5));
  }
  for (size_t i = 0; i < n; i++) {
    m->K[i + i * n] += k[i];
    if (i + 1 < n) {
      m->K[i + i * n] += k[i + 1];
      m->K[i + (i + 1) * n] -= k[i + 1];
      m->K[(i + 1) + i * n] -= k[i + 1];
    }
  }
  for (size_t s = 0; s < n; s++) {
    mhf_damper *d = &m->dampers[s];
    snprintf(d->name, sizeof d->name, "s%zu", s + 1);
    d->law = MHF_LAW_MHF;
    d->mu = 0.2;
    d->gain = k[s] * (0.05 + 0.2 * rnd());
    d->L[s] = 1;
    if (s > 0)
      d->L[s - 1] = -1;
  }
  if (rayleigh)
    for (size_t i = 0; i < n * n; i++)
      m->C[i] = 0.02 * m->M[i] + 2e-4 * m->K[i];
  free(k);
  return m;
}

/* A(W) = K - W^2 M + j (W C + sgn(W) S), full (both triangles) */
static void assemble(const mhf_linear *L, double w, double complex *A) {
  size_t n = L->n, nn = n * n;
  const double *M = L->model->M;
  double sg = w > 0 ? 1.0 : w < 0 ? -1.0 : 0.0, w2 = w * w;
  for (size_t k = 0; k < nn; k++)
    A[k] = (L->K[k] - w2 * M[k]) + I * (w * L->C[k] + sg * L->S[k]);
}

static void print_line(const char *name, double v, const char *unit) {
  printf("%s,%.6g,%s\n", name, v, unit);
  fflush(stdout);
}

/* the modal runs of bench_freq: about this long in all, at most this many */
#define MODAL_BUDGET_S 0.25
#define MODAL_REPS_MAX 201

/* per-frequency direct solves, zsysv and zgesv, at the bins kd of w,
 * timed and scaled to all nb bins (ts, tg; NULL: a warm-up) */
typedef struct direct_work {
  const mhf_linear *L;
  size_t n, nb, ndirect;
  const size_t *kd;
  const double *w, *b;
  double complex *A, *Ys, *Yg;
  int *ipiv;
} direct_work;

/* one solver (zgesv when ge, else zsysv) at every bin of d into Y:
 * seconds, scaled to all nb bins */
static double direct_pass(const direct_work *d, int ge, double complex *Y) {
  size_t n = d->n;
  double t0 = now();
  for (size_t q = 0; q < d->ndirect; q++) {
    assemble(d->L, d->w[d->kd[q]], d->A);
    double complex *y = Y + q * n;
    for (size_t i = 0; i < n; i++)
      y[i] = d->b[i];
    if ((ge ? mhf__zgesv : mhf__zsysv)(n, d->A, y, 1, d->ipiv) != 0)
      die(ge ? "zgesv" : "zsysv", NULL);
  }
  return (now() - t0) * (double)d->nb / (double)d->ndirect;
}

static void direct_once(const direct_work *d, double *ts, double *tg) {
  double s = direct_pass(d, 0, d->Ys), g = direct_pass(d, 1, d->Yg);
  if (ts) {
    *ts = s;
    *tg = g;
  }
}

/* the modal solver's essential work alone: its eigensolve (zgeev of the
 * same matrix) and the ZGEMM of its product's shape, timed (te, tz; NULL:
 * a warm-up) */
typedef struct essential_work {
  size_t n, nm, nb;
  const double complex *Z;
  double complex *Zc, *V, *ev;
  const double complex *P, *G;
  double complex *Ym;
} essential_work;

static void essential_once(const essential_work *l, double *te, double *tz) {
  size_t n = l->n, nm = l->nm, nb = l->nb;
  memcpy(l->Zc, l->Z, nm * nm * sizeof(double complex));
  double t0 = now();
  if (mhf__zgeev(nm, l->Zc, l->ev, l->V) != 0)
    die("zgeev", NULL);
  double t1 = now();
  mhf__zgemm('T', 'N', n, nb, nm, 1.0, l->P, nm, l->G, nm, 0.0, l->Ym, n);
  double t2 = now();
  /* and in blocks that OpenBLAS runs on one thread (ZGEMM: m n k <= 2^15,
   * found by timing), which is faster for small models: the essential
   * product at its best, whatever the thread count */
  size_t bk = ((size_t)1 << 15) / (n * nm);
  bk = bk < 1 ? 1 : bk;
  for (size_t k0 = 0; k0 < nb; k0 += bk)
    mhf__zgemm('T', 'N', n, nb - k0 < bk ? nb - k0 : bk, nm, 1.0, l->P, nm, l->G + k0 * nm, nm, 0.0,
               l->Ym + k0 * n, n);
  double t3 = now();
  /* and by the 3M method (the modal solver's product for large models) */
  mhf__zgemm_alg(1, 'T', 'N', n, nb, nm, 1.0, l->P, nm, l->G, nm, 0.0, l->Ym, n);
  double t4 = now();
  if (te) {
    *te = t1 - t0;
    *tz = fmin(fmin(t2 - t1, t3 - t2), t4 - t3);
  }
}

static int bench_freq(size_t n, size_t nb, int reps, size_t ndirect, int rayleigh, int alone) {
  mhf_error err;
  mhf_model *m = shear(n, rayleigh);
  mhf_linear *L = mhf_linear_create(m, NULL, &err);
  if (!L)
    die("linear plan", &err);
  double wmax = 0;
  for (size_t r = 0; r < n; r++)
    wmax = fmax(wmax, L->modes->omega[r]);
  double *w = malloc(nb * sizeof(double));
  for (size_t k = 0; k < nb; k++)
    w[k] = 1.2 * wmax * (double)k / (double)(nb - 1);
  if (ndirect > nb)
    ndirect = nb;
  size_t *kd = malloc(ndirect * sizeof(size_t));
  for (size_t q = 0; q < ndirect; q++)
    kd[q] = ndirect == nb ? q : (size_t)((double)q * (double)(nb - 1) / (double)(ndirect - 1));
  size_t nn = n * n;
  double complex *A = malloc(nn * sizeof(double complex));
  double complex *Ys = malloc(n * ndirect * sizeof(double complex));
  double complex *Yg = malloc(n * ndirect * sizeof(double complex));
  double complex *Ym = malloc(n * nb * sizeof(double complex));
  int *ipiv = malloc(n * sizeof(int));
  double *b = malloc(n * sizeof(double));
  double *ts = malloc((size_t)reps * sizeof(double)), *tg = malloc((size_t)reps * sizeof(double));
  for (size_t i = 0; i < n; i++) {
    double s = 0;
    for (size_t j = 0; j < n; j++)
      s += m->M[i + j * n] * m->r[j];
    b[i] = -s;
  }
  const char *tag = rayleigh ? "_rayleigh" : "";
  /* its essential work alone: the eigensolve and the ZGEMM of that shape
   * (the plan only for its size and modes; none with `noalone`, where at
   * n = 1000 it was an unused eigensolve of seconds) */
  mhf_freq_modal *p = NULL;
  size_t nm = 0;
  double complex *Z = NULL, *Zc = NULL, *V = NULL, *ev = NULL, *G = NULL, *P = NULL;
  if (alone) {
    p = mhf_freq_modal_create(L, NULL, NULL, &err);
    if (!p)
      die("modal plan", &err);
    nm = p->nm;
    Z = malloc(nm * nm * sizeof(double complex));
    Zc = malloc(nm * nm * sizeof(double complex));
    V = malloc(nm * nm * sizeof(double complex));
    ev = malloc(nm * sizeof(double complex));
    G = malloc(nm * nb * sizeof(double complex));
    P = malloc(nm * n * sizeof(double complex));
    if (!Z || !Zc || !V || !ev || !G || !P)
      die("out of memory", NULL);
    memset(Z, 0, nm * nm * sizeof(double complex));
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i < n; i++) {
        double sij = sqrt(m->M[i + i * n] * m->M[j + j * n]);
        double complex a = (L->K[i + j * n] + I * L->S[i + j * n]) / sij;
        if (nm == n)
          Z[i + j * nm] = a;
        else {
          Z[(n + i) + j * nm] = a;
          Z[(n + i) + (n + j) * nm] = L->C[i + j * n] / sij;
          if (i == j)
            Z[j + (n + j) * nm] = -1.0;
        }
      }
    for (size_t k = 0; k < nm * nb; k++)
      G[k] = 1.0 / (1.0 + (double)(k % 7));
    for (size_t k = 0; k < nm * n; k++)
      P[k] = p->Psi[k % (n * nm)];
  }
  /* direct (zsysv and zgesv at the ndirect bins), the modal path (plan +
   * verification + all bins, as a caller gets it) and its essential work
   * alone, each warmed up, then timed in `reps` rounds of the three, so
   * that a drift of this shared machine's speed meets all of them. A cheap
   * modal run is repeated more (about a quarter of a second in all, at
   * most MODAL_REPS_MAX; the warm-up's time decides): the median of five
   * is at the mercy of one slow moment. Each is timed in runs of its own:
   * pairing each modal run with the reference just before it found the
   * caches and OpenBLAS's threads as that one left them (+10 %) */
  direct_work dw = {L, n, nb, ndirect, kd, w, b, A, Ys, Yg, ipiv};
  direct_once(&dw, NULL, NULL);
  mhf_solver_report rp;
  double t0 = now();
  if (mhf_freq_response(L, MHF_SOLVER_MODAL, w, nb, Ym, &rp, NULL, &err) != 0)
    die("modal", &err);
  double twarm = now() - t0, want = MODAL_BUDGET_S / (twarm > 1e-9 ? twarm : 1e-9);
  int mreps = want > MODAL_REPS_MAX ? MODAL_REPS_MAX : want > reps ? (int)want | 1 : reps;
  double *tm = malloc((size_t)mreps * sizeof(double)), *te = malloc((size_t)mreps * sizeof(double)),
         *tz = malloc((size_t)mreps * sizeof(double));
  if (!ts || !tg || !tm || !te || !tz)
    die("out of memory", NULL);
  essential_work l = {n, nm, nb, Z, Zc, V, ev, P, G, Ym};
  if (alone)
    essential_once(&l, NULL, NULL);
  int chunk = (mreps + reps - 1) / reps;
  for (int round = 0, done = 0; round < reps; round++, done += chunk) {
    direct_once(&dw, ts + round, tg + round);
    int k = done >= mreps ? 0 : mreps - done < chunk ? mreps - done : chunk;
    for (int j = 0; j < k && alone; j++)
      essential_once(&l, te + done + j, tz + done + j);
    for (int j = 0; j < k; j++) {
      t0 = now();
      if (mhf_freq_response(L, MHF_SOLVER_MODAL, w, nb, Ym, &rp, NULL, &err) != 0)
        die("modal", &err);
      tm[done + j] = now() - t0;
    }
  }
  /* self-check: the last modal run against zsysv (and zgesv) at the
   * directly solved bins */
  double emod = 0, egs = 0;
  for (size_t q = 0; q < ndirect; q++) {
    double dm = 0, dg = 0, ym = 0;
    for (size_t i = 0; i < n; i++) {
      double complex yd = Ys[i + q * n];
      dm = fmax(dm, cabs(Ym[i + kd[q] * n] - yd));
      dg = fmax(dg, cabs(Yg[i + q * n] - yd));
      ym = fmax(ym, cabs(yd));
    }
    emod = fmax(emod, dm / ym);
    egs = fmax(egs, dg / ym);
  }
  double Ts = median(ts, (size_t)reps), Tg = median(tg, (size_t)reps),
         Tm = median(tm, (size_t)mreps), Te = alone ? median(te, (size_t)mreps) : NAN,
         Tz = alone ? median(tz, (size_t)mreps) : NAN;
  char nm_[96], unit[96];
  const char *scaled = ndirect < nb ? "s_scaled_from_sample" : "s";
  snprintf(unit, sizeof unit, "%s", scaled);
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_direct_zsysv", n, tag);
  print_line(nm_, Ts, unit);
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_direct_zgesv", n, tag);
  print_line(nm_, Tg, unit);
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_direct_bins_solved", n, tag);
  print_line(nm_, (double)ndirect, "bins");
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_modal", n, tag);
  print_line(nm_, Tm, "s");
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_modal_runs", n, tag);
  print_line(nm_, (double)mreps, "runs");
  snprintf(nm_, sizeof nm_, "freq_n%zu%s_modal_form", n, tag);
  print_line(nm_, (double)rp.form, rp.form == MHF_MODAL_CLASSICAL ? "classical" : "state_space");
  if (alone) {
    snprintf(nm_, sizeof nm_, "freq_n%zu%s_modal_eig_alone", n, tag);
    print_line(nm_, Te, "s");
    snprintf(nm_, sizeof nm_, "freq_n%zu%s_modal_zgemm_alone", n, tag);
    print_line(nm_, Tz, "s");
  }
  snprintf(nm_, sizeof nm_, "modal_speedup_n%zu%s", n, tag);
  print_line(nm_, Ts / Tm, "x");
  snprintf(nm_, sizeof nm_, "modal_speedup_zgesv_n%zu%s", n, tag);
  print_line(nm_, Tg / Tm, "x");
  if (alone) {
    snprintf(nm_, sizeof nm_, "modal_overhead_n%zu%s", n, tag);
    print_line(nm_, Tm / (Te + Tz), "ratio_to_eig_plus_zgemm");
  }
  snprintf(nm_, sizeof nm_, "modal_rel_err_n%zu%s", n, tag);
  print_line(nm_, emod, "rel");
  snprintf(nm_, sizeof nm_, "zgesv_vs_zsysv_rel_n%zu%s", n, tag);
  print_line(nm_, egs, "rel");
  int bad = !(emod <= 1e-8) || !(egs <= 1e-8);
  if (bad)
    fprintf(stderr, "bench_linear: SELF-CHECK FAILED for n = %zu (modal %.3g, zgesv %.3g)\n", n,
            emod, egs);
  mhf_freq_modal_destroy(p);
  free(Z);
  free(Zc);
  free(V);
  free(ev);
  free(G);
  free(P);
  free(w);
  free(kd);
  free(A);
  free(Ys);
  free(Yg);
  free(Ym);
  free(ipiv);
  free(b);
  free(ts);
  free(tg);
  free(tm);
  free(te);
  free(tz);
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
  return bad;
}

static int bench_case(const char *path, const char *recdir, int reps, const char *csv) {
  mhf_error err;
  const char *dirs[1] = {recdir};
  mhf_case_options co = {dirs, 1};
  mhf_case *cs = NULL;
  if (mhf_case_read(path, &co, &cs, &err) != 0)
    die("case", &err);
  mhf_linear *L =
      mhf_linear_create(cs->model, &(mhf_linear_options){.kind = cs->linearization}, &err);
  if (!L)
    die("linear plan", &err);
  mhf_response_options ro = {.duration = cs->duration, .pad = cs->pad, .dt = cs->output_dt};
  mhf_solver sv[3] = {MHF_SOLVER_AUTO, MHF_SOLVER_DIRECT, MHF_SOLVER_MODAL};
  const char *nm[3] = {"auto", "direct", "modal"};
  double med[3];
  mhf_history *h[3] = {NULL, NULL, NULL};
  mhf_solver_report rp[3];
  /* round robin over the solvers, so that each sees the same state of the
   * allocator (the first calls of a process pay for fresh pages: in this VM
   * a page fault costs ~10 us, and a response touches ~1000 pages); two
   * warm-up rounds */
  double *t = malloc(3 * (size_t)reps * sizeof(double));
  for (int rep = -2; rep < reps; rep++)
    for (int s = 0; s < 3; s++) {
      mhf_response_options rq = ro;
      rq.solver = sv[s];
      mhf_history_destroy(h[s]);
      h[s] = NULL;
      mhf_response_info ri;
      double t0 = now();
      if (mhf_linear_response(L, cs->record, NULL, NULL, &rq, &h[s], &ri, &err) != 0)
        die("response", &err);
      rp[s] = ri.solver;
      if (rep >= 0)
        t[(size_t)s * (size_t)reps + (size_t)rep] = now() - t0;
    }
  for (int s = 0; s < 3; s++)
    med[s] = median(t + (size_t)s * (size_t)reps, (size_t)reps);
  size_t nt = h[0]->nt, n = h[0]->n, nd = h[0]->nd;
  double e = 0, pk = 0;
  const double *a[4] = {h[1]->y, h[1]->a, h[1]->d, h[1]->f},
               *b[4] = {h[0]->y, h[0]->a, h[0]->d, h[0]->f};
  for (int q = 0; q < 4; q++) {
    size_t mm = q < 2 ? n : nd;
    double eq = 0, pq = 0;
    for (size_t k = 0; k < nt * mm; k++) {
      eq = fmax(eq, fabs(a[q][k] - b[q][k]));
      pq = fmax(pq, fabs(a[q][k]));
    }
    e = fmax(e, eq / pq);
    pk = fmax(pk, pq);
  }
  print_line("linear_frame6_compute_auto", 1e3 * med[0], "ms");
  print_line("linear_frame6_compute_direct", 1e3 * med[1], "ms");
  print_line("linear_frame6_compute_modal", 1e3 * med[2], "ms");
  print_line("linear_frame6_auto_solver", (double)rp[0].used,
             rp[0].used == MHF_SOLVER_MODAL ? "modal" : "direct");
  print_line("linear_frame6_direct_vs_modal_compute", med[1] / med[2], "x");
  print_line("linear_frame6_auto_vs_direct_rel", e, "rel_of_peak");
  (void)nm;
  if (csv) {
    FILE *fp = fopen(csv, "w");
    if (!fp)
      die("csv", NULL);
    fputs("t", fp);
    for (size_t i = 0; i < n; i++)
      fprintf(fp, ",y%zu", i + 1);
    fputc('\n', fp);
    for (size_t k = 0; k < nt; k++) {
      fprintf(fp, "%.17g", (double)k * h[0]->dt);
      for (size_t i = 0; i < n; i++)
        fprintf(fp, ",%.17g", h[0]->y[k * n + i]);
      fputc('\n', fp);
    }
    fclose(fp);
  }
  int bad = !(e <= 1e-9);
  if (bad)
    fprintf(stderr, "bench_linear: SELF-CHECK FAILED: auto vs direct %.3g of the peak\n", e);
  for (int s = 0; s < 3; s++)
    mhf_history_destroy(h[s]);
  free(t);
  mhf_linear_destroy(L);
  mhf_case_destroy(cs);
  return bad;
}

/* one run of argv as a whole process, output to /dev/null: seconds, or
 * a negative value if it failed */
static double proc_once(char **argv) {
  double t0 = now();
  pid_t pid = fork();
  if (pid < 0)
    return -1;
  if (pid == 0) {
    int fd = open("/dev/null", O_WRONLY);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    execvp(argv[0], argv);
    _exit(127);
  }
  int st = 0;
  waitpid(pid, &st, 0);
  double dt = now() - t0;
  if (!WIFEXITED(st) || WEXITSTATUS(st) != 0) {
    fprintf(stderr, "bench_linear: %s failed (status %d)\n", argv[0], st);
    return -1;
  }
  return dt;
}

/* median ms of reps runs of a (after a warm-up); with b, the two taken
 * in turn (a, b, a, b, ...), so that a drift of the host's speed meets
 * both, printed as "a,b" */
static int bench_proc(int reps, char **a, char **b) {
  double *t = malloc(2 * (size_t)reps * sizeof(double));
  if (!t)
    return 1;
  for (int rep = -1; rep < reps; rep++)
    for (int c = 0; c < (b ? 2 : 1); c++) {
      double dt = proc_once(c ? b : a);
      if (dt < 0) {
        free(t);
        return 1;
      }
      if (rep >= 0)
        t[c * reps + rep] = dt;
    }
  if (b)
    printf("%.6g,%.6g\n", 1e3 * median(t, (size_t)reps), 1e3 * median(t + reps, (size_t)reps));
  else
    printf("%.6g\n", 1e3 * median(t, (size_t)reps));
  free(t);
  return 0;
}

int main(int argc, char **argv) {
  if (argc >= 6 && strcmp(argv[1], "freq") == 0) {
    int reps = atoi(argv[4]);
    if (reps < 1)
      reps = 5;
    int ray = 0, alone = 1;
    for (int k = 6; k < argc; k++) {
      ray |= strcmp(argv[k], "rayleigh") == 0;
      alone &= strcmp(argv[k], "noalone") != 0;
    }
    return bench_freq((size_t)atol(argv[2]), (size_t)atol(argv[3]), reps, (size_t)atol(argv[5]),
                      ray, alone);
  }
  if (argc >= 5 && strcmp(argv[1], "frame6") == 0)
    return bench_case(argv[2], argv[3], atoi(argv[4]) > 0 ? atoi(argv[4]) : 5,
                      argc > 5 ? argv[5] : NULL);
  if (argc >= 5 && strcmp(argv[1], "proc") == 0 && strcmp(argv[3], "--") == 0) {
    char **a = argv + 4, **b = NULL; /* a second command after another "--" */
    for (int i = 4; i < argc; i++)
      if (strcmp(argv[i], "--") == 0) {
        argv[i] = NULL;
        b = argv + i + 1;
        break;
      }
    if (a[0] == NULL || (b && b[0] == NULL)) {
      fprintf(stderr, "bench_linear proc: an empty command\n");
      return 2;
    }
    return bench_proc(atoi(argv[2]) > 0 ? atoi(argv[2]) : 5, a, b);
  }
  fprintf(stderr,
          "usage: bench_linear freq N NBINS REPEATS DIRECT_BINS [rayleigh] [noalone]\n"
          "       bench_linear frame6 CASE RECORDS_DIR REPEATS [CSV]\n"
          "       bench_linear proc REPEATS -- CMD ARGS... [-- CMD2 ARGS...]\n");
  return 2;
}
