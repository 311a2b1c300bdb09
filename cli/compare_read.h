/* compare_read.h - the history reader of `mhf compare` (cli/compare.c): a
 * text file of numbers (an mhf history CSV, another program's CSV, an
 * OpenSees recorder file) as a table, its columns by name or number, and
 * the checks of its times against a run. Apart from the rest of the CLI
 * so that tests/fuzz/fuzz_compare.c can build it alone; nothing here
 * prints or exits (errors go into an mhf_error). */
#ifndef MHF_CLI_COMPARE_READ_H
#define MHF_CLI_COMPARE_READ_H

#include <stddef.h>

#include "mhf/error.h"

#define CMP_MAX_COLS 4096
#define CMP_MAX_BYTES ((size_t)1 << 31)

/* A table of numbers read from a text file. */
typedef struct cmp_table {
  const char *path;
  size_t ncol, nrow;
  char **names; /* ncol header names, or NULL without a header */
  double *v;    /* nrow x ncol, row-major */
  long *line;   /* the file line of each row */
  long header_line;
} cmp_table;

/* Read path as a table. comma: -1 auto (comma if the first line has one),
 * header: -1 auto (when the first field of the first line is not a number).
 * Lines that are empty or start with # or % are skipped. On success the
 * table has at least one row (values finite, every row ncol wide). Errors
 * name the file, line and column (MHF_EINPUT), or MHF_EIO, MHF_ENOMEM; the
 * table is then empty. */
int cmp_table_read(const char *path, int comma, int header, cmp_table *t, mhf_error *err);
/* Free what the table holds (an empty table is harmless). */
void cmp_table_free(cmp_table *t);
/* Column by header name, or by 1-based number (not checked against ncol);
 * -1 if no such name, -2 for a number that is not a positive integer. */
long cmp_table_col(const cmp_table *t, const char *spec);
/* s is a whole finite number: 0 (into *v), else -1. */
int cmp_parse_num(const char *s, double *v);
/* OTHER's times into tt (ot->nrow): its time column tcol, or (tcol -1) the
 * run's step dt from 0; they must increase (else MHF_EINPUT at the row). */
int cmp_other_times(const cmp_table *ot, long tcol, double dt, double *tt, mhf_error *err);
/* The overlap [t0, t1] of the run's grid (rows r0 .. r0 + m - 1 of rt) and
 * OTHER (times tt); fewer than two run rows in it is MHF_EINPUT. */
int cmp_overlap(const cmp_table *rt, const cmp_table *ot, const double *tt, size_t *r0, size_t *m,
                double *t0, double *t1, mhf_error *err);

#endif
