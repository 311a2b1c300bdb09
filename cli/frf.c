/* cli_frf.c - `mhf frf`: frequency-response curves of the equivalent linear
 * system (E10): relative displacement per unit ground acceleration. */
#include <complex.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/freq_modal.h"
#include "mhf/linear.h"
#include "mhf/steady.h"
#include "tool.h"

static const char *frf_help =
    "usage: mhf frf CASE [-o DIR] [--fmin HZ] [--fmax HZ] [--points N] [--log]\n"
    "               [--solver auto|direct|modal] [--nonlinear [--amplitude A]] [--plot]\n"
    "\n"
    "Frequency response of the equivalent linear system (E10) to ground\n"
    "acceleration along the case's influence vector: DIR/frf.csv with columns\n"
    "f_hz, abs_y<k>, arg_y<k> for each DOF (relative displacement per unit ground\n"
    "acceleration, phase in radians in (-pi, pi]), abs_d_<name> per damper.\n"
    "\n"
    "  -o, --output DIR  output folder (default out/<case file stem>)\n"
    "  --fmin HZ         lowest frequency (default 0, or f1/20 with --log)\n"
    "  --fmax HZ         highest frequency (default 2 x the highest natural frequency)\n"
    "  --points N        number of frequencies (default 1000)\n"
    "  --log             logarithmic spacing\n"
    "  --solver S        auto, direct or modal (default: the case's analysis.solver)\n"
    "  --records DIR     a folder to look for records in (repeatable)\n"
    "  --nonlinear       also the nonlinear steady-state amplitude at every frequency\n"
    "                    (the stepper driven by a_g = A sin(2 pi f t) until every DOF's\n"
    "                    peak changes by less than 1e-4 over each of 3 cycles): columns\n"
    "                    nl_abs_y<k>, per unit A; for a SDOF with ideal MHF dampers and\n"
    "                    no inherent damping also exact_abs_y1 (MODEL.md 4). Default\n"
    "                    --points 60 then. Empty fields: no point (f = 0, not settled,\n"
    "                    or the exact solution does not apply there).\n"
    "  --amplitude A     excitation amplitude for --nonlinear (default: the case's peak\n"
    "                    ground acceleration, or 1 without a record). MHF results per\n"
    "                    unit A do not depend on A; coulomb ones do.\n"
    "  --plot            also draw frf.png / frf.svg\n";

/* ",x" with the shortest round-trip digits */
/* arg y in (-pi, pi], a zero part counted as +0: the response of an
 * undamped model is real, and which solver found it (or the sign its
 * rounding left on a zero imaginary part) must not turn pi into -pi */
static double phase(double complex y) {
  return atan2(cimag(y) + 0.0, creal(y) + 0.0);
}

static void put_num(FILE *fp, double x) {
  fputc(',', fp);
  mhf__put_double(fp, x);
}

static int parse_num(const char *opt, const char *s, double *v) {
  size_t used = 0;
  if (!s || mhf__parse_double(s, v, &used) != 0 || s[used] != '\0' || !isfinite(*v))
    return cli_usage_error("frf: %s needs a number, not '%s'", opt, s ? s : "");
  return 0;
}

int cmd_frf(int argc, char **argv) {
  cli_common c;
  memset(&c, 0, sizeof c);
  double flo = NAN, fhi = NAN, pts = NAN, amp_a = NAN;
  int logsp = 0, nonlin = 0, plot = 0, solver = -1;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(frf_help, stdout);
      return 0;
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
    } else if (strcmp(a, "--solver") == 0) {
      const char *v = ++i < argc ? argv[i] : "";
      if (strcmp(v, "auto") == 0 || strcmp(v, "direct") == 0 || strcmp(v, "modal") == 0)
        solver = v[0] == 'a' ? MHF_SOLVER_AUTO : v[0] == 'd' ? MHF_SOLVER_DIRECT : MHF_SOLVER_MODAL;
      else
        return cli_usage_error("frf: --solver needs auto, direct or modal, not '%s'", v);
    } else if (strcmp(a, "--log") == 0)
      logsp = 1;
    else if (strcmp(a, "--nonlinear") == 0)
      nonlin = 1;
    else if (strcmp(a, "--plot") == 0)
      plot = 1;
    else if (strcmp(a, "--amplitude") == 0) {
      if (parse_num(a, ++i < argc ? argv[i] : NULL, &amp_a))
        return 2;
      if (amp_a == 0)
        return cli_usage_error("frf: --amplitude must not be zero");
    } else if (cli_common_arg(&c, "frf", 1, argc, argv, &i))
      return 2;
  }
  if (cli_common_need_case(&c, "frf"))
    return 2;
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
  mhf_linear *L = mhf_linear_create(m, &(mhf_linear_options){.kind = cs->linearization}, &err);
  mhf_linear *Lm = NULL;                  /* for the modes when L is missing */
  double complex *Y = NULL, *Yall = NULL; /* Yall: a chunk of linear responses */
  double *wl = NULL;
  double *nlamp = NULL;
  mhf__afile f;
  memset(&f, 0, sizeof f);
  if (!L && err.code == MHF_EUNSUPPORTED && nonlin) {
    /* coulomb dampers: the nonlinear columns can still be computed; the
     * linear ones stay empty, and the modes come from the model without them */
    fprintf(stderr, "mhf: note: the linear columns are left empty: %s\n", err.message);
    Lm = mhf_linear_create(m, &(mhf_linear_options){.kind = cs->linearization, .coulomb_off = 1},
                           &err);
    if (!Lm) {
      code = cli_fail(&err);
      goto done;
    }
  } else if (!L) {
    if (err.code == MHF_EUNSUPPORTED) {
      char msg[MHF_ERROR_MESSAGE_MAX];
      int coulomb = 0;
      for (size_t j = 0; j < nd; j++)
        coulomb |= m->dampers[j].law == MHF_LAW_COULOMB;
      snprintf(msg, sizeof msg, "%s", err.message);
      /* a coulomb damper's curve depends on the amplitude: the stepper's */
      mhf_error_set(&err, MHF_EUNSUPPORTED, cs->path, cs->line_dampers, 1, "%s%s", msg,
                    coulomb ? "; its steady state per amplitude: --nonlinear [--amplitude A]" : "");
    }
    code = cli_fail(&err);
    goto done;
  }
  double f1 = INFINITY, fn = 0;
  const mhf_modes *modes = L ? L->modes : Lm->modes;
  for (size_t r = 0; r < n; r++) {
    double fr = modes->omega[r] / (2 * M_PI);
    if (fr > 0)
      f1 = fmin(f1, fr);
    fn = fmax(fn, fr);
  }
  if (!isfinite(f1))
    f1 = 1.0;
  if (isnan(pts))
    pts = nonlin ? 60 : 1000;
  if (isnan(amp_a)) {
    amp_a = 0;
    if (cs->record)
      for (size_t k = 0; k < cs->record->npts; k++)
        amp_a = fmax(amp_a, fabs(cs->record->a[k]));
    if (!(amp_a > 0))
      amp_a = 1.0;
  }
  /* the exact SDOF steady state applies to ideal MHF dampers without
   * inherent damping: alpha = sum mu g count L^2 / k */
  int exact = 0;
  double alpha = 0, omega = 0;
  if (nonlin && n == 1) {
    exact = m->C[0] == 0 && m->K[0] > 0;
    for (size_t j = 0; j < nd && exact; j++) {
      const mhf_damper *d = &m->dampers[j];
      if (d->law == MHF_LAW_OFF)
        continue;
      if (d->law != MHF_LAW_MHF || d->brace_stiffness > 0 || d->n_min > 0)
        exact = 0;
      alpha += d->mu * d->gain * d->count * d->L[0] * d->L[0];
    }
    if (exact) {
      omega = sqrt(m->K[0] / m->M[0]);
      alpha /= m->K[0];
      if (!(alpha < 0.5))
        exact = 0;
    }
    if (!exact)
      fprintf(stderr,
              "mhf: note: exact_abs_y1 is left empty: MODEL.md 4 covers a SDOF with ideal "
              "MHF dampers (alpha < 1/2) and no inherent damping only\n");
  }
  if (isnan(fhi))
    fhi = fn > 0 ? 2 * fn : 10.0;
  if (isnan(flo))
    flo = logsp ? f1 / 20 : 0.0;
  if (flo < 0 || fhi <= flo || (logsp && flo <= 0)) {
    code = cli_usage_error("frf: need 0 %s fmin < fmax (got fmin %g, fmax %g)",
                           logsp ? "<" : "<=", flo, fhi);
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
  if (nonlin) {
    for (size_t i = 0; i < n; i++)
      fprintf(f.fp, ",nl_abs_y%zu", i + 1);
    if (n == 1)
      fputs(",exact_abs_y1", f.fp);
  }
  fputc('\n', f.fp);
  size_t np = (size_t)pts;
  nlamp = nonlin ? malloc(n * sizeof(double)) : NULL;
  size_t unsettled = 0;
  cli_progress_bar bar;
  cli_progress_start(&bar, "frf", nonlin ? (double)np : 0.0);
  /* the linear responses in chunks of frequencies, each by the solver of
   * --solver / analysis.solver (mhf_freq_response: the modal one verified) */
  size_t chunk = np < 16384 ? np : 16384, k0 = 0;
  wl = L ? malloc(chunk * sizeof(double)) : NULL;
  Yall = L ? malloc(n * chunk * sizeof(double complex)) : NULL;
  if (L && (!wl || !Yall)) {
    mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
    code = cli_fail(&err);
    goto done;
  }
  mhf_warnings fwarn; /* the responses' warnings, printed as they come */
  fwarn.n = 0;
  size_t nwarn = 0;
  int by_modal = 0, by_direct = 0; /* which solver the chunks took (auto may differ) */
  for (size_t k = 0; k < np; k++) {
    double t = np > 1 ? (double)k / (double)(np - 1) : 0.0;
    double fr = logsp ? flo * pow(fhi / flo, t) : flo + (fhi - flo) * t;
    int rc = 0;
    if (L && k % chunk == 0) {
      k0 = k;
      size_t nk = np - k < chunk ? np - k : chunk;
      for (size_t q = 0; q < nk; q++) {
        double tq = np > 1 ? (double)(k + q) / (double)(np - 1) : 0.0;
        wl[q] = 2 * M_PI * (logsp ? flo * pow(fhi / flo, tq) : flo + (fhi - flo) * tq);
      }
      mhf_solver_report rep = {0};
      rc = mhf_freq_response(L, solver >= 0 ? (mhf_solver)solver : cs->solver, wl, nk, Yall, &rep,
                             &fwarn, &err);
      by_modal |= !rc && rep.used == MHF_SOLVER_MODAL;
      by_direct |= !rc && rep.used != MHF_SOLVER_MODAL;
      for (; nwarn < fwarn.n; nwarn++)
        fprintf(stderr, "mhf: warning: %s\n", fwarn.text[nwarn]);
    }
    if (L && !rc)
      memcpy(Y, Yall + (k - k0) * n, n * sizeof(double complex));
    if (rc) {
      if (err.detail == MHF_DETAIL_FREE_FLOATING) {
        char msg[MHF_ERROR_MESSAGE_MAX];
        snprintf(msg, sizeof msg, "%s", err.message);
        mhf_error_set(&err, MHF_EINPUT, cs->path, cs->line_stiffness, 1, "%s", msg);
      }
      code = cli_fail(&err);
      goto done;
    }
    /* every number written is finite: an overflow is an error, not "inf" */
    for (size_t i = 0; L && i < n; i++)
      if (!isfinite(creal(Y[i])) || !isfinite(cimag(Y[i]))) {
        mhf_error_set(&err, MHF_ENUMERIC, NULL, 0, 0,
                      "the frequency response overflowed: y%zu is not finite at f = %.9g Hz", i + 1,
                      fr);
        code = cli_fail(&err);
        goto done;
      }
    mhf__put_double(f.fp, fr);
    for (size_t i = 0; i < n; i++) {
      if (L)
        put_num(f.fp, cabs(Y[i])), put_num(f.fp, phase(Y[i]));
      else
        fputs(",,", f.fp);
    }
    for (size_t j = 0; j < nd; j++) {
      double complex d = 0;
      for (size_t i = 0; i < n; i++)
        d += m->dampers[j].L[i] * Y[i];
      if (L)
        put_num(f.fp, cabs(d));
      else
        fputc(',', f.fp);
    }
    if (nonlin) {
      mhf_steady_info si = {0, 0, 0};
      int have = 0;
      if (fr > 0) {
        if (!nlamp) {
          mhf_error_set(&err, MHF_ENOMEM, NULL, 0, 0, "out of memory");
          code = cli_fail(&err);
          goto done;
        }
        if (mhf_steady_harmonic(m, fr, amp_a, NULL, nlamp, &si, &err)) {
          code = cli_fail(&err);
          goto done;
        }
        have = si.converged;
        if (!have)
          unsettled++;
      }
      for (size_t i = 0; i < n; i++) {
        if (have)
          put_num(f.fp, nlamp[i] / fabs(amp_a));
        else
          fputc(',', f.fp);
      }
      if (n == 1) {
        double Yex = 0, ph = 0;
        int valid = 0;
        /* at W = omega / k, k >= 2, a free oscillation fits exactly into a
         * half period: the symmetric solution of MODEL.md 4 exists but is
         * not the one the motion settles on from rest (the stepper finds
         * another), so no exact point is claimed there */
        double kk = round(omega / (2 * M_PI * fr));
        int degenerate = kk >= 2 && fabs(2 * M_PI * fr * kk - omega) < 1e-9 * omega;
        if (exact && fr > 0 && !degenerate &&
            mhf_sdof_exact_steady(alpha, omega, 2 * M_PI * fr, 1.0, &Yex, &ph, &valid, NULL) ==
                MHF_OK &&
            valid)
          put_num(f.fp, Yex);
        else
          fputc(',', f.fp);
      }
      cli_progress(&bar, (double)(k + 1));
    }
    fputc('\n', f.fp);
  }
  cli_progress_end(&bar);
  if (unsettled)
    fprintf(stderr,
            "mhf: warning: %zu nonlinear point%s did not settle (peak change >= 1e-4 "
            "after 3000 cycles): left empty\n",
            unsettled, unsettled > 1 ? "s" : "");
  if (mhf__atomic_commit(&f, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  printf("%s: frequency response at %zu frequencies, %.6g to %.6g Hz%s%s -> %s\n", cs->name, np,
         flo, fhi,
         by_modal && by_direct ? " (modal and direct solvers)"
         : by_modal            ? " (modal solver)"
         : by_direct           ? " (direct solver)"
                               : "",
         nonlin ? " (with nonlinear steady states)" : "", path);
  if (plot)
    code = cli_plot_dir(c.out_dir);
done:
  mhf__atomic_abort(&f);
  free(nlamp);
  free(Y);
  free(Yall);
  free(wl);
  mhf_linear_destroy(L);
  mhf_linear_destroy(Lm);
  mhf_case_destroy(cs);
  free(c.env_dirs);
  return code;
}
