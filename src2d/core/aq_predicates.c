/* aq_predicates.c -- adaptive-exact orient2d and incircle.
 *
 * Method (the idea of Shewchuk's adaptive predicates, written afresh):
 *
 *   1. Fast path.  Evaluate the determinant in plain double arithmetic and
 *      bound its rounding error by a constant times the "permanent" (the
 *      same expression with every term replaced by its absolute value).
 *      If |det| exceeds the bound, its sign is certain and it is returned.
 *   2. Middle stage (rare: nearly or exactly degenerate input).  The
 *      determinant of the rounded differences, computed exactly, plus a
 *      first-order correction for the rounding errors of the differences,
 *      with its own bound (see orient2d_slow).  Exact when no difference
 *      was rounded.
 *   3. Exact path (rarer still).  Recompute the determinant exactly as a
 *      floating-point expansion -- a sum of non-overlapping doubles,
 *      ordered by increasing magnitude -- built with error-free
 *      transformations (two-sum, Dekker two-product).  The sign of an
 *      expansion is the sign of its largest component.
 *   aq_orient2d_exact_sign / aq_incircle_exact_sign always take path 3.
 *
 * Error bounds (u = 2^-53, round-to-nearest, no FP contraction: CMake
 * compiles this file with -ffp-contract=off -fno-fast-math).
 *   orient2d: det = L - R with L, R products of rounded differences.  Each
 *     of Lc, Rc carries 3 roundings (two differences, one product), the
 *     final subtraction one more: |det_c - det| <= (4u + O(u^2)) (|L|+|R|).
 *     We use (4 + 64u) u, which also covers the rounding of the bound.
 *   incircle: each lifted term alift*(bdx*cdy - cdx*bdy) carries at most
 *     9 roundings relative to its permanent, the two final additions 2
 *     more: |det_c - det| <= (11u + O(u^2)) * permanent.  We use 12u.
 * All stages assume that no product underflows or overflows, which holds
 * when coordinates and their differences lie between about 1e-50 and 1e50
 * in magnitude (or are zero) -- far beyond any model in metres.
 */
#include "aq_predicates.h"

#include <math.h>

/* ---------------------------------------------------------------------------
 * Error-free transformations
 * ------------------------------------------------------------------------- */

#define AQ_U AQ_PRED_U                    /* unit roundoff (aq_predicates.h) */
#define AQ_SPLITTER (134217729.0)        /* 2^27 + 1, Dekker's split       */

/* x + y == a + b exactly, x = fl(a + b). */
static inline void two_sum(double a, double b, double *x, double *y) {
  double s = a + b;
  double bv = s - a;
  double av = s - bv;
  *x = s;
  *y = (a - av) + (b - bv);
}

/* x + y == a - b exactly, x = fl(a - b). */
static inline void two_diff(double a, double b, double *x, double *y) {
  double s = a - b;
  double bv = a - s;
  double av = s + bv;
  *x = s;
  *y = (a - av) + (bv - b);
}

/* hi + lo == a, each half with at most 26 significant bits. */
static inline void split(double a, double *hi, double *lo) {
  double c = AQ_SPLITTER * a;
  double big = c - a;
  *hi = c - big;
  *lo = a - *hi;
}

/* x + y == a * b exactly, x = fl(a * b) (Dekker). */
static inline void two_prod(double a, double b, double *x, double *y) {
  double p = a * b;
  double ah, al, bh, bl;
  split(a, &ah, &al);
  split(b, &bh, &bl);
  double err = p - ah * bh;
  err -= al * bh;
  err -= ah * bl;
  *x = p;
  *y = al * bl - err;
}

/* ---------------------------------------------------------------------------
 * Expansion arithmetic.  An expansion is an array of doubles, increasing in
 * magnitude, non-overlapping, zero components removed; its value is their
 * exact sum.  Every routine returns the length of its output.
 * ------------------------------------------------------------------------- */

/* h = e + f.  h must not alias e or f; room for ne + nf components. */
static int exp_sum(int ne, const double *e, int nf, const double *f, double *h) {
  if (ne == 0) {
    for (int i = 0; i < nf; i++) h[i] = f[i];
    return nf;
  }
  if (nf == 0) {
    for (int i = 0; i < ne; i++) h[i] = e[i];
    return ne;
  }
  /* Merge by magnitude, adding each next component into a running sum Q;
   * the rounding error of each addition is an output component. */
  int i = 0, j = 0, n = 0;
  double q;
  if (fabs(e[0]) < fabs(f[0])) q = e[i++];
  else q = f[j++];
  while (i < ne || j < nf) {
    double g;
    if (j >= nf || (i < ne && fabs(e[i]) < fabs(f[j]))) g = e[i++];
    else g = f[j++];
    double s, t;
    two_sum(q, g, &s, &t);
    if (t != 0.0) h[n++] = t;
    q = s;
  }
  if (q != 0.0 || n == 0) h[n++] = q;
  if (n == 1 && h[0] == 0.0) n = 0;
  return n;
}

/* h = e * b for a double b.  Room for 2 ne components; h != e. */
static int exp_scale(int ne, const double *e, double b, double *h) {
  if (ne == 0 || b == 0.0) return 0;
  int n = 0;
  double q, t;
  two_prod(e[0], b, &q, &t);
  if (t != 0.0) h[n++] = t;
  for (int i = 1; i < ne; i++) {
    double ph, pl, s;
    two_prod(e[i], b, &ph, &pl);
    two_sum(q, pl, &s, &t);
    if (t != 0.0) h[n++] = t;
    two_sum(ph, s, &q, &t);
    if (t != 0.0) h[n++] = t;
  }
  if (q != 0.0) h[n++] = q;
  return n;
}

/* h = e * f.  tmp needs 2 ne components, acc/h need 2 ne nf each; h is
 * where the result lands (h, acc, tmp pairwise distinct). */
static int exp_mul(int ne, const double *e, int nf, const double *f, double *h,
                   double *acc, double *tmp) {
  /* Ping-pong between h and acc; copy once at the end if needed. */
  double *cur = h, *other = acc;
  int nh = 0;
  for (int j = 0; j < nf; j++) {
    int nt = exp_scale(ne, e, f[j], tmp);
    nh = exp_sum(nh, cur, nt, tmp, other);
    double *swap = cur;
    cur = other;
    other = swap;
  }
  if (cur != h)
    for (int i = 0; i < nh; i++) h[i] = cur[i];
  return nh;
}

/* h = -e, in place allowed. */
static void exp_negate(int ne, const double *e, double *h) {
  for (int i = 0; i < ne; i++) h[i] = -e[i];
}

/* Floating-point sum of the components, smallest first; for a
 * non-overlapping expansion its error is at most 4u times the magnitude of
 * the top component (the middle stage relies on this). */
static double exp_value(int ne, const double *e) {
  double s = 0.0;
  for (int i = 0; i < ne; i++) s += e[i];
  return s;
}

/* Approximate value whose sign is exactly the sign of the expansion (the
 * sign of its top component); `raw` returns the plain sum instead. */
static double exp_estimate(int ne, const double *e, int raw) {
  if (ne == 0) return 0.0;
  double s = exp_value(ne, e);
  double top = e[ne - 1];
  if (raw) return s;
  if ((s > 0.0) != (top > 0.0) || s == 0.0) return top;
  return s;
}

/* Exact a - b as an expansion of length 0..2. */
static int exp_diff_of(double a, double b, double *h) {
  double x, y;
  two_diff(a, b, &x, &y);
  int n = 0;
  if (y != 0.0) h[n++] = y;
  if (x != 0.0) h[n++] = x;
  return n;
}

/* Exact (e * f) for two expansions of length <= 2: result <= 8 terms. */
static int exp_mul2(int ne, const double *e, int nf, const double *f, double *h) {
  double acc[8], tmp[4];
  return exp_mul(ne, e, nf, f, h, acc, tmp);
}

/* ---------------------------------------------------------------------------
 * Exact determinants
 * ------------------------------------------------------------------------- */

/* The differences a predicate needs, each as an exact expansion of length
 * 0..2 (tail first, head last). */
typedef struct diffs {
  int n[6];
  double v[6][2];
} diffs;

/* Fill k differences p[i] - q[i]; return 1 if some difference is inexact. */
static int diffs_of(diffs *x, int k, const double *const *p, const double *const *q) {
  int tail = 0;
  for (int i = 0; i < k; i++) {
    x->n[i] = exp_diff_of(p[i / 2][i % 2], q[i / 2][i % 2], x->v[i]);
    tail |= x->n[i] == 2;
  }
  return tail;
}

/* The same differences with their tails dropped (the rounded values). */
static diffs diffs_heads(const diffs *x, int k) {
  diffs h;
  for (int i = 0; i < k; i++) {
    h.n[i] = x->n[i] > 0;
    h.v[i][0] = x->n[i] > 0 ? x->v[i][x->n[i] - 1] : 0.0;
  }
  return h;
}

/* Exact acx*bcy - acy*bcx of x = (acx, acy, bcx, bcy); approximation with
 * exactly the right sign (raw: the plain sum, see exp_estimate). */
static double orient2d_of(const diffs *x, int raw) {
  double l[8], r[8], det[16];
  int nl = exp_mul2(x->n[0], x->v[0], x->n[3], x->v[3], l);
  int nr = exp_mul2(x->n[1], x->v[1], x->n[2], x->v[2], r);
  exp_negate(nr, r, r);
  int nd = exp_sum(nl, l, nr, r, det);
  return exp_estimate(nd, det, raw);
}

/* Exact 2x2 minor px*qy - qx*py from difference expansions: <= 16 terms. */
static int minor2(int npx, const double *px, int npy, const double *py,
                  int nqx, const double *qx, int nqy, const double *qy,
                  double *h) {
  double s[8], t[8];
  int ns = exp_mul2(npx, px, nqy, qy, s);
  int nt = exp_mul2(nqx, qx, npy, py, t);
  exp_negate(nt, t, t);
  return exp_sum(ns, s, nt, t, h);
}

/* Exact lift px^2 + py^2: <= 16 terms. */
static int lift2(int npx, const double *px, int npy, const double *py, double *h) {
  double s[8], t[8];
  int ns = exp_mul2(npx, px, npx, px, s);
  int nt = exp_mul2(npy, py, npy, py, t);
  return exp_sum(ns, s, nt, t, h);
}

/* Exact incircle determinant of x = (adx, ady, bdx, bdy, cdx, cdy);
 * approximation with exactly the right sign (raw: see exp_estimate). */
static double incircle_of(const diffs *x, int raw) {
  const int *n = x->n;
  double mbc[16], mca[16], mab[16], la[16], lb[16], lc[16];
  int nbc = minor2(n[2], x->v[2], n[3], x->v[3], n[4], x->v[4], n[5], x->v[5], mbc);
  int nca = minor2(n[4], x->v[4], n[5], x->v[5], n[0], x->v[0], n[1], x->v[1], mca);
  int nab = minor2(n[0], x->v[0], n[1], x->v[1], n[2], x->v[2], n[3], x->v[3], mab);
  int nla = lift2(n[0], x->v[0], n[1], x->v[1], la);
  int nlb = lift2(n[2], x->v[2], n[3], x->v[3], lb);
  int nlc = lift2(n[4], x->v[4], n[5], x->v[5], lc);

  /* Each product: <= 2*16*16 = 512 terms; the sum of three <= 1536. */
  double pa[512], pb[512], pc[512], acc[512], tmp[32], s2[1024], det[1536];
  int npa = exp_mul(nla, la, nbc, mbc, pa, acc, tmp);
  int npb = exp_mul(nlb, lb, nca, mca, pb, acc, tmp);
  int npc = exp_mul(nlc, lc, nab, mab, pc, acc, tmp);
  int ns2 = exp_sum(npa, pa, npb, pb, s2);
  int nd = exp_sum(ns2, s2, npc, pc, det);
  return exp_estimate(nd, det, raw);
}

static double orient2d_exact(const double a[2], const double b[2], const double c[2]) {
  diffs x;
  const double *p[2] = {a, b}, *q[2] = {c, c};
  diffs_of(&x, 4, p, q);
  return orient2d_of(&x, 0);
}

static double incircle_exact(const double a[2], const double b[2], const double c[2],
                             const double d[2]) {
  diffs x;
  const double *p[3] = {a, b, c}, *q[3] = {d, d, d};
  diffs_of(&x, 6, p, q);
  return incircle_of(&x, 0);
}

/* ---------------------------------------------------------------------------
 * Public predicates
 * ------------------------------------------------------------------------- */

#if defined(__GNUC__)
#define AQ_COLD __attribute__((noinline, cold))
#else
#define AQ_COLD
#endif

/* Middle stage, when the filter fails.  Write every difference as
 * head + tail (|tail| <= u |head|).  If all tails are zero, the exact
 * determinant B of the heads is the answer.  Otherwise C = B + (the terms
 * of first order in the tails, in floating point) decides when
 *   |C| > c2 u^2 * permanent + 16 u |C|.
 * The right side bounds, for a degree-k determinant (k = 2 orient2d, 4
 * incircle): the terms of second and higher order in the tails
 * (<= (k(k-1)/2 + 1) u^2 per unit of permanent); the rounding of the
 * first-order terms (each <= u |monomial|, so together <= k u * permanent,
 * computed with a few roundings); the error of B's floating-point estimate
 * (<= 8 u |B|: B is a strongly non-overlapping expansion, so its top
 * component is at most 2 |B|), with |B| <= |C| + k u * permanent; and the
 * final addition.  Counted term by term that is below 32 u^2 (orient2d) and
 * 100 u^2 (incircle) per unit of permanent plus 13 u |C|; we use c2 = 64
 * and 128.  Otherwise: the exact determinant of the full differences. */
#define AQ_ORIENT_BOUND_C (64.0 * AQ_U * AQ_U)
#define AQ_INCIRCLE_BOUND_C (128.0 * AQ_U * AQ_U)
#define AQ_RESULT_BOUND_C (16.0 * AQ_U)

/* Head and tail of difference i of x. */
static double head_of(const diffs *x, int i) { return x->n[i] ? x->v[i][x->n[i] - 1] : 0.0; }
static double tail_of(const diffs *x, int i) { return x->n[i] == 2 ? x->v[i][0] : 0.0; }

static AQ_COLD double orient2d_slow(const double a[2], const double b[2],
                                    const double c[2], double sum) {
  diffs x;
  const double *p[2] = {a, b}, *q[2] = {c, c};
  if (!diffs_of(&x, 4, p, q)) return orient2d_of(&x, 0);
  diffs h = diffs_heads(&x, 4);
  double det = orient2d_of(&h, 1);
  double acx = head_of(&x, 0), acy = head_of(&x, 1), bcx = head_of(&x, 2), bcy = head_of(&x, 3);
  double tacx = tail_of(&x, 0), tacy = tail_of(&x, 1), tbcx = tail_of(&x, 2),
         tbcy = tail_of(&x, 3);
  det += (acx * tbcy + bcy * tacx) - (acy * tbcx + bcx * tacy);
  if (fabs(det) > AQ_ORIENT_BOUND_C * sum + AQ_RESULT_BOUND_C * fabs(det)) return det;
  return orient2d_of(&x, 0);
}

static AQ_COLD double incircle_slow(const double a[2], const double b[2],
                                    const double c[2], const double d[2], double perm) {
  diffs x;
  const double *p[3] = {a, b, c}, *q[3] = {d, d, d};
  if (!diffs_of(&x, 6, p, q)) return incircle_of(&x, 0);
  diffs h = diffs_heads(&x, 6);
  double det = incircle_of(&h, 1);
  double adx = head_of(&x, 0), ady = head_of(&x, 1), bdx = head_of(&x, 2);
  double bdy = head_of(&x, 3), cdx = head_of(&x, 4), cdy = head_of(&x, 5);
  double tadx = tail_of(&x, 0), tady = tail_of(&x, 1), tbdx = tail_of(&x, 2);
  double tbdy = tail_of(&x, 3), tcdx = tail_of(&x, 4), tcdy = tail_of(&x, 5);
  double la = adx * adx + ady * ady, lb = bdx * bdx + bdy * bdy, lc = cdx * cdx + cdy * cdy;
  double mbc = bdx * cdy - cdx * bdy, mca = cdx * ady - adx * cdy, mab = adx * bdy - bdx * ady;
  /* d/dt of L_a M_bc = 2 (a . ta) M_bc + L_a dM_bc, and cyclically */
  double corr =
      (2.0 * (adx * tadx + ady * tady) * mbc +
       la * ((bdx * tcdy + cdy * tbdx) - (cdx * tbdy + bdy * tcdx))) +
      (2.0 * (bdx * tbdx + bdy * tbdy) * mca +
       lb * ((cdx * tady + ady * tcdx) - (adx * tcdy + cdy * tadx))) +
      (2.0 * (cdx * tcdx + cdy * tcdy) * mab +
       lc * ((adx * tbdy + bdy * tadx) - (bdx * tady + ady * tbdx)));
  det += corr;
  if (fabs(det) > AQ_INCIRCLE_BOUND_C * perm + AQ_RESULT_BOUND_C * fabs(det)) return det;
  return incircle_of(&x, 0);
}

double aq_orient2d(const double a[2], const double b[2], const double c[2]) {
  double det, sum;
  if (aq_orient2d_filter(a, b, c, &det, &sum)) return det;
  return orient2d_slow(a, b, c, sum);
}

double aq_incircle(const double a[2], const double b[2], const double c[2],
                   const double d[2]) {
  double det, perm;
  if (aq_incircle_filter(a, b, c, d, &det, &perm)) return det;
  return incircle_slow(a, b, c, d, perm);
}

static int sign_of(double v) { return (v > 0.0) - (v < 0.0); }

int aq_orient2d_exact_sign(const double a[2], const double b[2], const double c[2]) {
  return sign_of(orient2d_exact(a, b, c));
}

int aq_incircle_exact_sign(const double a[2], const double b[2], const double c[2],
                           const double d[2]) {
  return sign_of(incircle_exact(a, b, c, d));
}
