/* util.h - small internal helpers shared by the library's modules: those
 * the tool uses too (src/tool/tool.h) and big work arrays. Internal: not
 * part of the public API. */
#ifndef MHF_UTIL_H
#define MHF_UTIL_H

#include <stddef.h>
#include <stdio.h>

#include "mhf/error.h"

#include "tool/tool.h"

/* malloc for big work arrays (matrices of large models, spectra): the
 * 2 MB-aligned interior of a block of 4 MB or more is offered to
 * transparent huge pages (madvise), one page fault per 2 MB instead of
 * 512 (faults are dear on virtual machines). Free with free(). */
void *mhf__malloc_big(size_t size);

/* The piecewise-linear interpolant of the table (x[k], y[k]), k < n, x
 * increasing, at v: 0 outside [x[0], x[n-1]] or when n < 2. Cost O(log n). */
double mhf__interp_table(const double *x, const double *y, size_t n, double v);

#endif
