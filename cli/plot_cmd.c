/* cli_plot.c - `mhf plot`: redraw the pictures of result folders. */
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "plot.h"

static const char *plot_help =
    "usage: mhf plot DIR [DIR...] [--outputs LIST] [-o BASE]\n"
    "\n"
    "Redraws, as PNG and SVG, the pictures of the CSV files in DIR:\n"
    "  linear.csv / nonlinear.csv  time histories (linear and nonlinear overlaid;\n"
    "                              default: top DOF displacement and the first\n"
    "                              damper's force) and hysteresis loops per damper\n"
    "  frf.csv                     frequency-response magnitude (linear lines,\n"
    "                              nonlinear and exact points)\n"
    "  element.csv                 force-deformation loop, the prior-peak operator,\n"
    "                              force and contact force\n"
    "With several folders holding frf.csv, also one chart comparing their top-DOF\n"
    "responses (BASE.png / BASE.svg, default DIR1/frf_compare).\n"
    "\n"
    "  --outputs LIST  history columns to draw, comma-separated (y3,a6,d_s1a,f_s1a)\n"
    "  -o BASE         file name (without extension) of the comparison chart\n";

int cmd_plot(int argc, char **argv) {
  const char *dirs[64];
  size_t nd = 0;
  const char *outputs = NULL, *base = NULL;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(plot_help, stdout);
      return 0;
    } else if (strcmp(a, "--outputs") == 0) {
      if (++i >= argc)
        return cli_usage_error("plot: --outputs needs a list (y6,f_s1a)");
      outputs = argv[i];
    } else if (strcmp(a, "-o") == 0) {
      if (++i >= argc)
        return cli_usage_error("plot: -o needs a file name");
      base = argv[i];
    } else if (a[0] == '-' && a[1] != '\0')
      return cli_usage_error("plot: unknown option '%s' (mhf plot --help)", a);
    else if (nd < 64)
      dirs[nd++] = a;
  }
  if (!nd)
    return cli_usage_error("plot: which folder? (mhf plot DIR)");
  int rc = 0;
  for (size_t k = 0; k < nd; k++) {
    int r = plot_dir(dirs[k], outputs);
    if (r)
      rc = r;
  }
  if (nd > 1) {
    char b[4200];
    snprintf(b, sizeof b, "%s/frf_compare", dirs[0]);
    int r = plot_frf_compare(dirs, nd, base ? base : b);
    if (r == 1)
      rc = 1;
  }
  return rc;
}
