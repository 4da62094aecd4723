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

aq_status aq_tri_smooth(aq_cdt *c, int passes) {
  if (passes <= 0) return AQ_OK;
  const int32_t first = c->frame + 3; /* first free interior point */
  const int32_t np = c->np;
  if (np <= first) return AQ_OK;
  size_t n = (size_t)(np - first);
  double *sum = malloc(sizeof(double) * 2 * n);
  double *nxy = malloc(sizeof(double) * 2 * (size_t)np);
  float *cnt = malloc(sizeof(float) * n);
  if (!sum || !nxy || !cnt) {
    free(sum);
    free(nxy);
    free(cnt);
    return AQ_ERR_NOMEM;
  }
  for (int pass = 0; pass < passes; pass++) {
    memset(sum, 0, sizeof(double) * 2 * n);
    memset(cnt, 0, sizeof(float) * n);
    const double *xy = c->xy;
    for (int32_t t = 0; t < c->nt; t++) {
      if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
      const int32_t *v = c->tv + 3 * t;
      for (int i = 0; i < 3; i++) {
        int32_t p = v[i] - first;
        if (p < 0) continue;
        int32_t a = v[aq_cdt_nextv(i)], b = v[aq_cdt_prevv(i)];
        sum[2 * p] += xy[2 * a] + xy[2 * b];
        sum[2 * p + 1] += xy[2 * a + 1] + xy[2 * b + 1];
        cnt[p] += 2.0f;
      }
    }
    memcpy(nxy, xy, sizeof(double) * 2 * (size_t)np);
    for (size_t p = 0; p < n; p++) {
      if (cnt[p] > 0) {
        nxy[2 * (first + p)] = sum[2 * p] / cnt[p];
        nxy[2 * (first + p) + 1] = sum[2 * p + 1] / cnt[p];
      }
    }
    /* send back the points of triangles that would invert */
    int changed = 1, rounds = 0;
    while (changed && rounds++ < 50) {
      changed = 0;
      for (int32_t t = 0; t < c->nt; t++) {
        if (c->tdom[t] < 0 || (c->tf[t] & AQ_TF_DEAD)) continue;
        const int32_t *v = c->tv + 3 * t;
        if (v[0] < first && v[1] < first && v[2] < first) continue;
        if (aq_tri_orient(nxy + 2 * v[0], nxy + 2 * v[1], nxy + 2 * v[2]) > 0) continue;
        for (int i = 0; i < 3; i++) {
          int32_t p = v[i];
          if (p < first) continue;
          if (nxy[2 * p] != xy[2 * p] || nxy[2 * p + 1] != xy[2 * p + 1]) {
            nxy[2 * p] = xy[2 * p];
            nxy[2 * p + 1] = xy[2 * p + 1];
            changed = 1;
          }
        }
      }
    }
    if (changed) break; /* cannot happen: all points back is the old mesh */
    memcpy(c->xy, nxy, sizeof(double) * 2 * (size_t)np);
    aq_cdt_lawson(c, 1);
  }
  free(sum);
  free(nxy);
  free(cnt);
  return AQ_OK;
}
