/* test_la_bounds.c - the LAPACK and BLAS calls of la.c read and write only
 * the arrays they are given: every array handed to a wrapper ends exactly
 * at a page boundary followed by an inaccessible page (mprotect PROT_NONE),
 * so any access past its end is a SIGSEGV that kills the test. Sizes up to
 * 700, where OpenBLAS's blocked paths and level-2 kernels with strided
 * vectors run (zsytrf's zgemv_n read three strides past its workspace at
 * n = 1000; la.c pads its own workspaces, this checks the caller's arrays
 * need no padding). */
#define _DEFAULT_SOURCE /* MAP_ANONYMOUS */
#include <complex.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "harness.h"
#include "base/la.h"

/* bytes ending at a page boundary, the next page inaccessible */
static void *guarded(size_t bytes, void **base, size_t *len) {
  size_t pg = (size_t)sysconf(_SC_PAGESIZE);
  size_t body = (bytes + pg - 1) / pg * pg;
  *len = body + pg;
  char *p = mmap(NULL, *len, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (p == MAP_FAILED)
    return NULL;
  mprotect(p + body, pg, PROT_NONE);
  *base = p;
  return p + body - bytes;
}

static unsigned long long rs = 12345;
static double rnd(void) {
  rs = rs * 6364136223846793005ULL + 1442695040888963407ULL;
  return (double)(rs >> 11) / 9007199254740992.0 - 0.5;
}

int main(void) {
  const size_t sizes[] = {5, 64, 130, 257, 700};
  for (size_t q = 0; q < sizeof sizes / sizeof *sizes; q++) {
    size_t n = sizes[q], nn = n * n;
    void *bk[12];
    size_t bl[12];
    double *K = guarded(nn * sizeof(double), &bk[0], &bl[0]);
    double *M = guarded(nn * sizeof(double), &bk[1], &bl[1]);
    double *w2 = guarded(n * sizeof(double), &bk[2], &bl[2]);
    double *Phi = guarded(nn * sizeof(double), &bk[3], &bl[3]);
    double *B = guarded(n * 2 * sizeof(double), &bk[4], &bl[4]);
    double complex *A = guarded(nn * sizeof(double complex), &bk[5], &bl[5]);
    double complex *lam = guarded(n * sizeof(double complex), &bk[6], &bl[6]);
    double complex *V = guarded(nn * sizeof(double complex), &bk[7], &bl[7]);
    double complex *y = guarded(n * 2 * sizeof(double complex), &bk[8], &bl[8]);
    int *ipiv = guarded(n * sizeof(int), &bk[9], &bl[9]);
    double *U = guarded(nn * sizeof(double), &bk[10], &bl[10]);
    double complex *Uc = guarded(nn * sizeof(double complex), &bk[11], &bl[11]);
    if (!K || !M || !w2 || !Phi || !B || !A || !lam || !V || !y || !ipiv || !U || !Uc) {
      mhf_test_report_(0, "n = %zu: mmap failed", n);
      continue;
    }
    /* K: a shear building (SPD, banded); M: SPD full; A = K + j S */
    memset(K, 0, nn * sizeof(double));
    for (size_t i = 0; i < n; i++) {
      K[i + i * n] = 2000 + 100 * rnd();
      if (i + 1 < n)
        K[i + (i + 1) * n] = K[(i + 1) + i * n] = -900 + 50 * rnd();
    }
    for (size_t j = 0; j < n; j++)
      for (size_t i = 0; i <= j; i++)
        M[i + j * n] = M[j + i * n] = (i == j ? 2.0 : 0.0) + 0.01 * rnd() / (1.0 + (double)(j - i));
    int ok = 1, rc;
    rc = mhf__eig_sym(K, M, n, w2, Phi);
    ok &= rc == 0;
    for (size_t i = 0; i < 2 * n; i++)
      B[i] = rnd();
    rc = mhf__solve_spd(K, n, B, 2);
    ok &= rc == 0;
    ok &= mhf__is_positive_definite(M, n) == 1;
    rc = mhf__chol_upper(M, n, U);
    ok &= rc == 0;
    memcpy(Phi, K, nn * sizeof(double));
    rc = mhf__sygst_upper(Phi, U, n);
    ok &= rc == 0;
    for (size_t k = 0; k < nn; k++)
      A[k] = K[k] + I * 0.1 * fabs(K[k]);
    rc = mhf__zgeev(n, A, lam, V);
    ok &= rc == 0;
    for (size_t k = 0; k < nn; k++)
      A[k] = K[k] + I * 0.1 * fabs(K[k]);
    for (size_t i = 0; i < 2 * n; i++)
      y[i] = rnd() + I * rnd();
    rc = mhf__zsysv(n, A, y, 2, ipiv);
    ok &= rc == 0;
    for (size_t k = 0; k < nn; k++)
      A[k] = K[k] + I * 0.1 * fabs(K[k]);
    rc = mhf__zgesv(n, A, y, 2, ipiv);
    ok &= rc == 0;
    mhf__zsym zs;
    if (mhf__zsym_init(&zs, n) == 0) {
      for (size_t k = 0; k < nn; k++)
        zs.A[k] = K[k] + I * 0.1 * fabs(K[k]);
      double rcond = 0;
      ok &= mhf__zsym_factor(&zs, &rcond) == 0 && rcond > 0;
      ok &= mhf__zsym_solve(&zs, y, 2) == 0;
      mhf__zsym_free(&zs);
    } else
      ok = 0;
    for (size_t k = 0; k < nn; k++)
      V[k] = rnd();
    mhf__trsm_upper_complex(U, n, V, n, Uc);
    mhf__zgemm('T', 'N', n, n, n, 1.0, V, n, A, n, 0.0, Uc, n);
    mhf__zsyrk_t(n, n, V, n, Uc, n);
    mhf__dgemv(n, n, K, w2, B);
    mhf_test_report_(ok, "n = %zu: every wrapper ran with guard pages after its arrays", n);
    for (int k = 0; k < 12; k++)
      munmap(bk[k], bl[k]);
  }
  return mhf_test_summary();
}
