/* plot.c - pictures with PLplot (cairo: PNG and SVG) from the CSV files the
 * commands write: time histories (linear and nonlinear overlaid),
 * hysteresis loops, frequency responses, element loops and the prior-peak
 * operator. `mhf plot` redraws them; --plot on run, frf and element calls
 * the same code. */
#include "plot.h"

#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "util.h"

/* white, black, then a colour-blind-friendly set */
static const int palette[][3] = {{255, 255, 255}, {0, 0, 0},       {31, 119, 180}, {214, 39, 40},
                                 {44, 160, 44},   {255, 127, 14},  {148, 103, 189}, {127, 127, 127},
                                 {140, 86, 75},   {227, 119, 194}, {23, 190, 207}};
#define NPAL ((int)(sizeof palette / sizeof *palette))

static int series_color(int k) {
  return 2 + (k % (NPAL - 2));
}

/* finite (and, on log axes, positive) points, transformed for the axes */
static size_t clean(const plot_series *s, const plot_chart *c, PLFLT *x, PLFLT *y) {
  size_t m = 0;
  for (size_t i = 0; i < s->n; i++) {
    double a = s->x[i], b = s->y[i];
    if (!isfinite(a) || !isfinite(b))
      continue;
    if ((c->logx && a <= 0) || (c->logy && b <= 0))
      continue;
    x[m] = c->logx ? log10(a) : a;
    y[m] = c->logy ? log10(b) : b;
    m++;
  }
  return m;
}

static int draw(const char *dev, const char *file, const plot_chart *c, const plot_series *s,
                size_t ns) {
  size_t nmax = 1;
  for (size_t k = 0; k < ns; k++)
    if (s[k].n > nmax)
      nmax = s[k].n;
  PLFLT *x = malloc(nmax * sizeof(PLFLT)), *y = malloc(nmax * sizeof(PLFLT));
  if (!x || !y) {
    free(x);
    free(y);
    return -1;
  }
  double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (size_t k = 0; k < ns; k++) {
    size_t m = clean(&s[k], c, x, y);
    for (size_t i = 0; i < m; i++) {
      x0 = fmin(x0, x[i]);
      x1 = fmax(x1, x[i]);
      y0 = fmin(y0, y[i]);
      y1 = fmax(y1, y[i]);
    }
  }
  if (!(x1 >= x0) || !(y1 >= y0)) {
    free(x);
    free(y);
    fprintf(stderr, "mhf: %s: nothing to draw\n", file);
    return -1;
  }
  if (x1 == x0) {
    x0 -= 0.5;
    x1 += 0.5;
  }
  if (y1 == y0) {
    y0 -= fabs(y0) > 0 ? 0.1 * fabs(y0) : 0.5;
    y1 += fabs(y1) > 0 ? 0.1 * fabs(y1) : 0.5;
  }
  double pad = 0.05 * (y1 - y0);
  y0 -= pad;
  y1 += c->logy ? pad : 2.5 * pad; /* room for the legend */
  plsdev(dev);
  plsfnam(file);
  plspage(0, 0, 1000, 600, 0, 0);
  for (int i = 0; i < NPAL; i++)
    plscol0(i, palette[i][0], palette[i][1], palette[i][2]);
  plinit();
  pladv(0);
  plvpor(0.10, 0.96, 0.12, 0.90);
  plwind(x0, x1, y0, y1);
  plcol0(1);
  plwidth(1.0);
  pllsty(1);
  plschr(0, 1.1);
  plbox(c->logx ? "bcnstl" : "bcnst", 0, 0, c->logy ? "bcnstvl" : "bcnstv", 0, 0);
  pllab(c->xlabel ? c->xlabel : "", c->ylabel ? c->ylabel : "", c->title ? c->title : "");
  PLINT opts[16], lcol[16], lsty[16], scol[16], snum[16], tcol[16];
  PLFLT lw[16], ss[16];
  const char *text[16], *sym[16];
  int nl = 0;
  for (size_t k = 0; k < ns; k++) {
    size_t m = clean(&s[k], c, x, y);
    int col = s[k].color > 1 ? s[k].color : series_color((int)k);
    plcol0(col);
    int pts = s[k].style == PLOT_POINTS || s[k].style == PLOT_CROSSES;
    const char *glyph = s[k].style == PLOT_CROSSES ? "\xc3\x97" : "\xe2\x97\x8f"; /* × ● */
    if (pts) {
      plschr(0, s[k].style == PLOT_CROSSES ? 1.5 : 0.9);
      if (m)
        plstring((PLINT)m, x, y, glyph);
      plschr(0, 1.1);
    } else {
      pllsty(s[k].style == PLOT_DASHED ? 2 : 1);
      plwidth(s[k].style == PLOT_DASHED ? 1.6 : 1.8);
      if (m > 1)
        plline((PLINT)m, x, y);
      pllsty(1);
    }
    if (s[k].label && nl < 16) {
      opts[nl] = pts ? PL_LEGEND_SYMBOL : PL_LEGEND_LINE;
      lcol[nl] = scol[nl] = col;
      tcol[nl] = 1;
      lsty[nl] = s[k].style == PLOT_DASHED ? 2 : 1;
      lw[nl] = 1.8;
      ss[nl] = s[k].style == PLOT_CROSSES ? 1.5 : 0.9;
      snum[nl] = 1;
      sym[nl] = glyph;
      text[nl] = s[k].label;
      nl++;
    }
  }
  if (nl > 0) {
    PLFLT lw_out, lh_out;
    plwidth(1.0);
    pllegend(&lw_out, &lh_out, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_INSIDE | PL_POSITION_TOP | (c->legend_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT),
             0.01, 0.01, 0.06, 0, 1, 1, 0, 0, nl, opts, 0.8, 0.9, 1.6, 0.0, tcol, text, NULL,
             NULL, NULL, NULL, lcol, lsty, lw, scol, ss, snum, sym);
  }
  plend1();
  free(x);
  free(y);
  return 0;
}

int plot_chart_write(const char *base, const plot_chart *c, const plot_series *s, size_t ns) {
  char file[4200];
  snprintf(file, sizeof file, "%s.png", base);
  if (draw("pngcairo", file, c, s, ns))
    return -1;
  snprintf(file, sizeof file, "%s.svg", base);
  return draw("svgcairo", file, c, s, ns);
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
    const double *tl = lin ? plot_csv_col(lin, "t") : NULL, *yl = lin ? plot_csv_col(lin, col) : NULL;
    const double *tn = nl ? plot_csv_col(nl, "t") : NULL, *yn = nl ? plot_csv_col(nl, col) : NULL;
    if (tl && yl)
      s[ns++] = (plot_series){tl, yl, lin->nrow, "linear (equivalent)", 2, PLOT_LINE};
    if (tn && yn)
      s[ns++] = (plot_series){tn, yn, nl->nrow, "nonlinear", 3, nl && lin ? PLOT_DASHED : PLOT_LINE};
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
      s[ns++] = (plot_series){plot_csv_col(lin, nm), plot_csv_col(lin, fcol), lin->nrow,
                              "linear (equivalent)", 2, PLOT_LINE};
    if (nl && plot_csv_col(nl, nm) && plot_csv_col(nl, fcol))
      s[ns++] = (plot_series){plot_csv_col(nl, nm), plot_csv_col(nl, fcol), nl->nrow, "nonlinear",
                              3, PLOT_LINE};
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
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], series_color(k++), PLOT_LINE};
      ns++;
    }
  }
  k = 0;
  for (size_t c = 0; c < t->ncol && ns < 30; c++) {
    const char *nm = t->names[c];
    const double *v = t->data + c * t->nrow;
    if (strncmp(nm, "nl_abs_y", 8) == 0) {
      snprintf(labels[ns], sizeof labels[ns], "%s nonlinear (stepped)", nm + 7);
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], series_color(k++), PLOT_POINTS};
      ns++;
    } else if (strcmp(nm, "exact_abs_y1") == 0) {
      snprintf(labels[ns], sizeof labels[ns], "y1 exact (MODEL.md 4)");
      s[ns] = (plot_series){f, v, t->nrow, labels[ns], 1, PLOT_CROSSES};
      ns++;
    }
  }
  int logx = f && t->nrow > 2 && f[0] > 0 && f[t->nrow - 1] / f[0] > 50;
  plot_chart ch = {"frequency response: relative displacement per unit ground acceleration",
                   "frequency (Hz)", "|Y / A_g| (s^2)", logx, 1, 0};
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
  const double *tt = plot_csv_col(t, "t"), *d = plot_csv_col(t, "delta"),
               *P = plot_csv_col(t, "P"), *N = plot_csv_col(t, "N"), *f = plot_csv_col(t, "f");
  int rc = 0;
  if (d && f) {
    plot_series s = {d, f, t->nrow, NULL, 2, PLOT_LINE};
    plot_chart ch = {"element: force against deformation", "deformation delta", "force f", 0, 0,
                     0};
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
      s[ns] = (plot_series){fz, plot_csv_col(t, col), t->nrow, labels[ns], series_color((int)i),
                            PLOT_LINE};
      ns++;
    }
    if (fz && plot_csv_col(t, nlcol) && ns < 62) {
      snprintf(labels[ns], sizeof labels[ns], "%s: nonlinear", b);
      s[ns] = (plot_series){fz, plot_csv_col(t, nlcol), t->nrow, labels[ns], series_color((int)i),
                            PLOT_POINTS};
      ns++;
    }
  }
  int rc = 0;
  if (ns) {
    plot_chart ch = {"frequency response of the top DOF", "frequency (Hz)", "|Y / A_g| (s^2)", 0,
                     1, 0};
    rc = plot_chart_write(out_base, &ch, s, ns) ? 1 : 0;
  } else
    rc = 2;
  for (size_t i = 0; i < nt; i++)
    plot_csv_free(tabs[i]);
  return rc;
}
