/* test_quad_topo.c -- the quad stage's shared topology (aq_quad_topo.c):
 * a fresh build passes aq_q_topo_check on meshes of random models, and
 * so does the patched topology after rounds of random diagonal swaps
 * (the clean-up's most common change), including rounds that overflow a
 * node's spare room and fall back to a rebuild. */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_quad_topo_internal.h"
#include "aq_randmodel.h"
#include "aq_test.h"

static uint64_t rng_state = 88172645463325252ull;
static uint32_t rnd(uint32_t n) {
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return (uint32_t)(rng_state % n);
}

/* 1 if nodes p and r share an edge (from t's lists), or if that cannot be
 * told because a quad at p or r changed in this round (the lists are
 * those of the round's start, as in the clean-up). */
static int joined(const aq_q_topo *t, const aq_mesh2d *m, int32_t p, int32_t r,
                  const uint8_t *touched) {
  for (int32_t i = t->start[p]; i < t->end[p]; i++)
    if (touched[t->list[i] >> 2]) return 1;
  for (int32_t i = t->start[r]; i < t->end[r]; i++)
    if (touched[t->list[i] >> 2]) return 1;
  for (int32_t i = t->start[p]; i < t->end[p]; i++) {
    const int32_t *q = m->conn + 4 * (t->list[i] >> 2);
    int j = t->list[i] & 3;
    if (q[(j + 1) & 3] == r || q[(j + 3) & 3] == r) return 1;
  }
  return 0;
}

/* Replace quads e and f (sharing edge j of e) by the other split of their
 * hexagon at chord (h[i], h[i+3]); returns 1 if done. */
static int swap(const aq_q_topo *t, aq_mesh2d *m, int32_t e, int j, int i, uint8_t *touched) {
  int32_t f = t->nbr[4 * e + j];
  if (f < 0 || touched[e] || touched[f]) return 0;
  int32_t *qe = m->conn + 4 * e, *qf = m->conn + 4 * f;
  int32_t u = qe[j], w = qe[(j + 1) & 3];
  int jf = -1;
  for (int k = 0; k < 4; k++)
    if (qf[k] == w && qf[(k + 1) & 3] == u) jf = k;
  if (jf < 0) return 0;
  int32_t h[6];
  if (!aq_q_hexagon(qe, j, qf, jf, h)) return 0;
  if (joined(t, m, h[i], h[i + 3], touched)) return 0; /* would repeat an edge */
  aq_q_hexagon_split(h, i, qe, qf);
  touched[e] = touched[f] = 1;
  return 1;
}

/* Rounds of swaps, each followed by aq_q_topo_update and the check. */
static void swap_rounds(const char *name, aq_mesh2d *m, aq_q_topo *t) {
  size_t ne = (size_t)m->nelems;
  uint8_t *touched = malloc(ne + 1);
  int32_t *old = malloc(sizeof(int32_t) * (4 * ne + 1));
  AQ_CHECK(touched && old);
  if (!touched || !old) return;
  int nswaps = 0;
  for (int round = 0; round < 12; round++) {
    memset(touched, 0, ne);
    memcpy(old, m->conn, sizeof(int32_t) * 4 * ne);
    if (round % 4 == 3) {
      /* many swaps around one node: its list outgrows its spare room */
      int32_t v = m->conn[4 * (int32_t)rnd((uint32_t)ne)];
      for (int32_t i = t->start[v]; i < t->end[v]; i++) {
        int32_t e = t->list[i] >> 2, c = t->list[i] & 3;
        /* the edge opposite v's corner: the chord then ends at v */
        for (int k = 1; k < 3; k++) nswaps += swap(t, m, e, (c + 1) & 3, k, touched);
      }
    } else {
      for (int s = 0; s < m->nelems / 20 + 1; s++)
        nswaps += swap(t, m, (int32_t)rnd((uint32_t)ne), (int)rnd(4), 1 + (int)rnd(2), touched);
    }
    AQ_CHECK(aq_q_topo_update(t, m, touched, old) == AQ_OK);
    AQ_CHECK_MSG(aq_q_topo_check(t, m) == AQ_OK, "%s: round %d: topology wrong after update", name, round);
  }
  AQ_CHECK_MSG(nswaps > m->nelems / 10, "%s: only %d swaps applied", name, nswaps);
  free(touched);
  free(old);
}

static void run(const char *name, char *text) {
  aq_model *mod = NULL;
  aq_boundary *b = NULL;
  aq_mesh2d *m = NULL;
  aq_diag d;
  AQ_CHECK(text != NULL);
  if (!text) return;
  aq_status s = aq_randmodel_square_mesh(text, &mod, &b, &m, &d);
  if (s == AQ_OK) {
    /* the triangle mesh itself (3 corners per element) */
    aq_q_topo t;
    memset(&t, 0, sizeof t);
    AQ_CHECK(aq_q_topo_build(&t, m) == AQ_OK);
    AQ_CHECK_MSG(aq_q_topo_check(&t, m) == AQ_OK, "%s: triangle topology", name);
    aq_q_topo_free(&t);
  }
  if (s == AQ_OK) s = aq_quad_convert(m, b, NULL, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  if (s == AQ_OK) {
    aq_q_topo t;
    memset(&t, 0, sizeof t);
    AQ_CHECK(aq_q_topo_build(&t, m) == AQ_OK);
    AQ_CHECK_MSG(aq_q_topo_check(&t, m) == AQ_OK, "%s: quad topology", name);
    /* the checker sees a wrong neighbour */
    if (m->nelems > 0) {
      int32_t keep = t.nbr[0];
      t.nbr[0] = keep >= 0 ? -1 : 0;
      AQ_CHECK_MSG(aq_q_topo_check(&t, m) != AQ_OK, "%s: broken topology passed", name);
      t.nbr[0] = keep;
    }
    swap_rounds(name, m, &t);
    aq_q_topo_free(&t);
  }
  aq_randmodel_square_mesh_free(mod, b, m);
  free(text);
}

int main(void) {
  char name[32];
  for (uint64_t seed = 1; seed <= 6; seed++) {
    snprintf(name, sizeof name, "polar %d", (int)seed);
    run(name, aq_randmodel_polar(seed));
    snprintf(name, sizeof name, "grid 4x4 %d", (int)seed);
    run(name, aq_randmodel_grid(seed, 4, 4));
    snprintf(name, sizeof name, "holes %d", (int)seed);
    run(name, aq_randmodel_holes(seed, 3));
  }
  return aq_test_result("test_quad_topo");
}
