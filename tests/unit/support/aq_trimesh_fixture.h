/* aq_trimesh_fixture.h -- synthetic triangle meshes with a hand-filled
 * aq_boundary, for the tests and benchmark of the quad conversion.
 *
 * A rectangle [0,w] x [0,h] is covered by rows of nodes; the strip between
 * two rows is triangulated by a zipper (shorter diagonal, ties random).
 * Domains are the cells of a grid of x cuts and y cuts (cut lines are
 * mesh edges).  Nodes on the outer boundary and on the cuts are boundary
 * nodes (LINE inside a segment, FIXED at corners and crossings), numbered
 * first, in the order of the aq_boundary.  The boundary's private
 * geometry uses the boundary stage's layout (straight segments only), so
 * the real aq_boundary_eval works on it.
 */
#ifndef AQ_TRIMESH_FIXTURE_H
#define AQ_TRIMESH_FIXTURE_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_types.h"

typedef enum aq_trifix_kind {
  AQ_TRIFIX_EQUI = 0,  /* rows offset by half a step: nearly equilateral     */
  AQ_TRIFIX_RIGHT = 1  /* aligned rows: right triangles, random diagonals    */
} aq_trifix_kind;

typedef struct aq_trifix_opts {
  aq_trifix_kind kind;
  int nx, ny;          /* cells along x and y                              */
  double w, h;         /* rectangle size                                   */
  double jitter;       /* interior node jitter, fraction of the step       */
  uint32_t seed;
  int ncx, ncy;        /* number of x cuts / y cuts (at most 8 each)       */
  int cx[8], cy[8];    /* cuts as lattice column / row indices, increasing */
  double grade;        /* 0: uniform; else x -> (e^{g x/w}-1)/(e^g-1) w    */
  int extra_bottom;    /* 1: one more node on the bottom edge, in the first
                          cell (one more triangle: flips that domain's parity) */
} aq_trifix_opts;

aq_trifix_opts aq_trifix_opts_default(void);

/* Build the mesh (Out: *m, aq_mesh2d_destroy) and its boundary (Out: *b,
 * aq_trifix_boundary_free).  AQ_ERR_NOMEM or AQ_ERR_ARG. */
aq_status aq_trifix_build(const aq_trifix_opts *o, aq_mesh2d **m, aq_boundary **b);

/* Free a boundary made by aq_trifix_build. */
void aq_trifix_boundary_free(aq_boundary *b);

#endif /* AQ_TRIMESH_FIXTURE_H */
