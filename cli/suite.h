/* suite.h - `mhf suite`: the pieces of the command shared by its files
 * (suite.c: the command, workers, shards, resume; suite_io.c: run files,
 * the description of a suite, suite.csv, suite.json and the table;
 * suite_mpi.c: the MPI module; plot_suite.c: the pictures). */
#ifndef MHF_CLI_SUITE_H
#define MHF_CLI_SUITE_H

#include <stddef.h>
#include <stdint.h>
#include <stdio.h>

#include "mhf/error.h"
#include "mhf/suite.h"

/* One run's result: what a run file holds and the outputs need. */
typedef struct suite_run {
  int done;       /* computed or loaded */
  int ok;         /* status ok (else an error row) */
  int reused;     /* loaded by --resume: its file is already there */
  uint64_t hash;  /* of its inputs (mhf_suite_run_hash) */
  char *error;    /* the error's one line (owned; error rows) */
  char *warnings; /* '\n'-separated (owned; NULL when none) */
  double *v;      /* 2 nv: the peaks, then the RMS values (owned; ok rows) */
} suite_run;

/* What the outputs need to know of a suite: enough to write suite.csv and
 * suite.json from the run files alone (`mhf suite merge`). */
typedef struct suite_meta {
  char suite[MHF_SUITE_NAME_MAX];
  char casename[256];
  char unit[3][MHF_UNIT_MAX]; /* force, length, time */
  size_t n, nd;
  char (*dampers)[MHF_NAME_MAX];
  size_t nm;
  mhf_suite_method methods[MHF_SUITE_NMETHODS];
  size_t ni;
  double *intens;
  size_t nr;
  char (*records)[MHF_SUITE_NAME_MAX];
  int drifts, baseline;
  double gravity, rmr;
  uint64_t hash;        /* of the suite file, the cases and the options: shards must agree */
  int shard_i, shard_n; /* a shard's share (0 0: the whole suite) */
  mhf_suite_layout lay;
} suite_meta;

/* runs: run index of (record r, intensity i, method k) */
static inline size_t suite_index(const suite_meta *m, size_t r, size_t i, size_t k) {
  return (r * m->ni + i) * m->nm + k;
}
static inline size_t suite_nruns(const suite_meta *m) {
  return m->nr * m->ni * m->nm;
}

void suite_meta_free(suite_meta *m);
void suite_run_free(suite_run *r);

/* DIR/runs/<record>@<intensity>/ into buf */
void suite_run_dir(const char *dir, const suite_meta *m, size_t r, size_t i, char *buf, size_t len);
/* Write one run's file (atomically). 0 or an error. */
int suite_run_write(const char *dir, const suite_meta *m, size_t idx, const suite_run *run,
                    mhf_error *err);
/* A run file's text to fp, and back (text is modified). */
void suite_run_format(FILE *fp, const suite_meta *m, const suite_run *run);
int suite_run_parse(char *text, const suite_meta *m, suite_run *run);
/* Load one run's file into run: 0, or -1 when absent or unreadable. */
int suite_run_load(const char *dir, const suite_meta *m, size_t idx, suite_run *run);

/* DIR/runs/suite.meta */
int suite_meta_write(const char *dir, const suite_meta *m, mhf_error *err);
/* 0, -1 absent, -2 malformed (err filled) */
int suite_meta_read(const char *dir, suite_meta *m, mhf_error *err);

/* suite.csv and suite.json into dir (temporary files, renamed together). */
int suite_write_outputs(const char *dir, const suite_meta *m, const suite_run *runs,
                        mhf_error *err);
/* The summary table on stdout. */
void suite_print_table(const suite_meta *m, const suite_run *runs);

/* The pictures of a suite folder (plot_suite.c): 0 or an exit code. */
int suite_plot_dir(const char *dir);

#endif

/* ---- MPI: the calls `mhf suite` makes, in a module (suite_mpi.c) loaded
 * only under mpirun, so that no other command pays MPI's start-up ---- */
typedef struct suite_mpi_api {
  /* MPI_Init_thread (MPI_THREAD_SERIALIZED); 0 on success */
  int (*init)(int *rank, int *size);
  /* MPI_Bcast of one int from rank 0 */
  int (*bcast_int)(int *v);
  int (*send)(int dest, int tag, const void *buf, size_t len);
  /* receive from src (-1: any) with tag (-1: any): 1 with *buf (malloc'd,
   * NUL-terminated) when a message came, 0 when none was waiting and wait
   * is 0, -1 on failure */
  int (*recv)(int src, int tag, int wait, int *from, int *tag_out, char **buf, size_t *len);
  void (*finalize)(void);
} suite_mpi_api;
#define SUITE_MPI_SYMBOL "mhf_suite_mpi_api"
