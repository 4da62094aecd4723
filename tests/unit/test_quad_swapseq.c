/* test_quad_swapseq.c -- swap sequences (aq_quad_swapseq.c) on quad
 * meshes of random models converted with the sequences switched off
 * (aq_quad_opts.swap_sequences = 0):
 *   - the node and quad counts stay, boundary and interface nodes do not
 *     move, quads at model points keep their corners;
 *   - the valence cost falls by at least one half unit per sequence made;
 *   - no more quads than before are under sj 0.4 (a move keeps every
 *     quad it changes or moves at 0.4 or more), and the mesh stays a
 *     conforming, positively oriented all-quad mesh with a topology that
 *     rebuilds correctly;
 *   - every node that moved or whose quads changed is flagged in near;
 *   - sequences of up to three swaps find moves where single swaps
 *     (max_len 1, run until they find nothing) are done.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_swapseq_internal.h"
#include "aq_quad_test.h"
#include "aq_randmodel.h"
#include "aq_test.h"

static int32_t poor_quads(const aq_mesh2d *m) {
  int32_t n = 0;
  for (int32_t e = 0; e < m->nelems; e++) n += aq_q_quad_sj(m->xy, m->conn + 4 * e) < 0.4;
  return n;
}

static int32_t made_single, made_longer;

/* One call of the step, with every property above checked; returns the
 * sequences made. */
static int32_t step(const char *name, aq_mesh2d *m, const aq_boundary *b, int max_len) {
  aq_q_ctx q;
  int32_t nn = m->nnodes, ne = m->nelems, made = -1;
  double *xy0 = malloc(sizeof(double) * 2 * (size_t)nn);
  int32_t *conn0 = malloc(sizeof(int32_t) * 4 * (size_t)ne);
  aq_status s = aq_q_ctx_init(&q, m, b, NULL);
  AQ_CHECK(xy0 && conn0 && s == AQ_OK);
  if (!xy0 || !conn0 || s != AQ_OK) {
    aq_q_ctx_free(&q);
    free(xy0);
    free(conn0);
    return 0;
  }
  memcpy(xy0, m->xy, sizeof(double) * 2 * (size_t)nn);
  memcpy(conn0, m->conn, sizeof(int32_t) * 4 * (size_t)ne);
  long cost0 = aq_quad_test_valence_cost(m);
  int32_t poor0 = poor_quads(m);
  uint8_t *near = NULL;
  s = aq_quad_swap_sequences(&q, max_len, &near, &made);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, aq_strerror(s));
  AQ_CHECK_MSG(m->nnodes == nn && m->nelems == ne, "%s: counts changed", name);
  long cost1 = aq_quad_test_valence_cost(m);
  AQ_CHECK_MSG(made >= 0 && cost1 <= cost0 - made, "%s: %d sequences, valence cost %ld -> %ld", name,
               (int)made, cost0, cost1);
  AQ_CHECK_MSG(poor_quads(m) <= poor0, "%s: quads under sj 0.4: %d -> %d", name, (int)poor0,
               (int)poor_quads(m));
  aq_diag d;
  aq_status cs = aq_mesh2d_check(m, b, AQ_CHECK_ALLQUAD, &d);
  AQ_CHECK_MSG(cs == AQ_OK, "%s: check after sequences: %s", name, d.msg);
  AQ_CHECK_MSG(made == 0 || near != NULL, "%s: no change flags", name);
  for (int32_t v = 0; v < nn; v++) {
    int moved = m->xy[2 * v] != xy0[2 * v] || m->xy[2 * v + 1] != xy0[2 * v + 1];
    AQ_CHECK_MSG(!moved || m->node_kind[v] == AQ_NODE_INTERIOR, "%s: node %d (kind %d) moved", name,
                 (int)v, (int)m->node_kind[v]);
    AQ_CHECK_MSG(!moved || (near && near[v]), "%s: moved node %d not flagged", name, (int)v);
  }
  for (int32_t e = 0; e < ne; e++) {
    int changed = memcmp(m->conn + 4 * e, conn0 + 4 * e, 4 * sizeof(int32_t)) != 0;
    for (int j = 0; j < 4 && changed; j++) {
      int32_t v0 = conn0[4 * e + j], v1 = m->conn[4 * e + j];
      AQ_CHECK_MSG(m->node_kind[v0] != AQ_NODE_FIXED && m->node_kind[v1] != AQ_NODE_FIXED,
                   "%s: quad %d at a model point changed", name, (int)e);
      AQ_CHECK_MSG(near && near[v0] && near[v1], "%s: nodes of changed quad %d not flagged", name,
                   (int)e);
    }
  }
  AQ_CHECK(aq_q_topo_build(&q.topo, m) == AQ_OK);
  AQ_CHECK_MSG(aq_q_topo_check(&q.topo, m) == AQ_OK, "%s: topology after sequences", name);
  aq_q_ctx_free(&q);
  free(near);
  free(xy0);
  free(conn0);
  return made;
}

static void run(const char *name, char *text) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  AQ_CHECK(text != NULL);
  if (!text) return;
  aq_status s = aq_randmodel_square_mesh(text, &mod, &b, &m, &d);
  aq_quad_opts o = aq_quad_opts_default();
  o.swap_sequences = 0;
  if (s == AQ_OK) s = aq_quad_convert(m, b, &o, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  if (s == AQ_OK) {
    /* single swaps until none is left, then sequences */
    for (int k = 0; k < 20; k++) {
      int32_t n = step(name, m, b, 1);
      made_single += n;
      if (n == 0) break;
    }
    int32_t nl = step(name, m, b, AQ_QUAD_SEQ_MAX);
    if (getenv("AQ_TEST_VERBOSE")) printf("%s: %d nodes, %d sequences\n", name, (int)m->nnodes, (int)nl);
    made_longer += nl;
  }
  aq_randmodel_square_mesh_free(mod, b, m);
  free(text);
}

int main(void) {
  char name[32];
  for (uint64_t seed = 1; seed <= 6; seed++) {
    snprintf(name, sizeof name, "grid 3x2 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 3, 2));
    if (seed >= 4) { /* (the smaller polar models) */
      snprintf(name, sizeof name, "polar %d", (int)seed);
      run(name, aq_randmodel_polar(seed));
    }
    snprintf(name, sizeof name, "holes %d", (int)seed);
    run(name, aq_randmodel_holes(seed, 1));
  }
  printf("test_quad_swapseq: %d single swaps, then %d longer sequences\n", (int)made_single,
         (int)made_longer);
  AQ_CHECK_MSG(made_longer >= 50, "only %d sequences after the single swaps", (int)made_longer);
  return aq_test_result("test_quad_swapseq");
}
