/* fuzz_suite.c - libFuzzer target: the suite file reader (mhf_suite_read)
 * and what `mhf suite` checks before it runs anything.
 *
 * The input up to its first NUL byte is the suite file (s.yaml), the rest
 * a records CSV (r.csv) beside it; both are written to a private temporary
 * folder holding, from the start, small case files a suite may name: c.yaml
 * (2 DOFs, one damper), b.yaml (a baseline of the same shape) and c1.yaml
 * (1 DOF: storey heights of the wrong count). Then, as mhf suite's setup:
 * the case (its record not read), mhf_suite_check, the baseline case and
 * the plans of the runs; no record is read and nothing runs. Every step
 * must return a status (never crash, leak, read out of bounds or hit
 * undefined behaviour), a failure a one-line message and nothing held, a
 * success a consistent suite.
 * Build: cmake -DMHF_FUZZ=ON with clang (docs/robustness.md). */
#include <ctype.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "fuzz_tmp.h"
#include "mhf/suite.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);

static char suite_path[128], csv_path[128];

static const char case2[] =
    "structure:\n"
    "  mass: [1.0, 1.0]\n"
    "  stiffness: [[200, -100], [-100, 100]]\n"
    "  damping: {modal: 0.02}\n"
    "dampers:\n"
    "  - {name: d1, law: mhf, mu: 0.2, gain: 5.0, L: [1, 0]}\n"
    "excitation:\n"
    "  ground: {record: nowhere.txt, format: single, dt: 0.02}\n"
    "analysis: {duration: 2.0}\n";
static const char base2[] =
    "structure:\n"
    "  mass: [1.0, 1.0]\n"
    "  stiffness: [[200, -100], [-100, 100]]\n"
    "  damping: {modal: 0.02}\n"
    "dampers:\n"
    "  - {name: d1, law: coulomb, mu: 0.2, gain: 5.0, L: [1, 0]}\n"
    "excitation:\n"
    "  synthetic: {pga: 1, duration: 1, dt: 0.01}\n";
static const char case1[] =
    "structure: {mass: [1.0], stiffness: [[39.5]]}\n"
    "dampers:\n"
    "  - {name: d1, law: mhf, mu: 0.2, gain: 0.0, L: [1.0]}\n"
    "excitation:\n"
    "  ground: {record: nowhere.txt, format: single, dt: 0.02}\n";

static void setup(void) {
  fuzz_make_dir("suite");
  snprintf(suite_path, sizeof suite_path, "%s/s.yaml", fuzz_dir);
  snprintf(csv_path, sizeof csv_path, "%s/r.csv", fuzz_dir);
  const char *names[] = {"c.yaml", "b.yaml", "c1.yaml"};
  const char *texts[] = {case2, base2, case1};
  for (int k = 0; k < 3; k++) {
    char p[160];
    snprintf(p, sizeof p, "%s/%s", fuzz_dir, names[k]);
    if (fuzz_write_file(p, texts[k], strlen(texts[k])))
      __builtin_trap();
  }
}

/* the error contract: a status, one non-empty line, located when the input is bad */
static void check_error(int rc, const mhf_error *err) {
  if (rc != err->code || err->message[0] == '\0' || strchr(err->message, '\n'))
    __builtin_trap();
  if (rc == MHF_EINPUT && (err->line < 1 || err->col < 1 || err->file[0] == '\0'))
    __builtin_trap();
}

static int valid_name(const char *s) {
  if (!*s || *s == '.')
    return 0;
  for (; *s; s++)
    if (!isalnum((unsigned char)*s) && !strchr("._+-", *s))
      return 0;
  return 1;
}

static void check_suite(const mhf_suite *s) {
  if (s->nrecords == 0 || !s->records || s->nintensities == 0 || !s->intensities ||
      !s->case_path[0] || !(s->duration >= 0) || (s->storey_heights && s->nheights == 0))
    __builtin_trap();
  if (s->baseline == MHF_SUITE_BASELINE_CASE && !s->baseline_path[0])
    __builtin_trap();
  for (size_t i = 0; i < s->nintensities; i++) {
    if (!(s->intensities[i] > 0))
      __builtin_trap();
    for (size_t j = 0; j < i; j++)
      if (s->intensities[i] == s->intensities[j])
        __builtin_trap();
  }
  for (size_t k = 0; k < s->nheights; k++)
    if (!(s->storey_heights[k] > 0))
      __builtin_trap();
  for (size_t i = 0; i < s->nrecords; i++) {
    const mhf_suite_record *r = &s->records[i];
    if (!valid_name(r->name) || !r->where || r->line < 1 || r->col < 1 ||
        (!r->synthetic && !r->record[0]))
      __builtin_trap();
    for (size_t j = 0; j < i && s->nrecords <= 2000; j++)
      if (strcmp(r->name, s->records[j].name) == 0)
        __builtin_trap();
  }
}

/* mhf suite's setup after the suite is read: the cases, the check, the plans */
static void check_cases(const mhf_suite *s) {
  mhf_case_options copt = {NULL, 0, 1};
  mhf_case *cs = NULL, *bcs = NULL;
  mhf_error err;
  int rc = mhf_case_read(s->case_path, &copt, &cs, &err);
  if (rc) {
    if (cs)
      __builtin_trap();
    check_error(rc, &err);
    return;
  }
  if ((rc = mhf_suite_check(s, cs, &err))) {
    check_error(rc, &err);
    goto done;
  }
  if (s->baseline == MHF_SUITE_BASELINE_CASE &&
      (rc = mhf_case_read(s->baseline_path, &copt, &bcs, &err))) {
    check_error(rc, &err);
    goto done;
  }
  mhf_suite_plan *plan = mhf_suite_plan_create(s, cs, bcs, 1, 1, &err);
  if (!plan) {
    check_error(err.code, &err);
    goto done;
  }
  const mhf_suite_layout *lay = mhf_suite_plan_layout(plan);
  if (lay->n != cs->model->n || lay->nv == 0)
    __builtin_trap();
  mhf_suite_method m[MHF_SUITE_NMETHODS];
  size_t nm = mhf_suite_methods(s, 1, 1, m);
  if (nm == 0 || nm > MHF_SUITE_NMETHODS)
    __builtin_trap();
  for (size_t k = 0; k < nm; k++) {
    int b = mhf_suite_baseline_of(s, m[k]);
    if (b >= (int)MHF_SUITE_NMETHODS || !mhf_suite_method_name(m[k]))
      __builtin_trap();
  }
  mhf_suite_plan_destroy(plan);
done:
  mhf_case_destroy(bcs);
  mhf_case_destroy(cs);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  if (!fuzz_dir[0])
    setup();
  const uint8_t *nul = memchr(data, 0, size);
  size_t ns = nul ? (size_t)(nul - data) : size;
  if (fuzz_write_file(suite_path, data, ns))
    __builtin_trap();
  if (nul) {
    if (fuzz_write_file(csv_path, nul + 1, size - ns - 1))
      __builtin_trap();
  } else
    remove(csv_path);
  mhf_suite *s = NULL;
  mhf_error err;
  int rc = mhf_suite_read(suite_path, &s, &err);
  if (rc) {
    if (s)
      __builtin_trap();
    check_error(rc, &err);
    return 0;
  }
  check_suite(s);
  check_cases(s);
  mhf_suite_destroy(s);
  return 0;
}
