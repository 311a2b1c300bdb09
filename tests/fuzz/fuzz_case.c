/* fuzz_case.c - libFuzzer target: the case parser (mhf_case_parse).
 *
 * Any bytes, as a case file held in memory. The parser must return a status
 * (never crash, leak, read out of bounds or hit undefined behaviour) and, on
 * failure, a one-line message; on success the case must be consistent.
 * Relative record paths start at a folder that does not exist, so the
 * target reads no file unless the input names an absolute path.
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "mhf/case.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mhf_case *cs = NULL;
  mhf_error err;
  int rc = mhf_case_parse("fuzz.yaml", "/nonexistent-mhf-fuzz", (const char *)data, size, NULL, &cs,
                          &err);
  if (rc != MHF_OK) {
    if (cs != NULL || err.code != rc || strchr(err.message, '\n') || err.message[0] == '\0')
      __builtin_trap(); /* the error contract: *out NULL, code set, one non-empty line */
    return 0;
  }
  if (!cs || !cs->model || cs->model->n == 0 || !cs->y0 || !cs->v0)
    __builtin_trap();
  if (cs->record && cs->record->npts && !cs->record->a)
    __builtin_trap();
  mhf_case_destroy(cs);
  return 0;
}
