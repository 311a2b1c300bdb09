/* design_yaml.c - the designed case file (mhf/design.h): the case's own
 * text with each designed `gain:` value and the record path spliced in
 * place, so that comments, layout and every other key stay as written and
 * `mhf run` reads the same case with the new gains. */
#include <libfyaml.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "base/util.h"
#include "case/case_yaml.h"
#include "mhf/design.h"

typedef struct splice {
  size_t from, to; /* bytes of the original replaced */
  char text[MHF_RECORD_PATH_MAX * 2 + 8];
} splice;

static int scalar_span(struct fy_node *n, size_t *from, size_t *to) {
  if (!n || fy_node_get_type(n) != FYNT_SCALAR)
    return -1;
  struct fy_token *t = fy_node_get_scalar_token(n);
  const struct fy_mark *a = t ? fy_token_start_mark(t) : NULL, *b = t ? fy_token_end_mark(t) : NULL;
  if (!a || !b || b->input_pos < a->input_pos)
    return -1;
  *from = a->input_pos;
  *to = b->input_pos;
  return 0;
}

static struct fy_node *key_of(struct fy_node *map, const char *key) {
  return map && fy_node_get_type(map) == FYNT_MAPPING
             ? fy_node_mapping_lookup_by_string(map, key, strlen(key))
             : NULL;
}

static int by_pos(const void *x, const void *y) {
  const splice *a = x, *b = y;
  return a->from < b->from ? -1 : a->from > b->from;
}

/* a YAML double-quoted string */
static void quoted(const char *s, char *out, size_t len) {
  size_t k = 0;
  if (len < 3)
    return;
  out[k++] = '"';
  for (; *s && k + 3 < len; s++) {
    if (*s == '"' || *s == '\\')
      out[k++] = '\\';
    out[k++] = *s;
  }
  out[k++] = '"';
  out[k] = '\0';
}

int mhf_design_case_text(const char *name, const char *text, size_t len, const mhf_model *m,
                         const double *shape, const double *gains, const char *record_path,
                         char **out, size_t *outlen, mhf_error *err) {
  *out = NULL;
  *outlen = 0;
  mhf_error_clear(err);
  struct fy_document *doc = NULL;
  int rc = mhf__yaml_load(name, text, len, &doc, err);
  if (rc)
    return rc;
  struct fy_node *root = mhf__yaml_root(doc);
  struct fy_node *dl = key_of(root, "dampers");
  size_t nd = m->nd, ns = 0;
  splice *sp = calloc(nd + 2, sizeof *sp);
  if (!sp) {
    fy_document_destroy(doc);
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  }
  if (mhf__yaml_seq_count(dl) != (int)nd)
    rc = mhf_error_set(err, MHF_EINPUT, name, 1, 1, "the case text does not match its model");
  for (size_t j = 0; j < nd && !rc; j++) {
    if (!(shape[j] > 0))
      continue;
    struct fy_node *g = key_of(mhf__yaml_seq_item(dl, (int)j), "gain");
    if (scalar_span(g, &sp[ns].from, &sp[ns].to)) {
      rc = mhf_error_set(err, MHF_EINPUT, name, 1, 1, "damper %s has no gain value to replace",
                         m->dampers[j].name);
      break;
    }
    mhf__dtoa(gains[j], sp[ns].text);
    ns++;
  }
  struct fy_node *rec = key_of(key_of(key_of(root, "excitation"), "ground"), "record");
  if (!rc && record_path && rec && !scalar_span(rec, &sp[ns].from, &sp[ns].to)) {
    quoted(record_path, sp[ns].text, sizeof sp[ns].text);
    ns++;
  }
  fy_document_destroy(doc);
  if (rc) {
    free(sp);
    return rc;
  }
  qsort(sp, ns, sizeof *sp, by_pos);
  size_t cap = len + 1;
  for (size_t k = 0; k < ns; k++)
    cap += strlen(sp[k].text);
  char *o = malloc(cap);
  if (!o) {
    free(sp);
    return mhf_error_set(err, MHF_ENOMEM, name, 0, 0, "out of memory");
  }
  size_t at = 0, w = 0;
  for (size_t k = 0; k < ns; k++) {
    memcpy(o + w, text + at, sp[k].from - at);
    w += sp[k].from - at;
    size_t l = strlen(sp[k].text);
    memcpy(o + w, sp[k].text, l);
    w += l;
    at = sp[k].to;
  }
  memcpy(o + w, text + at, len - at);
  w += len - at;
  o[w] = '\0';
  free(sp);
  *out = o;
  *outlen = w;
  return MHF_OK;
}
