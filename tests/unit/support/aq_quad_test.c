/* aq_quad_test.c -- helpers shared by the quad-stage tests. */
#include "aq_quad_test.h"

#include <stdlib.h>

#include "aq_quad_internal.h"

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
