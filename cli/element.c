/* cli_element.c - `mhf element`: one damper driven by a prescribed
 * deformation (MODEL.md 2, E2-E7; the element driver of mhf/element.h),
 * and its describing function (mhf/describe.h).
 *
 * The deformation is a formula of t (a small safe expression language,
 * evaluated with its exact derivative by forward-mode differentiation, so
 * mhf_element_step_cubic locates the peaks on the cubic) or a CSV of
 * t, delta (rates by the three-point formula on the given grid). */
#include <ctype.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "mhf/describe.h"
#include "mhf/element.h"
#include "tool.h"

static const char *element_help =
    "usage: mhf element LAW [--mu M] [--gain G] [--tau T] [--brace K] [--n-min N]\n"
    "                   [--count C] (--delta EXPR [--duration D] [--dt H] | --csv FILE)\n"
    "                   [-o DIR] [--plot]\n"
    "       mhf element LAW [...] --describe [--freq LIST] [--amplitude LIST]\n"
    "\n"
    "One damper driven by a prescribed deformation delta(t): DIR/element.csv with\n"
    "columns t, delta, P (prior local peak, E4), N (contact force per device),\n"
    "f (force of all devices).\n"
    "\n"
    "  LAW               mhf, reid, coulomb, viscous or off\n"
    "  --mu M            friction coefficient (default 0.2)\n"
    "  --gain G          mhf: g; reid: e; coulomb: N; viscous: c (default 1)\n"
    "  --tau T           actuator time constant, s (E6; default 0)\n"
    "  --brace K         connector stiffness k_b per device (E7; default rigid)\n"
    "  --n-min N         floor of the contact force (default 0)\n"
    "  --count C         identical devices in parallel (default 1)\n"
    "  --delta EXPR      the deformation as a formula of t, e.g.\n"
    "                    'sin(2*pi*t)*exp(-0.2*t)': numbers, t, pi, e, + - * / ^,\n"
    "                    parentheses, sin cos tan exp log sqrt abs sinh cosh tanh,\n"
    "                    min(a,b) max(a,b) pow(a,b)\n"
    "  --duration D      seconds (default 5)\n"
    "  --dt H            output step (default duration / 4000)\n"
    "  --csv FILE        the deformation as CSV rows t, delta (t increasing, a header\n"
    "                    line and # comments allowed)\n"
    "  -o, --output DIR  output folder (default out/element)\n"
    "  --plot            also draw the loop, P[delta] and the forces (PNG and SVG)\n"
    "  --describe        print the describing function instead, as CSV on stdout:\n"
    "                    freq_hz,amplitude,k_real,k_imag with delta = d0 sin(W t) driven\n"
    "                    to a periodic state and k = first harmonic of f / d0\n"
    "  --freq LIST       frequencies, Hz, comma-separated (default 1)\n"
    "  --amplitude LIST  amplitudes d0, comma-separated (default 1)\n";

/* ---------------------------------------------------------------------- */
/* expressions: parsed once into a tree, evaluated with the derivative     */

typedef enum {
  X_NUM,
  X_T,
  X_NEG,
  X_ADD,
  X_SUB,
  X_MUL,
  X_DIV,
  X_POW,
  X_SIN,
  X_COS,
  X_TAN,
  X_EXP,
  X_LOG,
  X_SQRT,
  X_ABS,
  X_SINH,
  X_COSH,
  X_TANH,
  X_MIN,
  X_MAX
} xop;

typedef struct xnode {
  xop op;
  double v;
  int a, b; /* children (indices), -1 none */
} xnode;

#define XMAX_NODES 4096
#define XMAX_DEPTH 200

typedef struct xparser {
  const char *s;
  size_t pos;
  xnode *nodes;
  int n;
  int depth;
  char msg[256];
  size_t col; /* 1-based column of the error */
} xparser;

static int x_fail(xparser *p, size_t at, const char *fmt, const char *arg) {
  if (!p->msg[0]) {
    snprintf(p->msg, sizeof p->msg, fmt, arg ? arg : "");
    p->col = at + 1;
  }
  return -1;
}

static int x_node(xparser *p, xop op, double v, int a, int b) {
  if (p->n >= XMAX_NODES)
    return x_fail(p, p->pos, "the expression is too long%s", "");
  p->nodes[p->n] = (xnode){op, v, a, b};
  return p->n++;
}

static void x_space(xparser *p) {
  while (p->s[p->pos] && isspace((unsigned char)p->s[p->pos]))
    p->pos++;
}

static int x_expr(xparser *p);

static const struct {
  const char *name;
  xop op;
  int nargs;
} x_funcs[] = {{"sin", X_SIN, 1},   {"cos", X_COS, 1},   {"tan", X_TAN, 1}, {"exp", X_EXP, 1},
               {"log", X_LOG, 1},   {"sqrt", X_SQRT, 1}, {"abs", X_ABS, 1}, {"sinh", X_SINH, 1},
               {"cosh", X_COSH, 1}, {"tanh", X_TANH, 1}, {"min", X_MIN, 2}, {"max", X_MAX, 2},
               {"pow", X_POW, 2}};

static int x_primary(xparser *p) {
  x_space(p);
  size_t at = p->pos;
  char c = p->s[at];
  if (isdigit((unsigned char)c) || c == '.') {
    double v;
    size_t used = 0;
    if (mhf__parse_double(p->s + at, &v, &used) != 0 || used == 0)
      return x_fail(p, at, "not a number%s", "");
    if (!isfinite(v))
      return x_fail(p, at, "number out of range%s", "");
    p->pos += used;
    return x_node(p, X_NUM, v, -1, -1);
  }
  if (c == '(') {
    p->pos++;
    int e = x_expr(p);
    if (e < 0)
      return -1;
    x_space(p);
    if (p->s[p->pos] != ')')
      return x_fail(p, p->pos, "expected ')'%s", "");
    p->pos++;
    return e;
  }
  if (isalpha((unsigned char)c) || c == '_') {
    char name[32];
    size_t k = 0;
    while (isalnum((unsigned char)p->s[p->pos]) || p->s[p->pos] == '_') {
      if (k + 1 < sizeof name)
        name[k++] = p->s[p->pos];
      p->pos++;
    }
    name[k] = '\0';
    if (strcmp(name, "t") == 0)
      return x_node(p, X_T, 0, -1, -1);
    if (strcmp(name, "pi") == 0)
      return x_node(p, X_NUM, M_PI, -1, -1);
    if (strcmp(name, "e") == 0)
      return x_node(p, X_NUM, M_E, -1, -1);
    for (size_t f = 0; f < sizeof x_funcs / sizeof *x_funcs; f++) {
      if (strcmp(name, x_funcs[f].name) != 0)
        continue;
      x_space(p);
      if (p->s[p->pos] != '(')
        return x_fail(p, p->pos, "expected '(' after %s", x_funcs[f].name);
      p->pos++;
      int a = x_expr(p), b = -1;
      if (a < 0)
        return -1;
      x_space(p);
      if (x_funcs[f].nargs == 2) {
        if (p->s[p->pos] != ',')
          return x_fail(p, p->pos, "%s takes two arguments: expected ','", x_funcs[f].name);
        p->pos++;
        if ((b = x_expr(p)) < 0)
          return -1;
        x_space(p);
      }
      if (p->s[p->pos] == ',')
        return x_fail(p, p->pos, "%s takes one argument", x_funcs[f].name);
      if (p->s[p->pos] != ')')
        return x_fail(p, p->pos, "expected ')'%s", "");
      p->pos++;
      return x_node(p, x_funcs[f].op, 0, a, b);
    }
    return x_fail(p, at,
                  "unknown name '%s' (t, pi, e, sin cos tan exp log sqrt abs sinh cosh tanh "
                  "min max pow)",
                  name);
  }
  if (c == '\0')
    return x_fail(p, at, "the expression ends too early%s", "");
  char ch[2] = {c, '\0'};
  return x_fail(p, at, "unexpected '%s'", ch);
}

static int x_unary(xparser *p);

/* power is right-associative and binds tighter than unary minus: -2^2 = -4 */
static int x_power(xparser *p) {
  int a = x_primary(p);
  if (a < 0)
    return -1;
  x_space(p);
  if (p->s[p->pos] == '^') {
    if (++p->depth > XMAX_DEPTH)
      return x_fail(p, p->pos, "the expression nests too deeply%s", "");
    p->pos++;
    int b = x_unary(p);
    p->depth--;
    if (b < 0)
      return -1;
    return x_node(p, X_POW, 0, a, b);
  }
  return a;
}

static int x_unary(xparser *p) {
  x_space(p);
  char c = p->s[p->pos];
  if (c == '-' || c == '+') {
    if (++p->depth > XMAX_DEPTH)
      return x_fail(p, p->pos, "the expression nests too deeply%s", "");
    p->pos++;
    int a = x_unary(p);
    p->depth--;
    if (a < 0)
      return -1;
    return c == '-' ? x_node(p, X_NEG, 0, a, -1) : a;
  }
  return x_power(p);
}

static int x_term(xparser *p) {
  int a = x_unary(p);
  while (a >= 0) {
    x_space(p);
    char c = p->s[p->pos];
    if (c != '*' && c != '/')
      break;
    p->pos++;
    int b = x_unary(p);
    if (b < 0)
      return -1;
    a = x_node(p, c == '*' ? X_MUL : X_DIV, 0, a, b);
  }
  return a;
}

static int x_expr(xparser *p) {
  if (++p->depth > XMAX_DEPTH)
    return x_fail(p, p->pos, "the expression nests too deeply%s", "");
  int a = x_term(p);
  while (a >= 0) {
    x_space(p);
    char c = p->s[p->pos];
    if (c != '+' && c != '-')
      break;
    p->pos++;
    int b = x_term(p);
    if (b < 0)
      return -1;
    a = x_node(p, c == '+' ? X_ADD : X_SUB, 0, a, b);
  }
  p->depth--;
  return a;
}

/* value and derivative with respect to t (forward mode) */
typedef struct dual {
  double v, d;
} dual;

static dual x_eval(const xnode *nd, int i, double t) {
  const xnode *x = &nd[i];
  dual a = {0, 0}, b = {0, 0}, r = {0, 0};
  if (x->a >= 0)
    a = x_eval(nd, x->a, t);
  if (x->b >= 0)
    b = x_eval(nd, x->b, t);
  switch (x->op) {
  case X_NUM:
    r = (dual){x->v, 0};
    break;
  case X_T:
    r = (dual){t, 1};
    break;
  case X_NEG:
    r = (dual){-a.v, -a.d};
    break;
  case X_ADD:
    r = (dual){a.v + b.v, a.d + b.d};
    break;
  case X_SUB:
    r = (dual){a.v - b.v, a.d - b.d};
    break;
  case X_MUL:
    r = (dual){a.v * b.v, a.d * b.v + a.v * b.d};
    break;
  case X_DIV:
    r = (dual){a.v / b.v, (a.d * b.v - a.v * b.d) / (b.v * b.v)};
    break;
  case X_POW:
    r.v = pow(a.v, b.v);
    if (b.d == 0.0)
      r.d = b.v == 0.0 ? 0.0 : b.v * pow(a.v, b.v - 1.0) * a.d; /* also a <= 0 */
    else
      r.d = r.v * (b.d * log(a.v) + b.v * a.d / a.v);
    break;
  case X_SIN:
    r = (dual){sin(a.v), cos(a.v) * a.d};
    break;
  case X_COS:
    r = (dual){cos(a.v), -sin(a.v) * a.d};
    break;
  case X_TAN: {
    double c = cos(a.v);
    r = (dual){tan(a.v), a.d / (c * c)};
    break;
  }
  case X_EXP:
    r.v = exp(a.v);
    r.d = r.v * a.d;
    break;
  case X_LOG:
    r = (dual){log(a.v), a.d / a.v};
    break;
  case X_SQRT:
    r.v = sqrt(a.v);
    r.d = a.d == 0.0 ? 0.0 : a.d / (2 * r.v);
    break;
  case X_ABS:
    r = (dual){fabs(a.v), a.v > 0 ? a.d : a.v < 0 ? -a.d : 0.0};
    break;
  case X_SINH:
    r = (dual){sinh(a.v), cosh(a.v) * a.d};
    break;
  case X_COSH:
    r = (dual){cosh(a.v), sinh(a.v) * a.d};
    break;
  case X_TANH: {
    double th = tanh(a.v);
    r = (dual){th, (1 - th * th) * a.d};
    break;
  }
  case X_MIN:
    r = a.v <= b.v ? a : b;
    break;
  case X_MAX:
    r = a.v >= b.v ? a : b;
    break;
  }
  return r;
}

typedef struct xprog {
  xnode nodes[XMAX_NODES];
  int root;
} xprog;

/* 0, or prints "mhf: --delta: column C: message" and returns 2 */
static int x_compile(const char *s, xprog *pr) {
  if (strlen(s) > 10000)
    return cli_usage_error("element: --delta: the expression is longer than 10000 characters");
  xparser p;
  memset(&p, 0, sizeof p);
  p.s = s;
  p.nodes = pr->nodes;
  int r = x_expr(&p);
  if (r >= 0) {
    x_space(&p);
    if (p.s[p.pos] != '\0') {
      char ch[2] = {p.s[p.pos], '\0'};
      r = x_fail(&p, p.pos, "unexpected '%s' (an operator is missing?)", ch);
    }
  }
  if (r < 0) {
    if (strlen(s) <= 80)
      return cli_usage_error("element: --delta '%s': column %zu: %s", s, p.col, p.msg);
    return cli_usage_error("element: --delta: column %zu: %s", p.col, p.msg);
  }
  pr->root = r;
  return 0;
}

/* ---------------------------------------------------------------------- */
/* arguments                                                               */

static int parse_num(const char *opt, const char *s, double *v) {
  size_t used = 0;
  if (!s || mhf__parse_double(s, v, &used) != 0 || s[used] != '\0' || !isfinite(*v))
    return cli_usage_error("element: %s needs a number, not '%s'", opt, s ? s : "");
  return 0;
}

#define LIST_MAX 1000

/* comma-separated positive numbers */
static int parse_list(const char *opt, const char *s, double *v, size_t *n) {
  *n = 0;
  if (!s || !*s)
    return cli_usage_error("element: %s needs a comma-separated list of numbers", opt);
  const char *q = s;
  for (;;) {
    while (isspace((unsigned char)*q))
      q++;
    size_t used = 0;
    double x;
    if (mhf__parse_double(q, &x, &used) != 0 || !isfinite(x))
      return cli_usage_error("element: %s: '%s' at column %zu is not a number", opt, s,
                             (size_t)(q - s) + 1);
    if (!(x > 0))
      return cli_usage_error("element: %s: every value must be > 0 (column %zu of '%s')", opt,
                             (size_t)(q - s) + 1, s);
    if (*n >= LIST_MAX)
      return cli_usage_error("element: %s: at most %d values", opt, LIST_MAX);
    v[(*n)++] = x;
    q += used;
    while (isspace((unsigned char)*q))
      q++;
    if (*q == '\0')
      return 0;
    if (*q != ',')
      return cli_usage_error("element: %s: '%s': expected ',' at column %zu", opt, s,
                             (size_t)(q - s) + 1);
    q++;
  }
}

/* ---------------------------------------------------------------------- */
/* CSV input                                                               */

typedef struct series {
  double *t, *d;
  size_t n;
} series;

static int read_csv(const char *path, series *s) {
  memset(s, 0, sizeof s[0]);
  mhf_error err;
  char *text = NULL;
  size_t len = 0;
  if (mhf__read_file(path, (size_t)1 << 30, &text, &len, &err))
    return cli_fail(&err);
  size_t cap = 1024;
  s->t = malloc(cap * sizeof(double));
  s->d = malloc(cap * sizeof(double));
  int code = 0;
  if (!s->t || !s->d) {
    code = cli_usage_error("element: %s: out of memory", path);
    goto out;
  }
  long line = 0;
  int header_ok = 1;
  for (char *p = text; *p;) {
    char *eol = strchr(p, '\n');
    char *next = eol ? eol + 1 : p + strlen(p);
    if (eol)
      *eol = '\0';
    line++;
    char *q = p;
    while (isspace((unsigned char)*q))
      q++;
    char *hash = strchr(q, '#');
    if (hash)
      *hash = '\0';
    size_t l = strlen(q);
    while (l > 0 && isspace((unsigned char)q[l - 1]))
      q[--l] = '\0';
    p = next;
    if (l == 0)
      continue;
    double v[2];
    int nv = 0, bad = 0;
    char *r = q;
    while (*r && nv < 3) {
      while (isspace((unsigned char)*r))
        r++;
      size_t used = 0;
      double x;
      if (mhf__parse_double(r, &x, &used) != 0) {
        bad = 1;
        break;
      }
      if (nv < 2)
        v[nv] = x;
      nv++;
      r += used;
      while (isspace((unsigned char)*r))
        r++;
      if (*r == ',' || *r == ';')
        r++;
      else if (*r != '\0' && !isdigit((unsigned char)*r) && *r != '-' && *r != '+' && *r != '.') {
        bad = 1;
        break;
      }
    }
    if (bad || nv != 2) {
      if (bad && header_ok && s->n == 0) {
        header_ok = 0; /* a header line */
        continue;
      }
      code = cli_usage_error("element: %s:%ld: expected two numbers t, delta", path, line);
      goto out;
    }
    header_ok = 0;
    if (!isfinite(v[0]) || !isfinite(v[1])) {
      code = cli_usage_error("element: %s:%ld: not a finite number", path, line);
      goto out;
    }
    if (s->n > 0 && !(v[0] > s->t[s->n - 1])) {
      code = cli_usage_error("element: %s:%ld: t must increase (%.17g after %.17g)", path, line,
                             v[0], s->t[s->n - 1]);
      goto out;
    }
    if (s->n == cap) {
      cap *= 2;
      double *a = realloc(s->t, cap * sizeof(double)),
             *b = a ? realloc(s->d, cap * sizeof(double)) : NULL;
      if (a)
        s->t = a;
      if (!a || !b) {
        code = cli_usage_error("element: %s: out of memory", path);
        goto out;
      }
      s->d = b;
    }
    s->t[s->n] = v[0];
    s->d[s->n] = v[1];
    s->n++;
  }
  if (s->n < 2)
    code = cli_usage_error("element: %s: needs at least two rows t, delta", path);
out:
  free(text);
  return code;
}

/* rate at sample k: three-point formula on a non-uniform grid */
static double csv_rate(const series *s, size_t k) {
  const double *t = s->t, *d = s->d;
  size_t n = s->n;
  if (n == 2)
    return (d[1] - d[0]) / (t[1] - t[0]);
  size_t a = k == 0 ? 0 : k == n - 1 ? n - 3 : k - 1;
  double x0 = t[a], x1 = t[a + 1], x2 = t[a + 2], x = t[k];
  double l0 = (2 * x - x1 - x2) / ((x0 - x1) * (x0 - x2));
  double l1 = (2 * x - x0 - x2) / ((x1 - x0) * (x1 - x2));
  double l2 = (2 * x - x0 - x1) / ((x2 - x0) * (x2 - x1));
  return l0 * d[a] + l1 * d[a + 1] + l2 * d[a + 2];
}

/* ---------------------------------------------------------------------- */

static int parse_law(const char *s, mhf_law *law) {
  static const char *const names[] = {"mhf", "reid", "coulomb", "viscous", "off"};
  static const mhf_law laws[] = {MHF_LAW_MHF, MHF_LAW_REID, MHF_LAW_COULOMB, MHF_LAW_VISCOUS,
                                 MHF_LAW_OFF};
  for (int k = 0; k < 5; k++)
    if (strcmp(s, names[k]) == 0) {
      *law = laws[k];
      return 0;
    }
  const char *best = mhf__closest(s, names, 5);
  if (best)
    return cli_usage_error("element: unknown law '%s' (did you mean '%s'?)", s, best);
  return cli_usage_error("element: unknown law '%s' (mhf, reid, coulomb, viscous or off)", s);
}

/* one CSV row of n numbers (shortest round-trip digits) */
static void put_row(FILE *fp, const double *v, size_t n) {
  for (size_t k = 0; k < n; k++) {
    if (k)
      fputc(',', fp);
    mhf__put_double(fp, v[k]);
  }
  fputc('\n', fp);
}

static void write_row(FILE *fp, double t, const mhf_element_state *s) {
  const double v[5] = {t, s->delta, s->P, s->N, s->f};
  put_row(fp, v, 5);
}

#define ELEMENT_MAX_STEPS 20000000.0

int cmd_element(int argc, char **argv) {
  const char *law_s = NULL, *expr = NULL, *csv = NULL, *out_dir = NULL;
  double mu = 0.2, gain = 1.0, tau = 0.0, kb = 0.0, nmin = 0.0, count = 1.0;
  double duration = NAN, dt = NAN;
  int plot = 0, describe = 0;
  static double freqs[LIST_MAX], amps[LIST_MAX];
  size_t nf = 0, na = 0;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *nx = i + 1 < argc ? argv[i + 1] : NULL;
    int rc = 0;
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) {
      fputs(element_help, stdout);
      return 0;
    } else if (strcmp(a, "--mu") == 0)
      rc = parse_num(a, nx, &mu), i++;
    else if (strcmp(a, "--gain") == 0)
      rc = parse_num(a, nx, &gain), i++;
    else if (strcmp(a, "--tau") == 0)
      rc = parse_num(a, nx, &tau), i++;
    else if (strcmp(a, "--brace") == 0)
      rc = parse_num(a, nx, &kb), i++;
    else if (strcmp(a, "--n-min") == 0)
      rc = parse_num(a, nx, &nmin), i++;
    else if (strcmp(a, "--count") == 0)
      rc = parse_num(a, nx, &count), i++;
    else if (strcmp(a, "--duration") == 0)
      rc = parse_num(a, nx, &duration), i++;
    else if (strcmp(a, "--dt") == 0)
      rc = parse_num(a, nx, &dt), i++;
    else if (strcmp(a, "--delta") == 0) {
      if (!nx)
        return cli_usage_error("element: --delta needs a formula of t");
      expr = nx, i++;
    } else if (strcmp(a, "--csv") == 0) {
      if (!nx)
        return cli_usage_error("element: --csv needs a file");
      csv = nx, i++;
    } else if (strcmp(a, "-o") == 0 || strcmp(a, "--output") == 0) {
      if (!nx)
        return cli_usage_error("element: %s needs a folder", a);
      out_dir = nx, i++;
    } else if (strcmp(a, "--plot") == 0)
      plot = 1;
    else if (strcmp(a, "--describe") == 0)
      describe = 1;
    else if (strcmp(a, "--freq") == 0)
      rc = parse_list(a, nx, freqs, &nf), i++;
    else if (strcmp(a, "--amplitude") == 0)
      rc = parse_list(a, nx, amps, &na), i++;
    else if (a[0] == '-' && a[1] != '\0' && !isdigit((unsigned char)a[1]))
      return cli_usage_error("element: unknown option '%s' (mhf element --help)", a);
    else if (!law_s)
      law_s = a;
    else
      return cli_usage_error("element: one law at a time ('%s' is extra)", a);
    if (rc)
      return rc;
  }
  if (!law_s)
    return cli_usage_error(
        "element: which law? (mhf element mhf --delta 'sin(2*pi*t)'; mhf "
        "element --help)");
  mhf_damper d;
  memset(&d, 0, sizeof d);
  snprintf(d.name, sizeof d.name, "element");
  if (parse_law(law_s, &d.law))
    return 2;
  if (!(count >= 1) || count != floor(count) || count > 1e9)
    return cli_usage_error("element: --count must be a whole number >= 1, not %.17g", count);
  if (mu < 0 || gain < 0 || tau < 0 || kb < 0 || nmin < 0)
    return cli_usage_error("element: --mu, --gain, --tau, --brace and --n-min must be >= 0");
  d.mu = mu;
  d.gain = gain;
  d.tau = tau;
  d.brace_stiffness = kb;
  d.n_min = nmin;
  d.count = count;
  mhf_error err;
  mhf_error_clear(&err);

  if (describe) {
    if (expr || csv)
      return cli_usage_error(
          "element: --describe drives the element itself (d0 sin(W t)); "
          "drop --delta / --csv");
    if (plot || out_dir)
      return cli_usage_error("element: --describe prints to stdout; -o and --plot do not apply");
    if (nf == 0)
      freqs[nf++] = 1.0;
    if (na == 0)
      amps[na++] = 1.0;
    printf("freq_hz,amplitude,k_real,k_imag\n");
    for (size_t i = 0; i < nf; i++)
      for (size_t j = 0; j < na; j++) {
        double complex k;
        if (mhf_describe(&d, freqs[i], amps[j], &k, &err))
          return cli_fail(&err);
        const double v[4] = {freqs[i], amps[j], creal(k), cimag(k)};
        put_row(stdout, v, 4);
      }
    return ferror(stdout) ? cli_usage_error("element: cannot write to stdout") : 0;
  }
  if (nf || na)
    return cli_usage_error("element: --freq and --amplitude go with --describe");
  if (!expr == !csv)
    return cli_usage_error(
        "element: give the deformation with --delta EXPR or --csv FILE (one "
        "of them)");
  if (csv && (!isnan(duration) || !isnan(dt)))
    return cli_usage_error(
        "element: --duration and --dt go with --delta (the CSV has its own "
        "times)");
  static xprog prog;
  series sr;
  memset(&sr, 0, sizeof sr);
  if (expr) {
    int rc = x_compile(expr, &prog);
    if (rc)
      return rc;
    if (isnan(duration))
      duration = 5.0;
    if (!(duration > 0))
      return cli_usage_error("element: --duration must be > 0, not %.17g", duration);
    if (isnan(dt))
      dt = duration / 4000.0;
    if (!(dt > 0))
      return cli_usage_error("element: --dt must be > 0, not %.17g", dt);
    if (duration / dt > ELEMENT_MAX_STEPS)
      return cli_usage_error("element: duration / dt = %.3g steps is more than %.0f", duration / dt,
                             ELEMENT_MAX_STEPS);
  } else {
    int rc = read_csv(csv, &sr);
    if (rc) {
      free(sr.t);
      free(sr.d);
      return rc;
    }
  }
  char outbuf[4096];
  if (!out_dir) {
    snprintf(outbuf, sizeof outbuf, "out/element");
    out_dir = outbuf;
  }
  int code = 0;
  mhf__afile f;
  memset(&f, 0, sizeof f);
  mhf_element *e = mhf_element_create(&d, &err);
  char path[4200];
  if (!e) {
    code = cli_fail(&err);
    goto done;
  }
  snprintf(path, sizeof path, "%s/element.csv", out_dir);
  if ((code = cli_make_dir(out_dir)))
    goto done;
  if (csv) {
    char ra[PATH_MAX], rb[PATH_MAX];
    if (realpath(csv, ra) && realpath(path, rb) && strcmp(ra, rb) == 0) {
      code = cli_usage_error("%s: refusing to overwrite the input file", path);
      goto done;
    }
  }
  if (mhf__atomic_open(&f, path, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  fputs("t,delta,P,N,f\n", f.fp);
  mhf_element_state st;
  if (expr) {
    size_t nstep = (size_t)ceil(duration / dt - 1e-9);
    dual v0 = x_eval(prog.nodes, prog.root, 0.0);
    if (!isfinite(v0.v) || !isfinite(v0.d)) {
      code = cli_usage_error("element: --delta '%s' is not finite (or not differentiable) at t = 0",
                             expr);
      goto done;
    }
    mhf_element_reset(e, v0.v, v0.d);
    mhf_element_get(e, &st);
    write_row(f.fp, 0.0, &st);
    for (size_t k = 1; k <= nstep; k++) {
      double t = k == nstep ? duration : (double)k * dt;
      dual v = x_eval(prog.nodes, prog.root, t);
      if (!isfinite(v.v) || !isfinite(v.d)) {
        code = cli_usage_error(
            "element: --delta '%s' is not finite (or not differentiable) at t "
            "= %.17g",
            expr, t);
        goto done;
      }
      if (mhf_element_step_cubic(e, t, v.v, v.d, &st)) {
        code = cli_usage_error("element: the element rejected the step to t = %.17g", t);
        goto done;
      }
      write_row(f.fp, t, &st);
    }
  } else {
    double t0 = sr.t[0];
    mhf_element_reset(e, sr.d[0], csv_rate(&sr, 0));
    mhf_element_get(e, &st);
    write_row(f.fp, t0, &st);
    for (size_t k = 1; k < sr.n; k++) {
      if (mhf_element_step_cubic(e, sr.t[k] - t0, sr.d[k], csv_rate(&sr, k), &st)) {
        code =
            cli_usage_error("element: %s: the element rejected the row at t = %.17g", csv, sr.t[k]);
        goto done;
      }
      write_row(f.fp, sr.t[k], &st);
    }
  }
  if (mhf__atomic_commit(&f, &err)) {
    code = cli_fail(&err);
    goto done;
  }
  if (plot)
    code = cli_plot_dir(out_dir);
done:
  mhf__atomic_abort(&f);
  mhf_element_destroy(e);
  free(sr.t);
  free(sr.d);
  return code;
}
