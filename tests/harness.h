/* harness.h - a tiny test harness: each check prints one PASS/FAIL line
 * with both values and the tolerance; NaN never passes. A test program
 * ends with `return mhf_test_summary();` (exit 0 all passed, 1 a failure).
 * Tests that cannot run (missing shared data) call mhf_test_skip(), which
 * exits with 77 (ctest SKIP_RETURN_CODE). */
#ifndef MHF_TEST_HARNESS_H
#define MHF_TEST_HARNESS_H

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static int mhf_test_failed_ = 0, mhf_test_passed_ = 0;

static void mhf_test_report_(int ok, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  printf("%s: ", ok ? "PASS" : "FAIL");
  vprintf(fmt, ap);
  printf("\n");
  va_end(ap);
  if (ok)
    mhf_test_passed_++;
  else
    mhf_test_failed_++;
}

/* |got - want| <= tol * |want| (tol relative; want == 0 -> absolute) */
static int check_rel(const char *what, double got, double want, double tol) {
  double err = want != 0 ? fabs(got - want) / fabs(want) : fabs(got);
  int ok = isfinite(got) && err <= tol;
  mhf_test_report_(ok, "%s: got %.12g want %.12g rel err %.3g (tol %.3g)", what, got, want, err,
                   tol);
  return ok;
}

static int check_abs(const char *what, double got, double want, double tol) {
  double err = fabs(got - want);
  int ok = isfinite(got) && err <= tol;
  mhf_test_report_(ok, "%s: got %.12g want %.12g abs err %.3g (tol %.3g)", what, got, want, err,
                   tol);
  return ok;
}

static int check_true(const char *what, int cond) {
  mhf_test_report_(cond != 0, "%s", what);
  return cond != 0;
}

static int check_le(const char *what, double got, double bound) {
  int ok = isfinite(got) && got <= bound;
  mhf_test_report_(ok, "%s: %.6g <= %.6g", what, got, bound);
  return ok;
}

static void mhf_test_skip(const char *why) {
  printf("SKIP: %s\n", why);
  exit(77);
}

/* ../shared/data/records relative to the source tree, as CMake passes it. */
static const char *mhf_test_records_dir(void) {
#ifdef MHF_TEST_RECORDS_DIR
  struct stat st;
  if (stat(MHF_TEST_RECORDS_DIR, &st) == 0 && S_ISDIR(st.st_mode))
    return MHF_TEST_RECORDS_DIR;
#endif
  return NULL;
}

static int mhf_test_summary(void) {
  printf("%d passed, %d failed\n", mhf_test_passed_, mhf_test_failed_);
  return mhf_test_failed_ ? 1 : 0;
}

#endif
