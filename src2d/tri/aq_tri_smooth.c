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

#include "aq_predicates.h"
#include "aq_tri_internal.h"

/* Position of point v after the pending move (points below `first`
 * never move). */
static inline void moved(const double *xy, const float *disp, int32_t first, int32_t v,
                         double out[2]) {
  out[0] = xy[2 * v];
  out[1] = xy[2 * v + 1];
  if (v >= first) {
    out[0] += (double)disp[2 * (v - first)];
    out[1] += (double)disp[2 * (v - first) + 1];
  }
}

aq_status aq_tri_smooth(aq_cdt *c, int passes) {
  if (passes <= 0) return AQ_OK;
  const int32_t first = c->frame + 3; /* first free interior point */
  const int32_t np = c->np;
  if (np <= first) return AQ_OK;
  size_t n = (size_t)(np - first);
  /* displacements relative to the point itself: float is plenty even at
   * UTM coordinates, and a third of the memory of absolute sums */
  float *disp = malloc(sizeof(float) * 2 * n);
  float *cnt = malloc(sizeof(float) * n);
  if (!disp || !cnt) {
    free(disp);
    free(cnt);
    return AQ_ERR_NOMEM;
  }
  for (int pass = 0; pass < passes; pass++) {
    memset(disp, 0, sizeof(float) * 2 * n);
    memset(cnt, 0, sizeof(float) * n);
    double *xy = c->xy;
    for (int32_t t = 0; t < c->nt; t++) {
      if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
      const int32_t *v = c->tv + 3 * t;
      for (int i = 0; i < 3; i++) {
        int32_t p = v[i] - first;
        if (p < 0) continue;
        int32_t a = v[aq_cdt_nextv(i)], b = v[aq_cdt_prevv(i)];
        double px = xy[2 * v[i]], py = xy[2 * v[i] + 1];
        disp[2 * p] += (float)((xy[2 * a] - px) + (xy[2 * b] - px));
        disp[2 * p + 1] += (float)((xy[2 * a + 1] - py) + (xy[2 * b + 1] - py));
        cnt[p] += 2.0f;
      }
    }
    for (size_t p = 0; p < n; p++) {
      if (cnt[p] > 0) {
        disp[2 * p] /= cnt[p];
        disp[2 * p + 1] /= cnt[p];
      }
    }
    /* cancel the moves of the points of triangles that would invert */
    int changed = 1, rounds = 0;
    while (changed && rounds++ < 100) {
      changed = 0;
      for (int32_t t = 0; t < c->nt; t++) {
        if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
        const int32_t *v = c->tv + 3 * t;
        if (v[0] < first && v[1] < first && v[2] < first) continue;
        double p0[2], p1[2], p2[2];
        moved(xy, disp, first, v[0], p0);
        moved(xy, disp, first, v[1], p1);
        moved(xy, disp, first, v[2], p2);
        if (aq_orient2d_inline(p0, p1, p2) > 0) continue;
        for (int i = 0; i < 3; i++) {
          int32_t p = v[i] - first;
          if (p < 0 || (disp[2 * p] == 0 && disp[2 * p + 1] == 0)) continue;
          disp[2 * p] = 0;
          disp[2 * p + 1] = 0;
          changed = 1;
        }
      }
    }
    if (changed) break; /* cannot happen: with no move the mesh is the old one */
    for (size_t p = 0; p < n; p++) {
      xy[2 * (first + p)] += (double)disp[2 * p];
      xy[2 * (first + p) + 1] += (double)disp[2 * p + 1];
    }
    aq_cdt_lawson(c, 1);
  }
  free(disp);
  free(cnt);
  return AQ_OK;
}
