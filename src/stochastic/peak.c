/* peak.c - peak factors of stationary Gaussian processes (mhf/stochastic.h,
 * docs/stochastic.md): Davenport (1964), Der Kiureghian (1980) and
 * Vanmarcke (1975). */
#include <math.h>
#include <string.h>

#include "mhf/stochastic.h"

/* Euler's constant: the mean of the Gumbel law of the asymptotic formulas */
#define EULER_GAMMA 0.5772156649015329
/* The asymptotic formulas need ln N > 0; below this many crossings they
 * are evaluated at it (the floor pyrvt and SMSIM use for the same reason). */
#define PEAK_MIN_CROSSINGS 1.33
/* Vanmarcke's mean: Simpson's rule on [0, r_max] with this many panels; the
 * integrand 1 - F(r) is smooth and falls like N e^{-r^2/2} beyond the mode,
 * so 4000 panels give the mean to better than 1e-9. */
#define VANMARCKE_PANELS 4000

static const char *const peak_names[] = {"der-kiureghian", "vanmarcke", "davenport"};

int mhf_peak_method_parse(const char *s) {
  if (!s)
    return -1;
  for (int k = 0; k < 3; k++)
    if (strcmp(s, peak_names[k]) == 0)
      return k;
  return -1;
}

const char *mhf_peak_method_name(mhf_peak_method m) {
  return (unsigned)m < 3 ? peak_names[m] : "unknown";
}

static double asymptotic(double ne, int *clamped) {
  if (ne < PEAK_MIN_CROSSINGS) {
    ne = PEAK_MIN_CROSSINGS;
    if (clamped)
      *clamped = 1;
  }
  double s = sqrt(2.0 * log(ne));
  return s + EULER_GAMMA / s;
}

/* 1 - F(r) of Vanmarcke's peak distribution, in a form that keeps its
 * digits at small and large r */
static double vanmarcke_tail(double r, double nz, double de) {
  if (r <= 0)
    return 1.0;
  double h = 0.5 * r * r;
  double q = -expm1(-h);                         /* 1 - e^{-r^2/2}           */
  double u = -expm1(-sqrt(M_PI / 2.0) * de * r); /* 1 - e^{-sqrt(pi/2) de r} */
  double e = h > 700 ? 0.0 : 1.0 / expm1(h);     /* 1 / (e^{r^2/2} - 1)      */
  double lnF = log(q) - nz * u * e;
  return -expm1(lnF);
}

static double vanmarcke(double nz, double delta) {
  double de = pow(delta, 1.2);
  double rmax = sqrt(2.0 * log(fmax(nz, 1.0))) + 12.0;
  double h = rmax / VANMARCKE_PANELS, s = vanmarcke_tail(0, nz, de) + vanmarcke_tail(rmax, nz, de);
  for (int k = 1; k < VANMARCKE_PANELS; k++)
    s += (k % 2 ? 4.0 : 2.0) * vanmarcke_tail(k * h, nz, de);
  return s * h / 3.0;
}

double mhf_peak_factor(mhf_peak_method m, double nu, double delta, double duration, int *clamped) {
  if (!(nu > 0) || !isfinite(nu) || !(duration > 0) || !isfinite(duration) || !(delta >= 0))
    return NAN;
  if (delta > 1)
    delta = 1;
  double nz = nu * duration;
  switch (m) {
  case MHF_PEAK_DAVENPORT:
    return asymptotic(nz, clamped);
  case MHF_PEAK_VANMARCKE:
    return vanmarcke(nz, delta);
  case MHF_PEAK_DER_KIUREGHIAN: {
    double ne;
    if (delta <= 0.1)
      ne = fmax(2.1, 2.0 * delta * nz);
    else if (delta <= 0.69)
      ne = (1.63 * pow(delta, 0.45) - 0.38) * nz;
    else
      ne = nz;
    return asymptotic(ne, clamped);
  }
  }
  return NAN;
}
