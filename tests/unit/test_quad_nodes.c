/* test_quad_nodes.c -- the moves that add or remove nodes, on the
 * finished quad meshes of random models (converted without the swap
 * sequences, which come after these moves), asked for more than the
 * pipeline asks:
 *   - node splits (aq_quad_split.c) with a larger budget: every split
 *     adds one node and one quad, the valence cost falls by at least 4
 *     half units per split, the new quads have sj above 0.05, and the
 *     changed nodes are flagged;
 *   - the clean-up's shedding (aq_quad_cleanup with max_nodes) told to
 *     remove 2% of the nodes (the pipeline's margin): nodes and quads fall
 *     by the same count, the valence cost does not rise, and every quad
 *     keeps sj above 0.05; where that does not reach max_nodes, shedding
 *     as in the pipeline's last clean-up (a collapse may add up to 2 half
 *     units of cost) follows, and the two together reach max_nodes (the
 *     clean-up's own collapses may go further) on at least three meshes
 *     in four.
 *   - narrow tips (aq_quad_open_tips) on the triangle mesh first: each
 *     opened tip adds one interior node and two triangles, and the mesh
 *     stays a conforming, positively oriented triangle mesh with the
 *     parity rule T = 2I + B - 2 + 2H and an even T in every domain.
 * After the splits and the shedding the mesh stays a conforming,
 * positively oriented all-quad mesh and the topology is rebuilt
 * correctly. */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_cleanup_internal.h"
#include "aq_quad_split_internal.h"
#include "aq_quad_tip_internal.h"
#include "aq_quad_test.h"
#include "aq_randmodel.h"
#include "aq_test.h"

static int32_t total_splits, total_shed, shed_runs, shed_reached, total_tips;

/* Narrow tips opened on the triangle mesh m. */
static void tips(const char *name, aq_mesh2d *m, const aq_boundary *b) {
  aq_diag d;
  int32_t nn = m->nnodes, ne = m->nelems, added = -1;
  aq_q_ctx q;
  aq_status s = aq_q_ctx_init(&q, m, b, NULL);
  if (s == AQ_OK) s = aq_quad_open_tips(&q, &added);
  aq_q_ctx_free(&q);
  AQ_CHECK_MSG(s == AQ_OK, "%s: tips: %s", name, aq_strerror(s));
  AQ_CHECK_MSG(added >= 0 && m->nnodes == nn + added && m->nelems == ne + 2 * added,
               "%s: %d tips, nodes %d -> %d, triangles %d -> %d", name, added, nn, m->nnodes, ne,
               m->nelems);
  aq_status cs = aq_mesh2d_check(m, b, AQ_CHECK_PARITY, &d);
  AQ_CHECK_MSG(cs == AQ_OK, "%s: check after opening tips: %s", name, d.msg);
  total_tips += added > 0 ? added : 0;
}

/* Shedding on m: the clean-up asked to keep at most 98% of the nodes. */
static void shed(const char *name, aq_mesh2d *m, const aq_boundary *b) {
  aq_q_ctx q;
  AQ_CHECK(aq_q_ctx_init(&q, m, b, NULL) == AQ_OK);
  aq_q_topo *t = &q.topo;
  aq_diag d;
  int32_t nn = m->nnodes, ne = m->nelems, max_nodes = nn - nn / 50;
  long cost0 = aq_quad_test_valence_cost(m);
  const aq_q_clean_opts o = {0.05, max_nodes, 0};
  aq_status s = aq_quad_cleanup(&q, &o, NULL);
  AQ_CHECK_MSG(s == AQ_OK, "%s: shed: %s", name, aq_strerror(s));
  int32_t gone = nn - m->nnodes;
  AQ_CHECK_MSG(gone >= 0 && ne - m->nelems == gone, "%s: shedding to %d: nodes %d -> %d, quads %d -> %d",
               name, max_nodes, nn, m->nnodes, ne, m->nelems);
  long cost1 = aq_quad_test_valence_cost(m);
  AQ_CHECK_MSG(cost1 <= cost0, "%s: shedding: valence cost %ld -> %ld", name, cost0, cost1);
  if (s == AQ_OK && m->nnodes > max_nodes) {
    /* then as the pipeline's last clean-up: a collapse may add up to 2
     * half units of valence cost */
    int32_t n1 = m->nnodes;
    const aq_q_clean_opts o2 = {0.05, max_nodes, 2};
    s = aq_quad_cleanup(&q, &o2, NULL);
    AQ_CHECK_MSG(s == AQ_OK, "%s: shed with loss: %s", name, aq_strerror(s));
    long cost2 = aq_quad_test_valence_cost(m);
    AQ_CHECK_MSG(cost2 <= cost1 + 2L * (n1 - m->nnodes), "%s: shedding %d nodes: valence cost %ld -> %ld",
                 name, (int)(n1 - m->nnodes), cost1, cost2);
    gone = nn - m->nnodes;
    AQ_CHECK_MSG(gone >= 0 && ne - m->nelems == gone, "%s: shedding with loss: nodes %d -> %d, quads %d -> %d",
                 name, nn, m->nnodes, ne, m->nelems);
  }
  shed_reached += m->nnodes <= max_nodes;
  shed_runs++;
  aq_status cs = aq_mesh2d_check(m, b, AQ_CHECK_ALLQUAD, &d);
  AQ_CHECK_MSG(cs == AQ_OK, "%s: check after shedding: %s", name, d.msg);
  for (int32_t e = 0; e < m->nelems; e++)
    AQ_CHECK_MSG(aq_q_quad_sj(m->xy, m->conn + 4 * e) > 0.05, "%s: quad %d poor after shedding",
                 name, (int)e);
  AQ_CHECK(aq_q_topo_build(t, m) == AQ_OK);
  AQ_CHECK_MSG(aq_q_topo_check(t, m) == AQ_OK, "%s: topology after shedding", name);
  total_shed += gone > 0 ? gone : 0;
  aq_q_ctx_free(&q);
}

/* The moves on the mesh of model text (taken); convert == 0: the tips
 * only, on the triangle mesh. */
static void run(const char *name, char *text, int convert) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  AQ_CHECK(text != NULL);
  if (!text) return;
  aq_status s = aq_randmodel_square_mesh(text, &mod, &b, &m, &d);
  if (s == AQ_OK) tips(name, m, b);
  /* (without the swap sequences, which the pipeline runs after the
   * splits and the shedding) */
  aq_quad_opts o = aq_quad_opts_default();
  o.swap_sequences = 0;
  if (s == AQ_OK && convert) s = aq_quad_convert(m, b, &o, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  if (s == AQ_OK && convert) {
    aq_q_ctx q;
    AQ_CHECK(aq_q_ctx_init(&q, m, b, NULL) == AQ_OK);
    aq_q_topo *t = &q.topo;
    int32_t nn = m->nnodes, ne = m->nelems, nsplit = -1;
    long cost0 = aq_quad_test_valence_cost(m);
    uint8_t *near = NULL;
    s = aq_quad_split_nodes(&q, m->nnodes / 10 + 1, &near, &nsplit);
    AQ_CHECK_MSG(s == AQ_OK, "%s: split: %s", name, aq_strerror(s));
    AQ_CHECK_MSG(m->nnodes == nn + nsplit && m->nelems == ne + nsplit,
                 "%s: %d splits, nodes %d -> %d, quads %d -> %d", name, nsplit, nn, m->nnodes, ne,
                 m->nelems);
    long cost1 = aq_quad_test_valence_cost(m);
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
    AQ_CHECK(aq_q_topo_build(t, m) == AQ_OK);
    AQ_CHECK_MSG(aq_q_topo_check(t, m) == AQ_OK, "%s: topology after splits", name);
    total_splits += nsplit > 0 ? nsplit : 0;
    free(near);
    aq_q_ctx_free(&q);
    shed(name, m, b);
  }
  aq_randmodel_square_mesh_free(mod, b, m);
  free(text);
}

int main(void) {
  char name[32];
  for (uint64_t seed = 1; seed <= 8; seed++) {
    snprintf(name, sizeof name, "grid 3x2 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 3, 2), 1);
    snprintf(name, sizeof name, "grid 4x4 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 4, 4), 1);
    snprintf(name, sizeof name, "polar %d", (int)seed);
    run(name, aq_randmodel_polar(seed), 1);
  }
  /* narrow tips are rare: also the polar models of test_quad's seeds,
   * triangle meshes only */
  for (uint64_t seed = 1000; seed < 1012; seed++) {
    snprintf(name, sizeof name, "polar %d", (int)seed);
    run(name, aq_randmodel_polar(seed), 0);
  }
  /* the properties above must have been exercised */
  AQ_CHECK_MSG(total_splits >= 20, "only %d splits made", (int)total_splits);
  AQ_CHECK_MSG(total_shed >= 100, "only %d nodes shed", (int)total_shed);
  AQ_CHECK_MSG(total_tips >= 4, "only %d tips opened", (int)total_tips);
  printf("test_quad_nodes: %d tips, %d splits; %d nodes shed, %d of %d meshes down to 98%%\n",
         (int)total_tips, (int)total_splits, (int)total_shed, (int)shed_reached, (int)shed_runs);
  AQ_CHECK_MSG(shed_reached * 4 >= shed_runs * 3, "shedding reached 98%% of the nodes on %d of %d",
               (int)shed_reached, (int)shed_runs);
  return aq_test_result("test_quad_nodes");
}
