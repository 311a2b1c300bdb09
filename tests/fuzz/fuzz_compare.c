/* fuzz_compare.c - libFuzzer target: the history reader of `mhf compare`
 * (cli/compare_read.c) on any bytes.
 *
 * The first byte chooses what the rest is: bit 7 set, the run's history
 * (read as mhf compare reads RUN_DIR/linear.csv: comma-separated with a
 * header, first column t), against a fixed OTHER; else OTHER (bits 0-1:
 * --format auto, csv or opensees; bits 2-3: no --time-column, none, 1 or
 * t) against a fixed run. The bytes are written to a file in a private
 * temporary folder, since the reader reads files. Then what mhf compare
 * does with the tables before comparing: the time column, OTHER's times,
 * the overlap. Every step must return a status (never crash, leak, read
 * out of bounds or hit undefined behaviour); failures a located one-line
 * message and an empty table; successes consistent tables (rows of ncol
 * finite values at increasing lines, increasing times, an overlap of at
 * least two run rows inside the run).
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_tmp.h"
#include "compare_read.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char run_path[128], other_path[128], input_path[128];

static void setup(void) {
  fuzz_make_dir("compare");
  snprintf(run_path, sizeof run_path, "%s/linear.csv", fuzz_dir);
  snprintf(other_path, sizeof other_path, "%s/other.out", fuzz_dir);
  snprintf(input_path, sizeof input_path, "%s/input", fuzz_dir);
  char text[8192];
  size_t n = (size_t)snprintf(text, sizeof text, "t,y1,y2,a1,d_d1,f_d1\n");
  for (int k = 0; k <= 100; k++)
    n +=
        (size_t)snprintf(text + n, sizeof text - n, "%.2f,%g,%g,%g,%g,%g\n", 0.01 * k, sin(0.1 * k),
                         cos(0.1 * k), -sin(0.1 * k), 0.5 * sin(0.1 * k), k % 7 - 3.0);
  if (fuzz_write_file(run_path, text, n))
    __builtin_trap();
  n = 0;
  for (int k = 0; k <= 40; k++)
    n += (size_t)snprintf(text + n, sizeof text - n, "%.3f %g %g\n", 0.025 * k, sin(0.25 * k),
                          cos(0.25 * k));
  if (fuzz_write_file(other_path, text, n))
    __builtin_trap();
}

/* the error contract: a status, a located non-empty line, an empty table */
static void check_error(int rc, const mhf_error *err, const cmp_table *t) {
  if (rc != err->code || err->message[0] == '\0' || strchr(err->message, '\n'))
    __builtin_trap();
  if (rc == MHF_EINPUT && (err->line < 1 || err->col < 1))
    __builtin_trap();
  if (t && (t->names || t->v || t->line || t->nrow || t->ncol))
    __builtin_trap();
}

static void check_table(const cmp_table *t) {
  if (t->nrow == 0 || t->ncol == 0 || t->ncol > CMP_MAX_COLS || !t->v || !t->line)
    __builtin_trap();
  for (size_t c = 0; t->names && c < t->ncol; c++)
    if (!t->names[c])
      __builtin_trap();
  for (size_t r = 0; r < t->nrow; r++) {
    if (t->line[r] < 1 || (r && t->line[r] <= t->line[r - 1]) ||
        (t->names && t->line[r] <= t->header_line))
      __builtin_trap();
    for (size_t c = 0; c < t->ncol; c++)
      if (!isfinite(t->v[r * t->ncol + c]))
        __builtin_trap();
  }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!fuzz_dir[0])
    setup();
  if (size == 0)
    return 0;
  int as_run = data[0] >> 7, format = data[0] & 3, tmode = (data[0] >> 2) & 3;
  if (fuzz_write_file(input_path, data + 1, size - 1))
    __builtin_trap();
  mhf_error err;
  mhf_error_clear(&err);
  cmp_table rt, ot;
  int rc = cmp_table_read(as_run ? input_path : run_path, 1, 1, &rt, &err);
  if (rc) {
    check_error(rc, &err, &rt);
    if (!as_run)
      __builtin_trap(); /* the fixed run is good */
    return 0;
  }
  check_table(&rt);
  if (!rt.names)
    __builtin_trap();
  if (rt.ncol < 2 || strcmp(rt.names[0], "t") != 0) { /* mhf compare's check of the run */
    cmp_table_free(&rt);
    return 0;
  }
  int fcsv = !as_run && format == 1, fos = !as_run && format == 2;
  rc = cmp_table_read(as_run ? other_path : input_path,
                      fcsv  ? 1
                      : fos ? 0
                            : -1,
                      fcsv  ? 1
                      : fos ? 0
                            : -1,
                      &ot, &err);
  if (rc) {
    check_error(rc, &err, &ot);
    cmp_table_free(&rt);
    return 0;
  }
  check_table(&ot);
  if ((fcsv && !ot.names) || (fos && ot.names))
    __builtin_trap();
  long tcol = ot.names ? cmp_table_col(&ot, "t") : 0;
  if (tcol < 0)
    tcol = 0;
  const char *spec = tmode == 1 ? "none" : tmode == 2 ? "1" : tmode == 3 ? "t" : NULL;
  if (spec && !as_run)
    tcol = strcmp(spec, "none") == 0 ? -1 : cmp_table_col(&ot, spec);
  double *tt = NULL;
  double dt = rt.nrow > 1 ? rt.v[rt.ncol] - rt.v[0] : 0.0;
  if (tcol < -1 || (tcol == -1 && (!spec || strcmp(spec, "none") != 0)) || tcol >= (long)ot.ncol ||
      !(dt > 0))
    goto done;
  if (!(tt = malloc(ot.nrow * sizeof *tt)))
    goto done;
  if ((rc = cmp_other_times(&ot, tcol, dt, tt, &err))) {
    check_error(rc, &err, NULL);
    goto done;
  }
  for (size_t k = 1; k < ot.nrow; k++)
    if (!(tt[k] > tt[k - 1]))
      __builtin_trap();
  size_t r0, m;
  double t0, t1;
  if ((rc = cmp_overlap(&rt, &ot, tt, &r0, &m, &t0, &t1, &err))) {
    check_error(rc, &err, NULL);
    goto done;
  }
  if (m < 2 || r0 + m > rt.nrow)
    __builtin_trap();
done:
  free(tt);
  cmp_table_free(&rt);
  cmp_table_free(&ot);
  return 0;
}
