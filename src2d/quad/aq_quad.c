/* aq_quad.c -- driver of the triangle-to-quad conversion and quality
 * figures.
 *
 * The schedule, as named phases (thresholds: aq_quad_tuning.h):
 *   1 phase_pair: narrow tips at model points opened (aq_quad_tip.c) ->
 *     a pinch's sliver split at its apex's foot (aq_quad_pinch.c) ->
 *     the strips of thin tips and the chains of slivers around a pinch
 *     paired as ladders (aq_quad_strip.c, aq_quad_chain.c) ->
 *     advancing-front pairing -> residual movement (augmenting paths) ->
 *     the single residual of an odd domain moved to an outer edge ->
 *     quads built from the pairs; once more from the triangle mesh
 *     (pair_again) where a chain's ladder left a strip end's corner
 *     triangle over, the pinch step then giving that end's extra node a
 *     partner across;
 *   2 leftover triangles removed by templates (aq_quad_mixed.c);
 *   3 phase_settle: clean-up, a first smoothing, clean-up again (swaps
 *     and collapses are judged on smoothed shapes), smoothing;
 *   4 phase_late: a last clean-up, node splits, collapses back to the
 *     node budget, and a smoothing around what they changed;
 *   5 phase_repair_finish: repair rounds while a quad is not convex,
 *     then the final step (swap sequences, smoothing around them); a
 *     quad still not convex then gets the untangling smoother
 *     (aq_quad_untangle.c), after a ring split of every well left in
 *     only two quads; neither runs on any other mesh;
 *   5b the safety net (safety_net), only where a quad is still not
 *     convex (or convex by less than the frame's snapping could undo):
 *     the ring split of each such quad and the bounded untangler, then,
 *     if that is not enough, the midpoint split of the stage's input
 *     triangles (aq_quad_net.c), convex by construction; the same split
 *     also where a removal of leftover triangles (phase 2, a repair
 *     round) strands one without a partner;
 *   6 phase_check, and the figures per domain.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad.h"

#include "aq_quad_chain_internal.h"
#include "aq_quad_cleanup_internal.h"
#include "aq_quad_ctx_internal.h"
#include "aq_quad_floor_internal.h"
#include "aq_quad_strip_internal.h"
#include "aq_quad_front_internal.h"
#include "aq_quad_mixed_internal.h"
#include "aq_quad_net_internal.h"
#include "aq_quad_pinch_internal.h"
#include "aq_quad_residual_internal.h"
#include "aq_quad_ring_internal.h"
#include "aq_quad_smooth_internal.h"
#include "aq_quad_split_internal.h"
#include "aq_quad_swapseq_internal.h"
#include "aq_quad_tip_internal.h"
#include "aq_quad_untangle_internal.h"

aq_quad_opts aq_quad_opts_default(void) {
  aq_quad_opts o;
  o.smoothing_passes = AQ_QUAD_SMOOTH_PASSES;
  o.cleanup = 1;
  o.swap_sequences = AQ_QUAD_SEQ_MAX;
  o.threads = 1;
  return o;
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
    if (q >= AQ_QUAD_GOOD_SJ) cnt[5 * d + 2]++;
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
                            : 2.0 * AQ_QUAD_PI - acos(fmax(-1.0, fmin(1.0, key - 3.0)));
    o->quads = nq;
    o->triangles_left = cnt[5 * d + 1];
    o->sj_min = nq ? acc[3 * d + 1] : 0.0;
    o->sj_mean = nq ? acc[3 * d] / nq : 0.0;
    o->sj_ge_0_5 = nq ? (double)cnt[5 * d + 2] / nq : 0.0;
    o->irregular_share = nint ? (double)cnt[5 * d + 4] / nint : 0.0;
    o->max_angle_deg = nq ? ang * 180.0 / AQ_QUAD_PI : 0.0;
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

/* One conversion's state, shared by the phases of the schedule. */
typedef struct quad_run {
  aq_mesh2d *m;
  aq_quad_opts o;
  aq_diag *d;
  int32_t nn_tri;         /* nodes of the triangle mesh                  */
  int32_t *tris, *resid;  /* [nd] triangles; residuals after the front   */
  int32_t *tpts, *moves;  /* [nd] template points; residual moves        */
  aq_q_ctx q;             /* the steps' shared context                   */
  aq_q_clean_opts first;  /* clean-up on unsmoothed positions            */
  aq_q_clean_opts later;  /* clean-ups after a smoothing                 */
  aq_q_mesh_copy tri;     /* the triangle mesh as given (the safety net's
                           * start)                                       */
  int32_t ladders;        /* thin tips joined along their ladder         */
  int net;                /* 0 none, 1 ring split of folds, 2 the midpoint
                           * split of the triangle mesh                   */
  int stranded;           /* a removal of leftover triangles stranded one
                           * without a partner (its AQ_ERR_QUAD)          */
} quad_run;

/* Phase 1, pairing: narrow tips opened, advancing front, residual
 * movement, the single residual of an odd domain moved next to an outer
 * edge, quads built from the pairs (residual triangles stay). */
static aq_status phase_pair(quad_run *r) {
  aq_mesh2d *m = r->m;
  int32_t nd = m->ndomains;
  aq_status s = aq_mesh2d_reserve(m, m->nnodes + 16, m->nelems + 16);
  /* (the triangle mesh's counts, before narrow tips are opened) */
  for (int32_t e = 0; s == AQ_OK && e < m->nelems; e++) r->tris[m->elem_domain[e]]++;
  int32_t ntips = 0;
  if (s == AQ_OK) s = aq_quad_open_tips(&r->q, &ntips);
  int pinch = 0;
  if (s == AQ_OK) s = aq_quad_pinch_split(&r->q, &pinch);
  /* room for the trial nodes the residual movement's template checks
   * write past the last node, one per thread on its domains */
  int32_t trials = r->q.threads < nd ? r->q.threads : nd;
  if (trials < 1) trials = 1;
  if (s == AQ_OK && m->nnodes + trials > m->cap_nodes)
    s = aq_mesh2d_reserve(m, m->nnodes + 15 + trials, m->cap_elems);
  aq_qt c;
  memset(&c, 0, sizeof c);
  if (s == AQ_OK) s = aq_qt_init(&c, &r->q);
  if (s != AQ_OK) {
    aq_qt_free(&c);
    return s;
  }
  int32_t nstrip = 0;
  s = aq_quad_strip_pair(&c, &nstrip);
  int32_t nchain = 0;
  /* (asked for the ends only on the first try) */
  if (s == AQ_OK) s = aq_quad_chain_pair(&c, pinch, &nchain, r->q.end_req ? NULL : &r->q.end_req);
  if (s == AQ_OK) s = aq_quad_front_combine(&c);
  for (int32_t t = 0; s == AQ_OK && t < c.nt; t++)
    if (c.mate[t] < 0) r->resid[m->elem_domain[t]]++;
  if (s == AQ_OK) s = aq_quad_residual_move(&c);
  /* an odd domain: its last residual goes next to an outer edge */
  int32_t *left = calloc((size_t)nd + 1, sizeof *left);
  int32_t *last = malloc(((size_t)nd + 1) * sizeof *last);
  if (s == AQ_OK && (!left || !last)) s = AQ_ERR_NOMEM;
  for (int32_t t = 0; s == AQ_OK && t < c.nt; t++)
    if (c.mate[t] < 0) {
      left[m->elem_domain[t]]++;
      last[m->elem_domain[t]] = t;
    }
  for (int32_t dd = 0; s == AQ_OK && dd < nd; dd++) {
    if (left[dd] % 2 == 0) continue;
    int j;
    if (aq_quad_residual_to_outer(&c, last[dd], &j) < 0)
      s = aq_diag_set(r->d, AQ_ERR_QUAD, NULL, 0,
                      "domain %d: one residual triangle is left and the domain "
                      "has no outer (non-interface) boundary edge to convert it "
                      "on; parity control must give it an even triangle count",
                      (int)dd);
  }
  free(left);
  free(last);
  for (int32_t dd = 0; dd < nd; dd++) r->moves[dd] = c.moves[dd];
  if (s == AQ_OK) s = build_quads(m, &c);
  aq_qt_free(&c);
  int32_t njoin = 0;
  if (s == AQ_OK) s = aq_quad_strip_join(&r->q, &njoin);
  r->ladders = njoin;
  return s;
}

/* Phase 1 once more, where the chain's ladders left a strip's corner
 * triangle over (r->q.end_req): from the triangle mesh as given, the
 * pinch step then giving the extra node of each such end a partner
 * across (aq_quad_pinch_split); the first try's counts and ladder tips
 * dropped.  (Its leftover, degenerate where the ladder slid the extra
 * node onto the corner, went to a template that spoilt the end, and the
 * split path to the next leftover crossed the pinch's rung, a node put a
 * few snaps from its model point: the safety net.) */
static aq_status pair_again(quad_run *r) {
  int32_t nd = r->m->ndomains;
  aq_status s = aq_q_mesh_restore(&r->tri, r->m);
  r->q.topo.valid = 0;
  free(r->q.ladder_tip);
  r->q.ladder_tip = NULL;
  r->ladders = 0;
  memset(r->tris, 0, sizeof *r->tris * (size_t)nd);
  memset(r->resid, 0, sizeof *r->resid * (size_t)nd);
  memset(r->tpts, 0, sizeof *r->tpts * (size_t)nd);
  memset(r->moves, 0, sizeof *r->moves * (size_t)nd);
  return s == AQ_OK ? phase_pair(r) : s;
}

/* Phase 3, settling: clean-up, a first smoothing, clean-up again (swaps
 * and collapses are judged on smoothed shapes, and nodes above the
 * growth bound are given back), smoothing. */
static aq_status phase_settle(quad_run *r) {
  aq_status s = AQ_OK;
  const aq_quad_opts *o = &r->o;
  if (o->cleanup) s = aq_quad_cleanup(&r->q, &r->first, NULL);
  if (s == AQ_OK && o->cleanup && o->smoothing_passes > 0)
    s = aq_quad_smooth(&r->q, AQ_QUAD_SCHED_LOCAL_PASSES, NULL);
  if (s == AQ_OK && o->cleanup) s = aq_quad_cleanup(&r->q, &r->later, NULL);
  if (s == AQ_OK && o->smoothing_passes > 0)
    s = aq_quad_smooth(&r->q, o->smoothing_passes, NULL);
  return s;
}

/* Phase 4, late clean-up: a last clean-up, node splits within the split
 * budget, collapses that give back the nodes above the growth bound,
 * and a smoothing around what these changed. */
static aq_status phase_late(quad_run *r) {
  aq_mesh2d *m = r->m;
  const aq_quad_opts *o = &r->o;
  aq_status s = AQ_OK;
  uint8_t *late = NULL; /* nodes the last clean-up changed around */
  if (o->cleanup) s = aq_quad_cleanup(&r->q, &r->later, &late);
  if (s == AQ_OK && o->cleanup) {
    int32_t budget = (int32_t)(AQ_QUAD_SCHED_SPLIT_GROWTH * r->nn_tri) - (m->nnodes - r->nn_tri);
    int32_t nsplit = 0;
    s = aq_quad_split_nodes(&r->q, budget, &late, &nsplit);
    aq_q_clean_opts last = r->later;
    last.shed_loss = AQ_QUAD_SCHED_SHED_LOSS;
    if (s == AQ_OK && m->nnodes > last.max_nodes) s = aq_quad_cleanup(&r->q, &last, &late);
  }
  if (s == AQ_OK && late && o->smoothing_passes > 0)
    s = aq_quad_smooth(&r->q, AQ_QUAD_SCHED_LOCAL_PASSES, late);
  free(late);
  return s;
}

/* 1 if a quad is not convex or has a boundary corner smoothing cannot
 * open. */
static int needs_repair(const aq_mesh2d *m, const aq_q_bnd_index *bix) {
  const double *x = m->xy;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] < 0) continue;
    if (aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <=
            AQ_QUAD_CONVEX_SJ ||
        aq_q_quad_flat_corner_bix(m, bix, q) >= 0)
      return 1;
  }
  return 0;
}

/* The final step: after repair rounds one more clean-up (the repairs
 * and the smoothing after them can make swaps possible that the rounds'
 * clean-up, on unsmoothed positions, refused: on test_quad's models of
 * seeds from 5000 this took one of two models under 20% irregular), then
 * the swap sequences (aq_quad_swapseq.c: on test_quad's 203 random
 * models the largest irregular share went from 19.9% to 16.3%, the mean
 * from 12.2% to 9.1%), and a smoothing around what they changed.
 * *nseq: sequences made. */
static aq_status final_step(quad_run *r, int repairs, int32_t *nseq) {
  const aq_quad_opts *o = &r->o;
  aq_status s = AQ_OK;
  uint8_t *fin = NULL;
  *nseq = 0;
  if (repairs > 0) s = aq_quad_cleanup(&r->q, &r->later, &fin);
  if (s == AQ_OK && o->swap_sequences > 0)
    s = aq_quad_swap_sequences(&r->q, o->swap_sequences, &fin, nseq);
  if (s == AQ_OK && fin && o->smoothing_passes > 0)
    s = aq_quad_smooth(&r->q, AQ_QUAD_SCHED_LOCAL_PASSES, fin);
  free(fin);
  return s;
}

/* One repair round: flat boundary corners (smoothing moved a neighbour)
 * get the hexagon re-split of the mixed-mesh stage, then (from the
 * second round) the ring split; a clean-up and a smoothing follow. */
static aq_status repair_round(quad_run *r, int round) {
  aq_status s = aq_quad_remove_triangles(&r->q, &r->stranded, r->d);
  r->q.topo.valid = 0;
  if (s == AQ_OK) s = aq_quad_cleanup(&r->q, &r->first, NULL);
  int nring = 0;
  if (s == AQ_OK && round > 0) s = aq_quad_ring_repair(&r->q, &nring);
  r->q.topo.valid = 0; /* (the ring split may have changed it) */
  int passes = r->o.smoothing_passes > 0 ? r->o.smoothing_passes : AQ_QUAD_SCHED_REPAIR_PASSES;
  if (s == AQ_OK) s = aq_quad_smooth(&r->q, passes, NULL);
  return s;
}

/* 1 if a quad is not convex (what phase_check refuses). */
static int any_not_convex(const aq_mesh2d *m) {
  const double *x = m->xy;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] >= 0 &&
        aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <= AQ_QUAD_CONVEX_SJ)
      return 1;
  }
  return 0;
}

/* 1 if a quad is not convex, or has a corner whose turn a move of its
 * model points and boundary nodes by AQ_QUAD_NET_SNAP could undo (what
 * the safety net is for too: those go back to their exact coordinates
 * after the stage, which ran on them snapped, and a convex corner at a
 * well on an edge a few snaps long to an interior node came out reflex
 * in the model's coordinates: a well cluster near a corner, seed 6 of
 * test_quad_wells, with --no-feature-size). */
static int net_needed(const aq_mesh2d *m) {
  const double *x = m->xy;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[0] < 0 || q[3] < 0) continue;
    for (int j = 0; j < 4; j++) {
      const double *a = x + 2 * q[(j + 3) & 3], *b = x + 2 * q[j], *c = x + 2 * q[(j + 1) & 3];
      double ux = c[0] - b[0], uy = c[1] - b[1], vx = a[0] - b[0], vy = a[1] - b[1];
      double lu = hypot(ux, uy), lv = hypot(vx, vy), cr = ux * vy - uy * vx;
      if (cr <= AQ_QUAD_CONVEX_SJ * lu * lv || aq_q_corner_fragile(m, q, j, cr, lu, lv)) return 1;
    }
  }
  return 0;
}

/* Folds the repair rounds left: the ring split of quads with a folded
 * boundary corner and of doublets, wells in two quads ring split, then
 * the untangling smoother. */
static aq_status unfold(quad_run *r) {
  int nwell = 0, nring = 0;
  int32_t nbad = 0;
  aq_status s = aq_quad_ring_repair(&r->q, &nring);
  r->q.topo.valid = 0;
  if (s == AQ_OK) s = aq_quad_ring_well_doublets(&r->q, &nwell);
  if (s == AQ_OK) s = aq_quad_untangle(&r->q, &nbad);
  return s;
}

static aq_status net_split(quad_run *r);

/* The safety net, for folds every step before left (it runs on no other
 * mesh): first local, the ring split of each quad still not convex (a
 * dart: the split's edge into it halves the reflex corner) and the
 * bounded untangler on what that leaves; then, if a quad is still not
 * convex, the midpoint split of the triangle mesh (aq_quad_net.c), convex
 * by construction, with a smoothing kept only if it leaves every quad
 * convex. */
static aq_status net_try(quad_run *r) {
  int nfold = 0;
  int32_t nbad = 0;
  aq_status s = aq_quad_ring_folds(&r->q, &nfold);
  r->q.topo.valid = 0;
  r->net = 1;
  if (s == AQ_OK && any_not_convex(r->m)) s = aq_quad_untangle(&r->q, &nbad);
  if (s != AQ_OK || !net_needed(r->m) || !r->tri.m.xy) return s;
  return net_split(r);
}

/* The midpoint split of the triangle mesh (aq_quad_net.c), with a
 * smoothing kept only if it leaves every quad convex. */
static aq_status net_split(quad_run *r) {
  memset(r->tpts, 0, sizeof *r->tpts * (size_t)r->m->ndomains);
  aq_status s = aq_quad_net_split(&r->q, &r->tri);
  r->net = 2;
  aq_q_mesh_copy split;
  memset(&split, 0, sizeof split);
  if (s == AQ_OK && r->o.smoothing_passes > 0 && aq_q_mesh_save(&split, r->m) == AQ_OK) {
    s = aq_quad_smooth(&r->q, r->o.smoothing_passes, NULL);
    if (s == AQ_OK && net_needed(r->m)) s = aq_q_mesh_restore(&split, r->m);
    r->q.topo.valid = 0;
  }
  aq_q_mesh_copy_free(&split);
  return s;
}

/* The safety net (net_try) from a mesh that may pass phase_check and only
 * be fragile (net_needed): if the net's mesh is not convex and the one it
 * began from was, the net is undone (on the polar width models of
 * test_river, whose curved banks the midpoint split follows, its mesh
 * failed where the one before it passed). */
static aq_status safety_net(quad_run *r) {
  aq_q_mesh_copy before;
  memset(&before, 0, sizeof before);
  int32_t nd = r->m->ndomains, *tp0 = malloc(((size_t)nd + 1) * sizeof *tp0);
  aq_status s = tp0 ? AQ_OK : AQ_ERR_NOMEM;
  int convex0 = !any_not_convex(r->m);
  if (s == AQ_OK && convex0) s = aq_q_mesh_save(&before, r->m);
  if (s == AQ_OK) memcpy(tp0, r->tpts, (size_t)nd * sizeof *tp0);
  if (s == AQ_OK) s = net_try(r);
  if (s == AQ_OK && convex0 && any_not_convex(r->m)) {
    s = aq_q_mesh_restore(&before, r->m);
    memcpy(r->tpts, tp0, (size_t)nd * sizeof *tp0);
    r->q.topo.valid = 0;
    r->net = -r->net;
  }
  aq_q_mesh_copy_free(&before);
  free(tp0);
  return s;
}

/* The repair rounds and the final step (see phase_repair_finish). */
static aq_status repair_rounds(quad_run *r) {
  aq_status s = AQ_OK;
  int repairs = 0, fin_done = 0;
  while (s == AQ_OK && r->o.cleanup) {
    if (!needs_repair(r->m, &r->q.bix)) {
      if (fin_done) break;
      fin_done = 1;
      int32_t nseq = 0;
      s = final_step(r, repairs, &nseq);
      if (repairs == 0 && nseq == 0) break;
      continue;
    }
    if (repairs >= (fin_done ? AQ_QUAD_SCHED_REPAIRS_FINAL : AQ_QUAD_SCHED_REPAIRS)) break;
    s = repair_round(r, repairs);
    repairs++;
  }
  return s;
}

/* Phase 5, repairs and the final step: while a quad is not convex, a
 * repair round (up to AQ_QUAD_SCHED_REPAIRS); once the mesh passes, the
 * final step, then the same check, so that a quad it leaves not convex
 * gets its repair rounds too (up to AQ_QUAD_SCHED_REPAIRS_FINAL in all).
 * A quad still not convex after them: the repair rounds can fold more
 * quads than they open, so the mesh goes back to where they began and
 * is unfolded (unfold) and finished from there; what is still not
 * convex gets up to AQ_QUAD_UNFOLD_TRIES more unfoldings, each followed
 * by repair rounds if it is not enough, and what is left then is named
 * by phase_check.  None of this runs on a mesh the rounds leave convex. */
static aq_status phase_repair_finish(quad_run *r) {
  aq_q_mesh_copy before;
  memset(&before, 0, sizeof before);
  aq_status s = r->o.cleanup && needs_repair(r->m, &r->q.bix) ? aq_q_mesh_save(&before, r->m) : AQ_OK;
  int32_t *tp0 = NULL, nd = r->m->ndomains;
  if (s == AQ_OK && before.m.xy && (tp0 = malloc(((size_t)nd + 1) * sizeof *tp0)))
    memcpy(tp0, r->tpts, (size_t)nd * sizeof *tp0);
  if (s == AQ_OK) s = repair_rounds(r);
  if (s == AQ_OK && any_not_convex(r->m) && before.m.xy && tp0) {
    s = aq_q_mesh_restore(&before, r->m);
    memcpy(r->tpts, tp0, (size_t)nd * sizeof *tp0);
    r->q.topo.valid = 0;
    if (s == AQ_OK) s = unfold(r);
    int32_t nseq = 0;
    if (s == AQ_OK && !any_not_convex(r->m)) s = final_step(r, 1, &nseq);
  }
  for (int k = 0; s == AQ_OK && k < AQ_QUAD_UNFOLD_TRIES && any_not_convex(r->m); k++) {
    s = unfold(r);
    if (s == AQ_OK && any_not_convex(r->m)) s = repair_rounds(r);
  }
  if (s == AQ_OK && any_not_convex(r->m)) s = unfold(r);
  if (s == AQ_OK && net_needed(r->m)) s = safety_net(r);
  aq_q_mesh_copy_free(&before);
  free(tp0);
  return s;
}

/* A corner of quad q inside the boundary's box, for a message that names
 * where the quad is (a folded quad's other corners may lie far away). */
static const double *corner_inside(const aq_mesh2d *m, const aq_boundary *bnd, const int32_t *q) {
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int32_t i = 0; bnd && i < bnd->nnodes; i++)
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], bnd->xy[2 * i + k]);
      hi[k] = fmax(hi[k], bnd->xy[2 * i + k]);
    }
  for (int j = 0; j < 4; j++) {
    const double *p = m->xy + 2 * q[j];
    if (p[0] >= lo[0] && p[0] <= hi[0] && p[1] >= lo[1] && p[1] <= hi[1]) return p;
  }
  return m->xy + 2 * q[0];
}

/* Phase 6: every element a convex quad, else AQ_ERR_QUAD naming the
 * domain and where. */
static aq_status phase_check(const aq_mesh2d *m, const aq_boundary *bnd, aq_diag *d) {
  const double *x = m->xy;
  /* positions in the model's coordinates: the stage runs in the frame */
  double ox = bnd ? bnd->frame_origin[0] : 0.0, oy = bnd ? bnd->frame_origin[1] : 0.0;
  double sc = bnd && bnd->frame_scale > 0.0 ? bnd->frame_scale : 1.0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *q = m->conn + 4 * e;
    if (q[3] < 0)
      return aq_diag_set(d, AQ_ERR_QUAD, NULL, 0, "domain %d: a triangle is left",
                         (int)m->elem_domain[e]);
    if (aq_quad_scaled_jacobian(x + 2 * q[0], x + 2 * q[1], x + 2 * q[2], x + 2 * q[3]) <=
        AQ_QUAD_CONVEX_SJ)
    {
      const double *p = corner_inside(m, bnd, q);
      return aq_diag_set(d, AQ_ERR_QUAD, NULL, 0,
                         "domain %d: a quad near (%.9g, %.9g) is not convex after smoothing "
                         "(a defect of aqmesh on a valid model: please report it with the "
                         "model; --elements tri meshes it meanwhile)",
                         (int)m->elem_domain[e], ox + sc * p[0], oy + sc * p[1]);
    }
  }
  return AQ_OK;
}

/* Figures per domain (stats: [nd]); the quality pass's failure becomes
 * s's if s is still AQ_OK. */
static aq_status fill_stats(const quad_run *r, aq_quad_stats *stats, aq_status s) {
  int32_t nd = r->m->ndomains;
  memset(stats, 0, sizeof *stats * (size_t)nd);
  aq_status sq = quality_pass(r->m, 0, stats);
  if (s == AQ_OK && sq != AQ_OK) s = aq_diag_set(r->d, sq, NULL, 0, "out of memory measuring the quads");
  for (int32_t dd = 0; dd < nd; dd++) {
    aq_quad_stats *st = &stats[dd];
    st->triangles = r->tris ? r->tris[dd] : 0;
    st->residual_after_combination = r->resid ? r->resid[dd] : 0;
    st->moves = r->moves ? r->moves[dd] : 0;
    st->template_points = r->tpts ? r->tpts[dd] : 0;
    st->safety_net = r->net;
  }
  return s;
}

aq_status aq_quad_convert(aq_mesh2d *m, const aq_boundary *bnd,
                          const aq_quad_opts *opts, aq_quad_stats *stats,
                          aq_diag *d) {
  if (!m) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "no mesh given");
  for (int32_t e = 0; e < m->nelems; e++)
    if (m->conn[4 * e + 3] >= 0)
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                         "element %d is not a triangle: aq_quad_convert needs a "
                         "triangle mesh", (int)e);
  quad_run r;
  memset(&r, 0, sizeof r);
  r.m = m;
  r.o = opts ? *opts : aq_quad_opts_default();
  r.d = d;
  r.nn_tri = m->nnodes;
  int32_t nd = m->ndomains;
  r.first = (aq_q_clean_opts){AQ_QUAD_SCHED_FIRST_SJ, 0, 0};
  r.later = (aq_q_clean_opts){AQ_QUAD_SCHED_LATER_SJ,
                              r.nn_tri + (int32_t)(AQ_QUAD_SCHED_NODE_GROWTH * r.nn_tri), 0};
  r.tris = calloc((size_t)nd + 1, sizeof *r.tris);
  r.resid = calloc((size_t)nd + 1, sizeof *r.resid);
  r.tpts = calloc((size_t)nd + 1, sizeof *r.tpts);
  r.moves = calloc((size_t)nd + 1, sizeof *r.moves);
  aq_status s = (!r.tris || !r.resid || !r.tpts || !r.moves) ? AQ_ERR_NOMEM : AQ_OK;
  if (s == AQ_OK) s = aq_q_ctx_init(&r.q, m, bnd, r.tpts);
  r.q.threads = r.o.threads > 1 ? r.o.threads : 1;
  if (s == AQ_OK) s = aq_q_mesh_save(&r.tri, m);
  if (s == AQ_OK) s = phase_pair(&r);
  if (s == AQ_OK && r.q.end_req && r.tri.m.xy) s = pair_again(&r);
  /* phase 2: the leftover triangles removed by templates */
  if (s == AQ_OK) s = aq_quad_remove_triangles(&r.q, &r.stranded, d);
  if (s == AQ_OK) s = phase_settle(&r);
  if (s == AQ_OK) s = phase_late(&r);
  /* a ladder's spine nodes, moved along the strip by the smoothing,
   * leave corners near 180 degrees at its side nodes that a repair would
   * re-split: the floor step first puts them back across from the side
   * nodes, and lifts the ladder's quads the smoothing left under
   * AQ_QUAD_FLOOR_LADDER_SJ */
  int32_t nladder = 0;
  r.q.topo.valid = 0;
  if (s == AQ_OK && r.ladders > 0 && r.o.cleanup && !any_not_convex(m))
    s = aq_quad_floor(&r.q, 1, &nladder);
  if (s == AQ_OK) s = phase_repair_finish(&r);
  /* a residual triangle stranded without a partner (in phase 2 or a
   * repair round; not a parity failure) ends in the safety net's split,
   * convex by construction, instead of the stage */
  if (s == AQ_ERR_QUAD && r.stranded && r.tri.m.xy) {
    aq_diag_clear(d);
    s = net_split(&r);
  }
  int32_t nfloor = 0;
  r.q.topo.valid = 0; /* (rebuilt: the repairs may have renumbered) */
  if (s == AQ_OK && r.o.cleanup && !any_not_convex(m)) s = aq_quad_floor(&r.q, 0, &nfloor);
  if (s == AQ_OK) s = phase_check(m, bnd, d);
  if (stats) s = fill_stats(&r, stats, s);
  aq_q_ctx_free(&r.q);
  aq_q_mesh_copy_free(&r.tri);
  free(r.tris);
  free(r.resid);
  free(r.tpts);
  free(r.moves);
  return s;
}
