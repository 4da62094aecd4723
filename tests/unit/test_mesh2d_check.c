/* test_mesh2d_check.c -- aq_mesh2d_check accepts good hand-made meshes and
 * rejects each defect on its own.  Boundaries are filled by hand (only the
 * fields the checker reads), independent of aq_boundary_build.
 *
 * Each hand-made mesh is built once; one function per property then checks
 * it (a defect is made, checked, and undone):
 *   - triangles: valid ones pass with and without the boundary; ALLQUAD
 *     rejects a triangle; an inverted triangle, a node out of range, a
 *     repeated node, a free edge missing from the boundary, a boundary edge
 *     without an element or listed against its direction are rejected;
 *   - an interface edge split at one added boundary node, each half used
 *     by both domains, is accepted, but not at an interior node or with
 *     one domain on both sides of a half;
 *   - outer edges split by added boundary nodes are accepted, but not when
 *     split by an interior node or a node of the boundary itself, or when a
 *     piece is missing;
 *   - two quads on two domains pass; swapped interface sides, domains
 *     meeting off an interface, an element in the wrong domain or a domain
 *     out of range, a non-convex quad, a flat corner, and (with ALLQUAD)
 *     triangles left in a domain are rejected;
 *   - an edge of three elements, a duplicated element, an edge used twice
 *     in the same direction and a bad fourth slot are rejected;
 *   - Delaunay: a thin diamond's short diagonal passes, its long diagonal
 *     only fails the Delaunay check, and an interface is a constraint;
 *   - parity: a square with a centre node satisfies the identity, the check
 *     needs the boundary, loops disagreeing with the mesh break it, a single
 *     triangle fails it;
 *   - a large grid of cocircular squares is Delaunay and one inverted
 *     triangle in it is found; every random single defect of a jittered grid
 *     is reported.
 */
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_test.h"
#include "aq_types.h"

/* ---------------------------------------------------------------------------
 * Fixtures
 * ------------------------------------------------------------------------- */

/* A mesh with the given nodes and elements (quads: 4 nodes, triangles: -1 last). */
static aq_mesh2d *make_mesh(int ndom, int nn, const double *xy, int ne, const int32_t *conn,
                            const int32_t *dom) {
  aq_mesh2d *m = aq_mesh2d_new(ndom, nn, ne);
  if (!m) abort();
  m->nnodes = nn;
  m->nbnodes = nn;
  memcpy(m->xy, xy, sizeof(double) * 2 * (size_t)nn);
  m->nelems = ne;
  memcpy(m->conn, conn, sizeof(int32_t) * 4 * (size_t)ne);
  for (int e = 0; e < ne; e++) m->elem_domain[e] = dom ? dom[e] : 0;
  for (int v = 0; v < nn; v++) {
    m->spacing[v] = 1;
    m->node_kind[v] = AQ_NODE_FIXED;
    m->node_seg[v] = -1;
    m->node_u[v] = 0;
  }
  return m;
}

/* A hand-filled boundary; arrays point into the fixture's static storage. */
typedef struct bnd_fixture {
  aq_boundary b;
  int32_t edge[64], left[32], right[32];
  int32_t dls[8], ls[8], ln[64];
} bnd_fixture;

/* Edges e[3k..3k+2] = (a, b, right domain); left domain = lefts[k].
 * Loops: nloops lists of nodes in ln, offsets ls, per-domain offsets dls. */
static void bnd_init(bnd_fixture *f, int ndom, int nnodes, int ne, const int32_t *edges,
                     const int32_t *lefts, int nloops, const int32_t *dls, const int32_t *ls,
                     const int32_t *ln) {
  memset(f, 0, sizeof *f);
  f->b.ndomains = ndom;
  f->b.nnodes = nnodes;
  f->b.nedges = ne;
  for (int k = 0; k < ne; k++) {
    f->edge[2 * k] = edges[3 * k];
    f->edge[2 * k + 1] = edges[3 * k + 1];
    f->right[k] = edges[3 * k + 2];
    f->left[k] = lefts[k];
  }
  f->b.edge = f->edge;
  f->b.edge_left = f->left;
  f->b.edge_right = f->right;
  f->b.nloops = nloops;
  memcpy(f->dls, dls, sizeof(int32_t) * (size_t)(ndom + 1));
  memcpy(f->ls, ls, sizeof(int32_t) * (size_t)(nloops + 1));
  memcpy(f->ln, ln, sizeof(int32_t) * (size_t)ls[nloops]);
  f->b.domain_loop_start = f->dls;
  f->b.loop_start = f->ls;
  f->b.loop_nodes = f->ln;
}

static const double square_xy[] = {0, 0, 1, 0, 1, 1, 0, 1};

/* Outer boundary of the unit square 0-1-2-3, one domain. */
static void square_bnd(bnd_fixture *f) {
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 0, -1};
  const int32_t l[] = {0, 0, 0, 0};
  const int32_t dls[] = {0, 1}, ls[] = {0, 4}, ln[] = {0, 1, 2, 3};
  bnd_init(f, 1, 4, 4, e, l, 1, dls, ls, ln);
}

static int check(const aq_mesh2d *m, const aq_boundary *b, int flags, const char *must) {
  aq_diag d;
  aq_status st = aq_mesh2d_check(m, b, flags, &d);
  if (st != AQ_OK && must && !strstr(d.msg, must)) {
    fprintf(stderr, "  message \"%s\" lacks \"%s\"\n", d.msg, must);
    return -1;
  }
  if (st != AQ_OK && !must) fprintf(stderr, "  unexpected: %s\n", d.msg);
  return st == AQ_OK;
}


/* ---------------------------------------------------------------------------
 * Two triangles filling the unit square
 * ------------------------------------------------------------------------- */

typedef struct pair {
  aq_mesh2d *m;
  bnd_fixture f;
} pair;

static void two_triangles(pair *p) {
  const int32_t c[] = {0, 1, 2, -1, 0, 2, 3, -1};
  p->m = make_mesh(1, 4, square_xy, 2, c, NULL);
  square_bnd(&p->f);
}

static void two_valid_triangles_pass_with_and_without_the_boundary(const pair *p) {
  AQ_CHECK(check(p->m, NULL, 0, NULL) == 1);
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_PARITY | AQ_CHECK_DELAUNAY, NULL) == 1);
}

static void allquad_rejects_a_triangle(const pair *p) {
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_ALLQUAD, "triangle") == 0);
}

static void an_inverted_triangle_is_rejected_naming_its_domain(pair *p) {
  p->m->conn[1] = 2; p->m->conn[2] = 1;
  AQ_CHECK(check(p->m, NULL, 0, "triangle 0 (domain 0") == 0);
  p->m->conn[1] = 1; p->m->conn[2] = 2;
}

static void a_node_out_of_range_is_rejected(pair *p) {
  p->m->conn[0] = 7;
  AQ_CHECK(check(p->m, NULL, 0, "outside") == 0);
  p->m->conn[0] = 0;
}

static void a_repeated_node_is_rejected(pair *p) {
  p->m->conn[0] = 2;
  AQ_CHECK(check(p->m, NULL, 0, "repeated") == 0);
  p->m->conn[0] = 0;
}

/* Edge 3->0 is used once but not listed. */
static void a_free_edge_missing_from_the_boundary_is_rejected(pair *p) {
  p->f.b.nedges = 3;
  AQ_CHECK(check(p->m, &p->f.b, 0, "not a boundary edge") == 0);
  p->f.b.nedges = 4;
}

/* The second triangle dropped. */
static void a_boundary_edge_without_an_element_is_rejected(pair *p) {
  p->m->nelems = 1;
  AQ_CHECK(check(p->m, &p->f.b, 0, "used by 0 elements") == 0);
  p->m->nelems = 2;
}

/* Its domain is then on the wrong side; listed the right way round again,
 * the mesh passes. */
static void a_boundary_edge_listed_against_its_direction_is_rejected(pair *p) {
  p->f.edge[0] = 1; p->f.edge[1] = 0;
  AQ_CHECK(check(p->m, &p->f.b, 0, "left domain") == 0);
  p->f.edge[0] = 0; p->f.edge[1] = 1;
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

/* ---------------------------------------------------------------------------
 * Outer edges split by boundary nodes added after the boundary (the quad
 * stage's template nodes, numbered from nbnodes on)
 * ------------------------------------------------------------------------- */

static void two_quads_splitting_the_outer_edges(pair *p) {
  const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0, 0.5, 1};
  const int32_t c[] = {0, 4, 5, 3, 4, 1, 2, 5};
  p->m = make_mesh(1, 6, xy, 2, c, NULL);
  p->m->nbnodes = 4;
  p->m->node_kind[4] = p->m->node_kind[5] = AQ_NODE_LINE;
  square_bnd(&p->f);
}

/* The pieces are used once in the edge's direction. */
static void outer_edges_split_by_added_boundary_nodes_are_accepted(const pair *p) {
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_ALLQUAD, NULL) == 1);
  AQ_CHECK(check(p->m, NULL, AQ_CHECK_ALLQUAD, NULL) == 1);
}

static void an_outer_edge_split_by_an_interior_node_is_rejected(pair *p) {
  p->m->node_kind[4] = AQ_NODE_INTERIOR;
  AQ_CHECK(check(p->m, &p->f.b, 0, "edge 0 (0->1, left domain 0, right -1) is used by 0") == 0);
  p->m->node_kind[4] = AQ_NODE_LINE;
}

static void an_outer_edge_split_by_a_node_of_the_boundary_itself_is_rejected(pair *p) {
  p->m->nbnodes = 6;
  AQ_CHECK(check(p->m, &p->f.b, 0, "6 boundary nodes") == 0);
  p->m->nbnodes = 4;
}

/* The right quad gone; back, the mesh passes. */
static void a_split_outer_edge_missing_a_piece_is_rejected(pair *p) {
  p->m->nelems = 1;
  AQ_CHECK(check(p->m, &p->f.b, 0, "edge 0 (0->1, left domain 0, right -1) is used by 0") == 0);
  p->m->nelems = 2;
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

/* ---------------------------------------------------------------------------
 * Two domains whose interface 1->4 is split at an added node 6 (the quad
 * stage's safety net splits every edge at its middle)
 * ------------------------------------------------------------------------- */

static void interface_split_at_its_middle(pair *p) {
  const double xy[] = {0, 0, 1, 0, 2, 0, 2, 1, 1, 1, 0, 1, 1, 0.5};
  const int32_t c[] = {0, 1, 6, -1, 0, 6, 5, -1, 6, 4, 5, -1, 1, 2, 6, -1, 2, 3, 6, -1, 3, 4, 6, -1};
  const int32_t dom[] = {0, 0, 0, 1, 1, 1};
  p->m = make_mesh(2, 7, xy, 6, c, dom);
  p->m->nbnodes = 6;
  p->m->node_kind[6] = AQ_NODE_LINE;
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 4, -1, 4, 5, -1, 5, 0, -1, 1, 4, 1};
  const int32_t l[] = {0, 1, 1, 1, 0, 0, 0};
  const int32_t dls[] = {0, 1, 2}, ls[] = {0, 4, 8}, ln[] = {0, 1, 4, 5, 1, 2, 3, 4};
  bnd_init(&p->f, 2, 6, 7, e, l, 2, dls, ls, ln);
}

static void an_interface_split_at_an_added_node_is_accepted(const pair *p) {
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

static void an_interface_split_at_an_interior_node_is_rejected(pair *p) {
  p->m->node_kind[6] = AQ_NODE_INTERIOR;
  AQ_CHECK(check(p->m, &p->f.b, 0, "interface boundary edge 6 (1->4, left domain 0, right 1) is used by 0") == 0);
  p->m->node_kind[6] = AQ_NODE_LINE;
}

/* the right side's triangle at 6->1 in the left domain: the interface's
 * halves must be used by both domains */
static void a_split_interface_with_one_domain_on_a_half_is_rejected(pair *p) {
  p->m->elem_domain[3] = 0;
  AQ_CHECK(check(p->m, &p->f.b, 0, "left domain 1") == 0);
  p->m->elem_domain[3] = 1;
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

/* ---------------------------------------------------------------------------
 * Two quads on two domains, interface 1->4 (left 0, right 1)
 * ------------------------------------------------------------------------- */

static const double two_quads_xy[] = {0, 0, 1, 0, 2, 0, 2, 1, 1, 1, 0, 1};

static void two_quads_two_domains(pair *p) {
  const int32_t c[] = {0, 1, 4, 5, 1, 2, 3, 4};
  const int32_t dom[] = {0, 1};
  p->m = make_mesh(2, 6, two_quads_xy, 2, c, dom);
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 4, -1, 4, 5, -1, 5, 0, -1, 1, 4, 1};
  const int32_t l[] = {0, 1, 1, 1, 0, 0, 0};
  const int32_t dls[] = {0, 1, 2}, ls[] = {0, 4, 8}, ln[] = {0, 1, 4, 5, 1, 2, 3, 4};
  bnd_init(&p->f, 2, 6, 7, e, l, 2, dls, ls, ln);
}

static void two_quads_on_two_domains_pass(const pair *p) {
  AQ_CHECK(check(p->m, NULL, AQ_CHECK_ALLQUAD, NULL) == 1);
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_ALLQUAD | AQ_CHECK_DELAUNAY, NULL) == 1);
}

static void an_interface_with_its_sides_swapped_is_rejected(pair *p) {
  p->f.left[6] = 1; p->f.right[6] = 0;
  AQ_CHECK(check(p->m, &p->f.b, 0, "left domain 1") == 0);
  p->f.left[6] = 0; p->f.right[6] = 1;
}

static void two_domains_meeting_off_an_interface_are_rejected(pair *p) {
  p->f.b.nedges = 6;
  AQ_CHECK(check(p->m, &p->f.b, 0, "not an interface edge") == 0);
  p->f.b.nedges = 7;
}

static void an_element_in_the_wrong_domain_is_rejected(pair *p) {
  p->m->elem_domain[1] = 0;
  AQ_CHECK(check(p->m, &p->f.b, 0, "domain") == 0);
  p->m->elem_domain[1] = 1;
}

static void an_element_domain_out_of_range_is_rejected(pair *p) {
  p->m->elem_domain[1] = 5;
  AQ_CHECK(check(p->m, NULL, 0, "outside [0, 2)") == 0);
  p->m->elem_domain[1] = 1;
}

/* Node 4 pulled towards node 0. */
static void a_non_convex_quad_is_rejected(pair *p) {
  p->m->xy[8] = 0.3; p->m->xy[9] = 0.3;
  AQ_CHECK(check(p->m, NULL, 0, "not strictly convex") == 0);
  p->m->xy[8] = 1; p->m->xy[9] = 1;
}

/* Node 0 moved to (1, -1) puts 0, 1, 4 on one line; moved back, the mesh
 * passes. */
static void a_quad_with_a_flat_corner_is_rejected(pair *p) {
  p->m->xy[0] = 1; p->m->xy[1] = -1;
  AQ_CHECK(check(p->m, NULL, 0, "corner at node 1 is not strictly convex") == 0);
  p->m->xy[0] = 0; p->m->xy[1] = 0;
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

/* Quad 1 split into two triangles: valid, but not with ALLQUAD. */
static void allquad_rejects_the_triangles_left_in_a_domain(const pair *p) {
  aq_mesh2d *t = make_mesh(2, 6, two_quads_xy, 3, (const int32_t[]){0, 1, 4, 5, 1, 2, 3, -1, 1, 3, 4, -1},
                           (const int32_t[]){0, 1, 1});
  AQ_CHECK(check(t, &p->f.b, 0, NULL) == 1);
  AQ_CHECK(check(t, &p->f.b, AQ_CHECK_ALLQUAD, "domain 1 still has 2 triangle") == 0);
  aq_mesh2d_destroy(t);
}

/* ---------------------------------------------------------------------------
 * Conformity defects, each on a mesh of its own
 * ------------------------------------------------------------------------- */

static const double conform_xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 1, -1};

static void expect_rejected(int nn, int ne, const int32_t *conn, const char *must) {
  aq_mesh2d *m = make_mesh(1, nn, conform_xy, ne, conn, NULL);
  AQ_CHECK(check(m, NULL, 0, must) == 0);
  aq_mesh2d_destroy(m);
}

static void an_edge_of_three_elements_is_rejected(void) {
  expect_rejected(5, 3, (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1, 2, 0, 4, -1}, "used by 3 elements");
}

/* The copy is numbered from another corner. */
static void a_duplicated_element_is_rejected(void) {
  expect_rejected(4, 3, (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1, 1, 2, 0, -1}, "same direction");
}

/* Overlapping triangles. */
static void an_edge_used_twice_in_the_same_direction_is_rejected(void) {
  expect_rejected(4, 2, (const int32_t[]){0, 1, 2, -1, 0, 1, 3, -1}, "edge 0->1 is used in the same direction");
}

static void a_bad_fourth_slot_is_rejected(void) {
  expect_rejected(4, 1, (const int32_t[]){0, 1, 2, -2}, "fourth node");
}

/* ---------------------------------------------------------------------------
 * Delaunay: a thin diamond, split along its short diagonal 1-3 or its long
 * diagonal 0-2
 * ------------------------------------------------------------------------- */

typedef struct diamond {
  aq_mesh2d *good, *bad;
  bnd_fixture f;
} diamond;

static void thin_diamond(diamond *dm) {
  const double xy[] = {-1, 0, 0, -0.2, 1, 0, 0, 0.2};
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 0, -1};
  const int32_t l[] = {0, 0, 0, 0};
  const int32_t dls[] = {0, 1}, ls[] = {0, 4}, ln[] = {0, 1, 2, 3};
  bnd_init(&dm->f, 1, 4, 4, e, l, 1, dls, ls, ln);
  dm->good = make_mesh(1, 4, xy, 2, (const int32_t[]){0, 1, 3, -1, 1, 2, 3, -1}, NULL);
  dm->bad = make_mesh(1, 4, xy, 2, (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1}, NULL);
}

static void the_short_diagonal_of_a_thin_diamond_is_delaunay(const diamond *dm) {
  AQ_CHECK(check(dm->good, &dm->f.b, AQ_CHECK_DELAUNAY, NULL) == 1);
}

/* Valid, but not Delaunay, with or without the boundary. */
static void the_long_diagonal_is_rejected_only_by_the_delaunay_check(const diamond *dm) {
  AQ_CHECK(check(dm->bad, &dm->f.b, 0, NULL) == 1);
  AQ_CHECK(check(dm->bad, &dm->f.b, AQ_CHECK_DELAUNAY, "not Delaunay") == 0);
  AQ_CHECK(check(dm->bad, NULL, AQ_CHECK_DELAUNAY, "not Delaunay") == 0);
}

/* The long diagonal as an interface between two domains is a constraint
 * (and each domain then has one triangle: odd). */
static void an_interface_is_a_constraint_of_the_delaunay_check(diamond *dm) {
  const int32_t e2[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 0, -1, 2, 0, 1};
  const int32_t l2[] = {0, 0, 1, 1, 0};
  const int32_t dls2[] = {0, 1, 2}, ls2[] = {0, 3, 6}, ln2[] = {0, 1, 2, 2, 3, 0};
  bnd_fixture f2;
  bnd_init(&f2, 2, 4, 5, e2, l2, 2, dls2, ls2, ln2);
  dm->bad->ndomains = 2;
  dm->bad->elem_domain[1] = 1;
  AQ_CHECK(check(dm->bad, &f2.b, AQ_CHECK_DELAUNAY, NULL) == 1);
  AQ_CHECK(check(dm->bad, &f2.b, AQ_CHECK_PARITY, "odd number of triangles") == 0);
}

/* ---------------------------------------------------------------------------
 * Parity: a square with a centre node (4 triangles, I = 1, B = 4)
 * ------------------------------------------------------------------------- */

static void square_with_a_centre_node(pair *p) {
  const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
  const int32_t c[] = {0, 1, 4, -1, 1, 2, 4, -1, 2, 3, 4, -1, 3, 0, 4, -1};
  p->m = make_mesh(1, 5, xy, 4, c, NULL);
  p->m->nbnodes = 4;
  square_bnd(&p->f);
}

static void a_square_with_a_centre_node_satisfies_the_parity_identity(const pair *p) {
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_PARITY | AQ_CHECK_DELAUNAY, NULL) == 1);
}

static void the_parity_check_needs_the_boundary(const pair *p) {
  AQ_CHECK(check(p->m, NULL, AQ_CHECK_PARITY, "needs the boundary") == 0);
}

/* An extra loop node: only the parity check sees the mismatch. */
static void loops_that_disagree_with_the_mesh_break_the_parity_identity(pair *p) {
  p->f.ls[1] = 5;
  p->f.ln[4] = 4;
  p->f.b.nnodes = 5;
  p->m->nbnodes = 5;
  AQ_CHECK(check(p->m, &p->f.b, AQ_CHECK_PARITY, "2I + B - 2 + 2H") == 0);
  AQ_CHECK(check(p->m, &p->f.b, 0, NULL) == 1);
}

/* The relation holds but T is odd. */
static void a_single_triangle_fails_the_parity_check(void) {
  const double xy[] = {0, 0, 1, 0, 1, 1};
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 0, -1};
  const int32_t l[] = {0, 0, 0};
  const int32_t dls[] = {0, 1}, ls[] = {0, 3}, ln[] = {0, 1, 2};
  bnd_fixture f;
  bnd_init(&f, 1, 3, 3, e, l, 1, dls, ls, ln);
  aq_mesh2d *m = make_mesh(1, 3, xy, 1, (const int32_t[]){0, 1, 2, -1}, NULL);
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_PARITY, "odd number of triangles") == 0);
  aq_mesh2d_destroy(m);
}

/* ---------------------------------------------------------------------------
 * Structured grids
 * ------------------------------------------------------------------------- */

/* A structured n x n grid of squares, each split into two triangles. */
static aq_mesh2d *grid(int n) {
  aq_mesh2d *m = aq_mesh2d_new(1, (n + 1) * (n + 1), 2 * n * n);
  m->nnodes = (n + 1) * (n + 1);
  m->nelems = 2 * n * n;
  for (int j = 0; j <= n; j++)
    for (int i = 0; i <= n; i++) {
      m->xy[2 * (j * (n + 1) + i)] = 5e5 + 0.25 * i;
      m->xy[2 * (j * (n + 1) + i) + 1] = 6e6 + 0.25 * j;
    }
  int e = 0;
  for (int j = 0; j < n; j++)
    for (int i = 0; i < n; i++) {
      int32_t a = j * (n + 1) + i, b = a + 1, c = a + n + 2, d = a + n + 1;
      int32_t t[8] = {a, b, c, -1, a, c, d, -1};
      memcpy(m->conn + 4 * e, t, sizeof t);
      m->elem_domain[e] = m->elem_domain[e + 1] = 0;
      e += 2;
    }
  return m;
}

/* Cocircular squares everywhere: nothing strictly inside a circle. */
static void a_large_grid_of_cocircular_squares_is_delaunay(const aq_mesh2d *m) {
  AQ_CHECK(check(m, NULL, AQ_CHECK_DELAUNAY, NULL) == 1);
}

/* One triangle in the middle of grid(150) turned clockwise. */
static void one_inverted_triangle_in_a_large_grid_is_found(aq_mesh2d *m) {
  int32_t e = 2 * (75 * 150 + 75);
  int32_t tmp = m->conn[4 * e + 1];
  m->conn[4 * e + 1] = m->conn[4 * e + 2];
  m->conn[4 * e + 2] = tmp;
  AQ_CHECK(check(m, NULL, 0, "not positively oriented") == 0);
}

/* Outer boundary of grid(n), counter-clockwise, as a hand-filled boundary. */
typedef struct grid_bnd {
  aq_boundary b;
  int32_t *edge, *left, *right, dls[2], ls[2], *ln;
} grid_bnd;

static void grid_bnd_init(grid_bnd *g, const aq_mesh2d *m, int n) {
  memset(g, 0, sizeof *g);
  int nb = 4 * n;
  g->edge = malloc(sizeof(int32_t) * 2 * (size_t)nb);
  g->left = malloc(sizeof(int32_t) * (size_t)nb);
  g->right = malloc(sizeof(int32_t) * (size_t)nb);
  g->ln = malloc(sizeof(int32_t) * (size_t)nb);
  int k = 0;
  for (int i = 0; i < n; i++) g->ln[k++] = i;                         /* bottom */
  for (int j = 0; j < n; j++) g->ln[k++] = j * (n + 1) + n;           /* right  */
  for (int i = n; i > 0; i--) g->ln[k++] = n * (n + 1) + i;           /* top    */
  for (int j = n; j > 0; j--) g->ln[k++] = j * (n + 1);               /* left   */
  for (k = 0; k < nb; k++) {
    g->edge[2 * k] = g->ln[k];
    g->edge[2 * k + 1] = g->ln[(k + 1) % nb];
    g->left[k] = 0;
    g->right[k] = -1;
  }
  g->dls[0] = 0; g->dls[1] = 1;
  g->ls[0] = 0; g->ls[1] = nb;
  g->b.ndomains = 1;
  g->b.nnodes = m->nnodes; /* all grid nodes count as "boundary" nodes here */
  g->b.nedges = nb;
  g->b.edge = g->edge;
  g->b.edge_left = g->left;
  g->b.edge_right = g->right;
  g->b.nloops = 1;
  g->b.domain_loop_start = g->dls;
  g->b.loop_start = g->ls;
  g->b.loop_nodes = g->ln;
}

static void grid_bnd_free(grid_bnd *g) {
  free(g->edge);
  free(g->left);
  free(g->right);
  free(g->ln);
}

/* ---------------------------------------------------------------------------
 * Random single defects in a jittered grid with random diagonals
 * ------------------------------------------------------------------------- */

static uint64_t lcg(uint64_t r) { return r * 6364136223846793005ull + 1442695040888963407ull; }

typedef struct jgrid {
  aq_mesh2d *m; /* room for one more element */
  grid_bnd g;
  int n;
  uint64_t r; /* the random state after building */
} jgrid;

/* grid(n) with interior nodes jittered and about half the diagonals
 * flipped. */
static void jittered_grid(jgrid *j, int n) {
  uint64_t r = 12345;
  aq_mesh2d *m = grid(n);
  if (aq_mesh2d_reserve(m, m->nnodes, m->nelems + 1) != AQ_OK) abort();
  m->nbnodes = m->nnodes;
  for (int v = 0; v < m->nnodes; v++) {
    int i = v % (n + 1), k = v / (n + 1);
    if (i == 0 || k == 0 || i == n || k == n) continue;
    r = lcg(r);
    m->xy[2 * v] += 0.05 * ((double)(r >> 40) / (double)(1ull << 24) - 0.5);
    r = lcg(r);
    m->xy[2 * v + 1] += 0.05 * ((double)(r >> 40) / (double)(1ull << 24) - 0.5);
  }
  for (int e = 0; e < m->nelems; e += 2) {
    r = lcg(r);
    if ((r >> 33) & 1) {
      int32_t a = m->conn[4 * e], b = m->conn[4 * e + 1], c = m->conn[4 * e + 2];
      int32_t dd = m->conn[4 * e + 6];
      int32_t t[8] = {a, b, dd, -1, b, c, dd, -1};
      memcpy(m->conn + 4 * e, t, sizeof t);
    }
  }
  j->m = m;
  j->n = n;
  j->r = r;
  grid_bnd_init(&j->g, m, n);
}

static void jgrid_free(jgrid *j) {
  grid_bnd_free(&j->g);
  aq_mesh2d_destroy(j->m);
}

static void the_jittered_grid_passes_with_parity(const jgrid *j) {
  AQ_CHECK(check(j->m, &j->g.b, AQ_CHECK_PARITY, NULL) == 1);
}

/* Kind 0: reverse element e; 1: delete it (the last one takes its place);
 * 2: duplicate it. */
static void apply_defect(aq_mesh2d *m, int32_t e, int kind) {
  if (kind == 0) {
    int32_t t = m->conn[4 * e];
    m->conn[4 * e] = m->conn[4 * e + 1];
    m->conn[4 * e + 1] = t;
  } else if (kind == 1) {
    memcpy(m->conn + 4 * e, m->conn + 4 * (m->nelems - 1), 4 * sizeof(int32_t));
    m->nelems--;
  } else {
    memcpy(m->conn + 4 * m->nelems, m->conn + 4 * e, 4 * sizeof(int32_t));
    m->elem_domain[m->nelems] = 0;
    m->nelems++;
  }
}

/* 300 defects, each on the intact mesh; restored, the mesh passes. */
static void every_random_single_defect_is_reported(jgrid *j) {
  aq_mesh2d *m = j->m;
  int32_t *keep = malloc(sizeof(int32_t) * 4 * (size_t)m->nelems);
  memcpy(keep, m->conn, sizeof(int32_t) * 4 * (size_t)m->nelems);
  int missed = 0;
  for (int trial = 0; trial < 300; trial++) {
    j->r = lcg(j->r);
    apply_defect(m, (int32_t)((j->r >> 20) % (uint64_t)m->nelems), trial % 3);
    if (check(m, &j->g.b, 0, "") != 0) missed++;
    m->nelems = 2 * j->n * j->n;
    memcpy(m->conn, keep, sizeof(int32_t) * 4 * (size_t)m->nelems);
  }
  AQ_CHECK_MSG(missed == 0, "%d of 300 defects not reported", missed);
  AQ_CHECK(check(m, &j->g.b, AQ_CHECK_PARITY, NULL) == 1);
  free(keep);
}

int main(void) {
  pair p;
  two_triangles(&p);
  two_valid_triangles_pass_with_and_without_the_boundary(&p);
  allquad_rejects_a_triangle(&p);
  an_inverted_triangle_is_rejected_naming_its_domain(&p);
  a_node_out_of_range_is_rejected(&p);
  a_repeated_node_is_rejected(&p);
  a_free_edge_missing_from_the_boundary_is_rejected(&p);
  a_boundary_edge_without_an_element_is_rejected(&p);
  a_boundary_edge_listed_against_its_direction_is_rejected(&p);
  aq_mesh2d_destroy(p.m);

  two_quads_splitting_the_outer_edges(&p);
  outer_edges_split_by_added_boundary_nodes_are_accepted(&p);
  an_outer_edge_split_by_an_interior_node_is_rejected(&p);
  an_outer_edge_split_by_a_node_of_the_boundary_itself_is_rejected(&p);
  a_split_outer_edge_missing_a_piece_is_rejected(&p);
  aq_mesh2d_destroy(p.m);

  interface_split_at_its_middle(&p);
  an_interface_split_at_an_added_node_is_accepted(&p);
  an_interface_split_at_an_interior_node_is_rejected(&p);
  a_split_interface_with_one_domain_on_a_half_is_rejected(&p);
  aq_mesh2d_destroy(p.m);

  two_quads_two_domains(&p);
  two_quads_on_two_domains_pass(&p);
  an_interface_with_its_sides_swapped_is_rejected(&p);
  two_domains_meeting_off_an_interface_are_rejected(&p);
  an_element_in_the_wrong_domain_is_rejected(&p);
  an_element_domain_out_of_range_is_rejected(&p);
  a_non_convex_quad_is_rejected(&p);
  a_quad_with_a_flat_corner_is_rejected(&p);
  allquad_rejects_the_triangles_left_in_a_domain(&p);
  aq_mesh2d_destroy(p.m);

  an_edge_of_three_elements_is_rejected();
  a_duplicated_element_is_rejected();
  an_edge_used_twice_in_the_same_direction_is_rejected();
  a_bad_fourth_slot_is_rejected();

  diamond dm;
  thin_diamond(&dm);
  the_short_diagonal_of_a_thin_diamond_is_delaunay(&dm);
  the_long_diagonal_is_rejected_only_by_the_delaunay_check(&dm);
  an_interface_is_a_constraint_of_the_delaunay_check(&dm);
  aq_mesh2d_destroy(dm.good);
  aq_mesh2d_destroy(dm.bad);

  square_with_a_centre_node(&p);
  a_square_with_a_centre_node_satisfies_the_parity_identity(&p);
  the_parity_check_needs_the_boundary(&p);
  loops_that_disagree_with_the_mesh_break_the_parity_identity(&p);
  aq_mesh2d_destroy(p.m);
  a_single_triangle_fails_the_parity_check();

  aq_mesh2d *big = grid(150);
  a_large_grid_of_cocircular_squares_is_delaunay(big);
  one_inverted_triangle_in_a_large_grid_is_found(big);
  aq_mesh2d_destroy(big);

  jgrid j;
  jittered_grid(&j, 40);
  the_jittered_grid_passes_with_parity(&j);
  every_random_single_defect_is_reported(&j);
  jgrid_free(&j);
  return aq_test_result("test_mesh2d_check");
}
