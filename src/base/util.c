/* util.c - internal helpers (see util.h). */
#define _GNU_SOURCE /* renameat2, RENAME_EXCHANGE (Linux) */
#include "util.h"

#include <errno.h>
#include <fcntl.h>
#include <locale.h>
#include <stdatomic.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

int mhf__parse_double(const char *s, double *out, size_t *used) {
  /* scan the C-locale syntax ourselves, then let strtod convert with the
   * decimal point the current locale expects (the cJSON approach): correct
   * rounding from the C library, no dependence on the user's locale */
  size_t i = 0, digits = 0;
  if (s[i] == '+' || s[i] == '-')
    i++;
  while (s[i] >= '0' && s[i] <= '9')
    i++, digits++;
  size_t dot = (size_t)-1;
  if (s[i] == '.') {
    dot = i;
    i++;
    while (s[i] >= '0' && s[i] <= '9')
      i++, digits++;
  }
  if (digits == 0)
    return -1;
  if (s[i] == 'e' || s[i] == 'E') {
    size_t j = i + 1;
    if (s[j] == '+' || s[j] == '-')
      j++;
    if (s[j] >= '0' && s[j] <= '9') {
      while (s[j] >= '0' && s[j] <= '9')
        j++;
      i = j;
    }
  }
  char buf[128];
  char *heap = NULL, *b = buf;
  if (i + 1 > sizeof buf) {
    heap = malloc(i + 1);
    if (!heap)
      return -1;
    b = heap;
  }
  memcpy(b, s, i);
  b[i] = '\0';
  if (dot != (size_t)-1) {
    const struct lconv *lc = localeconv();
    char dp = lc && lc->decimal_point && lc->decimal_point[0] ? lc->decimal_point[0] : '.';
    b[dot] = dp;
  }
  char *end = NULL;
  errno = 0;
  double v = strtod(b, &end);
  int ok = end == b + i;
  free(heap);
  if (!ok)
    return -1;
  *out = v;
  *used = i;
  return 0;
}

static size_t edit_distance(const char *a, const char *b) {
  size_t la = strlen(a), lb = strlen(b);
  if (la > 64 || lb > 64)
    return (size_t)-1;
  /* optimal string alignment distance: a swap of neighbours counts as one
   * edit, the commonest typo ("mfh" for "mhf") */
  size_t pp[65], prev[65], cur[65];
  for (size_t j = 0; j <= lb; j++)
    prev[j] = pp[j] = j;
  for (size_t i = 1; i <= la; i++) {
    cur[0] = i;
    for (size_t j = 1; j <= lb; j++) {
      size_t sub = prev[j - 1] + (a[i - 1] != b[j - 1]);
      size_t del = prev[j] + 1, ins = cur[j - 1] + 1;
      size_t d = sub < del ? (sub < ins ? sub : ins) : (del < ins ? del : ins);
      if (i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] && pp[j - 2] + 1 < d)
        d = pp[j - 2] + 1;
      cur[j] = d;
    }
    memcpy(pp, prev, (lb + 1) * sizeof(size_t));
    memcpy(prev, cur, (lb + 1) * sizeof(size_t));
  }
  return prev[lb];
}

const char *mhf__closest(const char *word, const char *const *cands, size_t n) {
  size_t best = (size_t)-1;
  const char *bw = NULL;
  for (size_t k = 0; k < n; k++) {
    size_t d = edit_distance(word, cands[k]);
    if (d < best) {
      best = d;
      bw = cands[k];
    }
  }
  size_t len = strlen(word);
  size_t lim = len / 3 > 1 ? len / 3 : 1;
  if (len >= 4 && lim < 2)
    lim = 2;
  return best <= lim ? bw : NULL;
}

int mhf__read_file(const char *path, size_t max_bytes, char **text, size_t *len, mhf_error *err) {
  FILE *fp = fopen(path, "rb");
  if (!fp)
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "cannot open: %s", strerror(errno));
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap + 1);
  if (!buf) {
    fclose(fp);
    return mhf_error_set(err, MHF_ENOMEM, path, 0, 0, "out of memory reading the file");
  }
  for (;;) {
    if (n == cap) {
      if (cap >= max_bytes) {
        free(buf);
        fclose(fp);
        return mhf_error_set(err, MHF_EINPUT, path, 0, 0, "the file is larger than %zu bytes",
                             max_bytes);
      }
      size_t nc = cap * 2 > max_bytes ? max_bytes : cap * 2;
      char *nb = realloc(buf, nc + 1);
      if (!nb) {
        free(buf);
        fclose(fp);
        return mhf_error_set(err, MHF_ENOMEM, path, 0, 0, "out of memory reading the file");
      }
      buf = nb;
      cap = nc;
    }
    size_t got = fread(buf + n, 1, cap - n, fp);
    n += got;
    if (got == 0) {
      if (ferror(fp)) {
        int e = errno;
        free(buf);
        fclose(fp);
        return mhf_error_set(err, MHF_EIO, path, 0, 0, "read error: %s", strerror(e));
      }
      break;
    }
  }
  fclose(fp);
  buf[n] = '\0';
  *text = buf;
  *len = n;
  return MHF_OK;
}

void mhf__dirname(const char *path, char *out, size_t len) {
  const char *slash = strrchr(path, '/');
  if (!slash) {
    snprintf(out, len, ".");
    return;
  }
  size_t l = (size_t)(slash - path);
  if (l == 0)
    l = 1; /* "/file" -> "/" */
  if (l >= len)
    l = len - 1;
  memcpy(out, path, l);
  out[l] = '\0';
}

/* Temporary files open now, for mhf__atomic_remove_all. Lock-free atomic
 * pointers, the only objects besides volatile sig_atomic_t that a signal
 * handler may read; a slot is claimed before the file exists and released
 * after it is gone, so the handler never misses one. */
#define AFILE_SLOTS 16
static _Atomic(mhf__afile *) afile_open[AFILE_SLOTS];

static void afile_track(mhf__afile *f) {
  for (size_t k = 0; k < AFILE_SLOTS; k++) {
    mhf__afile *none = NULL;
    if (atomic_compare_exchange_strong(&afile_open[k], &none, f))
      return;
  }
}

static void afile_untrack(mhf__afile *f) {
  for (size_t k = 0; k < AFILE_SLOTS; k++) {
    mhf__afile *mine = f;
    atomic_compare_exchange_strong(&afile_open[k], &mine, NULL);
  }
}

void mhf__atomic_remove_all(void) {
  for (size_t k = 0; k < AFILE_SLOTS; k++) {
    mhf__afile *f = atomic_load(&afile_open[k]);
    if (f)
      unlink(f->tmp);
  }
}

int mhf__atomic_open(mhf__afile *f, const char *path, mhf_error *err) {
  f->fp = NULL;
  snprintf(f->path, sizeof f->path, "%s", path);
  snprintf(f->tmp, sizeof f->tmp, "%s.tmp.%ld", path, (long)getpid());
  afile_track(f);
  f->fp = fopen(f->tmp, "w");
  if (!f->fp) {
    int e = errno;
    afile_untrack(f);
    return mhf_error_set(err, MHF_EIO, path, 0, 0, "cannot write: %s", strerror(e));
  }
  return MHF_OK;
}

/* rename(tmp, path), atomically replacing path. Over an existing file,
 * ext4 (auto_da_alloc) makes rename allocate and write out the new file's
 * blocks there and then, a cost proportional to its size; exchanging the two names
 * (also atomic: a reader sees the old file or the new one) and removing
 * the old one does not. Plain rename where exchange is not supported or
 * there is nothing to replace. */
static int replace_file(const char *tmp, const char *path) {
#ifdef RENAME_EXCHANGE
  struct stat st; /* only a regular file is exchanged (rename refuses a folder) */
  if (lstat(path, &st) == 0 && S_ISREG(st.st_mode) &&
      renameat2(AT_FDCWD, tmp, AT_FDCWD, path, RENAME_EXCHANGE) == 0) {
    unlink(tmp); /* the old file, now under the temporary name */
    return 0;
  }
#endif
  return rename(tmp, path);
}

int mhf__atomic_commit(mhf__afile *f, mhf_error *err) {
  if (!f->fp)
    return mhf_error_set(err, MHF_EIO, f->path, 0, 0, "not open");
  int bad = ferror(f->fp);
  if (fclose(f->fp) != 0)
    bad = 1;
  f->fp = NULL;
  if (bad) {
    remove(f->tmp);
    afile_untrack(f);
    return mhf_error_set(err, MHF_EIO, f->path, 0, 0, "write failed (disk full?)");
  }
  if (replace_file(f->tmp, f->path) != 0) {
    int e = errno;
    remove(f->tmp);
    afile_untrack(f);
    return mhf_error_set(err, MHF_EIO, f->path, 0, 0, "cannot rename into place: %s", strerror(e));
  }
  afile_untrack(f);
  return MHF_OK;
}

void mhf__atomic_abort(mhf__afile *f) {
  if (f->fp) {
    fclose(f->fp);
    f->fp = NULL;
    remove(f->tmp);
  }
  afile_untrack(f);
}

void mhf__advise_huge(void *p, size_t len) {
  const uintptr_t huge = MHF__HUGE_PAGE;
  uintptr_t a = ((uintptr_t)p + huge - 1) & ~(huge - 1);
  uintptr_t b = ((uintptr_t)p + len) & ~(huge - 1);
  if (b > a)
    madvise((void *)a, b - a, MADV_HUGEPAGE); /* advice: failure is harmless */
}

void *mhf__malloc_big(size_t size) {
  void *p = malloc(size);
  if (p && size >= 2 * MHF__HUGE_PAGE)
    mhf__advise_huge(p, size);
  return p;
}

double mhf__interp_table(const double *x, const double *y, size_t n, double v) {
  if (n < 2 || v < x[0] || v > x[n - 1])
    return 0.0;
  size_t lo = 0, hi = n - 1;
  while (hi - lo > 1) {
    size_t mid = (lo + hi) / 2;
    if (x[mid] <= v)
      lo = mid;
    else
      hi = mid;
  }
  double x0 = x[lo], x1 = x[hi], t = x1 > x0 ? (v - x0) / (x1 - x0) : 0.0;
  return y[lo] + t * (y[hi] - y[lo]);
}
