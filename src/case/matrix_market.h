/* matrix_market.h - a small, strict reader of Matrix Market files (real
 * matrices, coordinate or array, general or symmetric) for the case reader:
 * `structure.mass: {matrix_market: M.mtx}` (docs/case-format.md).
 *
 * Internal. Everything it allocates is proportional to the file's length,
 * whatever sizes the file declares, so a hostile file cannot make it
 * allocate without bound. Every error names the file, the line and the
 * column (MHF_EINPUT), as the case reader's do.
 */
#ifndef MHF_CASE_MATRIX_MARKET_H
#define MHF_CASE_MATRIX_MARKET_H

#include <stddef.h>

#include "mhf/error.h"

/* one stored entry: 0-based row and column, its value, the line it is on */
typedef struct mhf__mm_entry {
  size_t row, col;
  double val;
  long line;
} mhf__mm_entry;

typedef struct mhf__mm {
  size_t rows, cols;
  int symmetric;    /* the file holds the lower triangle of a symmetric matrix */
  int array;        /* the file was in array (dense) format */
  long size_line;   /* the line of the size line */
  size_t nnz;       /* stored entries (array format: its nonzero ones) */
  mhf__mm_entry *e; /* sorted by column, then row (owned) */
} mhf__mm;

/* Parse text (len bytes) of a file called `name` in messages. Square or
 * not; rows and columns at most max_dim. On success *out holds the stored
 * entries (free with mhf__mm_free). Refused, each with its own message: a
 * missing or unknown banner, the fields integer, pattern and complex, the
 * symmetries skew-symmetric and hermitian, a missing or malformed size line,
 * sizes above max_dim, an index out of range, an entry above the diagonal of
 * a symmetric file, an entry given twice, NaN, Inf and numbers out of range,
 * text after an entry, more or fewer entries than declared, NUL bytes and
 * lines over 1024 characters. Errors: MHF_EINPUT, MHF_ENOMEM. */
int mhf__mm_parse(const char *name, const char *text, size_t len, size_t max_dim, mhf__mm *out,
                  mhf_error *err);

/* mhf__mm_parse of the file at path (at most 1 GiB). Errors as
 * mhf__read_file (MHF_EIO when it cannot be opened) and mhf__mm_parse. */
int mhf__mm_read(const char *path, size_t max_dim, mhf__mm *out, mhf_error *err);

/* A file stored as general must be symmetric to rel times its largest
 * entry: the first entry (i, j) whose mirror differs by more is an error at
 * its line. Symmetric files pass. Cost O(nnz log nnz). */
int mhf__mm_check_symmetric(const mhf__mm *m, const char *name, double rel, mhf_error *err);

/* The matrix into A (rows x cols, column-major, zeroed first); a symmetric
 * file fills both triangles. */
void mhf__mm_to_dense(const mhf__mm *m, double *A);

/* NULL-safe; leaves *m empty. */
void mhf__mm_free(mhf__mm *m);

#endif
