/* test_dtoa.c - the shortest round-trip double printer (src/base/dtoa.c):
 * every output reads back (strtod) as the same bits; its digits are
 * exactly as many as the shortest %.{1..17}g that round-trips; its
 * notation is %.17g's. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "harness.h"
#include "base/util.h"

static uint64_t rng = 0x9e3779b97f4a7c15u;
static uint64_t next(void) { /* xorshift64* */
  rng ^= rng >> 12;
  rng ^= rng << 25;
  rng ^= rng >> 27;
  return rng * 0x2545f4914f6cdd1du;
}

static double from_bits(uint64_t b) {
  double x;
  memcpy(&x, &b, sizeof x);
  return x;
}

/* shortest precision p for which %.{p}g reads back as x */
static int shortest_printf(double x) {
  char b[64];
  for (int p = 1; p <= 17; p++) {
    snprintf(b, sizeof b, "%.*g", p, x);
    if (strtod(b, NULL) == x)
      return p;
  }
  return 17;
}

static int trimmed_digits(const char *s) { /* digits without trailing zeros */
  char m[64];
  size_t k = 0;
  for (; *s && *s != 'e' && k < sizeof m - 1; s++)
    if (*s >= '0' && *s <= '9')
      m[k++] = *s;
  m[k] = '\0';
  size_t a = 0;
  while (m[a] == '0')
    a++;
  while (k > a && m[k - 1] == '0')
    k--;
  return (int)(k - a);
}

int main(void) {
  char b[MHF__DTOA_SIZE], guard[MHF__DTOA_SIZE + 16];
  /* 1. round trip over random bit patterns (every exponent); nothing is
   * written past MHF__DTOA_SIZE bytes */
  long bad = 0, longer = 0, n_rand = 2000000, overrun = 0;
  char first_bad[128] = "";
  for (long i = 0; i < n_rand; i++) {
    double x = from_bits(next());
    if (!isfinite(x))
      continue;
    memset(guard, 0x5a, sizeof guard);
    size_t len = mhf__dtoa(x, guard);
    for (size_t k = MHF__DTOA_SIZE; k < sizeof guard; k++)
      overrun += guard[k] != 0x5a;
    memcpy(b, guard, sizeof b);
    double y = strtod(b, NULL);
    if (memcmp(&x, &y, sizeof x) != 0 || len != strlen(b) || len >= MHF__DTOA_SIZE) {
      if (!bad++)
        snprintf(first_bad, sizeof first_bad, "%a printed %s", x, b);
    }
  }
  mhf_test_report_(bad == 0, "%ld random bit patterns read back exactly (failures %ld%s%s)", n_rand,
                   bad, bad ? ", first: " : "", first_bad);
  mhf_test_report_(overrun == 0, "no byte written past MHF__DTOA_SIZE (%ld)", overrun);

  /* 2. hard places: subnormals, the edges of every binade, powers of ten,
   * multiples of 0.02 (the time column), integers */
  bad = 0;
  long n_hard = 0;
  for (int be = 0; be < 2047; be++)
    for (int k = -2; k <= 2; k++) {
      uint64_t bits = ((uint64_t)be << 52) + (uint64_t)(k < 0 ? (1ull << 52) + k : k);
      if (be == 0 && k < 0)
        continue;
      double x = from_bits(bits & 0x7fffffffffffffffu);
      if (!isfinite(x))
        continue;
      for (int sign = 0; sign < 2; sign++) {
        double v = sign ? -x : x;
        mhf__dtoa(v, b);
        double y = strtod(b, NULL);
        n_hard++;
        if (memcmp(&v, &y, sizeof v) != 0 && !bad++)
          snprintf(first_bad, sizeof first_bad, "%a printed %s", v, b);
      }
    }
  for (int p = -323; p <= 308; p++) {
    char t[32];
    snprintf(t, sizeof t, "1e%d", p);
    double x = strtod(t, NULL);
    for (int d = -3; d <= 3; d++) {
      double v = nextafter(x, d < 0 ? 0 : INFINITY);
      v = d == 0 ? x : v;
      mhf__dtoa(v, b);
      n_hard++;
      if (strtod(b, NULL) != v && !bad++)
        snprintf(first_bad, sizeof first_bad, "%a printed %s", v, b);
    }
  }
  for (long k = 0; k < 100000; k++) {
    double v[2] = {(double)k * 0.02, (double)k};
    for (int q = 0; q < 2; q++) {
      mhf__dtoa(v[q], b);
      n_hard++;
      if (strtod(b, NULL) != v[q] && !bad++)
        snprintf(first_bad, sizeof first_bad, "%a printed %s", v[q], b);
    }
  }
  mhf_test_report_(bad == 0,
                   "%ld subnormal, binade-edge, power-of-ten, t-column and integer values "
                   "read back (failures %ld%s%s)",
                   n_hard, bad, bad ? ", first: " : "", first_bad);

  /* 3. shortest: exactly the digits of the shortest %.{p}g, over random
   * doubles of physical size, short decimals and the interval edges */
  long n_short = 200000, shorter = 0;
  for (long i = 0; i < n_short; i++) {
    double x = ldexp((double)(next() >> 11), -53) * pow(10.0, (double)(next() % 20) - 10.0);
    if (i % 3 == 0) /* short decimals too: k / 10^j */
      x = (double)(next() % 100000) / pow(10.0, (double)(next() % 8));
    mhf__dtoa(x, b);
    int ours = trimmed_digits(b), ref = shortest_printf(x);
    if (ours > ref)
      longer++;
    if (ours < ref)
      shorter++; /* impossible if both round-trip and ref is the shortest */
  }
  mhf_test_report_(shorter == 0, "no output shorter than the shortest %%.{p}g (%ld of %ld)",
                   shorter, n_short);
  mhf_test_report_(longer == 0, "no output longer than the shortest (%ld of %ld)", longer, n_short);

  /* 3b. the interval's edges: doubles x = m 2^s (m even) for which
   * x + 2^(s-1), the midpoint to the next double, is a multiple of 10^q;
   * that midpoint reads back as x (ties to even), so it is the shortest
   * output, on the very edge of the rounding interval (the fast path's
   * safety margin excluded it: 17 digits instead of 15, say) */
  long n_edge = 0, longer_edge = 0;
  char first_long[128] = "";
  for (int p = 54; p < 70; p++)
    for (int t = 0; t < 400; t++)
      for (int q = 2; q <= 4; q++) {
        uint64_t m = (next() >> 12) | (UINT64_C(1) << 52), pq = 1;
        for (int k = 0; k < q; k++)
          pq *= 10;
        /* in units of 2^(s-1), s = p - 52: the edge E = 2m + 1, rounded down to a
         * multiple of 10^q / 2^(s-1) exists when 10^q is a multiple of 2^(s-1)
         * in the integers: work with the integer value directly (below 2^70) */
        unsigned __int128 ulp = (unsigned __int128)1 << (p - 52),
                          x = (unsigned __int128)(m & ~UINT64_C(1)) * ulp;
        unsigned __int128 e = x + ulp / 2, e2 = e / pq * pq, xp = e2 - ulp / 2;
        if (xp % ulp != 0 || (xp / ulp) % 2 != 0 || xp / ulp < (UINT64_C(1) << 52) ||
            xp / ulp >= (UINT64_C(1) << 53))
          continue;
        double v = ldexp((double)(uint64_t)(xp / ulp), p - 52);
        mhf__dtoa(v, b);
        n_edge++;
        if (trimmed_digits(b) > shortest_printf(v) && !longer_edge++)
          snprintf(first_long, sizeof first_long, "%a printed %s", v, b);
        if (strtod(b, NULL) != v && !bad++)
          snprintf(first_bad, sizeof first_bad, "%a printed %s", v, b);
      }
  mhf_test_report_(n_edge > 500 && longer_edge == 0 && bad == 0,
                   "%ld doubles whose shortest output is on the interval's edge: none longer "
                   "(%ld%s%s), all read back",
                   n_edge, longer_edge, longer_edge ? ", first: " : "", first_long);

  /* 4. the notation of %.17g, and exact strings */
  static const struct {
    double x;
    const char *want;
  } ex[] = {{0.0, "0"},
            {-0.0, "-0"},
            {1.0, "1"},
            {0.1, "0.1"},
            {0.3, "0.3"},
            {0.1 + 0.2, "0.30000000000000004"},
            {1e16, "10000000000000000"},
            {1e17, "1e+17"},
            {123456.75, "123456.75"},
            {1e-4, "0.0001"},
            {1.5e-5, "1.5e-05"},
            {-2.5e-300, "-2.5e-300"},
            {5e-324, "5e-324"},
            {1.7976931348623157e308, "1.7976931348623157e+308"},
            {0.06, "0.06"},
            {1.1 * 1.1, "1.2100000000000002"},
            {100.0, "100"}};
  for (size_t i = 0; i < sizeof ex / sizeof ex[0]; i++) {
    mhf__dtoa(ex[i].x, b);
    mhf_test_report_(strcmp(b, ex[i].want) == 0, "%a prints as %s (got %s)", ex[i].x, ex[i].want,
                     b);
  }
  /* notation agrees with %.17g wherever the digits do */
  bad = 0;
  for (long i = 0; i < 200000; i++) {
    double x = ldexp((double)(next() >> 11), -53) * pow(10.0, (double)(next() % 44) - 22.0);
    char r[64];
    snprintf(r, sizeof r, "%.17g", x);
    mhf__dtoa(x, b);
    if (trimmed_digits(b) == 17 && strtod(r, NULL) == x && strcmp(b, r) != 0 && !bad++)
      snprintf(first_bad, sizeof first_bad, "%s vs %%.17g %s", b, r);
  }
  mhf_test_report_(bad == 0, "17-digit outputs equal %%.17g's (differences %ld%s%s)", bad,
                   bad ? ", first: " : "", first_bad);
  return mhf_test_summary();
}
