/* fuzz_record.c - libFuzzer target: the record readers (mhf_record_parse).
 *
 * Built once per format (FUZZ_FORMAT = MHF_RECORD_AUTO, _AT2, _SINGLE,
 * _TWO_COLUMN, _CSV). The first byte of the input chooses the options (dt
 * given or not, a column, the scale), the rest is the file. The reader must
 * return a status, never crash, leak or misbehave; on success every sample
 * is finite and dt positive.
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "mhf/record.h"

#ifndef FUZZ_FORMAT
#define FUZZ_FORMAT MHF_RECORD_AUTO
#endif

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  static const double dts[4] = {0.0, 0.01, 0.02, 0.005};
  static const double scales[4] = {1.0, -100.0, 980.665, 1e300};
  mhf_record_options o = {FUZZ_FORMAT, 0.0, 1.0, 0};
  if (size > 0) {
    unsigned b = data[0];
    o.dt = dts[b & 3];
    o.column = (int)((b >> 2) & 3);
    o.scale = scales[(b >> 4) & 3];
    data++;
    size--;
  }
  mhf_record *r = NULL;
  mhf_error err;
  int rc = mhf_record_parse("fuzz.rec", (const char *)data, size, &o, &r, &err);
  if (rc != MHF_OK) {
    if (r != NULL || err.code != rc || err.message[0] == '\0' || strchr(err.message, '\n'))
      __builtin_trap();
    return 0;
  }
  if (!r || !(r->dt > 0) || !isfinite(r->dt) || r->npts == 0 || !r->a)
    __builtin_trap();
  for (size_t k = 0; k < r->npts; k++)
    if (!isfinite(r->a[k]))
      __builtin_trap();
  mhf_record_destroy(r);
  return 0;
}
