/* plot_run.c - the pictures of a result folder: time histories (linear
 * and nonlinear overlaid), hysteresis loops, frequency responses, element
 * loops and the prior-peak operator, and the dispatch to the pictures of
 * suite and rvt folders. `mhf plot` redraws them; --plot on run, frf and
 * element calls the same code. Draws through plot.c. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "plot.h"
#include "suite.h"
#include "tool.h"

/* ---- pictures of a folder ---- */

static int exists(const char *path) {
  struct stat st;
  return stat(path, &st) == 0;
}

typedef struct units {
  char force[40], length[40], time[40];
} units;

static void json_str_field(const char *text, const char *key, char *out, size_t len) {
  char pat[64];
  snprintf(pat, sizeof pat, "\"%s\": \"", key);
  const char *p = strstr(text, pat);
  if (!p)
    return;
  p += strlen(pat);
  size_t i = 0;
  while (p[i] && p[i] != '"' && i + 1 < len) {
    out[i] = p[i];
    i++;
  }
  out[i] = '\0';
}

static void read_units(const char *dir, units *u) {
  snprintf(u->force, sizeof u->force, "force");
  snprintf(u->length, sizeof u->length, "length");
  snprintf(u->time, sizeof u->time, "s");
  char path[4200];
  snprintf(path, sizeof path, "%s/summary.json", dir);
  char *text = NULL;
  size_t len = 0;
  if (mhf__read_file(path, 1 << 26, &text, &len, NULL))
    return;
  const char *un = strstr(text, "\"units\"");
  if (un) {
    json_str_field(un, "force", u->force, sizeof u->force);
    json_str_field(un, "length", u->length, sizeof u->length);
    json_str_field(un, "time", u->time, sizeof u->time);
  }
  free(text);
}

static void col_label(const char *col, const units *u, char *out, size_t len) {
  if (col[0] == 'y')
    snprintf(out, len, "displacement %s (%s)", col, u->length);
  else if (col[0] == 'a')
    snprintf(out, len, "absolute acceleration %s (%s/%s^2)", col, u->length, u->time);
  else if (col[0] == 'd')
    snprintf(out, len, "deformation %s (%s)", col + 2, u->length);
  else if (col[0] == 'f')
    snprintf(out, len, "force %s (%s)", col + 2, u->force);
  else
    snprintf(out, len, "%s", col);
}

static int plot_histories(const char *dir, const char *outputs, const units *u) {
  char lp[4200], np[4200];
  snprintf(lp, sizeof lp, "%s/linear.csv", dir);
  snprintf(np, sizeof np, "%s/nonlinear.csv", dir);
  plot_csv *lin = exists(lp) ? plot_csv_read(lp) : NULL;
  plot_csv *nl = exists(np) ? plot_csv_read(np) : NULL;
  if (!lin && !nl)
    return 0;
  const plot_csv *any = nl ? nl : lin;
  /* default outputs: the top DOF's displacement and the first damper's force */
  char deflist[256] = "";
  if (!outputs || !*outputs) {
    int ny = 0;
    const char *fd = NULL;
    for (size_t c = 0; c < any->ncol; c++) {
      const char *nm = any->names[c];
      if (nm[0] == 'y')
        ny++;
      if (!fd && strncmp(nm, "f_", 2) == 0)
        fd = nm;
    }
    snprintf(deflist, sizeof deflist, "y%d%s%s", ny, fd ? "," : "", fd ? fd : "");
    outputs = deflist;
  }
  int rc = 0;
  char list[1024];
  snprintf(list, sizeof list, "%s", outputs);
  char *save = NULL;
  for (char *col = strtok_r(list, ",", &save); col; col = strtok_r(NULL, ",", &save)) {
    plot_series s[2];
    size_t ns = 0;
    const double *tl = lin ? plot_csv_col(lin, "t") : NULL,
                 *yl = lin ? plot_csv_col(lin, col) : NULL;
    const double *tn = nl ? plot_csv_col(nl, "t") : NULL, *yn = nl ? plot_csv_col(nl, col) : NULL;
    if (tl && yl)
      s[ns++] = (plot_series){tl, yl, lin->nrow, "linear (equivalent)", 2, PLOT_LINE};
    if (tn && yn)
      s[ns++] =
          (plot_series){tn, yn, nl->nrow, "nonlinear", 3, nl && lin ? PLOT_DASHED : PLOT_LINE};
    if (!ns) {
      fprintf(stderr, "mhf: plot: no column '%s' in %s\n", col, dir);
      rc = 2;
      continue;
    }
    char yl_txt[160], title[200], base[4300];
    col_label(col, u, yl_txt, sizeof yl_txt);
    snprintf(title, sizeof title, "%s", yl_txt);
    char tlab[64];
    snprintf(tlab, sizeof tlab, "time (%s)", u->time);
    plot_chart c = {title, tlab, yl_txt, 0, 0, 0};
    snprintf(base, sizeof base, "%s/history_%s", dir, col);
    if (plot_chart_write(base, &c, s, ns))
      rc = 1;
  }
  /* hysteresis loops, force against deformation, per damper (first 12) */
  int loops = 0;
  for (size_t c = 0; c < any->ncol && loops < 12; c++) {
    const char *nm = any->names[c];
    if (strncmp(nm, "d_", 2) != 0)
      continue;
    char fcol[128];
    snprintf(fcol, sizeof fcol, "f_%s", nm + 2);
    plot_series s[2];
    size_t ns = 0;
    if (lin && plot_csv_col(lin, nm) && plot_csv_col(lin, fcol))
      s[ns++] = (plot_series){plot_csv_col(lin, nm),
                              plot_csv_col(lin, fcol),
                              lin->nrow,
                              "linear (equivalent)",
                              2,
                              PLOT_LINE};
    if (nl && plot_csv_col(nl, nm) && plot_csv_col(nl, fcol))
      s[ns++] = (plot_series){
          plot_csv_col(nl, nm), plot_csv_col(nl, fcol), nl->nrow, "nonlinear", 3, PLOT_LINE};
    if (!ns)
      continue;
    char xl[120], yl_txt[120], title[160], base[4300];
    snprintf(xl, sizeof xl, "deformation (%s)", u->length);
    snprintf(yl_txt, sizeof yl_txt, "force (%s)", u->force);
    snprintf(title, sizeof title, "hysteresis loop of damper %s", nm + 2);
    plot_chart ch = {title, xl, yl_txt, 0, 0, 1};
    snprintf(base, sizeof base, "%s/loop_%s", dir, nm + 2);
    if (plot_chart_write(base, &ch, s, ns))
      rc = 1;
    loops++;
  }
  plot_csv_free(lin);
  plot_csv_free(nl);
  return rc;
}

static int plot_frf(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/frf.csv", dir);
  if (!exists(path))
    return 0;
  plot_csv *t = plot_csv_read(path);
  if (!t)
    return 1;
  const double *f = plot_csv_col(t, "f_hz");
  plot_series s[32];
  size_t ns = 0;
  int k = 0;
  char labels[32][48];
  for (size_t c = 0; c < t->ncol && ns < 30; c++) {
    const char *nm = t->names[c];
    const double *v = t->data + c * t->nrow;
    if (strncmp(nm, "abs_y", 5) == 0) {
      snprintf(labels[ns], sizeof labels[ns], "%s linear", nm + 4);
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], plot_series_color(k++), PLOT_LINE};
      ns++;
    }
  }
  k = 0;
  for (size_t c = 0; c < t->ncol && ns < 30; c++) {
    const char *nm = t->names[c];
    const double *v = t->data + c * t->nrow;
    if (strncmp(nm, "nl_abs_y", 8) == 0) {
      snprintf(labels[ns], sizeof labels[ns], "%s nonlinear (stepped)", nm + 7);
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], plot_series_color(k++), PLOT_POINTS};
      ns++;
    } else if (strcmp(nm, "exact_abs_y1") == 0) {
      snprintf(labels[ns], sizeof labels[ns], "y1 exact (MODEL.md 4)");
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], 1, PLOT_CROSSES};
      ns++;
    }
  }
  int logx = f && t->nrow > 2 && f[0] > 0 && f[t->nrow - 1] / f[0] > 50;
  plot_chart ch = {"frequency response: relative displacement per unit ground acceleration",
                   "frequency (Hz)",
                   "|Y / A_g| (s^2)",
                   logx,
                   1,
                   0};
  snprintf(path, sizeof path, "%s/frf", dir);
  int rc = plot_chart_write(path, &ch, s, ns) ? 1 : 0;
  plot_csv_free(t);
  return rc;
}

static int plot_element(const char *dir) {
  char path[4200];
  snprintf(path, sizeof path, "%s/element.csv", dir);
  if (!exists(path))
    return 0;
  plot_csv *t = plot_csv_read(path);
  if (!t)
    return 1;
  const double *tt = plot_csv_col(t, "t"), *d = plot_csv_col(t, "delta"), *P = plot_csv_col(t, "P"),
               *N = plot_csv_col(t, "N"), *f = plot_csv_col(t, "f");
  int rc = 0;
  if (d && f) {
    plot_series s = {d, f, t->nrow, NULL, 2, PLOT_LINE};
    plot_chart ch = {"element: force against deformation", "deformation delta", "force f", 0, 0, 0};
    snprintf(path, sizeof path, "%s/element_loop", dir);
    rc |= plot_chart_write(path, &ch, &s, 1) ? 1 : 0;
  }
  if (tt && d && P) {
    plot_series s[2] = {{tt, d, t->nrow, "delta(t)", 2, PLOT_LINE},
                        {tt, P, t->nrow, "P[delta](t): prior local peak (E4)", 3, PLOT_LINE}};
    plot_chart ch = {"the prior-local-peak operator", "time (s)", "deformation", 0, 0, 0};
    snprintf(path, sizeof path, "%s/element_peak", dir);
    rc |= plot_chart_write(path, &ch, s, 2) ? 1 : 0;
  }
  if (tt && f && N) {
    plot_series s[2] = {{tt, f, t->nrow, "force f", 2, PLOT_LINE},
                        {tt, N, t->nrow, "contact force N", 3, PLOT_DASHED}};
    plot_chart ch = {"element: force and contact force", "time (s)", "force", 0, 0, 0};
    snprintf(path, sizeof path, "%s/element_force", dir);
    rc |= plot_chart_write(path, &ch, s, 2) ? 1 : 0;
  }
  plot_csv_free(t);
  return rc;
}

int plot_dir(const char *dir, const char *outputs) {
  units u;
  read_units(dir, &u);
  int rc = plot_histories(dir, outputs, &u);
  rc |= plot_frf(dir);
  rc |= plot_element(dir);
  rc |= suite_plot_dir(dir);
  rc |= plot_rvt_dir(dir);
  return rc;
}

int cli_plot_dir(const char *dir) {
  return plot_dir(dir, NULL) ? 1 : 0;
}

int plot_frf_compare(const char *const *dirs, size_t ndirs, const char *out_base) {
  plot_series s[64];
  plot_csv *tabs[32];
  char labels[64][160];
  size_t ns = 0, nt = 0;
  for (size_t i = 0; i < ndirs && nt < 32; i++) {
    char path[4200];
    snprintf(path, sizeof path, "%s/frf.csv", dirs[i]);
    plot_csv *t = plot_csv_read(path);
    if (!t) {
      fprintf(stderr, "mhf: plot: cannot read %s\n", path);
      continue;
    }
    tabs[nt++] = t;
    const char *f = NULL;
    (void)f;
    const double *fz = plot_csv_col(t, "f_hz");
    /* the top DOF */
    int ny = 0;
    for (size_t c = 0; c < t->ncol; c++)
      if (strncmp(t->names[c], "abs_y", 5) == 0)
        ny++;
    char col[32], nlcol[40];
    snprintf(col, sizeof col, "abs_y%d", ny);
    snprintf(nlcol, sizeof nlcol, "nl_abs_y%d", ny);
    const char *b = strrchr(dirs[i], '/');
    b = b && b[1] ? b + 1 : dirs[i];
    if (fz && plot_csv_col(t, col) && ns < 62) {
      snprintf(labels[ns], sizeof labels[ns], "%s: y%d linear", b, ny);
      s[ns] = (plot_series){fz,         plot_csv_col(t, col),      t->nrow,
                            labels[ns], plot_series_color((int)i), PLOT_LINE};
      ns++;
    }
    if (fz && plot_csv_col(t, nlcol) && ns < 62) {
      snprintf(labels[ns], sizeof labels[ns], "%s: nonlinear", b);
      s[ns] = (plot_series){fz,         plot_csv_col(t, nlcol),    t->nrow,
                            labels[ns], plot_series_color((int)i), PLOT_POINTS};
      ns++;
    }
  }
  int rc = 0;
  if (ns) {
    plot_chart ch = {
        "frequency response of the top DOF", "frequency (Hz)", "|Y / A_g| (s^2)", 0, 1, 0};
    rc = plot_chart_write(out_base, &ch, s, ns) ? 1 : 0;
  } else
    rc = 2;
  for (size_t i = 0; i < nt; i++)
    plot_csv_free(tabs[i]);
  return rc;
}
