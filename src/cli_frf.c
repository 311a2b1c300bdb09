/* cli_frf.c - `mhf frf`: frequency-response curves of the equivalent linear
 * system (E10): relative displacement per unit ground acceleration. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/linear.h"
#include "util.h"

static const char *frf_help =
    "usage: mhf frf CASE [-o DIR] [--fmin HZ] [--fmax HZ] [--points N] [--log]\n"
    "\n"
    "Frequency response of the equivalent linear system (E10) to ground\n"
    "acceleration along the case's influence vector: DIR/frf.csv with columns\n"
    "f_hz, abs_y<k>, arg_y<k> for each DOF (relative displacement per unit ground\n"
    "acceleration, phase in radians), abs_d_<name> per damper.\n"
    "\n"
    "  -o, --output DIR  output folder (default out/<case file stem>)\n"
    "  --fmin HZ         lowest frequency (default 0, or f1/20 with --log)\n"
    "  --fmax HZ         highest frequency (default 2 x the highest natural frequency)\n"
    "  --points N        number of frequencies (default 1000)\n"
    "  --log             logarithmic spacing\n"
    "  --records DIR     a folder to look for records in (repeatable)\n";

static int parse_num(const char *opt, const char *s, double *v) {
  size_t used = 0;
  if (!s || mhf__parse_double(s, v, &used) != 0 || s[used] != '\0' || !isfinite(*v))
    return cli_usage_error("frf: %s needs a number, not '%s'", opt, s ? s : "");
  return 0;
}

int cmd_frf(int argc, char **argv) {
  cli_common c;
  memset(&c, 0, sizeof c);
  double flo = NAN, fhi = NAN, pts = 1000;
  int logsp = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(frf_help, stdout);
      return 0;
    } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
      if (++i >= argc)
        return cli_usage_error("frf: %s needs a folder", a);
      c.out_dir = argv[i];
    } else if (strcmp(a, "--fmin") == 0) {
      if (parse_num(a, ++i < argc ? argv[i] : NULL, &flo))
        return 2;
    } else if (strcmp(a, "--fmax") == 0) {
      if (parse_num(a, ++i < argc ? argv[i] : NULL, &fhi))
        return 2;
    } else if (strcmp(a, "--points") == 0) {
      if (parse_num(a, ++i < argc ? argv[i] : NULL, &pts))
        return 2;
      if (pts < 1 || pts > 1e7 || pts != floor(pts))
        return cli_usage_error("frf: --points must be a whole number from 1 to 10000000");
    } else if (strcmp(a, "--log") == 0)
      logsp = 1;
    else if (strcmp(a, "--records") == 0) {
      if (++i >= argc)
        return cli_usage_error("frf: --records needs a folder");
      if (c.nrecord_dirs < CLI_MAX_DIRS)
        c.record_dirs[c.nrecord_dirs++] = argv[i];
    } else if (a[0] == '-' && a[1] != '\0')
      return cli_usage_error("frf: unknown option '%s' (mhf frf --help)", a);
    else if (!c.case_path)
      c.case_path = a;
    else
      return cli_usage_error("frf: one case file at a time ('%s' is extra)", a);
  }
  if (!c.case_path)
    return cli_usage_error("frf: which case? (mhf frf CASE)");
  mhf_case *cs = NULL;
  int code = cli_read_case(&c, &cs);
  if (code) {
    free(c.env_dirs);
    return code;
  }
  char outbuf[4096];
  if (!c.out_dir) {
    cli_default_out(c.case_path, outbuf, sizeof outbuf);
    c.out_dir = outbuf;
  }
  mhf_error err;
  mhf_error_clear(&err);
  const mhf_model *m = cs->model;
  size_t n = m->n, nd = m->nd;
  mhf_linear *L = mhf_linear_create(m, cs->linearization, &err);
  double complex *Y = NULL;
  mhf__afile f;
  memset(&f, 0, sizeof f);
  if (!L) {
    if (err.code == MHF_EUNSUPPORTED) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      snprintf(msg, sizeof msg, "%s", err.message);
      mhf_error_set(&err, MHF_EUNSUPPORTED, cs->path, cs->line_dampers, 1, "%s", msg);
    }
    code = cli_fail(&err);
    goto done;
  }
  double f1 = INFINITY, fn = 0;
  for (size_t r = 0; r < n; r++) {
    double fr = L->modes->omega[r] / (2 * M_PI);
    if (fr > 0)
      f1 = fmin(f1, fr);
    fn = fmax(fn, fr);
  }
  if (!isfinite(f1))
    f1 = 1.0;
  if (isnan(fhi))
    fhi = fn > 0 ? 2 * fn : 10.0;
  if (isnan(flo))
    flo = logsp ? f1 / 20 : 0.0;
  if (flo < 0 || fhi <= flo || (logsp && flo <= 0)) {
    code = cli_usage_error("frf: need 0 %s fmin < fmax (got fmin %g, fmax %g)", logsp ? "<" : "<=",
                           flo, fhi);
    goto done;
  }
  Y = malloc(n * sizeof(double complex));
  if (!Y) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    code = cli_fail(&err);
    goto done;
  }
  if ((code = cli_make_dir(c.out_dir)))
    goto done;
  char path[4200];
  snprintf(path, sizeof path, "%s/frf.csv", c.out_dir);
  if (cli_is_input(cs, path)) {
    code = cli_usage_error("%s: refusing to overwrite an input file", path);
    goto done;
  }
  if (mhf__atomic_open(&f, path, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  fputs("f_hz", f.fp);
  for (size_t i = 0; i < n; i++)
    fprintf(f.fp, ",abs_y%zu,arg_y%zu", i + 1, i + 1);
  for (size_t j = 0; j < nd; j++)
    fprintf(f.fp, ",abs_d_%s", m->dampers[j].name);
  fputc('\n', f.fp);
  size_t np = (size_t)pts;
  for (size_t k = 0; k < np; k++) {
    double t = np > 1 ? (double)k / (double)(np - 1) : 0.0;
    double fr = logsp ? flo * pow(fhi / flo, t) : flo + (fhi - flo) * t;
    if (mhf_linear_ground(L, 2 * M_PI * fr, Y, &err)) {
      if (fr == 0) {
        char msg[MHF_ERROR_MESSAGE_MAX];
        snprintf(msg, sizeof msg, "%s", err.message);
        mhf_error_set(&err, MHF_EINPUT, cs->path, cs->line_stiffness, 1, "%s", msg);
      }
      code = cli_fail(&err);
      goto done;
    }
    fprintf(f.fp, "%.17g", fr);
    for (size_t i = 0; i < n; i++)
      fprintf(f.fp, ",%.17g,%.17g", cabs(Y[i]), carg(Y[i]));
    for (size_t j = 0; j < nd; j++) {
      double complex d = 0;
      for (size_t i = 0; i < n; i++)
        d += m->dampers[j].L[i] * Y[i];
      fprintf(f.fp, ",%.17g", cabs(d));
    }
    fputc('\n', f.fp);
  }
  if (mhf__atomic_commit(&f, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  printf("%s: frequency response at %zu frequencies, %.6g to %.6g Hz -> %s\n", cs->name, np, flo,
         fhi, path);
done:
  mhf__atomic_abort(&f);
  free(Y);
  mhf_linear_destroy(L);
  mhf_case_destroy(cs);
  free(c.env_dirs);
  return code;
}
