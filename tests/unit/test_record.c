/* test_record.c - record readers (mhf/record.h, docs/records.md).
 *
 * Three kinds of check:
 *  - small files under tests/data/records/ written for these tests, one per
 *    header style, line ending and error case, with the values known;
 *  - in-memory texts for edge cases (locale, overflow, options);
 *  - the real records in ../shared/data/records/ against the npts, dt, PGA
 *    and t(PGA) stated in its SOURCES.md (skipped, saying so, when absent).
 * Values are compared exactly where the file holds short decimals that
 * strtod reads to the nearest double (both sides are the same literal).
 */
#include <locale.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "harness.h"
#include "mhf/record.h"

#ifndef MHF_TEST_SOURCE_DIR
#define MHF_TEST_SOURCE_DIR "."
#endif
#define DATA MHF_TEST_SOURCE_DIR "/tests/data/records/"

/* dt read from text and from a literal: the same decimal, so equal up to
 * the rounding of (t_last - t_0) / (n - 1) for a time column. */
#define DT_TOL 1e-12

static const double VALS[10] = {0.00630,  0.00364, -0.00099, 0.00428,  0.00758,
                                -0.31882, 0.00682, 0.00277,  -0.00128, 0.00368};

static mhf_record_options opts(mhf_record_format f, double dt, double scale, int column) {
  mhf_record_options o = {f, dt, scale, column};
  return o;
}

static mhf_record *read_ok(const char *what, const char *path, mhf_record_options o) {
  mhf_record *r = NULL;
  mhf_error e;
  mhf_error_clear(&e);
  int rc = mhf_record_read(path, &o, &r, &e);
  char buf[2200];
  if (rc) {
    mhf_error_format(&e, buf, sizeof buf);
    check_true(what, 0);
    printf("      unexpected error: %s\n", buf);
    return NULL;
  }
  return r;
}

/* Expect failure with code, line (-1: any) and a message containing each of
 * the NULL-terminated fragments. */
static void expect_error(const char *what, int rc, const mhf_error *e, int code, long line,
                         const char *const *frags) {
  char buf[2200], w[300];
  mhf_error_format(e, buf, sizeof buf);
  snprintf(w, sizeof w, "%s: fails with code %d (got %d): %s", what, code, rc, buf);
  check_true(w, rc == code && e->code == code);
  if (line >= 0) {
    snprintf(w, sizeof w, "%s: error on line %ld (got %ld)", what, line, e->line);
    check_true(w, e->line == line);
  }
  for (size_t k = 0; frags && frags[k]; k++) {
    snprintf(w, sizeof w, "%s: message mentions '%s'", what, frags[k]);
    check_true(w, strstr(e->message, frags[k]) != NULL);
  }
  snprintf(w, sizeof w, "%s: message is one line", what);
  check_true(w, strchr(e->message, '\n') == NULL && strchr(e->message, '\r') == NULL);
}

static void expect_read_error(const char *what, const char *path, mhf_record_options o, int code,
                              long line, const char *const *frags) {
  mhf_record *r = (mhf_record *)1;
  mhf_error e;
  mhf_error_clear(&e);
  int rc = mhf_record_read(path, &o, &r, &e);
  expect_error(what, rc, &e, code, line, frags);
  char w[300];
  snprintf(w, sizeof w, "%s: *out is NULL after an error", what);
  check_true(w, r == NULL);
  if (rc == MHF_EINPUT) {
    snprintf(w, sizeof w, "%s: error names the file", what);
    check_true(w, strcmp(e.file, path) == 0);
  }
  if (rc == MHF_OK)
    mhf_record_destroy(r);
}

static void expect_parse_error(const char *what, const char *text, mhf_record_options o, int code,
                               long line, long col, const char *const *frags) {
  mhf_record *r = NULL;
  mhf_error e;
  mhf_error_clear(&e);
  int rc = mhf_record_parse("mem", text, strlen(text), &o, &r, &e);
  expect_error(what, rc, &e, code, line, frags);
  if (col >= 0) {
    char w[300];
    snprintf(w, sizeof w, "%s: error at column %ld (got %ld)", what, col, e.col);
    check_true(w, e.col == col);
  }
  mhf_record_destroy(r);
}

static mhf_record *parse_ok(const char *what, const char *text, mhf_record_options o) {
  mhf_record *r = NULL;
  mhf_error e;
  mhf_error_clear(&e);
  int rc = mhf_record_parse("mem", text, strlen(text), &o, &r, &e);
  if (rc) {
    char buf[2200];
    check_true(what, 0);
    printf("      unexpected error: %s\n", mhf_error_format(&e, buf, sizeof buf));
    return NULL;
  }
  return r;
}

static void check_vals(const char *what, const mhf_record *r, const double *want, size_t n,
                       double scale) {
  char w[200];
  snprintf(w, sizeof w, "%s: npts %zu (got %zu)", what, n, r ? r->npts : 0);
  if (!check_true(w, r && r->npts == n))
    return;
  size_t bad = n;
  for (size_t k = 0; k < n && bad == n; k++)
    if (r->a[k] != want[k] * scale)
      bad = k;
  snprintf(w, sizeof w, "%s: every sample equals the value written (first mismatch %zu)", what,
           bad);
  check_true(w, bad == n);
}

/* ---- the hand-written files ------------------------------------------------ */

static void test_at2_styles(void) {
  struct {
    const char *file;
    size_t n;
    double dt;
  } cases[] = {{"at2_old_peer.AT2", 10, 0.02},
               {"at2_numbers_first.AT2", 10, 0.005},
               {"at2_nospace_crlf.AT2", 10, 0.005},
               {"at2_nga_west2.AT2", 12, 0.01}};
  double v12[12];
  memcpy(v12, VALS, sizeof VALS);
  v12[10] = 0.001;
  v12[11] = -0.002;
  for (size_t k = 0; k < 4; k++) {
    char path[512];
    snprintf(path, sizeof path, DATA "%s", cases[k].file);
    mhf_record *r = read_ok(cases[k].file, path, opts(MHF_RECORD_AUTO, 0, 0, 0));
    if (!r)
      continue;
    char w[200];
    snprintf(w, sizeof w, "%s: detected as AT2", cases[k].file);
    check_true(w, r->format == MHF_RECORD_AT2 && r->dt_source == MHF_RECORD_DT_HEADER);
    snprintf(w, sizeof w, "%s: dt", cases[k].file);
    check_rel(w, r->dt, cases[k].dt, DT_TOL);
    check_vals(cases[k].file, r, v12, cases[k].n, 1.0);
    snprintf(w, sizeof w, "%s: path recorded", cases[k].file);
    check_true(w, strcmp(r->path, path) == 0);
    mhf_record_destroy(r);
    /* forced AT2 reads the same */
    r = read_ok(cases[k].file, path, opts(MHF_RECORD_AT2, cases[k].dt, -2.0, 0));
    if (r) {
      snprintf(w, sizeof w, "%s (format at2, dt given and agreeing, scale -2)", cases[k].file);
      check_vals(w, r, v12, cases[k].n, -2.0);
    }
    mhf_record_destroy(r);
  }
}

static void test_at2_errors(void) {
  const char *f1[] = {"NPTS = 10", "9 values", NULL};
  expect_read_error("NPTS larger than the data", DATA "at2_npts_mismatch.AT2",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 5, f1);
  const char *f2[] = {"not a number", "0.0075", NULL};
  /* "0.0075" is a whole number; the file is cut inside a line and then lacks values */
  const char *f2b[] = {"NPTS = 10", "5 values", NULL};
  (void)f2;
  expect_read_error("truncated file", DATA "at2_truncated.AT2", opts(MHF_RECORD_AUTO, 0, 0, 0),
                    MHF_EINPUT, 5, f2b);
  const char *f3[] = {"999999999", "more than", NULL};
  expect_read_error("absurd NPTS refused", DATA "at2_absurd_npts.AT2",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 4, f3);
  const char *f4[] = {"not a number", "0.0x364", NULL};
  mhf_error e;
  mhf_record *r = NULL;
  mhf_record_options o = opts(MHF_RECORD_AUTO, 0, 0, 0);
  mhf_error_clear(&e);
  int rc = mhf_record_read(DATA "at2_bad_token.AT2", &o, &r, &e);
  expect_error("bad token", rc, &e, MHF_EINPUT, 5, f4);
  check_abs("bad token: column", (double)e.col, 14, 0);
  const char *f5[] = {"DT 0.02", "0.01", NULL};
  expect_read_error("dt option disagreeing with the header", DATA "at2_old_peer.AT2",
                    opts(MHF_RECORD_AUTO, 0.01, 0, 0), MHF_EINPUT, 4, f5);
  const char *f6[] = {"no NPTS/DT header", NULL};
  expect_read_error("format at2 on a CSV", DATA "csv_header.csv", opts(MHF_RECORD_AT2, 0, 0, 0),
                    MHF_EINPUT, -1, f6);
  const char *f7[] = {"NPTS = 3", "4 values", NULL};
  expect_parse_error("NPTS smaller than the data", "a\nb\nc\nNPTS= 3, DT= .01 SEC\n1 2\n3 4\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 4, 7, f7);
  const char *f8[] = {"not a finite number", NULL};
  expect_parse_error("NaN in an AT2 body", "a\nb\nc\nNPTS= 3, DT= .01 SEC\n1 NaN 3\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 5, 3, f8);
  expect_parse_error("Inf in an AT2 body", "a\nb\nc\nNPTS= 3, DT= .01 SEC\n1 2\n-inf\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 6, 1, f8);
  const char *f9[] = {"out of the range", NULL};
  expect_parse_error("1e999 in an AT2 body", "a\nb\nc\nNPTS= 2, DT= .01 SEC\n1 1e999\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 5, 3, f9);
  const char *f10[] = {"positive", NULL};
  expect_parse_error("DT zero", "a\nb\nc\nNPTS= 2, DT= 0 SEC\n1 2\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 4, -1, f10);
  const char *f11[] = {"column 2", NULL};
  expect_parse_error("column on an AT2 file", "a\nb\nc\nNPTS= 2, DT= .1 SEC\n1 2\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 2), MHF_EUSAGE, -1, -1, f11);
  /* Fortran D exponent and a header-only AT2 */
  r = parse_ok("D exponent", "a\nb\nc\nNPTS= 2, DT= .1 SEC\n1.5D-02 -2.0d+01\n",
               opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r) {
    check_abs("D exponent: a[0]", r->a[0], 1.5e-2, 0);
    check_abs("D exponent: a[1]", r->a[1], -20.0, 0);
  }
  mhf_record_destroy(r);
  const char *f12[] = {"NPTS = 2", "0 values", NULL};
  expect_parse_error("header only", "a\nb\nc\nNPTS= 2, DT= .1 SEC\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, -1, -1, f12);
}

static void test_columns(void) {
  mhf_record *r;
  char w[200];
  /* single column, CRLF, no final newline: dt must be given */
  const char *f1[] = {"does not state the sample step", "dt", NULL};
  expect_read_error("single column without dt", DATA "single_crlf.txt",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, -1, f1);
  r = read_ok("single column", DATA "single_crlf.txt", opts(MHF_RECORD_AUTO, 0.02, 100, 0));
  if (r) {
    /* the file has 3 decimals */
    double want[10];
    for (int k = 0; k < 10; k++)
      want[k] = round(VALS[k] * 1000) / 1000;
    size_t bad = 10;
    for (size_t k = 0; k < 10 && bad == 10; k++)
      if (fabs(r->a[k] - want[k] * 100) > 1e-12)
        bad = k;
    check_true("single column CRLF: 10 values scaled by 100", r->npts == 10 && bad == 10);
    check_true(
        "single column: format single, dt from the option",
        r->format == MHF_RECORD_SINGLE && r->dt_source == MHF_RECORD_DT_OPTION && r->dt == 0.02);
  }
  mhf_record_destroy(r);

  /* two-column with a header row of names and comments */
  r = read_ok("two-column", DATA "two_column.txt", opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r) {
    check_vals("two-column", r, VALS, 10, 1.0);
    check_true("two-column: format and dt source",
               r->format == MHF_RECORD_TWO_COLUMN && r->dt_source == MHF_RECORD_DT_TIME_COLUMN);
    check_rel("two-column: dt from the time column", r->dt, 0.01, DT_TOL);
    check_rel("two-column: t0 is the first time", r->t0, 0.01, DT_TOL);
  }
  mhf_record_destroy(r);
  r = read_ok("two-column, dt given and agreeing", DATA "two_column.txt",
              opts(MHF_RECORD_TWO_COLUMN, 0.01, 0, 0));
  mhf_record_destroy(r);
  const char *f2[] = {"0.02", "time column", NULL};
  expect_read_error("two-column, dt given and disagreeing", DATA "two_column.txt",
                    opts(MHF_RECORD_AUTO, 0.02, 0, 0), MHF_EINPUT, -1, f2);
  const char *f3[] = {"uniformly spaced", "0.055", NULL};
  expect_read_error("two-column, non-uniform", DATA "two_column_nonuniform.txt",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 7, f3);
  /* a step just inside / outside the tolerance (relative 1e-6 of dt) */
  r = parse_ok("steps within 1e-7 relative", "0 1\n0.1 2\n0.20000001 3\n0.3 4\n",
               opts(MHF_RECORD_AUTO, 0, 0, 0));
  mhf_record_destroy(r);
  expect_parse_error("a step 1e-5 relative off", "0 1\n0.1 2\n0.200001 3\n0.3 4\n",
                     opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 3, 1, NULL);
  const char *f4[] = {"increasing time", NULL};
  expect_parse_error("time going backwards", "0 1\n0.1 2\n0.05 3\n", opts(MHF_RECORD_AUTO, 0, 0, 0),
                     MHF_EINPUT, 3, 1, f4);

  /* CSV */
  r = read_ok("CSV with header", DATA "csv_header.csv", opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r) {
    check_vals("CSV with header", r, VALS, 10, 1.0);
    check_true("CSV: format csv", r->format == MHF_RECORD_CSV);
    check_rel("CSV: dt", r->dt, 0.02, DT_TOL);
  }
  mhf_record_destroy(r);
  r = read_ok("CSV semicolon, trailing ;, CRLF", DATA "csv_semicolon.csv",
              opts(MHF_RECORD_CSV, 0.01, 0, 0));
  if (r)
    check_vals("CSV semicolon", r, VALS, 10, 1.0);
  mhf_record_destroy(r);
  const char *f5[] = {"3 columns", "column", NULL};
  expect_read_error("CSV with 3 columns and no column", DATA "csv_three.csv",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, -1, f5);
  r = read_ok("CSV column 3", DATA "csv_three.csv", opts(MHF_RECORD_AUTO, 0, 0, 3));
  if (r) {
    check_vals("CSV column 3", r, VALS, 10, -2.0);
    check_rel("CSV column 3: dt from column 1", r->dt, 0.005, DT_TOL);
  }
  mhf_record_destroy(r);
  const char *f6[] = {"column 4", "3 columns", NULL};
  expect_read_error("CSV column 4 of 3", DATA "csv_three.csv", opts(MHF_RECORD_AUTO, 0, 0, 4),
                    MHF_EINPUT, -1, f6);
  const char *f7[] = {"1 values on this line", NULL};
  expect_read_error("ragged CSV", DATA "ragged.csv", opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 3,
                    f7);
  const char *f8[] = {"decimal comma", NULL};
  expect_parse_error("decimal comma in a ; CSV", "t;a\n0;0,5\n", opts(MHF_RECORD_AUTO, 0, 0, 0),
                     MHF_EINPUT, 2, 3, f8);
  const char *f9[] = {"empty field", NULL};
  expect_parse_error("empty CSV field", "0,,1\n", opts(MHF_RECORD_AUTO, 0.1, 0, 0), MHF_EINPUT, 1,
                     -1, f9);

  /* comments, a stream of 4 per line, dt from a comment */
  r = read_ok("comment stream", DATA "comments_stream.dat", opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r) {
    check_vals("comment stream", r, VALS, 10, 1.0);
    check_true("comment stream: dt from the comment",
               r->dt_source == MHF_RECORD_DT_COMMENT && r->dt == 0.02);
  }
  mhf_record_destroy(r);
  const char *f10[] = {"comment", "0.02", NULL};
  expect_read_error("dt option disagreeing with a comment", DATA "comments_stream.dat",
                    opts(MHF_RECORD_AUTO, 0.01, 0, 0), MHF_EINPUT, 1, f10);

  /* two acceleration columns (Kobe-like): auto needs a column */
  const char *f11[] = {"not an increasing time", "column", NULL};
  expect_read_error("two value columns without column", DATA "two_accel_columns.txt",
                    opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 4, f11);
  for (int col = 1; col <= 2; col++) {
    r = read_ok("two value columns, column given", DATA "two_accel_columns.txt",
                opts(MHF_RECORD_AUTO, 0, 0, col));
    if (!r)
      continue;
    double want[10];
    for (int k = 0; k < 10; k++) {
      char b[32];
      snprintf(b, sizeof b, "%.2E", col == 1 ? VALS[k] * 1000 : -VALS[k] * 500);
      want[k] = strtod(b, NULL);
    }
    snprintf(w, sizeof w, "two value columns, column %d", col);
    check_vals(w, r, want, 10, 1.0);
    snprintf(w, sizeof w, "two value columns, column %d: dt 0.005 from the %% comment", col);
    check_true(w, r->dt == 0.005 && r->dt_source == MHF_RECORD_DT_COMMENT);
    mhf_record_destroy(r);
  }

  /* empty and comment-only files, a missing file, a folder */
  const char *f12[] = {"empty", NULL};
  expect_read_error("empty file", DATA "empty.txt", opts(MHF_RECORD_AUTO, 0.01, 0, 0), MHF_EINPUT,
                    -1, f12);
  const char *f13[] = {"no data", NULL};
  expect_read_error("comments only", DATA "comments_only.txt", opts(MHF_RECORD_AUTO, 0.01, 0, 0),
                    MHF_EINPUT, -1, f13);
  const char *f14[] = {"cannot open", NULL};
  expect_read_error("missing file", DATA "no_such_file.AT2", opts(MHF_RECORD_AUTO, 0, 0, 0),
                    MHF_EIO, -1, f14);
  expect_read_error("a folder", DATA, opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EIO, -1, NULL);
}

static void test_memory_edge_cases(void) {
  mhf_record *r;
  /* CR-only line ends, BOM, blank lines, a header row of names */
  r = parse_ok("BOM, CR line ends",
               "\xEF\xBB\xBF"
               "acc\r1\r\r2\r3",
               opts(MHF_RECORD_AUTO, 0.5, 0, 0));
  if (r) {
    double want[3] = {1, 2, 3};
    check_vals("BOM, CR line ends", r, want, 3, 1.0);
  }
  mhf_record_destroy(r);
  const char *f1[] = {"overflows", NULL};
  expect_parse_error("scaled value overflowing", "1\n2\n1e300\n",
                     opts(MHF_RECORD_AUTO, 0.1, 1e10, 0), MHF_EINPUT, 3, 1, f1);
  const char *f2[] = {"not a number", "abc", NULL};
  expect_parse_error("junk after the data", "1\n2\nabc\n", opts(MHF_RECORD_AUTO, 0.1, 0, 0),
                     MHF_EINPUT, 3, 1, f2);
  expect_parse_error("hex float refused", "1\n0x1p3\n", opts(MHF_RECORD_AUTO, 0.1, 0, 0),
                     MHF_EINPUT, 2, 1, f2 + 2);
  expect_parse_error("number glued to text", "1\n2.5abc\n", opts(MHF_RECORD_AUTO, 0.1, 0, 0),
                     MHF_EINPUT, 2, 1, NULL);
  const char *f3[] = {"dt", NULL};
  expect_parse_error("negative dt option", "1\n", opts(MHF_RECORD_AUTO, -1, 0, 0), MHF_EUSAGE, -1,
                     -1, f3);
  expect_parse_error("negative column", "1\n", opts(MHF_RECORD_AUTO, 0.1, 0, -1), MHF_EUSAGE, -1,
                     -1, NULL);
  const char *f4[] = {"only the last line", NULL};
  expect_parse_error("stream with a short middle line", "1 2 3\n4 5\n6 7 8\n",
                     opts(MHF_RECORD_AUTO, 0.1, 0, 0), MHF_EINPUT, 2, -1, f4);
  r = parse_ok("format single accepts any count per line", "1 2 3\n4 5\n6 7 8\n",
               opts(MHF_RECORD_SINGLE, 0.1, 0, 0));
  if (r) {
    double want[8] = {1, 2, 3, 4, 5, 6, 7, 8};
    check_vals("format single, ragged", r, want, 8, 1.0);
  }
  mhf_record_destroy(r);
  const char *f5[] = {"increases like a time", NULL};
  expect_parse_error("3-column table misread as a stream", "0 1 2\n0.1 3 4\n0.2 5 6\n0.3 7 8\n",
                     opts(MHF_RECORD_AUTO, 0.1, 0, 0), MHF_EINPUT, -1, -1, f5);
  r = parse_ok("whitespace table, column 2", "0 1 2\n0.1 3 4\n0.2 5 6\n0.3 7 8\n",
               opts(MHF_RECORD_AUTO, 0, 0, 2));
  if (r) {
    double want[4] = {1, 3, 5, 7};
    check_vals("whitespace table, column 2", r, want, 4, 1.0);
    check_rel("whitespace table: dt from column 1", r->dt, 0.1, DT_TOL);
  }
  mhf_record_destroy(r);
  /* format names */
  check_true("format_parse: names",
             mhf_record_format_parse("auto") == MHF_RECORD_AUTO &&
                 mhf_record_format_parse("AT2") == MHF_RECORD_AT2 &&
                 mhf_record_format_parse("single") == MHF_RECORD_SINGLE &&
                 mhf_record_format_parse("two-column") == MHF_RECORD_TWO_COLUMN &&
                 mhf_record_format_parse("csv") == MHF_RECORD_CSV);
  check_true("format_parse: unknown and NULL", mhf_record_format_parse("xml") == -1 &&
                                                   mhf_record_format_parse(NULL) == -1 &&
                                                   mhf_record_format_parse("") == -1);
  for (int f = MHF_RECORD_AUTO; f <= MHF_RECORD_CSV; f++)
    check_true("format_name round trip",
               mhf_record_format_parse(mhf_record_format_name((mhf_record_format)f)) == f);
  /* create / destroy */
  mhf_error e;
  mhf_error_clear(&e);
  mhf_record *c = mhf_record_create(5, 0.01, &e);
  check_true("create: zeroed", c && c->npts == 5 && c->a && c->a[4] == 0 && c->dt == 0.01);
  mhf_record_destroy(c);
  check_true("create: bad dt refused", mhf_record_create(5, 0, &e) == NULL && e.code == MHF_EUSAGE);
  check_true("create: absurd npts refused",
             mhf_record_create((size_t)MHF_RECORD_NPTS_MAX + 1, 0.01, &e) == NULL);
  mhf_record_destroy(NULL);
  check_true("destroy(NULL) is harmless", 1);
}

/* The same parse under a decimal-comma locale. */
static int set_comma_locale(void) {
  const char *names[] = {"de_DE.UTF-8", "de_DE.utf8", "de_DE", "fr_FR.UTF-8", "nl_NL.UTF-8", NULL};
  for (int k = 0; names[k]; k++)
    if (setlocale(LC_ALL, names[k]) && strcmp(localeconv()->decimal_point, ",") == 0)
      return 1;
  /* none installed: build de_DE into the test's folder if localedef can */
  mkdir("mhf_test_locales", 0755);
  if (system("localedef -i de_DE -f UTF-8 mhf_test_locales/de_DE.UTF-8 >/dev/null 2>&1") != 0)
    return 0;
  setenv("LOCPATH", "mhf_test_locales", 1);
  return setlocale(LC_ALL, "de_DE.UTF-8") && strcmp(localeconv()->decimal_point, ",") == 0;
}

static void test_locale(void) {
  if (!set_comma_locale()) {
    printf(
        "SKIP (check only): no decimal-comma locale installed and localedef could not make "
        "one; the C-locale parsing under a foreign locale is not checked\n");
    setlocale(LC_ALL, "C");
    return;
  }
  char probe[16];
  snprintf(probe, sizeof probe, "%.1f", 0.5);
  printf("      locale %s, 0.5 prints as '%s'\n", setlocale(LC_NUMERIC, NULL), probe);
  mhf_record *r = read_ok("AT2 under a decimal-comma locale", DATA "at2_old_peer.AT2",
                          opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r) {
    check_vals("AT2 under a decimal-comma locale", r, VALS, 10, 1.0);
    check_rel("AT2 under a decimal-comma locale: dt", r->dt, 0.02, DT_TOL);
  }
  mhf_record_destroy(r);
  r = read_ok("CSV under a decimal-comma locale", DATA "csv_header.csv",
              opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (r)
    check_vals("CSV under a decimal-comma locale", r, VALS, 10, 1.0);
  mhf_record_destroy(r);
  check_true("the caller's locale is restored after parsing",
             strcmp(localeconv()->decimal_point, ",") == 0);
  setlocale(LC_ALL, "C");
}

/* ---- search path ----------------------------------------------------------- */

static void test_resolve(void) {
  char out[MHF_RECORD_PATH_MAX];
  mhf_error e;
  mhf_error_clear(&e);
  const char *dirs[] = {"/nonexistent/a", MHF_TEST_SOURCE_DIR "/tests/data/records", NULL};
  int rc = mhf_record_resolve("csv_header.csv", "/nonexistent/case", dirs, 2, out, sizeof out, &e);
  check_true("resolve: found in the second search folder",
             rc == MHF_OK && strcmp(out, DATA "csv_header.csv") == 0);
  rc = mhf_record_resolve("csv_header.csv", MHF_TEST_SOURCE_DIR "/tests/data/records/", dirs, 2,
                          out, sizeof out, &e);
  check_true("resolve: the case folder comes first (trailing / handled)",
             rc == MHF_OK && strcmp(out, DATA "csv_header.csv") == 0);
  rc = mhf_record_resolve(DATA "csv_header.csv", "/nonexistent/case", NULL, 0, out, sizeof out, &e);
  check_true("resolve: absolute path as given",
             rc == MHF_OK && strcmp(out, DATA "csv_header.csv") == 0);
  rc = mhf_record_resolve("missing.AT2", "/nonexistent/case", dirs, 2, out, sizeof out, &e);
  const char *f[] = {"missing.AT2", "/nonexistent/case/missing.AT2", "/nonexistent/a/missing.AT2",
                     "/tests/data/records/missing.AT2", NULL};
  expect_error("resolve: missing lists every place", rc, &e, MHF_EIO, -1, f);
  rc = mhf_record_resolve("/nonexistent/x.AT2", "/case", dirs, 2, out, sizeof out, &e);
  const char *f2[] = {"/nonexistent/x.AT2", NULL};
  expect_error("resolve: missing absolute", rc, &e, MHF_EIO, -1, f2);
  check_true("resolve: absolute path not searched in the folders",
             strstr(e.message, "/case") == NULL);
  rc = mhf_record_resolve("records", MHF_TEST_SOURCE_DIR "/tests/data", NULL, 0, out, sizeof out,
                          &e);
  check_true("resolve: a folder is not a record", rc == MHF_EIO);
  char small[8];
  rc = mhf_record_resolve("csv_header.csv", MHF_TEST_SOURCE_DIR "/tests/data/records", NULL, 0,
                          small, sizeof small, &e);
  check_true("resolve: too small a buffer is an error", rc == MHF_EUSAGE);
}

/* ---- the real records (../shared/data/records/SOURCES.md) -------------------- */

static void peak(const mhf_record *r, double *pga, size_t *at) {
  size_t ip = 0;
  for (size_t k = 1; k < r->npts; k++)
    if (fabs(r->a[k]) > fabs(r->a[ip]))
      ip = k;
  *pga = r->a[ip];
  *at = ip;
}

static void test_real_records(const char *dir) {
  struct {
    const char *file;
    mhf_record_format want_fmt;
    double dt_opt;
    int column;
    size_t npts;
    double dt, pga;
    size_t ipga;
    double tpga; /* from SOURCES.md: t0 + index dt */
  } cases[] = {
      {"elcentro_1940_ns_chopra.AT2", MHF_RECORD_AT2, 0, 0, 1559, 0.02, -0.31882, 101, 2.02},
      {"I-ELC180.AT2", MHF_RECORD_AT2, 0, 0, 4000, 0.01, -0.3128806, 215, 2.15},
      {"RSN6_IMPVALL.I_I-ELC180.AT2", MHF_RECORD_AT2, 0, 0, 5372, 0.01, -0.2807955, 218, 2.18},
      {"ARL360.at2", MHF_RECORD_AT2, 0, 0, 2000, 0.02, 0.3080574, 255, 5.10},
      {"RSN753_LOMAP_CLS000.AT2", MHF_RECORD_AT2, 0, 0, 7997, 0.005, 0.6447264, 525, 2.625},
      {"RSN77_SFERN_PUL164.AT2", MHF_RECORD_AT2, 0, 0, 4172, 0.01, 1.219037, 775, 7.75},
      {"elcentro_1940_ns_chopra_notebooks.dat", MHF_RECORD_SINGLE, 0, 0, 1560, 0.02, -0.31882, 101,
       2.02},
      {"elcentro_1940_ns_chopra_appendix6.csv", MHF_RECORD_CSV, 0, 0, 1560, 0.02, -0.31882, 102,
       2.04},
      {"elcentro_1940_s00e_caltech_m_s2.txt", MHF_RECORD_SINGLE, 0.02, 0, 2689, 0.02, 3.417, 107,
       2.14},
      {"kobe_1995_jma_fn_fp_cm_s2.txt", MHF_RECORD_CSV, 0, 1, 6000, 0.005, -825, 1708, 8.54},
      {"kobe_1995_jma_fn_fp_cm_s2.txt", MHF_RECORD_CSV, 0, 2, 6000, 0.005, 619, 1691, 8.455},
  };
  /* SOURCES.md gives the PGA to the digits shown; the files hold more */
  const double pga_tol = 5e-6;
  for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
    char path[2048], w[300];
    snprintf(path, sizeof path, "%s/%s", dir, cases[k].file);
    mhf_record *r =
        read_ok(cases[k].file, path, opts(MHF_RECORD_AUTO, cases[k].dt_opt, 0, cases[k].column));
    if (!r)
      continue;
    const char *nm = cases[k].file;
    snprintf(w, sizeof w, "%s (column %d): format %s (got %s)", nm, cases[k].column,
             mhf_record_format_name(cases[k].want_fmt), mhf_record_format_name(r->format));
    check_true(w, r->format == cases[k].want_fmt);
    snprintf(w, sizeof w, "%s: npts", nm);
    check_abs(w, (double)r->npts, (double)cases[k].npts, 0);
    snprintf(w, sizeof w, "%s: dt", nm);
    check_rel(w, r->dt, cases[k].dt, DT_TOL);
    double pga;
    size_t ip;
    peak(r, &pga, &ip);
    snprintf(w, sizeof w, "%s: PGA (signed)", nm);
    check_rel(w, pga, cases[k].pga, pga_tol);
    snprintf(w, sizeof w, "%s: index of PGA", nm);
    check_abs(w, (double)ip, (double)cases[k].ipga, 0);
    snprintf(w, sizeof w, "%s: t(PGA)", nm);
    check_abs(w, r->t0 + (double)ip * r->dt, cases[k].tpga, 1e-9);
    mhf_record_destroy(r);
  }
  /* the files' particular traits */
  char path[2048];
  snprintf(path, sizeof path, "%s/elcentro_1940_s00e_caltech_m_s2.txt", dir);
  const char *f1[] = {"dt", NULL};
  expect_read_error("caltech single column without dt", path, opts(MHF_RECORD_AUTO, 0, 0, 0),
                    MHF_EINPUT, -1, f1);
  snprintf(path, sizeof path, "%s/kobe_1995_jma_fn_fp_cm_s2.txt", dir);
  const char *f2[] = {"not an increasing time", "column", NULL};
  expect_read_error("kobe without column", path, opts(MHF_RECORD_AUTO, 0, 0, 0), MHF_EINPUT, 5, f2);
  snprintf(path, sizeof path, "%s/elcentro_1940_ns_chopra_appendix6.csv", dir);
  mhf_record *r =
      read_ok("chopra CSV, scale g -> cm/s^2", path, opts(MHF_RECORD_AUTO, 0.02, 980.665, 0));
  if (r) {
    double pga;
    size_t ip;
    peak(r, &pga, &ip);
    check_rel("chopra CSV: PGA in cm/s^2", pga, -312.7, 2e-4);
  }
  mhf_record_destroy(r);
  /* the three Chopra copies hold the same numbers */
  mhf_record *a = NULL, *b = NULL, *c = NULL;
  snprintf(path, sizeof path, "%s/elcentro_1940_ns_chopra.AT2", dir);
  a = read_ok("chopra AT2", path, opts(MHF_RECORD_AUTO, 0, 0, 0));
  snprintf(path, sizeof path, "%s/elcentro_1940_ns_chopra_notebooks.dat", dir);
  b = read_ok("chopra dat", path, opts(MHF_RECORD_AUTO, 0, 0, 0));
  snprintf(path, sizeof path, "%s/elcentro_1940_ns_chopra_appendix6.csv", dir);
  c = read_ok("chopra csv", path, opts(MHF_RECORD_AUTO, 0, 0, 0));
  if (a && b && c && a->npts == 1559 && b->npts == 1560 && c->npts == 1560) {
    size_t bad = 0;
    for (size_t k = 0; k < 1559; k++)
      bad += a->a[k] != b->a[k] || a->a[k] != c->a[k + 1];
    check_true("chopra AT2 = dat[0..1558] = csv[1..1559] sample for sample", bad == 0);
    check_true("chopra dat's extra sample is a trailing zero, csv's a leading zero",
               b->a[1559] == 0 && c->a[0] == 0);
  }
  mhf_record_destroy(a);
  mhf_record_destroy(b);
  mhf_record_destroy(c);
}

int main(void) {
  test_at2_styles();
  test_at2_errors();
  test_columns();
  test_memory_edge_cases();
  test_resolve();
  const char *dir = mhf_test_records_dir();
  if (dir)
    test_real_records(dir);
  else
    printf("SKIP (part): ../shared/data/records is absent; the real-record checks did not run\n");
  test_locale();
  return mhf_test_summary();
}
