/* _mhf.c - the CPython extension behind the mhf package (docs/python.md):
 * cases, the equivalent linear response (FFT, E10), the nonlinear stepper
 * (E1-E7), frequency responses (E10, E13) and describing functions (E8) of
 * libmhf, with NumPy arrays in and out.
 *
 * Rules of this file:
 *  - only the public API of include/mhf/ is used, and every call of it sits
 *    in the "library calls" section below (lib_*): when that API changes
 *    (issue 18) those functions change, not the Python-facing code;
 *  - the lib_* functions are plain C: they run with the GIL released, so
 *    two Python threads solve two cases on two cores; they touch no Python
 *    object and allocate every plan per call (no state shared between
 *    calls or between cases);
 *  - every Python input is converted (NumPy safe casts to float64, any
 *    layout) or refused with mhf.Error before the library sees it;
 *  - histories are handed to NumPy without a copy: the arrays share the
 *    mhf_history's memory, kept alive by a capsule that is their base.
 * The Python layer (python/mhf/__init__.py) adds the documented signatures,
 * the Damper and Response classes and the docstrings.
 */
#define PY_SSIZE_T_CLEAN
#include <Python.h>
#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION
#include <numpy/arrayobject.h>

#include <complex.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "mhf/case.h"
#include "mhf/describe.h"
#include "mhf/error.h"
#include "mhf/freq_modal.h"
#include "mhf/history.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"
#include "mhf/modal.h"
#include "mhf/model.h"
#include "mhf/record.h"
#include "mhf/response.h"
#include "mhf/stepper.h"

#if PY_VERSION_HEX < 0x030A0000
static PyObject *Py_NewRef(PyObject *o) {
  Py_INCREF(o);
  return o;
}
#endif

/* Run one statement with the GIL released: the library calls (lib_*). */
#define WITHOUT_GIL(stmt)                     \
  do {                                        \
    PyThreadState *ts_ = PyEval_SaveThread(); \
    stmt;                                     \
    PyEval_RestoreThread(ts_);                \
  } while (0)

/* The exception types (made once at import, immutable afterwards). */
static PyObject *Error_type, *ComputeError_type;

/* ======================================================================
 * Library calls. Plain C, called with the GIL released.
 * ====================================================================== */

/* An input error the library could not place is put at the case line it
 * comes from, as cli/run.c does (cases read from a file only). */
static int lib_place(mhf_error *err, const mhf_case *cs, long line) {
  if (cs->path[0] && !err->file[0] && (err->code == MHF_EINPUT || err->code == MHF_EUNSUPPORTED)) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    mhf_error_set(err, err->code, cs->path, line > 0 ? line : 1, 1, "%s", msg);
  }
  return err->code;
}

/* The default response duration of `mhf run`: the plan of the model without
 * its coulomb dampers (they do not count), mhf_default_duration. */
static int lib_default_duration(const mhf_case *cs, mhf_linearization kind, double *duration,
                                mhf_error *err) {
  if (cs->duration > 0) {
    *duration = cs->duration;
    return MHF_OK;
  }
  mhf_linear_options lo = {.kind = kind, .coulomb_off = 1};
  mhf_linear *L = mhf_linear_create(cs->model, &lo, err);
  if (L)
    *duration = mhf_default_duration(L, cs->record);
  mhf_linear_destroy(L);
  return L ? MHF_OK : lib_place(err, cs, cs->line_dampers);
}

static mhf_excitation lib_excitation(const mhf_case *cs) {
  mhf_excitation ex = {cs->record ? cs->record->a : NULL, cs->record ? cs->record->npts : 0,
                       cs->record ? cs->record->dt : 0.0};
  return ex;
}

/* What the caller asks of a run. */
typedef struct run_req {
  mhf_linearization kind;
  mhf_solver solver;
  double duration; /* 0 = default */
  double dt;       /* stepper step; 0 = the case's analysis.dt */
  const size_t *dofs, *dmps;
  size_t ndofs, ndmps; /* the outputs (all when not has_sel) */
  int has_sel;
} run_req;

/* What a run gives. */
typedef struct run_out {
  mhf_history *h;
  double duration, dt;
  mhf_warnings warn;
  /* linear */
  mhf_response_info info;
  mhf_solver_report rep;
  mhf_linear_iteration_info ii;
  /* nonlinear */
  mhf_stepper_stats stats; /* its arrays: nd each, the caller's */
  const char *path;        /* mhf_stepper_path: a static string */
} run_out;

/* Every written column finite (cli/run.c's check): an overflow is an error. */
static int lib_check_finite(const mhf_history *h, const run_req *q, const char *which,
                            mhf_error *err) {
  size_t n = h->n, nd = h->nd;
  for (size_t k = 0; k < h->nt; k++) {
    for (size_t c = 0; c < (q->has_sel ? q->ndofs : n); c++) {
      size_t i = q->has_sel ? q->dofs[c] : c;
      if (!isfinite(h->y[k * n + i]) || !isfinite(h->a[k * n + i]))
        return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                             "the %s response overflowed at DOF %zu, t = %.6g (the excitation or "
                             "the initial state is too large for double precision)",
                             which, i + 1, (double)k * h->dt);
    }
    for (size_t c = 0; c < (q->has_sel ? q->ndmps : nd); c++) {
      size_t j = q->has_sel ? q->dmps[c] : c;
      if (!isfinite(h->d[k * nd + j]) || !isfinite(h->f[k * nd + j]))
        return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                             "the %s response overflowed at damper %zu, t = %.6g", which, j + 1,
                             (double)k * h->dt);
    }
  }
  return MHF_OK;
}

/* `mhf run --method linear`: the default duration, the output step of a
 * free vibration from the stepper's choice, the plan with the case's
 * options, the amplitude iteration of coulomb / n_min dampers. */
static int lib_linear(const mhf_case *cs, const run_req *q, run_out *o, mhf_error *err) {
  const mhf_model *m = cs->model;
  int rc = lib_default_duration(cs, q->kind, &o->duration, err);
  if (rc)
    return rc;
  if (q->duration > 0)
    o->duration = q->duration;
  mhf_excitation ex = lib_excitation(cs);
  double dt_out = cs->record ? cs->record->dt : 0.0;
  if (!cs->record) {
    mhf_stepper_options so = {.dt = cs->dt,
                              .output_dt = cs->output_dt,
                              .reduced = cs->stepper_reduced,
                              .path = cs->stepper_path};
    mhf_stepper *st = mhf_stepper_create(m, &so, err);
    if (!st)
      return lib_place(err, cs, cs->line_dampers);
    dt_out = cs->output_dt > 0 ? cs->output_dt : mhf_stepper_step(st, &ex);
    mhf_stepper_destroy(st);
  }
  mhf_linear_options lo;
  mhf_linear_options_from_case(cs, &lo);
  lo.kind = q->kind;
  mhf_linear *L = mhf_linear_create(m, &lo, err);
  if (!L) {
    if (err->code == MHF_EUNSUPPORTED && cs->path[0]) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err->message);
      mhf_error_set(err, MHF_EUNSUPPORTED, cs->path, cs->line_dampers, 1, "%s", msg);
    }
    return err->code;
  }
  mhf_response_options ro = {.duration = o->duration,
                             .pad = cs->pad,
                             .dt = dt_out,
                             .solver = q->solver,
                             .dofs = q->has_sel ? q->dofs : NULL,
                             .ndofs = q->ndofs,
                             .dampers = q->has_sel ? q->dmps : NULL,
                             .ndampers = q->ndmps};
  mhf_linear_iteration it;
  mhf_linear_iteration_from_case(cs, &it);
  rc = mhf_linear_iterate(L, cs->record, cs->has_initial ? cs->y0 : NULL,
                          cs->has_initial ? cs->v0 : NULL, &ro, &it, &o->h, &o->info, &o->ii, err);
  o->rep = o->info.solver;
  int free_floating = rc == MHF_ESINGULAR && err->detail == MHF_DETAIL_FREE_FLOATING;
  if (rc) {
    if (free_floating && cs->path[0]) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err->message);
      mhf_error_set(err, MHF_EINPUT, cs->path, cs->line_stiffness, 1, "%s", msg);
    } else if (free_floating) {
      err->code = MHF_EINPUT; /* a structure that is not fixed: the input's fault */
    }
    rc = lib_place(err, cs, cs->line_analysis);
  } else if (lib_check_finite(o->h, q, "linear", err) ||
             (!isfinite(o->info.padding_energy_fraction) &&
              mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                            "the linear response overflowed: its energy is not finite"))) {
    rc = err->code;
  }
  for (size_t k = 0; k < L->warnings.n; k++) /* the plan's, then the responses' */
    mhf_warnings_add(&o->warn, "%s", L->warnings.text[k]);
  for (size_t k = 0; k < o->info.warnings.n; k++)
    mhf_warnings_add(&o->warn, "%s", o->info.warnings.text[k]);
  mhf_linear_destroy(L);
  if (rc) {
    mhf_history_destroy(o->h);
    o->h = NULL;
  } else {
    o->dt = o->h->dt;
  }
  return rc;
}

/* `mhf run --method nonlinear`: the default duration, the stepper with the
 * case's options (analysis.dt unless q->dt), the energy-balance warning. */
static int lib_nonlinear(const mhf_case *cs, const run_req *q, run_out *o, mhf_error *err) {
  int rc = lib_default_duration(cs, cs->linearization, &o->duration, err);
  if (rc)
    return rc;
  if (q->duration > 0)
    o->duration = q->duration;
  mhf_stepper_options so = {.dt = q->dt > 0 ? q->dt : cs->dt,
                            .output_dt = cs->output_dt,
                            .reduced = cs->stepper_reduced,
                            .path = cs->stepper_path};
  mhf_stepper *st = mhf_stepper_create(cs->model, &so, err);
  if (!st)
    return lib_place(err, cs, cs->line_dampers);
  mhf_excitation ex = lib_excitation(cs);
  rc = mhf_stepper_run(st, &ex, cs->has_initial ? cs->y0 : NULL, cs->has_initial ? cs->v0 : NULL,
                       o->duration, &o->h, &o->stats, err);
  o->path = mhf_stepper_path(st);
  mhf_stepper_destroy(st);
  if (rc)
    return lib_place(err, cs, cs->line_analysis);
  const mhf_stepper_stats *s = &o->stats;
  if (lib_check_finite(o->h, q, "nonlinear", err) || !isfinite(s->energy_input) ||
      !isfinite(s->energy_balance_error)) {
    if (!err->code)
      mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                    "the nonlinear response overflowed: its energies are not finite");
    mhf_history_destroy(o->h);
    o->h = NULL;
    return err->code;
  }
  if (s->energy_balance_error > 1e-3)
    mhf_warnings_add(&o->warn,
                     "the nonlinear energy balance error is %.3g (above 1e-3): try a smaller "
                     "analysis.dt",
                     s->energy_balance_error);
  o->dt = o->h->dt;
  return MHF_OK;
}

/* `mhf frf`'s linear curves: the plan of the case, mhf_freq_response at nw
 * angular frequencies into R, nw rows of n (+ nd with the deformations
 * L_j Y, with_d; then Y, nw x n, is the scratch of the responses). */
static int lib_frf(const mhf_case *cs, mhf_linearization kind, mhf_solver solver, const double *w,
                   size_t nw, int with_d, double complex *Y, double complex *R,
                   mhf_solver_report *rep, mhf_warnings *warn, mhf_error *err) {
  const mhf_model *m = cs->model;
  size_t n = m->n, nd = m->nd, ncol = n + (with_d ? nd : 0);
  if (!with_d)
    Y = R;
  mhf_linear_options lo = {.kind = kind};
  mhf_linear *L = mhf_linear_create(m, &lo, err);
  if (!L)
    return lib_place(err, cs, cs->line_dampers);
  for (size_t k = 0; k < L->warnings.n; k++)
    mhf_warnings_add(warn, "%s", L->warnings.text[k]);
  int rc = nw ? mhf_freq_response(L, solver, w, nw, Y, rep, warn, err) : MHF_OK;
  if (rc == MHF_ESINGULAR && err->detail == MHF_DETAIL_FREE_FLOATING)
    err->code = rc = MHF_EINPUT;
  mhf_linear_destroy(L);
  if (rc)
    return rc;
  for (size_t k = 0; k < nw * n; k++)
    if (!isfinite(creal(Y[k])) || !isfinite(cimag(Y[k])))
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "the frequency response overflowed at f = %.9g Hz",
                           w[k / n] / (2 * M_PI));
  for (size_t k = 0; with_d && k < nw; k++) {
    const double complex *y = Y + k * n;
    double complex *row = R + k * ncol;
    memcpy(row, y, n * sizeof(double complex));
    for (size_t j = 0; j < nd; j++) {
      double complex dj = 0;
      for (size_t i = 0; i < n; i++)
        dj += m->dampers[j].L[i] * y[i];
      row[n + j] = dj;
    }
  }
  return MHF_OK;
}

/* Read a case file with extra record folders. */
static int lib_read(const char *path, const char *const *dirs, size_t ndirs, mhf_case **cs,
                    mhf_error *err) {
  mhf_case_options opt = {dirs, ndirs, 0};
  return mhf_case_read(path, &opt, cs, err);
}

/* `mhf show`'s S, periods and modal ratios: the hysteretic plan of the
 * model without its coulomb dampers. S n x n (symmetric); out: periods,
 * zeta_inherent, zeta_equivalent, alpha_modal, n each. */
static int lib_show(const mhf_model *m0, double *S, double *out, mhf_error *err) {
  mhf_model *m = mhf_model_copy(m0, err);
  if (!m)
    return err->code;
  for (size_t j = 0; j < m->nd; j++)
    if (m->dampers[j].law == MHF_LAW_COULOMB)
      m->dampers[j].law = MHF_LAW_OFF;
  mhf_linear *L = mhf_linear_create(m, MHF_LINEARIZATION_HYSTERETIC, err);
  if (L) {
    size_t n = m->n;
    memcpy(S, L->S_full, n * n * sizeof(double));
    for (size_t r = 0; r < n; r++)
      out[r] = L->modes->omega[r] > 0 ? 2 * M_PI / L->modes->omega[r] : INFINITY;
    memcpy(out + n, L->zeta_inherent, n * sizeof(double));
    memcpy(out + 2 * n, L->zeta_equivalent, n * sizeof(double));
    memcpy(out + 3 * n, L->alpha_modal, n * sizeof(double));
  }
  mhf_linear_destroy(L);
  mhf_model_destroy(m);
  return L ? MHF_OK : err->code;
}

/* Describing functions of one damper at n (frequency, amplitude) pairs. */
static int lib_describe(const mhf_damper *d, const double *f, const double *a, size_t n,
                        double complex *k, mhf_error *err) {
  for (size_t i = 0; i < n; i++)
    if (mhf_describe(d, f[i], a[i], &k[i], err))
      return err->code;
  return MHF_OK;
}

/* C = M Phi diag(2 zeta omega) Phi^T M (classical damping, MODEL.md 1). */
static int lib_modal_damping(mhf_model *m, const double *zeta, mhf_error *err) {
  mhf_modes *md = mhf_modes_create(m->K, m->M, m->n, err);
  if (!md)
    return err->code;
  int rc = mhf_modes_damping(md, m->M, zeta, m->C, err);
  mhf_modes_destroy(md);
  return rc;
}

/* ======================================================================
 * Errors
 * ====================================================================== */

static int is_input_code(int code) {
  return code == MHF_EINPUT || code == MHF_EUSAGE || code == MHF_EIO || code == MHF_EUNSUPPORTED;
}

static int set_long_or_none(PyObject *exc, const char *name, long v) {
  PyObject *o = v > 0 ? PyLong_FromLong(v) : Py_NewRef(Py_None);
  if (!o)
    return -1;
  int rc = PyObject_SetAttrString(exc, name, o);
  Py_DECREF(o);
  return rc;
}

/* Raise mhf.Error (input) or mhf.ComputeError (computing) for err, with
 * code, status, message, file, line and column, and exit_code (the CLI's
 * exit status for it: 2 bad input, 1 a failure while computing); returns
 * NULL. */
static PyObject *raise_error(const mhf_error *err) {
  PyObject *type = is_input_code(err->code) ? Error_type : ComputeError_type;
  char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
  mhf_error_format(err, buf, sizeof buf);
  PyObject *text = PyUnicode_DecodeUTF8(buf, (Py_ssize_t)strlen(buf), "replace");
  PyObject *exc = text ? PyObject_CallOneArg(type, text) : NULL;
  Py_XDECREF(text);
  if (!exc)
    return NULL;
  PyObject *code = PyLong_FromLong(err->code);
  PyObject *status = PyUnicode_FromString(mhf_status_string(err->code));
  PyObject *msg = PyUnicode_DecodeUTF8(err->message, (Py_ssize_t)strlen(err->message), "replace");
  PyObject *file = err->file[0] ? PyUnicode_DecodeFSDefault(err->file) : Py_NewRef(Py_None);
  int bad = !code || !status || !msg || !file || PyObject_SetAttrString(exc, "code", code) ||
            PyObject_SetAttrString(exc, "status", status) ||
            PyObject_SetAttrString(exc, "message", msg) ||
            PyObject_SetAttrString(exc, "file", file) ||
            set_long_or_none(exc, "line", err->file[0] ? err->line : 0) ||
            set_long_or_none(exc, "column", err->file[0] ? err->col : 0) ||
            set_long_or_none(exc, "exit_code", is_input_code(err->code) ? 2 : 1);
  Py_XDECREF(code);
  Py_XDECREF(status);
  Py_XDECREF(msg);
  Py_XDECREF(file);
  if (!bad)
    PyErr_SetObject(type, exc);
  Py_DECREF(exc);
  return NULL;
}

/* mhf.Error for a bad argument (MHF_EINPUT, no file). */
static PyObject *input_error(const char *fmt, ...) {
  mhf_error err;
  mhf_error_clear(&err);
  err.code = MHF_EINPUT;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err.message, sizeof err.message, fmt, ap);
  va_end(ap);
  return raise_error(&err);
}

/* ======================================================================
 * Conversions
 * ====================================================================== */

/* obj as a new C-contiguous, aligned float64 array (NumPy's safe casts
 * only: integers, booleans and float32 convert; complex, text and objects
 * are refused), of ndim dimensions (-1: any), every entry finite. NULL
 * with mhf.Error set. */
static PyArrayObject *to_f64(PyObject *obj, const char *what, int ndim) {
  if (obj == Py_None) {
    input_error("%s: an array is needed, not None", what);
    return NULL;
  }
  PyArray_Descr *dt = PyArray_DescrFromType(NPY_DOUBLE);
  PyArrayObject *a = (PyArrayObject *)PyArray_FromAny(
      obj, dt, 0, 0, NPY_ARRAY_C_CONTIGUOUS | NPY_ARRAY_ALIGNED, NULL);
  if (!a) {
    if (PyErr_ExceptionMatches(PyExc_MemoryError))
      return NULL;
    PyObject *t, *v, *tb;
    PyErr_Fetch(&t, &v, &tb);
    PyObject *s = v ? PyObject_Str(v) : NULL;
    const char *why = s ? PyUnicode_AsUTF8(s) : NULL;
    if (!why)
      PyErr_Clear();
    input_error("%s: not an array of real numbers (%s)", what, why ? why : "unconvertible");
    Py_XDECREF(s);
    Py_XDECREF(t);
    Py_XDECREF(v);
    Py_XDECREF(tb);
    return NULL;
  }
  if (ndim >= 0 && PyArray_NDIM(a) != ndim) {
    input_error("%s: a %d-dimensional array is needed, not %d-dimensional", what, ndim,
                PyArray_NDIM(a));
    Py_DECREF(a);
    return NULL;
  }
  const double *x = PyArray_DATA(a);
  npy_intp size = PyArray_SIZE(a);
  for (npy_intp k = 0; k < size; k++)
    if (!isfinite(x[k])) {
      input_error("%s: entry %zd is %s (every entry must be finite)", what, (Py_ssize_t)k,
                  isnan(x[k]) ? "NaN" : "infinite");
      Py_DECREF(a);
      return NULL;
    }
  return a;
}

/* A float from obj (None: def); -1 with mhf.Error set when not a finite number. */
static int to_double(PyObject *obj, const char *what, double def, double *out) {
  if (!obj || obj == Py_None) {
    *out = def;
    return 0;
  }
  double v = PyFloat_AsDouble(obj);
  if (v == -1.0 && PyErr_Occurred()) {
    PyErr_Clear();
    input_error("%s: a number is needed", what);
    return -1;
  }
  if (!isfinite(v)) {
    input_error("%s: must be finite, not %g", what, v);
    return -1;
  }
  *out = v;
  return 0;
}

/* A NumPy array over memory kept alive by base (a new reference to base is
 * taken). dims/strides in elements of the type's size. */
static PyObject *share(void *data, int nd, const npy_intp *dims, const npy_intp *strides_el,
                       int type, PyObject *base, int writeable) {
  if (!data) /* an empty column set (no dampers): nothing to share */
    return PyArray_ZEROS(nd, (npy_intp *)dims, type, 0);
  npy_intp strides[2];
  npy_intp sz = type == NPY_CDOUBLE ? (npy_intp)sizeof(double complex) : (npy_intp)sizeof(double);
  for (int k = 0; k < nd; k++)
    strides[k] = strides_el[k] * sz;
  PyObject *arr = PyArray_New(&PyArray_Type, nd, (npy_intp *)dims, type, strides, data, 0,
                              writeable ? NPY_ARRAY_WRITEABLE : 0, NULL);
  if (!arr)
    return NULL;
  Py_INCREF(base);
  if (PyArray_SetBaseObject((PyArrayObject *)arr, base) < 0) {
    Py_DECREF(arr);
    return NULL;
  }
  return arr;
}

/* A new float64 array copied from x. */
static PyObject *copy_f64(const double *x, int nd, const npy_intp *dims) {
  PyObject *a = PyArray_SimpleNew(nd, (npy_intp *)dims, NPY_DOUBLE);
  if (a) {
    npy_intp size = PyArray_SIZE((PyArrayObject *)a);
    if (size)
      memcpy(PyArray_DATA((PyArrayObject *)a), x, (size_t)size * sizeof(double));
  }
  return a;
}

static PyObject *list_f64(const double *x, size_t n) {
  PyObject *l = PyList_New((Py_ssize_t)n);
  for (size_t i = 0; l && i < n; i++) {
    PyObject *v = PyFloat_FromDouble(x[i]);
    if (!v) {
      Py_CLEAR(l);
      break;
    }
    PyList_SET_ITEM(l, (Py_ssize_t)i, v);
  }
  return l;
}

static PyObject *list_sel(const double *x, const size_t *idx, size_t m) {
  PyObject *l = PyList_New((Py_ssize_t)m);
  for (size_t i = 0; l && i < m; i++) {
    PyObject *v = PyFloat_FromDouble(x[idx[i]]);
    if (!v) {
      Py_CLEAR(l);
      break;
    }
    PyList_SET_ITEM(l, (Py_ssize_t)i, v);
  }
  return l;
}

static PyObject *warnings_list(const mhf_warnings *w) {
  PyObject *l = PyList_New((Py_ssize_t)w->n);
  for (size_t k = 0; l && k < w->n; k++) {
    PyObject *s = PyUnicode_DecodeUTF8(w->text[k], (Py_ssize_t)strlen(w->text[k]), "replace");
    if (!s) {
      Py_CLEAR(l);
      break;
    }
    PyList_SET_ITEM(l, (Py_ssize_t)k, s);
  }
  return l;
}

/* d[key] = v, v stolen; -1 on error (v released). */
static int put(PyObject *d, const char *key, PyObject *v) {
  if (!v)
    return -1;
  int rc = PyDict_SetItemString(d, key, v);
  Py_DECREF(v);
  return rc;
}

/* A keyword argument naming one of n choices (None: def), else an input
 * error saying which are allowed. */
typedef struct choice {
  const char *name;
  int value;
} choice;
static int parse_choice(PyObject *o, const choice *cs, size_t n, int def, int *out,
                        const char *allowed) {
  if (!o || o == Py_None) {
    *out = def;
    return 0;
  }
  const char *s = PyUnicode_Check(o) ? PyUnicode_AsUTF8(o) : NULL;
  for (size_t i = 0; s && i < n; i++)
    if (strcmp(s, cs[i].name) == 0) {
      *out = cs[i].value;
      return 0;
    }
  PyErr_Clear();
  input_error(allowed);
  return -1;
}

static int parse_kind(PyObject *o, mhf_linearization def, mhf_linearization *out) {
  static const choice ks[] = {{"hysteretic", MHF_LINEARIZATION_HYSTERETIC},
                              {"viscous", MHF_LINEARIZATION_VISCOUS},
                              {"causal", MHF_LINEARIZATION_CAUSAL}};
  int v;
  if (parse_choice(o, ks, 3, (int)def, &v, "linearization: hysteretic, viscous or causal"))
    return -1;
  *out = (mhf_linearization)v;
  return 0;
}

static int parse_solver(PyObject *o, mhf_solver def, mhf_solver *out) {
  static const choice ks[] = {
      {"auto", MHF_SOLVER_AUTO}, {"direct", MHF_SOLVER_DIRECT}, {"modal", MHF_SOLVER_MODAL}};
  int v;
  if (parse_choice(o, ks, 3, (int)def, &v, "solver: auto, direct or modal"))
    return -1;
  *out = (mhf_solver)v;
  return 0;
}

/* ======================================================================
 * The case
 * ====================================================================== */

typedef struct CaseObject {
  PyObject_HEAD mhf_case *cs;
  int own;         /* 1: assembled here from arrays (freed here); 0: mhf_case_read's */
  double *S;       /* n x n: E9 as `mhf show` reports it */
  double *periods; /* 4 n: natural periods of (K, M), then zeta_inherent,
                      zeta_equivalent and alpha_modal (`mhf show`) */
} CaseObject;

static void case_free_parts(mhf_case *cs, int own) {
  if (!cs)
    return;
  if (!own) {
    mhf_case_destroy(cs);
    return;
  }
  mhf_model_destroy(cs->model);
  mhf_record_destroy(cs->record);
  free(cs->y0);
  free(cs->v0);
  free(cs);
}

static void Case_dealloc(CaseObject *self) {
  case_free_parts(self->cs, self->own);
  free(self->S);
  PyTypeObject *tp = Py_TYPE(self);
  tp->tp_free((PyObject *)self);
}

/* S and periods of a new case (with the GIL released). */
static PyObject *case_finish(CaseObject *self) {
  size_t n = self->cs->model->n;
  self->S = malloc((n * n + 4 * n) * sizeof(double));
  if (!self->S)
    return PyErr_NoMemory();
  self->periods = self->S + n * n;
  mhf_error err;
  mhf_error_clear(&err);
  int rc;
  WITHOUT_GIL(rc = lib_show(self->cs->model, self->S, self->periods, &err));
  if (rc)
    return raise_error(&err);
  return (PyObject *)self;
}

/* One damper from an object with the attributes of mhf.Damper. */
static int damper_from(PyObject *o, size_t j, size_t n, mhf_damper *d) {
  char what[96];
  PyObject *v;
#define GET(name) (v = PyObject_GetAttrString(o, name))
  if (!GET("law"))
    goto attr;
  const char *law = PyUnicode_Check(v) ? PyUnicode_AsUTF8(v) : NULL;
  int found = 0;
  for (int k = MHF_LAW_MHF; law && k <= MHF_LAW_OFF; k++)
    if (strcmp(law, mhf_law_name((mhf_law)k)) == 0)
      d->law = (mhf_law)k, found = 1;
  Py_DECREF(v);
  if (!found) {
    PyErr_Clear();
    input_error("damper %zu: law must be mhf, reid, coulomb, viscous or off", j + 1);
    return -1;
  }
  if (!GET("name"))
    goto attr;
  if (v == Py_None)
    snprintf(d->name, sizeof d->name, "d%zu", j + 1);
  else {
    const char *s = PyUnicode_Check(v) ? PyUnicode_AsUTF8(v) : NULL;
    if (!s || !*s || strlen(s) >= sizeof d->name || strpbrk(s, ", \t\n\r\"")) {
      Py_DECREF(v);
      PyErr_Clear();
      input_error(
          "damper %zu: name must be a non-empty text under %d characters without "
          "commas, quotes or spaces",
          j + 1, MHF_NAME_MAX);
      return -1;
    }
    snprintf(d->name, sizeof d->name, "%s", s);
  }
  Py_DECREF(v);
  static const char *const fields[] = {"mu", "gain", "count", "tau", "brace_stiffness", "n_min"};
  double *dst[] = {&d->mu, &d->gain, &d->count, &d->tau, &d->brace_stiffness, &d->n_min};
  for (int k = 0; k < 6; k++) {
    if (!GET(fields[k]))
      goto attr;
    int need = (k == 0 &&
                (d->law == MHF_LAW_MHF || d->law == MHF_LAW_REID || d->law == MHF_LAW_COULOMB)) ||
               (k == 1 && d->law != MHF_LAW_OFF);
    if (v == Py_None && need) {
      Py_DECREF(v);
      input_error("damper %s: %s is needed for law %s", d->name, fields[k], mhf_law_name(d->law));
      return -1;
    }
    snprintf(what, sizeof what, "damper %s: %s", d->name, fields[k]);
    int rc = to_double(v, what, k == 2 ? 1.0 : 0.0, dst[k]);
    Py_DECREF(v);
    if (rc)
      return -1;
  }
  if (!GET("L"))
    goto attr;
  snprintf(what, sizeof what, "damper %s: L", d->name);
  PyArrayObject *L = to_f64(v, what, 1);
  Py_DECREF(v);
  if (!L)
    return -1;
  if ((size_t)PyArray_DIM(L, 0) != n) {
    input_error("damper %s: L has %zd entries, the structure %zu DOFs", d->name,
                (Py_ssize_t)PyArray_DIM(L, 0), n);
    Py_DECREF(L);
    return -1;
  }
  memcpy(d->L, PyArray_DATA(L), n * sizeof(double));
  Py_DECREF(L);
  return 0;
#undef GET
attr:
  PyErr_Clear();
  input_error("damper %zu: not a damper (mhf.Damper(L, law=..., mu=..., gain=...))", j + 1);
  return -1;
}

/* An n x n matrix argument: 2-D (n, n), or 1-D (its diagonal) when diag_ok. */
static int matrix_arg(PyObject *o, const char *what, size_t n, int diag_ok, double *out) {
  PyArrayObject *a = to_f64(o, what, -1);
  if (!a)
    return -1;
  int nd = PyArray_NDIM(a);
  const double *x = PyArray_DATA(a);
  int ok = (nd == 2 && (size_t)PyArray_DIM(a, 0) == n && (size_t)PyArray_DIM(a, 1) == n) ||
           (diag_ok && nd == 1 && (size_t)PyArray_DIM(a, 0) == n);
  if (!ok) {
    input_error("%s: shape (%zu, %zu)%s is needed", what, n, n, diag_ok ? " or (n,)" : "");
    Py_DECREF(a);
    return -1;
  }
  if (nd == 1) {
    memset(out, 0, n * n * sizeof(double));
    for (size_t i = 0; i < n; i++)
      out[i + i * n] = x[i];
  } else {
    for (size_t i = 0; i < n; i++) /* row-major in, column-major out */
      for (size_t j = 0; j < n; j++)
        out[i + j * n] = x[i * n + j];
  }
  Py_DECREF(a);
  return 0;
}

/* A vector of n finite entries (NULL/None: fill with def). */
static int vector_arg(PyObject *o, const char *what, size_t n, double def, double *out) {
  if (!o || o == Py_None) {
    for (size_t i = 0; i < n; i++)
      out[i] = def;
    return 0;
  }
  PyArrayObject *a = to_f64(o, what, -1);
  if (!a)
    return -1;
  if (PyArray_NDIM(a) == 0 && def >= 0) { /* a scalar for every entry */
    double v = *(double *)PyArray_DATA(a);
    for (size_t i = 0; i < n; i++)
      out[i] = v;
  } else if (PyArray_NDIM(a) != 1 || (size_t)PyArray_DIM(a, 0) != n) {
    input_error("%s: %zu entries are needed", what, n);
    Py_DECREF(a);
    return -1;
  } else {
    memcpy(out, PyArray_DATA(a), n * sizeof(double));
  }
  Py_DECREF(a);
  return 0;
}

static int text_arg(PyObject *o, const char *what, char *out, size_t len) {
  const char *s = PyUnicode_Check(o) ? PyUnicode_AsUTF8(o) : NULL;
  if (!s || strlen(s) >= len) {
    PyErr_Clear();
    input_error("%s: a text of under %zu characters is needed", what, len);
    return -1;
  }
  snprintf(out, len, "%s", s);
  return 0;
}

static int units_arg(PyObject *o, mhf_case *cs) {
  if (!o || o == Py_None)
    return 0;
  static const char *const keys[] = {"force", "length", "time"};
  char *dst[] = {cs->unit_force, cs->unit_length, cs->unit_time};
  if (!PyDict_Check(o)) {
    input_error("units: a dict such as {'force': 'kN', 'length': 'cm', 'time': 's'}");
    return -1;
  }
  for (int k = 0; k < 3; k++) {
    PyObject *v = PyDict_GetItemString(o, keys[k]);
    if (v && text_arg(v, "units", dst[k], MHF_UNIT_MAX))
      return -1;
  }
  return 0;
}

/* The model part of mhf.Case(...). */
static int case_model(mhf_case *cs, PyObject *M, PyObject *K, PyObject *C, PyObject *zeta,
                      PyObject *dampers, PyObject *direction) {
  PyArrayObject *Ka = to_f64(K, "K", 2);
  if (!Ka)
    return -1;
  size_t n = (size_t)PyArray_DIM(Ka, 0);
  Py_DECREF(Ka);
  if (n == 0 || n > 100000) {
    input_error("K: between 1 and 100000 DOFs are needed, not %zu", n);
    return -1;
  }
  PyObject *seq = PySequence_Fast(dampers ? dampers : Py_None, "dampers: a sequence of mhf.Damper");
  if (!seq) {
    PyErr_Clear();
    input_error("dampers: a sequence of mhf.Damper");
    return -1;
  }
  size_t nd = (size_t)PySequence_Fast_GET_SIZE(seq);
  mhf_error err;
  mhf_error_clear(&err);
  if (!(cs->model = mhf_model_create(n, nd, &err))) {
    Py_DECREF(seq);
    raise_error(&err);
    return -1;
  }
  mhf_model *m = cs->model;
  int rc = matrix_arg(M, "M", n, 1, m->M) || matrix_arg(K, "K", n, 0, m->K) ||
           (C && C != Py_None && matrix_arg(C, "C", n, 0, m->C)) ||
           vector_arg(direction, "direction", n, 1.0, m->r);
  for (size_t j = 0; !rc && j < nd; j++) {
    rc = damper_from(PySequence_Fast_GET_ITEM(seq, (Py_ssize_t)j), j, n, &m->dampers[j]);
    for (size_t k = 0; !rc && k < j; k++)
      if (strcmp(m->dampers[k].name, m->dampers[j].name) == 0) {
        input_error("damper name '%s' is used twice", m->dampers[j].name);
        rc = -1;
      }
  }
  Py_DECREF(seq);
  if (rc)
    return -1;
  if (mhf_model_validate(m, &err)) {
    raise_error(&err);
    return -1;
  }
  if (zeta && zeta != Py_None) {
    if (C && C != Py_None) {
      input_error("C and zeta: give one of them (zeta makes a classical C)");
      return -1;
    }
    double *z = malloc(n * sizeof(double));
    if (!z || vector_arg(zeta, "zeta", n, 0.0, z)) {
      if (!z)
        PyErr_NoMemory();
      free(z);
      return -1;
    }
    for (size_t i = 0; i < n; i++)
      if (z[i] < 0) {
        free(z);
        input_error("zeta: damping ratios must be >= 0");
        return -1;
      }
    WITHOUT_GIL(rc = lib_modal_damping(m, z, &err));
    free(z);
    if (rc) {
      raise_error(&err);
      return -1;
    }
  }
  return 0;
}

/* The excitation and initial state part of mhf.Case(...). */
static int case_excitation(mhf_case *cs, PyObject *record, PyObject *dt, PyObject *y0,
                           PyObject *v0) {
  size_t n = cs->model->n;
  mhf_error err;
  mhf_error_clear(&err);
  if (record && record != Py_None) {
    double step;
    if (!dt || dt == Py_None) {
      input_error("dt: the record's sample step is needed with a record");
      return -1;
    }
    if (to_double(dt, "dt", 0, &step))
      return -1;
    if (!(step > 0)) {
      input_error("dt: must be > 0, not %g", step);
      return -1;
    }
    PyArrayObject *a = to_f64(record, "record", 1);
    if (!a)
      return -1;
    size_t npts = (size_t)PyArray_DIM(a, 0);
    if (npts < 2) {
      Py_DECREF(a);
      input_error("record: at least 2 samples are needed");
      return -1;
    }
    cs->record = mhf_record_create(npts, step, &err);
    if (cs->record)
      memcpy(cs->record->a, PyArray_DATA(a), npts * sizeof(double));
    Py_DECREF(a);
    if (!cs->record) {
      raise_error(&err);
      return -1;
    }
    cs->excitation = MHF_EXCITATION_GROUND;
  } else if (dt && dt != Py_None) {
    input_error("dt: the sample step of a record; there is no record");
    return -1;
  }
  cs->y0 = calloc(n, sizeof(double));
  cs->v0 = calloc(n, sizeof(double));
  if (!cs->y0 || !cs->v0) {
    PyErr_NoMemory();
    return -1;
  }
  cs->has_initial = (y0 && y0 != Py_None) || (v0 && v0 != Py_None);
  if ((y0 && y0 != Py_None && vector_arg(y0, "y0", n, -1.0, cs->y0)) ||
      (v0 && v0 != Py_None && vector_arg(v0, "v0", n, -1.0, cs->v0)))
    return -1;
  return 0;
}

static PyObject *Case_new(PyTypeObject *type, PyObject *args, PyObject *kw) {
  static char *kwlist[] = {"M",    "K",     "C",    "dampers", "record", "dt", "direction",
                           "name", "units", "zeta", "y0",      "v0",     NULL};
  PyObject *M, *K, *C = NULL, *dampers = NULL, *record = NULL, *dt = NULL, *direction = NULL;
  PyObject *name = NULL, *units = NULL, *zeta = NULL, *y0 = NULL, *v0 = NULL;
  if (!PyArg_ParseTupleAndKeywords(args, kw, "OO|OOOOOOOOOO", kwlist, &M, &K, &C, &dampers, &record,
                                   &dt, &direction, &name, &units, &zeta, &y0, &v0))
    return NULL;
  CaseObject *self = (CaseObject *)type->tp_alloc(type, 0);
  if (!self)
    return NULL;
  self->own = 1;
  mhf_case *cs = self->cs = calloc(1, sizeof *cs);
  if (!cs) {
    Py_DECREF(self);
    return PyErr_NoMemory();
  }
  cs->pad = -1; /* the case reader's defaults */
  snprintf(cs->name, sizeof cs->name, "case");
  snprintf(cs->unit_force, MHF_UNIT_MAX, "force");
  snprintf(cs->unit_length, MHF_UNIT_MAX, "length");
  snprintf(cs->unit_time, MHF_UNIT_MAX, "s");
  PyObject *empty = PyTuple_New(0);
  if (!empty ||
      case_model(cs, M, K, C, zeta, dampers && dampers != Py_None ? dampers : empty, direction) ||
      case_excitation(cs, record, dt, y0, v0) ||
      (name && name != Py_None && text_arg(name, "name", cs->name, sizeof cs->name)) ||
      units_arg(units, cs)) {
    Py_XDECREF(empty);
    Py_DECREF(self);
    return NULL;
  }
  Py_DECREF(empty);
  if (!case_finish(self)) {
    Py_DECREF(self);
    return NULL;
  }
  return (PyObject *)self;
}

/* Case._read(path, records): mhf_case_read with the record folders. */
static PyObject *Case_read(PyTypeObject *type, PyObject *args) {
  PyObject *path_o, *dirs_o;
  if (!PyArg_ParseTuple(args, "O&O", PyUnicode_FSConverter, &path_o, &dirs_o))
    return NULL;
  PyObject *seq = PySequence_Fast(dirs_o, "records: a list of folders");
  if (!seq) {
    Py_DECREF(path_o);
    return NULL;
  }
  Py_ssize_t nd = PySequence_Fast_GET_SIZE(seq);
  PyObject **enc = calloc((size_t)nd + 1, sizeof(PyObject *));
  const char **dirs = calloc((size_t)nd + 1, sizeof(char *));
  PyObject *result = NULL;
  if (!enc || !dirs) {
    PyErr_NoMemory();
    goto done;
  }
  for (Py_ssize_t k = 0; k < nd; k++) {
    if (!PyUnicode_FSConverter(PySequence_Fast_GET_ITEM(seq, k), &enc[k]))
      goto done;
    dirs[k] = PyBytes_AS_STRING(enc[k]);
  }
  mhf_error err;
  mhf_error_clear(&err);
  mhf_case *cs = NULL;
  const char *path = PyBytes_AS_STRING(path_o);
  int rc;
  WITHOUT_GIL(rc = lib_read(path, dirs, (size_t)nd, &cs, &err));
  if (rc) {
    raise_error(&err);
    goto done;
  }
  CaseObject *self = (CaseObject *)type->tp_alloc(type, 0);
  if (!self) {
    mhf_case_destroy(cs);
    goto done;
  }
  self->cs = cs;
  self->own = 0;
  result = case_finish(self);
  if (!result)
    Py_DECREF(self);
done:
  for (Py_ssize_t k = 0; enc && k < nd; k++)
    Py_XDECREF(enc[k]);
  free(enc);
  free(dirs);
  Py_DECREF(seq);
  Py_DECREF(path_o);
  return result;
}

/* ---- attributes ---- */

static PyObject *Case_get_n(CaseObject *self, void *c) {
  (void)c;
  return PyLong_FromSize_t(self->cs->model->n);
}

/* M, K, C, S: read-only views of the case's matrices (symmetric; the
 * column-major storage is shown with Fortran strides). */
static PyObject *matrix_view(CaseObject *self, double *A) {
  npy_intp n = (npy_intp)self->cs->model->n, dims[2] = {n, n}, st[2] = {1, n};
  return share(A, 2, dims, st, NPY_DOUBLE, (PyObject *)self, 0);
}
static PyObject *Case_get_M(CaseObject *self, void *c) {
  (void)c;
  return matrix_view(self, self->cs->model->M);
}
static PyObject *Case_get_K(CaseObject *self, void *c) {
  (void)c;
  return matrix_view(self, self->cs->model->K);
}
static PyObject *Case_get_C(CaseObject *self, void *c) {
  (void)c;
  return matrix_view(self, self->cs->model->C);
}
static PyObject *Case_get_S(CaseObject *self, void *c) {
  (void)c;
  return matrix_view(self, self->S);
}
/* periods (k = 0), zeta_inherent, zeta_equivalent, alpha_modal (k = 1..3) */
static PyObject *Case_get_modal(CaseObject *self, void *c) {
  size_t k = (size_t)(uintptr_t)c;
  npy_intp n = (npy_intp)self->cs->model->n, st = 1;
  return share(self->periods + k * (size_t)n, 1, &n, &st, NPY_DOUBLE, (PyObject *)self, 0);
}
static PyObject *Case_get_direction(CaseObject *self, void *c) {
  (void)c;
  npy_intp n = (npy_intp)self->cs->model->n, st = 1;
  return share(self->cs->model->r, 1, &n, &st, NPY_DOUBLE, (PyObject *)self, 0);
}
static PyObject *Case_get_record(CaseObject *self, void *c) {
  (void)c;
  const mhf_record *r = self->cs->record;
  if (!r)
    Py_RETURN_NONE;
  npy_intp n = (npy_intp)r->npts, st = 1;
  return share(r->a, 1, &n, &st, NPY_DOUBLE, (PyObject *)self, 0);
}
static PyObject *Case_get_dt(CaseObject *self, void *c) {
  (void)c;
  if (!self->cs->record)
    Py_RETURN_NONE;
  return PyFloat_FromDouble(self->cs->record->dt);
}
static PyObject *Case_get_name(CaseObject *self, void *c) {
  (void)c;
  return PyUnicode_DecodeUTF8(self->cs->name, (Py_ssize_t)strlen(self->cs->name), "replace");
}
static PyObject *Case_get_path(CaseObject *self, void *c) {
  (void)c;
  if (!self->cs->path[0])
    Py_RETURN_NONE;
  return PyUnicode_DecodeFSDefault(self->cs->path);
}
static PyObject *Case_get_units(CaseObject *self, void *c) {
  (void)c;
  return Py_BuildValue("{s:s,s:s,s:s}", "force", self->cs->unit_force, "length",
                       self->cs->unit_length, "time", self->cs->unit_time);
}
static PyObject *Case_get_initial(CaseObject *self, void *c) {
  (void)c;
  const mhf_case *cs = self->cs;
  if (!cs->has_initial)
    Py_RETURN_NONE;
  npy_intp n = (npy_intp)cs->model->n;
  PyObject *y = copy_f64(cs->y0, 1, &n), *v = y ? copy_f64(cs->v0, 1, &n) : NULL;
  if (!v) {
    Py_XDECREF(y);
    return NULL;
  }
  return Py_BuildValue("(NN)", y, v);
}

/* Damper parameters as dicts (mhf.Case.dampers makes mhf.Damper of them). */
static PyObject *Case_damper_dicts(CaseObject *self, PyObject *unused) {
  (void)unused;
  const mhf_model *m = self->cs->model;
  PyObject *l = PyList_New((Py_ssize_t)m->nd);
  for (size_t j = 0; l && j < m->nd; j++) {
    const mhf_damper *d = &m->dampers[j];
    npy_intp n = (npy_intp)m->n;
    PyObject *L = copy_f64(d->L, 1, &n);
    PyObject *o = L ? Py_BuildValue("{s:N,s:s,s:d,s:d,s:d,s:d,s:d,s:d,s:s}", "L", L, "law",
                                    mhf_law_name(d->law), "mu", d->mu, "gain", d->gain, "count",
                                    d->count, "tau", d->tau, "brace_stiffness", d->brace_stiffness,
                                    "n_min", d->n_min, "name", d->name)
                    : NULL;
    if (!o) {
      Py_CLEAR(l);
      break;
    }
    PyList_SET_ITEM(l, (Py_ssize_t)j, o);
  }
  return l;
}

/* ---- runs ---- */

/* The outputs of a run: None (the case's analysis.outputs, else all) or a
 * dict {"dofs": [1-based numbers], "dampers": [names]}. Index arrays into
 * *own (freed by the caller). */
static int outputs_arg(PyObject *o, const mhf_case *cs, run_req *q, size_t **own) {
  const mhf_model *m = cs->model;
  *own = NULL;
  if (!o || o == Py_None) {
    q->has_sel = cs->has_outputs;
    q->dofs = cs->out_dofs, q->ndofs = cs->nout_dofs;
    q->dmps = cs->out_dampers, q->ndmps = cs->nout_dampers;
    return 0;
  }
  PyObject *key, *val;
  Py_ssize_t at = 0;
  while (PyDict_Check(o) && PyDict_Next(o, &at, &key, &val)) {
    const char *k = PyUnicode_Check(key) ? PyUnicode_AsUTF8(key) : NULL;
    if (!k || (strcmp(k, "dofs") != 0 && strcmp(k, "dampers") != 0)) {
      PyErr_Clear();
      input_error("outputs: the keys are 'dofs' and 'dampers'");
      return -1;
    }
  }
  if (!PyDict_Check(o)) {
    input_error("outputs: a dict {'dofs': [1, 6], 'dampers': ['s1a']} (or None for all)");
    return -1;
  }
  size_t *idx = calloc(m->n + m->nd + 1, sizeof(size_t));
  if (!idx) {
    PyErr_NoMemory();
    return -1;
  }
  *own = idx;
  unsigned char *seen = calloc(m->n + m->nd + 1, 1);
  if (!seen) {
    PyErr_NoMemory();
    return -1;
  }
  int rc = 0;
  size_t count[2] = {0, 0};
  for (int kind = 0; kind < 2 && !rc; kind++) {
    PyObject *v = PyDict_GetItemString(o, kind == 0 ? "dofs" : "dampers");
    size_t lim = kind == 0 ? m->n : m->nd, base = kind == 0 ? 0 : m->n;
    if (!v || (PyUnicode_Check(v) && strcmp(PyUnicode_AsUTF8(v), "all") == 0)) {
      for (size_t i = 0; i < lim; i++)
        seen[base + i] = 1;
      continue;
    }
    PyObject *seq = PySequence_Fast(v, "outputs: lists");
    if (!seq) {
      PyErr_Clear();
      input_error("outputs['%s']: a list", kind == 0 ? "dofs" : "dampers");
      rc = -1;
      break;
    }
    for (Py_ssize_t k = 0; !rc && k < PySequence_Fast_GET_SIZE(seq); k++) {
      PyObject *it = PySequence_Fast_GET_ITEM(seq, k);
      long i = -1;
      if (kind == 1 && PyUnicode_Check(it)) {
        const char *s = PyUnicode_AsUTF8(it);
        for (size_t j = 0; s && j < m->nd; j++)
          if (strcmp(m->dampers[j].name, s) == 0)
            i = (long)j;
        if (i < 0)
          input_error("outputs: no damper is named '%s'", s ? s : "?"), rc = -1;
      } else {
        long v1 = PyLong_Check(it) ? PyLong_AsLong(it) : -1;
        if (v1 < 1 || (size_t)v1 > lim) {
          PyErr_Clear();
          input_error("outputs['%s']: numbers from 1 to %zu%s", kind == 0 ? "dofs" : "dampers", lim,
                      kind == 1 ? " or damper names" : "");
          rc = -1;
        }
        i = v1 - 1;
      }
      if (!rc)
        seen[base + (size_t)i] = 1;
    }
    Py_DECREF(seq);
  }
  for (size_t i = 0; !rc && i < m->n + m->nd; i++)
    if (seen[i])
      idx[count[i >= m->n]++ + (i >= m->n ? m->n : 0)] = i < m->n ? i : i - m->n;
  free(seen);
  q->has_sel = 1;
  q->dofs = idx, q->ndofs = count[0];
  q->dmps = idx + m->n, q->ndmps = count[1];
  return rc;
}

static void free_history_capsule(PyObject *cap) {
  mhf_history_destroy(PyCapsule_GetPointer(cap, "mhf_history"));
}

/* The run's arrays and peaks: (t, y, a, d, f, peaks). The history moves
 * into a capsule that the arrays share. */
static PyObject *history_tuple(mhf_history *h, const run_req *q) {
  PyObject *cap = PyCapsule_New(h, "mhf_history", free_history_capsule);
  if (!cap) {
    mhf_history_destroy(h);
    return NULL;
  }
  npy_intp nt = (npy_intp)h->nt, n = (npy_intp)h->n, nd = (npy_intp)h->nd;
  npy_intp dy[2] = {nt, n}, sy[2] = {n, 1}, dd[2] = {nt, nd}, sd[2] = {nd, 1};
  PyObject *t = PyArray_SimpleNew(1, &nt, NPY_DOUBLE);
  if (t)
    for (npy_intp k = 0; k < nt; k++)
      ((double *)PyArray_DATA((PyArrayObject *)t))[k] = (double)k * h->dt;
  PyObject *y = share(h->y, 2, dy, sy, NPY_DOUBLE, cap, 1);
  PyObject *a = share(h->a, 2, dy, sy, NPY_DOUBLE, cap, 1);
  PyObject *d = share(h->d, 2, dd, sd, NPY_DOUBLE, cap, 1);
  PyObject *f = share(h->f, 2, dd, sd, NPY_DOUBLE, cap, 1);
  PyObject *peaks = PyDict_New();
  double *p = malloc((2 * h->n + 2 * h->nd + 1) * sizeof(double));
  size_t *all = malloc((h->n + h->nd + 1) * sizeof(size_t));
  int bad = !t || !y || !a || !d || !f || !peaks || !p || !all;
  if (!bad) {
    for (size_t i = 0; i < h->n || i < h->nd; i++)
      all[i] = i;
    const size_t *di = q->has_sel ? q->dofs : all, *ji = q->has_sel ? q->dmps : all;
    size_t ny = q->has_sel ? q->ndofs : h->n, nj = q->has_sel ? q->ndmps : h->nd;
    mhf_history_peaks(h, p, p + h->n, p + 2 * h->n, p + 2 * h->n + h->nd);
    bad = put(peaks, "displacement", list_sel(p, di, ny)) ||
          put(peaks, "absolute_acceleration", list_sel(p + h->n, di, ny)) ||
          put(peaks, "damper_deformation", list_sel(p + 2 * h->n, ji, nj)) ||
          put(peaks, "damper_force", list_sel(p + 2 * h->n + h->nd, ji, nj));
  }
  free(p);
  free(all);
  Py_DECREF(cap);
  if (bad) {
    if (!PyErr_Occurred())
      PyErr_NoMemory();
    Py_XDECREF(t), Py_XDECREF(y), Py_XDECREF(a), Py_XDECREF(d), Py_XDECREF(f);
    Py_XDECREF(peaks);
    return NULL;
  }
  return Py_BuildValue("(NNNNNN)", t, y, a, d, f, peaks);
}

/* A run's result (t, y, a, d, f, peaks, info) from its history (taken
 * over: made into arrays, or destroyed when bad or on failure) and info
 * (a new reference, stolen; NULL when bad). */
static PyObject *run_result(mhf_history *h, const run_req *q, PyObject *info, int bad) {
  PyObject *hist = bad ? NULL : history_tuple(h, q);
  if (bad)
    mhf_history_destroy(h);
  if (!hist) {
    Py_XDECREF(info);
    return NULL;
  }
  PyObject *out = Py_BuildValue("(OOOOOON)", PyTuple_GET_ITEM(hist, 0), PyTuple_GET_ITEM(hist, 1),
                                PyTuple_GET_ITEM(hist, 2), PyTuple_GET_ITEM(hist, 3),
                                PyTuple_GET_ITEM(hist, 4), PyTuple_GET_ITEM(hist, 5), info);
  Py_DECREF(hist);
  return out;
}

/* Case._linear(linearization, solver, duration, outputs) ->
 * (t, y, a, d, f, peaks, info) */
static PyObject *Case_linear(CaseObject *self, PyObject *args) {
  PyObject *kind_o, *solver_o, *dur_o, *outputs_o;
  if (!PyArg_ParseTuple(args, "OOOO", &kind_o, &solver_o, &dur_o, &outputs_o))
    return NULL;
  const mhf_case *cs = self->cs;
  run_req q;
  memset(&q, 0, sizeof q);
  size_t *own = NULL;
  if (parse_kind(kind_o, cs->linearization, &q.kind) ||
      parse_solver(solver_o, cs->solver, &q.solver) ||
      to_double(dur_o, "duration", 0.0, &q.duration) || outputs_arg(outputs_o, cs, &q, &own)) {
    free(own);
    return NULL;
  }
  if (dur_o != Py_None && !(q.duration > 0)) {
    free(own);
    return input_error("duration: must be > 0 (or None for the default)");
  }
  run_out o;
  memset(&o, 0, sizeof o);
  mhf_error err;
  mhf_error_clear(&err);
  int rc;
  WITHOUT_GIL(rc = lib_linear(cs, &q, &o, &err));
  if (rc) {
    free(own);
    return raise_error(&err);
  }
  PyObject *info = PyDict_New();
  const mhf_solver_report *r = &o.rep;
  int bad =
      !info || put(info, "linearization", PyUnicode_FromString(mhf_linearization_name(q.kind))) ||
      put(info, "solver", PyUnicode_FromString(r->used == MHF_SOLVER_MODAL ? "modal" : "direct")) ||
      put(info, "nfft", PyLong_FromSize_t(o.info.nfft)) ||
      put(info, "pad_s", PyFloat_FromDouble(o.info.pad_s)) ||
      put(info, "padding_energy_fraction", PyFloat_FromDouble(o.info.padding_energy_fraction)) ||
      put(info, "duration", PyFloat_FromDouble(o.duration)) ||
      put(info, "dt", PyFloat_FromDouble(o.dt)) || put(info, "warnings", warnings_list(&o.warn));
  if (!bad && r->used == MHF_SOLVER_MODAL)
    bad = put(info, "modal_form",
              PyUnicode_FromString(r->form == MHF_MODAL_CLASSICAL ? "classical" : "state-space")) ||
          put(info, "modal_verified_rel", PyFloat_FromDouble(r->verify_rel)) ||
          put(info, "modal_basis",
              Py_BuildValue("{s:d,s:d,s:d}", "defect", r->basis_defect, "condition", r->condition,
                            "near_error", r->near_error));
  if (!bad && o.ii.iterations > 0)
    bad = put(info, "amplitude_iteration",
              Py_BuildValue("{s:i,s:O,s:d,s:n}", "iterations", o.ii.iterations, "converged",
                            o.ii.converged ? Py_True : Py_False, "change", o.ii.change,
                            "locked_dampers", (Py_ssize_t)o.ii.locked));
  PyObject *out = run_result(o.h, &q, info, bad); /* (q's outputs live in own) */
  free(own);
  return out;
}

/* Case._nonlinear(dt, duration) -> (t, y, a, d, f, peaks, info) */
static PyObject *Case_nonlinear(CaseObject *self, PyObject *args) {
  PyObject *dt_o, *dur_o;
  if (!PyArg_ParseTuple(args, "OO", &dt_o, &dur_o))
    return NULL;
  const mhf_case *cs = self->cs;
  run_req q;
  memset(&q, 0, sizeof q);
  q.kind = cs->linearization;
  q.has_sel = cs->has_outputs;
  q.dofs = cs->out_dofs, q.ndofs = cs->nout_dofs;
  q.dmps = cs->out_dampers, q.ndmps = cs->nout_dampers;
  if (to_double(dt_o, "dt", 0.0, &q.dt) || to_double(dur_o, "duration", 0.0, &q.duration))
    return NULL;
  if (dt_o != Py_None && !(q.dt > 0))
    return input_error("dt: must be > 0 (or None for the automatic step)");
  if (dur_o != Py_None && !(q.duration > 0))
    return input_error("duration: must be > 0 (or None for the default)");
  size_t nd = cs->model->nd;
  run_out o;
  memset(&o, 0, sizeof o);
  double *st = calloc(2 * nd + 1, sizeof(double));
  if (!st)
    return PyErr_NoMemory();
  o.stats.energy_dissipated = st;
  o.stats.stick_fraction = st + nd;
  mhf_error err;
  mhf_error_clear(&err);
  int rc;
  WITHOUT_GIL(rc = lib_nonlinear(cs, &q, &o, &err));
  if (rc) {
    free(st);
    return raise_error(&err);
  }
  const mhf_stepper_stats *s = &o.stats;
  PyObject *info = PyDict_New();
  int bad = !info || put(info, "solver", PyUnicode_FromString("stepper")) ||
            put(info, "stepper", PyUnicode_FromString(cs->stepper_reduced ? "reduced" : "full")) ||
            put(info, "path", PyUnicode_FromString(o.path ? o.path : "dense")) ||
            put(info, "dt_step", PyFloat_FromDouble(s->dt_step)) ||
            put(info, "steps", PyLong_FromSize_t(s->steps)) ||
            put(info, "energy_balance_error", PyFloat_FromDouble(s->energy_balance_error)) ||
            put(info, "stick_fraction", list_f64(s->stick_fraction, nd)) ||
            put(info, "energy_dissipated", list_f64(s->energy_dissipated, nd)) ||
            put(info, "energy",
                Py_BuildValue("{s:d,s:d,s:d,s:d,s:d}", "input", s->energy_input, "kinetic",
                              s->energy_kinetic, "strain", s->energy_strain, "inherent_damping",
                              s->energy_inherent, "dampers", s->energy_dampers)) ||
            put(info, "duration", PyFloat_FromDouble(o.duration)) ||
            put(info, "dt", PyFloat_FromDouble(o.dt)) ||
            put(info, "warnings", warnings_list(&o.warn));
  free(st);
  return run_result(o.h, &q, info, bad);
}

/* Case._frf(freq_hz, dampers, linearization, solver) -> complex (nf, n [+ nd]) */
static PyObject *Case_frf(CaseObject *self, PyObject *args) {
  PyObject *f_o, *kind_o, *solver_o;
  int with_d;
  if (!PyArg_ParseTuple(args, "OpOO", &f_o, &with_d, &kind_o, &solver_o))
    return NULL;
  const mhf_case *cs = self->cs;
  mhf_linearization kind;
  mhf_solver solver;
  if (parse_kind(kind_o, cs->linearization, &kind) || parse_solver(solver_o, cs->solver, &solver))
    return NULL;
  PyArrayObject *fa = to_f64(f_o, "freq_hz", -1);
  if (!fa)
    return NULL;
  if (PyArray_NDIM(fa) > 1) {
    Py_DECREF(fa);
    return input_error("freq_hz: a number or a 1-dimensional array");
  }
  size_t nf = (size_t)PyArray_SIZE(fa), n = cs->model->n, nd = cs->model->nd;
  size_t ncol = n + (with_d ? nd : 0);
  npy_intp dims[2] = {(npy_intp)nf, (npy_intp)ncol};
  PyObject *out = PyArray_SimpleNew(2, dims, NPY_CDOUBLE);
  double *w = malloc((nf + 1) * sizeof(double));
  double complex *Y = with_d ? malloc((nf * n + 1) * sizeof(double complex)) : NULL;
  if (!out || !w || (with_d && !Y)) {
    Py_DECREF(fa);
    Py_XDECREF(out);
    free(w);
    free(Y);
    return PyErr_Occurred() ? NULL : PyErr_NoMemory();
  }
  for (size_t k = 0; k < nf; k++)
    w[k] = 2 * M_PI * ((const double *)PyArray_DATA(fa))[k];
  Py_DECREF(fa);
  double complex *R = PyArray_DATA((PyArrayObject *)out);
  mhf_solver_report rep;
  memset(&rep, 0, sizeof rep);
  mhf_warnings warn;
  memset(&warn, 0, sizeof warn);
  mhf_error err;
  mhf_error_clear(&err);
  int rc;
  WITHOUT_GIL(rc = lib_frf(cs, kind, solver, w, nf, with_d, Y, R, &rep, &warn, &err));
  free(w);
  free(Y);
  if (rc) {
    Py_DECREF(out);
    return raise_error(&err);
  }
  /* the plan's warnings (the CLI prints them): RuntimeWarning */
  for (size_t k = 0; k < warn.n; k++)
    if (PyErr_WarnEx(PyExc_RuntimeWarning, warn.text[k], 1) < 0) {
      Py_DECREF(out);
      return NULL;
    }
  return out;
}

static PyMethodDef Case_methods[] = {
    {"_read", (PyCFunction)Case_read, METH_VARARGS | METH_CLASS,
     "_read(path, records) -> Case: read a case file (mhf.read_case)."},
    {"_linear", (PyCFunction)Case_linear, METH_VARARGS,
     "_linear(linearization, solver, duration, outputs): the linear run (mhf.Case.linear)."},
    {"_nonlinear", (PyCFunction)Case_nonlinear, METH_VARARGS,
     "_nonlinear(dt, duration): the nonlinear run (mhf.Case.nonlinear)."},
    {"_frf", (PyCFunction)Case_frf, METH_VARARGS,
     "_frf(freq_hz, dampers, linearization, solver): frequency response (mhf.Case.frf)."},
    {"_damper_dicts", (PyCFunction)Case_damper_dicts, METH_NOARGS,
     "_damper_dicts() -> list of dict: the dampers' parameters."},
    {NULL, NULL, 0, NULL}};

static PyGetSetDef Case_getset[] = {
    {"n", (getter)Case_get_n, NULL, "Number of degrees of freedom.", NULL},
    {"M", (getter)Case_get_M, NULL, "Mass matrix (n, n), read-only view.", NULL},
    {"K", (getter)Case_get_K, NULL, "Stiffness matrix (n, n), read-only view.", NULL},
    {"C", (getter)Case_get_C, NULL, "Inherent damping matrix (n, n), read-only view.", NULL},
    {"S", (getter)Case_get_S, NULL,
     "Equivalent hysteretic matrix of E9 (n, n) as `mhf show` reports it, read-only.", NULL},
    {"periods", (getter)Case_get_modal, NULL, "Natural periods of (K, M), ascending modes.",
     (void *)0},
    {"zeta_inherent", (getter)Case_get_modal, NULL,
     "Inherent modal damping ratios phi_r^T C phi_r / (2 omega_r) (`mhf show`).", (void *)1},
    {"zeta_equivalent", (getter)Case_get_modal, NULL,
     "Equivalent viscous ratios of S by modal strain energy (`mhf show`).", (void *)2},
    {"alpha_modal", (getter)Case_get_modal, NULL, "alpha_l of E14 per mode (`mhf show`).",
     (void *)3},
    {"direction", (getter)Case_get_direction, NULL, "Influence vector r of the ground motion.",
     NULL},
    {"record", (getter)Case_get_record, NULL,
     "Ground acceleration samples (case units), read-only, or None.", NULL},
    {"dt", (getter)Case_get_dt, NULL, "Sample step of the record, or None.", NULL},
    {"name", (getter)Case_get_name, NULL, "Case name.", NULL},
    {"path", (getter)Case_get_path, NULL, "The case file, or None.", NULL},
    {"units", (getter)Case_get_units, NULL, "{'force', 'length', 'time'} labels.", NULL},
    {"initial", (getter)Case_get_initial, NULL, "(y0, v0) of a free vibration, or None.", NULL},
    {NULL, NULL, NULL, NULL, NULL}};

static PyTypeObject Case_type = {
    PyVarObject_HEAD_INIT(NULL, 0).tp_name = "mhf._mhf._Case",
    .tp_basicsize = sizeof(CaseObject),
    .tp_dealloc = (destructor)Case_dealloc,
    .tp_flags = Py_TPFLAGS_DEFAULT | Py_TPFLAGS_BASETYPE,
    .tp_doc = "The C core of mhf.Case (use mhf.Case and mhf.read_case).",
    .tp_methods = Case_methods,
    .tp_getset = Case_getset,
    .tp_new = Case_new,
};

/* ======================================================================
 * Module functions
 * ====================================================================== */

/* _describe(law, freq (1-D), amplitude (1-D), mu, gain, tau, brace, n_min, count) */
static PyObject *mod_describe(PyObject *mod, PyObject *args) {
  (void)mod;
  PyObject *law_o, *f_o, *a_o, *mu_o, *g_o, *tau_o, *kb_o, *nmin_o, *cnt_o;
  if (!PyArg_ParseTuple(args, "OOOOOOOOO", &law_o, &f_o, &a_o, &mu_o, &g_o, &tau_o, &kb_o, &nmin_o,
                        &cnt_o))
    return NULL;
  mhf_damper d;
  memset(&d, 0, sizeof d);
  snprintf(d.name, sizeof d.name, "element");
  double one = 1.0;
  d.L = &one;
  const char *law = PyUnicode_Check(law_o) ? PyUnicode_AsUTF8(law_o) : NULL;
  int found = 0;
  for (int k = MHF_LAW_MHF; law && k <= MHF_LAW_OFF; k++)
    if (strcmp(law, mhf_law_name((mhf_law)k)) == 0)
      d.law = (mhf_law)k, found = 1;
  if (!found) {
    PyErr_Clear();
    return input_error("law must be mhf, reid, coulomb, viscous or off");
  }
  if ((mu_o == Py_None && d.law != MHF_LAW_VISCOUS && d.law != MHF_LAW_OFF) ||
      (g_o == Py_None && d.law != MHF_LAW_OFF))
    return input_error("describe: mu and gain are needed for law %s", law);
  if (to_double(mu_o, "mu", 0, &d.mu) || to_double(g_o, "gain", 0, &d.gain) ||
      to_double(tau_o, "tau", 0, &d.tau) ||
      to_double(kb_o, "brace_stiffness", 0, &d.brace_stiffness) ||
      to_double(nmin_o, "n_min", 0, &d.n_min) || to_double(cnt_o, "count", 1, &d.count))
    return NULL;
  if (d.mu < 0 || d.gain < 0 || d.tau < 0 || d.brace_stiffness < 0 || d.n_min < 0)
    return input_error("describe: mu, gain, tau, brace_stiffness and n_min must be >= 0");
  if (!(d.count >= 1) || d.count != floor(d.count))
    return input_error("describe: count must be a whole number >= 1");
  PyArrayObject *fa = to_f64(f_o, "freq_hz", 1), *aa = fa ? to_f64(a_o, "amplitude", 1) : NULL;
  if (!aa) {
    Py_XDECREF(fa);
    return NULL;
  }
  npy_intp n = PyArray_DIM(fa, 0);
  if (PyArray_DIM(aa, 0) != n) {
    Py_DECREF(fa);
    Py_DECREF(aa);
    return input_error("freq_hz and amplitude: the same number of entries");
  }
  PyObject *out = PyArray_SimpleNew(1, &n, NPY_CDOUBLE);
  mhf_error err;
  mhf_error_clear(&err);
  int rc = 0;
  if (out) {
    const double *f = PyArray_DATA(fa), *a = PyArray_DATA(aa);
    double complex *k = PyArray_DATA((PyArrayObject *)out);
    WITHOUT_GIL(rc = lib_describe(&d, f, a, (size_t)n, k, &err));
  }
  Py_DECREF(fa);
  Py_DECREF(aa);
  if (out && rc) {
    Py_DECREF(out);
    return raise_error(&err);
  }
  return out;
}

static PyMethodDef mod_methods[] = {
    {"_describe", mod_describe, METH_VARARGS,
     "_describe(law, freq_hz, amplitude, mu, gain, tau, brace_stiffness, n_min, count) -> "
     "complex array (mhf.describe)."},
    {NULL, NULL, 0, NULL}};

static struct PyModuleDef mhf_module = {
    PyModuleDef_HEAD_INIT,
    "_mhf",
    "The C core of the mhf package (libmhf through the CPython and NumPy C APIs).",
    -1,
    mod_methods,
    NULL,
    NULL,
    NULL,
    NULL};

PyMODINIT_FUNC PyInit__mhf(void) {
  import_array();
  if (PyType_Ready(&Case_type) < 0)
    return NULL;
  PyObject *m = PyModule_Create(&mhf_module);
  if (!m)
    return NULL;
  if (!Error_type) {
    Error_type = PyErr_NewExceptionWithDoc(
        "mhf.Error",
        "An error of mhf: bad input (a ValueError). Attributes: code (the library's status, "
        "a negative int), status (its description), message, file, line, column (None when "
        "the error is not about a file), exit_code (the CLI's: 2, or 1 for ComputeError).",
        PyExc_ValueError, NULL);
    PyObject *bases = Error_type ? PyTuple_Pack(2, Error_type, PyExc_RuntimeError) : NULL;
    ComputeError_type =
        bases ? PyErr_NewExceptionWithDoc(
                    "mhf.ComputeError",
                    "A failure while computing (a RuntimeError and an mhf.Error): a singular "
                    "system, a numerical failure, an overflow, out of memory.",
                    bases, NULL)
              : NULL;
    Py_XDECREF(bases);
    if (!ComputeError_type) {
      Py_DECREF(m);
      return NULL;
    }
  }
  Py_INCREF(&Case_type);
  if (PyModule_AddObject(m, "_Case", (PyObject *)&Case_type) < 0 ||
      PyModule_AddObject(m, "Error", Py_NewRef(Error_type)) < 0 ||
      PyModule_AddObject(m, "ComputeError", Py_NewRef(ComputeError_type)) < 0 ||
      PyModule_AddStringConstant(m, "__version__", MHF_VERSION) < 0) {
    Py_DECREF(m);
    return NULL;
  }
  return m;
}
