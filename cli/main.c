/* main.c - the mhf command: dispatch, signals, the process's memory policy. */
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

#ifndef MHF_VERSION
#define MHF_VERSION "unknown"
#endif

static const char *usage_text =
    "usage: mhf COMMAND [options]\n"
    "\n"
    "Structures with modulated-homogeneous-friction (MHF) dampers: the\n"
    "equivalent linear estimate and the nonlinear time-stepper.\n"
    "\n"
    "commands:\n"
    "  run CASE    time responses (linear, nonlinear or both): summary.json, linear.csv,\n"
    "              nonlinear.csv and a peak table\n"
    "  show CASE   the model: natural periods, damping ratios, S, equivalent ratios, alpha\n"
    "  frf CASE    frequency-response curves, linear (and --nonlinear): frf.csv\n"
    "  rvt CASE    random vibration under the case's ground-motion PSD: rms and expected\n"
    "              peaks (rvt.json, rvt.csv), --check N by Monte Carlo on the stepper\n"
    "  element LAW one damper under a prescribed deformation (element.csv), or its\n"
    "              describing function (--describe)\n"
    "  suite SUITE a case under a suite of records and intensities: statistics, criteria\n"
    "              (suite.csv, suite.json); threads, MPI ranks or Slurm shards\n"
    "  compare RUN_DIR OTHER\n"
    "              a run against a history from another program (OpenSees, CSV):\n"
    "              comparison.json and a table\n"
    "  plot DIR    redraw the pictures of a result folder (PNG and SVG)\n"
    "  gallery     regenerate the gallery of the model's behaviour into one folder\n"
    "  spectrum SPEC  response spectra of the friction-damped oscillator (spectrum.csv)\n"
    "  design CASE    the gain factor that meets a target (design.json, design.yaml)\n"
    "\n"
    "options:\n"
    "  --help      this text (mhf COMMAND --help for a command's options)\n"
    "  --version   the version\n"
    "\n"
    "Exit status: 0 success, 2 bad input or usage, 1 a failure while computing.\n";

/* SIGINT, SIGTERM, SIGHUP: remove the temporary output files (outputs are
 * renamed into place only when complete, so nothing partial remains) and
 * exit 128 + the signal (130 for Ctrl-C). Async-signal-safe calls only. */
static void on_signal(int sig) {
  mhf__atomic_remove_all();
  static const char msg[] = "\nmhf: interrupted\n";
  ssize_t w = write(STDERR_FILENO, msg, sizeof msg - 1);
  (void)w;
  _exit(128 + sig);
}

/* A signal ignored on entry (a background job of a shell, nohup) stays
 * ignored, as the shell meant. */
static void catch_signals(void) {
  static const int sigs[] = {SIGINT, SIGTERM, SIGHUP};
  for (size_t k = 0; k < sizeof sigs / sizeof sigs[0]; k++) {
    struct sigaction old, sa;
    if (sigaction(sigs[k], NULL, &old) != 0 || old.sa_handler == SIG_IGN)
      continue;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(sigs[k], &sa, NULL);
  }
}

/* Memory policy of the process (the CLI's to set, not the library's).
 * Every fresh 4 kB page costs a fault when first touched, and on virtual
 * machines faults are dear: a six-storey linear run touches ~4 MB, a
 * thousand faults, a large share of its time (bench/README.md). So big
 * blocks stay on the heap (not one mmap each, faulted afresh every time),
 * freed memory is kept for reuse, and the first 32 MB of heap is offered to
 * transparent huge pages (one fault per 2 MB; a no-op where THP is off). */
#define HEAP_HUGE ((size_t)32 << 20)
static void tune_memory(void) {
  if (!mallopt(M_MMAP_THRESHOLD, 64 << 20) || !mallopt(M_TRIM_THRESHOLD, 256 << 20))
    return;
  char *p = malloc(HEAP_HUGE);
  if (!p)
    return;
  mhf__advise_huge(p, HEAP_HUGE);
  free(p); /* stays mapped (below the trim threshold) for what follows */
}

int main(int argc, char **argv) {
  tune_memory();
  cli_blas_init();
  catch_signals();
  if (argc < 2) {
    fputs(usage_text, stderr);
    return 2;
  }
  const char *cmd = argv[1];
  if (strcmp(cmd, "--help") == 0 || strcmp(cmd, "-h") == 0 || strcmp(cmd, "help") == 0) {
    fputs(usage_text, stdout);
    return 0;
  }
  if (strcmp(cmd, "--version") == 0 || strcmp(cmd, "-V") == 0) {
    printf("mhf %s\n", MHF_VERSION);
    return 0;
  }
  if (strcmp(cmd, "run") == 0)
    return cmd_run(argc - 1, argv + 1);
  if (strcmp(cmd, "show") == 0)
    return cmd_show(argc - 1, argv + 1);
  if (strcmp(cmd, "frf") == 0)
    return cmd_frf(argc - 1, argv + 1);
  if (strcmp(cmd, "rvt") == 0)
    return cmd_rvt(argc - 1, argv + 1);
  if (strcmp(cmd, "plot") == 0)
    return cmd_plot(argc - 1, argv + 1);
  if (strcmp(cmd, "gallery") == 0)
    return cmd_gallery(argc - 1, argv + 1);
  if (strcmp(cmd, "element") == 0)
    return cmd_element(argc - 1, argv + 1);
  if (strcmp(cmd, "spectrum") == 0)
    return cmd_spectrum(argc - 1, argv + 1);
  if (strcmp(cmd, "design") == 0)
    return cmd_design(argc - 1, argv + 1);
  if (strcmp(cmd, "suite") == 0)
    return cmd_suite(argc - 1, argv + 1);
  if (strcmp(cmd, "compare") == 0)
    return cmd_compare(argc - 1, argv + 1);
  return cli_usage_error("unknown command '%s' (mhf --help lists them)", cmd);
}
