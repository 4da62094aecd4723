/* test_quad_residual_threads.c -- the residual movement's domains side by
 * side (aq_quad_residual.c): from the advancing front's matching on the
 * triangle meshes of random multi-domain models, aq_quad_residual_move
 * on 1 and on 2 threads must leave
 *   - the triangles' neighbours equal to a fresh adjacency of the mesh
 *     the flips left (aq_q_adjacency: what aq_qt_relink_interfaces has to
 *     restore across interface edges after the domains' run);
 *   - every cached pair quality equal to one computed afresh (the
 *     qualities across interface edges towards a flipped triangle are
 *     dropped after the run, not by the flip; from the front's matching
 *     no quality across an interface edge is cached yet, so this part
 *     guards the open edges' caches only);
 *   - a matching of neighbours across open edges;
 *   - the same matching, connectivity and move counts on both thread
 *     counts.
 * At least some flips must change triangles at an interface edge, or
 * the test does not see the relinking (checked). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_front_internal.h"
#include "aq_quad_residual_internal.h"
#include "aq_quad_topo_internal.h"
#include "aq_randmodel.h"
#include "aq_test.h"

/* What one run leaves: matching, connectivity (3 per triangle) and
 * moves per domain (owned). */
typedef struct run_out {
  int32_t nt, nd;
  int32_t *mate, *conn, *moves;
} run_out;

static void out_free(run_out *o) {
  free(o->mate);
  free(o->conn);
  free(o->moves);
  memset(o, 0, sizeof *o);
}

/* The pairing state's neighbours and cached qualities against the mesh;
 * *xflip: triangles whose corners the run changed that have an edge
 * across an interface. */
static void check_state(const char *what, const aq_qt *c, const int32_t *conn0, int32_t *xflip) {
  const aq_mesh2d *m = c->m;
  int32_t *nb4 = NULL, bad = 0, badq = 0, badm = 0;
  AQ_CHECK(aq_q_adjacency(m, &nb4) == AQ_OK);
  if (!nb4) return;
  for (int32_t t = 0; t < c->nt; t++) {
    int changed = memcmp(conn0 + 3 * t, m->conn + 4 * t, 3 * sizeof(int32_t)) != 0, across = 0;
    for (int j = 0; j < 3; j++) {
      int32_t n = nb4[4 * t + j];
      bad += c->nbr[3 * t + j] != n;
      across |= n >= 0 && m->elem_domain[n] != m->elem_domain[t];
      double *q = c->pq + 3 * t + j, was = *q;
      if (isnan(was) || n < 0) continue;
      *q = NAN;
      badq += aq_qt_pair_quality(c, t, j) != was;
      *q = was;
    }
    *xflip += changed && across;
    int32_t p = c->mate[t];
    if (p < 0) continue;
    int ok = c->mate[p] == t;
    int k = 0;
    while (k < 3 && c->nbr[3 * t + k] != p) k++;
    badm += !ok || k == 3 || !c->open[3 * t + k];
  }
  AQ_CHECK_MSG(bad == 0, "%s: %d neighbours differ from a fresh adjacency", what, (int)bad);
  AQ_CHECK_MSG(badq == 0, "%s: %d cached pair qualities are out of date", what, (int)badq);
  AQ_CHECK_MSG(badm == 0, "%s: %d triangles paired with no open neighbour", what, (int)badm);
  free(nb4);
}

/* Mesh text, match, move the residuals on `threads`; out filled. */
static void run(const char *what, const char *text, int threads, run_out *out, int32_t *xflip) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  memset(out, 0, sizeof *out);
  aq_status s = aq_randmodel_square_mesh(text, &mod, &b, &m, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", what, d.msg);
  /* (room for a trial node per thread, as the quad stage makes) */
  if (s == AQ_OK) s = aq_mesh2d_reserve(m, m->nnodes + 16, m->nelems + 16);
  aq_q_ctx ctx;
  aq_qt c;
  memset(&ctx, 0, sizeof ctx);
  memset(&c, 0, sizeof c);
  if (s == AQ_OK) s = aq_q_ctx_init(&ctx, m, b, NULL);
  ctx.threads = threads;
  if (s == AQ_OK) s = aq_qt_init(&c, &ctx);
  if (s == AQ_OK) s = aq_quad_front_combine(&c);
  int32_t *conn0 = s == AQ_OK ? malloc(sizeof(int32_t) * 3 * ((size_t)c.nt + 1)) : NULL;
  for (int32_t t = 0; conn0 && t < c.nt; t++) memcpy(conn0 + 3 * t, m->conn + 4 * t, 3 * sizeof(int32_t));
  if (s == AQ_OK) s = aq_quad_residual_move(&c);
  AQ_CHECK_MSG(s == AQ_OK && conn0, "%s: pairing failed", what);
  if (s == AQ_OK && conn0) {
    check_state(what, &c, conn0, xflip);
    out->nt = c.nt;
    out->nd = m->ndomains;
    out->mate = malloc(sizeof(int32_t) * ((size_t)c.nt + 1));
    out->conn = malloc(sizeof(int32_t) * 3 * ((size_t)c.nt + 1));
    out->moves = malloc(sizeof(int32_t) * ((size_t)m->ndomains + 1));
    if (out->mate && out->conn && out->moves) {
      memcpy(out->mate, c.mate, sizeof(int32_t) * (size_t)c.nt);
      for (int32_t t = 0; t < c.nt; t++) memcpy(out->conn + 3 * t, m->conn + 4 * t, 3 * sizeof(int32_t));
      memcpy(out->moves, c.moves, sizeof(int32_t) * (size_t)m->ndomains);
    }
  }
  free(conn0);
  aq_qt_free(&c);
  aq_q_ctx_free(&ctx);
  aq_randmodel_square_mesh_free(mod, b, m);
}

static void compare(const char *name, char *text, int32_t *xflip) {
  AQ_CHECK(text != NULL);
  if (!text) return;
  run_out one, two;
  char what[64];
  snprintf(what, sizeof what, "%s, 1 thread", name);
  run(what, text, 1, &one, xflip);
  snprintf(what, sizeof what, "%s, 2 threads", name);
  run(what, text, 2, &two, xflip);
  if (one.mate && two.mate && one.conn && two.conn && one.moves && two.moves) {
    int same = one.nt == two.nt && one.nd == two.nd &&
               !memcmp(one.mate, two.mate, sizeof(int32_t) * (size_t)one.nt) &&
               !memcmp(one.conn, two.conn, sizeof(int32_t) * 3 * (size_t)one.nt) &&
               !memcmp(one.moves, two.moves, sizeof(int32_t) * (size_t)one.nd);
    AQ_CHECK_MSG(same, "%s: the residual movement on 2 threads differs from the one on 1", name);
  }
  out_free(&one);
  out_free(&two);
  free(text);
}

int main(void) {
  char name[32];
  int32_t xflip = 0;
  for (uint64_t seed = 1; seed <= 8; seed++) {
    snprintf(name, sizeof name, "polar %d", (int)seed);
    compare(name, aq_randmodel_polar(seed), &xflip);
    snprintf(name, sizeof name, "grid 4x4 %d", (int)seed);
    compare(name, aq_randmodel_grid(seed, 4, 4), &xflip);
  }
  AQ_CHECK_MSG(xflip > 0, "no flip changed a triangle at an interface edge: the relinking is not tested");
  printf("triangles flipped at an interface edge: %d\n", (int)xflip);
  return aq_test_result("test_quad_residual_threads");
}
