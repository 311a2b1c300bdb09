/* plot.c - pictures with PLplot (cairo: PNG and SVG). */
#include "cli.h"

int cli_plot_dir(const char *dir) {
  (void)dir;
  return 0;
}
