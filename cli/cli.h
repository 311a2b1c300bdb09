/* cli.h - the mhf command-line tool: shared pieces of the subcommands.
 * Only the CLI prints or exits; the library reports through mhf_error. */
#ifndef MHF_CLI_H
#define MHF_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "mhf/case.h"
#include "mhf/error.h"
#include "mhf/history.h"
#include "tool.h"

#define CLI_MAX_DIRS 64

typedef struct cli_common {
  const char *case_path;
  const char *out_dir;
  const char *record_dirs[CLI_MAX_DIRS];
  size_t nrecord_dirs;
  char *env_dirs;  /* owned copy of MHF_RECORDS, split in place */
  int skip_record; /* cli_read_case: check the excitation, do not read its record */
} cli_common;

/* Print "mhf: FILE:LINE:COL: message" and return the exit code for err:
 * 2 for bad input or usage, 1 for a failure while computing. */
int cli_fail(const mhf_error *err);
/* Print "mhf: message" (usage problems) and return 2. */
int cli_usage_error(const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 1, 2)))
#endif
    ;

/* The arguments every case command shares, for the last branch of its
 * option loop: -o/--output DIR (when out_ok), --records DIR and
 * --records=DIR, the one CASE, and the error for any other option. Returns
 * 0 when argv[*i] was taken (and *i moved past its value), or prints a
 * usage error and returns 2. */
int cli_common_arg(cli_common *c, const char *cmd, int out_ok, int argc, char **argv, int *i);
/* After the loop: a case must have been named. 0, or prints and returns 2. */
int cli_common_need_case(const cli_common *c, const char *cmd);

/* Add the MHF_RECORDS folders after the --records ones. */
void cli_add_env_dirs(cli_common *c);
/* Read the case with the record search path; on failure prints and returns the exit code. */
/* Read the case (errors printed). Models of CLI_BLAS_THREADS_MIN_N DOFs or
 * more get OpenBLAS's threads back (the CLI starts with one). */
#define CLI_BLAS_THREADS_MIN_N 100
int cli_read_case(cli_common *c, mhf_case **cs);
/* mkdir -p; 0 on success, else prints and returns 2. */
int cli_make_dir(const char *dir);
/* Default output folder out/<case file stem>. */
void cli_default_out(const char *case_path, char *buf, size_t len);
/* 1 if writing to `path` would overwrite one of the inputs of the case. */
int cli_is_input(const mhf_case *cs, const char *path);

/* Commit the open files of files[0..nf) (those with fp NULL are skipped)
 * as one step: SIGINT, SIGTERM and SIGHUP wait until the set is in place,
 * so an interrupted command leaves all of its outputs or none. MHF_OK, or
 * the first commit's error (not printed). */
int cli_commit_files(mhf__afile *files, size_t nf, mhf_error *err);

/* numbers that round-trip, JSON-safe (NaN/Inf -> null) */
void cli_json_num(FILE *fp, double v);
/* text (a separator and a key: ", \"name\": "), then cli_json_num(v) */
void cli_json_field(FILE *fp, const char *text, double v);
void cli_json_str(FILE *fp, const char *s);
/* {"force": ..., "length": ..., "time": ...}: a case's units */
void cli_json_units(FILE *fp, const char *force, const char *length, const char *time);
void cli_json_vec(FILE *fp, const double *v, size_t n);
/* column-major n x n as a list of rows */
void cli_json_mat(FILE *fp, const double *A, size_t n);

/* Draw every picture that the CSV files in dir support (linear.csv,
 * nonlinear.csv, frf.csv, element.csv, ...) as PNG and SVG into dir.
 * Returns 0, or prints and returns an exit code. (src/plot*.c) */
int cli_plot_dir(const char *dir);

/* A progress bar with an ETA on stderr, shown only when stderr is a
 * terminal. cli_progress_start(&p, "nonlinear", total); cli_progress(&p, done);
 * cli_progress_end(&p). */
typedef struct cli_progress_bar {
  int active;
  double total, t0, last;
  char label[32];
} cli_progress_bar;
void cli_progress_start(cli_progress_bar *p, const char *label, double total);
void cli_progress(cli_progress_bar *p, double done);
void cli_progress_end(cli_progress_bar *p);

/* Set up BLAS threads at start (one; the cores kept for big models). */
int cli_blas_init(void);

int cmd_run(int argc, char **argv);
int cmd_show(int argc, char **argv);
int cmd_frf(int argc, char **argv);
int cmd_rvt(int argc, char **argv);
int cmd_plot(int argc, char **argv);
int cmd_gallery(int argc, char **argv);
int cmd_element(int argc, char **argv);
int cmd_spectrum(int argc, char **argv);
int cmd_design(int argc, char **argv);
int cmd_suite(int argc, char **argv);
int cmd_compare(int argc, char **argv);

#endif
