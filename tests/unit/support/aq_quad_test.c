/* aq_quad_test.c -- helpers shared by the quad-stage tests. */
#include "aq_quad_test.h"

#include <stdlib.h>

#include "aq_quad_internal.h"
#include "aq_test.h"

long aq_quad_test_valence_cost(const aq_mesh2d *m) {
  int32_t *val = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  int8_t *ideal = malloc((size_t)m->nnodes + 1);
  long c = -1;
  if (val && ideal) {
    aq_q_valences(m, val, ideal);
    c = 0;
    for (int32_t v = 0; v < m->nnodes; v++) c += aq_q_valence_cost(m, v, val[v], ideal[v]);
  }
  free(val);
  free(ideal);
  return c;
}

void aq_quad_test_targets(const char *what, const aq_quad_worst *w) {
  AQ_CHECK_MSG(w->sj_min >= 0.30, "%s: worst sj_min %.6f < 0.30", what, w->sj_min);
  AQ_CHECK_MSG(w->sj_mean >= 0.90, "%s: worst sj_mean %.4f < 0.90", what, w->sj_mean);
  AQ_CHECK_MSG(w->ge05 >= 0.98, "%s: worst share >= 0.5 %.4f < 0.98", what, w->ge05);
  AQ_CHECK_MSG(w->angle <= 165.0, "%s: largest angle %.1f > 165", what, w->angle);
  AQ_CHECK_MSG(w->irr <= 0.20, "%s: irregular share %.3f > 0.20", what, w->irr);
  AQ_CHECK_MSG(w->grow <= 0.02, "%s: node growth %.2f%% > 2%%", what, 100.0 * w->grow);
}
