/* plot_plplot.c - the drawing of plot.h's charts with PLplot (cairo: PNG
 * and SVG), built as a module (mhf_plot.so) that the CLI loads only when it
 * draws: PLplot and the eleven libraries it brings took a fifth of the
 * start-up of every mhf command, pictures or not (plot.c loads it). */
#include <math.h>
#include <plplot.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "plot.h"

/* white, black, then a colour-blind-friendly set */
static const int palette[][3] = {{255, 255, 255}, {0, 0, 0},       {31, 119, 180},  {214, 39, 40},
                                 {44, 160, 44},   {255, 127, 14},  {148, 103, 189}, {127, 127, 127},
                                 {140, 86, 75},   {227, 119, 194}, {23, 190, 207}};
_Static_assert(sizeof palette / sizeof *palette == 2 + PLOT_NCOLORS, "plot.h's colour count");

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
  for (int i = 0; i < 2 + PLOT_NCOLORS; i++)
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
    int col = s[k].color > 1 ? s[k].color : plot_series_color((int)k);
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
             PL_POSITION_INSIDE | PL_POSITION_TOP |
                 (c->legend_left ? PL_POSITION_LEFT : PL_POSITION_RIGHT),
             0.01, 0.01, 0.06, 0, 1, 1, 0, 0, nl, opts, 0.8, 0.9, 1.6, 0.0, tcol, text, NULL, NULL,
             NULL, NULL, lcol, lsty, lw, scol, ss, snum, sym);
  }
  plend1();
  free(x);
  free(y);
  return 0;
}

/* the module's entry point (plot.c resolves it by this name) */
int mhf_plot_chart_write_plplot(const char *base, const plot_chart *c, const plot_series *s,
                                size_t ns);
int mhf_plot_chart_write_plplot(const char *base, const plot_chart *c, const plot_series *s,
                                size_t ns) {
  char file[4200];
  snprintf(file, sizeof file, "%s.png", base);
  if (draw("pngcairo", file, c, s, ns))
    return -1;
  snprintf(file, sizeof file, "%s.svg", base);
  return draw("svgcairo", file, c, s, ns);
}
