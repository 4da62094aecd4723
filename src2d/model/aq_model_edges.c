/* aq_model_edges.c -- the model's edge table (aq_model_priv.h): every
 * loop edge once, with the loops that use it in each direction.  Both
 * the semantic checks (aq_model_validate.c) and the geometric ones
 * (aq_model_geom.c) build it. */
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"

void aq_edges_free(aq_edges *e) {
  free(e->a);
  free(e->b);
  free(e->use_start);
  free(e->use_loop);
  free(e->use_fwd);
  free(e->loop_domain);
  aq_hmap_free(&e->map);
  memset(e, 0, sizeof *e);
}

aq_status aq_edges_build(const aq_model *m, aq_edges *e) {
  memset(e, 0, sizeof *e);
  int32_t nl = m->loop_start[m->nloops];
  e->a = malloc(((size_t)nl + 1) * sizeof *e->a);
  e->b = malloc(((size_t)nl + 1) * sizeof *e->b);
  e->use_start = calloc((size_t)nl + 2, sizeof *e->use_start);
  e->use_loop = malloc(((size_t)nl + 1) * sizeof *e->use_loop);
  e->use_fwd = malloc(((size_t)nl + 1) * sizeof *e->use_fwd);
  e->loop_domain = malloc(((size_t)m->nloops + 1) * sizeof *e->loop_domain);
  int32_t *eid = malloc(((size_t)nl + 1) * sizeof *eid); /* edge of each loop slot */
  if (!e->a || !e->b || !e->use_start || !e->use_loop || !e->use_fwd || !e->loop_domain ||
      !eid || aq_hmap_init(&e->map, (size_t)nl) != AQ_OK) {
    free(eid);
    aq_edges_free(e);
    return AQ_ERR_NOMEM;
  }
  for (int32_t dm = 0; dm < m->ndomains; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++)
      e->loop_domain[l] = dm;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s;
    for (int32_t k = 0; k < n; k++) {
      int32_t p = m->loop_pts[s + k], q = m->loop_pts[s + (k + 1) % n], old;
      if (aq_hmap_put(&e->map, aq_edge_key(p, q), e->n, &old) != AQ_OK) {
        free(eid);
        aq_edges_free(e);
        return AQ_ERR_NOMEM;
      }
      if (old < 0) {
        e->a[e->n] = p < q ? p : q;
        e->b[e->n] = p < q ? q : p;
        old = e->n++;
      }
      eid[s + k] = old;
      e->use_start[old + 1]++;
    }
  }
  for (int32_t i = 0; i < e->n; i++) e->use_start[i + 1] += e->use_start[i];
  for (int32_t l = 0; l < m->nloops; l++) { /* fill in loop order, using use_start as cursor */
    int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s;
    for (int32_t k = 0; k < n; k++) {
      int32_t id = eid[s + k], slot = e->use_start[id]++;
      e->use_loop[slot] = l;
      e->use_fwd[slot] = (int8_t)(m->loop_pts[s + k] == e->a[id]);
    }
  }
  for (int32_t i = e->n; i > 0; i--) e->use_start[i] = e->use_start[i - 1];
  e->use_start[0] = 0;
  free(eid);
  return AQ_OK;
}

