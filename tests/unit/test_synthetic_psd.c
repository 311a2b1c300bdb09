/* test_synthetic_psd.c - the sample PSD of long envelope-free synthetic
 * motions converges to Phi (mhf/psd.h) for every spectral model of the
 * generator: Kanai-Tajimi and Clough-Penzien with S0 (exact discrete
 * state-space filters: the sampled process has the aliased spectrum
 * sum_m Phi(W + 2 pi m / dt)), white up to a cutoff and a table (spectral
 * representation: Phi below the Nyquist frequency).
 *
 * Estimate: Bartlett's average of Hann-windowed periodograms over
 * K = 128 segments of 2048 samples, Phi_est = dt |X|^2 / (2 pi sum w^2),
 * in bands of 16 bins. Each band has a relative standard error of about
 * 1 / sqrt(K 16 / 1.5) = 2.7 % (Hann bins are correlated by about 1.5):
 * each band is checked at 12 % (4.4 sigma), the mean ratio over all bands
 * at 1.5 % (about 5 sigma for 20 bands), and the sample variance against
 * the integral of Phi at 5 %. Bands are kept away from a cutoff or a table
 * corner by three Hann bins, where the window's smoothing is a bias. */
#include <complex.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/fft.h"
#include "harness.h"
#include "mhf/psd.h"
#include "mhf/record.h"

#define SEG 2048
#define NSEG 128
#define BAND 16

/* the spectrum the sampled process has */
static double phi_sampled(const mhf_psd *p, double w, double dt, int aliased) {
  if (!aliased)
    return mhf_psd_eval(p, w);
  double s = 0, ws = 2 * M_PI / dt;
  for (int m = -100; m <= 100; m++)
    s += mhf_psd_eval(p, w + m * ws);
  return s;
}

static void check_model(const char *name, const mhf_synthetic *sp, const mhf_psd *p, double wlo,
                        double whi, int aliased) {
  mhf_error err;
  mhf_record *r = NULL;
  if (mhf_record_synthetic(sp, &r, &err)) {
    printf("FAIL: %s: %s\n", name, err.message);
    mhf_test_report_(0, "%s generated", name);
    return;
  }
  double dt = sp->dt;
  mhf__fft f;
  mhf__fft_init(&f, SEG);
  double *acc = calloc(SEG / 2 + 1, sizeof(double)), sw2 = 0, var = 0;
  for (size_t i = 0; i < SEG; i++) {
    double h = 0.5 - 0.5 * cos(2 * M_PI * (double)i / SEG);
    sw2 += h * h;
  }
  for (size_t k = 0; k < r->npts; k++)
    var += r->a[k] * r->a[k];
  var /= (double)r->npts;
  for (size_t s = 0; s < NSEG; s++) {
    for (size_t i = 0; i < SEG; i++)
      f.x[i] = r->a[s * SEG + i] * (0.5 - 0.5 * cos(2 * M_PI * (double)i / SEG));
    mhf__fft_forward(&f);
    for (size_t k = 0; k <= SEG / 2; k++) {
      double a = cabs(f.X[k]);
      acc[k] += dt * a * a / (2 * M_PI * sw2) / NSEG;
    }
  }
  double dw = 2 * M_PI / (SEG * dt), worst = 0, sum = 0;
  int nb = 0;
  for (size_t k0 = 1; k0 + BAND <= SEG / 2; k0 += BAND) {
    double w0 = (double)k0 * dw, w1 = (double)(k0 + BAND - 1) * dw;
    if (w0 < wlo || w1 > whi)
      continue;
    double est = 0, want = 0;
    for (size_t k = k0; k < k0 + BAND; k++) {
      est += acc[k];
      want += phi_sampled(p, (double)k * dw, dt, aliased);
    }
    double ratio = est / want;
    worst = fmax(worst, fabs(ratio - 1));
    sum += ratio;
    nb++;
  }
  char w[160];
  snprintf(w, sizeof w, "%s: sample PSD / Phi per band (%d bands of %d bins), worst", name, nb,
           BAND);
  check_le(w, worst, 0.12);
  snprintf(w, sizeof w, "%s: mean of the band ratios", name);
  check_rel(w, sum / nb, 1.0, 0.015);
  /* the variance of the sampled spectrum over its Nyquist band */
  double want = 0, ws = M_PI / dt;
  size_t nq = 20000;
  for (size_t k = 0; k < nq; k++)
    want += 2 * phi_sampled(p, (k + 0.5) * ws / nq, dt, aliased) * ws / nq;
  snprintf(w, sizeof w, "%s: sample variance vs integral of Phi", name);
  check_rel(w, var, want, 0.05);
  free(acc);
  mhf__fft_free(&f);
  mhf_record_destroy(r);
}

int main(void) {
  mhf_synthetic sp;
  mhf_psd p;
  mhf_synthetic_defaults(&sp);
  memset(&p, 0, sizeof p);
  sp.envelope = MHF_ENVELOPE_NONE;
  sp.dt = 0.01;
  sp.duration = SEG * NSEG * sp.dt;
  sp.S0 = p.S0 = 2.0;
  sp.omega_g = p.omega_g = 15.6;
  sp.zeta_g = p.zeta_g = 0.6;
  sp.omega_f = p.omega_f = 1.6;
  sp.zeta_f = p.zeta_f = 0.6;
  p.duration = 10;
  sp.model = MHF_SYNTH_KANAI_TAJIMI;
  p.model = MHF_PSD_KANAI_TAJIMI;
  check_model("kanai-tajimi", &sp, &p, 0.5, 250, 1);
  sp.model = MHF_SYNTH_CLOUGH_PENZIEN;
  p.model = MHF_PSD_CLOUGH_PENZIEN;
  sp.seed = 7;
  check_model("clough-penzien", &sp, &p, 1.0, 250, 1);
  sp.model = MHF_SYNTH_WHITE;
  p.model = MHF_PSD_WHITE;
  sp.cutoff = p.cutoff = 100.0;
  check_model("white", &sp, &p, 0.5, 100.0 - 3 * 4 * 2 * M_PI / (SEG * sp.dt), 0);
  /* a table: G rising 0.5 -> 2 Hz, flat to 8 Hz, down to 12 Hz */
  static const char csv[] = "f_hz,G\n0.5,0\n2,30\n8,30\n12,0\n";
  mhf_psd t;
  memset(&t, 0, sizeof t);
  t.model = MHF_PSD_TABLE;
  t.duration = 10;
  mhf_error err;
  mhf_psd_table_parse("t.csv", csv, strlen(csv), &t, &err);
  sp.model = MHF_SYNTH_TABLE;
  sp.S0 = 0;
  sp.pga = 0;
  sp.ntab = t.ntab;
  sp.tab_w = t.tab_w;
  sp.tab_phi = t.tab_phi;
  sp.seed = 3;
  check_model("table", &sp, &t, 2 * M_PI * 0.8, 2 * M_PI * 11.5, 0);
  mhf_psd_clear(&t);
  /* the level: S0 and pga are exclusive ways; pga still scales the peak */
  mhf_synthetic_defaults(&sp);
  sp.envelope = MHF_ENVELOPE_NONE;
  mhf_record *r = NULL;
  mhf_record_synthetic(&sp, &r, &err);
  double pk = 0;
  for (size_t k = 0; r && k < r->npts; k++)
    pk = fmax(pk, fabs(r->a[k]));
  check_rel("envelope none with pga: max |a| = pga", pk, sp.pga, 0);
  mhf_record_destroy(r);
  return mhf_test_summary();
}
