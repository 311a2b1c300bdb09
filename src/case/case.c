/* case.c - YAML case files -> mhf_case (see mhf/case.h, docs/case-format.md).
 *
 * The only file that includes libfyaml.h. Every scalar is read from its
 * token so errors carry the line and column; collections are located by the
 * key that introduced them. Numbers are parsed in the C locale.
 */
#include "mhf/case.h"

#include <ctype.h>
#include <errno.h>
#include <libfyaml.h>
#include <math.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/la.h"
#include "base/util.h"
#include "case/case_yaml.h"
#include "case/matrix_market.h"
#include "mhf/modal.h"

/* ---------------------------------------------------------------------- */
/* parse context and locations                                             */

typedef struct loc {
  long line, col;
} loc;

typedef struct ctx {
  const char *file;
  mhf_error *err;
  const mhf_case_options *opt;
} ctx;

static loc node_loc(struct fy_node *n, loc fallback) {
  if (!n)
    return fallback;
  if (fy_node_get_type(n) == FYNT_SCALAR) {
    struct fy_token *t = fy_node_get_scalar_token(n);
    const struct fy_mark *mk = t ? fy_token_start_mark(t) : NULL;
    if (mk)
      return (loc){mk->line + 1, mk->column + 1};
    return fallback;
  }
  /* a collection: the first scalar inside it */
  if (fy_node_get_type(n) == FYNT_SEQUENCE) {
    void *it = NULL;
    struct fy_node *c = fy_node_sequence_iterate(n, &it);
    return c ? node_loc(c, fallback) : fallback;
  }
  void *it = NULL;
  struct fy_node_pair *p = fy_node_mapping_iterate(n, &it);
  return p ? node_loc(fy_node_pair_key(p), fallback) : fallback;
}

#define FAIL(c, l, ...) \
  mhf_error_set((c)->err, MHF_EINPUT, (c)->file, (l).line, (l).col, __VA_ARGS__)

/* ---------------------------------------------------------------------- */
/* scalars                                                                 */

static int scalar_text(ctx *c, struct fy_node *n, loc at, const char *what, char *buf, size_t len) {
  if (!n || fy_node_get_type(n) != FYNT_SCALAR)
    return FAIL(c, node_loc(n, at), "%s must be a single value, not a %s", what,
                n && fy_node_get_type(n) == FYNT_SEQUENCE ? "list" : "mapping");
  size_t l = 0;
  const char *s = fy_node_get_scalar(n, &l);
  if (!s)
    s = "";
  if (l >= len)
    return FAIL(c, node_loc(n, at), "%s is too long (%zu characters, at most %zu)", what, l,
                len - 1);
  memcpy(buf, s, l);
  buf[l] = '\0';
  return MHF_OK;
}

static int get_number(ctx *c, struct fy_node *n, loc at, const char *what, double *out) {
  char buf[128];
  int rc = scalar_text(c, n, at, what, buf, sizeof buf);
  if (rc)
    return rc;
  loc l = node_loc(n, at);
  const char *s = buf;
  while (isspace((unsigned char)*s))
    s++;
  const char *lower_inf[] = {".inf",  "+.inf", "-.inf", ".Inf", "+.Inf", "-.Inf", ".INF",
                             "+.INF", "-.INF", ".nan",  ".NaN", ".NAN",  "inf",   "-inf",
                             "+inf",  "nan",   "NaN",   "Inf",  "-Inf",  "+Inf",  "infinity"};
  for (size_t k = 0; k < sizeof lower_inf / sizeof *lower_inf; k++)
    if (strcmp(s, lower_inf[k]) == 0)
      return FAIL(c, l, "%s must be a finite number, not '%s'", what, s);
  if (*s == '\0')
    return FAIL(c, l, "%s must be a number, but it is empty", what);
  double v;
  size_t used = 0;
  if (mhf__parse_double(s, &v, &used) != 0)
    return FAIL(c, l, "%s must be a number, not '%s'", what, buf);
  const char *e = s + used;
  while (isspace((unsigned char)*e))
    e++;
  if (*e != '\0')
    return FAIL(c, l, "%s must be a number, not '%s'", what, buf);
  if (!isfinite(v))
    return FAIL(c, l, "%s must be a finite number, not '%s' (out of range)", what, buf);
  *out = v;
  return MHF_OK;
}

static int get_nonneg(ctx *c, struct fy_node *n, loc at, const char *what, double *out) {
  int rc = get_number(c, n, at, what, out);
  if (rc)
    return rc;
  if (*out < 0)
    return FAIL(c, node_loc(n, at), "%s must be >= 0, not %.17g", what, *out);
  return MHF_OK;
}

static int get_positive(ctx *c, struct fy_node *n, loc at, const char *what, double *out) {
  int rc = get_number(c, n, at, what, out);
  if (rc)
    return rc;
  if (!(*out > 0))
    return FAIL(c, node_loc(n, at), "%s must be > 0, not %.17g", what, *out);
  return MHF_OK;
}

/* a whole number in [lo, hi] */
static int get_integer(ctx *c, struct fy_node *n, loc at, const char *what, double lo, double hi,
                       double *out) {
  int rc = get_number(c, n, at, what, out);
  if (rc)
    return rc;
  if (*out != floor(*out) || *out < lo || *out > hi)
    return FAIL(c, node_loc(n, at), "%s must be a whole number from %.0f to %.0f, not %.17g", what,
                lo, hi, *out);
  return MHF_OK;
}

/* ---------------------------------------------------------------------- */
/* mappings with known keys                                                */

typedef struct keyval {
  const char *key;
  struct fy_node *val;
  loc at; /* where the key is */
} keyval;

/* Collect the pairs of mapping n whose keys are in `keys` (NULL-terminated)
 * into out[] (same order as keys; val NULL when absent). Unknown keys are an
 * error with a "did you mean". */
static int mapping(ctx *c, struct fy_node *n, loc at, const char *what, const char *const *keys,
                   keyval *out) {
  size_t nk = 0;
  while (keys[nk]) {
    out[nk].key = keys[nk];
    out[nk].val = NULL;
    out[nk].at = at;
    nk++;
  }
  if (!n || fy_node_get_type(n) != FYNT_MAPPING) {
    const char *got = !n ? "nothing" : fy_node_get_type(n) == FYNT_SEQUENCE ? "a list" : "a value";
    return FAIL(c, node_loc(n, at), "%s must be a mapping of keys, not %s", what, got);
  }
  void *it = NULL;
  struct fy_node_pair *p;
  while ((p = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    loc kl = node_loc(k, at);
    if (!k || fy_node_get_type(k) != FYNT_SCALAR)
      return FAIL(c, kl, "%s: keys must be plain names", what);
    size_t kl_len = 0;
    const char *ks = fy_node_get_scalar(k, &kl_len);
    char key[128];
    if (kl_len >= sizeof key)
      kl_len = sizeof key - 1;
    memcpy(key, ks ? ks : "", kl_len);
    key[kl_len] = '\0';
    size_t j = 0;
    for (; j < nk; j++)
      if (strcmp(key, keys[j]) == 0)
        break;
    if (j == nk) {
      const char *best = mhf__closest(key, keys, nk);
      if (best)
        return FAIL(c, kl, "unknown key '%s' in %s (did you mean '%s'?)", key, what, best);
      char list[512] = "";
      for (size_t q = 0; q < nk; q++) {
        strncat(list, keys[q], sizeof list - strlen(list) - 1);
        if (q + 1 < nk)
          strncat(list, ", ", sizeof list - strlen(list) - 1);
      }
      return FAIL(c, kl, "unknown key '%s' in %s (known keys: %s)", key, what, list);
    }
    out[j].val = fy_node_pair_value(p);
    out[j].at = kl;
    if (!out[j].val)
      return FAIL(c, kl, "%s: key '%s' has no value", what, key);
    if (fy_node_get_type(out[j].val) == FYNT_SCALAR) {
      size_t l = 0;
      const char *s = fy_node_get_scalar(out[j].val, &l);
      if ((!s || l == 0) && fy_node_get_style(out[j].val) == FYNS_PLAIN)
        return FAIL(c, kl, "%s: key '%s' has no value", what, key);
    }
  }
  return MHF_OK;
}

static int require(ctx *c, const keyval *kv, loc at, const char *what) {
  if (!kv->val)
    return FAIL(c, at, "%s: missing required key '%s'", what, kv->key);
  return MHF_OK;
}

/* ---------------------------------------------------------------------- */
/* vectors and matrices                                                    */

static int seq_count(struct fy_node *n) {
  return n && fy_node_get_type(n) == FYNT_SEQUENCE ? fy_node_sequence_item_count(n) : -1;
}

/* A list of exactly `len` numbers (or a single number when len == 1). */
static int get_vector(ctx *c, struct fy_node *n, loc at, const char *what, size_t len,
                      double *out) {
  if (n && fy_node_get_type(n) == FYNT_SCALAR && len == 1)
    return get_number(c, n, at, what, out);
  int cnt = seq_count(n);
  if (cnt < 0)
    return FAIL(c, node_loc(n, at), "%s must be a list of %zu numbers", what, len);
  if ((size_t)cnt != len)
    return FAIL(c, node_loc(n, at),
                "%s has %d entries but the structure has %zu degrees of freedom", what, cnt, len);
  void *it = NULL;
  struct fy_node *item;
  size_t k = 0;
  char w[160];
  while ((item = fy_node_sequence_iterate(n, &it))) {
    snprintf(w, sizeof w, "%s entry %zu", what, k + 1);
    int rc = get_number(c, item, at, w, &out[k]);
    if (rc)
      return rc;
    k++;
  }
  return MHF_OK;
}

/* the symmetric part of a square matrix, in place (the rounding of printed
 * entries may leave the two triangles a little apart) */
static void symmetrize(double *A, size_t dim) {
  for (size_t j = 0; j < dim; j++)
    for (size_t r = j + 1; r < dim; r++) {
      double s = 0.5 * (A[r + j * dim] + A[j + r * dim]);
      A[r + j * dim] = A[j + r * dim] = s;
    }
}

/* Square symmetric matrix from a list of rows (n x n) into A (column-major). */
static int get_matrix(ctx *c, struct fy_node *n, loc at, const char *what, size_t dim, double *A) {
  if (dim == 1 && n && fy_node_get_type(n) == FYNT_SCALAR)
    return get_number(c, n, at, what, A);
  int rows = seq_count(n);
  if (rows < 0)
    return FAIL(c, node_loc(n, at), "%s must be a list of rows", what);
  if ((size_t)rows != dim)
    return FAIL(c, node_loc(n, at), "%s has %d rows but the structure has %zu degrees of freedom",
                what, rows, dim);
  void *it = NULL;
  struct fy_node *row;
  size_t i = 0;
  char w[160];
  while ((row = fy_node_sequence_iterate(n, &it))) {
    loc rl = node_loc(row, at);
    if (dim == 1 && fy_node_get_type(row) == FYNT_SCALAR) {
      int rc = get_number(c, row, at, what, A);
      if (rc)
        return rc;
      i++;
      continue;
    }
    int cols = seq_count(row);
    if (cols < 0)
      return FAIL(c, rl, "%s row %zu must be a list of numbers (the matrix is a list of rows)",
                  what, i + 1);
    if ((size_t)cols != dim)
      return FAIL(c, rl, "%s is not square: row %zu has %d entries, expected %zu", what, i + 1,
                  cols, dim);
    void *jt = NULL;
    struct fy_node *e;
    size_t j = 0;
    while ((e = fy_node_sequence_iterate(row, &jt))) {
      snprintf(w, sizeof w, "%s entry (%zu, %zu)", what, i + 1, j + 1);
      int rc = get_number(c, e, rl, w, &A[i + j * dim]);
      if (rc)
        return rc;
      j++;
    }
    i++;
  }
  /* symmetry, to the rounding of printed numbers */
  double amax = 0;
  for (size_t k = 0; k < dim * dim; k++)
    amax = fmax(amax, fabs(A[k]));
  it = NULL;
  i = 0;
  while ((row = fy_node_sequence_iterate(n, &it))) {
    for (size_t j = 0; j < i; j++) {
      double a = A[i + j * dim], b = A[j + i * dim];
      if (fabs(a - b) > 1e-9 * amax)
        return FAIL(c, node_loc(row, at),
                    "%s is not symmetric: entry (%zu, %zu) = %.17g but (%zu, %zu) = %.17g", what,
                    i + 1, j + 1, a, j + 1, i + 1, b);
    }
    i++;
  }
  symmetrize(A, dim);
  return MHF_OK;
}

/* `what: {matrix_market: FILE}`: FILE (relative to the case's folder) read
 * into mm, square and symmetric; its path in path[MHF_RECORD_PATH_MAX].
 * Errors in the file name it, its line and column. */
static int read_market(ctx *c, struct fy_node *n, loc at, const char *what, const char *dir,
                       mhf__mm *mm, char *path) {
  static const char *const keys[] = {"matrix_market", NULL};
  /* a mapping none of whose keys is (close to) matrix_market is a matrix
   * written wrongly, not a misspelt file reference */
  void *it = NULL;
  struct fy_node_pair *p;
  int near = 0;
  while (!near && (p = fy_node_mapping_iterate(n, &it))) {
    struct fy_node *k = fy_node_pair_key(p);
    size_t kl = 0;
    const char *ks = k && fy_node_get_type(k) == FYNT_SCALAR ? fy_node_get_scalar(k, &kl) : NULL;
    char key[128];
    snprintf(key, sizeof key, "%.*s", (int)(kl < sizeof key ? kl : sizeof key - 1), ks ? ks : "");
    near = mhf__closest(key, keys, 1) != NULL;
  }
  if (!near)
    return FAIL(c, node_loc(n, at), "%s must be a list of rows or {matrix_market: FILE}", what);
  keyval kv[1];
  int rc = mapping(c, n, at, what, keys, kv);
  if (rc || (rc = require(c, &kv[0], at, what)))
    return rc;
  char file[MHF_RECORD_PATH_MAX];
  char w[160];
  snprintf(w, sizeof w, "%s.matrix_market", what);
  if ((rc = scalar_text(c, kv[0].val, kv[0].at, w, file, sizeof file)))
    return rc;
  loc fl = node_loc(kv[0].val, kv[0].at);
  if (!file[0])
    return FAIL(c, fl, "%s must name a Matrix Market file", w);
  int len = file[0] == '/' || !dir || strcmp(dir, ".") == 0
                ? snprintf(path, MHF_RECORD_PATH_MAX, "%s", file)
                : snprintf(path, MHF_RECORD_PATH_MAX, "%s/%s", dir, file);
  if (len < 0 || len >= MHF_RECORD_PATH_MAX)
    return FAIL(c, fl, "%s: the path is too long", w);
  mhf_error e2;
  mhf_error_clear(&e2);
  rc = mhf__mm_read(path, MHF__MAX_DOF, mm, &e2);
  if (rc == MHF_EIO || (rc && e2.line == 0))
    return mhf_error_set(c->err, rc, c->file, fl.line, fl.col,
                         "%s: cannot read the Matrix Market file '%s': %s", w, path, e2.message);
  if (rc)
    return mhf_error_set(c->err, rc, path, e2.line, e2.col, "%s: %s", what, e2.message);
  if (mm->rows != mm->cols)
    rc = mhf_error_set(c->err, MHF_EINPUT, path, mm->size_line, 1,
                       "%s: the matrix is %zu x %zu: it must be square", what, mm->rows, mm->cols);
  else if ((rc = mhf__mm_check_symmetric(mm, path, 1e-9, &e2)))
    rc = mhf_error_set(c->err, rc, path, e2.line, e2.col, "%s: %s", what, e2.message);
  if (rc)
    mhf__mm_free(mm);
  return rc;
}

/* A square symmetric matrix: rows given inline (get_matrix) or
 * {matrix_market: FILE} of dim x dim; path[MHF_RECORD_PATH_MAX] is then
 * the file's path, else "". */
static int get_square(ctx *c, struct fy_node *n, loc at, const char *what, const char *dir,
                      size_t dim, double *A, char *path) {
  path[0] = '\0';
  if (!n || fy_node_get_type(n) != FYNT_MAPPING)
    return get_matrix(c, n, at, what, dim, A);
  mhf__mm mm;
  int rc = read_market(c, n, at, what, dir, &mm, path);
  if (rc)
    return rc;
  if (mm.rows != dim)
    rc = mhf_error_set(c->err, MHF_EINPUT, path, mm.size_line, 1,
                       "%s: the matrix is %zu x %zu but the structure has %zu degrees of freedom",
                       what, mm.rows, mm.cols, dim);
  else {
    mhf__mm_to_dense(&mm, A);
    symmetrize(A, dim);
  }
  mhf__mm_free(&mm);
  return rc;
}

/* ---------------------------------------------------------------------- */
/* sections                                                                */

static int parse_units(ctx *c, struct fy_node *n, loc at, mhf_case *cs) {
  static const char *const keys[] = {"force", "length", "time", NULL};
  keyval kv[3];
  int rc = mapping(c, n, at, "units", keys, kv);
  if (rc)
    return rc;
  char *dst[3] = {cs->unit_force, cs->unit_length, cs->unit_time};
  for (int k = 0; k < 3; k++)
    if (kv[k].val && (rc = scalar_text(c, kv[k].val, kv[k].at, kv[k].key, dst[k], MHF_UNIT_MAX)))
      return rc;
  return MHF_OK;
}

static int parse_mass(ctx *c, struct fy_node *n, loc at, mhf_case *cs, size_t *dim_out) {
  /* decide n: a number (1 DOF), a flat list (diagonal), or a list of rows */
  size_t dim;
  int diag;
  if (n && fy_node_get_type(n) == FYNT_SCALAR) {
    dim = 1;
    diag = 1;
  } else {
    int cnt = seq_count(n);
    if (cnt <= 0)
      return FAIL(c, node_loc(n, at),
                  "structure.mass must be a list of floor masses, a list of rows or "
                  "{matrix_market: FILE}%s",
                  cnt == 0 ? " (it is empty)" : "");
    void *it = NULL;
    struct fy_node *first = fy_node_sequence_iterate(n, &it);
    diag = fy_node_get_type(first) == FYNT_SCALAR;
    dim = (size_t)cnt;
  }
  if (dim > MHF__MAX_DOF)
    return FAIL(c, node_loc(n, at),
                "structure.mass has %zu degrees of freedom; at most %d are supported", dim,
                MHF__MAX_DOF);
  *dim_out = dim;
  return diag ? 1 : 0;
  (void)cs;
}

/* 1 if symmetric A is positive semidefinite: A + eps tr|A| I is positive
 * definite (eps relative: the rounding of printed entries); 0 if not; -1 no
 * memory */
static int is_semidefinite(const double *A, size_t dim, double eps) {
  double tr = 0;
  for (size_t i = 0; i < dim; i++)
    tr += fabs(A[i + i * dim]);
  double *T = malloc(dim * dim * sizeof(double));
  if (!T)
    return -1;
  memcpy(T, A, dim * dim * sizeof(double));
  for (size_t i = 0; i < dim; i++)
    T[i + i * dim] += eps * (tr > 0 ? tr : 1.0);
  int pd = mhf__is_positive_definite(T, dim);
  free(T);
  return pd;
}

static int parse_damping(ctx *c, struct fy_node *n, loc at, mhf_case *cs) {
  static const char *const keys[] = {"modal", "rayleigh", "matrix", NULL};
  keyval kv[3];
  int rc = mapping(c, n, at, "structure.damping", keys, kv);
  if (rc)
    return rc;
  int given = (kv[0].val != NULL) + (kv[1].val != NULL) + (kv[2].val != NULL);
  if (given != 1)
    return FAIL(
        c, at,
        "structure.damping must have exactly one of 'modal', 'rayleigh' or 'matrix' (%d given)",
        given);
  mhf_model *m = cs->model;
  size_t dim = m->n;
  if (kv[0].val) {
    double *zeta = malloc(dim * sizeof(double));
    if (!zeta)
      return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
    if (fy_node_get_type(kv[0].val) == FYNT_SCALAR) {
      double z;
      rc = get_nonneg(c, kv[0].val, kv[0].at, "structure.damping.modal", &z);
      for (size_t r = 0; r < dim; r++)
        zeta[r] = z;
    } else {
      rc = get_vector(c, kv[0].val, kv[0].at, "structure.damping.modal", dim, zeta);
      for (size_t r = 0; !rc && r < dim; r++)
        if (zeta[r] < 0)
          rc = FAIL(c, node_loc(kv[0].val, kv[0].at),
                    "structure.damping.modal ratio %zu is negative", r + 1);
    }
    if (!rc) {
      mhf_error e2;
      mhf_modes *modes = mhf_modes_create(m->K, m->M, dim, &e2);
      if (!modes)
        rc = mhf_error_set(c->err, e2.code, c->file, kv[0].at.line, kv[0].at.col, "%s", e2.message);
      else {
        for (size_t r = 0; !rc && r < dim; r++)
          if (zeta[r] > 0 && !(modes->omega2[r] > 0))
            rc = FAIL(
                c, kv[0].at,
                "modal damping needs a positive natural frequency, but mode %zu has omega^2 = %.3g",
                r + 1, modes->omega2[r]);
        if (!rc && (rc = mhf_modes_damping(modes, m->M, zeta, m->C, &e2)))
          rc = mhf_error_set(c->err, e2.code, c->file, kv[0].at.line, kv[0].at.col, "%s",
                             e2.message);
        mhf_modes_destroy(modes);
      }
    }
    free(zeta);
    return rc;
  }
  if (kv[1].val) {
    static const char *const rk[] = {"mass", "stiffness", NULL};
    keyval r[2];
    double a0 = 0, a1 = 0;
    if ((rc = mapping(c, kv[1].val, kv[1].at, "structure.damping.rayleigh", rk, r)))
      return rc;
    if (!r[0].val && !r[1].val)
      return FAIL(c, kv[1].at, "structure.damping.rayleigh needs 'mass' and/or 'stiffness'");
    if (r[0].val && (rc = get_nonneg(c, r[0].val, r[0].at, "rayleigh.mass (a0)", &a0)))
      return rc;
    if (r[1].val && (rc = get_nonneg(c, r[1].val, r[1].at, "rayleigh.stiffness (a1)", &a1)))
      return rc;
    for (size_t k = 0; k < dim * dim; k++)
      m->C[k] = a0 * m->M[k] + a1 * m->K[k];
    return MHF_OK;
  }
  char path[MHF_RECORD_PATH_MAX];
  if ((rc = get_square(c, kv[2].val, kv[2].at, "structure.damping.matrix", cs->dir, dim, m->C,
                       path)))
    return rc;
  int psd = is_semidefinite(m->C, dim, 1e-9);
  if (psd < 0)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  if (psd == 0)
    return FAIL(c, kv[2].at, "structure.damping.matrix%s%s%s is not positive semidefinite",
                path[0] ? " (" : "", path, path[0] ? ")" : "");
  return MHF_OK;
}

/* structure.chain: {masses: [...], stiffnesses: [...]}: a shear chain, M
 * diagonal and K tridiagonal; storey k's spring joins floors k-1 and k
 * (floor 0 is the ground). */
static int parse_chain(ctx *c, struct fy_node *n, loc at, mhf_case *cs, size_t nd) {
  static const char *const keys[] = {"masses", "stiffnesses", NULL};
  keyval kv[2];
  int rc = mapping(c, n, at, "structure.chain", keys, kv);
  if (rc || (rc = require(c, &kv[0], at, "structure.chain")) ||
      (rc = require(c, &kv[1], at, "structure.chain")))
    return rc;
  int cnt = kv[0].val && fy_node_get_type(kv[0].val) == FYNT_SCALAR ? 1 : seq_count(kv[0].val);
  if (cnt <= 0)
    return FAIL(c, node_loc(kv[0].val, kv[0].at),
                "structure.chain.masses must be a list of floor masses, one a storey%s",
                cnt == 0 ? " (it is empty)" : "");
  size_t dim = (size_t)cnt;
  if (dim > MHF__MAX_DOF)
    return FAIL(c, kv[0].at, "structure.chain has %zu storeys; at most %d are supported", dim,
                MHF__MAX_DOF);
  double *v = malloc(2 * dim * sizeof(double));
  if (!v)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  double *k = v + dim;
  rc = get_vector(c, kv[0].val, kv[0].at, "structure.chain.masses", dim, v);
  if (!rc)
    rc = get_vector(c, kv[1].val, kv[1].at, "structure.chain.stiffnesses", dim, k);
  for (size_t i = 0; !rc && i < dim; i++)
    if (!(v[i] > 0))
      rc = FAIL(c, node_loc(kv[0].val, kv[0].at),
                "structure.chain.masses entry %zu must be > 0, not %.17g", i + 1, v[i]);
    else if (!(k[i] > 0))
      rc = FAIL(c, node_loc(kv[1].val, kv[1].at),
                "structure.chain.stiffnesses entry %zu must be > 0, not %.17g", i + 1, k[i]);
  if (!rc && !(cs->model = mhf_model_create(dim, nd, c->err)))
    rc = c->err ? c->err->code : MHF_ENOMEM;
  if (!rc) {
    mhf_model *m = cs->model;
    for (size_t i = 0; i < dim; i++) {
      m->M[i + i * dim] = v[i];
      m->K[i + i * dim] = k[i] + (i + 1 < dim ? k[i + 1] : 0.0);
      if (i + 1 < dim)
        m->K[i + (i + 1) * dim] = m->K[(i + 1) + i * dim] = -k[i + 1];
    }
    cs->line_mass = kv[0].at.line;
    cs->line_stiffness = kv[1].at.line;
  }
  free(v);
  return rc;
}

/* structure.mass given as {matrix_market: FILE}: its size sets n; every
 * diagonal entry must be positive (checked before anything of that size is
 * allocated) */
static int market_mass(ctx *c, struct fy_node *n, loc at, const char *dir, size_t nd,
                       mhf_case *cs) {
  mhf__mm mm;
  char path[MHF_RECORD_PATH_MAX];
  int rc = read_market(c, n, at, "structure.mass", dir, &mm, path);
  if (rc)
    return rc;
  size_t dim = mm.rows, seen = 0;
  for (size_t k = 0; !rc && k < mm.nnz; k++)
    if (mm.e[k].row == mm.e[k].col) {
      if (!(mm.e[k].val > 0))
        rc = mhf_error_set(c->err, MHF_EINPUT, path, mm.e[k].line, 1,
                           "structure.mass: the mass matrix is not positive definite: diagonal "
                           "entry %zu is %.17g",
                           mm.e[k].row + 1, mm.e[k].val);
      seen++;
    }
  if (!rc && seen < dim)
    rc = mhf_error_set(c->err, MHF_EINPUT, path, mm.size_line, 1,
                       "structure.mass: the mass matrix is not positive definite: %zu of its %zu "
                       "diagonal entries are missing (zero)",
                       dim - seen, dim);
  if (!rc && !(cs->model = mhf_model_create(dim, nd, c->err)))
    rc = c->err ? c->err->code : MHF_ENOMEM;
  if (!rc) {
    mhf__mm_to_dense(&mm, cs->model->M);
    symmetrize(cs->model->M, dim);
  }
  mhf__mm_free(&mm);
  if (rc)
    return rc;
  int pd = mhf__is_positive_definite(cs->model->M, dim);
  if (pd < 0)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  if (!pd)
    return FAIL(c, at, "the mass matrix (%s) is not positive definite", path);
  return MHF_OK;
}

/* structure.mass inline: a number, a diagonal list or rows */
static int inline_mass(ctx *c, struct fy_node *n, loc at, size_t nd, mhf_case *cs) {
  size_t dim = 0;
  int diag = parse_mass(c, n, at, cs, &dim);
  if (diag < 0)
    return diag;
  cs->model = mhf_model_create(dim, nd, c->err);
  if (!cs->model)
    return c->err ? c->err->code : MHF_ENOMEM;
  mhf_model *m = cs->model;
  int rc = MHF_OK;
  if (diag) {
    double *v = malloc(dim * sizeof(double));
    if (!v)
      return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
    rc = get_vector(c, n, at, "structure.mass", dim, v);
    for (size_t i = 0; !rc && i < dim; i++) {
      if (!(v[i] > 0))
        rc = FAIL(c, node_loc(n, at), "the mass matrix is not positive definite: mass %zu is %.17g",
                  i + 1, v[i]);
      m->M[i + i * dim] = v[i];
    }
    free(v);
    return rc;
  }
  if ((rc = get_matrix(c, n, at, "structure.mass", dim, m->M)))
    return rc;
  int pd = mhf__is_positive_definite(m->M, dim);
  if (pd < 0)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  if (!pd)
    return FAIL(c, at, "the mass matrix is not positive definite");
  return MHF_OK;
}

static int parse_structure(ctx *c, struct fy_node *n, loc at, mhf_case *cs, size_t nd,
                           struct fy_node **damping, loc *damping_at) {
  static const char *const keys[] = {"mass", "stiffness", "damping", "chain", NULL};
  enum { K_MASS, K_STIFF, K_DAMP, K_CHAIN };
  keyval kv[4];
  int rc = mapping(c, n, at, "structure", keys, kv);
  if (rc)
    return rc;
  *damping = kv[K_DAMP].val;
  *damping_at = kv[K_DAMP].at;
  if (kv[K_CHAIN].val) {
    for (int k = K_MASS; k <= K_STIFF; k++)
      if (kv[k].val)
        return FAIL(c, kv[k].at,
                    "structure: 'chain' builds the mass and stiffness matrices; give either "
                    "'chain' or 'mass' and 'stiffness', not both");
    return parse_chain(c, kv[K_CHAIN].val, kv[K_CHAIN].at, cs, nd);
  }
  if ((rc = require(c, &kv[K_MASS], at, "structure")) ||
      (rc = require(c, &kv[K_STIFF], at, "structure")))
    return rc;
  struct fy_node *mass = kv[K_MASS].val;
  rc = mass && fy_node_get_type(mass) == FYNT_MAPPING
           ? market_mass(c, mass, kv[K_MASS].at, cs->dir, nd, cs)
           : inline_mass(c, mass, kv[K_MASS].at, nd, cs);
  if (rc)
    return rc;
  mhf_model *m = cs->model;
  size_t dim = m->n;
  cs->line_mass = kv[K_MASS].at.line;
  cs->line_stiffness = kv[K_STIFF].at.line;
  char path[MHF_RECORD_PATH_MAX];
  if ((rc = get_square(c, kv[K_STIFF].val, kv[K_STIFF].at, "structure.stiffness", cs->dir, dim,
                       m->K, path)))
    return rc;
  /* K positive semidefinite (a fixed structure has it definite; a free one
   * may not, and a ground-excited analysis then fails at W = 0 with its own
   * message) */
  int psd = is_semidefinite(m->K, dim, 1e-10);
  if (psd < 0)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  if (psd == 0)
    return FAIL(c, kv[K_STIFF].at,
                "the stiffness matrix%s%s%s is not positive semidefinite (it has a negative "
                "eigenvalue)",
                path[0] ? " (" : "", path, path[0] ? ")" : "");
  return MHF_OK;
}

static int valid_name(const char *s) {
  if (!*s)
    return 0;
  for (; *s; s++)
    if (!(isalnum((unsigned char)*s) || *s == '_' || *s == '-' || *s == '.'))
      return 0;
  return 1;
}

static int parse_damper(ctx *c, struct fy_node *n, loc at, mhf_case *cs, size_t idx) {
  static const char *const keys[] = {
      "name", "law", "mu", "gain", "L", "count", "tau", "brace_stiffness", "n_min", NULL};
  enum { K_NAME, K_LAW, K_MU, K_GAIN, K_L, K_COUNT, K_TAU, K_BRACE, K_NMIN };
  keyval kv[9];
  char what[96];
  snprintf(what, sizeof what, "dampers entry %zu", idx + 1);
  int rc = mapping(c, n, at, what, keys, kv);
  if (rc)
    return rc;
  mhf_model *m = cs->model;
  mhf_damper *d = &m->dampers[idx];
  if (kv[K_NAME].val) {
    if ((rc = scalar_text(c, kv[K_NAME].val, kv[K_NAME].at, "damper name", d->name, MHF_NAME_MAX)))
      return rc;
    if (!valid_name(d->name))
      return FAIL(c, node_loc(kv[K_NAME].val, kv[K_NAME].at),
                  "damper name '%s' may use only letters, digits, '_', '-' and '.'", d->name);
  } else
    snprintf(d->name, sizeof d->name, "d%zu", idx + 1);
  snprintf(what, sizeof what, "damper %s", d->name);
  for (size_t j = 0; j < idx; j++)
    if (strcmp(m->dampers[j].name, d->name) == 0)
      return FAIL(c, node_loc(kv[K_NAME].val, at), "damper name '%s' is used twice", d->name);
  d->law = MHF_LAW_MHF;
  if (kv[K_LAW].val) {
    char law[32];
    if ((rc = scalar_text(c, kv[K_LAW].val, kv[K_LAW].at, "damper law", law, sizeof law)))
      return rc;
    static const char *const laws[] = {"mhf", "reid", "coulomb", "viscous", "off"};
    size_t k = 0;
    for (; k < 5; k++)
      if (strcmp(law, laws[k]) == 0)
        break;
    if (k == 5) {
      const char *best = mhf__closest(law, laws, 5);
      return FAIL(c, node_loc(kv[K_LAW].val, at),
                  "%s: unknown law '%s'%s%s%s (one of mhf, reid, coulomb, viscous, off)", what, law,
                  best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
    d->law = (mhf_law)k;
  }
  char w2[160];
  int needs_mu = d->law == MHF_LAW_MHF || d->law == MHF_LAW_REID || d->law == MHF_LAW_COULOMB;
  if (needs_mu && !kv[K_MU].val)
    return FAIL(c, at, "%s: missing required key 'mu'", what);
  if (kv[K_MU].val) {
    snprintf(w2, sizeof w2, "%s: mu", what);
    if ((rc = get_nonneg(c, kv[K_MU].val, kv[K_MU].at, w2, &d->mu)))
      return rc;
  }
  if (d->law != MHF_LAW_OFF && !kv[K_GAIN].val)
    return FAIL(c, at, "%s: missing required key 'gain'", what);
  if (kv[K_GAIN].val) {
    snprintf(w2, sizeof w2, "%s: gain", what);
    if ((rc = get_nonneg(c, kv[K_GAIN].val, kv[K_GAIN].at, w2, &d->gain)))
      return rc;
  }
  if (!kv[K_L].val)
    return FAIL(c, at, "%s: missing required key 'L'", what);
  struct fy_node *L = kv[K_L].val;
  snprintf(w2, sizeof w2, "%s: L", what);
  if (fy_node_get_type(L) == FYNT_MAPPING) {
    void *it = NULL;
    struct fy_node_pair *p;
    while ((p = fy_node_mapping_iterate(L, &it))) {
      double dof, v;
      char w3[200];
      snprintf(w3, sizeof w3, "%s: dof number", what);
      if ((rc = get_integer(c, fy_node_pair_key(p), kv[K_L].at, w3, 1, (double)m->n, &dof))) {
        if (c->err)
          snprintf(c->err->message + strlen(c->err->message),
                   sizeof c->err->message - strlen(c->err->message),
                   " (the structure has %zu degrees of freedom)", m->n);
        return rc;
      }
      snprintf(w3, sizeof w3, "%s: L coefficient of dof %.0f", what, dof);
      if ((rc = get_number(c, fy_node_pair_value(p), kv[K_L].at, w3, &v)))
        return rc;
      d->L[(size_t)dof - 1] = v;
    }
  } else if ((rc = get_vector(c, L, kv[K_L].at, w2, m->n, d->L)))
    return rc;
  double l2 = 0;
  for (size_t i = 0; i < m->n; i++)
    l2 += d->L[i] * d->L[i];
  if (l2 == 0)
    return FAIL(c, kv[K_L].at, "%s: L is all zero", what);
  if (kv[K_COUNT].val) {
    snprintf(w2, sizeof w2, "%s: count", what);
    if ((rc = get_integer(c, kv[K_COUNT].val, kv[K_COUNT].at, w2, 1, 1e9, &d->count)))
      return rc;
  }
  if (kv[K_TAU].val) {
    snprintf(w2, sizeof w2, "%s: tau", what);
    if ((rc = get_nonneg(c, kv[K_TAU].val, kv[K_TAU].at, w2, &d->tau)))
      return rc;
  }
  if (kv[K_BRACE].val) {
    snprintf(w2, sizeof w2, "%s: brace_stiffness", what);
    if ((rc = get_positive(c, kv[K_BRACE].val, kv[K_BRACE].at, w2, &d->brace_stiffness)))
      return rc;
  }
  if (kv[K_NMIN].val) {
    snprintf(w2, sizeof w2, "%s: n_min", what);
    if ((rc = get_nonneg(c, kv[K_NMIN].val, kv[K_NMIN].at, w2, &d->n_min)))
      return rc;
  }
  return MHF_OK;
}

static int parse_direction(ctx *c, keyval *kv, mhf_case *cs) {
  if (!kv->val)
    return MHF_OK;
  return get_vector(c, kv->val, kv->at, "direction (influence vector r)", cs->model->n,
                    cs->model->r);
}

static int copy_record_error(ctx *c, const mhf_error *e2, loc at) {
  /* a record's own file:line is the more useful location when it has one;
   * an error about the whole file (empty, no dt) points at the case's key */
  if (e2->file[0] && e2->line > 0)
    return mhf_error_set(c->err, e2->code, e2->file, e2->line, e2->col, "%s", e2->message);
  if (e2->file[0])
    return mhf_error_set(c->err, e2->code, c->file, at.line, at.col, "record %s: %s", e2->file,
                         e2->message);
  return mhf_error_set(c->err, e2->code, c->file, at.line, at.col, "%s", e2->message);
}

/* "what.key" into buf */
static const char *subkey(char *buf, size_t len, const char *what, const char *key) {
  snprintf(buf, len, "%s.%s", what, key);
  return buf;
}

/* A record reference (record, format, dt, scale, direction, column) at
 * `what` (excitation.ground, excitation.psd.record) into cs->record. */
static int parse_ground(ctx *c, struct fy_node *n, loc at, mhf_case *cs, const char *case_dir,
                        const char *what) {
  char w[96];
  static const char *const keys[] = {"record",    "format", "dt", "scale",
                                     "direction", "column", NULL};
  keyval kv[6];
  int rc = mapping(c, n, at, what, keys, kv);
  if (rc)
    return rc;
  if ((rc = require(c, &kv[0], at, what)))
    return rc;
  char name[MHF_RECORD_PATH_MAX];
  if ((rc = scalar_text(c, kv[0].val, kv[0].at, subkey(w, sizeof w, what, "record"), name,
                        sizeof name)))
    return rc;
  mhf_record_options ro = {MHF_RECORD_AUTO, 0.0, 1.0, 0};
  if (kv[1].val) {
    char f[32];
    if ((rc =
             scalar_text(c, kv[1].val, kv[1].at, subkey(w, sizeof w, what, "format"), f, sizeof f)))
      return rc;
    int fmt = mhf_record_format_parse(f);
    if (fmt < 0) {
      static const char *const fmts[] = {"auto", "at2", "single", "two-column", "csv"};
      const char *best = mhf__closest(f, fmts, 5);
      return FAIL(c, node_loc(kv[1].val, at),
                  "unknown record format '%s'%s%s%s (one of auto, at2, single, two-column, csv)", f,
                  best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
    ro.format = (mhf_record_format)fmt;
  }
  if (kv[2].val &&
      (rc = get_positive(c, kv[2].val, kv[2].at, subkey(w, sizeof w, what, "dt"), &ro.dt)))
    return rc;
  if (kv[3].val) {
    if ((rc = get_number(c, kv[3].val, kv[3].at, subkey(w, sizeof w, what, "scale"), &ro.scale)))
      return rc;
    if (ro.scale == 0)
      return FAIL(c, node_loc(kv[3].val, at), "%s.scale must not be zero", what);
  }
  if (kv[5].val) {
    double col;
    if ((rc = get_integer(c, kv[5].val, kv[5].at, subkey(w, sizeof w, what, "column"), 1, 1000,
                          &col)))
      return rc;
    ro.column = (int)col;
  }
  if ((rc = parse_direction(c, &kv[4], cs)))
    return rc;
  char resolved[MHF_RECORD_PATH_MAX];
  const mhf_case_options *o = c->opt;
  if (o && o->skip_record) {
    cs->excitation = MHF_EXCITATION_GROUND;
    return MHF_OK;
  }
  mhf_error e2;
  mhf_error_clear(&e2);
  loc rl = node_loc(kv[0].val, kv[0].at);
  rc = mhf_record_resolve(name, case_dir, o ? o->record_dirs : NULL, o ? o->nrecord_dirs : 0,
                          resolved, sizeof resolved, &e2);
  if (rc)
    return mhf_error_set(c->err, rc, c->file, rl.line, rl.col, "%s", e2.message);
  rc = mhf_record_read(resolved, &ro, &cs->record, &e2);
  if (rc)
    return copy_record_error(c, &e2, rl);
  return MHF_OK;
}

static int parse_synthetic_model(ctx *c, keyval *kv, loc at, mhf_synthetic *p) {
  char mname[32];
  int rc = scalar_text(c, kv->val, kv->at, "excitation.synthetic.model", mname, sizeof mname);
  if (rc)
    return rc;
  static const char *const ms[] = {"kanai-tajimi", "clough-penzien", "white", "table"};
  for (int k = 0; k < 4; k++)
    if (strcmp(mname, ms[k]) == 0) {
      p->model = (mhf_synthetic_model)k;
      return MHF_OK;
    }
  const char *best = mhf__closest(mname, ms, 4);
  return FAIL(c, node_loc(kv->val, at),
              "unknown synthetic model '%s'%s%s%s (kanai-tajimi, clough-penzien, white or table)",
              mname, best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
}

/* envelope, S0, cutoff and table of excitation.synthetic (the stochastic
 * extension: docs/stochastic.md) */
static int parse_synthetic_level(ctx *c, keyval *kv, loc at, mhf_case *cs, const char *dir) {
  enum { S_PGA = 1, S_ENV = 13, S_S0, S_CUT, S_TABLE };
  mhf_synthetic *p = &cs->synthetic;
  int rc;
  if (kv[S_ENV].val) {
    char e[16];
    if ((rc = scalar_text(c, kv[S_ENV].val, kv[S_ENV].at, "excitation.synthetic.envelope", e,
                          sizeof e)))
      return rc;
    if (strcmp(e, "none") && strcmp(e, "default"))
      return FAIL(c, node_loc(kv[S_ENV].val, at),
                  "excitation.synthetic.envelope must be none or default, not '%s'", e);
    p->envelope = e[0] == 'n' ? MHF_ENVELOPE_NONE : MHF_ENVELOPE_DEFAULT;
  }
  if (kv[S_S0].val) {
    if (p->model == MHF_SYNTH_TABLE)
      return FAIL(c, kv[S_S0].at, "excitation.synthetic.S0 is not a parameter of the table model");
    if (kv[S_PGA].val)
      return FAIL(c, kv[S_S0].at,
                  "excitation.synthetic: give S0 or pga, not both (each sets the level)");
    if ((rc = get_positive(c, kv[S_S0].val, kv[S_S0].at, "excitation.synthetic.S0", &p->S0)))
      return rc;
  } else if (p->model == MHF_SYNTH_WHITE)
    return FAIL(c, at, "excitation.synthetic: the white model needs 'S0'");
  if (p->model == MHF_SYNTH_TABLE && !kv[S_PGA].val)
    p->pga = 0; /* the table is the level */
  if (kv[S_CUT].val && (rc = get_positive(c, kv[S_CUT].val, kv[S_CUT].at,
                                          "excitation.synthetic.cutoff", &p->cutoff)))
    return rc;
  if ((p->model == MHF_SYNTH_WHITE) != (kv[S_CUT].val != NULL))
    return FAIL(c, kv[S_CUT].val ? kv[S_CUT].at : at, "excitation.synthetic: 'cutoff' is %s",
                kv[S_CUT].val ? "only for the white model" : "required by the white model (rad/s)");
  if ((p->model == MHF_SYNTH_TABLE) != (kv[S_TABLE].val != NULL))
    return FAIL(
        c, kv[S_TABLE].val ? kv[S_TABLE].at : at, "excitation.synthetic: 'table' is %s",
        kv[S_TABLE].val ? "only for the table model" : "required by the table model (f_hz,G)");
  if (kv[S_TABLE].val) {
    char name[MHF_RECORD_PATH_MAX], resolved[MHF_RECORD_PATH_MAX];
    if ((rc = scalar_text(c, kv[S_TABLE].val, kv[S_TABLE].at, "excitation.synthetic.table", name,
                          sizeof name)))
      return rc;
    mhf_error e2;
    mhf_error_clear(&e2);
    const mhf_case_options *o = c->opt;
    rc = mhf_record_resolve(name, dir, o ? o->record_dirs : NULL, o ? o->nrecord_dirs : 0, resolved,
                            sizeof resolved, &e2);
    if (!rc)
      rc = mhf_psd_table_read(resolved, &cs->psd, &e2);
    if (rc)
      return copy_record_error(c, &e2, node_loc(kv[S_TABLE].val, kv[S_TABLE].at));
    cs->psd.model = MHF_PSD_TABLE;
    p->ntab = cs->psd.ntab;
    p->tab_w = cs->psd.tab_w;
    p->tab_phi = cs->psd.tab_phi;
  }
  return MHF_OK;
}

static int parse_synthetic(ctx *c, struct fy_node *n, loc at, mhf_case *cs, const char *dir) {
  static const char *const keys[] = {"model",    "pga",    "duration",  "dt",       "seed",
                                     "omega_g",  "zeta_g", "omega_f",   "zeta_f",   "t_rise",
                                     "t_strong", "decay",  "direction", "envelope", "S0",
                                     "cutoff",   "table",  NULL};
  keyval kv[17];
  int rc = mapping(c, n, at, "excitation.synthetic", keys, kv);
  if (rc)
    return rc;
  mhf_synthetic *p = &cs->synthetic;
  mhf_synthetic_defaults(p);
  if (kv[0].val && (rc = parse_synthetic_model(c, &kv[0], at, p)))
    return rc;
  double *pos[] = {&p->pga,     &p->duration, &p->dt,     NULL,         &p->omega_g, &p->zeta_g,
                   &p->omega_f, &p->zeta_f,   &p->t_rise, &p->t_strong, &p->decay};
  for (int k = 1; k <= 11; k++) {
    if (!kv[k].val || k == 4)
      continue;
    char w[96];
    snprintf(w, sizeof w, "excitation.synthetic.%s", kv[k].key);
    int positive = k == 1 || k == 2 || k == 3 || k == 5 || k == 6 || k == 7 || k == 8;
    rc = positive ? get_positive(c, kv[k].val, kv[k].at, w, pos[k - 1])
                  : get_nonneg(c, kv[k].val, kv[k].at, w, pos[k - 1]);
    if (rc)
      return rc;
  }
  if (kv[4].val) {
    double s;
    if ((rc = get_integer(c, kv[4].val, kv[4].at, "excitation.synthetic.seed", 0,
                          9007199254740991.0, &s)))
      return rc;
    p->seed = (uint64_t)s;
  }
  if (p->duration / p->dt > 1e8)
    return FAIL(c, at,
                "excitation.synthetic: duration / dt = %.3g samples is too many (at most 1e8)",
                p->duration / p->dt);
  if ((rc = parse_direction(c, &kv[12], cs)) || (rc = parse_synthetic_level(c, kv, at, cs, dir)))
    return rc;
  if (c->opt && c->opt->skip_record) {
    cs->excitation = MHF_EXCITATION_SYNTHETIC;
    return MHF_OK;
  }
  mhf_error e2;
  mhf_error_clear(&e2);
  rc = mhf_record_synthetic(p, &cs->record, &e2);
  if (rc)
    return mhf_error_set(c->err, rc, c->file, at.line, at.col, "%s", e2.message);
  cs->excitation = MHF_EXCITATION_SYNTHETIC;
  return MHF_OK;
}

/* excitation.psd (mhf/psd.h): a closed-form model, a table file or a record */
static int parse_psd(ctx *c, struct fy_node *n, loc at, mhf_case *cs, const char *dir) {
  static const char *const keys[] = {"model",   "S0",       "omega_g",   "zeta_g",
                                     "omega_f", "zeta_f",   "cutoff",    "table",
                                     "record",  "duration", "direction", NULL};
  enum { P_MODEL, P_S0, P_WG, P_ZG, P_WF, P_ZF, P_CUT, P_TABLE, P_REC, P_DUR, P_DIR };
  keyval kv[11];
  int rc = mapping(c, n, at, "excitation.psd", keys, kv);
  if (rc)
    return rc;
  mhf_psd *p = &cs->psd;
  cs->excitation = MHF_EXCITATION_PSD;
  if ((rc = require(c, &kv[P_MODEL], at, "excitation.psd")))
    return rc;
  char mname[32];
  if ((rc = scalar_text(c, kv[P_MODEL].val, kv[P_MODEL].at, "excitation.psd.model", mname,
                        sizeof mname)))
    return rc;
  int model = mhf_psd_model_parse(mname);
  if (model < 0) {
    static const char *const ms[] = {"kanai-tajimi", "clough-penzien", "white", "table", "record"};
    const char *best = mhf__closest(mname, ms, 5);
    return FAIL(
        c, node_loc(kv[P_MODEL].val, at),
        "unknown psd model '%s'%s%s%s (kanai-tajimi, clough-penzien, white, table or record)",
        mname, best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
  }
  p->model = (mhf_psd_model)model;
  /* which keys each model takes: S0 wg zg wf zf */
  static const char use[5][5] = {
      {1, 1, 1, 0, 0}, {1, 1, 1, 1, 1}, {1, 0, 0, 0, 0}, {0, 0, 0, 0, 0}, {0, 0, 0, 0, 0}};
  double *dst[5] = {&p->S0, &p->omega_g, &p->zeta_g, &p->omega_f, &p->zeta_f};
  for (int k = 0; k < 5; k++) {
    keyval *e = &kv[P_S0 + k];
    char w[64];
    snprintf(w, sizeof w, "excitation.psd.%s", e->key);
    if (e->val && !use[model][k])
      return FAIL(c, e->at, "%s is not a parameter of the %s model", w, mname);
    if (!e->val && use[model][k])
      return FAIL(c, at, "excitation.psd: the %s model needs '%s'", mname, e->key);
    if (e->val && (rc = get_positive(c, e->val, e->at, w, dst[k])))
      return rc;
  }
  if (kv[P_CUT].val &&
      (rc = get_positive(c, kv[P_CUT].val, kv[P_CUT].at, "excitation.psd.cutoff", &p->cutoff)))
    return rc;
  if (model == MHF_PSD_WHITE && !kv[P_CUT].val)
    return FAIL(c, at,
                "excitation.psd: the white model needs 'cutoff' (rad/s): its variance is "
                "infinite without one");
  if ((kv[P_TABLE].val != NULL) != (model == MHF_PSD_TABLE))
    return FAIL(c, kv[P_TABLE].val ? kv[P_TABLE].at : at,
                kv[P_TABLE].val
                    ? "excitation.psd.table is only for the table model"
                    : "excitation.psd: the table model needs 'table' (a CSV file f_hz,G)");
  if ((kv[P_REC].val != NULL) != (model == MHF_PSD_RECORD))
    return FAIL(
        c, kv[P_REC].val ? kv[P_REC].at : at,
        kv[P_REC].val
            ? "excitation.psd.record is only for the record model"
            : "excitation.psd: the record model needs 'record' (record, format, dt, scale)");
  if (kv[P_DUR].val &&
      (rc = get_positive(c, kv[P_DUR].val, kv[P_DUR].at, "excitation.psd.duration", &p->duration)))
    return rc;
  if (!kv[P_DUR].val) {
    p->duration_default = 1;
    if (model != MHF_PSD_RECORD)
      p->duration = MHF_PSD_DURATION_DEFAULT;
  }
  if ((rc = parse_direction(c, &kv[P_DIR], cs)))
    return rc;
  mhf_error e2;
  mhf_error_clear(&e2);
  if (model == MHF_PSD_TABLE) {
    char name[MHF_RECORD_PATH_MAX], resolved[MHF_RECORD_PATH_MAX];
    if ((rc = scalar_text(c, kv[P_TABLE].val, kv[P_TABLE].at, "excitation.psd.table", name,
                          sizeof name)))
      return rc;
    loc tl = node_loc(kv[P_TABLE].val, kv[P_TABLE].at);
    const mhf_case_options *o = c->opt;
    rc = mhf_record_resolve(name, dir, o ? o->record_dirs : NULL, o ? o->nrecord_dirs : 0, resolved,
                            sizeof resolved, &e2);
    if (!rc)
      rc = mhf_psd_table_read(resolved, p, &e2);
    if (rc)
      return copy_record_error(c, &e2, tl);
  } else if (model == MHF_PSD_RECORD) {
    if ((rc = parse_ground(c, kv[P_REC].val, kv[P_REC].at, cs, dir, "excitation.psd.record")))
      return rc;
    if ((rc = mhf_psd_from_record(cs->record, p, &e2)))
      return mhf_error_set(c->err, rc, c->file, kv[P_REC].at.line, kv[P_REC].at.col, "%s",
                           e2.message);
  }
  if ((rc = mhf_psd_validate(p, &e2)))
    return mhf_error_set(c->err, rc, c->file, at.line, at.col, "%s", e2.message);
  return MHF_OK;
}

static int parse_excitation(ctx *c, struct fy_node *n, loc at, mhf_case *cs, const char *dir) {
  static const char *const keys[] = {"ground", "synthetic", "psd", NULL};
  keyval kv[3];
  int rc = mapping(c, n, at, "excitation", keys, kv);
  if (rc)
    return rc;
  if ((kv[0].val != NULL) + (kv[1].val != NULL) + (kv[2].val != NULL) != 1)
    return FAIL(c, at, "excitation must have exactly one of 'ground', 'synthetic' or 'psd'");
  cs->line_excitation = at.line;
  if (kv[0].val) {
    cs->excitation = MHF_EXCITATION_GROUND;
    return parse_ground(c, kv[0].val, kv[0].at, cs, dir, "excitation.ground");
  }
  if (kv[2].val)
    return parse_psd(c, kv[2].val, kv[2].at, cs, dir);
  return parse_synthetic(c, kv[1].val, kv[1].at, cs, dir);
}

static int parse_initial(ctx *c, struct fy_node *n, loc at, mhf_case *cs) {
  static const char *const keys[] = {"displacement", "velocity", NULL};
  keyval kv[2];
  int rc = mapping(c, n, at, "initial", keys, kv);
  if (rc)
    return rc;
  size_t dim = cs->model->n;
  if (kv[0].val && (rc = get_vector(c, kv[0].val, kv[0].at, "initial.displacement", dim, cs->y0)))
    return rc;
  if (kv[1].val && (rc = get_vector(c, kv[1].val, kv[1].at, "initial.velocity", dim, cs->v0)))
    return rc;
  cs->has_initial = kv[0].val || kv[1].val;
  return MHF_OK;
}

/* `all` as a scalar */
static int is_all(struct fy_node *n) {
  if (!n || fy_node_get_type(n) != FYNT_SCALAR)
    return 0;
  size_t l = 0;
  const char *s = fy_node_get_scalar(n, &l);
  return s && l == 3 && memcmp(s, "all", 3) == 0;
}

/* analysis.outputs: {dofs: [1-based DOFs] | all, dampers: [names] | all};
 * a kind left out is not computed. Stored 0-based and increasing. */
static int parse_outputs(ctx *c, struct fy_node *n, loc at, mhf_case *cs) {
  static const char *const keys[] = {"dofs", "dampers", NULL};
  keyval kv[2];
  int rc = mapping(c, n, at, "analysis.outputs", keys, kv);
  if (rc)
    return rc;
  const mhf_model *m = cs->model;
  size_t nn = m->n, nd = m->nd;
  /* flags first (any order in the file, duplicates refused), then the lists */
  char *want = calloc(nn + nd + 1, 1);
  cs->out_dofs = malloc((nn + 1) * sizeof(size_t));
  cs->out_dampers = malloc((nd + 1) * sizeof(size_t));
  if (!want || !cs->out_dofs || !cs->out_dampers) {
    free(want);
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  }
  cs->has_outputs = 1;
  for (int kind = 0; kind < 2; kind++) {
    struct fy_node *v = kv[kind].val;
    const char *what = kind ? "analysis.outputs.dampers" : "analysis.outputs.dofs";
    char *flag = want + (kind ? nn : 0);
    size_t cnt = kind ? nd : nn;
    if (!v)
      continue;
    if (is_all(v)) {
      memset(flag, 1, cnt);
      continue;
    }
    if (seq_count(v) < 0) {
      free(want);
      return FAIL(c, node_loc(v, kv[kind].at), "%s must be a list of %s or 'all'", what,
                  kind ? "damper names" : "DOF numbers (1 to n)");
    }
    void *it = NULL;
    struct fy_node *item;
    while ((item = fy_node_sequence_iterate(v, &it))) {
      size_t idx;
      if (!kind) {
        double d;
        if ((rc = get_integer(c, item, kv[kind].at, "analysis.outputs.dofs entry", 1, (double)nn,
                              &d))) {
          free(want);
          return rc;
        }
        idx = (size_t)d - 1;
      } else {
        char name[MHF_NAME_MAX];
        if ((rc = scalar_text(c, item, kv[kind].at, "analysis.outputs.dampers entry", name,
                              sizeof name))) {
          free(want);
          return rc;
        }
        for (idx = 0; idx < nd; idx++)
          if (strcmp(m->dampers[idx].name, name) == 0)
            break;
        if (idx == nd) {
          const char **names = malloc((nd + 1) * sizeof(char *));
          const char *best = NULL;
          if (names) {
            for (size_t j = 0; j < nd; j++)
              names[j] = m->dampers[j].name;
            best = mhf__closest(name, names, nd);
          }
          rc = FAIL(c, node_loc(item, kv[kind].at),
                    "analysis.outputs.dampers: no damper is named '%s'%s%s%s", name,
                    best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
          free(names);
          free(want);
          return rc;
        }
      }
      if (flag[idx]) {
        free(want);
        if (kind)
          return FAIL(c, node_loc(item, kv[kind].at), "%s lists damper %s twice", what,
                      m->dampers[idx].name);
        return FAIL(c, node_loc(item, kv[kind].at), "%s lists DOF %zu twice", what, idx + 1);
      }
      flag[idx] = 1;
    }
  }
  cs->nout_dofs = cs->nout_dampers = 0;
  for (size_t i = 0; i < nn; i++)
    if (want[i])
      cs->out_dofs[cs->nout_dofs++] = i;
  for (size_t j = 0; j < nd; j++)
    if (want[nn + j])
      cs->out_dampers[cs->nout_dampers++] = j;
  free(want);
  if (cs->nout_dofs + cs->nout_dampers == 0)
    return FAIL(c, node_loc(n, at),
                "analysis.outputs names no outputs (list dofs, dampers or both)");
  return MHF_OK;
}

static int parse_analysis(ctx *c, struct fy_node *n, loc at, mhf_case *cs) {
  static const char *const keys[] = {"duration",  "linearization", "pad",     "dt",
                                     "output_dt", "solver",        "coulomb", "causal",
                                     "stepper",   "outputs",       NULL};
  keyval kv[10];
  int rc = mapping(c, n, at, "analysis", keys, kv);
  if (rc)
    return rc;
  cs->line_analysis = at.line;
  if (kv[0].val && (rc = get_positive(c, kv[0].val, kv[0].at, "analysis.duration", &cs->duration)))
    return rc;
  if (kv[1].val) {
    char s[32];
    if ((rc = scalar_text(c, kv[1].val, kv[1].at, "analysis.linearization", s, sizeof s)))
      return rc;
    if (strcmp(s, "hysteretic") == 0)
      cs->linearization = MHF_LINEARIZATION_HYSTERETIC;
    else if (strcmp(s, "viscous") == 0)
      cs->linearization = MHF_LINEARIZATION_VISCOUS;
    else if (strcmp(s, "causal") == 0)
      cs->linearization = MHF_LINEARIZATION_CAUSAL;
    else {
      static const char *const ls[] = {"hysteretic", "viscous", "causal"};
      const char *best = mhf__closest(s, ls, 3);
      return FAIL(c, node_loc(kv[1].val, at),
                  "unknown linearization '%s'%s%s%s (hysteretic, viscous or causal)", s,
                  best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
  }
  if (kv[2].val) {
    char s[32];
    if ((rc = scalar_text(c, kv[2].val, kv[2].at, "analysis.pad", s, sizeof s)))
      return rc;
    if (strcmp(s, "auto") == 0)
      cs->pad = -1;
    else if ((rc = get_nonneg(c, kv[2].val, kv[2].at, "analysis.pad (seconds or auto)", &cs->pad)))
      return rc;
  }
  if (kv[3].val && (rc = get_positive(c, kv[3].val, kv[3].at, "analysis.dt", &cs->dt)))
    return rc;
  if (kv[4].val &&
      (rc = get_positive(c, kv[4].val, kv[4].at, "analysis.output_dt", &cs->output_dt)))
    return rc;
  if (kv[5].val) {
    char s[32];
    if ((rc = scalar_text(c, kv[5].val, kv[5].at, "analysis.solver", s, sizeof s)))
      return rc;
    static const char *const ss[] = {"auto", "direct", "modal"};
    size_t k = 0;
    for (; k < 3; k++)
      if (strcmp(s, ss[k]) == 0)
        break;
    if (k == 3) {
      const char *best = mhf__closest(s, ss, 3);
      return FAIL(c, node_loc(kv[5].val, at), "unknown solver '%s'%s%s%s (auto, direct or modal)",
                  s, best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
    cs->solver = (mhf_solver)k;
  }
  if (kv[6].val) {
    /* the amplitude iteration of amplitude-dependent dampers (mhf/linear_iter.h) */
    static const char *const ck[] = {"amplitude_ratio", "tol", "max_iter", "relax", NULL};
    keyval cv[4];
    if ((rc = mapping(c, kv[6].val, kv[6].at, "analysis.coulomb", ck, cv)))
      return rc;
    if (cv[0].val && (rc = get_positive(c, cv[0].val, cv[0].at, "analysis.coulomb.amplitude_ratio",
                                        &cs->coulomb_amplitude_ratio)))
      return rc;
    if (cv[1].val &&
        (rc = get_positive(c, cv[1].val, cv[1].at, "analysis.coulomb.tol", &cs->coulomb_tol)))
      return rc;
    if (cv[2].val && (rc = get_integer(c, cv[2].val, cv[2].at, "analysis.coulomb.max_iter", 1,
                                       100000, &cs->coulomb_max_iter)))
      return rc;
    if (cv[3].val &&
        (rc = get_positive(c, cv[3].val, cv[3].at, "analysis.coulomb.relax", &cs->coulomb_relax)))
      return rc;
    if (cv[3].val && cs->coulomb_relax > 1)
      return FAIL(c, node_loc(cv[3].val, cv[3].at),
                  "analysis.coulomb.relax must be in (0, 1], not %.17g", cs->coulomb_relax);
  }
  if (kv[7].val) {
    /* the causal linearization (mhf/linear.h) */
    static const char *const ck[] = {"reference_hz", "cutoff_ratio", NULL};
    keyval cv[2];
    if ((rc = mapping(c, kv[7].val, kv[7].at, "analysis.causal", ck, cv)))
      return rc;
    if (cv[0].val && (rc = get_positive(c, cv[0].val, cv[0].at, "analysis.causal.reference_hz",
                                        &cs->causal_reference_hz)))
      return rc;
    if (cv[1].val && (rc = get_positive(c, cv[1].val, cv[1].at, "analysis.causal.cutoff_ratio",
                                        &cs->causal_cutoff_ratio)))
      return rc;
  }
  if (kv[8].val) {
    /* the nonlinear stepper: full model or reduced (Ritz) basis, docs/stepper.md */
    char s[32];
    if ((rc = scalar_text(c, kv[8].val, kv[8].at, "analysis.stepper", s, sizeof s)))
      return rc;
    /* full: the full model, its path chosen (mhf_stepper_options.path);
     * dense and sparse: the full model on that path */
    static const char *const ks[] = {"full", "reduced", "dense", "sparse"};
    size_t which = 4;
    for (size_t i = 0; i < 4; i++)
      if (strcmp(s, ks[i]) == 0)
        which = i;
    if (which == 4) {
      const char *best = mhf__closest(s, ks, 4);
      return FAIL(c, node_loc(kv[8].val, at),
                  "unknown stepper '%s'%s%s%s (full, reduced, dense or sparse)", s,
                  best ? " (did you mean '" : "", best ? best : "", best ? "'?)" : "");
    }
    cs->stepper_reduced = which == 1;
    cs->stepper_path = which >= 2 ? (int)which - 1 : 0; /* (mhf/case.h) */
  }
  if (kv[9].val && (rc = parse_outputs(c, kv[9].val, kv[9].at, cs)))
    return rc;
  return MHF_OK;
}

/* ---------------------------------------------------------------------- */

static int build(ctx *c, struct fy_document *doc, const char *dir, mhf_case *cs) {
  struct fy_node *root = fy_document_root(doc);
  loc top = {1, 1};
  if (!root)
    return FAIL(c, top, "the case file is empty");
  static const char *const keys[] = {"name",       "units",   "structure", "dampers",
                                     "excitation", "initial", "analysis",  NULL};
  enum { K_NAME, K_UNITS, K_STRUCT, K_DAMPERS, K_EXC, K_INIT, K_AN };
  keyval kv[7];
  int rc = mapping(c, root, top, "the case file", keys, kv);
  if (rc)
    return rc;
  if ((rc = require(c, &kv[K_STRUCT], top, "the case file")))
    return rc;
  if (kv[K_NAME].val &&
      (rc = scalar_text(c, kv[K_NAME].val, kv[K_NAME].at, "name", cs->name, sizeof cs->name)))
    return rc;
  if (kv[K_UNITS].val && (rc = parse_units(c, kv[K_UNITS].val, kv[K_UNITS].at, cs)))
    return rc;
  size_t nd = 0;
  struct fy_node *dl = kv[K_DAMPERS].val;
  if (dl) {
    int cnt = seq_count(dl);
    if (cnt < 0)
      return FAIL(c, node_loc(dl, kv[K_DAMPERS].at), "dampers must be a list of dampers");
    if (cnt > 100000)
      return FAIL(c, kv[K_DAMPERS].at, "%d dampers is more than the 100000 supported", cnt);
    nd = (size_t)cnt;
    cs->line_dampers = kv[K_DAMPERS].at.line;
  }
  struct fy_node *damping = NULL;
  loc damping_at = top;
  if ((rc = parse_structure(c, kv[K_STRUCT].val, kv[K_STRUCT].at, cs, nd, &damping, &damping_at)))
    return rc;
  size_t n = cs->model->n;
  cs->y0 = calloc(n, sizeof(double));
  cs->v0 = calloc(n, sizeof(double));
  if (!cs->y0 || !cs->v0)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  if (damping) {
    cs->line_damping = damping_at.line;
    if ((rc = parse_damping(c, damping, damping_at, cs)))
      return rc;
  }
  if (dl) {
    void *it = NULL;
    struct fy_node *item;
    size_t k = 0;
    while ((item = fy_node_sequence_iterate(dl, &it))) {
      if ((rc = parse_damper(c, item, node_loc(item, kv[K_DAMPERS].at), cs, k)))
        return rc;
      k++;
    }
  }
  if (kv[K_INIT].val && (rc = parse_initial(c, kv[K_INIT].val, kv[K_INIT].at, cs)))
    return rc;
  if (kv[K_AN].val && (rc = parse_analysis(c, kv[K_AN].val, kv[K_AN].at, cs)))
    return rc;
  if (kv[K_EXC].val && (rc = parse_excitation(c, kv[K_EXC].val, kv[K_EXC].at, cs, dir)))
    return rc;
  if (cs->excitation == MHF_EXCITATION_NONE && !cs->has_initial)
    return FAIL(c, top,
                "the case has neither an 'excitation' nor an 'initial' state: nothing would move");
  if (!cs->name[0]) {
    /* the file stem */
    const char *b = strrchr(c->file, '/');
    b = b ? b + 1 : c->file;
    snprintf(cs->name, sizeof cs->name, "%s", b);
    char *dot = strrchr(cs->name, '.');
    if (dot && dot != cs->name)
      *dot = '\0';
  }
  mhf_error e2;
  if ((rc = mhf_model_validate(cs->model, &e2)))
    return mhf_error_set(c->err, rc, c->file, top.line, top.col, "%s", e2.message);
  return MHF_OK;
}

/* The case from its document (load_document's, never NULL). */
static int from_document(const char *name, const char *dir, struct fy_document *doc,
                         const mhf_case_options *opt, mhf_case **out, mhf_error *err) {
  ctx c = {name, err, opt};
  mhf_case *cs = calloc(1, sizeof *cs);
  if (!cs)
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  cs->pad = -1;
  snprintf(cs->path, sizeof cs->path, "%s", name);
  snprintf(cs->dir, sizeof cs->dir, "%s", dir ? dir : ".");
  snprintf(cs->unit_force, MHF_UNIT_MAX, "force");
  snprintf(cs->unit_length, MHF_UNIT_MAX, "length");
  snprintf(cs->unit_time, MHF_UNIT_MAX, "s");
  int rc = build(&c, doc, dir, cs);
  if (rc) {
    mhf_case_destroy(cs);
    return rc;
  }
  *out = cs;
  return MHF_OK;
}

static struct fy_diag *quiet_diag(void) {
  struct fy_diag_cfg dc;
  fy_diag_cfg_default(&dc);
  dc.fp = NULL;
  dc.colorize = false;
  struct fy_diag *d = fy_diag_create(&dc);
  if (d)
    fy_diag_set_collect_errors(d, true);
  return d;
}

/* ---------------------------------------------------------------------- */
/* checks on the text before a document is built                           */

/* Limits that keep a malformed or hostile file from making the parser
 * allocate without bound (libfyaml builds every node first, about 300 bytes
 * each): the largest model (MHF__MAX_DOF) and damper list (100000) fit in a
 * list; 2^22 numbers hold a full M and K of 1448 DOFs; a case file needs a
 * depth of 5. Checked by a streaming pass that allocates nothing per node. */
#define CASE_MAX_DEPTH 32
#define CASE_MAX_LIST 100000
#define CASE_MAX_VALUES 4194304

/* UTF-8 text without NUL bytes (libfyaml 0.7.12 loops forever on some
 * invalid bytes after a '%' directive, so they never reach it). */
static int check_text(const char *name, const char *kind, const char *t, size_t len,
                      mhf_error *err) {
  long line = 1, col = 1;
  /* flow nesting ([ and {), outside quotes and comments: libfyaml's scanner
   * holds every token of an open flow collection, so a million '[' would
   * cost gigabytes before the event pass below sees the depth */
  int flow = 0, comment = 0;
  /* node: the next token starts a node (a line's start, after "- ", ": ",
   * '[', '{', ','), where '?' followed by a blank is YAML's complex-key
   * indicator: no case needs one, and libfyaml 0.8 crashes on some
   * ("? n:<tab>?", found by the fuzzer), so they never reach it */
  int node = 1;
  char quote = 0, prev = '\n';
  for (size_t i = 0; i < len;) {
    unsigned char c = (unsigned char)t[i];
    if (c == 0)
      return mhf_error_set(err, MHF_EINPUT, name, line, col,
                           "the %s file contains a NUL byte: not a text file", kind);
    int blank_before = prev == ' ' || prev == '\t' || prev == '\n' || prev == '\r';
    unsigned char nx = i + 1 < len ? (unsigned char)t[i + 1] : ' ';
    int blank_after = nx == ' ' || nx == '\t' || nx == '\n' || nx == '\r';
    if (!comment && !quote && c == '?' && node && blank_after)
      return mhf_error_set(err, MHF_EINPUT, name, line, col,
                           "complex mapping keys ('? ') are not supported in a %s file", kind);
    if (c == '\n')
      node = 1;
    else if (!comment && !quote && c != ' ' && c != '\t' && c != '\r')
      node = ((c == '-' || c == ':') && blank_after) || c == '[' || c == '{' || c == ',';
    if (c == '\n')
      comment = 0;
    else if (comment)
      ;
    else if (quote) {
      if (quote == '\'' && c == '\'' && i + 1 < len && t[i + 1] == '\'')
        i++, col++; /* '' inside single quotes is one quote */
      else if (c == (unsigned char)quote && !(quote == '"' && prev == '\\'))
        quote = 0;
    } else if (c == '#' && blank_before)
      comment = 1;
    else if ((c == '"' || c == '\'') &&
             (blank_before || prev == '[' || prev == '{' || prev == ',' || prev == ':'))
      quote = (char)c;
    else if ((c == '[' || c == '{') && ++flow > CASE_MAX_DEPTH)
      return mhf_error_set(err, MHF_EINPUT, name, line, col,
                           "the %s file nests lists and mappings more than %d deep", kind,
                           CASE_MAX_DEPTH);
    else if ((c == ']' || c == '}') && flow > 0)
      flow--;
    /* an escaped backslash does not escape the quote after it */
    prev = quote == '"' && c == '\\' && prev == '\\' ? 'x' : (char)c;
    size_t k = c < 0x80                 ? 1
               : c >= 0xC2 && c <= 0xDF ? 2
               : c >= 0xE0 && c <= 0xEF ? 3
               : c >= 0xF0 && c <= 0xF4 ? 4
                                        : 0;
    int ok = k > 0 && i + k <= len;
    for (size_t j = 1; ok && j < k; j++)
      ok = ((unsigned char)t[i + j] & 0xC0) == 0x80;
    if (ok && k >= 3) {
      unsigned char d = (unsigned char)t[i + 1];
      ok = !((c == 0xE0 && d < 0xA0) || (c == 0xED && d >= 0xA0) || (c == 0xF0 && d < 0x90) ||
             (c == 0xF4 && d >= 0x90));
    }
    if (!ok)
      return mhf_error_set(err, MHF_EINPUT, name, line, col,
                           "the %s file is not UTF-8 text (byte 0x%02x)", kind, c);
    if (c == '\n')
      line++, col = 1;
    else
      col++;
    i += k;
  }
  return MHF_OK;
}

typedef struct scan_level {
  int seq;        /* a sequence (else a mapping) */
  int want_key;   /* mapping: the next node is a key */
  size_t count;   /* sequence: items so far */
  long line, col; /* where it starts */
  char key[40];   /* mapping: the key whose value is being read */
} scan_level;

/* "structure.mass", "dampers[2].L": where level `upto` sits */
static void scan_path(const scan_level *lv, int upto, const char *kind, char *buf, size_t len) {
  size_t n = 0;
  buf[0] = '\0';
  for (int d = 0; d < upto && d < 8 && n + 1 < len; d++) {
    int m = lv[d].seq ? snprintf(buf + n, len - n, "[%zu]", lv[d].count)
                      : snprintf(buf + n, len - n, "%s%s", n ? "." : "", lv[d].key);
    if (m < 0)
      break;
    n = n + (size_t)m < len ? n + (size_t)m : len - 1;
  }
  if (!buf[0])
    snprintf(buf, len, "the %s file", kind);
}

/* libfyaml's settings for every input file: quiet (errors through diag),
 * YAML 1.2 */
static struct fy_parse_cfg parse_cfg(struct fy_diag *diag) {
  struct fy_parse_cfg cfg = {.search_path = NULL,
                             .flags = FYPCF_QUIET | FYPCF_DEFAULT_VERSION_1_2,
                             .userdata = NULL,
                             .diag = diag};
  return cfg;
}

/* A streaming pass over the events: depth, list lengths, the number of
 * values, aliases and extra documents. A syntax error stops the pass
 * silently: building the document reports it with its message. */
static int prescan(const char *name, const char *kind, const char *text, size_t len,
                   mhf_error *err) {
  struct fy_diag *diag = quiet_diag();
  if (!diag)
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  struct fy_parse_cfg cfg = parse_cfg(diag);
  struct fy_parser *fyp = fy_parser_create(&cfg);
  if (!fyp) {
    fy_diag_destroy(diag);
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  }
  int rc = MHF_OK;
  if (fy_parser_set_string(fyp, text, len) != 0)
    rc = mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  scan_level lv[CASE_MAX_DEPTH + 1];
  int depth = 0;
  size_t values = 0, docs = 0;
  char path[256];
  struct fy_event *ev;
  while (rc == MHF_OK && (ev = fy_parser_parse(fyp)) != NULL) {
    const struct fy_mark *mk = fy_event_start_mark(ev);
    long line = mk ? mk->line + 1 : 1, col = mk ? mk->column + 1 : 1;
    enum fy_event_type t = ev->type;
    int node =
        t == FYET_SCALAR || t == FYET_ALIAS || t == FYET_SEQUENCE_START || t == FYET_MAPPING_START;
    if (t == FYET_DOCUMENT_START && ++docs > 1)
      rc = mhf_error_set(err, MHF_EINPUT, name, line, col,
                         "the %s file holds more than one YAML document (a second one starts "
                         "here)",
                         kind);
    if (rc == MHF_OK && node && depth > 0) {
      scan_level *p = &lv[depth - 1];
      if (p->seq && ++p->count > CASE_MAX_LIST) {
        scan_path(lv, depth - 1, kind, path, sizeof path);
        rc = mhf_error_set(err, MHF_EINPUT, name, p->line, p->col,
                           "%s is a list of more than %d entries (at most %d are supported)", path,
                           CASE_MAX_LIST, CASE_MAX_LIST);
      } else if (!p->seq && p->want_key) {
        size_t kl = 0;
        const char *ks = t == FYET_SCALAR ? fy_token_get_text(ev->scalar.value, &kl) : NULL;
        if (!ks)
          ks = "?", kl = 1;
        if (kl >= sizeof p->key)
          kl = sizeof p->key - 1;
        memcpy(p->key, ks, kl);
        p->key[kl] = '\0';
      }
    }
    if (rc == MHF_OK && t == FYET_ALIAS)
      rc = mhf_error_set(err, MHF_EINPUT, name, line, col,
                         "YAML aliases (*name) are not supported in %s files: write the value "
                         "out",
                         kind);
    if (rc == MHF_OK && t == FYET_SCALAR && ++values > CASE_MAX_VALUES)
      rc = mhf_error_set(err, MHF_EINPUT, name, line, col,
                         "the %s file holds more than %d values (at most %d are supported)", kind,
                         CASE_MAX_VALUES, CASE_MAX_VALUES);
    if (rc == MHF_OK && (t == FYET_SEQUENCE_START || t == FYET_MAPPING_START)) {
      if (depth >= CASE_MAX_DEPTH) {
        scan_path(lv, depth, kind, path, sizeof path);
        rc = mhf_error_set(err, MHF_EINPUT, name, line, col,
                           "the %s file nests lists and mappings more than %d deep (at %s)", kind,
                           CASE_MAX_DEPTH, path);
      } else {
        scan_level *l = &lv[depth++];
        memset(l, 0, sizeof *l);
        l->seq = t == FYET_SEQUENCE_START;
        l->want_key = !l->seq;
        l->line = line;
        l->col = col;
      }
    }
    if (rc == MHF_OK && (t == FYET_SEQUENCE_END || t == FYET_MAPPING_END) && depth > 0)
      depth--;
    /* a node at the parent level is complete: a mapping alternates key, value */
    if (rc == MHF_OK && depth > 0 &&
        (t == FYET_SCALAR || t == FYET_ALIAS || t == FYET_SEQUENCE_END || t == FYET_MAPPING_END) &&
        !lv[depth - 1].seq)
      lv[depth - 1].want_key = !lv[depth - 1].want_key;
    fy_parser_event_free(fyp, ev);
  }
  fy_parser_destroy(fyp);
  fy_diag_destroy(diag);
  return rc;
}

static int load_document(const char *name, const char *kind, const char *what, const char *text,
                         size_t len, struct fy_document **doc, mhf_error *err);

int mhf_case_parse(const char *name, const char *dir, const char *text, size_t len,
                   const mhf_case_options *opt, mhf_case **out, mhf_error *err) {
  *out = NULL;
  mhf_error_clear(err);
  struct fy_document *doc = NULL;
  int rc = load_document(name, "case", "the case file", text, len, &doc, err);
  if (rc == MHF_OK)
    rc = from_document(name, dir, doc, opt, out, err);
  fy_document_destroy(doc);
  return rc;
}

int mhf_case_read(const char *path, const mhf_case_options *opt, mhf_case **out, mhf_error *err) {
  *out = NULL;
  mhf_error_clear(err);
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, 64u << 20, &text, &len, err);
  if (rc)
    return rc;
  char dir[MHF_RECORD_PATH_MAX];
  mhf__dirname(path, dir, sizeof dir);
  rc = mhf_case_parse(path, dir, text, len, opt, out, err);
  free(text);
  return rc;
}

void mhf_case_destroy(mhf_case *c) {
  if (!c)
    return;
  mhf_model_destroy(c->model);
  mhf_record_destroy(c->record);
  mhf_psd_clear(&c->psd);
  free(c->y0);
  free(c->v0);
  free(c->out_dofs);
  free(c->out_dampers);
  free(c);
}

/* ---------------------------------------------------------------------- */
/* the reader's pieces for other input files (case/case_yaml.h)           */

static ctx ctx_of(const mhf__yctx *c) {
  ctx k = {c->file, c->err, c->opt};
  return k;
}
static loc loc_of(mhf__yloc l) {
  loc k = {l.line, l.col};
  return k;
}

int mhf__yaml_load(const char *name, const char *text, size_t len, struct fy_document **doc,
                   mhf_error *err) {
  return mhf__yaml_load_kind(name, "case", text, len, doc, err);
}

/* The checked text of a kind of input file (check_text, prescan) as a
 * libfyaml document: *doc NULL unless MHF_OK; a syntax error or an empty
 * file is an input error ("<what> is empty or not YAML"). */
static int load_document(const char *name, const char *kind, const char *what, const char *text,
                         size_t len, struct fy_document **doc, mhf_error *err) {
  *doc = NULL;
  int rc = check_text(name, kind, text, len, err);
  if (rc == MHF_OK)
    rc = prescan(name, kind, text, len, err);
  if (rc != MHF_OK)
    return rc;
  struct fy_diag *diag = quiet_diag();
  if (!diag)
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  struct fy_parse_cfg cfg = parse_cfg(diag);
  *doc = fy_document_build_from_string(&cfg, text, len);
  if (!*doc) {
    void *it = NULL;
    struct fy_diag_error *de = fy_diag_errors_iterate(diag, &it);
    if (de)
      rc = mhf_error_set(err, MHF_EINPUT, name, de->line > 0 ? de->line : 1,
                         de->column > 0 ? de->column : 1, "YAML syntax error: %s",
                         de->msg ? de->msg : "malformed YAML");
    else
      rc = mhf_error_set(err, MHF_EINPUT, name, 1, 1, "%s is empty or not YAML", what);
  }
  fy_diag_destroy(diag);
  return rc;
}

int mhf__yaml_load_kind(const char *name, const char *kind, const char *text, size_t len,
                        struct fy_document **doc, mhf_error *err) {
  char what[64];
  if (strcmp(kind, "case") == 0) /* the spectrum's SPEC (mhf__yaml_load) */
    snprintf(what, sizeof what, "the file");
  else
    snprintf(what, sizeof what, "the %s file", kind);
  return load_document(name, kind, what, text, len, doc, err);
}

struct fy_node *mhf__yaml_root(struct fy_document *doc) {
  return doc ? fy_document_root(doc) : NULL;
}

mhf__yloc mhf__yaml_loc(struct fy_node *n, mhf__yloc fallback) {
  loc l = node_loc(n, loc_of(fallback));
  mhf__yloc r = {l.line, l.col};
  return r;
}

int mhf__yaml_mapping(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                      const char *const *keys, mhf__ykeyval *out) {
  ctx k = ctx_of(c);
  size_t nk = 0;
  while (keys[nk])
    nk++;
  keyval *kv = calloc(nk + 1, sizeof *kv);
  if (!kv)
    return mhf_error_set(c->err, MHF_ENOMEM, c->file, 0, 0, "out of memory");
  int rc = mapping(&k, n, loc_of(at), what, keys, kv);
  for (size_t q = 0; q < nk; q++) {
    out[q].key = kv[q].key;
    out[q].val = kv[q].val;
    out[q].at.line = kv[q].at.line;
    out[q].at.col = kv[q].at.col;
  }
  free(kv);
  return rc;
}

int mhf__yaml_text(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what, char *buf,
                   size_t len) {
  ctx k = ctx_of(c);
  return scalar_text(&k, n, loc_of(at), what, buf, len);
}

int mhf__yaml_number(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                     double *out) {
  ctx k = ctx_of(c);
  return get_number(&k, n, loc_of(at), what, out);
}

int mhf__yaml_integer(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                      double lo, double hi, double *out) {
  ctx k = ctx_of(c);
  return get_integer(&k, n, loc_of(at), what, lo, hi, out);
}

int mhf__yaml_seq_count(struct fy_node *n) {
  return seq_count(n);
}

struct fy_node *mhf__yaml_seq_item(struct fy_node *n, int i) {
  return n && fy_node_get_type(n) == FYNT_SEQUENCE ? fy_node_sequence_get_by_index(n, i) : NULL;
}

int mhf__yaml_is(struct fy_node *n, const char *s) {
  if (!n || fy_node_get_type(n) != FYNT_SCALAR)
    return 0;
  size_t l = 0;
  const char *t = fy_node_get_scalar(n, &l);
  return t && l == strlen(s) && memcmp(t, s, l) == 0;
}

int mhf__yaml_excitation(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, mhf_case *cs,
                         const char *dir) {
  ctx k = ctx_of(c);
  return parse_excitation(&k, n, loc_of(at), cs, dir);
}

/* ---- the analysis settings as the plans' options ---- */

void mhf_linear_options_from_case(const mhf_case *cs, mhf_linear_options *opt) {
  memset(opt, 0, sizeof *opt);
  opt->kind = cs->linearization;
  opt->amplitude_dependent = 1;
  opt->causal_reference_hz = cs->causal_reference_hz;
  opt->causal_cutoff_ratio = cs->causal_cutoff_ratio;
}

void mhf_linear_iteration_from_case(const mhf_case *cs, mhf_linear_iteration *it) {
  memset(it, 0, sizeof *it);
  it->amplitude_ratio = cs->coulomb_amplitude_ratio;
  it->tol = cs->coulomb_tol;
  it->max_iter = (int)cs->coulomb_max_iter;
  it->relax = cs->coulomb_relax;
}
