/* test_matrix_market.c - the strict Matrix Market reader (src/case/matrix_market.c):
 * the four layouts (coordinate/array x general/symmetric) read into the
 * same dense matrix, comments, blank lines and CRLF, the symmetry check,
 * every refusal with its line and column, the text length respected, and
 * random corruptions of valid files that must give a status and a one-line
 * message, never a crash (run under the sanitizers in build-asan). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "case/matrix_market.h"
#include "harness.h"

/* the 3 x 3 matrix every layout below spells */
static const double WANT[9] = {4, -1, 0, -1, 5, -2, 0, -2, 6}; /* column-major, symmetric */

static int parse(const char *text, mhf__mm *m, mhf_error *err) {
  return mhf__mm_parse("t.mtx", text, strlen(text), 20000, m, err);
}

static void check_layout(const char *what, const char *text) {
  mhf__mm m;
  mhf_error err;
  int rc = parse(text, &m, &err);
  char w[160];
  snprintf(w, sizeof w, "%s: read (%s)", what, rc ? err.message : "ok");
  if (!check_true(w, rc == MHF_OK))
    return;
  double A[9];
  mhf__mm_to_dense(&m, A);
  double d = 0;
  for (int k = 0; k < 9; k++)
    d = fmax(d, fabs(A[k] - WANT[k]));
  snprintf(w, sizeof w, "%s: the dense matrix, max |A - want|", what);
  check_abs(w, d, 0, 0);
  snprintf(w, sizeof w, "%s: symmetric check passes", what);
  check_true(w, mhf__mm_check_symmetric(&m, "t.mtx", 1e-9, &err) == MHF_OK);
  int sorted = 1;
  for (size_t k = 1; k < m.nnz; k++)
    sorted &= m.e[k - 1].col < m.e[k].col ||
              (m.e[k - 1].col == m.e[k].col && m.e[k - 1].row < m.e[k].row);
  snprintf(w, sizeof w, "%s: entries sorted by column, then row", what);
  check_true(w, sorted);
  mhf__mm_free(&m);
}

static void layouts(void) {
  check_layout("coordinate general",
               "%%MatrixMarket matrix coordinate real general\n% a comment\n3 3 7\n"
               "1 1 4\n2 1 -1\n1 2 -1\n2 2 5\n3 2 -2\n2 3 -2\n3 3 6\n");
  check_layout("coordinate symmetric, out of order",
               "%%MatrixMarket matrix coordinate real symmetric\n3 3 5\n"
               "3 3 6.0\n2 1 -1\n1 1 4e0\n3 2 -2\n2 2 +5\n");
  check_layout("array general",
               "%%MatrixMarket matrix array real general\n3 3\n"
               "4\n-1\n0\n-1\n5\n-2\n0\n-2\n6\n");
  check_layout("array symmetric",
               "%%MatrixMarket matrix array real symmetric\n3 3\n"
               "4\n-1\n0\n5\n-2\n6");
  check_layout("upper-case header, CRLF, blank and comment lines, no final newline",
               "%%MatrixMarket MATRIX Coordinate REAL Symmetric\r\n%\r\n\r\n  3   3\t5 \r\n"
               "1 1 4\r\n\r\n% between entries\r\n2 1 -1\r\n2 2 5\r\n3 2 -2\r\n3 3 6");
  check_layout("field 'double'",
               "%%MatrixMarket matrix coordinate double symmetric\n3 3 5\n"
               "1 1 4\n2 1 -1\n2 2 5\n3 2 -2\n3 3 6\n");

  /* a rectangular general array: column-major order */
  mhf__mm m;
  mhf_error err;
  int rc = parse("%%MatrixMarket matrix array real general\n2 3\n1\n2\n3\n4\n5\n6\n", &m, &err);
  if (check_true("2 x 3 array: read", rc == MHF_OK)) {
    double A[6];
    mhf__mm_to_dense(&m, A);
    int ok = 1;
    for (int k = 0; k < 6; k++)
      ok &= A[k] == k + 1;
    check_true("2 x 3 array: column-major order", ok && m.rows == 2 && m.cols == 3);
    check_true("2 x 3 array: the symmetry check refuses a non-square matrix",
               mhf__mm_check_symmetric(&m, "t.mtx", 1e-9, &err) == MHF_EINPUT);
    mhf__mm_free(&m);
  }
  /* the parser reads len bytes, not up to the NUL */
  const char *t = "%%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 2\nGARBAGE";
  rc = mhf__mm_parse("t.mtx", t, strlen(t) - 7, 10, &m, &err);
  check_true("the text length is respected (garbage after len is not read)",
             rc == MHF_OK && m.nnz == 1 && m.e[0].val == 2);
  mhf__mm_free(&m);
  rc = parse("%%MatrixMarket matrix coordinate real general\n2 2 0\n", &m, &err);
  check_true("no entries at all: an empty (zero) matrix", rc == MHF_OK && m.nnz == 0);
  mhf__mm_free(&m);
  rc = parse("%%MatrixMarket matrix array real general\n2 2\n0\n0\n0\n0\n", &m, &err);
  check_true("an array's zeros are not stored", rc == MHF_OK && m.nnz == 0 && m.rows == 2);
  mhf__mm_free(&m);
}

/* the symmetry of general files: to rel times the largest entry */
static void symmetry(void) {
  mhf__mm m;
  mhf_error err;
  int rc = parse(
      "%%MatrixMarket matrix coordinate real general\n2 2 4\n1 1 1000\n2 1 -1\n"
      "1 2 -1.0000001\n2 2 1\n",
      &m, &err);
  check_true("general 2 x 2: read", rc == MHF_OK);
  check_true("asymmetry 1e-7 below 1e-9 * 1000: accepted",
             mhf__mm_check_symmetric(&m, "t.mtx", 1e-9, &err) == MHF_OK);
  rc = mhf__mm_check_symmetric(&m, "t.mtx", 1e-12, &err);
  check_true("asymmetry 1e-7 above 1e-12 * 1000: refused at line 4",
             rc == MHF_EINPUT && err.line == 4 && strstr(err.message, "not symmetric"));
  mhf__mm_free(&m);
  rc = parse("%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 1\n2 2 1\n1 2 0.5\n", &m,
             &err);
  rc = rc ? rc : mhf__mm_check_symmetric(&m, "t.mtx", 1e-9, &err);
  check_true("a mirror entry missing: refused at the entry's line (5), '(not given)'",
             rc == MHF_EINPUT && err.line == 5 && strstr(err.message, "(not given)"));
  mhf__mm_free(&m);
}

typedef struct bad_case {
  const char *text;
  long line, col;
  const char *msg;
} bad_case;

static void refusals(void) {
  static const char *const H = "%%MatrixMarket matrix coordinate real general\n";
  static const char *const S = "%%MatrixMarket matrix coordinate real symmetric\n";
  static const bad_case bad[] = {
      {"", 1, 1, "the file is empty"},
      {"%MatrixMarket matrix coordinate real general\n1 1 1\n1 1 1\n", 1, 1, "not a Matrix Market"},
      {"%%MatrixMarket vector coordinate real general\n", 1, 16, "only matrices"},
      {"%%MatrixMarket matrix sparse real general\n", 1, 23, "unknown format"},
      {"%%MatrixMarket matrix coordinate integer general\n", 1, 34, "'integer'"},
      {"%%MatrixMarket matrix coordinate pattern general\n", 1, 34, "'pattern'"},
      {"%%MatrixMarket matrix array complex general\n", 1, 29, "'complex'"},
      {"%%MatrixMarket matrix coordinate real hermitian\n", 1, 39, "'hermitian'"},
      {"%%MatrixMarket matrix coordinate real skew-symmetric\n", 1, 39, "'skew-symmetric'"},
      {"%%MatrixMarket matrix coordinate real\n", 1, 1, "FORMAT FIELD SYMMETRY"},
      {"%%MatrixMarket matrix coordinate real general extra\n", 1, 47, "FORMAT FIELD SYMMETRY"},
      {"H% only comments\n", 2, 1, "ends before its size line"},
      {"H2 2\n", 2, 4, "the number of entries is missing"},
      {"H2 -2 1\n", 2, 3, "number of columns must be a whole number"},
      {"H2 2 1 9\n", 2, 7, "more than 3 numbers"},
      {"H0 2 0\n", 2, 1, "it has no entries"},
      {"H20001 20001 1\n1 1 1\n", 2, 1, "at most 20000 rows"},
      {"H1000000000000000 1 1\n", 2, 1, "at most 15 digits"},
      {"H2 2 5\n", 2, 1, "only 4 places"},
      {"S2 3 1\n", 2, 1, "symmetric matrix must be square"},
      {"H2 2 1\n3 1 1\n", 3, 1, "row index 3 is out of range (1 to 2)"},
      {"H2 2 1\n1 0 1\n", 3, 3, "column index 0 is out of range"},
      {"H2 2 1\n1 1.5 1\n", 3, 3, "column index must be a whole number"},
      {"H2 2 1\n1 1\n", 3, 4, "the value is missing"},
      {"H2 2 1\n1\n", 3, 2, "the column is missing"},
      {"H2 2 1\n1 1 abc\n", 3, 5, "must be a number, not 'abc'"},
      {"H2 2 1\n1 1 1.0x\n", 3, 5, "must be a number, not '1.0x'"},
      {"H2 2 1\n1 1 nan\n", 3, 5, "finite number, not 'nan'"},
      {"H2 2 1\n1 1 -Infinity\n", 3, 5, "finite number"},
      {"H2 2 1\n1 1 1e309\n", 3, 5, "out of range"},
      {"H2 2 1\n1 1 1 1\n", 3, 7, "text after the entry"},
      {"S2 2 2\n1 1 1\n1 2 1\n", 4, 1, "above the diagonal"},
      {"H2 2 2\n1 1 1\n% c\n1 1 2\n", 5, 1, "given twice: on lines 3 and 5"},
      {"H2 2 1\n1 1 1\n2 2 1\n", 4, 1, "more entries than the 1"},
      {"H2 2 3\n1 1 1\n2 2 1\n", 4, 1, "ends after 2 of the 3 entries"},
      {"H20000 20000 400000000\n1 1 1\n", 3, 1, "ends after 1 of the 400000000"},
      {"%%MatrixMarket matrix array real symmetric\n20000 20000\n1\n", 3, 1,
       "ends after 1 of the 200010000 values"},
      {"%%MatrixMarket matrix array real general\n20000 20001\n1\n", 2, 1, "at most 20000 rows"},
      {"%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n", 5, 1,
       "ends after 3 of the 4 values"},
      {"%%MatrixMarket matrix array real general\n2 2\n1 2\n3\n4\n", 3, 3, "one value a line"},
      {"%%MatrixMarket matrix array real general\n2 2 4\n", 2, 5, "more than 2 numbers"},
  };
  for (size_t k = 0; k < sizeof bad / sizeof *bad; k++) {
    char text[512];
    const char *t = bad[k].text;
    if (t[0] == 'H' || t[0] == 'S')
      snprintf(text, sizeof text, "%s%s", t[0] == 'H' ? H : S, t + 1);
    else
      snprintf(text, sizeof text, "%s", t);
    mhf__mm m;
    mhf_error err;
    mhf_error_clear(&err);
    int rc = parse(text, &m, &err);
    int ok = rc == MHF_EINPUT && err.line == bad[k].line && err.col == bad[k].col &&
             strstr(err.message, bad[k].msg) && strcmp(err.file, "t.mtx") == 0 && m.e == NULL;
    mhf_test_report_(ok, "refused %zu (want %ld:%ld '%s'): got %d at %ld:%ld: %s", k + 1,
                     bad[k].line, bad[k].col, bad[k].msg, rc, err.line, err.col, err.message);
    mhf__mm_free(&m);
  }
  /* a NUL byte and an over-long line */
  char text[2048];
  int l = snprintf(text, sizeof text, "%s2 2 1\n1 1 1", H);
  text[l - 1] = '\0';
  mhf__mm m;
  mhf_error err;
  int rc = mhf__mm_parse("t.mtx", text, (size_t)l, 10, &m, &err);
  check_true("a NUL byte: refused at line 3",
             rc == MHF_EINPUT && err.line == 3 && strstr(err.message, "NUL byte"));
  l = snprintf(text, sizeof text, "%s2 2 1\n1 1 1", H);
  memset(text + l, ' ', 1100);
  text[l + 1100] = '\0';
  rc = parse(text, &m, &err);
  check_true("a line of 1105 characters: refused",
             rc == MHF_EINPUT && err.line == 3 && strstr(err.message, "longer than 1024"));
}

/* random byte edits of valid files: a status and one line, never a crash */
static void corruptions(void) {
  static const char *const seeds[] = {
      "%%MatrixMarket matrix coordinate real general\n% c\n3 3 4\n1 1 4\n2 1 -1\n1 2 -1\n3 3 6\n",
      "%%MatrixMarket matrix array real symmetric\n3 3\n4\n-1\n0\n5\n-2\n6\n",
  };
  static const char alphabet[] = "0123456789 \n%-+.eE\tx\r";
  uint64_t s = 12345;
  int ok = 1, parsed = 0;
  for (int it = 0; it < 20000 && ok; it++) {
    const char *seed = seeds[it % 2];
    char text[256];
    size_t len = strlen(seed);
    memcpy(text, seed, len + 1);
    int edits = 1 + it % 4;
    for (int e = 0; e < edits; e++) {
      s = s * 6364136223846793005ull + 1442695040888963407ull;
      size_t at = (size_t)(s >> 33) % len;
      char ch = alphabet[(s >> 20) % (sizeof alphabet - 1)];
      if ((s >> 10) % 3 == 0 && len > 1) { /* delete */
        memmove(text + at, text + at + 1, len - at);
        len--;
      } else
        text[at] = ch;
    }
    mhf__mm m;
    mhf_error err;
    mhf_error_clear(&err);
    int rc = mhf__mm_parse("t.mtx", text, len, 100, &m, &err);
    if (rc == MHF_OK) {
      parsed++;
      for (size_t k = 0; k < m.nnz; k++)
        ok &= m.e[k].row < m.rows && m.e[k].col < m.cols && isfinite(m.e[k].val) &&
              (!m.symmetric || m.e[k].row >= m.e[k].col);
    } else
      ok &= rc == MHF_EINPUT && err.line >= 1 && err.col >= 1 && err.message[0] &&
            !strchr(err.message, '\n') && m.e == NULL;
    if (!ok)
      printf("corrupted input %d failed the contract: %d %s\n", it, rc, err.message);
    mhf__mm_free(&m);
  }
  mhf_test_report_(ok,
                   "20000 corrupted files: every entry in range or a located one-line error "
                   "(%d still parsed)",
                   parsed);
}

int main(void) {
  layouts();
  symmetry();
  refusals();
  corruptions();
  mhf__mm_free(NULL);
  return mhf_test_summary();
}
