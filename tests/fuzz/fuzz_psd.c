/* fuzz_psd.c - libFuzzer target: the PSD table reader
 * (mhf_psd_table_parse, the `table` of a case's excitation.psd and of a
 * synthetic motion, docs/stochastic.md) on any bytes.
 *
 * The reader must return a status (never crash, leak, read out of bounds
 * or hit undefined behaviour) and, on failure, a located one-line message
 * with the PSD left as it was; on success a table of at least two points
 * at increasing finite frequencies >= 0 with finite values >= 0, which the
 * PSD's validation accepts unless they are all zero, and whose evaluation,
 * breaks and upper limit are finite and consistent. Build: cmake -DMHF_FUZZ=ON with clang
 * (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/psd.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mhf_psd p;
  memset(&p, 0, sizeof p);
  p.model = MHF_PSD_TABLE;
  p.duration = 10.0;
  mhf_error err;
  mhf_error_clear(&err);
  int rc = mhf_psd_table_parse("fuzz.csv", (const char *)data, size, &p, &err);
  if (rc != MHF_OK) {
    if (err.code != rc || err.message[0] == '\0' || strchr(err.message, '\n') || p.ntab ||
        p.tab_w || p.tab_phi || (rc == MHF_EINPUT && (err.line < 1 || err.col < 1)))
      __builtin_trap();
    return 0;
  }
  if (p.ntab < 2 || !p.tab_w || !p.tab_phi)
    __builtin_trap();
  for (size_t k = 0; k < p.ntab; k++)
    if (!isfinite(p.tab_w[k]) || !(p.tab_w[k] >= 0) || !isfinite(p.tab_phi[k]) ||
        !(p.tab_phi[k] >= 0) || (k && !(p.tab_w[k] > p.tab_w[k - 1])))
      __builtin_trap();
  int zero = 1;
  for (size_t k = 0; k < p.ntab; k++)
    zero &= p.tab_phi[k] == 0;
  if ((mhf_psd_validate(&p, &err) == MHF_OK) == zero) /* a table zero everywhere is refused */
    __builtin_trap();
  double up = mhf_psd_upper(&p);
  if (up != p.tab_w[p.ntab - 1])
    __builtin_trap();
  for (int k = 0; k <= 16; k++) {
    double v = mhf_psd_eval(&p, up * k / 16.0);
    if (!isfinite(v) || v < 0)
      __builtin_trap();
  }
  size_t nb = mhf_psd_breaks(&p, NULL, 0);
  if (nb > p.ntab)
    __builtin_trap();
  double *w = malloc((nb ? nb : 1) * sizeof *w);
  if (w) {
    if (mhf_psd_breaks(&p, w, nb) != nb)
      __builtin_trap();
    for (size_t k = 0; k < nb; k++)
      if (!(w[k] > 0) || (k && !(w[k] > w[k - 1])))
        __builtin_trap();
  }
  free(w);
  mhf_psd_clear(&p);
  return 0;
}
