/* aq_quad.h -- complete conversion of a triangle mesh to quadrilaterals
 * (third stage of the 2D generator).
 *
 * Advancing-front pairing of triangles, residual-triangle movement and
 * recombination, the single-residual template on an outer edge,
 * topological clean-up and smoothing.  Triangles are paired only inside
 * their own domain and interface edges are never removed, so the result
 * stays conforming across domains.
 */
#ifndef AQ_QUAD_H
#define AQ_QUAD_H

#include "aq_boundary.h"
#include "aq_types.h"

typedef struct aq_quad_opts {
  int smoothing_passes; /* In: default 8                                  */
  int cleanup;          /* In: 1 (default) topological clean-up           */
  int swap_sequences;   /* In: longest sequence of diagonal swaps the
                         * clean-up's last step tries, 0 (none) to 3
                         * (default): fewer irregular nodes, more time  */
  int threads;          /* In: 1 (default) or more: threads for the steps
                         * that work on the domains side by side (the
                         * smoothing and the swap sequences); the mesh is
                         * the same bit for bit whatever the count       */
} aq_quad_opts;

aq_quad_opts aq_quad_opts_default(void);

/* Per-domain figures of one conversion (Out). */
typedef struct aq_quad_stats {
  int32_t triangles;                 /* triangles in the input            */
  int32_t residual_after_combination;/* left after the advancing front    */
  int32_t moves;                     /* residual-movement steps           */
  int32_t template_points;           /* points added by the single-residual template */
  int32_t quads, triangles_left;
  double sj_min, sj_mean, sj_ge_0_5; /* scaled Jacobian: min, mean, share >= 0.5 */
  double irregular_share;            /* interior nodes with valence != 4  */
  double max_angle_deg;              /* largest interior angle            */
  int32_t safety_net;                /* what the stage's safety net did (the
                                      * same in every domain): 0 nothing (no
                                      * fold was left), 1 the local repair
                                      * (ring split of folds, bounded
                                      * untangler), 2 the midpoint split of
                                      * the triangle mesh; -1, -2 that was
                                      * tried on a convex but fragile mesh
                                      * and undone (not convex)            */
} aq_quad_stats;

/* Convert `m` (triangles) in place to an all-quad mesh.  bnd is the
 * boundary m was built from (for boundary-node geometry and outer edges).
 * stats: array of m->ndomains entries, may be NULL.  Returns AQ_ERR_QUAD
 * naming the domain if any triangle cannot be removed. */
aq_status aq_quad_convert(aq_mesh2d *m, const aq_boundary *bnd,
                          const aq_quad_opts *opts, aq_quad_stats *stats,
                          aq_diag *d);

/* Quality of one quad: scaled Jacobian, minimum over the four corners of
 * the cross product of the two unit edge vectors at the corner. */
double aq_quad_scaled_jacobian(const double p0[2], const double p1[2],
                               const double p2[2], const double p3[2]);

/* Quality figures of domain dom (all domains if dom < 0) of a mesh.
 * AQ_ERR_NOMEM (and *out zeroed) when its work arrays cannot be had. */
aq_status aq_quad_quality(const aq_mesh2d *m, int32_t dom, aq_quad_stats *out);

#endif /* AQ_QUAD_H */
