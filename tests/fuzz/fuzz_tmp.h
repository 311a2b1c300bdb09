/* fuzz_tmp.h - the private scratch folder of a fuzz target that reads
 * files: made once (mkdtemp under /tmp), removed with its contents at exit;
 * and whole-file writes into it. */
#ifndef MHF_FUZZ_TMP_H
#define MHF_FUZZ_TMP_H

#include <ftw.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/stat.h>

static char fuzz_dir[64];

static int fuzz_rm_entry(const char *p, const struct stat *st, int flag, struct FTW *f) {
  (void)st, (void)flag, (void)f;
  return remove(p);
}

static void fuzz_cleanup(void) {
  if (fuzz_dir[0])
    nftw(fuzz_dir, fuzz_rm_entry, 8, FTW_DEPTH | FTW_PHYS);
}

/* fuzz_dir = /tmp/mhf-fuzz-<name>-XXXXXX, removed at exit; traps on failure */
static void fuzz_make_dir(const char *name) {
  snprintf(fuzz_dir, sizeof fuzz_dir, "/tmp/mhf-fuzz-%s-XXXXXX", name);
  if (!mkdtemp(fuzz_dir))
    __builtin_trap();
  atexit(fuzz_cleanup);
}

/* 0, or -1 when the file cannot be written whole */
static int fuzz_write_file(const char *path, const void *data, size_t size) {
  FILE *fp = fopen(path, "wb");
  if (!fp)
    return -1;
  size_t w = size ? fwrite(data, 1, size, fp) : 0;
  return fclose(fp) == 0 && w == size ? 0 : -1;
}

#endif
