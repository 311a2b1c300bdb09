/* band.h - symmetric band matrices in lower band storage, for the sparse
 * path of the stepper (issue 23, docs/scale.md): entry (i, j), j <= i <=
 * j + b, of an n x n matrix of half-bandwidth b is AB[(i - j) + j (b + 1)]
 * (LAPACK's 'L' band layout, ldab = b + 1). The factor of mhf__band_chol
 * keeps L's off-diagonal entries there and 1 / L(j, j) in the diagonal
 * slot, so that a solve multiplies instead of dividing; for b = 1 (a
 * chain) it is L D L^T, without square roots (1 / d_j and the multipliers
 * in the slots). The factor is read by mhf__band_solve only. Costs: factor
 * O(n b^2), solve and product O(n b). Internal.
 *
 * Thread safety: the functions keep no state. */
#ifndef MHF_BAND_H
#define MHF_BAND_H

#include <stddef.h>

/* The half-bandwidth of a dense n x n column-major matrix: the largest
 * |i - j| with A(i, j) != 0 (0 for a diagonal or zero matrix). */
size_t mhf__band_width(const double *A, size_t n);

/* The lower band (half-bandwidth b >= A's) of dense symmetric A: AB gets
 * (b + 1) n entries (the slots past the last row zero). */
void mhf__band_from_dense(const double *A, size_t n, size_t b, double *AB);

/* AB += w l l^T for a row l that is zero outside [lo, hi), hi - lo <= b
 * + 1, given by its entries there: l[0 .. hi - lo) (entry lo + k at l[k]). */
void mhf__band_add_outer(size_t n, size_t b, double *AB, const double *l, size_t lo, size_t hi,
                         double w);

/* The same restricted to A's columns p and after. */
void mhf__band_add_outer_from(size_t n, size_t b, double *AB, const double *l, size_t lo, size_t hi,
                              double w, size_t p);

/* Cholesky L L^T of the band in place (the layout above). Returns 0, or 1
 * when a pivot is not above rtol times its diagonal entry (rtol = 0: not
 * positive definite, or a NaN). */
int mhf__band_chol(size_t n, size_t b, double *AB, double rtol);

/* The factor's columns p .. n-1, the ones before p factored already (AB
 * holds the factor before p and A from p): refactoring after a change of
 * A's columns p and after only. */
int mhf__band_chol_from(size_t n, size_t b, double *AB, double rtol, size_t p);

/* Solve L L^T x = x in place with mhf__band_chol's factor. */
void mhf__band_solve(size_t n, size_t b, const double *L, double *x);

/* y = A x (y set; x and y distinct). */
void mhf__band_symv(size_t n, size_t b, const double *AB, const double *x, double *y);

/* y += alpha A x. */
void mhf__band_symv_acc(size_t n, size_t b, const double *AB, const double *x, double alpha,
                        double *y);

/* x^T A x. */
double mhf__band_quad(size_t n, size_t b, const double *AB, const double *x);

#endif
