/* stepper_law.c - the damper laws shared by the stepper and the element
 * driver (MODEL.md E2-E7; see stepper_law.h): peak location (E4) and the
 * connector return map (E7). The contact-force laws (E3, E6) are inline in
 * stepper_law.h. */
#include "stepper_law.h"

#include <math.h>

double mhf__hermite_value(double p0, double m0, double p1, double m1, double th) {
  double t2 = th * th, t3 = t2 * th;
  return (2 * t3 - 3 * t2 + 1) * p0 + (t3 - 2 * t2 + th) * m0 + (-2 * t3 + 3 * t2) * p1 +
         (t3 - t2) * m1;
}

/* dir times the derivative of the Hermite cubic (per unit theta). */
static double hermite_slope(double a, double b, double c, int dir, double th) {
  return dir * ((a * th + b) * th + c);
}

int mhf__hermite_peak(double p0, double m0, double p1, double m1, int dir, double *theta,
                      double *value) {
  /* H'(theta) = a theta^2 + b theta + c */
  double dp = p0 - p1;
  double a = 6 * dp + 3 * m0 + 3 * m1;
  double b = -6 * dp - 4 * m0 - 2 * m1;
  double c = m0;
  double scale = fabs(a) + fabs(b) + fabs(c);
  int sure = dir * m1 <= 0.0; /* a sign change (or a stop) is guaranteed in (0, 1] */
  if (scale == 0.0)
    return 0;
  double roots[2];
  int nr = 0;
  if (fabs(a) <= 1e-14 * scale) {
    if (b != 0.0)
      roots[nr++] = -c / b;
  } else {
    double disc = b * b - 4 * a * c;
    if (disc >= 0.0) {
      double q = -0.5 * (b + (b >= 0 ? sqrt(disc) : -sqrt(disc)));
      double r1 = q / a, r2 = q != 0.0 ? c / q : r1;
      if (r1 > r2) {
        double t = r1;
        r1 = r2;
        r2 = t;
      }
      roots[nr++] = r1;
      if (r2 != r1)
        roots[nr++] = r2;
    }
  }
  const double lo = 1e-13, hi = 1.0 + 1e-9;
  for (int k = 0; k < nr; k++) {
    double th = roots[k];
    if (!(th > lo && th <= hi))
      continue;
    if (th > 1.0)
      th = 1.0;
    /* a crossing from dir to -dir, not a tangency (unless at the end) */
    double after = th < 1.0 ? hermite_slope(a, b, c, dir, th + 1e-9 * (1.0 - th) + 1e-12) : -1.0;
    if (after <= 0.0 || th >= 1.0 || (sure && k == nr - 1)) {
      *theta = th;
      *value = mhf__hermite_value(p0, m0, p1, m1, th);
      return 1;
    }
  }
  if (!sure)
    return 0;
  /* Rounding defeated the closed form: bisection on dir H' over (0, 1]. */
  double l = 0.0, r = 1.0;
  if (hermite_slope(a, b, c, dir, l) <= 0.0) {
    *theta = 1e-13;
    *value = mhf__hermite_value(p0, m0, p1, m1, *theta);
    return 1;
  }
  for (int it = 0; it < 200 && r - l > 1e-15; it++) {
    double mid = 0.5 * (l + r);
    if (hermite_slope(a, b, c, dir, mid) > 0.0)
      l = mid;
    else
      r = mid;
  }
  *theta = r;
  *value = mhf__hermite_value(p0, m0, p1, m1, r);
  return 1;
}

double mhf__brace_return(double k, double fy, double delta, double *z, double *dissipated) {
  double f = k * (delta - *z);
  double diss = 0.0;
  if (f > fy || f < -fy) {
    double fn = f > 0 ? fy : -fy;
    double dz = (f - fn) / k;
    *z += dz;
    diss = fy * fabs(dz);
    f = fn;
  }
  if (dissipated)
    *dissipated = diss;
  return f;
}

double mhf__brace_clip(double k, double fy, double delta, double *z, double *released) {
  double f = k * (delta - *z);
  double rel = 0.0;
  if (f > fy || f < -fy) {
    double fn = f > 0 ? fy : -fy;
    *z += (f - fn) / k;
    rel = 0.5 * (f * f - fn * fn) / k;
    f = fn;
  }
  if (released)
    *released = rel;
  return f;
}
