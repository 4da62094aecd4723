/* test_quad_split.c -- node splits (aq_quad_split.c) on the finished quad
 * meshes of random models, with a budget larger than the pipeline's:
 * every split adds one node and one quad, the mesh stays a conforming,
 * positively oriented all-quad mesh whose changed quads have sj above
 * 0.05, the valence cost falls by at least 4 half units per split, the
 * topology is rebuilt correctly, and the changed nodes are flagged. */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_internal.h"
#include "aq_randmodel.h"
#include "aq_test.h"

static long total_cost(const aq_mesh2d *m) {
  int32_t *val = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  int8_t *ideal = malloc((size_t)m->nnodes + 1);
  long c = 0;
  if (val && ideal) {
    aq_q_valences(m, val, ideal);
    for (int32_t v = 0; v < m->nnodes; v++) c += aq_q_valence_cost(m, v, val[v], ideal[v]);
  }
  free(val);
  free(ideal);
  return c;
}

static int32_t total_splits;

static void run(const char *name, char *text) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  AQ_CHECK(text != NULL);
  if (!text) return;
  aq_status s = aq_randmodel_square_mesh(text, &mod, &b, &m, &d);
  if (s == AQ_OK) s = aq_quad_convert(m, b, NULL, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  if (s == AQ_OK) {
    aq_q_topo t;
    memset(&t, 0, sizeof t);
    int32_t nn = m->nnodes, ne = m->nelems, nsplit = -1;
    long cost0 = total_cost(m);
    uint8_t *near = NULL;
    s = aq_quad_split_nodes(m, &t, m->nnodes / 10 + 1, &near, &nsplit);
    AQ_CHECK_MSG(s == AQ_OK, "%s: split: %s", name, aq_strerror(s));
    AQ_CHECK_MSG(m->nnodes == nn + nsplit && m->nelems == ne + nsplit,
                 "%s: %d splits, nodes %d -> %d, quads %d -> %d", name, nsplit, nn, m->nnodes, ne,
                 m->nelems);
    long cost1 = total_cost(m);
    AQ_CHECK_MSG(cost1 <= cost0 - 4L * nsplit, "%s: %d splits, valence cost %ld -> %ld", name,
                 nsplit, cost0, cost1);
    aq_status cs = aq_mesh2d_check(m, b, AQ_CHECK_ALLQUAD, &d);
    AQ_CHECK_MSG(cs == AQ_OK, "%s: check after splits: %s", name, d.msg);
    /* the new quads (at the end) are sound; every new node is flagged */
    for (int32_t e = ne; e < m->nelems; e++)
      AQ_CHECK_MSG(aq_q_quad_sj(m->xy, m->conn + 4 * e) > 0.05, "%s: new quad %d poor", name, (int)e);
    AQ_CHECK_MSG(nsplit == 0 || near != NULL, "%s: no change flags", name);
    for (int32_t v = nn; v < m->nnodes && near; v++)
      AQ_CHECK_MSG(near[v] == 1, "%s: new node %d not flagged", name, (int)v);
    AQ_CHECK(aq_q_topo_build(&t, m) == AQ_OK);
    AQ_CHECK_MSG(aq_q_topo_check(&t, m) == AQ_OK, "%s: topology after splits", name);
    total_splits += nsplit > 0 ? nsplit : 0;
    free(near);
    aq_q_topo_free(&t);
  }
  aq_mesh2d_destroy(m);
  aq_boundary_destroy(b);
  aq_model_destroy(mod);
  free(text);
}

int main(void) {
  char name[32];
  for (uint64_t seed = 1; seed <= 8; seed++) {
    snprintf(name, sizeof name, "grid 3x2 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 3, 2));
    snprintf(name, sizeof name, "grid 4x4 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 4, 4));
    snprintf(name, sizeof name, "polar %d", (int)seed);
    run(name, aq_randmodel_polar(seed));
  }
  /* the property above must have been exercised */
  AQ_CHECK_MSG(total_splits >= 20, "only %d splits made", (int)total_splits);
  return aq_test_result("test_quad_split");
}
