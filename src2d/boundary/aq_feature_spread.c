/* aq_feature_spread.c -- thin tips (tri mode): the boundary's limited
 * spacing spread in the plane, as the tri stage spreads it into the
 * interior (aq_tri_grade.c).
 *
 * The grading of aq_feature.c runs along the boundary: a sample's
 * spacing grows by AQ_FS_GRADE per unit length of the boundary from the
 * limited samples.  The tri stage then spreads the boundary's limited
 * spacing into the interior by the same grade per unit of straight-line
 * distance.  Where the boundary turns back near a limited part, the two
 * disagree: beside a thin tip, the other edges at the tip point are a
 * tip's length away from the tip's graded side in the plane but, along
 * the boundary, the tip's length plus their own distance to the point.
 * In a river junction's 2-degree corner (tests/data/models/
 * river_width_junction_sliver.aqm) a bank node 6.4 from the tip side's
 * first 0.28 edge got a spacing of 6.9 (13.3 along the boundary), the
 * interior beside it 2.9, and the front's point for the interior's short
 * edges made a triangle of 19.6 degrees on the bank's 9.2 edge.  So, with
 * thin tips, every sample that is not frozen and every model point gets
 *     h(p) = min(h(p), min over limited samples and points q of
 *                h(q) + grade * |p - q|),
 * the interior's rule; it keeps the boundary grading (a grade in the
 * plane is one along the boundary too, which is never shorter).  Frozen
 * tip samples keep their spacing.
 *
 * Cost: the limited entries (a thin wedge's samples crowd at its tip, so
 * a uniform grid put hundreds in a cell and a query scanned them all) in
 * a k-d tree whose nodes keep their box and their smallest spacing; a
 * query skips a node whose smallest spacing plus the grade times its
 * box's distance cannot beat the best so far: O(n log n) build, about
 * O(log n) per sample.  The result is the exact minimum (a margin covers
 * the bound's rounding, SP_SLACK). */
#include <math.h>
#include <stdlib.h>

#include "aq_feature_internal.h"
#include "aq_select.h"

/* Entries per leaf: a few distance tests beat another level. */
#define SP_LEAF 8
/* A node's bound (sqrt) may round above a value of its entries (hypot)
 * by a few units in the last place; it is skipped only beyond this
 * relative margin, so the minimum is exact. */
#define SP_SLACK 1e-12

typedef struct sp_node {
  double lo[2], hi[2], hmin; /* box and smallest spacing of the entries */
  int32_t a, b;              /* entries idx[a..b)                      */
  int32_t kid;               /* first of two children, -1: a leaf      */
} sp_node;

typedef struct sp_tree {
  sp_node *nd;
  int32_t nn;
  int32_t *idx; /* entry numbers, grouped by node */
} sp_tree;

/* Node k over idx[a..b): its box and smallest spacing, split at the
 * median of the box's longer side while more than SP_LEAF entries. */
static void sp_build_node(sp_tree *T, int32_t k, int32_t a, int32_t b, const double *xy, const double *h) {
  sp_node *n = &T->nd[k];
  n->a = a;
  n->b = b;
  n->kid = -1;
  n->lo[0] = n->lo[1] = INFINITY;
  n->hi[0] = n->hi[1] = -INFINITY;
  n->hmin = INFINITY;
  /* (comparisons, not fmin and fmax: those are library calls here) */
  for (int32_t j = a; j < b; j++) {
    const double *x = xy + 2 * T->idx[j];
    for (int d = 0; d < 2; d++) {
      if (x[d] < n->lo[d]) n->lo[d] = x[d];
      if (x[d] > n->hi[d]) n->hi[d] = x[d];
    }
    if (h[T->idx[j]] < n->hmin) n->hmin = h[T->idx[j]];
  }
  if (b - a <= SP_LEAF) return;
  int ax = n->hi[1] - n->lo[1] > n->hi[0] - n->lo[0];
  int32_t m = a + (b - a) / 2, kid = T->nn;
  aq_select_kth(T->idx, a, b - 1, m, xy, ax);
  T->nn += 2;
  n->kid = kid; /* (n may move no more: the node array is not grown) */
  sp_build_node(T, kid, a, m, xy, h);
  sp_build_node(T, kid + 1, m, b, xy, h);
}

/* The tree of the limited entries; 0 on OOM (*nlim: how many). */
static int sp_build(sp_tree *T, int32_t n, const double *xy, const double *h, const double *h0, int32_t *nlim) {
  int32_t m = 0;
  for (int32_t v = 0; v < n; v++) m += h[v] < h0[v] * (1.0 - AQ_FS_CHANGED);
  *nlim = m;
  if (m == 0) return 1;
  T->idx = malloc(sizeof(int32_t) * (size_t)m);
  /* a binary tree with leaves of at least SP_LEAF / 2 entries */
  T->nd = malloc(sizeof(sp_node) * (4 * (size_t)m / SP_LEAF + 4));
  if (!T->idx || !T->nd) return 0;
  m = 0;
  for (int32_t v = 0; v < n; v++)
    if (h[v] < h0[v] * (1.0 - AQ_FS_CHANGED)) T->idx[m++] = v;
  T->nn = 1;
  sp_build_node(T, 0, 0, m, xy, h);
  return 1;
}

/* Lower bound of h[q] + grade |p - q| over node n's entries (sqrt, not
 * the slower hypot of the values themselves: the query allows for the
 * rounding with SP_SLACK). */
static double sp_bound(const sp_node *n, const double p[2], double grade) {
  double dx = p[0] < n->lo[0] ? n->lo[0] - p[0] : p[0] > n->hi[0] ? p[0] - n->hi[0] : 0.0;
  double dy = p[1] < n->lo[1] ? n->lo[1] - p[1] : p[1] > n->hi[1] ? p[1] - n->hi[1] : 0.0;
  return n->hmin + grade * sqrt(dx * dx + dy * dy);
}

/* min(hp, min over the entries q of h[q] + grade |p - q|); a node is
 * skipped when its bound exceeds the best by more than rounding. */
static double sp_query(const sp_tree *T, const double *xy, const double *h, const double p[2], double hp,
                       double grade, int32_t *stack, double *sb) {
  int32_t top = 0;
  stack[top] = 0;
  sb[top++] = sp_bound(&T->nd[0], p, grade);
  while (top > 0) {
    top--;
    if (sb[top] * (1.0 - SP_SLACK) >= hp) continue;
    const sp_node *n = &T->nd[stack[top]];
    if (n->kid < 0) {
      for (int32_t j = n->a; j < n->b; j++) {
        int32_t v = T->idx[j];
        double hv = h[v] + grade * hypot(p[0] - xy[2 * v], p[1] - xy[2 * v + 1]);
        if (hv < hp) hp = hv;
      }
      continue;
    }
    /* the nearer child last, so that it is searched first */
    double b0 = sp_bound(&T->nd[n->kid], p, grade), b1 = sp_bound(&T->nd[n->kid + 1], p, grade);
    int near1 = b1 < b0;
    stack[top] = n->kid + !near1; /* the farther */
    sb[top++] = near1 ? b0 : b1;
    stack[top] = n->kid + near1;
    sb[top++] = near1 ? b1 : b0;
  }
  return hp;
}

int aq_fs_spread(int32_t n, const double *xy, double *h, const double *h0, const int8_t *fz,
                 double grade) {
  sp_tree T = {0};
  int32_t nlim = 0;
  /* the sources' values as the grading left them: one pass, since a
   * value spread in the plane is graded in the plane already */
  double *hq = malloc(sizeof(double) * ((size_t)n + 1));
  /* depth-first: at most one pending sibling per level, 64 levels */
  int32_t *stack = malloc(sizeof(int32_t) * 2 * 64);
  double *sb = malloc(sizeof(double) * 2 * 64); /* their bounds */
  int ok = hq && stack && sb;
  if (ok) for (int32_t v = 0; v < n; v++) hq[v] = h[v];
  ok = ok && sp_build(&T, n, xy, hq, h0, &nlim);
  if (ok && nlim > 0) {
    for (int32_t v = 0; v < n; v++) {
      if (fz[v]) continue;
      double hp = fmin(h[v], h0[v]), hn = sp_query(&T, xy, hq, xy + 2 * v, hp, grade, stack, sb);
      if (hn < hp) h[v] = hn;
    }
  }
  free(hq);
  free(stack);
  free(sb);
  free(T.nd);
  free(T.idx);
  return ok;
}
