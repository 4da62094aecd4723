/* aq_quad_pairs_internal.h -- the triangle-pairing state shared by the
 * advancing front (aq_quad_front.c) and the residual movement
 * (aq_quad_residual.c), aq_quad*.c only.
 *
 * Both work on the triangle mesh and a matching: mate[t] is the triangle
 * t is paired with (the two form one quad), -1 for a residual triangle.
 */
#ifndef AQ_QUAD_PAIRS_INTERNAL_H
#define AQ_QUAD_PAIRS_INTERNAL_H

#include <stdint.h>

#include "aq_quad_ctx_internal.h"

/* Pair quality of a quad that must never be formed (a boundary corner
 * that is straight or reflex). */
#define AQ_QUAD_INVALID (-5.0)
/* Quality floors of the residual searches below any real quality: any
 * pair but AQ_QUAD_INVALID ones (a floor under -1.5 also lifts the
 * search's size limit), and any pair at all (a floor under -9). */
#define AQ_QUAD_QMIN_VALID (-2.0)
#define AQ_QUAD_QMIN_ANY (-10.0)

/* Pairing state.  All arrays owned (aq_qt_free); m, bnd and bix are the
 * context's. */
typedef struct aq_qt {
  aq_mesh2d *m;            /* In/Out: the mesh (triangles)               */
  const aq_boundary *bnd;  /* In: may be NULL                            */
  const aq_q_bnd_index *bix; /* In: boundary-edge index of bnd           */
  int32_t nt;              /* triangles = m->nelems                       */
  int32_t *nbr;            /* [3nt] triangle across edge j, -1 none       */
  uint8_t *open;           /* [3nt] 1: edge j may be removed by pairing   */
  uint8_t *bnode;          /* [nt] 1: a corner is not an interior node    */
  int32_t *mate;           /* [nt] partner triangle, -1 residual          */
  int32_t *stamp;          /* [nt] visit marks (stamp == cur: visited)    */
  int32_t cur;
  int32_t *prev;           /* [nt] BFS parent position                   */
  int32_t *via;            /* [nt] BFS: neighbour crossed into a position */
  int32_t *queue;          /* [nt]                                        */
  double *pq;              /* [3nt] cached aq_qt_pair_quality, NAN: unknown */
  int32_t moves_total;
  int32_t *moves;          /* [ndomains] residual-movement steps          */
  int threads;             /* threads for the residual movement's domains
                              (ctx->threads, at least 1)                 */
  /* the residual movement's domains side by side (aq_quad_residual.c):
   * a worker's copy of this struct has par = 1 (a flip and
   * aq_qt_forget leave the triangles of other domains alone, fixed up
   * after the domains' run) and trial = the worker's index (its trial
   * node is m->nnodes + trial); 0 and 0 otherwise */
  int par;
  int32_t trial;
  uint8_t *flipped;        /* [nt] with par: 1 where a flip changed t, or NULL */
} aq_qt;

/* Pairing state of ctx's triangle mesh, nothing paired.  AQ_ERR_NOMEM
 * (c can then still be freed). */
aq_status aq_qt_init(aq_qt *c, const aq_q_ctx *ctx);
void aq_qt_free(aq_qt *c);

/* Scaled Jacobian of the quad formed by triangle t and its neighbour
 * across edge j (negative if the quad is not convex; AQ_QUAD_INVALID if
 * a corner at a boundary node is nearly straight or reflex).  Cached in
 * c->pq; whoever changes a triangle calls aq_qt_forget. */
double aq_qt_pair_quality(const aq_qt *c, int32_t t, int j);

/* Set c->bnode[t] from t's corners (whoever changes t's nodes calls it). */
void aq_qt_mark_bnode(aq_qt *c, int32_t t);

/* Drop the cached pair qualities of triangle t and of its neighbours
 * towards t (t's nodes or neighbours changed); with c->par, only of the
 * neighbours in t's domain. */
void aq_qt_forget(aq_qt *c, int32_t t);

/* After domains ran side by side with c->par (aq_quad_residual.c; c->flipped
 * set): what their flips left undone across interface edges (an edge
 * between triangles of two domains, never open) -- each such edge's two
 * triangles linked again in c->nbr, and the cached qualities
 * (aq_qt_forget) of the edges towards a flipped triangle from another
 * domain dropped.  The state is then the one the flips give one domain
 * after another.  AQ_ERR_NOMEM. */
aq_status aq_qt_relink_interfaces(aq_qt *c);

#endif /* AQ_QUAD_PAIRS_INTERNAL_H */
