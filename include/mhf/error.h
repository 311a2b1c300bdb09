/* mhf/error.h - the caller-owned error record and the status codes.
 *
 * Every libmhf function that can fail returns an int status (MHF_OK == 0,
 * otherwise one of the negative codes below) and, when given a non-NULL
 * mhf_error, fills it with a message and, for input files, the file, line
 * and column. The library never prints, exits or aborts.
 */
#ifndef MHF_ERROR_H
#define MHF_ERROR_H

#include "mhf/export.h"

#include <stddef.h>

#ifdef __cplusplus
extern "C" {
#endif

/* X-macro list: name, value, short description. */
#define MHF_STATUS_LIST(X)                                   \
  X(MHF_OK, 0, "success")                                    \
  X(MHF_EINPUT, -1, "invalid input")                         \
  X(MHF_EUSAGE, -2, "invalid usage")                         \
  X(MHF_ENOMEM, -3, "out of memory")                         \
  X(MHF_EIO, -4, "input/output error")                       \
  X(MHF_ESINGULAR, -5, "singular or ill-conditioned system") \
  X(MHF_ENUMERIC, -6, "numerical failure")                   \
  X(MHF_EUNSUPPORTED, -7, "not supported")                   \
  X(MHF_EINTERNAL, -8, "internal error")

typedef enum mhf_status {
#define MHF__ENUM(name, value, text) name = value,
  MHF_STATUS_LIST(MHF__ENUM)
#undef MHF__ENUM
} mhf_status;

#define MHF_ERROR_FILE_MAX 1024
#define MHF_ERROR_MESSAGE_MAX 1024

/* What a status is about, when a caller may act on it (MHF_DETAIL_NONE
 * otherwise): a free-floating model (a singular stiffness: the structure
 * is not fixed to the ground), reported by the linear solves at W = 0. */
typedef enum mhf_error_detail { MHF_DETAIL_NONE = 0, MHF_DETAIL_FREE_FLOATING } mhf_error_detail;

typedef struct mhf_error {
  int code;                            /* an mhf_status */
  int detail;                          /* an mhf_error_detail */
  char file[MHF_ERROR_FILE_MAX];       /* input file the error is about, "" if none */
  long line;                           /* 1-based line in that file, 0 if unknown */
  long col;                            /* 1-based column, 0 if unknown */
  char message[MHF_ERROR_MESSAGE_MAX]; /* one line, no trailing newline */
} mhf_error;

/* Short description of a status code; never NULL. */
MHF_API const char *mhf_status_string(int code);

/* Reset err to MHF_OK with empty fields (detail NONE). err may be NULL. */
MHF_API void mhf_error_clear(mhf_error *err);

/* Fill err (may be NULL; detail NONE) and return code. file may be NULL.
 * printf-style. */
MHF_API int mhf_error_set(mhf_error *err, int code, const char *file, long line, long col,
                          const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 6, 7)))
#endif
    ;

/* Format "FILE:LINE:COL: message" (or just the message when there is no
 * file) into buf of size len. Returns buf. */
MHF_API char *mhf_error_format(const mhf_error *err, char *buf, size_t len);

#ifdef __cplusplus
}
#endif
#endif
