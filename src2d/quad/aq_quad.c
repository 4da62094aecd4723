/* aq_quad.c -- driver of the triangle-to-quad conversion and quality
 * figures.
 *
 * Order: narrow tips at model points opened (aq_quad_tip.c) ->
 * advancing-front pairing -> residual movement (augmenting paths)
 * -> the single residual of an odd domain moved to an outer edge ->
 * quads built from the pairs -> leftover triangles removed by templates
 * -> clean-up, a first smoothing, clean-up again (swaps and collapses are
 * judged on smoothed shapes) -> smoothing -> a last clean-up, node
 * splits, and a last smoothing around what they changed -> repair rounds
 * while a quad is not convex -> swap sequences, smoothing around them ->
 * figures per domain.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad_internal.h"

#define AQ_PI 3.14159265358979323846

aq_quad_opts aq_quad_opts_default(void) {
  aq_quad_opts o;
  o.smoothing_passes = 8;
  o.cleanup = 1;
  o.swap_sequences = AQ_QUAD_SEQ_MAX;
  return o;
}

double aq_quad_scaled_jacobian(const double p0[2], const double p1[2],
                               const double p2[2], const double p3[2]) {
  const double *p[4] = {p0, p1, p2, p3};
  double q = 1.0;
  for (int i = 0; i < 4; i++) {
    double c = aq_q_corner_sj(p[(i + 3) & 3], p[i], p[(i + 1) & 3]);
    if (c < q) q = c;
  }
  return q;
}

/* Quality figures of every domain in one pass over the mesh: out[d] for
 * d < nd (nd = m->ndomains), or, with all != 0, out[0] for the whole
 * mesh.  The largest angle is tracked by a key that grows with the angle
 * over 0..360 degrees (1 - cos for convex corners, 3 + cos for reflex
 * ones), so no trigonometry runs per corner.  AQ_ERR_NOMEM (out zeroed)
 * without its work arrays. */
static aq_status quality_pass(const aq_mesh2d *m, int all, aq_quad_stats *out) {
  int32_t nd = all ? 1 : m->ndomains;
  double *acc = calloc((size_t)nd * 3 + 3, sizeof *acc); /* sum, min, key max */
  int32_t *cnt = calloc((size_t)nd * 5 + 5, sizeof *cnt); /* quads tris good int irr */
  int32_t *val = aq_big_calloc((size_t)m->nnodes + 1, sizeof *val);
  int32_t *ndom = aq_big_alloc(((size_t)m->nnodes + 1) * sizeof *ndom);
  if (!acc || !cnt || !val || !ndom) {
    free(acc);
    free(cnt);
    free(val);
    free(ndom);
    for (int32_t d = 0; d < nd; d++) memset(&out[d], 0, sizeof out[d]);
    return AQ_ERR_NOMEM;
  }
  for (int32_t d = 0; d < nd; d++) acc[3 * d + 1] = INFINITY;
  const double *x = m->xy;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    int k = c[3] < 0 ? 3 : 4;
    int32_t d = all ? 0 : m->elem_domain[e];
    for (int j = 0; j < k; j++)
      if (val[c[j]]++ == 0) ndom[c[j]] = d;
    if (k == 3) {
      cnt[5 * d + 1]++;
      continue;
    }
    double q = 1.0, key = 0.0;
    for (int j = 0; j < 4; j++) {
      const double *pa = x + 2 * c[(j + 3) & 3], *pb = x + 2 * c[j], *pd = x + 2 * c[(j + 1) & 3];
      double ux = pd[0] - pb[0], uy = pd[1] - pb[1], vx = pa[0] - pb[0], vy = pa[1] - pb[1];
      double l = sqrt((ux * ux + uy * uy) * (vx * vx + vy * vy));
      double cr = l > 0 ? (ux * vy - uy * vx) / l : -1.0, co = l > 0 ? (ux * vx + uy * vy) / l : 1.0;
      if (cr < q) q = cr;
      double kk = cr >= 0 ? 1.0 - co : 3.0 + co;
      if (kk > key) key = kk;
    }
    cnt[5 * d]++;
    acc[3 * d] += q;
    if (q < acc[3 * d + 1]) acc[3 * d + 1] = q;
    if (key > acc[3 * d + 2]) acc[3 * d + 2] = key;
    if (q >= 0.5) cnt[5 * d + 2]++;
  }
  for (int32_t v = 0; v < m->nnodes; v++) {
    if (m->node_kind[v] != AQ_NODE_INTERIOR || val[v] == 0) continue;
    cnt[5 * ndom[v] + 3]++;
    if (val[v] != 4) cnt[5 * ndom[v] + 4]++;
  }
  for (int32_t d = 0; d < nd; d++) {
    aq_quad_stats *o = &out[d];
    int32_t nq = cnt[5 * d], nint = cnt[5 * d + 3];
    double key = acc[3 * d + 2];
    double ang = key <= 2.0 ? acos(fmax(-1.0, fmin(1.0, 1.0 - key)))
                            : 2.0 * AQ_PI - acos(fmax(-1.0, fmin(1.0, key - 3.0)));
    o->quads = nq;
    o->triangles_left = cnt[5 * d + 1];
    o->sj_min = nq ? acc[3 * d + 1] : 0.0;
    o->sj_mean = nq ? acc[3 * d] / nq : 0.0;
    o->sj_ge_0_5 = nq ? (double)cnt[5 * d + 2] / nq : 0.0;
    o->irregular_share = nint ? (double)cnt[5 * d + 4] / nint : 0.0;
    o->max_angle_deg = nq ? ang * 180.0 / AQ_PI : 0.0;
  }
  free(acc);
  free(cnt);
  free(val);
  free(ndom);
  return AQ_OK;
}

aq_status aq_quad_quality(const aq_mesh2d *m, int32_t dom, aq_quad_stats *out) {
  memset(out, 0, sizeof *out);
  if (dom < 0) return quality_pass(m, 1, out);
  aq_quad_stats *per = calloc((size_t)m->ndomains + 1, sizeof *per);
  if (!per) return AQ_ERR_NOMEM;
  aq_status s = quality_pass(m, 0, per);
  if (dom < m->ndomains) *out = per[dom];
  free(per);
  return s;
}

/* Replace the triangles of m by the quads of the matching (residual
 * triangles stay). */
static aq_status build_quads(aq_mesh2d *m, const aq_qt *c) {
  int32_t nt = c->nt, ne = 0;
  int32_t *conn = aq_big_alloc((size_t)(4 * nt + 4) * sizeof *conn);
  int32_t *dom = aq_big_alloc((size_t)(nt + 1) * sizeof *dom);
  if (!conn || !dom) {
    free(conn);
    free(dom);
    return AQ_ERR_NOMEM;
  }
  for (int32_t t = 0; t < nt; t++) {
    int32_t n = c->mate[t];
    const int32_t *ct = m->conn + 4 * t;
    if (n < 0) {
      memcpy(conn + 4 * ne, ct, 4 * sizeof *conn);
      dom[ne++] = m->elem_domain[t];
      continue;
    }
    if (n < t) continue;
    int j = -1;
    for (int k = 0; k < 3; k++)
      if (c->nbr[3 * t + k] == n) j = k;
    if (j < 0) {
      free(conn);
      free(dom);
      return AQ_ERR_INTERNAL;
    }
    int32_t a = ct[j], b = ct[(j + 1) % 3], cc = ct[(j + 2) % 3], d = -1;
    for (int k = 0; k < 3; k++) {
      int32_t v = m->conn[4 * n + k];
      if (v != a && v != b) d = v;
    }
    conn[4 * ne] = a;
    conn[4 * ne + 1] = d;
    conn[4 * ne + 2] = b;
    conn[4 * ne + 3] = cc;
    dom[ne++] = m->elem_domain[t];
  }
  memcpy(m->conn, conn, (size_t)(4 * ne) * sizeof *conn);
  memcpy(m->elem_domain, dom, (size_t)ne * sizeof *dom);
  m->nelems = ne;
  free(conn);
  free(dom);
  return AQ_OK;
}

aq_status aq_quad_convert(aq_mesh2d *m, const aq_boundary *bnd,
                          const aq_quad_opts *opts, aq_quad_stats *stats,
                          aq_diag *d) {
  aq_quad_opts o = opts ? *opts : aq_quad_opts_default();
  if (!m) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "no mesh given");
  for (int32_t e = 0; e < m->nelems; e++)
    if (m->conn[4 * e + 3] >= 0)
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                         "element %d is not a triangle: aq_quad_convert needs a "
                         "triangle mesh", (int)e);
  int32_t nd = m->ndomains, nn_tri = m->nnodes;
  int32_t *tris = calloc((size_t)nd + 1, sizeof *tris);
  int32_t *resid = calloc((size_t)nd + 1, sizeof *resid);
  int32_t *tpts = calloc((size_t)nd + 1, sizeof *tpts);
  int32_t *moves = calloc((size_t)nd + 1, sizeof *moves);
  aq_qt c;
  memset(&c, 0, sizeof c);
  /* adjacency and node lists shared by the clean-up and smoothing runs */
  aq_q_topo topo;
  memset(&topo, 0, sizeof topo);
  aq_status s = (!tris || !resid || !tpts || !moves) ? AQ_ERR_NOMEM : AQ_OK;
  if (s == AQ_OK) s = aq_mesh2d_reserve(m, m->nnodes + 16, m->nelems + 16);
  /* (the triangle mesh's counts, before narrow tips are opened) */
  for (int32_t e = 0; s == AQ_OK && e < m->nelems; e++) tris[m->elem_domain[e]]++;
  int32_t ntips = 0;
  if (s == AQ_OK) s = aq_quad_open_tips(m, bnd, tpts, &ntips);
  if (s == AQ_OK) s = aq_qt_init(&c, m, bnd);
  if (s == AQ_OK) {
    aq_quad_front_combine(&c);
    for (int32_t t = 0; t < c.nt; t++)
      if (c.mate[t] < 0) resid[m->elem_domain[t]]++;
    aq_quad_residual_move(&c);
    /* an odd domain: its last residual goes next to an outer edge */
    int32_t *left = calloc((size_t)nd + 1, sizeof *left);
    int32_t *last = malloc(((size_t)nd + 1) * sizeof *last);
    if (!left || !last) s = AQ_ERR_NOMEM;
    for (int32_t t = 0; s == AQ_OK && t < c.nt; t++)
      if (c.mate[t] < 0) {
        left[m->elem_domain[t]]++;
        last[m->elem_domain[t]] = t;
      }
    for (int32_t dd = 0; s == AQ_OK && dd < nd; dd++) {
      if (left[dd] % 2 == 0) continue;
      int j;
      if (aq_quad_residual_to_outer(&c, last[dd], &j) < 0)
        s = aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                        "domain %d: one residual triangle is left and the domain "
                        "has no outer (non-interface) boundary edge to convert it "
                        "on; parity control must give it an even triangle count",
                        (int)dd);
    }
    free(left);
    free(last);
    for (int32_t dd = 0; dd < nd; dd++) moves[dd] = c.moves[dd];
    if (s == AQ_OK) s = build_quads(m, &c);
  }
  aq_qt_free(&c);
  if (s == AQ_OK) s = aq_quad_remove_triangles(m, bnd, tpts, d);
  /* clean-up judges quads by their shape, so it runs again once the
   * nodes have been smoothed: swaps that smoothing made possible, down to
   * quads of sj 0.05 that the next smoothing lifts (on the 203 random
   * models of test_quad the rounds after smoothing cut the models with
   * over 20% irregular interior nodes from 41 to 20) */
  const aq_q_clean_opts first = {0.15, 0, 0};
  if (s == AQ_OK && o.cleanup) s = aq_quad_cleanup(m, bnd, &topo, &first, NULL);
  if (s == AQ_OK && o.cleanup && o.smoothing_passes > 0) s = aq_quad_smooth(m, bnd, 3, &topo, NULL);
  /* the clean-ups after a smoothing also give back the nodes above 2%
   * more than the triangle mesh has: a leftover triangle's template adds
   * several (on the 203 random models of test_quad the largest growth
   * fell from 5.75% to 1.95%) */
  const aq_q_clean_opts later = {0.05, nn_tri + (int32_t)(0.02 * nn_tri), 0};
  if (s == AQ_OK && o.cleanup) s = aq_quad_cleanup(m, bnd, &topo, &later, NULL);
  if (s == AQ_OK && o.smoothing_passes > 0) s = aq_quad_smooth(m, bnd, o.smoothing_passes, &topo, NULL);
  uint8_t *late = NULL; /* nodes the last clean-up changed around */
  if (s == AQ_OK && o.cleanup) s = aq_quad_cleanup(m, bnd, &topo, &later, &late);
  if (s == AQ_OK && o.cleanup) {
    /* node splits, up to 3% more nodes than the triangle mesh; a last
     * clean-up gives back those above 2%, by collapses that keep the
     * valence cost where it can, else that add at most one irregular
     * node (a split removes two or more).  On the 203 random models of
     * test_quad the splits cut the models above 20% irregular from 20 to
     * 7 within a 1.5% budget, and to 4 this way. */
    int32_t budget = (int32_t)(0.03 * nn_tri) - (m->nnodes - nn_tri), nsplit = 0;
    s = aq_quad_split_nodes(m, &topo, budget, &late, &nsplit);
    aq_q_clean_opts last = later;
    last.shed_loss = 2;
    if (s == AQ_OK && m->nnodes > last.max_nodes) s = aq_quad_cleanup(m, bnd, &topo, &last, &late);
  }
  if (s == AQ_OK && late && o.smoothing_passes > 0) s = aq_quad_smooth(m, bnd, 3, &topo, late);
  free(late);
  /* a quad still not convex: one more round of clean-up (now on smoothed
   * positions) and smoothing.  Once the mesh passes, a last step, then
   * smoothing around what it changed and the same check, so that a quad
   * it leaves not convex gets its repair round too: a mesh that needed
   * rounds gets one more clean-up (the repairs and the smoothing after
   * them can make swaps possible that the rounds' clean-up, on unsmoothed
   * positions, refused: on test_quad's models with AQ_QUAD_SEED=5000 this
   * took one of two models under 20% irregular), and every mesh gets the
   * swap sequences (aq_quad_swapseq.c: on test_quad's 203 random models
   * the largest irregular share went from 19.9% to 16.3%, the mean from
   * 12.2% to 9.1%). */
  int repairs = 0, fin_done = 0;
  while (s == AQ_OK && o.cleanup) {
    int bad = 0;
    for (int32_t e = 0; e < m->nelems && !bad; e++) {
      const int32_t *q = m->conn + 4 * e;
      const double *x = m->xy;
      if (q[3] < 0) continue;
      bad = aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <= 1e-6 ||
            aq_q_quad_flat_corner(m, q) >= 0; /* a boundary corner smoothing cannot open */
    }
    if (!bad) {
      if (fin_done) break;
      fin_done = 1;
      uint8_t *fin = NULL;
      if (repairs > 0) s = aq_quad_cleanup(m, bnd, &topo, &later, &fin);
      int32_t nseq = 0;
      if (s == AQ_OK && o.swap_sequences > 0)
        s = aq_quad_swap_sequences(m, bnd, &topo, o.swap_sequences, &fin, &nseq);
      if (s == AQ_OK && fin && o.smoothing_passes > 0) s = aq_quad_smooth(m, bnd, 3, &topo, fin);
      free(fin);
      if (repairs == 0 && nseq == 0) break;
      continue;
    }
    if (repairs >= (fin_done ? 6 : 4)) break; /* (the check below names the domain) */
    /* flat boundary corners (smoothing moved a neighbour) get the
     * hexagon re-split of the mixed-mesh stage, then the ring split */
    s = aq_quad_remove_triangles(m, bnd, tpts, d);
    topo.valid = 0;
    if (s == AQ_OK) s = aq_quad_cleanup(m, bnd, &topo, &first, NULL);
    int nring = 0;
    if (s == AQ_OK && repairs > 0) s = aq_quad_ring_repair(m, tpts, &nring);
    topo.valid = 0; /* (the ring split may have changed it) */
    if (s == AQ_OK) s = aq_quad_smooth(m, bnd, o.smoothing_passes > 0 ? o.smoothing_passes : 4, &topo, NULL);
    repairs++;
  }
  if (s == AQ_OK) {
    for (int32_t e = 0; e < m->nelems && s == AQ_OK; e++) {
      const int32_t *q = m->conn + 4 * e;
      const double *x = m->xy;
      if (q[3] < 0)
        s = aq_diag_set(d, AQ_ERR_QUAD, NULL, 0, "domain %d: a triangle is left",
                        (int)m->elem_domain[e]);
      else if (aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <= 1e-6)
        s = aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                        "domain %d: quad %d is not convex after smoothing",
                        (int)m->elem_domain[e], (int)e);
    }
  }
  if (stats) {
    memset(stats, 0, sizeof *stats * (size_t)nd);
    aq_status sq = quality_pass(m, 0, stats);
    if (s == AQ_OK && sq != AQ_OK) s = aq_diag_set(d, sq, NULL, 0, "out of memory measuring the quads");
  }
  if (stats)
    for (int32_t dd = 0; dd < nd; dd++) {
      aq_quad_stats *st = &stats[dd];
      st->triangles = tris ? tris[dd] : 0;
      st->residual_after_combination = resid ? resid[dd] : 0;
      st->moves = moves ? moves[dd] : 0;
      st->template_points = tpts ? tpts[dd] : 0;
    }
  aq_q_topo_free(&topo);
  free(tris);
  free(resid);
  free(tpts);
  free(moves);
  return s;
}
