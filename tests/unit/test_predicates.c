/* test_predicates.c -- aq_orient2d / aq_incircle against an exact integer
 * reference.
 *
 * Every double used here is converted to an exact integer multiple of a
 * common power of two (mantissa << shift), and the determinants are
 * computed in fixed-width two's complement integers of 1024 bits, which is
 * enough for the coordinate spans generated below (checked).
 *
 * Properties: orient is positive for counterclockwise and negative for
 * clockwise; incircle positive inside and negative outside; collinear and
 * cocircular points give exactly zero; one ulp off the line the sign
 * follows the exact answer; every sign is right on the near-diagonal grid;
 * at UTM offsets one ulp decides inside or outside the circle; UTM
 * coordinates and a million random, mostly degenerate configurations agree
 * with the reference; the reference catches a naive evaluation and had
 * room for every case. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "aq_predicates.h"
#include "aq_test.h"

/* ---------------------------------------------------------------------------
 * A tiny fixed-width big integer (two's complement, 16 x 64-bit limbs).
 * ------------------------------------------------------------------------- */
#define BN 16
typedef struct { uint64_t w[BN]; } big;

static big big_from_i64(int64_t v) {
  big r;
  uint64_t fill = v < 0 ? ~(uint64_t)0 : 0;
  for (int i = 0; i < BN; i++) r.w[i] = fill;
  r.w[0] = (uint64_t)v;
  return r;
}

static big big_add(big a, big b) {
  big r;
  unsigned __int128 c = 0;
  for (int i = 0; i < BN; i++) {
    c += (unsigned __int128)a.w[i] + b.w[i];
    r.w[i] = (uint64_t)c;
    c >>= 64;
  }
  return r;
}

static big big_neg(big a) {
  for (int i = 0; i < BN; i++) a.w[i] = ~a.w[i];
  return big_add(a, big_from_i64(1));
}

static big big_sub(big a, big b) {
  big r;
  uint64_t borrow = 0;
  for (int i = 0; i < BN; i++) {
    uint64_t x = a.w[i], y = b.w[i];
    r.w[i] = x - y - borrow;
    borrow = (x < y) || (x - y < borrow);
  }
  return r;
}

static int big_sign(big a);

/* Limbs in use by a non-negative value. */
static int big_used(const big *a) {
  int n = BN;
  while (n > 0 && a->w[n - 1] == 0) n--;
  return n;
}

/* a * b (exact while it fits in BN limbs): magnitudes limb by limb, over
 * the used limbs only, then the sign. */
static big big_mul(big a, big b) {
  int neg = 0;
  if (big_sign(a) < 0) { a = big_neg(a); neg = !neg; }
  if (big_sign(b) < 0) { b = big_neg(b); neg = !neg; }
  int na = big_used(&a), nb = big_used(&b);
  big r;
  memset(&r, 0, sizeof r);
  for (int i = 0; i < na; i++) {
    unsigned __int128 c = 0;
    int j = 0;
    for (; j < nb && i + j < BN; j++) {
      c += (unsigned __int128)a.w[i] * b.w[j] + r.w[i + j];
      r.w[i + j] = (uint64_t)c;
      c >>= 64;
    }
    if (i + j < BN) r.w[i + j] = (uint64_t)c;
  }
  return neg ? big_neg(r) : r;
}

static big big_shl(big a, int s) {
  big r;
  memset(&r, 0, sizeof r);
  int q = s / 64, b = s % 64;
  for (int i = BN - 1; i >= q; i--) {
    uint64_t v = a.w[i - q] << b;
    if (b && i - q - 1 >= 0) v |= a.w[i - q - 1] >> (64 - b);
    r.w[i] = v;
  }
  return r;
}

static int big_sign(big a) {
  if (a.w[BN - 1] >> 63) return -1;
  for (int i = 0; i < BN; i++)
    if (a.w[i]) return 1;
  return 0;
}

/* Number of significant bits of |a| (to check the headroom). */
static int big_bits(big a) {
  if (big_sign(a) < 0) a = big_neg(a);
  for (int i = BN - 1; i >= 0; i--)
    if (a.w[i]) return 64 * i + 64 - __builtin_clzll(a.w[i]);
  return 0;
}

/* ---------------------------------------------------------------------------
 * Exact reference determinants
 * ------------------------------------------------------------------------- */

/* Convert n doubles to integers in units of 2^emin (emin = the smallest
 * exponent of their last mantissa bit).  Returns 0 if the span is too wide. */
static int to_ints(int n, const double *v, big *out) {
  int64_t mant[8];
  int ex[8];
  int emin = 1 << 30;
  for (int i = 0; i < n; i++) {
    int e;
    double f = frexp(v[i], &e);
    mant[i] = (int64_t)ldexp(f, 53);
    ex[i] = e - 53;
    if (mant[i] != 0) {
      int tz = __builtin_ctzll((unsigned long long)mant[i]);
      mant[i] /= (int64_t)1 << tz; /* exact: drop trailing zero bits */
      ex[i] += tz;
      if (ex[i] < emin) emin = ex[i];
    }
  }
  for (int i = 0; i < n; i++) {
    if (mant[i] == 0) { out[i] = big_from_i64(0); continue; }
    int s = ex[i] - emin;
    if (s > 180) { /* 233-bit coordinates: determinants < 2^940 */
      fprintf(stderr, "too wide: %a (shift %d)\n", v[i], s);
      return 0;
    }
    out[i] = big_shl(big_from_i64(mant[i]), s);
  }
  return 1;
}

static int max_bits_seen = 0;
static long ref_skipped = 0; /* cases too wide for the reference */

static int ref_orient(const double a[2], const double b[2], const double c[2]) {
  double v[6] = {a[0], a[1], b[0], b[1], c[0], c[1]};
  big z[6];
  if (!to_ints(6, v, z)) { ref_skipped++; return 99; }
  big acx = big_sub(z[0], z[4]), acy = big_sub(z[1], z[5]);
  big bcx = big_sub(z[2], z[4]), bcy = big_sub(z[3], z[5]);
  big det = big_sub(big_mul(acx, bcy), big_mul(acy, bcx));
  int nb = big_bits(det);
  if (nb > max_bits_seen) max_bits_seen = nb;
  return big_sign(det);
}

static int ref_incircle(const double a[2], const double b[2], const double c[2],
                        const double d[2]) {
  double v[8] = {a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1]};
  big z[8];
  if (!to_ints(8, v, z)) { ref_skipped++; return 99; }
  big adx = big_sub(z[0], z[6]), ady = big_sub(z[1], z[7]);
  big bdx = big_sub(z[2], z[6]), bdy = big_sub(z[3], z[7]);
  big cdx = big_sub(z[4], z[6]), cdy = big_sub(z[5], z[7]);
  big la = big_add(big_mul(adx, adx), big_mul(ady, ady));
  big lb = big_add(big_mul(bdx, bdx), big_mul(bdy, bdy));
  big lc = big_add(big_mul(cdx, cdx), big_mul(cdy, cdy));
  big bc = big_sub(big_mul(bdx, cdy), big_mul(cdx, bdy));
  big ca = big_sub(big_mul(cdx, ady), big_mul(adx, cdy));
  big ab = big_sub(big_mul(adx, bdy), big_mul(bdx, ady));
  big det = big_add(big_add(big_mul(la, bc), big_mul(lb, ca)), big_mul(lc, ab));
  int nb = big_bits(det);
  if (nb > max_bits_seen) max_bits_seen = nb;
  return big_sign(det);
}

static int sgn(double v) { return (v > 0) - (v < 0); }

/* ---------------------------------------------------------------------------
 * Random numbers (xorshift, fixed seed: reproducible)
 * ------------------------------------------------------------------------- */
static uint64_t rng = 0x9E3779B97F4A7C15ull;
static uint64_t rnd(void) {
  rng ^= rng << 13;
  rng ^= rng >> 7;
  rng ^= rng << 17;
  return rng;
}
/* Uniform integer in [-(2^bits - 1), 2^bits - 1]. */
static int64_t rnd_int(int bits) {
  int64_t m = (int64_t)(rnd() & ((1ull << bits) - 1));
  return (rnd() & 1) ? -m : m;
}
static int rnd_range(int lo, int hi) { return lo + (int)(rnd() % (uint64_t)(hi - lo + 1)); }

/* An exact double: integer (|v| < 2^24) times 2^k. */
static double rnd_exact(int kmin, int kmax) {
  return ldexp((double)rnd_int(24), rnd_range(kmin, kmax));
}

/* Move one nonzero coordinate of one of n points by one ulp up or down
 * (a zero would become a subnormal, outside the predicates' range). */
static void perturb(double (*p)[2], int n) {
  for (int tries = 0; tries < 8; tries++) {
    int i = rnd_range(0, n - 1), j = rnd_range(0, 1);
    if (p[i][j] == 0.0) continue;
    p[i][j] = nextafter(p[i][j], (rnd() & 1) ? INFINITY : -INFINITY);
    return;
  }
}

/* ---------------------------------------------------------------------------
 * Checks of one configuration: fast, exact and reference agree; symmetry.
 * ------------------------------------------------------------------------- */
static int orient_mismatch = 0, incircle_mismatch = 0;
static long orient_zero = 0, incircle_zero = 0; /* exactly degenerate cases seen */

static void check_orient(const double a[2], const double b[2], const double c[2]) {
  int ref = ref_orient(a, b, c);
  if (ref == 99) return;
  orient_zero += ref == 0;
  int f = sgn(aq_orient2d(a, b, c));
  int x = aq_orient2d_exact_sign(a, b, c);
  int sw = sgn(aq_orient2d(b, a, c));
  int rot = sgn(aq_orient2d(b, c, a));
  if (f != ref || x != ref || sw != -ref || rot != ref) {
    if (orient_mismatch++ < 5)
      fprintf(stderr, "orient mismatch (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g): "
                      "ref %d fast %d exact %d swapped %d rotated %d\n",
              a[0], a[1], b[0], b[1], c[0], c[1], ref, f, x, sw, rot);
  }
}

static void check_incircle(const double a[2], const double b[2], const double c[2],
                           const double d[2]) {
  int ref = ref_incircle(a, b, c, d);
  if (ref == 99) return;
  incircle_zero += ref == 0;
  int f = sgn(aq_incircle(a, b, c, d));
  int x = aq_incircle_exact_sign(a, b, c, d);
  int sw = sgn(aq_incircle(b, a, c, d));     /* swap two of a, b, c */
  int sd = sgn(aq_incircle(a, b, d, c));     /* swap c and d        */
  int rot = sgn(aq_incircle(b, c, a, d));
  if (f != ref || x != ref || sw != -ref || sd != -ref || rot != ref) {
    if (incircle_mismatch++ < 5)
      fprintf(stderr, "incircle mismatch (%.17g,%.17g) (%.17g,%.17g) (%.17g,%.17g) "
                      "(%.17g,%.17g): ref %d fast %d exact %d sw %d sd %d rot %d\n",
              a[0], a[1], b[0], b[1], c[0], c[1], d[0], d[1], ref, f, x, sw, sd, rot);
  }
}

/* ---------------------------------------------------------------------------
 * Hand-made cases
 * ------------------------------------------------------------------------- */
static void orient_is_positive_for_counterclockwise_and_negative_for_clockwise(void) {
  double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1};
  AQ_CHECK(aq_orient2d(a, b, c) > 0);
  AQ_CHECK(aq_orient2d(a, c, b) < 0);
  AQ_CHECK(aq_orient2d_exact_sign(a, b, c) == 1);
}

static void incircle_is_positive_inside_and_negative_outside(void) {
  double a[2] = {0, 0}, b[2] = {1, 0}, c[2] = {0, 1}, d[2] = {0.25, 0.25};
  AQ_CHECK(aq_incircle(a, b, c, d) > 0);
  AQ_CHECK(aq_incircle(a, c, b, d) < 0);
  double far[2] = {5, 5};
  AQ_CHECK(aq_incircle(a, b, c, far) < 0);
  AQ_CHECK(aq_incircle_exact_sign(a, b, c, far) == -1);
}

/* Exactly collinear, including through non-representable-looking values
 * and points a few ulps apart along x = y near 0.5. */
static void collinear_points_give_exactly_zero(void) {
  double a[2] = {0.1, 0.1}, b[2] = {0.2, 0.2}, c[2] = {0.3, 0.3};
  AQ_CHECK(aq_orient2d(a, b, c) == 0);
  AQ_CHECK(aq_orient2d_exact_sign(a, b, c) == 0);
  double p[2] = {1, 2}, q[2] = {3, 6}, r[2] = {-7, -14};
  AQ_CHECK(aq_orient2d(p, q, r) == 0);
  double x0 = 0.5;
  double x1 = nextafter(x0, 1), x2 = nextafter(x1, 1), x3 = nextafter(x2, 1);
  double u[2] = {x0, x0}, v[2] = {x1, x1}, w[2] = {x3, x3};
  AQ_CHECK(aq_orient2d(u, v, w) == 0);
}

/* A point nudged one ulp off a line: the sign follows the exact answer. */
static void one_ulp_off_the_line_the_sign_follows_the_exact_answer(void) {
  double p[2] = {1, 2}, q[2] = {3, 6};
  double r_up[2] = {-7, nextafter(-14.0, 0.0)};   /* above the line */
  double r_dn[2] = {-7, nextafter(-14.0, -INFINITY)};
  AQ_CHECK(sgn(aq_orient2d(p, q, r_up)) == -sgn(aq_orient2d(p, r_up, q)));
  AQ_CHECK(sgn(aq_orient2d(p, q, r_up)) == ref_orient(p, q, r_up));
  AQ_CHECK(sgn(aq_orient2d(p, q, r_dn)) == ref_orient(p, q, r_dn));
  AQ_CHECK(sgn(aq_orient2d(p, q, r_up)) == -sgn(aq_orient2d(p, q, r_dn)));
  AQ_CHECK(aq_orient2d(p, q, r_up) != 0);
  double x0 = 0.5;
  double x1 = nextafter(x0, 1), x2 = nextafter(x1, 1), x3 = nextafter(x2, 1);
  double u[2] = {x0, x0}, v[2] = {x1, x1}, w2[2] = {x3, x2};
  AQ_CHECK(sgn(aq_orient2d(u, v, w2)) == ref_orient(u, v, w2));
  AQ_CHECK(aq_orient2d(u, v, w2) < 0); /* below the diagonal: clockwise */
}

/* The classic failure of naive evaluation: a grid of points near
 * (0.5, 0.5) tested against the line through (12,12) and (24,24). */
static void every_sign_is_right_on_the_near_diagonal_grid(void) {
  double l0[2] = {12, 12}, l1[2] = {24, 24};
  int bad = 0;
  for (int i = 0; i < 64; i++)
    for (int j = 0; j < 64; j++) {
      double t[2] = {0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53};
      int want = (t[1] > t[0]) - (t[1] < t[0]);
      if (sgn(aq_orient2d(t, l0, l1)) != want) bad++;
      if (aq_orient2d_exact_sign(t, l0, l1) != want) bad++;
    }
  AQ_CHECK_MSG(bad == 0, "%d wrong signs on the near-diagonal grid", bad);
}

/* A rectangle's corners; integer points on x^2 + y^2 = 25. */
static void cocircular_points_give_exactly_zero(void) {
  double r0[2] = {0, 0}, r1[2] = {3, 0}, r2[2] = {3, 2}, r3[2] = {0, 2};
  AQ_CHECK(aq_incircle(r0, r1, r2, r3) == 0);
  AQ_CHECK(aq_incircle_exact_sign(r0, r1, r2, r3) == 0);
  double c[][2] = {{5, 0}, {3, 4}, {0, 5}, {-4, 3}, {-5, 0}, {-3, -4}, {4, -3}};
  for (int i = 0; i + 3 < 7; i++) {
    AQ_CHECK(aq_incircle(c[i], c[i + 1], c[i + 2], c[i + 3]) == 0);
    AQ_CHECK(aq_incircle_exact_sign(c[i], c[i + 1], c[i + 2], c[i + 3]) == 0);
  }
}

/* The circle of radius 5 shifted to UTM-like coordinates and scaled by
 * 2^-10: zero, and one ulp decides the side. */
static void at_utm_offsets_one_ulp_decides_inside_or_outside_the_circle(void) {
  double c[4][2] = {{5, 0}, {3, 4}, {0, 5}, {-4, 3}};
  double s[4][2];
  for (int i = 0; i < 4; i++) {
    s[i][0] = 500000.0 + ldexp(c[i][0], -10);
    s[i][1] = 6000000.0 + ldexp(c[i][1], -10);
  }
  AQ_CHECK(aq_incircle(s[0], s[1], s[2], s[3]) == 0);
  s[3][0] = nextafter(s[3][0], INFINITY); /* moves towards the centre */
  AQ_CHECK(aq_incircle(s[0], s[1], s[2], s[3]) > 0);
  AQ_CHECK(ref_incircle(s[0], s[1], s[2], s[3]) == 1);
  s[3][0] = nextafter(nextafter(s[3][0], -INFINITY), -INFINITY);
  AQ_CHECK(aq_incircle(s[0], s[1], s[2], s[3]) < 0);
}

/* UTM-like coordinates: 1e6 + multiples of 1e-3 (not exact doubles). */
static void utm_coordinates_agree_with_the_exact_reference(void) {
  int bad = 0, cases = 0;
  for (int k = 0; k < 20000; k++) {
    double p[4][2];
    for (int i = 0; i < 4; i++) {
      p[i][0] = 1e6 + 1e-3 * (double)rnd_range(-50, 50);
      p[i][1] = 5e6 + 1e-3 * (double)rnd_range(-50, 50);
    }
    if (k % 2) {
      /* collinear in decimal, not in binary: the reference decides */
      p[2][0] = 1e6 + 1e-3 * 2 * rnd_range(-20, 20);
      p[2][1] = p[2][0] + 4e6;
      p[1][0] = 1e6 + 1e-3 * rnd_range(-20, 20);
      p[1][1] = p[1][0] + 4e6;
    }
    int before = orient_mismatch + incircle_mismatch;
    check_orient(p[0], p[1], p[2]);
    check_incircle(p[0], p[1], p[2], p[3]);
    if (orient_mismatch + incircle_mismatch != before) bad++;
    cases++;
  }
  AQ_CHECK_MSG(bad == 0, "%d of %d large-offset cases wrong", bad, cases);
}

/* The reference itself must be able to tell a wrong answer: a plain
 * double evaluation disagrees with it on some near-degenerate input. */
static void the_reference_catches_a_naive_evaluation(void) {
  int naive_wrong = 0;
  for (int i = 0; i < 256 && !naive_wrong; i++)
    for (int j = 0; j < 256 && !naive_wrong; j++) {
      double t[2] = {0.5 + i * 0x1p-53, 0.5 + j * 0x1p-53};
      double l0[2] = {12, 12}, l1[2] = {24, 24};
      double naive = (l0[0] - t[0]) * (l1[1] - t[1]) - (l0[1] - t[1]) * (l1[0] - t[0]);
      if (sgn(naive) != ref_orient(t, l0, l1)) naive_wrong = 1;
    }
  AQ_CHECK(naive_wrong);
}

/* ---------------------------------------------------------------------------
 * The random sweep: a million configurations, most of them degenerate
 * ------------------------------------------------------------------------- */

/* Lattice points on the circle x^2 + y^2 = 5525 (many of them). */
static int circle_points(int out[][2]) {
  int n = 0;
  for (int x = -75; x <= 75; x++)
    for (int y = -75; y <= 75; y++)
      if (x * x + y * y == 5525) { out[n][0] = x; out[n][1] = y; n++; }
  return n;
}

/* General position, wildly different scales per coordinate. */
static void random_general(double p[4][2]) {
  for (int i = 0; i < 4; i++) {
    p[i][0] = rnd_exact(-30, 30);
    p[i][1] = rnd_exact(-30, 30);
  }
}

/* Exactly collinear a, b, c (integer lattice), maybe 1 ulp off. */
static void random_collinear_lattice(double p[4][2]) {
  int sc = rnd_range(-20, 20);
  int64_t ax = rnd_int(20), ay = rnd_int(20), dx = rnd_int(8), dy = rnd_int(8);
  int64_t s = rnd_int(10), t = rnd_int(10);
  p[0][0] = ldexp((double)ax, sc); p[0][1] = ldexp((double)ay, sc);
  p[1][0] = ldexp((double)(ax + s * dx), sc); p[1][1] = ldexp((double)(ay + s * dy), sc);
  p[2][0] = ldexp((double)(ax + t * dx), sc); p[2][1] = ldexp((double)(ay + t * dy), sc);
  p[3][0] = rnd_exact(sc - 5, sc + 5); p[3][1] = rnd_exact(sc - 5, sc + 5);
  if (rnd() & 1) perturb(p, 3);
}

/* Cocircular lattice points on a shifted, scaled circle, maybe 1 ulp off. */
static void random_cocircular_lattice(double p[4][2], int (*pts)[2], int npts) {
  int sc = rnd_range(-20, 10);
  double cx = (double)rnd_int(24), cy = (double)rnd_int(24);
  int off = rnd_range(0, 30);
  for (int i = 0; i < 4; i++) {
    int j = (int)(rnd() % (uint64_t)npts);
    p[i][0] = ldexp(cx, off) + ldexp((double)pts[j][0], sc);
    p[i][1] = ldexp(cy, off) + ldexp((double)pts[j][1], sc);
  }
  if (rnd() & 1) perturb(p, 4);
}

/* Rectangle corners (cocircular) rotated by the 3-4-5 triangle. */
static void random_rotated_rectangle(double p[4][2]) {
  int64_t ox = rnd_int(22), oy = rnd_int(22), al = rnd_int(10), be = rnd_int(10);
  int sc = rnd_range(-25, 5);
  int64_t q[4][2] = {{ox, oy}, {ox + 3 * al, oy + 4 * al},
                     {ox + 3 * al - 4 * be, oy + 4 * al + 3 * be}, {ox - 4 * be, oy + 3 * be}};
  for (int i = 0; i < 4; i++) {
    p[i][0] = ldexp((double)q[i][0], sc);
    p[i][1] = ldexp((double)q[i][1], sc);
  }
  for (int r = rnd_range(0, 2); r > 0; r--) perturb(p, 4);
}

/* Tiny triangle far from the origin: inexact differences. */
static void random_tiny_far_triangle(double p[4][2]) {
  double bx = rnd_exact(10, 30), by = rnd_exact(10, 30);
  for (int i = 0; i < 4; i++) {
    p[i][0] = bx + rnd_exact(-40, -20);
    p[i][1] = by + rnd_exact(-40, -20);
  }
  if (rnd() & 1) { p[3][0] = p[0][0]; p[3][1] = p[1][1]; }
}

/* Collinear on y = s x (s a power of two, so exact) with coordinates of
 * very different magnitudes: inexact differences; maybe 1 ulp off. */
static void random_collinear_power_of_two_slope(double p[4][2]) {
  static const double slope[] = {1, -1, 2, 0.5, -4, 0.25};
  double sl = slope[rnd() % 6];
  for (int i = 0; i < 4; i++) {
    p[i][0] = rnd_exact(-30, 15);
    p[i][1] = sl * p[i][0];
  }
  if (rnd() & 1) perturb(p, 3);
}

enum { N_RANDOM = 1000000 };

typedef struct sweep {
  int orient_mismatches, incircle_mismatches;
  long collinear, cocircular; /* exactly degenerate configurations */
} sweep;

/* The six kinds of configuration in turn, each checked by check_orient and
 * check_incircle. */
static sweep random_sweep(void) {
  int pts[256][2];
  int npts = circle_points(pts);
  AQ_CHECK(npts >= 24);
  int before_o = orient_mismatch, before_i = incircle_mismatch;
  long zo = orient_zero, zi = incircle_zero;
  for (int k = 0; k < N_RANDOM; k++) {
    double p[4][2];
    switch (k % 6) {
    case 0: random_general(p); break;
    case 1: random_collinear_lattice(p); break;
    case 2: random_cocircular_lattice(p, pts, npts); break;
    case 3: random_rotated_rectangle(p); break;
    case 5: random_collinear_power_of_two_slope(p); break;
    default: random_tiny_far_triangle(p); break;
    }
    check_orient(p[0], p[1], p[2]);
    check_incircle(p[0], p[1], p[2], p[3]);
  }
  sweep s = {orient_mismatch - before_o, incircle_mismatch - before_i, orient_zero - zo, incircle_zero - zi};
  printf("random: %ld exactly collinear, %ld exactly cocircular of %d\n", s.collinear, s.cocircular,
         N_RANDOM);
  return s;
}

/* Fast, exact and reference signs agree, and swapping or rotating the
 * points changes the sign as it must. */
static void random_configurations_agree_with_the_reference(const sweep *s) {
  AQ_CHECK_MSG(s->orient_mismatches == 0, "%d orient mismatches", s->orient_mismatches);
  AQ_CHECK_MSG(s->incircle_mismatches == 0, "%d incircle mismatches", s->incircle_mismatches);
}

/* The generator must really produce degenerate input (the hard part). */
static void the_random_configurations_are_often_exactly_degenerate(const sweep *s) {
  AQ_CHECK(s->collinear > N_RANDOM / 20);
  AQ_CHECK(s->cocircular > N_RANDOM / 20);
}

/* No case was too wide for it, and 16 limbs = 1024 bits had headroom. */
static void the_reference_had_room_for_every_case(void) {
  AQ_CHECK_MSG(ref_skipped == 0, "%ld cases too wide for the reference", ref_skipped);
  AQ_CHECK_MSG(max_bits_seen < 64 * BN - 8, "reference used %d bits", max_bits_seen);
}

/* The order matters: the cases draw from one random sequence. */
int main(void) {
  orient_is_positive_for_counterclockwise_and_negative_for_clockwise();
  incircle_is_positive_inside_and_negative_outside();
  collinear_points_give_exactly_zero();
  one_ulp_off_the_line_the_sign_follows_the_exact_answer();
  every_sign_is_right_on_the_near_diagonal_grid();
  cocircular_points_give_exactly_zero();
  at_utm_offsets_one_ulp_decides_inside_or_outside_the_circle();
  utm_coordinates_agree_with_the_exact_reference();
  the_reference_catches_a_naive_evaluation();
  sweep s = random_sweep();
  random_configurations_agree_with_the_reference(&s);
  the_random_configurations_are_often_exactly_degenerate(&s);
  the_reference_had_room_for_every_case();
  printf("largest reference determinant: %d bits\n", max_bits_seen);
  return aq_test_result("test_predicates");
}
