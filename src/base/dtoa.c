/* dtoa.c - the shortest decimal that reads back as the same double, fast.
 *
 * The CSV outputs hold hundreds of thousands of numbers; glibc's "%.17g"
 * prints each exactly with multi-precision arithmetic (most of a linear
 * run's time; bench/README.md). This prints the same style
 * (%.17g's choice of fixed or exponent notation) with the fewest digits
 * that round-trip, in fixed-width integer arithmetic:
 *
 * 1. x = m 2^e2 exactly. With 10^p = P 2^E from a 128-bit table (floor of
 *    the exact value, tools/gen_pow10.py), V = x 10^p is formed as a
 *    120-bit fixed-point number T 2^-sh, p chosen so that V lies in
 *    [1e16, 1e17). The relative error of T is below 2^-110.
 * 2. D = V rounded: a 17-digit integer. |D - V| <= 1/2 + 2^-50 while half
 *    an ulp of x is at least 0.555 in these units (1e16 / 2^54), so D
 *    always reads back as x.
 * 3. Fewer digits: the integers c (same units) inside x's rounding
 *    interval (half an ulp each side, a quarter below a power of two) by
 *    more than a margin of 2^-40 units (for the errors of steps 1-2) are
 *    a < c <= b; each reads back as x. Digits are dropped from a, b and D
 *    while (a, b] still holds a multiple of the next power of ten, and the
 *    rounded D is kept within (a, b]. The margin can keep a digit too many
 *    (never give a wrong one): where the interval widened by the margin
 *    would allow one digit fewer, that shorter candidate is tried with
 *    strtod, so the result is the shortest that round-trips.
 * 4. The digits are made eight, then two at a time, and placed with
 *    fixed-size copies (hence MHF__DTOA_SIZE > the longest output).
 *
 * Verified in tests/unit/test_dtoa.c: round trip for millions of random
 * bit patterns, subnormals, powers of two and ten, and length against a
 * %.{1..17}g search. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "pow10_table.h"
#include "util.h"

__extension__ typedef unsigned __int128 u128;

/* V is brought into [1e16, 1e17): this is its upper end */
#define E17 UINT64_C(100000000000000000)

/* two digits at a time */
static const char DIG2[201] =
    "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
    "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
    "8081828384858687888990919293949596979899";

/* Write the digits of c (no trailing zero), whose last digit has the
 * decimal exponent ex10, at s in %.17g's notation; returns the end. The
 * output has MHF__DTOA_SIZE bytes: fixed-size copies may write past the
 * end of the text. */
static inline char *place_digits(char *s, uint64_t c, int ex10) {
  /* the digits of c, right-aligned at buf + 24 (no trailing zero: a
   * multiple of 10 in (a, b] would have let the loop go on): eight at a
   * time, then pairs. buf has room for the fixed-size copies below. */
  char buf[48], *end = buf + 24, *q = end;
  while (c >= 100000000u) {
    uint32_t low = (uint32_t)(c % 100000000u);
    c /= 100000000u;
    /* two halves of four digits, then pairs: two short chains of
     * divisions (by multiplication) instead of one of four */
    uint32_t h4 = low / 10000, l4 = low % 10000;
    q -= 8;
    memcpy(q, DIG2 + 2 * (h4 / 100), 2);
    memcpy(q + 2, DIG2 + 2 * (h4 % 100), 2);
    memcpy(q + 4, DIG2 + 2 * (l4 / 100), 2);
    memcpy(q + 6, DIG2 + 2 * (l4 % 100), 2);
  }
  uint32_t v = (uint32_t)c;
  while (v >= 100) {
    uint32_t r = v % 100;
    v /= 100;
    q -= 2;
    memcpy(q, DIG2 + 2 * r, 2);
  }
  if (v >= 10) {
    q -= 2;
    memcpy(q, DIG2 + 2 * v, 2);
  } else {
    *--q = (char)('0' + v);
  }
  int nd = (int)(end - q);
  int lead = ex10 + nd - 1; /* decimal exponent of the first digit */
  /* fixed-size copies (the output has MHF__DTOA_SIZE bytes): the bytes
   * past the end are overwritten or ignored */
  if (lead < -4 || lead >= 17) { /* d.ddde+XX, as %g */
    s[0] = q[0];
    s[1] = '.';
    memcpy(s + 2, q + 1, 16);
    s += nd > 1 ? nd + 1 : 1;
    int ae = lead < 0 ? -lead : lead;
    *s++ = 'e';
    *s++ = lead < 0 ? '-' : '+';
    if (ae >= 100) {
      *s++ = (char)('0' + ae / 100);
      ae %= 100;
    }
    memcpy(s, DIG2 + 2 * ae, 2);
    s += 2;
  } else if (lead < 0) { /* 0.000ddd, at most three zeros */
    memcpy(s, "0.000", 5);
    s += 1 - lead;
    memcpy(s, q, 24);
    s += nd;
  } else if (nd <= lead + 1) { /* ddd000 */
    memcpy(s, q, 17);
    memset(s + nd, '0', 17);
    s += lead + 1;
  } else { /* ddd.ddd */
    memcpy(s, q, 24);
    memcpy(s + lead + 2, q + lead + 1, 16);
    s[lead + 1] = '.';
    s += nd + 1;
  }
  return s;
}

/* One digit fewer: k, the multiple of 10 nearest c within (aw, bw] (units
 * 10^ex10), in units 10^(ex10 + 1), if it reads back as |x|; then c, aw
 * and bw move to the new units and 1 is returned. */
static int try_shorter(double x, uint64_t *c, uint64_t *aw, uint64_t *bw, int ex10) {
  uint64_t k = (*c + 5) / 10, lo = *aw / 10, hi = *bw / 10;
  if (k > hi)
    k = hi;
  if (k <= lo)
    k = lo + 1;
  char t[48];
  snprintf(t, sizeof t, "%llue%d", (unsigned long long)k, ex10 + 1);
  if (strtod(t, NULL) != fabs(x))
    return 0;
  *c = k;
  *aw = lo;
  *bw = hi;
  return 1;
}

size_t mhf__dtoa(double x, char *out) {
  if (!isfinite(x))
    return (size_t)snprintf(out, MHF__DTOA_SIZE, "%.17g", x);
  uint64_t bits;
  memcpy(&bits, &x, sizeof bits);
  char *s = out;
  if (bits >> 63)
    *s++ = '-';
  uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);
  int bexp = (int)((bits >> 52) & 0x7ff);
  if (bexp == 0 && frac == 0) {
    *s++ = '0';
    *s = '\0';
    return (size_t)(s - out);
  }
  uint64_t m = bexp ? frac | UINT64_C(1) << 52 : frac;
  int e2 = bexp ? bexp - 1075 : -1074;
  int lower_half = bexp > 1 && frac == 0; /* the double below is nearer */
  int sh0 = __builtin_clzll(m);
  uint64_t mm = m << sh0; /* x = mm 2^e, mm in [2^63, 2^64) */
  int e = e2 - sh0;
  /* the decimal exponent X of x is X0 or X0 + 1 */
  int l2 = e + 63; /* floor(l2 log10(2)), exact for |l2| < 1650 */
  int X = l2 >= 0 ? (l2 * 78913) >> 18 : -((-l2 * 78913 + (1 << 18) - 1) >> 18);
  u128 T = 0, P = 0;
  int sh = 0, exact = 0;
  for (int pass = 0; pass < 2; pass++) {
    int p = 16 - X;
    P = (u128)mhf__pow10[p - MHF__POW10_MIN].hi << 64 | mhf__pow10[p - MHF__POW10_MIN].lo;
    u128 a = (u128)mm * mhf__pow10[p - MHF__POW10_MIN].hi;
    u128 b = (u128)mm * mhf__pow10[p - MHF__POW10_MIN].lo;
    u128 t = a + (b >> 64);
    T = t >> 8; /* x 10^p = T 2^-sh */
    sh = -(72 + e + mhf__pow10[p - MHF__POW10_MIN].e);
    /* T is exact when 10^p is (0 <= p <= 55: 5^p fits in 128 bits) and no
     * bit was dropped; only then can V be a tie (for p < 0, V = k + 1/2
     * would need more than 53 bits) */
    exact = p >= 0 && p <= 55 && (uint64_t)b == 0 && (t & 0xff) == 0;
    if ((T >> sh) < E17)
      break;
    X++;
  }
  /* D = V rounded to nearest, ties to even as printf */
  /* sh is 62..66 and every quotient below fits 64 bits: shift the 128-bit
   * values by a constant 61 first, the rest in 64 bits */
  int s61 = sh - 61;
  uint64_t r2 = (uint64_t)(T >> 61) >> (s61 - 1); /* 2V, truncated */
  uint64_t D = r2 >> 1;
  if (r2 & 1) { /* V - D >= 1/2: up, unless an exact tie goes to even */
    u128 below = T & (((u128)1 << (sh - 1)) - 1);
    D += below != 0 || !exact || (D & 1);
  }
  /* the candidates: integers c (units 10^(X - 16)) with
   * T - lo + margin < c 2^sh < T + hi - margin, that is a < c <= b */
  u128 hi = P >> (73 - sh0), lo = lower_half ? hi >> 1 : hi;
  u128 margin = (u128)1 << (sh - 40);
  uint64_t a = (uint64_t)((T - lo + margin) >> 61) >> s61;
  uint64_t b = (uint64_t)((T + hi - margin - 1) >> 61) >> s61;
  if (!(a < D && D <= b)) /* cannot happen (step 2); printf as the safe way */
    return (size_t)(s - out) + (size_t)snprintf(s, MHF__DTOA_SIZE - 1, "%.17g", fabs(x));
  /* drop digits while a multiple of the next power of ten is a candidate;
   * d follows D, rounded at the end (nearest, ties up: D is itself
   * rounded, so a tie here is not one of x) */
  uint64_t d = D, a0 = a, b0 = b;
  int j = 0, last = 0;
  while (a / 10 < b / 10) {
    a /= 10;
    b /= 10;
    last = (int)(d % 10);
    d /= 10;
    j++;
  }
  uint64_t c = d + (j > 0 && last >= 5);
  if (c > b)
    c = b;
  if (c <= a)
    c = a + 1;
  /* the margin may have hidden a shorter candidate near an edge of the
   * interval: where the interval widened by the margin holds a multiple of
   * the next power of ten, try the nearest one by strtod (rare: only
   * numbers within the margin of an edge get past the first test) */
  uint64_t aw = (uint64_t)((T - lo - margin) >> 61) >> s61;
  uint64_t bw = (uint64_t)((T + hi - 1 + margin) >> 61) >> s61;
  if (aw != a0 || bw != b0) {
    for (int k = 0; k < j; k++) {
      aw /= 10;
      bw /= 10;
    }
    while (aw / 10 < bw / 10 && c >= 10 && try_shorter(x, &c, &aw, &bw, X + j - 16))
      j++;
  }
  s = place_digits(s, c, X + j - 16);
  *s = '\0';
  return (size_t)(s - out);
}

void mhf__put_double(FILE *fp, double x) {
  char b[MHF__DTOA_SIZE];
  fwrite(b, 1, mhf__dtoa(x, b), fp);
}
