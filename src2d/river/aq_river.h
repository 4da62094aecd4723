/* aq_river.h -- 1D river reaches and their mapping to the 2D overland mesh.
 *
 * A coupled 1D-river / 2D-overland flow model needs, for every node of the
 * 1D river network, the overland mesh nodes it exchanges water with.  Two
 * kinds of reach exist (model statement `river`):
 *
 *   width 0  the reach lies ON interface edges between two domains.  Its
 *            1D nodes are the boundary nodes along those edges, in reach
 *            order, with the nodes the quad stage added on them (the
 *            middles of its safety net's split) in between.  With `option river-nodes shared` each 1D node maps to
 *            the one mesh node at its position (one overland entry per
 *            domain touching the node, all with the same node id).  With
 *            `river-nodes split`, aq_river_split_nodes() gives every bank
 *            its own copy of each river node, and each entry names that
 *            bank's copy.
 *   width W  the points give the centreline; aq_river_apply_width()
 *            rewrites the model BEFORE the boundary stage so that the
 *            overland domains end at the banks (offset W/2 to each side),
 *            junctions become small polygons, and, with `option
 *            fill-rivers yes`, the strips and junction polygons become
 *            domains of their own.  The 1D nodes then map to bank nodes at
 *            their true positions.
 *
 * Junction rule (both kinds): a 1D node is a junction when it sits on a
 * model point where two or more reaches meet, or where three or more
 * domains meet (the reach meets another interface there).  A reach mouth
 * on the outer boundary (two domains, one reach) is not a junction.
 *
 * Pipeline (what the CLI calls, in this order):
 *   aq_model_read(path, &md)
 *   aq_river_apply_width(md, &tm, &wmap)        always; a plain copy when no
 *                                               reach has a width
 *   aq_boundary_build(tm) -> aq_tri_mesh -> aq_quad_convert -> mesh m
 *   if (tm->river_nodes == AQ_RIVER_SPLIT)
 *     aq_river_split_nodes(m, b, tm, &origin)   before the 3D stage
 *   aq_river_build_net(tm, &wmap, b, m, origin, &net)
 *   aq_river_write_json(out_dir/rivers.json, net)   (io/aq_river_json.h)
 *   aq_river_net_destroy(net); aq_river_map_free(&wmap); free(origin)
 *
 * Every stage after aq_river_apply_width works on tm, not md (layers,
 * wells, options are copied; points no loop, well or river uses are
 * dropped).  After a split, aq_mesh2d_check(m, b, ...) no longer applies
 * (river edges are boundary edges b does not list): use
 * aq_mesh2d_check(m, NULL, AQ_CHECK_ALLQUAD) and aq_river_check_split().
 *
 * Domain numbering: tm keeps md's domains at the same indices; filled
 * strips and junction polygons are appended after them (see
 * aq_river_map.strip_domain / junction_domain for names and materials).
 *
 * Limits: curved edges that touch a point of a width reach become
 * straight (so do outline edges at a mouth); a closed reach with a width
 * is refused; a width-0 reach may end, but not pass through, a point where
 * width reaches meet; `river-nodes split` acts on width-0 reaches only
 * (the banks of a width reach are apart already).
 */
#ifndef AQ_RIVER_H
#define AQ_RIVER_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_river_tuning.h"
#include "aq_status.h"
#include "aq_types.h"

/* Materials of the domains made by `option fill-rivers yes`. */
enum {
  AQ_RIVER_STRIP_MATERIAL = 1000,   /* + reach index (model order)      */
  AQ_RIVER_JUNCTION_MATERIAL = 2000 /* + junction index                 */
};

/* What aq_river_apply_width() did, in terms of the ORIGINAL model's
 * reaches and points.  All arrays owned by the map (aq_river_map_free).
 * Per-centreline-point arrays use the original model's river_start CSR
 * (slot k = river_pts[k]); per-piece arrays use the slot of the piece's
 * first point (the last slot of each reach is unused, -1). */
typedef struct aq_river_map {
  int32_t nreaches;       /* original model's nrivers                      */
  int32_t npoints_in;     /* original model's npoints                      */
  int32_t *point_new;     /* [npoints_in] index in the new model, -1 dropped */
  int32_t *reach_new;     /* [nreaches] river index in the new model (width-0 reaches), -1 for width reaches */
  int32_t *reach_start;   /* [nreaches+1] copy of river_start              */
  char **reach_name;      /* [nreaches] copies of the original names       */
  double *reach_width;    /* [nreaches] original widths                    */
  int32_t *cl_point;      /* [nslots] original point index of each centreline point */
  double *cl_xy;          /* [2*nslots] its position                       */
  int32_t *cl_new;        /* [nslots] width-0 reaches: the point standing for
                           * it in the new model (a reach ending where width
                           * reaches meet starts at the domains' common
                           * corner instead); -1 for width reaches          */
  int8_t *cl_junction;    /* [nslots] 1 if junction (rule above)           */
  /* width reaches, per piece: new-model points at the two ends of the bank
   * segment left / right of the piece (direction of the reach), and the
   * overland domain on that side; -1 for width-0 reaches. */
  int32_t *left_a, *left_b, *right_a, *right_b; /* [nslots]               */
  int32_t *left_dom, *right_dom;                /* [nslots]               */
  /* width reaches, per centreline point: the overland corner points that
   * replace it (one per overland domain meeting there), CSR. */
  int32_t *corner_start;  /* [nslots+1]                                    */
  int32_t *corner_pt;     /* new-model point index                         */
  int32_t *corner_dom;    /* overland domain of that corner                */
  /* filled areas (fill-rivers): new-model domain index or -1 */
  int32_t *strip_domain;  /* [nreaches]                                    */
  int32_t njunctions;     /* junction polygons made                        */
  int32_t *junction_domain; /* [njunctions] domain index, -1 if not filled */
  int32_t *junction_point;  /* [njunctions] original point index           */
  int32_t ndomains_in;    /* original model's ndomains (overland domains)  */
} aq_river_map;

/* Free the arrays of a map (the struct itself is the caller's); zeroes it. */
void aq_river_map_free(aq_river_map *map);

/* Rewrite a valid model so that every reach with a width has real banks
 * (see the file comment).  Out: *out a new model (caller owns,
 * aq_model_destroy; same ownership rules as aq_model_read) whose width-0
 * rivers are kept and whose width reaches are gone from the river list;
 * *map (caller's struct, filled; free with aq_river_map_free).  A model
 * without width reaches is copied unchanged (identity map).  Errors:
 * AQ_ERR_MODEL / AQ_ERR_GEOMETRY naming the river statement's line (banks
 * crossing each other or the outline, a width too large for an edge,
 * reaches crossing each other, ...), AQ_ERR_NOMEM. */
aq_status aq_river_apply_width(const aq_model *in, aq_model **out, aq_river_map *map,
                               aq_diag *d);

/* Boundary nodes of width-0 reach r of model md (b built from md), in reach
 * order.  Out: *nodes (caller frees) of *n entries.  AQ_ERR_INTERNAL if an
 * edge of the reach cannot be found in b's loops. */
aq_status aq_river_reach_nodes(const aq_boundary *b, const aq_model *md, int32_t r,
                               int32_t **nodes, int32_t *n, aq_diag *d);

/* `river-nodes split`: after the 2D mesh is final (aq_quad_convert), give
 * every bank its own node at each node of md's (width-0) reaches (also
 * at the nodes the quad stage added on their edges).  Around
 * a river node, elements are grouped; two groups join across any element
 * edge that is not a river edge (so where a reach ends inside the basin
 * and the interface goes on without a river, both sides keep sharing the
 * node).  The group with the lowest domain keeps the node; each further
 * group gets a copy appended at the end of the node arrays (same xy,
 * spacing, kind, segment, u) and its elements are renumbered to it.
 * m->nbnodes is unchanged (copies come after the interior nodes).
 * Out: *origin (caller frees, may be NULL to skip) [m->nnodes after] the
 * node each node is a copy of (itself for non-copies).  After the split,
 * check the mesh with aq_mesh2d_check(m, NULL, AQ_CHECK_ALLQUAD, d): river
 * edges are now two boundary edges that b does not list, so the boundary
 * matching of the checker must be off; aq_river_check_split() checks the
 * split itself. */
aq_status aq_river_split_nodes(aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                               int32_t **origin, aq_diag *d);

/* Verify a split mesh: no element edge joins two river nodes of one reach
 * edge from different domains (the banks are apart), every element that
 * used a river node uses a node at the same position, and the mesh passes
 * aq_mesh2d_check(m, NULL, 0).  AQ_OK or AQ_ERR_INTERNAL with d filled. */
aq_status aq_river_check_split(const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                               const int32_t *origin, aq_diag *d);

/* The 1D river network with its overland mapping (Out of
 * aq_river_build_net).  Everything owned by it (aq_river_net_destroy). */
typedef struct aq_river_net {
  int split;              /* 1: river-nodes split                          */
  int32_t nreaches;
  char **name;            /* [nreaches] copies                             */
  double *width;          /* [nreaches]                                    */
  int32_t *node_start;    /* [nreaches+1] into the node arrays             */
  int32_t nnodes;         /* total 1D nodes (a junction appears once per reach) */
  double *xy;             /* [2*nnodes] 1D node position                   */
  int8_t *junction;       /* [nnodes]                                      */
  int32_t *ov_start;      /* [nnodes+1] into ov_node / ov_domain           */
  int32_t *ov_node;       /* 2D mesh node (0-based, as in mesh2d.vtu)      */
  int32_t *ov_domain;     /* its domain (index into domain_name)           */
  int32_t *elem_start;    /* [nreaches+1] into elem (pairs)                */
  int32_t *elem;          /* [2*nelem] indices into the reach's own nodes  */
  int32_t ndomains;
  char **domain_name;     /* [ndomains] copies                             */
} aq_river_net;

/* Build the network of the ORIGINAL model's reaches (map from
 * aq_river_apply_width, tm the model that was meshed, b its boundary, m
 * the final 2D mesh, origin from aq_river_split_nodes or NULL).  Out:
 * *out (caller owns).  AQ_ERR_INTERNAL if the mesh and the map disagree. */
aq_status aq_river_build_net(const aq_model *tm, const aq_river_map *map,
                             const aq_boundary *b, const aq_mesh2d *m,
                             const int32_t *origin, aq_river_net **out, aq_diag *d);

void aq_river_net_destroy(aq_river_net *net);

/* The river oracle (aq_river_check.c): does the network map every river
 * node to overland nodes at its position, on both banks, of the MODEL FILE
 * as read?  It reads only the net, the mesh's coordinates, elements and
 * domains, and the source model's points, loops, curves and rivers (never
 * the width map or the boundary that built the net).  Per source reach r
 * (the net's reaches are the source's, in order):
 *   all      the 1D nodes run along the source polyline in order: the first
 *            and last are exactly its first and last points, every point
 *            of the reach is a 1D node (bit for bit), and every other node
 *            lies on the edge between the model points around it (a
 *            curved width-0 edge: on its B-spline), moving forward;
 *            every entry is a mesh node used by an element of its domain,
 *            a domain of the source; at a model point the entries' domains
 *            are exactly the source domains whose loops pass through it;
 *            the junction flags follow the junction rule above applied to
 *            the source (a reach end stands for its point).
 *   width 0  every entry sits exactly at its 1D node; each 1D edge has
 *            both domains of its source edge (the loop running p->q and
 *            the one running q->p) among the entries of both its nodes;
 *            shared: one mesh node per 1D node; split: the two banks of an
 *            inner 1D node are different mesh nodes.  A reach ending at a
 *            point of a reach with a width ends at the bank corner on its
 *            end edge instead of the point itself.
 *   width W  an entry of a node that is neither a reach end nor a
 *            junction (source rule of the file comment) lies on the bank
 *            of the centreline edge its 1D node lies on (either edge at a
 *            centreline point): at W/2 from the edge's line, between the
 *            bank's corners recomputed from the source (the bank line
 *            meets the next edge around the point on that side, offset by
 *            that edge's own half width: a mitre at a bend, the outline
 *            at a mouth, the next bank at a junction), in that side's
 *            domain, and the bank node nearest to the 1D node's place
 *            (fraction along the edge against fraction along the bank:
 *            no neighbour on the same bank is nearer); every such node
 *            has an entry on each side (sign of the cross product).
 * Tolerances are relative: AQ_COVERAGE_ON_EDGE times the model's bounding
 * box diagonal for positions on the polyline, AQ_RIVER_CHECK_BANK times W
 * for the bank offset, each plus a few ulps of the largest coordinate
 * (plus W/2 (1 - cos turn), at most 5e-7 W/2, at a turn of less than 1e-3
 * rad, where the mitre is ill-conditioned and the banks use foot points).
 * Cost: linear in the net and the mesh, plus one pass over a domain's
 * loops and over the rivers' points per bank corner at a reach end or
 * junction. */

/* Figures of one oracle run (Out; all distances relative). */
typedef struct aq_river_check {
  int32_t nnodes;       /* 1D nodes checked                                   */
  int32_t nentries;     /* overland entries checked                           */
  int32_t nbank;        /* entries checked at W/2 from the centreline         */
  double max_on_river;  /* worst distance of a 1D node from its source edge
                         * (segment, or B-spline at the projection), over the
                         * model's bounding-box diagonal                      */
  double max_bank;      /* worst |distance - W/2| / W over the nbank entries  */
} aq_river_check;

/* Check net (built on mesh m) against the model file as read, `source`.
 * out may be NULL; filled as far as it got also on failure.  AQ_OK, or
 * AQ_ERR_INTERNAL with d naming the river (file and line of its
 * statement), the 1D node and what is wrong; AQ_ERR_NOMEM. */
aq_status aq_river_net_check_model(const aq_river_net *net, const aq_mesh2d *m,
                                   const aq_model *source, aq_river_check *out, aq_diag *d);

#endif /* AQ_RIVER_H */
