/* fuzz_spectrum.c - libFuzzer target: the spectrum file parser
 * (mhf_spectrum_parse, docs/design.md).
 *
 * Any bytes, as a SPEC file held in memory. The parser must return a status
 * (never crash, leak, read out of bounds or hit undefined behaviour) and, on
 * failure, a one-line message; on success the spec must be consistent.
 * Relative record paths start at a folder that does not exist; synthetic
 * motions are generated (their size is bounded by the case reader's
 * limits). Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "mhf/design.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mhf_spectrum_spec *s = NULL;
  mhf_error err;
  int rc = mhf_spectrum_parse("fuzz.yaml", "/nonexistent-mhf-fuzz", (const char *)data, size, NULL,
                              &s, &err);
  if (rc != MHF_OK) {
    if (s != NULL || err.code != rc || strchr(err.message, '\n') || err.message[0] == '\0')
      __builtin_trap(); /* the error contract: *out NULL, code set, one non-empty line */
    return 0;
  }
  /* a suite may have no record that loads (each run keeps its error) */
  if (!s || (!s->record && !s->suite) || s->nperiods == 0 || s->nparams == 0 || s->nruns == 0 ||
      (s->record && !(s->pga > 0)))
    __builtin_trap();
  for (size_t k = 0; k < s->nperiods; k++)
    if (!(s->periods[k] > 0) || (k && !(s->periods[k] > s->periods[k - 1])))
      __builtin_trap();
  for (size_t q = 0; q < s->nparams; q++)
    if (!(s->params[q] >= 0) || !isfinite(s->params[q]))
      __builtin_trap();
  mhf_spectrum_destroy(s);
  return 0;
}
