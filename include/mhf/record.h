/* mhf/record.h - ground-motion records: readers and synthetic motions.
 *
 * A record is a uniformly sampled ground acceleration a_g(t_k), t_k = k dt,
 * k = 0 .. npts-1, in case units (file values times `scale`). Between
 * samples it is taken as piecewise linear, and zero after the last sample.
 *
 * Readers: PEER AT2 (the three header styles seen in the wild), one value
 * per line (dt given), two-column time/value (uniform spacing checked), CSV.
 * CRLF or LF; numbers parsed in the C locale whatever the process locale.
 * Errors name the file, line and column.
 */
#ifndef MHF_RECORD_H
#define MHF_RECORD_H

#include "mhf/export.h"

#include <stddef.h>
#include <stdint.h>

#include "mhf/error.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum mhf_record_format {
  MHF_RECORD_AUTO = 0,
  MHF_RECORD_AT2,
  MHF_RECORD_SINGLE,
  MHF_RECORD_TWO_COLUMN,
  MHF_RECORD_CSV
} mhf_record_format;

/* Parse "auto", "at2", "single", "two-column", "csv" (any case; "two_column"
 * too); -1 if unknown or NULL. */
MHF_API int mhf_record_format_parse(const char *s);

/* The name mhf_record_format_parse accepts for f ("unknown" if none). */
MHF_API const char *mhf_record_format_name(mhf_record_format f);

#define MHF_RECORD_PATH_MAX 4096

/* Refused before anything is allocated: an NPTS or a sample count above this. */
#define MHF_RECORD_NPTS_MAX 100000000

/* The most samples of a synthetic motion: 2^22, 11.6 h at dt = 0.01 s (an
 * analysis outputs at most 2^25 samples anyway; generating 10^8 took tens
 * of seconds and 800 MB for what was a typo in a duration). */
#define MHF_SYNTHETIC_NPTS_MAX 4194304

/* Relative tolerance for two statements of dt to agree (header, time column,
 * options, comments) and for the steps of a time column to be uniform. */
#define MHF_RECORD_DT_RTOL 1e-6

/* Where a record's dt came from. */
typedef enum mhf_record_dt_source {
  MHF_RECORD_DT_OPTION = 0,  /* mhf_record_options.dt (or mhf_record_create)   */
  MHF_RECORD_DT_HEADER,      /* the AT2 NPTS/DT header line                    */
  MHF_RECORD_DT_TIME_COLUMN, /* the time column of a two-column or CSV file    */
  MHF_RECORD_DT_COMMENT,     /* a `#`/`%` comment such as "dt=0.005 sec"       */
  MHF_RECORD_DT_SYNTHETIC    /* mhf_synthetic.dt                               */
} mhf_record_dt_source;

typedef struct mhf_record {
  size_t npts;
  double dt;
  double *a;                      /* npts samples, case units */
  char path[MHF_RECORD_PATH_MAX]; /* file it came from, "" if synthetic */
  mhf_record_format format;       /* format actually read; MHF_RECORD_AUTO when not
                                      read from a file (created, synthetic) */
  mhf_record_dt_source dt_source; /* where dt came from */
  double t0;                      /* time of the first sample in the file's time column
                                      (0 without one); a[0] is still taken at t = 0 */
} mhf_record;

typedef struct mhf_record_options {
  mhf_record_format format; /* MHF_RECORD_AUTO to detect                   */
  double dt;                /* > 0: the sample step (required when the file does not state it;
                               when the file states one too they must agree) ; 0: from file */
  double scale;             /* file units -> case units; 0 means 1          */
  int column;               /* 1-based value column for multi-column files; 0 = default */
} mhf_record_options;

/* Read a record file. On success *out owns a new record (destroy it); on
 * failure *out is NULL. opt NULL means all defaults (auto, dt from the file,
 * scale 1, default column). The rules (format detection, where dt comes
 * from, what is an error) are in docs/records.md. Reads the whole file into
 * memory; cost O(file size).
 * Errors: MHF_EIO (cannot open or read), MHF_EINPUT (malformed: err->file,
 * line and col point at the offending token or line), MHF_EUSAGE (bad
 * options), MHF_ENOMEM. */
MHF_API int mhf_record_read(const char *path, const mhf_record_options *opt, mhf_record **out,
                            mhf_error *err);

/* Parse a record held in memory (same rules; `name` is used in messages). */
MHF_API int mhf_record_parse(const char *name, const char *text, size_t len,
                             const mhf_record_options *opt, mhf_record **out, mhf_error *err);

/* Resolve a record path: tried as given when absolute, else relative to
 * base_dir (the case folder; NULL = current folder), then in each of
 * dirs[0..ndirs-1] (NULL or "" entries are skipped). A candidate is accepted
 * when it exists and is not a folder. On success the path is written to
 * resolved (size len). On failure MHF_EIO with a one-line message listing
 * every place that was tried; MHF_EUSAGE for an empty name or when the
 * resolved path does not fit in len. */
MHF_API int mhf_record_resolve(const char *name, const char *base_dir, const char *const *dirs,
                               size_t ndirs, char *resolved, size_t len, mhf_error *err);

typedef enum mhf_synthetic_model {
  MHF_SYNTH_KANAI_TAJIMI = 0,
  MHF_SYNTH_CLOUGH_PENZIEN,
  MHF_SYNTH_WHITE, /* band-limited white noise, Phi = S0 for |W| <= cutoff  */
  MHF_SYNTH_TABLE  /* Phi tabulated (tab_w, tab_phi), linear between points */
} mhf_synthetic_model;

/* Envelope of a synthetic motion. */
typedef enum mhf_synthetic_envelope {
  MHF_ENVELOPE_DEFAULT = 0, /* rise, strong phase, exponential decay (below) */
  MHF_ENVELOPE_NONE         /* e(t) = 1: a stationary motion                 */
} mhf_synthetic_envelope;

/* Stationary Gaussian noise of a given spectrum under a deterministic
 * envelope. The level: S0 > 0 (or, for a table, no pga) gives the
 * process its spectrum as stated (two-sided Phi(W) of mhf/psd.h:
 * Kanai-Tajimi and Clough-Penzien S0 times their filters, white S0 up to
 * cutoff); otherwise it is scaled so that max |a_g| equals pga exactly. */
typedef struct mhf_synthetic {
  mhf_synthetic_model model;
  double pga;      /* target peak ground acceleration, case units      */
  double duration; /* seconds                                          */
  double dt;       /* sample step                                      */
  uint64_t seed;
  double omega_g, zeta_g; /* ground filter (Kanai-Tajimi), rad/s and ratio */
  double omega_f, zeta_f; /* Clough-Penzien high-pass filter              */
  double t_rise;          /* envelope: quadratic rise to 1 over [0, t_rise]   */
  double t_strong;        /* end of the strong phase                          */
  double decay;           /* exponential decay rate after t_strong, 1/s       */
  double S0;              /* > 0: two-sided intensity of the white noise (sets the level; pga
                       unused); 0 = scale to pga                         */
  mhf_synthetic_envelope envelope;
  double cutoff; /* white: W_max, rad/s (required, at most pi / dt)  */
  size_t ntab;   /* table: Phi(tab_w[k]) = tab_phi[k], tab_w rad/s increasing (borrowed;
                       S0 unused: the table is the level unless pga > 0 is given) */
  const double *tab_w, *tab_phi;
} mhf_synthetic;

/* Fill p with the documented defaults (Kanai-Tajimi, omega_g = 15.6 rad/s,
 * zeta_g = 0.6, omega_f = 1.5 rad/s, zeta_f = 0.6, pga 350, duration 30 s,
 * dt 0.01 s, seed 1, envelope t_rise 2 s, t_strong 12 s, decay 0.25 /s). */
MHF_API void mhf_synthetic_defaults(mhf_synthetic *p);

/* Generate a synthetic record of npts = round(duration / dt) samples,
 * for Kanai-Tajimi and Clough-Penzien as follows (white and table: by
 * spectral representation, docs/records.md: N >= npts Fourier bins with
 * independent Gaussian coefficients of variance Phi(W_k) dW, one inverse
 * FFT; reproducible on one machine, not bit for bit across FFT libraries),
 * a_k = e(t_k) s(t_k), t_k = k dt, where s is the stationary filtered noise
 * (started in its stationary state) and e the envelope above, scaled so that
 * max_k |a_k| == pga exactly (with S0 > 0: not scaled, s has the spectrum
 * S0 |H|^2). Bit-for-bit reproducible for a given p on any
 * IEEE-754 machine that evaluates double expressions in double
 * (FLT_EVAL_METHOD 0, no FMA contraction): own PRNG (xoshiro256** seeded by
 * splitmix64), a ziggurat for the Gaussians and own exp/log, so no libm
 * function whose last bit varies is used. Method in docs/records.md.
 * Errors: MHF_EINPUT for a parameter out of range (message names it; more
 * than MHF_SYNTHETIC_NPTS_MAX samples is one), MHF_ENOMEM. Cost O(npts). */
MHF_API int mhf_record_synthetic(const mhf_synthetic *p, mhf_record **out, mhf_error *err);

/* Allocate an empty record of npts samples (zeroed; npts may be 0, then
 * a is NULL), dt > 0. NULL on failure (MHF_EUSAGE for a bad dt or npts >
 * MHF_RECORD_NPTS_MAX, MHF_ENOMEM). */
MHF_API mhf_record *mhf_record_create(size_t npts, double dt, mhf_error *err);

/* NULL is harmless. */
MHF_API void mhf_record_destroy(mhf_record *r);

#ifdef __cplusplus
}
#endif
#endif
