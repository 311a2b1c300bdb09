/* suite.c - `mhf suite`: one case under the records and intensities of a
 * suite file (docs/suites.md). The runs are computed by the library
 * (mhf/suite.h); here: the options, worker threads (each with its own
 * plans: a run's result does not depend on the thread that made it), MPI
 * ranks (rank 0 hands out the runs one (record, intensity) at a time and
 * gathers their results), shards, --resume, the progress bar, the
 * outputs (suite_io.c) and `mhf suite merge`. */
#include <dlfcn.h>
#include <errno.h>
#include <limits.h>
#include <inttypes.h>
#include <math.h>
#include <pthread.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "mhf/suite.h"
#include "suite.h"
#include "tool.h"

#ifndef MHF_VERSION
#define MHF_VERSION "unknown"
#endif

static const char *suite_help =
    "usage: mhf suite SUITE [-o DIR] [--records DIR]... [--method linear|nonlinear|both]\n"
    "                 [--jobs N] [--resume] [--shard I/N|auto] [--histories] [--plot]\n"
    "       mhf suite merge DIR... -o DIR\n"
    "\n"
    "The case of a suite file under each of its records and intensities, with the\n"
    "baseline (the uncontrolled structure, by default): suite.csv (one row a run),\n"
    "suite.json (peaks, RMS, statistics, accuracy, criteria), runs/ (a file a run)\n"
    "and a summary table. Under mpirun the runs are spread over the ranks.\n"
    "\n"
    "  -o, --output DIR   output folder (default out/<suite file stem>)\n"
    "  --records DIR      a folder to look for records in (repeatable; then MHF_RECORDS)\n"
    "  --method M         linear, nonlinear or both (default both)\n"
    "  --jobs N           worker threads (default: the number of cores; 1 a rank under MPI)\n"
    "  --resume           reuse the finished runs in DIR whose inputs are unchanged\n"
    "  --shard I/N        run the I-th of N shares (1 <= I <= N) into DIR; auto: from\n"
    "                     SLURM_ARRAY_TASK_ID, _MIN and _COUNT; join with mhf suite merge\n"
    "  --histories        also write each run's history: runs/<record>@<intensity>/<method>.csv\n"
    "  --plot             also draw the pictures (PNG and SVG) into DIR\n"
    "\n"
    "Exit status: 0, 1 when a run failed (an error row; the others go on), 2 bad input.\n";

#define TAG_REQ 1  /* worker -> 0: results of its last job, and a request for the next */
#define TAG_JOB 2  /* 0 -> worker: the next job, or -1 */
#define TAG_DONE 3 /* worker rank -> 0: all its threads have stopped */

typedef struct suite_ctx {
  const mhf_suite *s;
  const mhf_case *cs, *bcs;
  int linear, nonlinear, resume, histories;
  uint64_t case_hash;
  const char *out;
  const char *const *dirs;
  size_t ndirs;
  suite_meta meta;
  suite_run *runs; /* every run (rank 0 / serial) */
  size_t *jobs;    /* the jobs (record * ni + intensity) of this process */
  size_t njobs;
  atomic_size_t next;   /* the next of jobs[] to hand out */
  pthread_mutex_t lock; /* progress, fatal, the MPI calls of a worker rank */
  cli_progress_bar bar;
  size_t runs_done;
  int fatal;
  mhf_error fatal_err;
  /* MPI */
  const suite_mpi_api *mpi;
  int rank, size;
} suite_ctx;

/* ---- one job: the runs of one (record, intensity) ---- */

static void set_fatal(suite_ctx *c, const mhf_error *e) {
  pthread_mutex_lock(&c->lock);
  if (!c->fatal) {
    c->fatal = 1;
    c->fatal_err = *e;
  }
  pthread_mutex_unlock(&c->lock);
}

static char *error_text(const mhf_error *e) {
  char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
  mhf_error_format(e, buf, sizeof buf);
  return strdup(buf);
}

static char *join_warnings(const mhf_warnings *w) {
  if (w->n == 0)
    return NULL;
  size_t len = 0;
  for (size_t k = 0; k < w->n; k++)
    len += strlen(w->text[k]) + 1;
  char *s = malloc(len + 1), *p = s;
  if (!s)
    return NULL;
  for (size_t k = 0; k < w->n; k++) {
    size_t l = strlen(w->text[k]);
    for (size_t q = 0; q < l; q++)
      *p++ = w->text[k][q] == '\n' ? ' ' : w->text[k][q];
    *p++ = k + 1 < w->n ? '\n' : '\0';
  }
  return s;
}

/* the history as mhf run writes it: t, y<i>, a<i>, then d_, f_ a damper */
static int write_history(const suite_ctx *c, size_t r, size_t i, mhf_suite_method m,
                         const mhf_history *h, mhf_error *err) {
  char dir[4400], path[4600];
  suite_run_dir(c->out, &c->meta, r, i, dir, sizeof dir);
  mkdir(dir, 0777);
  snprintf(path, sizeof path, "%s/%s.csv", dir, mhf_suite_method_name(m));
  mhf__afile f;
  int rc = mhf__atomic_open(&f, path, err);
  if (rc)
    return rc;
  FILE *fp = f.fp;
  size_t n = h->n, nd = h->nd;
  fputs("t", fp);
  for (size_t q = 0; q < n; q++)
    fprintf(fp, ",y%zu", q + 1);
  for (size_t q = 0; q < n; q++)
    fprintf(fp, ",a%zu", q + 1);
  for (size_t j = 0; j < nd; j++)
    fprintf(fp, ",d_%s,f_%s", c->meta.dampers[j], c->meta.dampers[j]);
  fputc('\n', fp);
  char b[MHF__DTOA_SIZE];
  for (size_t k = 0; k < h->nt; k++) {
    fwrite(b, 1, mhf__dtoa((double)k * h->dt, b), fp);
    for (size_t q = 0; q < n; q++)
      fputc(',', fp), fwrite(b, 1, mhf__dtoa(h->y[k * n + q], b), fp);
    for (size_t q = 0; q < n; q++)
      fputc(',', fp), fwrite(b, 1, mhf__dtoa(h->a[k * n + q], b), fp);
    for (size_t j = 0; j < nd; j++) {
      fputc(',', fp), fwrite(b, 1, mhf__dtoa(h->d[k * nd + j], b), fp);
      fputc(',', fp), fwrite(b, 1, mhf__dtoa(h->f[k * nd + j], b), fp);
    }
    fputc('\n', fp);
  }
  return mhf__atomic_commit(&f, err);
}

/* Compute (or, with --resume, reload) the runs of job j into out[0..nm-1]. */
static void do_job(suite_ctx *c, mhf_suite_plan *plan, size_t j, suite_run *out) {
  const suite_meta *m = &c->meta;
  size_t r = j / m->ni, i = j % m->ni;
  double x = m->intens[i];
  mhf_error err;
  mhf_error_clear(&err);
  mhf_record *rec = NULL;
  int rc = mhf_suite_record_load(c->s, r, x, c->dirs, c->ndirs, &rec, &err);
  double duration = 0.0;
  if (!rc)
    rc = mhf_suite_duration(plan, rec, &duration, &err);
  for (size_t k = 0; k < m->nm; k++) {
    suite_run *u = &out[k];
    memset(u, 0, sizeof *u);
    u->done = 1;
    size_t idx = suite_index(m, r, i, k);
    if (rc) { /* the record: every run of it is an error row */
      u->hash = mhf_suite_hash(c->case_hash, "no record", 9);
      u->error = error_text(&err);
      continue;
    }
    u->hash = mhf_suite_run_hash(c->case_hash, rec, x, m->methods[k], duration);
    if (c->resume && !c->histories) {
      suite_run old;
      if (suite_run_load(c->out, m, idx, &old) == 0) {
        if (old.hash == u->hash) {
          *u = old;
          u->reused = 1;
          continue;
        }
        suite_run_free(&old); /* another input: computed again */
      }
    }
    mhf_warnings w = {0};
    mhf_error e2;
    mhf_error_clear(&e2);
    mhf_history *h = NULL;
    u->v = malloc(2 * m->lay.nv * sizeof(double) + 1);
    int rr = !u->v ? mhf_error_set(&e2, MHF_ENOMEM, NULL, 0, 0, "out of memory")
                   : mhf_suite_run(plan, m->methods[k], rec, duration, u->v, u->v + m->lay.nv, &w,
                                   c->histories ? &h : NULL, &e2);
    if (rr) {
      free(u->v);
      u->v = NULL;
      u->error = error_text(&e2);
    } else
      u->ok = 1;
    u->warnings = join_warnings(&w);
    mhf_error we;
    mhf_error_clear(&we);
    if (h && write_history(c, r, i, m->methods[k], h, &we))
      set_fatal(c, &we);
    mhf_history_destroy(h);
  }
  mhf_record_destroy(rec);
}

/* The results of job j are in: keep them (rank 0), write their files. */
static void job_finished(suite_ctx *c, size_t j, suite_run *res) {
  const suite_meta *m = &c->meta;
  size_t r = j / m->ni, i = j % m->ni;
  for (size_t k = 0; k < m->nm; k++) {
    size_t idx = suite_index(m, r, i, k);
    mhf_error err;
    mhf_error_clear(&err);
    if (!res[k].reused && suite_run_write(c->out, m, idx, &res[k], &err))
      set_fatal(c, &err);
    suite_run_free(&c->runs[idx]);
    c->runs[idx] = res[k];
  }
  pthread_mutex_lock(&c->lock);
  c->runs_done += m->nm;
  snprintf(c->bar.label, sizeof c->bar.label, "%zu/%zu runs", c->runs_done,
           c->njobs * m->nm); /* runs done / total, then the bar and the ETA */
  cli_progress(&c->bar, (double)c->runs_done);
  pthread_mutex_unlock(&c->lock);
}

/* ---- workers ---- */

/* the next job of this process, or SIZE_MAX */
static size_t local_next(suite_ctx *c) {
  size_t k = atomic_fetch_add(&c->next, 1);
  return k < c->njobs ? c->jobs[k] : SIZE_MAX;
}

/* A worker rank asks rank 0 for the next job, sending the results of the
 * last one (a run file's text a run, after "job J"). */
static size_t remote_next(suite_ctx *c, size_t last, const suite_run *res) {
  char *buf = NULL;
  size_t len = 0;
  FILE *fp = open_memstream(&buf, &len);
  if (!fp)
    return SIZE_MAX;
  if (last != SIZE_MAX) {
    fprintf(fp, "job %zu\n", last);
    for (size_t k = 0; k < c->meta.nm; k++)
      suite_run_format(fp, &c->meta, &res[k]);
  }
  fclose(fp);
  pthread_mutex_lock(&c->lock);
  size_t next = SIZE_MAX;
  char *reply = NULL;
  size_t rlen = 0;
  int from, tag;
  if (c->mpi->send(0, TAG_REQ, buf, len) == 0 &&
      c->mpi->recv(0, TAG_JOB, 1, &from, &tag, &reply, &rlen) == 1) {
    long long v = strtoll(reply, NULL, 10);
    next = v >= 0 ? (size_t)v : SIZE_MAX;
  }
  pthread_mutex_unlock(&c->lock);
  free(reply);
  free(buf);
  return next;
}

typedef struct worker {
  suite_ctx *c;
  mhf_suite_plan *plan; /* own plan (created by the thread when NULL) */
  int own;
} worker;

static void *work(void *arg) {
  worker *w = arg;
  suite_ctx *c = w->c;
  mhf_error err;
  mhf_error_clear(&err);
  if (!w->plan) {
    w->plan = mhf_suite_plan_create(c->s, c->cs, c->bcs, c->linear, c->nonlinear, &err);
    w->own = 1;
    if (!w->plan) {
      set_fatal(c, &err);
      return NULL;
    }
  }
  suite_run *res = calloc(MHF_SUITE_NMETHODS, sizeof *res);
  if (!res)
    return NULL;
  int remote = c->mpi && c->rank > 0;
  size_t j = remote ? remote_next(c, SIZE_MAX, NULL) : local_next(c);
  while (j != SIZE_MAX) {
    do_job(c, w->plan, j, res);
    if (remote) {
      size_t nj = remote_next(c, j, res);
      for (size_t k = 0; k < c->meta.nm; k++)
        suite_run_free(&res[k]);
      j = nj;
    } else {
      job_finished(c, j, res); /* takes the results */
      j = local_next(c);
    }
  }
  free(res);
  return NULL;
}

/* Rank 0's hand-out: answer the requests of the worker ranks (their
 * results in, the next job out) until every rank has said it is done. */
static void *serve(void *arg) {
  suite_ctx *c = arg;
  int done_ranks = 0;
  suite_run *res = calloc(MHF_SUITE_NMETHODS, sizeof *res);
  while (res && done_ranks < c->size - 1) {
    char *buf = NULL;
    size_t len = 0;
    int from = 0, tag = 0;
    int got = c->mpi->recv(-1, -1, 0, &from, &tag, &buf, &len);
    if (got < 0)
      break;
    if (got == 0) {
      struct timespec ts = {0, 200000}; /* 0.2 ms: the server costs no core */
      nanosleep(&ts, NULL);
      continue;
    }
    if (tag == TAG_DONE) {
      done_ranks++;
    } else if (tag == TAG_REQ) {
      size_t j;
      char *p = buf;
      if (sscanf(buf, "job %zu", &j) == 1 && j < c->meta.nr * c->meta.ni) {
        p = strchr(buf, '\n') + 1;
        int ok = 1;
        for (size_t k = 0; k < c->meta.nm && ok; k++) {
          char *e = strstr(p, "\nend\n");
          if (!e)
            ok = 0;
          else {
            e[4] = '\0';
            ok = suite_run_parse(p, &c->meta, &res[k]) == 0;
            p = e + 5;
          }
        }
        if (ok)
          job_finished(c, j, res);
      }
      size_t nj = local_next(c);
      char out[32];
      int l = snprintf(out, sizeof out, "%lld", nj == SIZE_MAX ? -1LL : (long long)nj);
      c->mpi->send(from, TAG_JOB, out, (size_t)l);
    }
    free(buf);
  }
  free(res);
  return NULL;
}

/* Run this process's jobs on nthreads threads (plan: the first one's). */
static void run_jobs(suite_ctx *c, mhf_suite_plan *plan, int nthreads) {
  worker *w = calloc((size_t)nthreads, sizeof *w);
  pthread_t *th = calloc((size_t)nthreads, sizeof *th);
  int *started = calloc((size_t)nthreads, sizeof *started);
  pthread_t server;
  int serving = 0;
  if (!w || !th || !started) {
    free(w), free(th), free(started);
    mhf_error e;
    mhf_error_set(&e, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    set_fatal(c, &e);
    return;
  }
  if (c->mpi && c->rank == 0 && c->size > 1)
    serving = pthread_create(&server, NULL, serve, c) == 0;
  for (int t = 0; t < nthreads; t++) {
    w[t].c = c;
    w[t].plan = t == 0 ? plan : NULL;
    started[t] = t > 0 && pthread_create(&th[t], NULL, work, &w[t]) == 0;
  }
  work(&w[0]);
  for (int t = 1; t < nthreads; t++) {
    if (started[t])
      pthread_join(th[t], NULL);
    if (w[t].own)
      mhf_suite_plan_destroy(w[t].plan);
  }
  if (c->mpi && c->rank > 0)
    c->mpi->send(0, TAG_DONE, "done", 4);
  if (serving)
    pthread_join(server, NULL);
  free(w), free(th), free(started);
}

/* ---- set-up ---- */

/* the mhf_suite_mpi_api of the MPI module, when this process runs under
 * mpirun (OpenMPI, MPICH/Hydra or Slurm's PMI set these) */
static const suite_mpi_api *load_mpi(void) {
  if (!getenv("OMPI_COMM_WORLD_SIZE") && !getenv("PMI_SIZE") && !getenv("PMIX_RANK"))
    return NULL;
  const char *why = "this mhf was built without MPI (MHF_MPI=OFF)";
#ifdef MHF_MPI_MODULE_NAME
  char exe[4096], dir[4096], path[2][8400];
  ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
  exe[len > 0 ? len : 0] = '\0';
  mhf__dirname(exe, dir, sizeof dir);
  snprintf(path[0], sizeof path[0], "%s/" MHF_MPI_MODULE_NAME, dir);
  snprintf(path[1], sizeof path[1], "%s", MHF_MPI_MODULE_INSTALLED);
  why = "its MPI module " MHF_MPI_MODULE_NAME " is not installed";
  for (int k = 0; k < 2; k++) {
    if (access(path[k], R_OK) != 0)
      continue;
    void *h = dlopen(path[k], RTLD_NOW | RTLD_GLOBAL);
    if (!h) {
      why = dlerror();
      continue;
    }
    const suite_mpi_api *api = dlsym(h, SUITE_MPI_SYMBOL);
    if (api)
      return api;
    why = "the MPI module has no " SUITE_MPI_SYMBOL;
  }
#endif
  fprintf(stderr,
          "mhf: warning: under mpirun, but %s: every rank runs the whole suite "
          "serially\n",
          why);
  return NULL;
}

static int hash_file(const char *path, uint64_t *h, mhf_error *err) {
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, 1u << 30, &text, &len, err);
  if (rc)
    return rc;
  *h = mhf_suite_hash(*h, text, len);
  free(text);
  return MHF_OK;
}

static int build_meta(suite_ctx *c, const mhf_suite_plan *plan, uint64_t suite_hash) {
  suite_meta *m = &c->meta;
  const mhf_case *cs = c->cs;
  memset(m, 0, sizeof *m);
  snprintf(m->suite, sizeof m->suite, "%s", c->s->name);
  snprintf(m->casename, sizeof m->casename, "%s", cs->name);
  snprintf(m->unit[0], MHF_UNIT_MAX, "%s", cs->unit_force);
  snprintf(m->unit[1], MHF_UNIT_MAX, "%s", cs->unit_length);
  snprintf(m->unit[2], MHF_UNIT_MAX, "%s", cs->unit_time);
  m->n = cs->model->n, m->nd = cs->model->nd;
  m->nm = mhf_suite_methods(c->s, c->linear, c->nonlinear, m->methods);
  m->ni = c->s->nintensities, m->nr = c->s->nrecords;
  m->dampers = calloc(m->nd + 1, sizeof *m->dampers);
  m->intens = calloc(m->ni, sizeof(double));
  m->records = calloc(m->nr, sizeof *m->records);
  if (!m->dampers || !m->intens || !m->records)
    return -1;
  for (size_t j = 0; j < m->nd; j++)
    snprintf(m->dampers[j], MHF_NAME_MAX, "%s", cs->model->dampers[j].name);
  memcpy(m->intens, c->s->intensities, m->ni * sizeof(double));
  for (size_t r = 0; r < m->nr; r++)
    snprintf(m->records[r], MHF_SUITE_NAME_MAX, "%s", c->s->records[r].name);
  m->drifts = c->s->storey_heights != NULL;
  m->baseline = (int)c->s->baseline;
  m->gravity = c->s->gravity;
  m->rmr = mhf_suite_plan_rmr(plan);
  m->hash = suite_hash;
  m->lay = *mhf_suite_plan_layout(plan);
  return 0;
}

/* 1 when writing DIR/name would overwrite an input of the suite */
static int overwrites_input(const mhf_suite *s, const char *dir) {
  static const char *const outs[] = {"suite.csv", "suite.json", "criteria.csv"};
  const char *ins[] = {s->path, s->case_path, s->baseline_path, s->records_csv};
  for (size_t k = 0; k < 3; k++) {
    char out[4200], ro[PATH_MAX], ri[PATH_MAX];
    snprintf(out, sizeof out, "%s/%s", dir, outs[k]);
    if (!realpath(out, ro))
      continue;
    for (size_t q = 0; q < 4; q++)
      if (ins[q][0] && realpath(ins[q], ri) && strcmp(ro, ri) == 0)
        return cli_usage_error("%s: refusing to overwrite an input of the suite", out);
  }
  return 0;
}

/* DIR and DIR/runs; a DIR holding another suite's runs is refused */
static int claim_dir(const char *dir, const suite_meta *m) {
  int rc = cli_make_dir(dir);
  char runs[4200];
  snprintf(runs, sizeof runs, "%s/runs", dir);
  if (rc || (rc = cli_make_dir(runs)))
    return rc;
  suite_meta old;
  mhf_error err;
  mhf_error_clear(&err);
  int r = suite_meta_read(dir, &old, &err);
  if (r == -2)
    return cli_usage_error(
        "%s: its runs/ holds a suite description mhf cannot read; choose "
        "another folder (or remove it)",
        dir);
  if (r == 0) {
    int other = strcmp(old.suite, m->suite) != 0;
    char name[MHF_SUITE_NAME_MAX];
    snprintf(name, sizeof name, "%s", old.suite);
    suite_meta_free(&old);
    if (other)
      return cli_usage_error(
          "%s holds the runs of another suite ('%s'), not of '%s': choose "
          "another folder (or remove it); runs are never mixed",
          dir, name, m->suite);
  }
  mhf_error_clear(&err);
  if (suite_meta_write(dir, m, &err))
    return cli_fail(&err);
  return 0;
}

static int parse_shard(const char *v, int *si, int *sn) {
  char tmp[64];
  if (strcmp(v, "auto") == 0) {
    const char *id = getenv("SLURM_ARRAY_TASK_ID"), *mn = getenv("SLURM_ARRAY_TASK_MIN"),
               *cnt = getenv("SLURM_ARRAY_TASK_COUNT");
    if (!id || !mn || !cnt)
      return cli_usage_error(
          "suite: --shard auto needs SLURM_ARRAY_TASK_ID, "
          "SLURM_ARRAY_TASK_MIN and SLURM_ARRAY_TASK_COUNT (run it in a "
          "Slurm job array)");
    long a = strtol(id, NULL, 10), b = strtol(mn, NULL, 10), n = strtol(cnt, NULL, 10);
    snprintf(tmp, sizeof tmp, "%ld/%ld", a - b + 1, n);
    v = tmp;
  }
  char *e;
  long i = strtol(v, &e, 10);
  if (*e != '/')
    return cli_usage_error("suite: --shard needs I/N (1 <= I <= N) or auto, not '%s'", v);
  long n = strtol(e + 1, &e, 10);
  if (*e || n < 1 || i < 1 || i > n || n > 1000000)
    return cli_usage_error("suite: --shard needs I/N with 1 <= I <= N, not '%s'", v);
  *si = (int)i, *sn = (int)n;
  return 0;
}

/* one line a failed run, then the count; returns how many failed */
static size_t report_failures(const suite_meta *m, const suite_run *runs) {
  size_t bad = 0, total = 0;
  for (size_t r = 0; r < m->nr; r++)
    for (size_t i = 0; i < m->ni; i++)
      for (size_t k = 0; k < m->nm; k++) {
        const suite_run *u = &runs[suite_index(m, r, i, k)];
        if (!u->done)
          continue;
        total++;
        if (u->ok)
          continue;
        char x[MHF__DTOA_SIZE];
        mhf__dtoa(m->intens[i], x);
        fprintf(stderr, "mhf: %s@%s %s: %s\n", m->records[r], x,
                mhf_suite_method_name(m->methods[k]), u->error ? u->error : "failed");
        bad++;
      }
  if (bad)
    fprintf(stderr, "mhf: suite: %zu of %zu runs failed\n", bad, total);
  return bad;
}

static void print_warnings(const suite_meta *m, const suite_run *runs) {
  size_t nw = 0;
  for (size_t q = 0; q < suite_nruns(m); q++)
    for (const char *w = runs[q].warnings; w && *w; w = strchr(w, '\n') ? strchr(w, '\n') + 1 : "")
      nw++;
  if (nw)
    fprintf(stderr, "mhf: warning: %zu warnings from the runs (suite.json lists them)\n", nw);
}

/* ---- mhf suite merge ---- */

static int cmd_merge(int argc, char **argv) {
  const char *out = NULL, *dirs[1024];
  size_t nd = 0;
  for (int i = 1; i < argc; i++) {
    if (strcmp(argv[i], "-o") == 0 || strcmp(argv[i], "--output") == 0) {
      if (++i >= argc)
        return cli_usage_error("suite merge: %s needs a folder", argv[i - 1]);
      out = argv[i];
    } else if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
      fputs(suite_help, stdout);
      return 0;
    } else if (argv[i][0] == '-')
      return cli_usage_error("suite merge: unknown option '%s'", argv[i]);
    else if (nd < 1024)
      dirs[nd++] = argv[i];
  }
  if (!out || nd == 0)
    return cli_usage_error("suite merge: usage: mhf suite merge DIR... -o DIR");
  suite_meta *ms = calloc(nd, sizeof *ms);
  suite_run *runs = NULL;
  int code = 0;
  mhf_error err;
  mhf_error_clear(&err);
  size_t nread = 0;
  for (; nread < nd && !code; nread++) {
    int r = suite_meta_read(dirs[nread], &ms[nread], &err);
    if (r == -1)
      code = cli_usage_error("suite merge: %s is not a shard of a suite (no runs/suite.meta)",
                             dirs[nread]);
    else if (r)
      code = cli_fail(&err);
  }
  if (code)
    nread--;
  suite_meta *m0 = &ms[0];
  for (size_t k = 0; !code && k < nd; k++) {
    if (ms[k].hash != m0->hash)
      code = cli_usage_error(
          "suite merge: %s and %s come from different suite files or "
          "options (their hashes differ)",
          dirs[0], dirs[k]);
    else if (ms[k].shard_n < 1 || ms[k].shard_n != m0->shard_n)
      code = cli_usage_error(
          "suite merge: %s is %s, %s a shard of %d", dirs[k],
          ms[k].shard_n < 1 ? "a whole suite, not a shard" : "a shard of another count", dirs[0],
          m0->shard_n);
    for (size_t q = 0; !code && q < k; q++)
      if (ms[q].shard_i == ms[k].shard_i)
        code = cli_usage_error("suite merge: %s and %s are the same shard (%d/%d)", dirs[q],
                               dirs[k], ms[k].shard_i, ms[k].shard_n);
  }
  if (!code && (int)nd != m0->shard_n)
    code = cli_usage_error("suite merge: %zu shards given, the suite was split into %d", nd,
                           m0->shard_n);
  if (!code && !(runs = calloc(suite_nruns(m0), sizeof *runs)))
    code = cli_usage_error("suite merge: out of memory");
  size_t njobs = code ? 0 : m0->nr * m0->ni;
  for (size_t j = 0; j < njobs && !code; j++) {
    size_t sh = 0;
    while (ms[sh].shard_i != (int)(j % (size_t)m0->shard_n) + 1)
      sh++;
    for (size_t k = 0; k < m0->nm && !code; k++) {
      size_t idx = j * m0->nm + k;
      if (suite_run_load(dirs[sh], m0, idx, &runs[idx]))
        code = cli_usage_error(
            "suite merge: %s misses the runs of %s (its shard did not "
            "finish: run it again with --resume)",
            dirs[sh], m0->records[j / m0->ni]);
    }
  }
  if (!code) {
    m0->shard_i = m0->shard_n = 0;
    code = claim_dir(out, m0);
  }
  for (size_t q = 0; !code && q < suite_nruns(m0); q++)
    if (suite_run_write(out, m0, q, &runs[q], &err))
      code = cli_fail(&err);
  if (!code && suite_write_outputs(out, m0, runs, &err))
    code = cli_fail(&err);
  if (!code) {
    suite_print_table(m0, runs);
    printf("\nwrote %s\n", out);
    if (report_failures(m0, runs))
      code = 1;
  }
  for (size_t q = 0; runs && q < suite_nruns(m0); q++)
    suite_run_free(&runs[q]);
  free(runs);
  for (size_t k = 0; k < nread; k++)
    suite_meta_free(&ms[k]);
  free(ms);
  return code;
}

/* ---- mhf suite ---- */

typedef struct suite_opts {
  cli_common c;
  int linear, nonlinear, jobs, resume, histories, plot, shard_i, shard_n;
} suite_opts;

static int parse_args(int argc, char **argv, suite_opts *o) {
  o->linear = o->nonlinear = 1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(suite_help, stdout);
      return -1;
    } else if (strcmp(a, "--resume") == 0)
      o->resume = 1;
    else if (strcmp(a, "--histories") == 0)
      o->histories = 1;
    else if (strcmp(a, "--plot") == 0)
      o->plot = 1;
    else if (strcmp(a, "--method") == 0 || strncmp(a, "--method=", 9) == 0) {
      const char *v = a[8] == '=' ? a + 9 : (++i < argc ? argv[i] : NULL);
      if (!v)
        return cli_usage_error("suite: --method needs linear, nonlinear or both");
      if (strcmp(v, "linear") == 0)
        o->nonlinear = 0;
      else if (strcmp(v, "nonlinear") == 0)
        o->linear = 0;
      else if (strcmp(v, "both") != 0)
        return cli_usage_error("suite: unknown method '%s' (linear, nonlinear or both)", v);
    } else if (strcmp(a, "--jobs") == 0 || strncmp(a, "--jobs=", 7) == 0 || strcmp(a, "-j") == 0) {
      const char *v = a[6] == '=' ? a + 7 : (++i < argc ? argv[i] : NULL);
      char *e = NULL;
      long n = v ? strtol(v, &e, 10) : 0;
      if (!v || *e || n < 1 || n > 1024)
        return cli_usage_error("suite: --jobs needs a number of threads from 1 to 1024");
      o->jobs = (int)n;
    } else if (strcmp(a, "--shard") == 0 || strncmp(a, "--shard=", 8) == 0) {
      const char *v = a[7] == '=' ? a + 8 : (++i < argc ? argv[i] : NULL);
      if (!v)
        return cli_usage_error("suite: --shard needs I/N or auto");
      if (parse_shard(v, &o->shard_i, &o->shard_n))
        return 2;
    } else if (cli_common_arg(&o->c, "suite", 1, argc, argv, &i))
      return 2;
  }
  if (!o->c.case_path)
    return cli_usage_error("suite: which suite file? (mhf suite SUITE; mhf suite --help)");
  return 0;
}

/* read the suite and its cases, plan, claim DIR: 0 or an exit code */
static int setup(suite_ctx *c, suite_opts *o, mhf_suite **s, mhf_case **cs, mhf_case **bcs,
                 mhf_suite_plan **plan, char *outbuf, size_t outlen) {
  mhf_error err;
  mhf_error_clear(&err);
  if (mhf_suite_read(o->c.case_path, s, &err))
    return cli_fail(&err);
  cli_add_env_dirs(&o->c);
  mhf_case_options copt = {o->c.record_dirs, o->c.nrecord_dirs, 1};
  if (mhf_case_read((*s)->case_path, &copt, cs, &err) && err.line == 0) {
    char msg[MHF_ERROR_MESSAGE_MAX];
    snprintf(msg, sizeof msg, "%s", err.message);
    mhf_error_set(&err, err.code, (*s)->path, (*s)->line_case, (*s)->col_case, "case %s: %s",
                  (*s)->case_path, msg);
  }
  if (err.code || mhf_suite_check(*s, *cs, &err))
    return cli_fail(&err);
  if ((*s)->baseline == MHF_SUITE_BASELINE_CASE &&
      mhf_case_read((*s)->baseline_path, &copt, bcs, &err)) {
    if (err.line == 0) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err.message);
      mhf_error_set(&err, err.code, (*s)->path, (*s)->line_baseline, 1, "baseline %s: %s",
                    (*s)->baseline_path, msg);
    }
    return cli_fail(&err);
  }
  *plan = mhf_suite_plan_create(*s, *cs, *bcs, o->linear, o->nonlinear, &err);
  if (!*plan)
    return cli_fail(&err);
  uint64_t h = MHF_SUITE_HASH_SEED;
  if (hash_file((*s)->case_path, &h, &err) || ((*bcs) && hash_file((*s)->baseline_path, &h, &err)))
    return cli_fail(&err);
  if ((*s)->storey_heights)
    h = mhf_suite_hash(h, (*s)->storey_heights, (*s)->nheights * sizeof(double));
  c->case_hash = h;
  uint64_t sh = mhf_suite_hash(h, MHF_VERSION, sizeof MHF_VERSION);
  if (hash_file((*s)->path, &sh, &err))
    return cli_fail(&err);
  int flags[2] = {o->linear, o->nonlinear};
  sh = mhf_suite_hash(sh, flags, sizeof flags);
  c->s = *s, c->cs = *cs, c->bcs = *bcs;
  c->linear = o->linear, c->nonlinear = o->nonlinear;
  c->resume = o->resume, c->histories = o->histories;
  c->dirs = o->c.record_dirs, c->ndirs = o->c.nrecord_dirs;
  if (!o->c.out_dir) {
    cli_default_out(o->c.case_path, outbuf, outlen);
    o->c.out_dir = outbuf;
  }
  c->out = o->c.out_dir;
  if (build_meta(c, *plan, sh))
    return cli_usage_error("suite: out of memory");
  c->meta.shard_i = o->shard_i, c->meta.shard_n = o->shard_n;
  return 0;
}

int cmd_suite(int argc, char **argv) {
  if (argc >= 2 && strcmp(argv[1], "merge") == 0)
    return cmd_merge(argc - 1, argv + 1);
  suite_opts o;
  memset(&o, 0, sizeof o);
  int code = parse_args(argc, argv, &o);
  if (code)
    return code < 0 ? 0 : code;
  suite_ctx c;
  memset(&c, 0, sizeof c);
  pthread_mutex_init(&c.lock, NULL);
  atomic_init(&c.next, 0);
  c.mpi = load_mpi();
  if (c.mpi && c.mpi->init(&c.rank, &c.size) < 0) {
    fprintf(stderr, "mhf: warning: MPI_Init failed: running serially\n");
    c.mpi = NULL;
  }
  if (c.mpi && c.rank > 0 && !freopen("/dev/null", "w", stdout))
    fprintf(stderr, "mhf: warning: rank %d: stdout stays open\n", c.rank);
  mhf_suite *s = NULL;
  mhf_case *cs = NULL, *bcs = NULL;
  mhf_suite_plan *plan = NULL;
  char outbuf[4096];
  code = setup(&c, &o, &s, &cs, &bcs, &plan, outbuf, sizeof outbuf);
  if (!code && c.rank == 0)
    code = overwrites_input(s, c.out);
  if (!code && c.rank == 0)
    code = claim_dir(c.out, &c.meta);
  if (c.mpi) { /* every rank goes on only when rank 0 could */
    int code0 = code;
    c.mpi->bcast_int(&code0);
    if (code0 && !code)
      code = code0;
    if (!code0 && code && c.rank > 0)
      c.mpi->send(0, TAG_DONE, "done", 4);
  }
  size_t nj = c.meta.nr * c.meta.ni;
  if (!code && c.rank == 0) {
    c.runs = calloc(suite_nruns(&c.meta) + 1, sizeof *c.runs);
    c.jobs = calloc(nj + 1, sizeof *c.jobs);
    if (!c.runs || !c.jobs)
      code = cli_usage_error("suite: out of memory");
    for (size_t j = 0; !code && j < nj; j++)
      if (o.shard_n == 0 || (int)(j % (size_t)o.shard_n) == o.shard_i - 1)
        c.jobs[c.njobs++] = j;
  }
  if (!code) {
    int nthreads = o.jobs > 0 ? o.jobs : c.mpi ? 1 : (int)sysconf(_SC_NPROCESSORS_ONLN);
    if (nthreads < 1)
      nthreads = 1;
    if (c.rank == 0 && (size_t)nthreads > c.njobs && c.size <= 1)
      nthreads = c.njobs > 0 ? (int)c.njobs : 1;
    mhf__blas_threads(1); /* the threads are the parallelism */
    if (c.rank == 0)
      cli_progress_start(&c.bar, "suite", (double)(c.njobs * c.meta.nm));
    run_jobs(&c, plan, nthreads);
    if (c.rank == 0)
      cli_progress_end(&c.bar);
  }
  if (!code && c.rank == 0) {
    mhf_error err;
    mhf_error_clear(&err);
    if (c.fatal)
      code = cli_fail(&c.fatal_err) ? 1 : 1;
    else if (o.shard_n > 0) {
      print_warnings(&c.meta, c.runs);
      printf("%s: shard %d/%d: %zu runs into %s (join the shards with mhf suite merge)\n",
             c.meta.suite, o.shard_i, o.shard_n, c.njobs * c.meta.nm, c.out);
      code = report_failures(&c.meta, c.runs) ? 1 : 0;
    } else if (suite_write_outputs(c.out, &c.meta, c.runs, &err))
      code = cli_fail(&err);
    else {
      print_warnings(&c.meta, c.runs);
      suite_print_table(&c.meta, c.runs);
      printf("\nwrote %s\n", c.out);
      code = report_failures(&c.meta, c.runs) ? 1 : 0;
      if (o.plot && suite_plot_dir(c.out))
        code = 1;
    }
  }
  for (size_t q = 0; c.runs && q < suite_nruns(&c.meta); q++)
    suite_run_free(&c.runs[q]);
  free(c.runs);
  free(c.jobs);
  suite_meta_free(&c.meta);
  mhf_suite_plan_destroy(plan);
  mhf_case_destroy(cs);
  mhf_case_destroy(bcs);
  mhf_suite_destroy(s);
  free(o.c.env_dirs);
  pthread_mutex_destroy(&c.lock);
  if (c.mpi)
    c.mpi->finalize();
  return code;
}
