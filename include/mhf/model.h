/* mhf/model.h - the structure and its dampers (MODEL.md section 1-2, E1-E7).
 *
 *   M y'' + C y' + K y + sum_i L_i^T f_i = -M r a_g(t)                 (E1)
 *
 * All matrices are n x n, column-major (LAPACK order), element (i, j) at
 * [i + j * n]. Units are whatever the case file used; nothing is converted.
 * C is the inherent damping only; viscous dampers are kept as dampers and
 * folded in by the analyses that need them (mhf_model_damping_total).
 */
#ifndef MHF_MODEL_H
#define MHF_MODEL_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_law {
  MHF_LAW_MHF = 0, /* N = g |P[delta]|                (E3-E5)      */
  MHF_LAW_REID,    /* N = e |delta|  (gain = e)                    */
  MHF_LAW_COULOMB, /* N constant     (gain = N)                    */
  MHF_LAW_VISCOUS, /* f = c delta'   (gain = c; mu unused)         */
  MHF_LAW_OFF      /* f = 0                                        */
} mhf_law;

/* Name of a law as written in case files ("mhf", "reid", ...). */
MHF_API const char *mhf_law_name(mhf_law law);

#define MHF_NAME_MAX 64

typedef struct mhf_damper {
  char name[MHF_NAME_MAX];
  mhf_law law;
  double mu;              /* friction coefficient                          */
  double gain;            /* g (mhf), e (reid), N (coulomb), c (viscous)   */
  double *L;              /* length n: delta = L y                         */
  double count;           /* identical devices in parallel (>= 1)          */
  double tau;             /* actuator time constant (E6); 0 = none         */
  double brace_stiffness; /* connector k_b per device (E7); 0 = rigid      */
  double n_min;           /* floor of the contact force N                  */
} mhf_damper;

typedef struct mhf_model {
  size_t n;            /* degrees of freedom                    */
  double *M, *K, *C;   /* n x n column-major; C may be all zero */
  double *r;           /* influence vector of the ground motion */
  size_t nd;           /* number of dampers                     */
  mhf_damper *dampers; /* nd entries                            */
} mhf_model;

/* Allocate a model with n DOFs and nd dampers; matrices and vectors zeroed,
 * r all ones, every damper law MHF_LAW_OFF with count 1. NULL on failure
 * (err filled). Cost O(n^2 + nd n). */
MHF_API mhf_model *mhf_model_create(size_t n, size_t nd, mhf_error *err);

/* Free a model; NULL is harmless. */
MHF_API void mhf_model_destroy(mhf_model *m);

/* Deep copy; NULL on failure. */
MHF_API mhf_model *mhf_model_copy(const mhf_model *m, mhf_error *err);

/* Check symmetry, finiteness, M positive definite, K positive semidefinite,
 * damper parameters. MHF_OK or MHF_EINPUT with a message. */
MHF_API int mhf_model_validate(const mhf_model *m, mhf_error *err);

/* C_total = C + sum over viscous dampers of count * c * L^T L, into out
 * (n x n, column-major, caller-allocated). */
MHF_API void mhf_model_damping_total(const mhf_model *m, double *out);

#ifdef __cplusplus
}
#endif
#endif
