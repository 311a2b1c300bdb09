/* suite_stats.c - the summaries of a record suite (mhf/suite.h): the
 * statistics of a set of peaks, and the normalised criteria of a run
 * against its baseline after Ohtori, Christenson, Spencer and Dyke (2004),
 * "Benchmark control problems for seismically excited nonlinear
 * buildings", J. Eng. Mech. 130(4): J1-J3 peak ratios, J4-J6 RMS ratios,
 * J11 the peak control force over the seismic weight, J12 the peak device
 * stroke over the baseline's peak displacement. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/suite.h"

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y ? 1 : 0;
}

void mhf_suite_statistics(const double *x, size_t count, double *scratch, mhf_suite_stat *out) {
  out->count = count;
  if (count == 0) {
    out->median = out->log_std = out->mean = out->min = out->max = NAN;
    return;
  }
  memcpy(scratch, x, count * sizeof(double));
  qsort(scratch, count, sizeof(double), cmp_double);
  out->min = scratch[0];
  out->max = scratch[count - 1];
  out->median =
      count % 2 ? scratch[count / 2] : 0.5 * (scratch[count / 2 - 1] + scratch[count / 2]);
  /* sums in sorted order: the same bits whatever order the runs finished in */
  double s = 0.0;
  for (size_t k = 0; k < count; k++)
    s += scratch[k];
  out->mean = s / (double)count;
  out->log_std = NAN;
  if (count >= 2 && scratch[0] > 0) {
    double ls = 0.0;
    for (size_t k = 0; k < count; k++)
      ls += log(scratch[k]);
    double lm = ls / (double)count, ss = 0.0;
    for (size_t k = 0; k < count; k++)
      ss += (log(scratch[k]) - lm) * (log(scratch[k]) - lm);
    out->log_std = sqrt(ss / (double)(count - 1));
  }
}

static const char *const crit_names[MHF_SUITE_NJ] = {"J1", "J2", "J3",  "J4",
                                                     "J5", "J6", "J11", "J12"};

const char *mhf_suite_criterion_name(size_t j) {
  return j < MHF_SUITE_NJ ? crit_names[j] : "unknown";
}

/* max over a key's entries; NaN when it has none */
static double kmax(const mhf_suite_layout *lay, const double *v, mhf_suite_key k) {
  if (!v || lay->len[k] == 0)
    return NAN;
  double m = v[lay->off[k]];
  for (size_t i = 1; i < lay->len[k]; i++)
    if (v[lay->off[k] + i] > m)
      m = v[lay->off[k] + i];
  return m;
}

static double ratio(double a, double b) {
  return isnan(a) || isnan(b) || b == 0 ? NAN : a / b;
}

void mhf_suite_criteria(const mhf_suite_layout *lay, const double *peak, const double *rms,
                        const double *base_peak, const double *base_rms, double weight, double *J) {
  J[0] = ratio(kmax(lay, peak, MHF_SUITE_DRIFT), kmax(lay, base_peak, MHF_SUITE_DRIFT));
  J[1] =
      ratio(kmax(lay, peak, MHF_SUITE_ACCELERATION), kmax(lay, base_peak, MHF_SUITE_ACCELERATION));
  J[2] = ratio(kmax(lay, peak, MHF_SUITE_BASE_SHEAR), kmax(lay, base_peak, MHF_SUITE_BASE_SHEAR));
  J[3] = ratio(kmax(lay, rms, MHF_SUITE_DRIFT), kmax(lay, base_rms, MHF_SUITE_DRIFT));
  J[4] = ratio(kmax(lay, rms, MHF_SUITE_ACCELERATION), kmax(lay, base_rms, MHF_SUITE_ACCELERATION));
  J[5] = ratio(kmax(lay, rms, MHF_SUITE_BASE_SHEAR), kmax(lay, base_rms, MHF_SUITE_BASE_SHEAR));
  J[6] = weight > 0 ? ratio(kmax(lay, peak, MHF_SUITE_FORCE), weight) : NAN;
  J[7] =
      ratio(kmax(lay, peak, MHF_SUITE_DEFORMATION), kmax(lay, base_peak, MHF_SUITE_DISPLACEMENT));
}
