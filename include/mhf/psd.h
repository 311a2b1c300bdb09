/* mhf/psd.h - power spectral densities of a stationary ground acceleration
 * (docs/stochastic.md).
 *
 * Phi(W) is two-sided: the variance of the process is the integral of Phi
 * over -inf < W < inf (W in rad/s), so Phi is in (acceleration)^2 s / rad.
 * The one-sided density per hertz is G(f) = 4 pi Phi(2 pi f). Models:
 *  - Kanai-Tajimi:
 *      Phi(W) = S0 (wg^4 + 4 zg^2 wg^2 W^2) / ((wg^2 - W^2)^2 + 4 zg^2 wg^2 W^2)
 *  - Clough-Penzien: Kanai-Tajimi times
 *      W^4 / ((wf^2 - W^2)^2 + 4 zf^2 wf^2 W^2)
 *  - white: S0 for |W| <= cutoff, 0 above (cutoff required);
 *  - table: G(f) given at increasing f_hz (a CSV file), linear in f between
 *    the points and zero outside them;
 *  - record: a table estimated from a record (mhf_psd_from_record).
 * An optional cutoff (rad/s) sets Phi to zero above it for every model.
 *
 * An mhf_psd owns its table (mhf_psd_clear frees it). The functions only
 * read it, so one PSD may be evaluated from several threads at once.
 */
#ifndef MHF_PSD_H
#define MHF_PSD_H

#include "mhf/export.h"

#include <stddef.h>

#include "mhf/error.h"
#include "mhf/record.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_psd_model {
  MHF_PSD_KANAI_TAJIMI = 0,
  MHF_PSD_CLOUGH_PENZIEN,
  MHF_PSD_WHITE,
  MHF_PSD_TABLE,
  MHF_PSD_RECORD
} mhf_psd_model;

/* The model names of case files ("kanai-tajimi", "clough-penzien",
 * "white", "table", "record"); -1 for an unknown or NULL name. */
MHF_API int mhf_psd_model_parse(const char *s);
MHF_API const char *mhf_psd_model_name(mhf_psd_model m);

/* The peak-factor duration of a case's psd that gives none, s (a record:
 * its 5-95 % Arias duration instead). */
#define MHF_PSD_DURATION_DEFAULT 20.0

typedef struct mhf_psd {
  mhf_psd_model model;
  double S0;              /* two-sided intensity, (acceleration)^2 s / rad */
  double omega_g, zeta_g; /* ground filter, rad/s and ratio                */
  double omega_f, zeta_f; /* Clough-Penzien high-pass filter               */
  double cutoff;          /* rad/s: Phi = 0 above; 0 = none (white needs one) */
  double duration;        /* stationary duration for the peak factor, s    */
  int duration_default;   /* 1: the case gave none (MHF_PSD_DURATION_DEFAULT, or the record's) */
  /* table and record: Phi at ntab increasing frequencies (owned) */
  size_t ntab;
  double *tab_w;   /* rad/s                 */
  double *tab_phi; /* two-sided Phi(tab_w)  */
  /* record: the strong-motion window (5-95 % of the Arias intensity) */
  double window_t0, window_t1;      /* s */
  double window_ms;                 /* mean square of the record over the window */
  char source[MHF_RECORD_PATH_MAX]; /* the table or record file, "" otherwise */
} mhf_psd;

/* Phi(W), two-sided, W in rad/s (even in W). Cost O(1) for the closed
 * forms, O(log ntab) for a table. */
MHF_API double mhf_psd_eval(const mhf_psd *p, double w);

/* The frequencies (rad/s, > 0, increasing, no repeats) where Phi has a
 * feature an integration should split at: the filter frequencies, the
 * cutoff, the table points. Writes at most max of them into w (w may be
 * NULL to count them) and returns how many there are. */
MHF_API size_t mhf_psd_breaks(const mhf_psd *p, double *w, size_t max);

/* The highest frequency (rad/s) where Phi may be non-zero: the cutoff, the
 * last table point, else infinity. */
MHF_API double mhf_psd_upper(const mhf_psd *p);

/* Check the parameters of p's model (positive S0, omega, zeta; a cutoff for
 * white; a table of at least two points). MHF_OK or MHF_EINPUT naming the
 * parameter (no file location: the caller adds it). */
MHF_API int mhf_psd_validate(const mhf_psd *p, mhf_error *err);

/* Read a table file: CSV with a header line naming the columns f_hz and G
 * (in that order; `#` comments and blank lines skipped), G the one-sided
 * density per hertz, f_hz increasing and >= 0, G >= 0 and finite. Fills
 * p->ntab, tab_w, tab_phi (Phi = G / (4 pi)) and p->source, freeing any
 * table p held. Errors: MHF_EIO, MHF_EINPUT with file:line:col, MHF_ENOMEM. */
MHF_API int mhf_psd_table_read(const char *path, mhf_psd *p, mhf_error *err);
MHF_API int mhf_psd_table_parse(const char *name, const char *text, size_t len, mhf_psd *p,
                                mhf_error *err);

/* Estimate the PSD of a record (docs/stochastic.md): the strong-motion
 * window [t5, t95] of the Arias intensity, its periodogram, smoothed with
 * the Konno-Ohmachi window (b = 40) on a logarithmic grid of frequencies,
 * scaled so that the variance of the PSD equals the record's mean square
 * over the window. Sets model MHF_PSD_RECORD, the table, window_t0/t1,
 * window_ms, and duration = t95 - t5 when p->duration is 0. Errors:
 * MHF_EINPUT (a record too short or all zero), MHF_ENOMEM. */
MHF_API int mhf_psd_from_record(const mhf_record *r, mhf_psd *p, mhf_error *err);

/* Copy src into dst (deep: the table too). MHF_OK or MHF_ENOMEM. */
MHF_API int mhf_psd_copy(mhf_psd *dst, const mhf_psd *src, mhf_error *err);

/* Free p's table (p itself is the caller's); NULL is harmless. */
MHF_API void mhf_psd_clear(mhf_psd *p);

#ifdef __cplusplus
}
#endif
#endif
