/* fuzz_matrix_market.c - libFuzzer target: the Matrix Market reader
 * (src/case/matrix_market.c) on any bytes.
 *
 * The reader must return a status (never crash, leak, read out of bounds
 * or hit undefined behaviour); on failure a located one-line message and
 * nothing held; on success entries inside the declared sizes, finite,
 * sorted without duplicates, on or below the diagonal of a symmetric file.
 * The symmetry check and the dense copy run on small results.
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "case/matrix_market.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  mhf__mm m;
  mhf_error err;
  int rc = mhf__mm_parse("fuzz.mtx", (const char *)data, size, 20000, &m, &err);
  if (rc != MHF_OK) {
    if (m.e != NULL || err.code != rc || err.line < 1 || err.col < 1 || strchr(err.message, '\n') ||
        err.message[0] == '\0')
      __builtin_trap();
    return 0;
  }
  for (size_t k = 0; k < m.nnz; k++) {
    const mhf__mm_entry *e = &m.e[k];
    if (e->row >= m.rows || e->col >= m.cols || !isfinite(e->val) ||
        (m.symmetric && e->row < e->col))
      __builtin_trap();
    if (k > 0 &&
        (e->col < m.e[k - 1].col || (e->col == m.e[k - 1].col && e->row <= m.e[k - 1].row)))
      __builtin_trap();
  }
  (void)mhf__mm_check_symmetric(&m, "fuzz.mtx", 1e-9, &err);
  if (m.rows * m.cols <= 4096) {
    double *A = malloc(m.rows * m.cols * sizeof *A);
    if (A)
      mhf__mm_to_dense(&m, A);
    free(A);
  }
  mhf__mm_free(&m);
  return 0;
}
