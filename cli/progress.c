/* cli_progress.c - a progress bar with an ETA on stderr, only on a terminal. */
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

void cli_progress_start(cli_progress_bar *p, const char *label, double total) {
  memset(p, 0, sizeof *p);
  p->active = isatty(STDERR_FILENO) && total > 0;
  p->total = total;
  p->t0 = now();
  snprintf(p->label, sizeof p->label, "%s", label);
}

void cli_progress(cli_progress_bar *p, double done) {
  if (!p->active)
    return;
  double t = now();
  if (t - p->last < 0.1 && done < p->total)
    return;
  p->last = t;
  double frac = done / p->total;
  if (frac > 1)
    frac = 1;
  int width = 30, fill = (int)(frac * width);
  char bar[64];
  for (int i = 0; i < width; i++)
    bar[i] = i < fill ? '#' : '.';
  bar[width] = '\0';
  double el = t - p->t0, eta = frac > 0 ? el * (1 - frac) / frac : 0;
  fprintf(stderr, "\r%-10s [%s] %3.0f%%  ETA %4.0f s ", p->label, bar, 100 * frac, eta);
  fflush(stderr);
}

void cli_progress_end(cli_progress_bar *p) {
  if (!p->active)
    return;
  fprintf(stderr, "\r%*s\r", 70, "");
  fflush(stderr);
  p->active = 0;
}
