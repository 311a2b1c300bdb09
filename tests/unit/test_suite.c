/* test_suite.c - the summaries and the reader of record suites
 * (mhf/suite.h): statistics against values worked by hand, criteria
 * against their definitions on made-up runs, the layout, and the suite
 * file's defaults and errors (FILE:LINE:COL). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "mhf/suite.h"

/* 1e-15: a few roundings of sums of four to six numbers */
#define TOL_ROUND 1e-15

static void test_statistics(void) {
  double x[] = {4.0, 1.0, 3.0, 2.0}, scratch[6];
  mhf_suite_stat st;
  mhf_suite_statistics(x, 4, scratch, &st);
  check_true("count 4", st.count == 4);
  check_rel("median of an even count: the mean of the middle two", st.median, 2.5, 0);
  check_rel("mean", st.mean, 2.5, 0);
  check_rel("min", st.min, 1.0, 0);
  check_rel("max", st.max, 4.0, 0);
  /* ln 1, ln 2, ln 3, ln 4: mean ln(24)/4, sample std with n - 1 */
  double l[] = {0.0, log(2.0), log(3.0), log(4.0)}, lm = log(24.0) / 4, ss = 0;
  for (int k = 0; k < 4; k++)
    ss += (l[k] - lm) * (l[k] - lm);
  check_rel("log_std: sample std of ln x (n - 1)", st.log_std, sqrt(ss / 3), TOL_ROUND);
  check_true("the input is not reordered", x[0] == 4.0 && x[1] == 1.0);
  double y[] = {5.0, 1.0, 3.0};
  mhf_suite_statistics(y, 3, scratch, &st);
  check_rel("median of an odd count: the middle one", st.median, 3.0, 0);
  double z[] = {2.0, 0.0, 1.0};
  mhf_suite_statistics(z, 3, scratch, &st);
  check_true("log_std of a set with a zero is NaN", isnan(st.log_std));
  mhf_suite_statistics(z, 1, scratch, &st);
  check_true("log_std of one value is NaN, its median the value",
             isnan(st.log_std) && st.median == 2.0);
  mhf_suite_statistics(z, 0, scratch, &st);
  check_true("no values: NaN", st.count == 0 && isnan(st.median) && isnan(st.mean));
}

static void test_criteria(void) {
  mhf_suite_layout lay;
  mhf_suite_layout_make(&lay, 2, 1, 1); /* y2 a2 d1 f1 V drift2 */
  check_true("layout: 2 + 2 + 1 + 1 + 1 + 2 values",
             lay.nv == 9 && lay.off[MHF_SUITE_BASE_SHEAR] == 6 && lay.off[MHF_SUITE_DRIFT] == 7 &&
                 lay.len[MHF_SUITE_DRIFT] == 2);
  /*              y1   y2   a1   a2   d    f    V    dr1   dr2 */
  double pk[] = {1.0, 2.0, 30., 50., 0.5, 7.0, 80., 0.01, 0.02};
  double rm[] = {0.4, 0.9, 10., 20., 0.2, 3.0, 30., 0.004, 0.003};
  double bp[] = {4.0, 8.0, 60., 40., 2.0, 0.0, 160., 0.05, 0.04};
  double br[] = {1.6, 3.0, 25., 24., 0.8, 0.0, 90., 0.01, 0.02};
  double J[MHF_SUITE_NJ];
  mhf_suite_criteria(&lay, pk, rm, bp, br, 1000.0, J);
  check_rel("J1 = max drift / max baseline drift", J[0], 0.02 / 0.05, TOL_ROUND);
  check_rel("J2 = max |a| / max baseline |a|", J[1], 50.0 / 60.0, TOL_ROUND);
  check_rel("J3 = V / baseline V", J[2], 80.0 / 160.0, TOL_ROUND);
  check_rel("J4 = max RMS drift / max baseline RMS drift", J[3], 0.004 / 0.02, TOL_ROUND);
  check_rel("J5 = max RMS a / max baseline RMS a", J[4], 20.0 / 25.0, TOL_ROUND);
  check_rel("J6 = RMS V / baseline RMS V", J[5], 30.0 / 90.0, TOL_ROUND);
  check_rel("J11 = max |f| / W", J[6], 7.0 / 1000.0, TOL_ROUND);
  check_rel("J12 = max |d| / max baseline |y|", J[7], 0.5 / 8.0, TOL_ROUND);
  mhf_suite_criteria(&lay, pk, rm, NULL, NULL, 0.0, J);
  int all_nan = 1;
  for (int j = 0; j < MHF_SUITE_NJ; j++)
    all_nan &= isnan(J[j]);
  check_true("no baseline and no weight: every J is NaN", all_nan);
  mhf_suite_layout_make(&lay, 2, 1, 0);
  double pk2[] = {1.0, 2.0, 30., 50., 0.5, 7.0, 80.};
  mhf_suite_criteria(&lay, pk2, pk2, pk2, pk2, 10.0, J);
  check_true("without drifts J1 and J4 are NaN, the others defined",
             isnan(J[0]) && isnan(J[3]) && J[1] == 1.0 && J[2] == 1.0 && J[6] == 0.7);
  check_true("criterion names", strcmp(mhf_suite_criterion_name(6), "J11") == 0 &&
                                    strcmp(mhf_suite_criterion_name(7), "J12") == 0);
}

static const char *write_tmp(const char *name, const char *text) {
  static char path[256];
  snprintf(path, sizeof path, "%s", name);
  FILE *fp = fopen(path, "w");
  fputs(text, fp);
  fclose(fp);
  return path;
}

static void test_reader(void) {
  mhf_suite *s = NULL;
  mhf_error err;
  const char *p = write_tmp("test_suite_a.yaml",
                            "case: cases/x.yaml\n"
                            "records:\n"
                            "  - {record: dir/elc.at2, scale: 981}\n"
                            "  - {synthetic: {seed: 7, pga: 100}}\n");
  int rc = mhf_suite_read(p, &s, &err);
  check_true("a minimal suite reads", rc == MHF_OK && s);
  if (s) {
    check_true("name: the file stem", strcmp(s->name, "test_suite_a") == 0);
    check_true("intensities default [1]", s->nintensities == 1 && s->intensities[0] == 1.0);
    check_true("baseline default uncontrolled", s->baseline == MHF_SUITE_BASELINE_UNCONTROLLED);
    check_true(
        "record names: the stem, synthetic-<seed>",
        strcmp(s->records[0].name, "elc") == 0 && strcmp(s->records[1].name, "synthetic-7") == 0);
    check_true("record options", s->records[0].opt.scale == 981 && s->records[1].synthetic &&
                                     s->records[1].synth.pga == 100);
    mhf_suite_method ms[MHF_SUITE_NMETHODS];
    check_true("methods: baseline, linear, nonlinear", mhf_suite_methods(s, 1, 1, ms) == 3 &&
                                                           ms[0] == MHF_SUITE_BASELINE &&
                                                           ms[2] == MHF_SUITE_NONLINEAR);
    check_true("the baseline of a case run",
               mhf_suite_baseline_of(s, MHF_SUITE_NONLINEAR) == MHF_SUITE_BASELINE &&
                   mhf_suite_baseline_of(s, MHF_SUITE_BASELINE) == -1);
  }
  mhf_suite_destroy(s);
  p = write_tmp("test_suite_b.yaml",
                "case: x.yaml\nrecords:\n  - {record: a.txt}\nbaseline: b.yaml\n"
                "intensities: [0.5, 2]\n");
  rc = mhf_suite_read(p, &s, &err);
  mhf_suite_method ms[MHF_SUITE_NMETHODS];
  check_true("a baseline case: baseline_linear, baseline_nonlinear, linear, nonlinear",
             rc == MHF_OK && s->baseline == MHF_SUITE_BASELINE_CASE &&
                 mhf_suite_methods(s, 1, 1, ms) == 4 && ms[1] == MHF_SUITE_BASELINE_NONLINEAR &&
                 mhf_suite_baseline_of(s, MHF_SUITE_LINEAR) == MHF_SUITE_BASELINE_LINEAR);
  mhf_suite_destroy(s);
  p = write_tmp("test_suite_c.yaml", "case: x.yaml\nrecords:\n  - {record: a.txt, dt: -1}\n");
  rc = mhf_suite_read(p, &s, &err);
  check_true("a bad dt: MHF_EINPUT at 3:25",
             rc == MHF_EINPUT && err.line == 3 && err.col == 25 && !s);
  p = write_tmp("test_suite_d.yaml", "case: x.yaml\nrecords:\n  - {synthetic: {sed: 1}}\n");
  rc = mhf_suite_read(p, &s, &err);
  check_true("an unknown synthetic key: 3:18 with a suggestion",
             rc == MHF_EINPUT && err.line == 3 && err.col == 18 && strstr(err.message, "'seed'"));
  remove("test_suite_a.yaml"), remove("test_suite_b.yaml"), remove("test_suite_c.yaml"),
      remove("test_suite_d.yaml");
}

int main(void) {
  test_statistics();
  test_criteria();
  test_reader();
  return mhf_test_summary();
}
