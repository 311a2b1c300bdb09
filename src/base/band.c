/* band.c - symmetric band matrices (band.h). */
#include "band.h"

#include <math.h>
#include <string.h>

size_t mhf__band_width(const double *A, size_t n) {
  size_t b = 0;
  for (size_t j = 0; j < n; j++)
    for (size_t i = j + b + 1; i < n; i++)
      if (A[i + j * n] != 0.0 || A[j + i * n] != 0.0)
        b = i - j;
  return b;
}

void mhf__band_from_dense(const double *A, size_t n, size_t b, double *AB) {
  size_t w = b + 1;
  memset(AB, 0, w * n * sizeof *AB);
  for (size_t j = 0; j < n; j++)
    for (size_t i = j; i < n && i <= j + b; i++)
      AB[(i - j) + j * w] = A[i + j * n];
}

void mhf__band_add_outer(size_t n, size_t b, double *AB, const double *l, size_t lo, size_t hi,
                         double w) {
  mhf__band_add_outer_from(n, b, AB, l, lo, hi, w, 0);
}

void mhf__band_add_outer_from(size_t n, size_t b, double *AB, const double *l, size_t lo, size_t hi,
                              double w, size_t p) {
  size_t ld = b + 1;
  (void)n;
  for (size_t j = lo > p ? lo : p; j < hi; j++) {
    double c = w * l[j - lo];
    if (c == 0.0)
      continue;
    for (size_t i = j; i < hi; i++)
      AB[(i - j) + j * ld] += c * l[i - lo];
  }
}

/* b = 1 (a chain): L D L^T instead of L L^T, no square roots: the slots
 * hold 1 / d_j and the multipliers m_j = A(j + 1, j) / d_j. The latency
 * chain of a row is a division and a subtraction (d' = a' - e^2 / d),
 * of a solve's row a product and a subtraction. */
static int chain_ldl(size_t n, double *AB, double rtol, size_t p) {
  double d = p > 0 ? 1.0 / AB[2 * (p - 1)] : 0.0, e = p > 0 ? AB[1 + 2 * (p - 1)] * d : 0.0;
  for (size_t j = p; j < n; j++) {
    double a = AB[2 * j], dj = j > 0 ? a - e * e / d : a;
    if (!(dj > rtol * a))
      return 1;
    double r = 1.0 / dj;
    e = AB[1 + 2 * j]; /* A(j + 1, j) */
    AB[2 * j] = r;
    AB[1 + 2 * j] = e * r;
    d = dj;
  }
  return 0;
}

int mhf__band_chol_from(size_t n, size_t b, double *AB, double rtol, size_t p) {
  size_t w = b + 1;
  if (b == 1)
    return chain_ldl(n, AB, rtol, p);
  for (size_t j = p; j < n; j++) {
    size_t k0 = j > b ? j - b : 0;
    double a = AB[j * w], d = a;
    for (size_t k = k0; k < j; k++) {
      double l = AB[(j - k) + k * w];
      d -= l * l;
    }
    if (!(d > rtol * a))
      return 1;
    double r = 1.0 / sqrt(d);
    AB[j * w] = r;
    for (size_t i = j + 1; i < n && i <= j + b; i++) {
      double s = AB[(i - j) + j * w];
      for (size_t k = i > b ? i - b : 0; k < j; k++)
        s -= AB[(i - k) + k * w] * AB[(j - k) + k * w];
      AB[(i - j) + j * w] = s * r;
    }
  }
  return 0;
}

int mhf__band_chol(size_t n, size_t b, double *AB, double rtol) {
  return mhf__band_chol_from(n, b, AB, rtol, 0);
}

void mhf__band_solve(size_t n, size_t b, const double *L, double *x) {
  size_t w = b + 1;
  if (n == 0)
    return;
  if (b == 1) { /* chain_ldl's factor */
    /* L z = x; then D L^T x = z, the scaling off the latency chain */
    for (size_t i = 1; i < n; i++)
      x[i] -= L[1 + (i - 1) * 2] * x[i - 1];
    x[n - 1] *= L[(n - 1) * 2];
    for (size_t i = n - 1; i-- > 0;)
      x[i] = x[i] * L[i * 2] - L[1 + i * 2] * x[i + 1];
    return;
  }
  for (size_t i = 0; i < n; i++) { /* L z = x, column by column */
    double z = x[i] * L[i * w];
    x[i] = z;
    for (size_t k = i + 1; k < n && k <= i + b; k++)
      x[k] -= L[(k - i) + i * w] * z;
  }
  for (size_t i = n; i-- > 0;) { /* L^T x = z, row by row */
    double s = x[i];
    for (size_t k = i + 1; k < n && k <= i + b; k++)
      s -= L[(k - i) + i * w] * x[k];
    x[i] = s * L[i * w];
  }
}

void mhf__band_symv_acc(size_t n, size_t b, const double *AB, const double *x, double alpha,
                        double *y) {
  size_t w = b + 1;
  for (size_t j = 0; j < n; j++) {
    const double *c = AB + j * w;
    double xj = alpha * x[j], t = c[0] * xj;
    for (size_t i = j + 1; i < n && i <= j + b; i++) {
      y[i] += c[i - j] * xj;
      t += c[i - j] * alpha * x[i];
    }
    y[j] += t;
  }
}

void mhf__band_symv(size_t n, size_t b, const double *AB, const double *x, double *y) {
  for (size_t i = 0; i < n; i++)
    y[i] = 0.0;
  mhf__band_symv_acc(n, b, AB, x, 1.0, y);
}

double mhf__band_quad(size_t n, size_t b, const double *AB, const double *x) {
  size_t w = b + 1;
  double s = 0.0;
  for (size_t j = 0; j < n; j++) {
    const double *c = AB + j * w;
    double t = 0.0;
    for (size_t i = j + 1; i < n && i <= j + b; i++)
      t += c[i - j] * x[i];
    s += (2.0 * t + c[0] * x[j]) * x[j];
  }
  return s;
}
