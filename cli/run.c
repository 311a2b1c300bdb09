/* cli_run.c - `mhf run`: linear (FFT, E10) and nonlinear (stepper) time
 * responses, their comparison, summary.json, linear.csv, nonlinear.csv. */
#include <math.h>
#include <pthread.h>
#include <signal.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/linear.h"
#include "mhf/linear_iter.h"
#include "mhf/response.h"
#include "mhf/stepper.h"
#include "plot.h"
#include "tool.h"

static const char *run_help =
    "usage: mhf run CASE [-o DIR] [--records DIR]... [--method linear|nonlinear|both]\n"
    "               [--solver auto|direct|modal]\n"
    "               [--plot [--outputs LIST]]\n"
    "\n"
    "Time responses of the case: the equivalent linear system through the FFT\n"
    "(linear.csv) and the nonlinear time-stepper (nonlinear.csv), with a summary\n"
    "(summary.json) and a peak table on stdout.\n"
    "\n"
    "  -o, --output DIR   output folder (default out/<case file stem>)\n"
    "  --records DIR      a folder to look for records in (repeatable; then MHF_RECORDS,\n"
    "                     colon-separated)\n"
    "  --method M         linear, nonlinear or both (default both)\n"
    "  --solver S         frequency-domain solver of the linear part: auto, direct or modal\n"
    "                     (default: the case's analysis.solver, else auto)\n"
    "  --plot             also draw the pictures (PNG and SVG) into DIR: time histories\n"
    "                     (linear and nonlinear overlaid) and hysteresis loops\n"
    "  --outputs LIST     the histories to draw (default: top DOF displacement and the\n"
    "                     first damper's force), e.g. y3,a6,d_s1a,f_s1a\n";

enum { M_LINEAR = 1, M_NONLINEAR = 2, M_BOTH = 3 };

/* the stepper's progress, on the bar when stderr is a terminal */
static void run_progress(void *user, double fraction) {
  cli_progress((cli_progress_bar *)user, fraction);
}

/* The peaks of a history (h->peaks: the solver's continuous maxima,
 * else the rows') and the times of the maxima, s. */
typedef struct peaks {
  double *disp, *acc, *def, *force;         /* n, n, nd, nd */
  double *t_disp, *t_acc, *t_def, *t_force; /* the same */
} peaks;

static int peaks_alloc(peaks *p, size_t n, size_t nd) {
  p->disp = calloc(4 * n + 4 * nd + 2, sizeof(double));
  if (!p->disp)
    return -1;
  p->acc = p->disp + n;
  p->def = p->acc + n;
  p->force = p->def + nd;
  p->t_disp = p->force + nd;
  p->t_acc = p->t_disp + n;
  p->t_def = p->t_acc + n;
  p->t_force = p->t_def + nd;
  return 0;
}

/* The peaks of h and their times. A solver that did not find its
 * continuous maxima leaves h->peaks to the rows' (mhf_history_sample_peaks). */
static void peaks_get(peaks *p, mhf_history *h) {
  if (!h->peaks.continuous)
    mhf_history_sample_peaks(h, NULL);
  mhf_history_peaks(h, p->disp, p->acc, p->def, p->force);
  size_t n = h->n, nd = h->nd;
  memcpy(p->t_disp, h->peaks.t_y, n * sizeof(double));
  memcpy(p->t_acc, h->peaks.t_a, n * sizeof(double));
  memcpy(p->t_def, h->peaks.t_d, nd * sizeof(double));
  memcpy(p->t_force, h->peaks.t_f, nd * sizeof(double));
}

/* The columns written: analysis.outputs, or every DOF and damper. */
typedef struct colsel {
  size_t ny, nds;
  const size_t *dof, *dmp;
  size_t *own;
} colsel;

static int colsel_make(colsel *s, const mhf_case *cs) {
  size_t n = cs->model->n, nd = cs->model->nd;
  memset(s, 0, sizeof *s);
  if (cs->has_outputs) {
    s->ny = cs->nout_dofs, s->nds = cs->nout_dampers;
    s->dof = cs->out_dofs, s->dmp = cs->out_dampers;
    return 0;
  }
  if (!(s->own = malloc((n + nd + 1) * sizeof(size_t))))
    return -1;
  for (size_t i = 0; i < n; i++)
    s->own[i] = i;
  for (size_t j = 0; j < nd; j++)
    s->own[n + j] = j;
  s->ny = n, s->nds = nd, s->dof = s->own, s->dmp = s->own + n;
  return 0;
}

static void json_sel(FILE *fp, const double *v, const size_t *idx, size_t m) {
  fputc('[', fp);
  for (size_t c = 0; c < m; c++) {
    if (c)
      fputs(", ", fp);
    cli_json_num(fp, v[idx[c]]);
  }
  fputc(']', fp);
}

/* "peaks" (times = 0) or "peak_times" (times = 1): the same keys */
static void json_peaks(FILE *fp, const peaks *p, const colsel *s, int times) {
  fputs("{\"displacement\": ", fp);
  json_sel(fp, times ? p->t_disp : p->disp, s->dof, s->ny);
  fputs(", \"absolute_acceleration\": ", fp);
  json_sel(fp, times ? p->t_acc : p->acc, s->dof, s->ny);
  fputs(", \"damper_deformation\": ", fp);
  json_sel(fp, times ? p->t_def : p->def, s->dmp, s->nds);
  fputs(", \"damper_force\": ", fp);
  json_sel(fp, times ? p->t_force : p->force, s->dmp, s->nds);
  fputs("}", fp);
}

/* The text of x at p, or a copy of the text at prev (len bytes) when x has
 * the bits of the number printed there (*bits): dampers in parallel (the
 * frame's pairs) give equal columns, and formatting is most of a CSV's
 * cost. prev's text ends at least two bytes before p, so copying whole
 * 8-byte words forward reads no byte of it that the copy has overwritten
 * (the bytes past len are written over next). Returns the length at p. */
static size_t csv_num(char *p, double x, const char *prev, size_t len, uint64_t *bits) {
  uint64_t b;
  memcpy(&b, &x, sizeof b);
  if (prev && b == *bits) {
    for (size_t i = 0; i < len; i += 8)
      memmove(p + i, prev + i, 8); /* (the 8 bytes may overlap) */
    return len;
  }
  *bits = b;
  return mhf__dtoa(x, p);
}

/* One row of the history CSV at p; returns the end. */
static char *csv_row(char *p, const mhf_history *h, const colsel *s, size_t k) {
  size_t n = h->n, nd = h->nd;
  p += mhf__dtoa((double)k * h->dt, p);
  for (size_t c = 0; c < s->ny; c++) {
    *p++ = ',';
    p += mhf__dtoa(h->y[k * n + s->dof[c]], p);
  }
  for (size_t c = 0; c < s->ny; c++) {
    *p++ = ',';
    p += mhf__dtoa(h->a[k * n + s->dof[c]], p);
  }
  /* each damper's d and f against the damper's before it */
  const char *pd = NULL, *pf = NULL;
  size_t ld = 0, lf = 0;
  uint64_t bd = 0, bf = 0;
  for (size_t c = 0; c < s->nds; c++) {
    *p++ = ',';
    ld = csv_num(p, h->d[k * nd + s->dmp[c]], pd, ld, &bd);
    pd = p;
    p += ld;
    *p++ = ',';
    lf = csv_num(p, h->f[k * nd + s->dmp[c]], pf, lf, &bf);
    pf = p;
    p += lf;
  }
  *p++ = '\n';
  return p;
}

/* Chunks of rows formatted by two threads: each takes the next chunk from
 * the shared counter until none is left, so that a thread on a slower or
 * busier core does less of the work (fixed halves left one thread waiting
 * up to a third of the time on a shared host). */
typedef struct csv_job {
  const mhf_history *h;
  const colsel *s;
  size_t k0, nk, chunk_rows, nchunks, cap;
  char *buf;
  size_t *len;         /* per chunk */
  atomic_size_t *next; /* the next chunk to take */
} csv_job;

static void *csv_chunks(void *arg) {
  const csv_job *jb = arg;
  for (;;) {
    size_t c = atomic_fetch_add(jb->next, 1);
    if (c >= jb->nchunks)
      return NULL;
    size_t r0 = jb->k0 + c * jb->chunk_rows, r1 = r0 + jb->chunk_rows;
    if (r1 > jb->k0 + jb->nk)
      r1 = jb->k0 + jb->nk;
    char *b = jb->buf + c * jb->cap, *p = b;
    for (size_t k = r0; k < r1; k++)
      p = csv_row(p, jb->h, jb->s, k);
    jb->len[c] = (size_t)(p - b);
  }
}

/* The history CSV (t, y<i>, a<i>, then d_<name>, f_<name> per damper), the
 * selected columns only. Formatting is most of the cost of a short run
 * (mhf__dtoa), so blocks of up to CSV_BLOCK_BYTES are
 * formatted by two threads sharing CSV_CHUNKS chunks of rows (one thread
 * when a thread cannot be made; one thread made per block: a thread made
 * per 1 MB block cost a third of the formatting time), and written in
 * order. -1: out of memory. */
#define CSV_BLOCK_BYTES ((size_t)32 << 20)
#define CSV_CHUNKS 32
static int write_csv(FILE *fp, const mhf_history *h, const mhf_case *cs, const colsel *s) {
  fputs("t", fp);
  for (size_t c = 0; c < s->ny; c++)
    fprintf(fp, ",y%zu", s->dof[c] + 1);
  for (size_t c = 0; c < s->ny; c++)
    fprintf(fp, ",a%zu", s->dof[c] + 1);
  for (size_t c = 0; c < s->nds; c++)
    fprintf(fp, ",d_%s,f_%s", cs->model->dampers[s->dmp[c]].name,
            cs->model->dampers[s->dmp[c]].name);
  fputc('\n', fp);
  /* a row's text, and past a chunk's end the scratch of its last number */
  size_t rowmax = (1 + 2 * s->ny + 2 * s->nds) * (MHF__DTOA_LEN + 1) + 1;
  size_t rows = CSV_BLOCK_BYTES / rowmax > 0 ? CSV_BLOCK_BYTES / rowmax : 1;
  if (rows > h->nt)
    rows = h->nt > 0 ? h->nt : 1;
  size_t chunk_rows = (rows + CSV_CHUNKS - 1) / CSV_CHUNKS;
  size_t cap = chunk_rows * rowmax + MHF__DTOA_SIZE, len[CSV_CHUNKS];
  char *buf = malloc(CSV_CHUNKS * cap);
  if (!buf)
    return -1;
  atomic_size_t next;
  csv_job jb = {h, s, 0, 0, chunk_rows, 0, cap, buf, len, &next};
  for (size_t k0 = 0; k0 < h->nt; k0 += rows) {
    jb.k0 = k0;
    jb.nk = k0 + rows < h->nt ? rows : h->nt - k0;
    jb.nchunks = (jb.nk + chunk_rows - 1) / chunk_rows;
    atomic_init(&next, 0);
    pthread_t th;
    int threaded = jb.nchunks > 1 && pthread_create(&th, NULL, csv_chunks, &jb) == 0;
    csv_chunks(&jb);
    if (threaded)
      pthread_join(th, NULL);
    size_t at = len[0]; /* the chunks side by side (moved left), one write */
    for (size_t c = 1; c < jb.nchunks; c++) {
      memmove(buf + at, buf + c * cap, len[c]);
      at += len[c];
    }
    fwrite(buf, 1, at, fp);
  }
  free(buf);
  return 0;
}

/* normalised RMS difference and correlation of two series with stride */
static void compare(const double *a, const double *b, size_t nt, size_t stride, size_t off,
                    double *nrms, double *corr) {
  double sab = 0, saa = 0, sbb = 0, sd = 0, ma = 0, mb = 0;
  for (size_t k = 0; k < nt; k++) {
    ma += a[k * stride + off];
    mb += b[k * stride + off];
  }
  ma /= (double)nt;
  mb /= (double)nt;
  double sb2 = 0;
  for (size_t k = 0; k < nt; k++) {
    double x = a[k * stride + off], y = b[k * stride + off];
    sd += (x - y) * (x - y);
    sb2 += y * y;
    sab += (x - ma) * (y - mb);
    saa += (x - ma) * (x - ma);
    sbb += (y - mb) * (y - mb);
  }
  *nrms = sb2 > 0 ? sqrt(sd / sb2) : (sd > 0 ? INFINITY : 0.0);
  *corr = saa > 0 && sbb > 0 ? sab / sqrt(saa * sbb) : NAN;
}

static void json_cmp_list(FILE *fp, const double *lin, const double *nl, const size_t *idx,
                          size_t m) {
  fputc('[', fp);
  for (size_t c = 0; c < m; c++) {
    size_t i = idx[c];
    if (c)
      fputs(", ", fp);
    fputs("{\"linear\": ", fp);
    cli_json_num(fp, lin[i]);
    fputs(", \"nonlinear\": ", fp);
    cli_json_num(fp, nl[i]);
    fputs(", \"ratio\": ", fp);
    cli_json_num(fp, nl[i] != 0 ? lin[i] / nl[i] : NAN);
    fputc('}', fp);
  }
  fputc(']', fp);
}

static void json_history_cmp(FILE *fp, const mhf_history *a, const mhf_history *b,
                             const mhf_case *cs, const colsel *s) {
  size_t nt = a->nt < b->nt ? a->nt : b->nt;
  size_t n = a->n, nd = a->nd;
  int first = 1;
  fputc('{', fp);
  for (int kind = 0; kind < 4; kind++) {
    size_t m = kind < 2 ? n : nd;
    const double *x = kind == 0 ? a->y : kind == 1 ? a->a : kind == 2 ? a->d : a->f;
    const double *y = kind == 0 ? b->y : kind == 1 ? b->a : kind == 2 ? b->d : b->f;
    for (size_t c = 0; c < (kind < 2 ? s->ny : s->nds); c++) {
      size_t i = kind < 2 ? s->dof[c] : s->dmp[c];
      double nr, co;
      compare(x, y, nt, m, i, &nr, &co);
      char name[MHF_NAME_MAX + 8];
      if (kind == 0)
        snprintf(name, sizeof name, "y%zu", i + 1);
      else if (kind == 1)
        snprintf(name, sizeof name, "a%zu", i + 1);
      else
        snprintf(name, sizeof name, "%c_%s", kind == 2 ? 'd' : 'f', cs->model->dampers[i].name);
      fputs(first ? "" : ", ", fp);
      first = 0;
      cli_json_str(fp, name);
      fputs(": {\"nrms\": ", fp);
      cli_json_num(fp, nr);
      fputs(", \"correlation\": ", fp);
      cli_json_num(fp, co);
      fputc('}', fp);
    }
  }
  fputc('}', fp);
}

static void print_row(const char *label, const char *unit, double lin, double nl, int have_lin,
                      int have_nl) {
  printf("  %-28s %-10s", label, unit);
  if (have_lin)
    printf(" %14.6g", lin);
  else
    printf(" %14s", "-");
  if (have_nl)
    printf(" %14.6g", nl);
  else
    printf(" %14s", "-");
  if (have_lin && have_nl && nl != 0)
    printf(" %+11.2f%%", 100.0 * (lin - nl) / nl);
  printf("\n");
}

/* An input error the library could not place (it names no file) is put at
 * the case line it comes from, so that every input error has FILE:LINE:COL. */
static int fail_at(mhf_error *err, const mhf_case *cs, long line) {
  if (!err->file[0] && (err->code == MHF_EINPUT || err->code == MHF_EUNSUPPORTED)) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err->message);
    mhf_error_set(err, err->code, cs->path, line > 0 ? line : 1, 1, "%s", msg);
  }
  return cli_fail(err);
}

/* Every number written must be finite: a result that overflowed (a record
 * scaled by 1e300, say) is an error naming the first bad value, not NaN or
 * null in the outputs. MHF_OK or MHF_ENUMERIC (exit 1). */
static int check_finite(const mhf_history *h, const char *which, const mhf_case *cs,
                        const colsel *s, mhf_error *err) {
  size_t n = h->n, nd = h->nd;
  /* the columns written only (analysis.outputs: the others are not
   * computed), in the CSV's order: y, a, d, f; x * 0 is 0 for a finite x
   * and NaN otherwise, so a row's sum of them finds a bad row quickly */
  for (size_t k = 0; k < h->nt; k++) {
    double z = 0.0;
    for (size_t c = 0; c < s->ny; c++)
      z += h->y[k * n + s->dof[c]] * 0.0 + h->a[k * n + s->dof[c]] * 0.0;
    for (size_t c = 0; c < s->nds; c++)
      z += h->d[k * nd + s->dmp[c]] * 0.0 + h->f[k * nd + s->dmp[c]] * 0.0;
    if (z == 0.0)
      continue;
    for (size_t c = 0; c < 2 * s->ny + 2 * s->nds; c++) {
      int kind = c < s->ny ? 0 : c < 2 * s->ny ? 1 : c < 2 * s->ny + s->nds ? 2 : 3;
      size_t q = kind == 0   ? s->dof[c]
                 : kind == 1 ? s->dof[c - s->ny]
                 : kind == 2 ? s->dmp[c - 2 * s->ny]
                             : s->dmp[c - 2 * s->ny - s->nds];
      double v = kind == 0   ? h->y[k * n + q]
                 : kind == 1 ? h->a[k * n + q]
                 : kind == 2 ? h->d[k * nd + q]
                             : h->f[k * nd + q];
      if (isfinite(v))
        continue;
      char name[MHF_NAME_MAX + 8];
      if (kind < 2)
        snprintf(name, sizeof name, "%c%zu", kind == 0 ? 'y' : 'a', q + 1);
      else
        snprintf(name, sizeof name, "%c_%s", kind == 2 ? 'd' : 'f', cs->model->dampers[q].name);
      return mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                           "the %s response overflowed: %s is %g at t = %.6g %s (the excitation "
                           "or the initial state is too large for double precision)",
                           which, name, v, (double)k * h->dt, cs->unit_time);
    }
  }
  return MHF_OK;
}

/* Everything one `mhf run` holds, from the arguments to the cleanup. */
typedef struct run_ctx {
  cli_common c;
  int method, plot, solver;
  const char *outputs;
  char outbuf[4096];
  mhf_case *cs;
  mhf_error err;
  mhf_warnings warn;
  mhf_linear *lin, *lin_dur;
  mhf_history *hl, *hn;
  mhf_stepper *st;
  mhf_response_info rinfo;
  mhf_stepper_stats stats;
  peaks pl, pn;
  char lin_missing[MHF_ERROR_MESSAGE_MAX];
  double *nl_stats;
  mhf__afile files[3];
  colsel sel;
  cli_progress_bar bar;
  mhf_linear_iteration_info iinfo;
  mhf_solver_report srep;
  double duration, dt_out;
  mhf_excitation ex;
} run_ctx;

/* The arguments into r: -1 to go on, else the exit code (0 for --help). */
static int run_args(run_ctx *r, int argc, char **argv) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(run_help, stdout);
      return 0;
    } else if (strcmp(a, "--plot") == 0) {
      r->plot = 1;
    } else if (strcmp(a, "--outputs") == 0) {
      if (++i >= argc)
        return cli_usage_error("run: --outputs needs a list (y6,f_s1a)");
      r->outputs = argv[i];
    } else if (strcmp(a, "--solver") == 0 || strncmp(a, "--solver=", 9) == 0) {
      const char *v = a[8] == '=' ? a + 9 : (++i < argc ? argv[i] : NULL);
      if (!v)
        return cli_usage_error("run: --solver needs auto, direct or modal");
      if (strcmp(v, "auto") == 0)
        r->solver = MHF_SOLVER_AUTO;
      else if (strcmp(v, "direct") == 0)
        r->solver = MHF_SOLVER_DIRECT;
      else if (strcmp(v, "modal") == 0)
        r->solver = MHF_SOLVER_MODAL;
      else
        return cli_usage_error("run: unknown solver '%s' (auto, direct or modal)", v);
    } else if (strcmp(a, "--method") == 0 || strncmp(a, "--method=", 9) == 0) {
      const char *v = a[8] == '=' ? a + 9 : (++i < argc ? argv[i] : NULL);
      if (!v)
        return cli_usage_error("run: --method needs linear, nonlinear or both");
      if (strcmp(v, "linear") == 0)
        r->method = M_LINEAR;
      else if (strcmp(v, "nonlinear") == 0)
        r->method = M_NONLINEAR;
      else if (strcmp(v, "both") == 0)
        r->method = M_BOTH;
      else
        return cli_usage_error("run: unknown method '%s' (linear, nonlinear or both)", v);
    } else if (cli_common_arg(&r->c, "run", 1, argc, argv, &i))
      return 2;
  }
  if (cli_common_need_case(&r->c, "run"))
    return 2;
  return -1;
}

/* The work buffers, the duration (from the plan without coulomb dampers),
 * the excitation, and the stepper (for a nonlinear run, or to choose the
 * output spacing of a case without a record). */
static int run_prepare(run_ctx *r) {
  mhf_case *cs = r->cs;
  const mhf_model *m = cs->model;
  size_t n = m->n, nd = m->nd;
  if (cs->excitation == MHF_EXCITATION_PSD) {
    /* a stationary process has no time history to run: `mhf rvt` */
    mhf_error_set(&r->err, MHF_EINPUT, cs->path, cs->line_excitation, 1,
                  "excitation.psd is a stationary process, not a time history: use mhf rvt "
                  "(and mhf rvt --check N for time histories drawn from it)");
    return cli_fail(&r->err);
  }
  if (colsel_make(&r->sel, cs) || peaks_alloc(&r->pl, n, nd) || peaks_alloc(&r->pn, n, nd) ||
      !(r->nl_stats = calloc(2 * nd + 1, sizeof(double)))) {
    mhf_error_set(&r->err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    return cli_fail(&r->err);
  }
  r->stats.energy_dissipated = r->nl_stats;
  r->stats.stick_fraction = r->nl_stats + nd;

  /* the plan used for the default duration (coulomb dampers do not count):
   * only without a stated one (its modes cost O(n^3), most of a sparse
   * nonlinear run of a large model) */
  if (cs->duration > 0) {
    r->duration = cs->duration;
  } else {
    r->lin_dur = mhf_linear_create(
        m, &(mhf_linear_options){.kind = cs->linearization, .coulomb_off = 1}, &r->err);
    if (!r->lin_dur)
      return fail_at(&r->err, cs, cs->line_dampers);
    r->duration = mhf_default_duration(r->lin_dur, cs->record);
  }

  mhf_excitation ex = {cs->record ? cs->record->a : NULL, cs->record ? cs->record->npts : 0,
                       cs->record ? cs->record->dt : 0.0};
  r->ex = ex;
  r->dt_out = cs->record ? cs->record->dt : 0.0;
  if (r->method & M_NONLINEAR || !cs->record) {
    mhf_stepper_options so = {.dt = cs->dt,
                              .output_dt = cs->output_dt,
                              .reduced = cs->stepper_reduced,
                              .path = cs->stepper_path,
                              .progress = run_progress,
                              .progress_user = &r->bar};
    r->st = mhf_stepper_create(m, &so, &r->err);
    if (!r->st)
      return fail_at(&r->err, cs, cs->line_dampers);
    if (!cs->record)
      r->dt_out = cs->output_dt > 0 ? cs->output_dt : mhf_stepper_step(r->st, &r->ex);
  }
  return 0;
}

/* The linear response (FFT, E10) into r->hl and its peaks; a case the
 * linearization does not cover leaves the reason in r->lin_missing when
 * the nonlinear method runs too. */
static int run_linear(run_ctx *r) {
  mhf_case *cs = r->cs;
  const mhf_model *m = cs->model;
  mhf_error *err = &r->err;
  if (r->method & M_LINEAR) {
    mhf_linear_options lo;
    mhf_linear_options_from_case(cs, &lo);
    r->lin = mhf_linear_create(m, &lo, err);
    if (!r->lin) {
      if (err->code == MHF_EUNSUPPORTED && r->method == M_BOTH) {
        snprintf(r->lin_missing, sizeof r->lin_missing, "%s", err->message);
        mhf_error_clear(err);
      } else {
        if (err->code == MHF_EUNSUPPORTED) {
          char msg[MHF_ERROR_MESSAGE_MAX];
          snprintf(msg, sizeof msg, "%s", err->message);
          mhf_error_set(err, MHF_EUNSUPPORTED, cs->path, cs->line_dampers, 1, "%s", msg);
        }
        return cli_fail(err);
      }
    } else {
      mhf_response_options ro = {.duration = r->duration,
                                 .pad = cs->pad,
                                 .dt = r->dt_out,
                                 .solver = r->solver >= 0 ? (mhf_solver)r->solver : cs->solver,
                                 .dofs = r->sel.dof,
                                 .ndofs = r->sel.ny,
                                 .dampers = r->sel.dmp,
                                 .ndampers = r->sel.nds};
      /* coulomb and n_min dampers: their equivalents depend on the amplitude,
       * found by iterating the response (a no-op for amplitude-free models) */
      mhf_linear_iteration it;
      mhf_linear_iteration_from_case(cs, &it);
      int rc = mhf_linear_iterate(r->lin, cs->record, cs->has_initial ? cs->y0 : NULL,
                                  cs->has_initial ? cs->v0 : NULL, &ro, &it, &r->hl, &r->rinfo,
                                  &r->iinfo, err);
      r->srep = r->rinfo.solver;
      if (rc) {
        if (rc == MHF_ESINGULAR && err->detail == MHF_DETAIL_FREE_FLOATING) {
          /* a structure that is not fixed: the case is at fault */
          char msg[MHF_ERROR_MESSAGE_MAX];
          snprintf(msg, sizeof msg, "%s", err->message);
          mhf_error_set(err, MHF_EINPUT, cs->path, cs->line_stiffness, 1, "%s", msg);
        }
        return fail_at(err, cs, cs->line_analysis);
      }
      if (check_finite(r->hl, "linear", cs, &r->sel, err) ||
          (!isfinite(r->rinfo.padding_energy_fraction) &&
           mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                         "the linear response overflowed: its energy is not finite"))) {
        return cli_fail(err);
      }
      for (size_t k = 0; k < r->lin->warnings.n; k++) /* the plan's, then the responses' */
        mhf_warnings_add(&r->warn, "%s", r->lin->warnings.text[k]);
      for (size_t k = 0; k < r->rinfo.warnings.n; k++)
        mhf_warnings_add(&r->warn, "%s", r->rinfo.warnings.text[k]);
      peaks_get(&r->pl, r->hl);
    }
  }
  return 0;
}

/* The nonlinear response (the stepper) into r->hn and its peaks. */
static int run_nonlinear(run_ctx *r) {
  mhf_case *cs = r->cs;
  mhf_error *err = &r->err;
  if (r->method & M_NONLINEAR) {
    /* a bar only for runs that take a while: a few seconds of response */
    cli_progress_start(&r->bar, "nonlinear", r->duration > 5.0 ? 1.0 : 0.0);
    int rc = mhf_stepper_run(r->st, &r->ex, cs->has_initial ? cs->y0 : NULL,
                             cs->has_initial ? cs->v0 : NULL, r->duration, &r->hn, &r->stats, err);
    cli_progress(&r->bar, 1.0);
    cli_progress_end(&r->bar);
    if (rc) {
      return fail_at(err, cs, cs->line_analysis);
    }
    double en[] = {r->stats.energy_input,   r->stats.energy_kinetic,
                   r->stats.energy_strain,  r->stats.energy_inherent,
                   r->stats.energy_dampers, r->stats.energy_balance_error};
    static const char *const en_name[] = {"input energy",
                                          "kinetic energy",
                                          "strain energy",
                                          "energy dissipated by C",
                                          "energy dissipated by the dampers",
                                          "energy balance error"};
    size_t bad_en = 0;
    while (bad_en < 6 && isfinite(en[bad_en]))
      bad_en++;
    if (check_finite(r->hn, "nonlinear", cs, &r->sel, err) ||
        (bad_en < 6 && mhf_error_set(err, MHF_ENUMERIC, NULL, 0, 0,
                                     "the nonlinear response overflowed: the %s is %g",
                                     en_name[bad_en], en[bad_en]))) {
      return cli_fail(err);
    }
    peaks_get(&r->pn, r->hn);
    if (r->stats.energy_balance_error > 1e-3)
      mhf_warnings_add(&r->warn,
                       "the nonlinear energy balance error is %.3g (above 1e-3): try a smaller "
                       "analysis.dt",
                       r->stats.energy_balance_error);
  }

  return 0;
}

/* The output folder, the three files opened (temporary names until
 * run_commit) and the CSV histories written. */
static int run_open_files(run_ctx *r) {
  mhf_case *cs = r->cs;
  mhf_error *err = &r->err;
  int code;
  /* ---- outputs: temporary files first, renamed when all are complete ---- */
  if ((code = cli_make_dir(r->c.out_dir)))
    return code;
  char path[3][4200];
  snprintf(path[0], sizeof path[0], "%s/summary.json", r->c.out_dir);
  snprintf(path[1], sizeof path[1], "%s/linear.csv", r->c.out_dir);
  snprintf(path[2], sizeof path[2], "%s/nonlinear.csv", r->c.out_dir);
  for (int k = 0; k < 3; k++)
    if (cli_is_input(cs, path[k])) {
      return cli_usage_error("%s: refusing to overwrite an input file", path[k]);
    }
  for (int k = 0; k < 3; k++) {
    if ((k == 1 && !r->hl) || (k == 2 && !r->hn))
      continue;
    if (mhf__atomic_open(&r->files[k], path[k], err)) {
      return cli_fail(err);
    }
  }
  if ((r->hl && write_csv(r->files[1].fp, r->hl, cs, &r->sel)) ||
      (r->hn && write_csv(r->files[2].fp, r->hn, cs, &r->sel))) {
    mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory writing the history CSV");
    return cli_fail(err);
  }
  return 0;
}

/* summary.json: the case, its dampers, outputs, dt, duration, units */
static void json_head(const run_ctx *r) {
  const mhf_case *cs = r->cs;
  const mhf_model *m = cs->model;
  FILE *js = r->files[0].fp;
  size_t n = m->n, nd = m->nd;
  fputs("{\n  \"case\": ", js);
  cli_json_str(js, cs->name);
  fprintf(js, ",\n  \"n\": %zu,\n  \"dampers\": [", n);
  for (size_t j = 0; j < nd; j++) {
    if (j)
      fputs(", ", js);
    cli_json_str(js, m->dampers[j].name);
  }
  fputs("]", js);
  if (cs->has_outputs) {
    fputs(",\n  \"outputs\": {\"dofs\": [", js);
    for (size_t q = 0; q < r->sel.ny; q++)
      fprintf(js, "%s%zu", q ? ", " : "", r->sel.dof[q] + 1);
    fputs("], \"dampers\": [", js);
    for (size_t q = 0; q < r->sel.nds; q++) {
      fputs(q ? ", " : "", js);
      cli_json_str(js, m->dampers[r->sel.dmp[q]].name);
    }
    fputs("]}", js);
  }
  fputs(",\n  \"dt\": ", js);
  cli_json_num(js, r->hl ? r->hl->dt : r->hn ? r->hn->dt : r->dt_out);
  fputs(",\n  \"duration\": ", js);
  cli_json_num(js, r->duration);
  fputs(",\n  \"units\": ", js);
  cli_json_units(js, cs->unit_force, cs->unit_length, cs->unit_time);
}

/* summary.json: the linear part */
static void json_linear(const run_ctx *r) {
  const mhf_case *cs = r->cs;
  FILE *js = r->files[0].fp;
  if (r->method & M_LINEAR) {
    fputs(",\n  \"linear\": ", js);
    if (r->hl) {
      fputs("{\"linearization\": ", js);
      cli_json_str(js, mhf_linearization_name(cs->linearization));
      fputs(", \"pad_s\": ", js);
      cli_json_num(js, r->rinfo.pad_s);
      fputs(", \"padding_energy_fraction\": ", js);
      cli_json_num(js, r->rinfo.padding_energy_fraction);
      fprintf(js, ", \"nfft\": %zu", r->rinfo.nfft);
      if (r->iinfo.iterations > 0) {
        fprintf(js,
                ",\n    \"amplitude_iteration\": {\"iterations\": %d, \"converged\": %s, "
                "\"change\": ",
                r->iinfo.iterations, r->iinfo.converged ? "true" : "false");
        cli_json_num(js, r->iinfo.change);
        fprintf(js, ", \"locked_dampers\": %zu}", r->iinfo.locked);
      }
      fputs(",\n    \"solver\": ", js);
      cli_json_str(js, r->srep.used == MHF_SOLVER_MODAL ? "modal" : "direct");
      if (r->srep.used == MHF_SOLVER_MODAL) {
        fputs(", \"modal_form\": ", js);
        cli_json_str(js, r->srep.form == MHF_MODAL_CLASSICAL ? "classical" : "state-space");
        cli_json_field(js, ", \"modal_verified_rel\": ", r->srep.verify_rel);
        cli_json_field(js, ", \"modal_basis\": {\"defect\": ", r->srep.basis_defect);
        cli_json_field(js, ", \"condition\": ", r->srep.condition);
        cli_json_field(js, ", \"near_error\": ", r->srep.near_error);
        fputs("}", js);
      }
      fputs(",\n    \"peaks\": ", js);
      json_peaks(js, &r->pl, &r->sel, 0);
      fputs(",\n    \"peak_times\": ", js);
      json_peaks(js, &r->pl, &r->sel, 1);
      fputs("}", js);
    } else {
      fputs("{\"available\": false, \"reason\": ", js);
      cli_json_str(js, r->lin_missing);
      fputs("}", js);
    }
  }
}

/* summary.json: the nonlinear part */
static void json_nonlinear(const run_ctx *r) {
  FILE *js = r->files[0].fp;
  size_t nd = r->cs->model->nd;
  if (r->hn) {
    fputs(",\n  \"nonlinear\": {\"dt_step\": ", js);
    cli_json_num(js, r->stats.dt_step);
    fprintf(js, ", \"steps\": %zu, \"path\": ", r->stats.steps);
    cli_json_str(js, mhf_stepper_path(r->st));
    fputs(",\n    \"peaks\": ", js);
    json_peaks(js, &r->pn, &r->sel, 0);
    fputs(",\n    \"peak_times\": ", js);
    json_peaks(js, &r->pn, &r->sel, 1);
    fputs(",\n    \"energy_dissipated\": ", js);
    cli_json_vec(js, r->stats.energy_dissipated, nd);
    fputs(",\n    \"stick_fraction\": ", js);
    cli_json_vec(js, r->stats.stick_fraction, nd);
    fputs(",\n    \"energy_balance_error\": ", js);
    cli_json_num(js, r->stats.energy_balance_error);
    cli_json_field(js, ",\n    \"energy\": {\"input\": ", r->stats.energy_input);
    cli_json_field(js, ", \"kinetic\": ", r->stats.energy_kinetic);
    cli_json_field(js, ", \"strain\": ", r->stats.energy_strain);
    cli_json_field(js, ", \"inherent_damping\": ", r->stats.energy_inherent);
    cli_json_field(js, ", \"dampers\": ", r->stats.energy_dampers);
    fputs("}}", js);
  }
}

/* summary.json: the comparison of the peaks (ratios) and of the histories */
static void json_comparison(const run_ctx *r) {
  const mhf_case *cs = r->cs;
  FILE *js = r->files[0].fp;
  if (r->method == M_BOTH) {
    fputs(",\n  \"comparison\": ", js);
    if (r->hl && r->hn) {
      fputs("{\"peaks\": {\"displacement\": ", js);
      json_cmp_list(js, r->pl.disp, r->pn.disp, r->sel.dof, r->sel.ny);
      fputs(", \"absolute_acceleration\": ", js);
      json_cmp_list(js, r->pl.acc, r->pn.acc, r->sel.dof, r->sel.ny);
      fputs(", \"damper_deformation\": ", js);
      json_cmp_list(js, r->pl.def, r->pn.def, r->sel.dmp, r->sel.nds);
      fputs(", \"damper_force\": ", js);
      json_cmp_list(js, r->pl.force, r->pn.force, r->sel.dmp, r->sel.nds);
      fputs("},\n    \"histories\": ", js);
      json_history_cmp(js, r->hl, r->hn, cs, &r->sel);
      fputs("}", js);
    } else {
      fputs("{\"available\": false, \"reason\": ", js);
      cli_json_str(js, r->lin_missing[0] ? r->lin_missing : "the linear part is missing");
      fputs("}", js);
    }
  }
}

/* summary.json: the warnings, and the end */
static void json_warnings(const run_ctx *r) {
  FILE *js = r->files[0].fp;
  fputs(",\n  \"warnings\": [", js);
  for (size_t k = 0; k < r->warn.n; k++) {
    if (k)
      fputs(", ", js);
    cli_json_str(js, r->warn.text[k]);
  }
  fputs("]\n}\n", js);
}

/* The three files renamed into place at once (a signal waits until the
 * set is complete). */
static int run_commit(run_ctx *r) {
  /* the renames as one step: a signal waits until the set is complete */
  return cli_commit_files(r->files, 3, &r->err) ? cli_fail(&r->err) : 0;
}

/* The warnings and the peak table on stdout; the pictures. */
static int run_table(run_ctx *r) {
  mhf_case *cs = r->cs;
  const mhf_model *m = cs->model;
  size_t n = m->n, nd = m->nd;
  int code = 0;
  /* ---- the table ---- */
  for (size_t k = 0; k < r->warn.n; k++)
    fprintf(stderr, "mhf: warning: %s\n", r->warn.text[k]);
  printf("%s: n = %zu, %zu dampers, duration %.6g %s, dt %.6g %s\n", cs->name, n, nd, r->duration,
         cs->unit_time,
         r->hl   ? r->hl->dt
         : r->hn ? r->hn->dt
                 : r->dt_out,
         cs->unit_time);
  if (r->hl)
    printf("linear (%s, %s solver): zero padding %.6g s, energy in the padding %.3g\n",
           mhf_linearization_name(cs->linearization),
           r->srep.used == MHF_SOLVER_MODAL ? "modal" : "direct", r->rinfo.pad_s,
           r->rinfo.padding_energy_fraction);
  if ((r->method & M_LINEAR) && !r->hl)
    printf("linear: not computed: %s\n", r->lin_missing);
  if (r->hn)
    printf("nonlinear: step %.6g s, energy balance error %.3g\n", r->stats.dt_step,
           r->stats.energy_balance_error);
  printf("\n  %-28s %-10s %14s %14s %12s\n", "peak", "unit", "linear", "nonlinear", "difference");
  char ua[2 * MHF_UNIT_MAX + 8], label[96];
  snprintf(ua, sizeof ua, "%s/%s^2", cs->unit_length, cs->unit_time);
  int hvl = r->hl != NULL, hvn = r->hn != NULL;
  for (size_t q = 0, i; q < r->sel.ny && (i = r->sel.dof[q], 1); q++) {
    snprintf(label, sizeof label, "displacement y%zu", i + 1);
    print_row(label, cs->unit_length, r->pl.disp[i], r->pn.disp[i], hvl, hvn);
  }
  for (size_t q = 0, i; q < r->sel.ny && (i = r->sel.dof[q], 1); q++) {
    snprintf(label, sizeof label, "abs. acceleration a%zu", i + 1);
    print_row(label, ua, r->pl.acc[i], r->pn.acc[i], hvl, hvn);
  }
  for (size_t q = 0, j; q < r->sel.nds && (j = r->sel.dmp[q], 1); q++) {
    snprintf(label, sizeof label, "deformation %s", m->dampers[j].name);
    print_row(label, cs->unit_length, r->pl.def[j], r->pn.def[j], hvl, hvn);
  }
  for (size_t q = 0, j; q < r->sel.nds && (j = r->sel.dmp[q], 1); q++) {
    snprintf(label, sizeof label, "force %s", m->dampers[j].name);
    print_row(label, cs->unit_force, r->pl.force[j], r->pn.force[j], hvl, hvn);
  }
  printf("\nwrote %s\n", r->c.out_dir);
  if (r->plot && plot_dir(r->c.out_dir, r->outputs))
    code = 1;

  return code;
}

/* Everything r holds, and r. */
static void run_free(run_ctx *r) {
  for (int k = 0; k < 3; k++)
    mhf__atomic_abort(&r->files[k]);
  free(r->sel.own);
  free(r->pl.disp);
  free(r->pn.disp);
  free(r->nl_stats);
  mhf_history_destroy(r->hl);
  mhf_history_destroy(r->hn);
  mhf_stepper_destroy(r->st);
  mhf_linear_destroy(r->lin);
  mhf_linear_destroy(r->lin_dur);
  mhf_case_destroy(r->cs);
  free(r->c.env_dirs);
  free(r);
}

int cmd_run(int argc, char **argv) {
  run_ctx *r = calloc(1, sizeof *r);
  if (!r) {
    mhf_error e;
    mhf_error_set(&e, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    return cli_fail(&e);
  }
  r->method = M_BOTH;
  r->solver = -1;
  int code = run_args(r, argc, argv);
  if (code >= 0) {
    free(r->c.env_dirs);
    free(r);
    return code;
  }
  code = cli_read_case(&r->c, &r->cs);
  if (code) {
    free(r->c.env_dirs);
    free(r);
    return code;
  }
  if (!r->c.out_dir) {
    cli_default_out(r->c.case_path, r->outbuf, sizeof r->outbuf);
    r->c.out_dir = r->outbuf;
  }
  mhf_error_clear(&r->err);
  if (!(code = run_prepare(r)) && !(code = run_linear(r)) && !(code = run_nonlinear(r)) &&
      !(code = run_open_files(r))) {
    json_head(r);
    json_linear(r);
    json_nonlinear(r);
    json_comparison(r);
    json_warnings(r);
    if (!(code = run_commit(r)))
      code = run_table(r);
  }
  run_free(r);
  return code;
}
