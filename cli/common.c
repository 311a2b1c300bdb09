/* common.c - what the commands share: errors, arguments, the case read,
 * output folders, JSON numbers, BLAS threads. */
#include <errno.h>
#include <limits.h>
#include <malloc.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <unistd.h>

#include "cli.h"
#include "tool.h"

int cli_fail(const mhf_error *err) {
  char buf[MHF_ERROR_FILE_MAX + MHF_ERROR_MESSAGE_MAX + 64];
  mhf_error_format(err, buf, sizeof buf);
  fprintf(stderr, "mhf: %s\n", buf);
  switch (err->code) {
  case MHF_EINPUT:
  case MHF_EUSAGE:
  case MHF_EIO:
  case MHF_EUNSUPPORTED:
    return 2;
  default:
    return 1;
  }
}

int cli_usage_error(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  fprintf(stderr, "mhf: ");
  vfprintf(stderr, fmt, ap);
  fprintf(stderr, "\n");
  va_end(ap);
  return 2;
}

int cli_common_arg(cli_common *c, const char *cmd, int out_ok, int argc, char **argv, int *i) {
  const char *a = argv[*i];
  if (out_ok && (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0)) {
    if (++*i >= argc)
      return cli_usage_error("%s: %s needs a folder", cmd, a);
    c->out_dir = argv[*i];
  } else if (strcmp(a, "--records") == 0 || strncmp(a, "--records=", 10) == 0) {
    const char *v = a[9] == '=' ? a + 10 : (++*i < argc ? argv[*i] : NULL);
    if (!v || !*v)
      return cli_usage_error("%s: --records needs a folder", cmd);
    if (c->nrecord_dirs < CLI_MAX_DIRS)
      c->record_dirs[c->nrecord_dirs++] = v;
  } else if (a[0] == '-' && a[1] != '\0')
    return cli_usage_error("%s: unknown option '%s' (mhf %s --help)", cmd, a, cmd);
  else if (!c->case_path)
    c->case_path = a;
  else
    return cli_usage_error("%s: one case file at a time ('%s' is extra)", cmd, a);
  return 0;
}

int cli_common_need_case(const cli_common *c, const char *cmd) {
  if (!c->case_path)
    return cli_usage_error("%s: which case? (mhf %s CASE; mhf %s --help)", cmd, cmd, cmd);
  return 0;
}

void cli_add_env_dirs(cli_common *c) {
  const char *env = getenv("MHF_RECORDS");
  if (!env || !*env)
    return;
  c->env_dirs = strdup(env);
  if (!c->env_dirs)
    return;
  char *save = NULL;
  for (char *tok = strtok_r(c->env_dirs, ":", &save); tok; tok = strtok_r(NULL, ":", &save))
    if (*tok && c->nrecord_dirs < CLI_MAX_DIRS)
      c->record_dirs[c->nrecord_dirs++] = tok;
}

/* OpenBLAS's thread count at start-up; main runs with one BLAS thread. */
static int blas_threads_default = 0;

/* OpenBLAS (linked statically) starts its worker threads in its own
 * constructor, before main, and main stops them again at once: a thread,
 * its 128 MB buffer and the join, a noticeable share of a short linear
 * run (bench/README.md). This constructor runs first (a priority:
 * before the default-priority constructors of a static link) and, when
 * the environment does not choose OpenBLAS's threads, has it start with
 * one; the cores it would have taken are kept for the models big enough
 * to gain (cli_read_case). */
static int blas_cores = 0; /* 0: the environment chose */
__attribute__((constructor(101))) static void blas_start_single(void) {
  if (getenv("OPENBLAS_NUM_THREADS") || getenv("GOTO_NUM_THREADS") || getenv("OMP_NUM_THREADS"))
    return;
  long nc = sysconf(_SC_NPROCESSORS_ONLN);
  if (setenv("OPENBLAS_NUM_THREADS", "1", 0) == 0)
    blas_cores = nc > 0 ? (int)nc : 1;
}

int cli_read_case(cli_common *c, mhf_case **cs) {
  cli_add_env_dirs(c);
  mhf_case_options opt = {c->record_dirs, c->nrecord_dirs, c->skip_record};
  mhf_error err;
  mhf_error_clear(&err);
  int rc = mhf_case_read(c->case_path, &opt, cs, &err);
  if (rc)
    return cli_fail(&err);
  /* threaded BLAS pays for large models only: below, OpenBLAS's worker
   * threads spin on the other core after each call (for ~0.1 s), where
   * they slow the CLI's own threads by more than they help */
  if ((*cs)->model->n >= CLI_BLAS_THREADS_MIN_N)
    mhf__blas_threads(blas_threads_default);
  return 0;
}

int cli_make_dir(const char *dir) {
  char tmp[PATH_MAX];
  if (snprintf(tmp, sizeof tmp, "%s", dir) >= (int)sizeof tmp)
    return cli_usage_error("%s: output folder name too long", dir);
  for (char *p = tmp + 1; *p; p++) {
    if (*p != '/')
      continue;
    *p = '\0';
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
      return cli_usage_error("%s: cannot create folder: %s", tmp, strerror(errno));
    *p = '/';
  }
  if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
    return cli_usage_error("%s: cannot create folder: %s", tmp, strerror(errno));
  struct stat st;
  if (stat(tmp, &st) != 0 || !S_ISDIR(st.st_mode))
    return cli_usage_error("%s: not a folder", tmp);
  return 0;
}

void cli_default_out(const char *case_path, char *buf, size_t len) {
  const char *b = strrchr(case_path, '/');
  b = b ? b + 1 : case_path;
  char stem[256];
  snprintf(stem, sizeof stem, "%s", b);
  char *dot = strrchr(stem, '.');
  if (dot && dot != stem)
    *dot = '\0';
  snprintf(buf, len, "out/%s", stem);
}

static int same_file(const char *a, const char *b) {
  char ra[PATH_MAX], rb[PATH_MAX];
  if (!a || !*a || !b || !*b)
    return 0;
  if (!realpath(a, ra) || !realpath(b, rb))
    return 0;
  return strcmp(ra, rb) == 0;
}

int cli_is_input(const mhf_case *cs, const char *path) {
  return same_file(cs->path, path) || (cs->record && same_file(cs->record->path, path));
}

void cli_json_num(FILE *fp, double v) {
  if (!isfinite(v))
    fputs("null", fp);
  else
    mhf__put_double(fp, v);
}

void cli_json_field(FILE *fp, const char *text, double v) {
  fputs(text, fp);
  cli_json_num(fp, v);
}

void cli_json_str(FILE *fp, const char *s) {
  fputc('"', fp);
  for (; *s; s++) {
    unsigned char ch = (unsigned char)*s;
    if (ch == '"' || ch == '\\')
      fprintf(fp, "\\%c", ch);
    else if (ch < 0x20)
      fprintf(fp, "\\u%04x", ch);
    else
      fputc(ch, fp);
  }
  fputc('"', fp);
}

void cli_json_vec(FILE *fp, const double *v, size_t n) {
  fputc('[', fp);
  for (size_t i = 0; i < n; i++) {
    if (i)
      fputs(", ", fp);
    cli_json_num(fp, v[i]);
  }
  fputc(']', fp);
}

void cli_json_mat(FILE *fp, const double *A, size_t n) {
  fputc('[', fp);
  for (size_t i = 0; i < n; i++) {
    if (i)
      fputs(", ", fp);
    fputc('[', fp);
    for (size_t j = 0; j < n; j++) {
      if (j)
        fputs(", ", fp);
      cli_json_num(fp, A[i + j * n]);
    }
    fputc(']', fp);
  }
  fputc(']', fp);
}

int cli_blas_init(void) {
  blas_threads_default = mhf__blas_threads(1);
  if (blas_cores > 0) /* started on one thread (blas_start_single) */
    blas_threads_default = blas_cores;
  return blas_threads_default;
}

int cli_commit_files(mhf__afile *files, size_t nf, mhf_error *err) {
  sigset_t block, old_mask;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigaddset(&block, SIGTERM);
  sigaddset(&block, SIGHUP);
  sigprocmask(SIG_BLOCK, &block, &old_mask);
  int rc = MHF_OK;
  for (size_t k = 0; k < nf && !rc; k++)
    if (files[k].fp)
      rc = mhf__atomic_commit(&files[k], err);
  sigprocmask(SIG_SETMASK, &old_mask, NULL);
  return rc;
}

void cli_json_units(FILE *fp, const char *force, const char *length, const char *time) {
  fputs("{\"force\": ", fp);
  cli_json_str(fp, force);
  fputs(", \"length\": ", fp);
  cli_json_str(fp, length);
  fputs(", \"time\": ", fp);
  cli_json_str(fp, time);
  fputs("}", fp);
}
