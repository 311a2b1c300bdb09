/* tool.h - the library's internal services that the mhf tool (cli/) also
 * uses: locale-independent number parsing and printing, "did you mean",
 * whole-file reads, paths, atomic output files, BLAS threads. The one
 * internal header the tool includes (CMakeLists.txt names its folder);
 * not part of the public API and not exported by libmhf.so: the tool links
 * libmhf.a. */
#ifndef MHF_TOOL_H
#define MHF_TOOL_H

#include <stddef.h>
#include <stdio.h>

#include "mhf/error.h"

/* Parse a decimal floating-point number at s in the C locale whatever the
 * process locale (digits, sign, '.', exponent; no hex, inf or nan).
 * *used receives the characters consumed. 0 on success, -1 if no number. */
int mhf__parse_double(const char *s, double *out, size_t *used);

/* The shortest decimal that reads back (strtod) as x: no string with
 * fewer significant digits reads back as x (where several of that length
 * do, the one nearest x), in the style of "%.17g" (fixed or exponent
 * notation as %g chooses at precision 17; non-finite values as %.17g):
 * returns its length (at most 24) and NUL-terminates it, but may write
 * anything up to MHF__DTOA_SIZE bytes (fixed-size copies are faster).
 * About 6x faster than printf (src/dtoa.c says how). */
#define MHF__DTOA_SIZE 48
#define MHF__DTOA_LEN 24 /* the longest text */
size_t mhf__dtoa(double x, char *out);
/* mhf__dtoa to a stream. */
void mhf__put_double(FILE *fp, double x);

/* Offer the 2 MB-aligned pages inside [p, p + len) to transparent huge
 * pages (madvise MADV_HUGEPAGE: advice only, a no-op where THP is off). */
#define MHF__HUGE_PAGE ((size_t)2 << 20)
void mhf__advise_huge(void *p, size_t len);

/* The candidate closest to `word` by edit distance when close enough to be
 * a likely typo (distance <= max(1, len/3)), else NULL. */
const char *mhf__closest(const char *word, const char *const *cands, size_t n);

/* Read a whole file (at most max_bytes) into a NUL-terminated buffer. */
int mhf__read_file(const char *path, size_t max_bytes, char **text, size_t *len, mhf_error *err);

/* Folder part of a path ("." when it has none). */
void mhf__dirname(const char *path, char *out, size_t len);

/* Write-to-temporary, rename-on-close files: mhf__atomic_open opens
 * "<path>.tmp.<pid>", mhf__atomic_commit flushes, closes and renames it to
 * path, mhf__atomic_abort closes and removes it. */
typedef struct mhf__afile {
  FILE *fp;
  char path[4096];
  char tmp[4200];
} mhf__afile;
int mhf__atomic_open(mhf__afile *f, const char *path, mhf_error *err);
int mhf__atomic_commit(mhf__afile *f, mhf_error *err);
void mhf__atomic_abort(mhf__afile *f);

/* Remove the temporary file of every mhf__afile open now (at most 16 are
 * tracked; open registers, commit and abort release). Async-signal-safe
 * (only unlink), for the CLI's SIGINT/SIGTERM handler: an interrupted run
 * leaves no partial file. The one piece of process-wide state in the
 * library, and only the CLI uses it. */
void mhf__atomic_remove_all(void);

/* Set OpenBLAS's number of threads (nthreads <= 0: leave it) and return
 * the previous one (0 when the BLAS is not OpenBLAS, then a no-op); one
 * thread also stops the idle worker threads, which would spin on the other
 * cores. Process policy: for the tool, not the library (src/base/la.c). */
int mhf__blas_threads(int nthreads);

#endif
