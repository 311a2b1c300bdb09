/* case_yaml.h - the case reader's YAML rigour for other input files of the
 * library (the spectrum SPEC of src/design/spec.c): the same text checks
 * and limits before a document is built, the same scalar and mapping
 * readers (unknown keys are errors with a "did you mean", every error at
 * FILE:LINE:COL) and the case's `excitation` section. Internal (mhf__);
 * the only other file that sees libfyaml's nodes. */
#ifndef MHF_CASE_YAML_H
#define MHF_CASE_YAML_H

#include <stddef.h>

#include "mhf/case.h"
#include "mhf/error.h"

struct fy_document;
struct fy_node;

typedef struct mhf__yloc {
  long line, col;
} mhf__yloc;

/* What every reader gets: the file named in messages, the error record,
 * the record search path (for excitations). */
typedef struct mhf__yctx {
  const char *file;
  mhf_error *err;
  const mhf_case_options *opt;
} mhf__yctx;

typedef struct mhf__ykeyval {
  const char *key;
  struct fy_node *val; /* NULL when absent */
  mhf__yloc at;        /* where the key is */
} mhf__ykeyval;

/* Check the text (UTF-8, nesting, list sizes, aliases, one document:
 * the case file's limits) and build the document: *doc (fy_document_destroy
 * it), or MHF_EINPUT with the place of the problem (name:line:col; the
 * limits' messages say "the case file"), MHF_ENOMEM. */
int mhf__yaml_load(const char *name, const char *text, size_t len, struct fy_document **doc,
                   mhf_error *err);
/* The same, the limits' messages saying "the <kind> file" ("suite": the
 * suite reader, src/suite/suite_file.c). */
int mhf__yaml_load_kind(const char *name, const char *kind, const char *text, size_t len,
                        struct fy_document **doc, mhf_error *err);
struct fy_node *mhf__yaml_root(struct fy_document *doc);
mhf__yloc mhf__yaml_loc(struct fy_node *n, mhf__yloc fallback);
/* keys: NULL-terminated; out has as many entries (same order) */
int mhf__yaml_mapping(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                      const char *const *keys, mhf__ykeyval *out);
int mhf__yaml_text(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what, char *buf,
                   size_t len);
int mhf__yaml_number(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                     double *out);
/* a whole number in [lo, hi] */
int mhf__yaml_integer(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, const char *what,
                      double lo, double hi, double *out);
/* -1 when n is not a sequence, else its length */
int mhf__yaml_seq_count(struct fy_node *n);
/* the i-th item of a sequence (NULL past the end) */
struct fy_node *mhf__yaml_seq_item(struct fy_node *n, int i);
/* 1 when n is a scalar spelling s */
int mhf__yaml_is(struct fy_node *n, const char *s);
/* The case's `excitation` section (ground or synthetic, docs/case-format.md)
 * into cs->record, cs->excitation (and cs->synthetic); cs->model must exist
 * (its r takes `direction`). Relative records start at dir. */
int mhf__yaml_excitation(const mhf__yctx *c, struct fy_node *n, mhf__yloc at, mhf_case *cs,
                         const char *dir);

#endif
