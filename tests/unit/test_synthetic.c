/* test_synthetic.c - synthetic ground motion (mhf_record_synthetic).
 *
 * Checks:
 *  - determinism: the same parameters give the same bits, another seed
 *    different ones; a few samples pinned as hex floats (a regression guard,
 *    not a check of correctness: they were produced by this code, on x86-64,
 *    and must come out the same on any IEEE-754 machine);
 *  - max |a_g| == pga exactly;
 *  - the envelope: the mean square in windows, averaged over seeds and
 *    normalised by each seed's strong phase, follows e(t)^2 written out here;
 *  - the spectral shape: a Welch periodogram of the stationary part averaged
 *    over seeds follows the continuous Kanai-Tajimi (Clough-Penzien) PSD
 *    |H(W)|^2, aliased at dt, computed here from the formula alone; the
 *    generator's state-space discretisation is not used by the check.
 * Statistical tolerances are about 5 standard deviations of the estimate
 * (stated with each check), so the tests do not flake yet catch a wrong
 * filter, a wrong damping or a missing envelope phase.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/record.h"

#define PI 3.14159265358979323846

static mhf_record *gen(const mhf_synthetic *p) {
  mhf_record *r = NULL;
  mhf_error e;
  mhf_error_clear(&e);
  int rc = mhf_record_synthetic(p, &r, &e);
  if (rc) {
    printf("      unexpected error: %s\n", e.message);
    return NULL;
  }
  return r;
}

static void test_defaults(void) {
  mhf_synthetic p;
  memset(&p, 0xff, sizeof p);
  mhf_synthetic_defaults(&p);
  check_true("defaults: Kanai-Tajimi", p.model == MHF_SYNTH_KANAI_TAJIMI);
  check_abs("defaults: omega_g", p.omega_g, 15.6, 0);
  check_abs("defaults: zeta_g", p.zeta_g, 0.6, 0);
  check_abs("defaults: omega_f", p.omega_f, 1.5, 0);
  check_abs("defaults: zeta_f", p.zeta_f, 0.6, 0);
  check_abs("defaults: pga", p.pga, 350, 0);
  check_abs("defaults: duration", p.duration, 30, 0);
  check_abs("defaults: dt", p.dt, 0.01, 0);
  check_true("defaults: seed 1", p.seed == 1);
  check_abs("defaults: t_rise", p.t_rise, 2, 0);
  check_abs("defaults: t_strong", p.t_strong, 12, 0);
  check_abs("defaults: decay", p.decay, 0.25, 0);
}

static void test_determinism(void) {
  for (int m = 0; m < 2; m++) {
    mhf_synthetic p;
    mhf_synthetic_defaults(&p);
    p.model = m ? MHF_SYNTH_CLOUGH_PENZIEN : MHF_SYNTH_KANAI_TAJIMI;
    const char *nm = m ? "Clough-Penzien" : "Kanai-Tajimi";
    char w[200];
    mhf_record *a = gen(&p), *b = gen(&p);
    p.seed = 2;
    mhf_record *c = gen(&p);
    if (!a || !b || !c) {
      check_true("synthetic generation", 0);
      continue;
    }
    snprintf(w, sizeof w, "%s: npts = duration / dt = 3000, dt 0.01, synthetic source", nm);
    check_true(w, a->npts == 3000 && a->dt == 0.01 && a->dt_source == MHF_RECORD_DT_SYNTHETIC &&
                      a->path[0] == '\0');
    snprintf(w, sizeof w, "%s: the same seed gives the same bits", nm);
    check_true(w, a->npts == b->npts && memcmp(a->a, b->a, a->npts * sizeof(double)) == 0);
    size_t same = 0;
    for (size_t k = 1; k < a->npts; k++)
      same += a->a[k] == c->a[k];
    snprintf(w, sizeof w, "%s: another seed differs in every sample but a[0] (%zu equal)", nm,
             same);
    check_true(w, same == 0);
    /* regression guard (see the banner) */
    static const double want[2][3] = {
        {0x1.a3fcc3fd10cbfp+4, 0x1.a8effc0dc622ap+6, -0x1.0a0efd8c45cc5p-2},
        {-0x1.c195d59b5bb5ap+5, 0x1.1adf31023d10dp+7, -0x1.dadae9cd56b62p-2}};
    snprintf(w, sizeof w,
             "%s, seed 1 (regression guard): a[100] = %a, a[500] = %a, a[2999] = %a as pinned", nm,
             a->a[100], a->a[500], a->a[2999]);
    check_true(w, a->a[100] == want[m][0] && a->a[500] == want[m][1] && a->a[2999] == want[m][2]);
    mhf_record_destroy(a);
    mhf_record_destroy(b);
    mhf_record_destroy(c);
  }
}

static void test_peak(void) {
  const double pgas[] = {350, 1.0, 0.3, 981.0 / 3.0};
  int ok = 1;
  for (int m = 0; m < 2; m++)
    for (uint64_t seed = 0; seed < 40; seed++) {
      mhf_synthetic p;
      mhf_synthetic_defaults(&p);
      p.model = m ? MHF_SYNTH_CLOUGH_PENZIEN : MHF_SYNTH_KANAI_TAJIMI;
      p.seed = seed * UINT64_C(0x9E3779B97F4A7C15);
      p.pga = pgas[seed % 4];
      mhf_record *r = gen(&p);
      if (!r) {
        ok = 0;
        continue;
      }
      double mx = 0;
      for (size_t k = 0; k < r->npts; k++)
        mx = fabs(r->a[k]) > mx ? fabs(r->a[k]) : mx;
      if (mx != p.pga) {
        ok = 0;
        printf("      seed %llu model %d: max |a| = %.17g, pga %.17g\n", (unsigned long long)p.seed,
               m, mx, p.pga);
      }
      if (r->a[0] != 0) {
        ok = 0;
        printf("      a[0] = %g, the envelope is 0 at t = 0\n", r->a[0]);
      }
      mhf_record_destroy(r);
    }
  check_true("max |a_g| == pga exactly and a_g(0) == 0 (80 records, both models, 4 pgas)", ok);
}

static double envelope(double t, double tr, double ts, double decay) {
  if (t < tr)
    return (t / tr) * (t / tr);
  if (t <= ts)
    return 1.0;
  return exp(-decay * (t - ts));
}

static void test_envelope(void) {
  /* 256 seeds, 1 s windows: a window holds ~10 correlation times of the
   * Kanai-Tajimi noise (1 / (zeta_g omega_g) = 0.11 s), so its mean square
   * has a relative standard deviation of ~0.45 per seed and ~0.028 over
   * 256 seeds; the strong-phase normaliser adds ~0.01. Tolerance 0.15. */
  const int nseeds = 256;
  mhf_synthetic p;
  mhf_synthetic_defaults(&p);
  const size_t nwin = 30, per = 100;
  double num[30] = {0}, env2[30] = {0};
  for (size_t w = 0; w < nwin; w++)
    for (size_t k = w * per; k < (w + 1) * per; k++) {
      double e = envelope((double)k * p.dt, p.t_rise, p.t_strong, p.decay);
      env2[w] += e * e / (double)per;
    }
  for (int s = 0; s < nseeds; s++) {
    p.seed = (uint64_t)s + 1000;
    mhf_record *r = gen(&p);
    if (!r)
      return;
    double strong = 0;
    size_t ns = 0;
    for (size_t k = 200; k <= 1200; k++, ns++)
      strong += r->a[k] * r->a[k];
    strong /= (double)ns;
    for (size_t w = 0; w < nwin; w++) {
      double m2 = 0;
      for (size_t k = w * per; k < (w + 1) * per; k++)
        m2 += r->a[k] * r->a[k];
      num[w] += m2 / (double)per / strong / nseeds;
    }
    mhf_record_destroy(r);
  }
  double worst = 0;
  size_t wworst = 0;
  for (size_t w = 0; w < nwin; w++) {
    double rel = fabs(num[w] / env2[w] - 1);
    if (rel > worst) {
      worst = rel;
      wworst = w;
    }
  }
  printf("      window [%zu, %zu) s: mean square / e^2 = %.4f (worst of 30)\n", wworst, wworst + 1,
         num[wworst] / env2[wworst]);
  check_le("envelope: mean square in 1 s windows / mean e(t)^2, worst relative deviation", worst,
           0.15);
  /* a wrong envelope must fail: compare with the envelope without decay */
  double e_nodecay = 1.0; /* e^2 over [25, 26) s with decay 0 */
  check_true("envelope check can fail: the decayed window is far from an undecayed one",
             fabs(num[25] / e_nodecay - 1) > 0.5);
}

/* ---- spectra ---------------------------------------------------------------- */

static void fft(double *re, double *im, size_t n) {
  for (size_t i = 1, j = 0; i < n; i++) {
    size_t bit = n >> 1;
    for (; j & bit; bit >>= 1)
      j ^= bit;
    j ^= bit;
    if (i < j) {
      double t = re[i];
      re[i] = re[j];
      re[j] = t;
      t = im[i];
      im[i] = im[j];
      im[j] = t;
    }
  }
  for (size_t len = 2; len <= n; len <<= 1) {
    double ang = -2 * PI / (double)len;
    for (size_t i = 0; i < n; i += len)
      for (size_t k = 0; k < len / 2; k++) {
        double wr = cos(ang * (double)k), wi = sin(ang * (double)k);
        double ur = re[i + k], ui = im[i + k];
        double xr = re[i + k + len / 2] * wr - im[i + k + len / 2] * wi;
        double xi = re[i + k + len / 2] * wi + im[i + k + len / 2] * wr;
        re[i + k] = ur + xr;
        im[i + k] = ui + xi;
        re[i + k + len / 2] = ur - xr;
        im[i + k + len / 2] = ui - xi;
      }
  }
}

/* |H|^2 of the continuous filter at angular frequency w. */
static double psd_c(double w, const mhf_synthetic *p) {
  double wg2 = p->omega_g * p->omega_g, w2 = w * w;
  double b = 4 * p->zeta_g * p->zeta_g * wg2 * w2;
  double h = (wg2 * wg2 + b) / ((wg2 - w2) * (wg2 - w2) + b);
  if (p->model == MHF_SYNTH_CLOUGH_PENZIEN) {
    double wf2 = p->omega_f * p->omega_f;
    h *= w2 * w2 / ((wf2 - w2) * (wf2 - w2) + 4 * p->zeta_f * p->zeta_f * wf2 * w2);
  }
  return h;
}

/* The PSD of the samples: the continuous one folded at the Nyquist frequency. */
static double psd_d(double w, const mhf_synthetic *p) {
  double ws = 2 * PI / p->dt, s = psd_c(w, p);
  for (int m = 1; m <= 20000; m++)
    s += psd_c(w + m * ws, p) + psd_c(w - m * ws, p);
  return s;
}

/* Welch estimate (Hann, 50 % overlap, nseg-point segments) averaged over
 * seeds, each seed normalised to unit total power over the bins compared. */
static void spectral_check(const char *nm, mhf_synthetic p, size_t nseg, int nseeds, double wlo,
                           double whi, size_t band, double tol) {
  size_t nb = nseg / 2;
  double *est = calloc(nb, sizeof(double)), *one = calloc(nb, sizeof(double));
  double *re = malloc(nseg * sizeof(double)), *im = malloc(nseg * sizeof(double));
  double dw = 2 * PI / ((double)nseg * p.dt);
  size_t jlo = (size_t)ceil(wlo / dw), jhi = (size_t)floor(whi / dw);
  if (jhi >= nb)
    jhi = nb - 1;
  for (int s = 0; s < nseeds; s++) {
    p.seed = (uint64_t)s * 7919 + 11;
    mhf_record *r = gen(&p);
    if (!r)
      goto done;
    memset(one, 0, nb * sizeof(double));
    for (size_t start = 0; start + nseg <= r->npts; start += nseg / 2) {
      for (size_t k = 0; k < nseg; k++) {
        double hw = 0.5 - 0.5 * cos(2 * PI * (double)k / (double)nseg);
        re[k] = hw * r->a[start + k];
        im[k] = 0;
      }
      fft(re, im, nseg);
      for (size_t j = 0; j < nb; j++)
        one[j] += re[j] * re[j] + im[j] * im[j];
    }
    double tot = 0;
    for (size_t j = jlo; j <= jhi; j++)
      tot += one[j];
    for (size_t j = 0; j < nb; j++)
      est[j] += one[j] / tot;
    mhf_record_destroy(r);
  }
  double tot_t = 0, tot_e = 0;
  for (size_t j = jlo; j <= jhi; j++) {
    tot_t += psd_d((double)j * dw, &p);
    tot_e += est[j];
  }
  double worst = 0, wat = 0;
  for (size_t j0 = jlo; j0 + band - 1 <= jhi; j0 += band) {
    double e = 0, t = 0;
    for (size_t j = j0; j < j0 + band; j++) {
      e += est[j] / tot_e;
      t += psd_d((double)j * dw, &p) / tot_t;
    }
    double rel = fabs(e / t - 1);
    if (rel > worst) {
      worst = rel;
      wat = ((double)j0 + 0.5 * (double)(band - 1)) * dw;
    }
  }
  char w[240];
  printf("      %s: worst band at %.2f rad/s\n", nm, wat);
  snprintf(w, sizeof w,
           "%s: averaged periodogram / aliased |H|^2, bands of %zu bins over [%.1f, %.0f] rad/s, "
           "worst relative deviation",
           nm, band, wlo, whi);
  check_le(w, worst, tol);
  /* the check can fail: the same estimate against a filter with zeta_g 0.3 */
  mhf_synthetic q = p;
  q.zeta_g = 0.3;
  double tq = 0, wq = 0;
  for (size_t j = jlo; j <= jhi; j++)
    tq += psd_d((double)j * dw, &q);
  for (size_t j0 = jlo; j0 + band - 1 <= jhi; j0 += band) {
    double e = 0, t = 0;
    for (size_t j = j0; j < j0 + band; j++) {
      e += est[j] / tot_e;
      t += psd_d((double)j * dw, &q) / tq;
    }
    wq = fabs(e / t - 1) > wq ? fabs(e / t - 1) : wq;
  }
  snprintf(w, sizeof w, "%s: the check can fail: against zeta_g = 0.3 the deviation is %.3f > %.3f",
           nm, wq, tol);
  check_true(w, wq > tol);
done:
  free(est);
  free(one);
  free(re);
  free(im);
}

static void test_spectrum(void) {
  mhf_synthetic p;
  mhf_synthetic_defaults(&p);
  p.t_rise = 0; /* stationary: flat envelope */
  p.decay = 0;
  /* Kanai-Tajimi: 48 seeds x 163.84 s, 512-point segments (63 per seed,
   * ~1.2 rad/s bins), bands of 8 bins: ~48 x 63 x 8 / 2 (Hann overlap)
   * independent chi^2_2 terms per band -> relative sd ~ 0.012. Tol 0.06. */
  p.duration = 163.84;
  p.t_strong = p.duration;
  spectral_check("Kanai-Tajimi", p, 512, 48, 1.0, 300.0, 8, 0.06);
  /* Clough-Penzien: finer bins to resolve the high-pass corner at 1.5
   * rad/s: 16 seeds x 655.36 s, 4096-point segments (0.15 rad/s), bands
   * of 16 bins up to 60 rad/s: relative sd ~ 0.02. Tol 0.10. */
  p.model = MHF_SYNTH_CLOUGH_PENZIEN;
  p.duration = 655.36;
  p.t_strong = p.duration;
  spectral_check("Clough-Penzien", p, 4096, 16, 0.6, 60.0, 16, 0.10);
}

static void test_errors(void) {
  mhf_synthetic p;
  mhf_record *r = (mhf_record *)1;
  mhf_error e;
  char w[300];
#define BAD(field, value, frag)                                                      \
  do {                                                                               \
    mhf_synthetic_defaults(&p);                                                      \
    p.field = value;                                                                 \
    mhf_error_clear(&e);                                                             \
    int rc = mhf_record_synthetic(&p, &r, &e);                                       \
    snprintf(w, sizeof w, "synthetic %s = %g refused, message names it: %s", #field, \
             (double)(value), e.message);                                            \
    check_true(w, rc == MHF_EINPUT && r == NULL && strstr(e.message, frag) != NULL); \
  } while (0)
  BAD(pga, 0.0, "pga");
  BAD(pga, -1.0, "pga");
  BAD(dt, 0.0, "dt");
  BAD(duration, 0.0, "duration");
  BAD(duration, 0.01, "duration");
  BAD(zeta_g, 0.0, "zeta_g");
  BAD(omega_g, 400.0, "Nyquist");
  BAD(t_rise, -1.0, "t_rise");
  BAD(t_strong, 1.0, "t_strong");
  BAD(decay, -0.1, "decay");
  BAD(duration, 1e7, "samples");
  mhf_synthetic_defaults(&p);
  p.model = MHF_SYNTH_CLOUGH_PENZIEN;
  p.omega_f = 0;
  mhf_error_clear(&e);
  check_true("Clough-Penzien with omega_f 0 refused",
             mhf_record_synthetic(&p, &r, &e) == MHF_EINPUT && strstr(e.message, "omega_f"));
  /* omega_f is not used by Kanai-Tajimi */
  p.model = MHF_SYNTH_KANAI_TAJIMI;
  r = gen(&p);
  check_true("Kanai-Tajimi ignores omega_f", r != NULL);
  mhf_record_destroy(r);
  /* no rise, no decay */
  mhf_synthetic_defaults(&p);
  p.t_rise = 0;
  p.t_strong = 0;
  p.decay = 0;
  r = gen(&p);
  check_true("t_rise = t_strong = decay = 0: flat envelope, a[0] != 0", r && r->a[0] != 0);
  mhf_record_destroy(r);
  check_true("NULL out refused", mhf_record_synthetic(&p, NULL, &e) == MHF_EUSAGE);
}

int main(void) {
  test_defaults();
  test_determinism();
  test_peak();
  test_envelope();
  test_spectrum();
  test_errors();
  return mhf_test_summary();
}
