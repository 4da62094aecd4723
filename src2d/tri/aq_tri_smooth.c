/* aq_tri_smooth.c -- Laplacian smoothing of the interior points that
 * never inverts a triangle, each pass followed by Lawson flips.
 *
 * One pass moves every interior point to the mean of its neighbours at
 * once (Jacobi), then any triangle that would lose its positive
 * orientation (exact predicate) sends its interior points back to where
 * they were, repeated until every triangle is positive.  Boundary nodes
 * and wells never move. */
#include <stdlib.h>
#include <string.h>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "aq_predicates.h"
#include "aq_tri_internal.h"

/* Add the two edge vectors from corner o (point first + p, p >= 0) of a
 * triangle to its sums, rounded to float.  With SSE2, x and y go side by
 * side through the same IEEE operations (subtract, add, round to float,
 * add in float: element-wise, so the sums are the scalar ones bit for
 * bit). */
static inline void add_corner(float *disp, float *cnt, int32_t p, const double *o, const double *a,
                              const double *b) {
#if defined(__SSE2__)
  __m128d vo = _mm_loadu_pd(o);
  __m128d sum = _mm_add_pd(_mm_sub_pd(_mm_loadu_pd(a), vo), _mm_sub_pd(_mm_loadu_pd(b), vo));
  __m64 *d = (__m64 *)(void *)(disp + 2 * p);
  __m128 acc = _mm_loadl_pi(_mm_setzero_ps(), d);
  _mm_storel_pi(d, _mm_add_ps(acc, _mm_cvtpd_ps(sum)));
#else
  disp[2 * p] += (float)((a[0] - o[0]) + (b[0] - o[0]));
  disp[2 * p + 1] += (float)((a[1] - o[1]) + (b[1] - o[1]));
#endif
  cnt[p] += 2.0f;
}

/* The displacement sums of one pass: for every interior point, the sum
 * over its domain triangles (in triangle order) of the two edge vectors
 * from it, each triangle's sum rounded to float.  Corners written out
 * (no loop over them) so that each point is loaded once. */
static void accumulate(const aq_cdt *c, int32_t first, float *disp, float *cnt) {
  const double *xy = c->xy;
  const int32_t *tv = c->tv, *tdom = c->tdom;
  const uint8_t *tf = c->tf;
  const int32_t nt = c->nt;
  for (int32_t t = 0; t < nt; t++) {
    if (tdom[t] < 0 || (tf[t] & AQ_TF_DEAD)) continue;
    const int32_t *v = tv + 3 * t;
    const double *q0 = xy + 2 * v[0], *q1 = xy + 2 * v[1], *q2 = xy + 2 * v[2];
    if (v[0] >= first) add_corner(disp, cnt, v[0] - first, q0, q1, q2);
    if (v[1] >= first) add_corner(disp, cnt, v[1] - first, q1, q2, q0);
    if (v[2] >= first) add_corner(disp, cnt, v[2] - first, q2, q0, q1);
  }
}

/* Cancel the moves of the points of triangles that the pending move
 * (positions nxy) would invert, until none would; nxy follows.  Returns
 * 1 if triangles still invert after the rounds. */
static int cancel_inversions(const aq_cdt *c, int32_t first, float *disp, double *nxy) {
  const double *xy = c->xy;
  const int32_t *tv = c->tv, *tdom = c->tdom;
  const uint8_t *tf = c->tf;
  const int32_t nt = c->nt;
  int changed = 1, rounds = 0;
  while (changed && rounds++ < 100) {
    changed = 0;
    for (int32_t t = 0; t < nt; t++) {
      if (tdom[t] < 0 || (tf[t] & AQ_TF_DEAD)) continue;
      const int32_t *v = tv + 3 * t;
      if (v[0] < first && v[1] < first && v[2] < first) continue;
      if (aq_orient2d_inline(nxy + 2 * v[0], nxy + 2 * v[1], nxy + 2 * v[2]) > 0) continue;
      for (int i = 0; i < 3; i++) {
        int32_t p = v[i] - first;
        if (p < 0 || (disp[2 * p] == 0 && disp[2 * p + 1] == 0)) continue;
        disp[2 * p] = 0;
        disp[2 * p + 1] = 0;
        /* the same sum as every pending position: xy + (double)disp */
        nxy[2 * v[i]] = xy[2 * v[i]] + (double)disp[2 * p];
        nxy[2 * v[i] + 1] = xy[2 * v[i] + 1] + (double)disp[2 * p + 1];
        changed = 1;
      }
    }
  }
  return changed;
}

aq_status aq_tri_smooth(aq_cdt *c, int passes) {
  if (passes <= 0) return AQ_OK;
  const int32_t first = c->frame + 3 + c->nseed; /* first free interior point */
  const int32_t np = c->np;
  if (np <= first) return AQ_OK;
  size_t n = (size_t)(np - first);
  /* displacements relative to the point itself: float is plenty even at
   * UTM coordinates, and a third of the memory of absolute sums; nxy:
   * every point where the pending move puts it, so that the inversion
   * test reads positions instead of adding each one per triangle; once
   * accepted it becomes c->xy (same capacity) and the old array the next
   * pass's nxy */
  float *disp = malloc(sizeof(float) * 2 * n);
  float *cnt = malloc(sizeof(float) * n);
  double *nxy = malloc(sizeof(double) * 2 * (size_t)c->cap_p); /* swaps with c->xy */
  if (!disp || !cnt || !nxy) {
    free(disp);
    free(cnt);
    free(nxy);
    return AQ_ERR_NOMEM;
  }
  memcpy(nxy, c->xy, sizeof(double) * 2 * (size_t)first); /* never move */
  for (int pass = 0; pass < passes; pass++) {
    memset(disp, 0, sizeof(float) * 2 * n);
    memset(cnt, 0, sizeof(float) * n);
    double *xy = c->xy;
    accumulate(c, first, disp, cnt);
    for (size_t p = 0; p < n; p++) {
      if (cnt[p] > 0) {
        disp[2 * p] /= cnt[p];
        disp[2 * p + 1] /= cnt[p];
      }
      nxy[2 * (first + p)] = xy[2 * (first + p)] + (double)disp[2 * p];
      nxy[2 * (first + p) + 1] = xy[2 * (first + p) + 1] + (double)disp[2 * p + 1];
    }
    /* cancel the moves of the points of triangles that would invert */
    if (cancel_inversions(c, first, disp, nxy))
      break; /* cannot happen: with no move the mesh is the old one */
    c->xy = nxy; /* the new positions; the old array holds the same fixed points */
    nxy = xy;
    aq_cdt_lawson(c, 1);
  }
  free(disp);
  free(cnt);
  free(nxy);
  return AQ_OK;
}
