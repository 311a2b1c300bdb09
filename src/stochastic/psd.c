/* psd.c - ground-motion power spectral densities (mhf/psd.h,
 * docs/stochastic.md): the closed-form models, tables and the PSD
 * estimated from a record. */
#include "mhf/psd.h"

#include <ctype.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "base/fft.h"
#include "base/util.h"

static const char *const psd_names[] = {"kanai-tajimi", "clough-penzien", "white", "table",
                                        "record"};

int mhf_psd_model_parse(const char *s) {
  if (!s)
    return -1;
  for (int k = 0; k < 5; k++)
    if (strcmp(s, psd_names[k]) == 0)
      return k;
  return -1;
}

const char *mhf_psd_model_name(mhf_psd_model m) {
  return (unsigned)m < 5 ? psd_names[m] : "unknown";
}

static double kt(double wg, double zg, double w2) {
  double a = 4.0 * zg * zg * wg * wg * w2, b = wg * wg - w2;
  return (wg * wg * wg * wg + a) / (b * b + a);
}

static double table_eval(const mhf_psd *p, double w) {
  return mhf__interp_table(p->tab_w, p->tab_phi, p->ntab, w);
}

double mhf_psd_eval(const mhf_psd *p, double w) {
  w = fabs(w);
  if (p->cutoff > 0 && w > p->cutoff)
    return 0.0;
  double w2 = w * w;
  switch (p->model) {
  case MHF_PSD_KANAI_TAJIMI:
    return p->S0 * kt(p->omega_g, p->zeta_g, w2);
  case MHF_PSD_CLOUGH_PENZIEN: {
    double b = p->omega_f * p->omega_f - w2;
    double hp = w2 * w2 / (b * b + 4.0 * p->zeta_f * p->zeta_f * p->omega_f * p->omega_f * w2);
    return p->S0 * kt(p->omega_g, p->zeta_g, w2) * hp;
  }
  case MHF_PSD_WHITE:
    return p->S0;
  case MHF_PSD_TABLE:
  case MHF_PSD_RECORD:
    return table_eval(p, w);
  }
  return 0.0;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

size_t mhf_psd_breaks(const mhf_psd *p, double *w, size_t max) {
  double buf[8];
  size_t k = 0;
  if (p->model == MHF_PSD_TABLE || p->model == MHF_PSD_RECORD) {
    size_t cnt = 0;
    double last = -1.0;
    for (size_t i = 0; i < p->ntab; i++) {
      double v = p->tab_w[i];
      if (!(v > 0) || v == last || (p->cutoff > 0 && v >= p->cutoff))
        continue;
      if (w && cnt < max)
        w[cnt] = v;
      cnt++;
      last = v;
    }
    if (p->cutoff > 0 && p->ntab && p->cutoff < p->tab_w[p->ntab - 1]) {
      if (w && cnt < max)
        w[cnt] = p->cutoff;
      cnt++;
    }
    return cnt;
  }
  if (p->model == MHF_PSD_KANAI_TAJIMI || p->model == MHF_PSD_CLOUGH_PENZIEN)
    buf[k++] = p->omega_g;
  if (p->model == MHF_PSD_CLOUGH_PENZIEN)
    buf[k++] = p->omega_f;
  if (p->cutoff > 0)
    buf[k++] = p->cutoff;
  qsort(buf, k, sizeof *buf, cmp_double);
  size_t cnt = 0;
  for (size_t i = 0; i < k; i++) {
    if (!(buf[i] > 0) || (cnt && buf[i] == buf[cnt - 1]) || (p->cutoff > 0 && buf[i] > p->cutoff))
      continue;
    buf[cnt++] = buf[i];
  }
  for (size_t i = 0; w && i < cnt && i < max; i++)
    w[i] = buf[i];
  return cnt;
}

double mhf_psd_upper(const mhf_psd *p) {
  double u = INFINITY;
  if ((p->model == MHF_PSD_TABLE || p->model == MHF_PSD_RECORD) && p->ntab)
    u = p->tab_w[p->ntab - 1];
  if (p->cutoff > 0 && p->cutoff < u)
    u = p->cutoff;
  return u;
}

#define BAD(...) mhf_error_set(err, MHF_EINPUT, NULL, 0, 0, __VA_ARGS__)

int mhf_psd_validate(const mhf_psd *p, mhf_error *err) {
  if (!p)
    return mhf_error_set(err, MHF_EUSAGE, NULL, 0, 0, "mhf_psd_validate: no PSD");
  if ((unsigned)p->model > MHF_PSD_RECORD)
    return BAD("psd: unknown model %d", (int)p->model);
  if (!(p->cutoff >= 0) || !isfinite(p->cutoff))
    return BAD("psd.cutoff %g must be positive", p->cutoff);
  if (!(p->duration > 0) || !isfinite(p->duration))
    return BAD("psd.duration %g must be positive", p->duration);
  if (p->model <= MHF_PSD_WHITE && (!(p->S0 > 0) || !isfinite(p->S0)))
    return BAD("psd.S0 %g must be positive", p->S0);
  if (p->model == MHF_PSD_KANAI_TAJIMI || p->model == MHF_PSD_CLOUGH_PENZIEN) {
    if (!(p->omega_g > 0) || !isfinite(p->omega_g) || !(p->zeta_g > 0) || !isfinite(p->zeta_g))
      return BAD("psd.omega_g %g and psd.zeta_g %g must be positive", p->omega_g, p->zeta_g);
  }
  if (p->model == MHF_PSD_CLOUGH_PENZIEN &&
      (!(p->omega_f > 0) || !isfinite(p->omega_f) || !(p->zeta_f > 0) || !isfinite(p->zeta_f)))
    return BAD("psd.omega_f %g and psd.zeta_f %g must be positive for clough-penzien", p->omega_f,
               p->zeta_f);
  if (p->model == MHF_PSD_WHITE && !(p->cutoff > 0))
    return BAD(
        "psd: a white spectrum needs a cutoff (rad/s): its variance is infinite without one");
  if (p->model == MHF_PSD_TABLE || p->model == MHF_PSD_RECORD) {
    if (p->ntab < 2 || !p->tab_w || !p->tab_phi)
      return BAD("psd: the table needs at least two points");
    double s = 0;
    for (size_t i = 0; i < p->ntab; i++)
      s += p->tab_phi[i];
    if (!(s > 0))
      return BAD("psd: the table is zero everywhere");
  }
  return MHF_OK;
}

void mhf_psd_clear(mhf_psd *p) {
  if (!p)
    return;
  free(p->tab_w);
  free(p->tab_phi);
  p->tab_w = p->tab_phi = NULL;
  p->ntab = 0;
}

int mhf_psd_copy(mhf_psd *dst, const mhf_psd *src, mhf_error *err) {
  *dst = *src;
  dst->tab_w = dst->tab_phi = NULL;
  if (src->ntab) {
    dst->tab_w = malloc(src->ntab * sizeof(double));
    dst->tab_phi = malloc(src->ntab * sizeof(double));
    if (!dst->tab_w || !dst->tab_phi) {
      mhf_psd_clear(dst);
      return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory copying a PSD");
    }
    memcpy(dst->tab_w, src->tab_w, src->ntab * sizeof(double));
    memcpy(dst->tab_phi, src->tab_phi, src->ntab * sizeof(double));
  }
  return MHF_OK;
}

/* ---- tables ------------------------------------------------------------ */

#define TBAD(line, col, ...) mhf_error_set(err, MHF_EINPUT, name, line, col, __VA_ARGS__)

/* the next field of a CSV line: [s, *end) trimmed; *next past the comma */
static void field(const char *s, const char *eol, const char **b, const char **e,
                  const char **next) {
  while (s < eol && (*s == ' ' || *s == '\t'))
    s++;
  const char *c = s;
  while (c < eol && *c != ',')
    c++;
  const char *t = c;
  while (t > s && (t[-1] == ' ' || t[-1] == '\t' || t[-1] == '\r'))
    t--;
  *b = s;
  *e = t;
  *next = c < eol ? c + 1 : NULL;
}

static int number_at(const char *name, const char *b, const char *e, long line, long col,
                     const char *what, double *out, mhf_error *err) {
  char buf[96];
  size_t l = (size_t)(e - b);
  if (l == 0)
    return TBAD(line, col, "%s is empty", what);
  if (l >= sizeof buf)
    return TBAD(line, col, "%s is not a number", what);
  memcpy(buf, b, l);
  buf[l] = '\0';
  size_t used = 0;
  if (mhf__parse_double(buf, out, &used) != 0 || used != l || !isfinite(*out))
    return TBAD(line, col, "%s must be a finite number, not '%s'", what, buf);
  return MHF_OK;
}

static int table_line(const char *name, const char *s, const char *eol, long line, int *header,
                      double *f, double *g, mhf_error *err) {
  const char *b, *e, *next;
  field(s, eol, &b, &e, &next);
  if (*header) {
    const char *b2 = NULL, *e2 = NULL, *n2 = NULL;
    if (next)
      field(next, eol, &b2, &e2, &n2);
    if (!next || (size_t)(e - b) != 4 || strncmp(b, "f_hz", 4) || (size_t)(e2 - b2) != 1 ||
        *b2 != 'G' || n2)
      return TBAD(line, (long)(b - s) + 1,
                  "a PSD table starts with the header line 'f_hz,G' (one-sided G(f) per Hz)");
    *header = 0;
    return 1;
  }
  if (!next)
    return TBAD(line, (long)(e - s) + 1, "a PSD table row has two values, f_hz and G");
  int rc = number_at(name, b, e, line, (long)(b - s) + 1, "f_hz", f, err);
  if (rc)
    return rc;
  const char *b2, *e2, *n2;
  field(next, eol, &b2, &e2, &n2);
  if (n2)
    return TBAD(line, (long)(n2 - s), "a PSD table row has two values, f_hz and G");
  return number_at(name, b2, e2, line, (long)(b2 - s) + 1, "G", g, err);
}

int mhf_psd_table_parse(const char *name, const char *text, size_t len, mhf_psd *p,
                        mhf_error *err) {
  size_t cap = 64, n = 0;
  double *w = malloc(cap * sizeof(double)), *phi = malloc(cap * sizeof(double));
  int rc = MHF_OK, header = 1;
  long line = 0;
  const char *s = text, *end = text + len;
  if (!w || !phi)
    rc = mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory reading a PSD table");
  while (!rc && s < end) {
    const char *eol = memchr(s, '\n', (size_t)(end - s));
    if (!eol)
      eol = end;
    line++;
    const char *q = s;
    while (q < eol && isspace((unsigned char)*q))
      q++;
    if (q < eol && *q != '#') {
      double f = 0, g = 0;
      int r = table_line(name, s, eol, line, &header, &f, &g, err);
      if (r < 0) {
        rc = r;
        break;
      }
      if (r == 0) {
        if (f < 0)
          rc = TBAD(line, 1, "f_hz %g must be >= 0", f);
        else if (!isfinite(2.0 * M_PI * f)) /* it would be an infinite rad/s */
          rc = TBAD(line, 1, "f_hz %g is too large", f);
        else if (g < 0)
          rc = TBAD(line, 1, "G %g must be >= 0", g);
        else if (n && !(2.0 * M_PI * f > w[n - 1]))
          rc = TBAD(line, 1, "f_hz must increase: %g follows %g", f, w[n - 1] / (2.0 * M_PI));
        if (!rc && n == cap) {
          cap *= 2;
          double *w2 = realloc(w, cap * sizeof(double));
          if (w2)
            w = w2;
          double *p2 = w2 ? realloc(phi, cap * sizeof(double)) : NULL;
          if (p2)
            phi = p2;
          if (!w2 || !p2)
            rc = mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory reading a PSD table");
        }
        if (!rc) {
          w[n] = 2.0 * M_PI * f;
          phi[n] = g / (4.0 * M_PI);
          n++;
        }
      }
    }
    s = eol + 1;
  }
  if (!rc && n < 2)
    rc = TBAD(line > 0 ? line : 1, 1, "a PSD table needs at least two rows (f_hz,G)");
  if (rc) {
    free(w);
    free(phi);
    return rc;
  }
  mhf_psd_clear(p);
  p->ntab = n;
  p->tab_w = w;
  p->tab_phi = phi;
  snprintf(p->source, sizeof p->source, "%s", name);
  return MHF_OK;
}

int mhf_psd_table_read(const char *path, mhf_psd *p, mhf_error *err) {
  char *text = NULL;
  size_t len = 0;
  int rc = mhf__read_file(path, (size_t)1 << 28, &text, &len, err);
  if (rc)
    return rc;
  rc = mhf_psd_table_parse(path, text, len, p, err);
  free(text);
  return rc;
}

/* ---- a record's PSD -------------------------------------------------------- */

/* Points of the smoothed record PSD on its logarithmic grid, and the
 * Konno-Ohmachi bandwidth coefficient (b = 40: a window about 1/10 of an
 * octave wide at half height, the usual choice for seismic spectra). */
#define REC_NGRID 256
#define KO_B 40.0

static double konno_ohmachi(double ratio) {
  if (ratio == 1.0)
    return 1.0;
  double x = KO_B * log10(ratio);
  if (fabs(x) > 40.0 * M_PI) /* beyond 20 side lobes: below 1e-9 of the peak */
    return 0.0;
  double s = sin(x) / x;
  return s * s * s * s;
}

/* the 5 % and 95 % times of the Arias intensity (cumulative sum of a^2) */
static void arias_window(const mhf_record *r, size_t *k0, size_t *k1) {
  double tot = 0;
  for (size_t k = 0; k < r->npts; k++)
    tot += r->a[k] * r->a[k];
  double c = 0;
  *k0 = 0;
  *k1 = r->npts - 1;
  int have0 = 0;
  for (size_t k = 0; k < r->npts; k++) {
    c += r->a[k] * r->a[k];
    if (!have0 && c >= 0.05 * tot) {
      *k0 = k;
      have0 = 1;
    }
    if (c >= 0.95 * tot) {
      *k1 = k;
      break;
    }
  }
}

int mhf_psd_from_record(const mhf_record *r, mhf_psd *p, mhf_error *err) {
  if (!r || r->npts < 16)
    return BAD("psd.record: the record needs at least 16 samples");
  size_t k0, k1;
  arias_window(r, &k0, &k1);
  size_t m = k1 - k0 + 1;
  if (m < 16)
    return BAD("psd.record: the strong-motion window has %zu samples (at least 16 needed)", m);
  double ms = 0;
  for (size_t k = k0; k <= k1; k++)
    ms += r->a[k] * r->a[k];
  ms /= (double)m;
  if (!(ms > 0) || !isfinite(ms))
    return BAD("psd.record: the record is zero (or not finite) over its strong-motion window");
  double T = (double)m * r->dt;
  size_t N = mhf__fft_good_size(m);
  mhf__fft fft;
  if (mhf__fft_init(&fft, N) != 0)
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the record's PSD");
  memset(fft.x, 0, N * sizeof(double));
  for (size_t k = 0; k < m; k++)
    fft.x[k] = r->a[k0 + k];
  mhf__fft_forward(&fft);
  size_t nb = N / 2 + 1;
  double *raw = malloc(nb * sizeof(double));
  double *w = malloc(REC_NGRID * sizeof(double)), *phi = malloc(REC_NGRID * sizeof(double));
  if (!raw || !w || !phi) {
    free(raw);
    free(w);
    free(phi);
    mhf__fft_free(&fft);
    return mhf_error_set(err, MHF_ENOMEM, NULL, 0, 0, "out of memory for the record's PSD");
  }
  /* periodogram: Phi_k = dt^2 |X_k|^2 / (2 pi T) at W_k = 2 pi k / (N dt) */
  for (size_t k = 0; k < nb; k++) {
    double a = cabs(fft.X[k]) * r->dt;
    raw[k] = a * a / (2.0 * M_PI * T);
  }
  mhf__fft_free(&fft);
  double dw = 2.0 * M_PI / ((double)N * r->dt);
  double wlo = fmax(2.0 * M_PI / T, dw), whi = dw * (double)(nb - 1);
  for (size_t i = 0; i < REC_NGRID; i++) {
    double wc = wlo * pow(whi / wlo, (double)i / (REC_NGRID - 1));
    double sw = 0, sp = 0;
    for (size_t k = 1; k < nb; k++) {
      double kw = konno_ohmachi((double)k * dw / wc);
      sw += kw;
      sp += kw * raw[k];
    }
    w[i] = wc;
    phi[i] = sw > 0 ? sp / sw : 0.0;
  }
  free(raw);
  /* scale: 2 * trapezoid (exact for the linear interpolation) = ms */
  double var = 0;
  for (size_t i = 0; i + 1 < REC_NGRID; i++)
    var += (w[i + 1] - w[i]) * (phi[i] + phi[i + 1]);
  if (!(var > 0)) {
    free(w);
    free(phi);
    return BAD("psd.record: the record's spectrum is zero");
  }
  for (size_t i = 0; i < REC_NGRID; i++)
    phi[i] *= ms / var;
  mhf_psd_clear(p);
  p->model = MHF_PSD_RECORD;
  p->ntab = REC_NGRID;
  p->tab_w = w;
  p->tab_phi = phi;
  p->window_t0 = (double)k0 * r->dt;
  p->window_t1 = (double)k1 * r->dt;
  p->window_ms = ms;
  if (!(p->duration > 0))
    p->duration = p->window_t1 - p->window_t0;
  snprintf(p->source, sizeof p->source, "%s", r->path);
  return MHF_OK;
}
