/* plot.h - pictures for the CLI (PLplot, cairo: PNG and SVG).
 *
 * A chart is a set of series drawn into one frame: white background,
 * labelled axes, a legend. plot_chart_write draws it twice, base.png and
 * base.svg. The CSV reader loads the files the commands write. CLI-only:
 * the library does not depend on PLplot. */
#ifndef MHF_PLOT_H
#define MHF_PLOT_H

#include <stddef.h>

typedef enum plot_style { PLOT_LINE = 0, PLOT_POINTS, PLOT_DASHED, PLOT_CROSSES } plot_style;

/* series colours: palette indices 2 .. 2 + PLOT_NCOLORS - 1 (0 and 1 are
 * the background and the axes) */
#define PLOT_NCOLORS 9
static inline int plot_series_color(int k) {
  return 2 + k % PLOT_NCOLORS;
}

typedef struct plot_series {
  const double *x, *y;
  size_t n;
  const char *label; /* NULL: not in the legend */
  int color;         /* palette index 0..7 */
  plot_style style;
} plot_series;

typedef struct plot_chart {
  const char *title, *xlabel, *ylabel;
  int logx, logy;
  int legend_left; /* legend in the upper left instead of the upper right */
} plot_chart;

/* 0 on success, -1 (message on stderr) when the picture cannot be made. */
int plot_chart_write(const char *base, const plot_chart *c, const plot_series *s, size_t ns);

/* A CSV with a header row; empty fields read as NaN. */
typedef struct plot_csv {
  size_t ncol, nrow;
  char **names;
  double *data; /* column-major: column c at data + c * nrow */
} plot_csv;

plot_csv *plot_csv_read(const char *path);
void plot_csv_free(plot_csv *t);
/* column by header name, NULL if absent */
const double *plot_csv_col(const plot_csv *t, const char *name);

/* Draw the pictures of a run, frf or element folder; outputs (may be NULL)
 * is a comma-separated list of history columns (y6,f_s1a,...). */
int plot_dir(const char *dir, const char *outputs);

/* The pictures of an `mhf rvt` folder (rvt.csv, rvt_check.csv): plot_rvt.c. */
int plot_rvt_dir(const char *dir);

/* One FRF chart comparing the frf.csv of several folders. */
int plot_frf_compare(const char *const *dirs, size_t ndirs, const char *out_base);

#endif
