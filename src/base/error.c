/* error.c - status strings and the error record (see mhf/error.h). */
#include "mhf/error.h"

#include <stdarg.h>
#include <stdio.h>
#include <string.h>

const char *mhf_status_string(int code) {
  switch (code) {
#define MHF__CASE(name, value, text) \
  case value:                        \
    return text;
    MHF_STATUS_LIST(MHF__CASE)
#undef MHF__CASE
  default:
    return "unknown status";
  }
}

void mhf_error_clear(mhf_error *err) {
  if (!err)
    return;
  err->code = MHF_OK;
  err->detail = MHF_DETAIL_NONE;
  err->file[0] = '\0';
  err->line = 0;
  err->col = 0;
  err->message[0] = '\0';
}

int mhf_error_set(mhf_error *err, int code, const char *file, long line, long col, const char *fmt,
                  ...) {
  if (!err)
    return code;
  err->code = code;
  err->detail = MHF_DETAIL_NONE;
  snprintf(err->file, sizeof err->file, "%s", file ? file : "");
  err->line = line;
  err->col = col;
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(err->message, sizeof err->message, fmt, ap);
  va_end(ap);
  /* keep the message on one line */
  for (char *p = err->message; *p; p++)
    if (*p == '\n' || *p == '\r')
      *p = ' ';
  return code;
}

char *mhf_error_format(const mhf_error *err, char *buf, size_t len) {
  if (!buf || len == 0)
    return buf;
  if (!err) {
    buf[0] = '\0';
    return buf;
  }
  if (err->file[0] && err->line > 0)
    snprintf(buf, len, "%s:%ld:%ld: %s", err->file, err->line, err->col > 0 ? err->col : 1,
             err->message);
  else if (err->file[0])
    snprintf(buf, len, "%s: %s", err->file, err->message);
  else
    snprintf(buf, len, "%s", err->message);
  return buf;
}
