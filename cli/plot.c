/* plot.c - the drawing base of the CLI's pictures: the PLplot module
 * (plot_plplot.c, cairo: PNG and SVG), loaded on first use, and the reader
 * of the CSV files the commands write. The pictures of each kind of folder
 * are drawn by plot_run.c (run, frf, element, and the dispatch of every
 * kind), plot_suite.c and plot_rvt.c, on top of this file. */
#include "plot.h"

#include <dlfcn.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "tool.h"

/* ---- drawing: PLplot in a module loaded on first use ---- */

typedef int (*chart_fn)(const char *, const plot_chart *, const plot_series *, size_t);

/* The module next to the executable (build tree), else where install puts
 * it relative to the executable (MHF_PLOT_MODULE_REL: relocatable), else
 * the configured install path. */
static chart_fn load_module(void) {
  static chart_fn fn = NULL;
  static int tried = 0;
  if (tried)
    return fn;
  tried = 1;
  char exe[4096], dir[4096], path[3][8400];
  ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1);
  exe[len > 0 ? len : 0] = '\0';
  mhf__dirname(exe, dir, sizeof dir);
  snprintf(path[0], sizeof path[0], "%s/" MHF_PLOT_MODULE_NAME, dir);
  snprintf(path[1], sizeof path[1], "%s/" MHF_PLOT_MODULE_REL "/" MHF_PLOT_MODULE_NAME, dir);
  snprintf(path[2], sizeof path[2], "%s", MHF_PLOT_MODULE_INSTALLED);
  const char *why = "not found";
  for (int k = 0; k < 3; k++) {
    if (access(path[k], R_OK) != 0)
      continue;
    void *h = dlopen(path[k], RTLD_NOW | RTLD_LOCAL);
    if (!h) {
      why = dlerror();
      continue;
    }
    fn = (chart_fn)(uintptr_t)dlsym(h, "mhf_plot_chart_write_plplot");
    if (fn)
      return fn;
    why = "it has no mhf_plot_chart_write_plplot";
  }
  fprintf(stderr, "mhf: cannot load the plotting module %s (%s)\n", path[2], why);
  return NULL;
}

int plot_chart_write(const char *base, const plot_chart *c, const plot_series *s, size_t ns) {
  chart_fn fn = load_module();
  return fn ? fn(base, c, s, ns) : -1;
}

/* ---- CSV ---- */

void plot_csv_free(plot_csv *t) {
  if (!t)
    return;
  for (size_t c = 0; c < t->ncol; c++)
    free(t->names[c]);
  free(t->names);
  free(t->data);
  free(t);
}

plot_csv *plot_csv_read(const char *path) {
  char *text = NULL;
  size_t len = 0;
  if (mhf__read_file(path, (size_t)1 << 31, &text, &len, NULL))
    return NULL;
  plot_csv *t = calloc(1, sizeof *t);
  if (!t) {
    free(text);
    return NULL;
  }
  char *p = text, *eol = strchr(p, '\n');
  if (!eol)
    eol = p + strlen(p);
  size_t ncol = 1;
  for (char *q = p; q < eol; q++)
    ncol += *q == ',';
  size_t nrow = 0;
  for (char *q = eol; *q; q++)
    if (*q == '\n' && q[1] && q[1] != '\n')
      nrow++;
  t->ncol = ncol;
  t->names = calloc(ncol, sizeof(char *));
  t->data = malloc((ncol * (nrow ? nrow : 1)) * sizeof(double));
  if (!t->names || !t->data) {
    free(text);
    plot_csv_free(t);
    return NULL;
  }
  char *q = p;
  for (size_t c = 0; c < ncol; c++) {
    char *e = q;
    while (e < eol && *e != ',')
      e++;
    size_t l = (size_t)(e - q);
    if (l && q[l - 1] == '\r')
      l--;
    t->names[c] = malloc(l + 1);
    if (t->names[c]) {
      memcpy(t->names[c], q, l);
      t->names[c][l] = '\0';
    }
    q = e + 1;
  }
  size_t r = 0;
  q = *eol ? eol + 1 : eol;
  while (*q && r < nrow) {
    for (size_t c = 0; c < ncol; c++) {
      double v = NAN;
      size_t used = 0;
      if (*q != ',' && *q != '\n' && *q != '\r' && mhf__parse_double(q, &v, &used) == 0)
        q += used;
      else
        v = NAN;
      t->data[c * nrow + r] = v;
      while (*q && *q != ',' && *q != '\n')
        q++;
      if (*q == ',')
        q++;
    }
    while (*q && *q != '\n')
      q++;
    if (*q == '\n')
      q++;
    r++;
  }
  t->nrow = r;
  free(text);
  return t;
}

const double *plot_csv_col(const plot_csv *t, const char *name) {
  for (size_t c = 0; c < t->ncol; c++)
    if (t->names[c] && strcmp(t->names[c], name) == 0)
      return t->data + c * t->nrow;
  return NULL;
}
