/* test_mesh2d_check.c -- aq_mesh2d_check accepts good hand-made meshes and
 * rejects each defect on its own.  Boundaries are filled by hand (only the
 * fields the checker reads), independent of aq_boundary_build. */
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
 * Tests
 * ------------------------------------------------------------------------- */

static void test_two_triangles(void) {
  const int32_t c[] = {0, 1, 2, -1, 0, 2, 3, -1};
  aq_mesh2d *m = make_mesh(1, 4, square_xy, 2, c, NULL);
  bnd_fixture f;
  square_bnd(&f);
  AQ_CHECK(check(m, NULL, 0, NULL) == 1);
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_PARITY | AQ_CHECK_DELAUNAY, NULL) == 1);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_ALLQUAD, "triangle") == 0);

  /* inverted triangle */
  m->conn[1] = 2; m->conn[2] = 1;
  AQ_CHECK(check(m, NULL, 0, "triangle 0 (domain 0") == 0);
  m->conn[1] = 1; m->conn[2] = 2;

  /* node out of range, repeated node */
  m->conn[0] = 7;
  AQ_CHECK(check(m, NULL, 0, "outside") == 0);
  m->conn[0] = 2;
  AQ_CHECK(check(m, NULL, 0, "repeated") == 0);
  m->conn[0] = 0;

  /* missing boundary edge in bnd: edge 3->0 is used once but not listed */
  f.b.nedges = 3;
  AQ_CHECK(check(m, &f.b, 0, "not a boundary edge") == 0);
  f.b.nedges = 4;

  /* boundary edge with no element: drop the second triangle */
  m->nelems = 1;
  AQ_CHECK(check(m, &f.b, 0, "used by 0 elements") == 0);
  m->nelems = 2;

  /* a boundary edge listed against its direction (domain on the wrong side) */
  f.edge[0] = 1; f.edge[1] = 0;
  AQ_CHECK(check(m, &f.b, 0, "left domain") == 0);
  f.edge[0] = 0; f.edge[1] = 1;
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);
  aq_mesh2d_destroy(m);
}

/* Outer edges split by boundary nodes added after the boundary (the quad
 * stage's template nodes, numbered from nbnodes on): accepted when the
 * pieces are used once in the edge's direction, rejected when the split
 * node is interior or was part of the boundary. */
static void test_split_outer_edge(void) {
  const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0, 0.5, 1};
  const int32_t c[] = {0, 4, 5, 3, 4, 1, 2, 5};
  aq_mesh2d *m = make_mesh(1, 6, xy, 2, c, NULL);
  m->nbnodes = 4;
  m->node_kind[4] = m->node_kind[5] = AQ_NODE_LINE;
  bnd_fixture f;
  square_bnd(&f);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_ALLQUAD, NULL) == 1);
  AQ_CHECK(check(m, NULL, AQ_CHECK_ALLQUAD, NULL) == 1);
  /* the split node is an interior node */
  m->node_kind[4] = AQ_NODE_INTERIOR;
  AQ_CHECK(check(m, &f.b, 0, "edge 0 (0->1, left domain 0, right -1) is used by 0") == 0);
  m->node_kind[4] = AQ_NODE_LINE;
  /* the split node counts as a node of the boundary itself */
  m->nbnodes = 6;
  AQ_CHECK(check(m, &f.b, 0, "6 boundary nodes") == 0);
  m->nbnodes = 4;
  /* one piece missing: the right quad gone */
  m->nelems = 1;
  AQ_CHECK(check(m, &f.b, 0, "edge 0 (0->1, left domain 0, right -1) is used by 0") == 0);
  m->nelems = 2;
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);
  aq_mesh2d_destroy(m);
}

static void test_two_quads_two_domains(void) {
  const double xy[] = {0, 0, 1, 0, 2, 0, 2, 1, 1, 1, 0, 1};
  const int32_t c[] = {0, 1, 4, 5, 1, 2, 3, 4};
  const int32_t dom[] = {0, 1};
  aq_mesh2d *m = make_mesh(2, 6, xy, 2, c, dom);
  /* outer edges, interface 1->4 (left 0, right 1) */
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 4, -1, 4, 5, -1, 5, 0, -1, 1, 4, 1};
  const int32_t l[] = {0, 1, 1, 1, 0, 0, 0};
  const int32_t dls[] = {0, 1, 2}, ls[] = {0, 4, 8}, ln[] = {0, 1, 4, 5, 1, 2, 3, 4};
  bnd_fixture f;
  bnd_init(&f, 2, 6, 7, e, l, 2, dls, ls, ln);
  AQ_CHECK(check(m, NULL, AQ_CHECK_ALLQUAD, NULL) == 1);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_ALLQUAD | AQ_CHECK_DELAUNAY, NULL) == 1);

  /* interface sides swapped */
  f.left[6] = 1; f.right[6] = 0;
  AQ_CHECK(check(m, &f.b, 0, "left domain 1") == 0);
  f.left[6] = 0; f.right[6] = 1;

  /* interface missing from bnd: two domains meet off an interface */
  f.b.nedges = 6;
  AQ_CHECK(check(m, &f.b, 0, "not an interface edge") == 0);
  f.b.nedges = 7;

  /* wrong domain on an element */
  m->elem_domain[1] = 0;
  AQ_CHECK(check(m, &f.b, 0, "domain") == 0);
  m->elem_domain[1] = 5;
  AQ_CHECK(check(m, NULL, 0, "outside [0, 2)") == 0);
  m->elem_domain[1] = 1;

  /* non-convex quad: pull node 4 towards node 0 */
  m->xy[8] = 0.3; m->xy[9] = 0.3;
  AQ_CHECK(check(m, NULL, 0, "not strictly convex") == 0);
  m->xy[8] = 1; m->xy[9] = 1;
  /* flat corner: node 0 moved to (1, -1) puts 0, 1, 4 on one line */
  m->xy[0] = 1; m->xy[1] = -1;
  AQ_CHECK(check(m, NULL, 0, "corner at node 1 is not strictly convex") == 0);
  m->xy[0] = 0; m->xy[1] = 0;
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);

  /* a triangle left with ALLQUAD: split quad 1 into two triangles */
  aq_mesh2d *t = make_mesh(2, 6, xy, 3, (const int32_t[]){0, 1, 4, 5, 1, 2, 3, -1, 1, 3, 4, -1},
                           (const int32_t[]){0, 1, 1});
  AQ_CHECK(check(t, &f.b, 0, NULL) == 1);
  AQ_CHECK(check(t, &f.b, AQ_CHECK_ALLQUAD, "domain 1 still has 2 triangle") == 0);
  aq_mesh2d_destroy(t);
  aq_mesh2d_destroy(m);
}

static void test_conformity_defects(void) {
  const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 1, -1};
  /* edge (0,2) used three times */
  aq_mesh2d *m = make_mesh(1, 5, xy, 3,
                           (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1, 2, 0, 4, -1}, NULL);
  AQ_CHECK(check(m, NULL, 0, "used by 3 elements") == 0);
  aq_mesh2d_destroy(m);
  /* duplicated element (numbered from another corner) */
  m = make_mesh(1, 4, xy, 3, (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1, 1, 2, 0, -1}, NULL);
  AQ_CHECK(check(m, NULL, 0, "same direction") == 0);
  aq_mesh2d_destroy(m);
  /* an edge in the same direction twice (overlapping triangles) */
  m = make_mesh(1, 4, xy, 2, (const int32_t[]){0, 1, 2, -1, 0, 1, 3, -1}, NULL);
  AQ_CHECK(check(m, NULL, 0, "edge 0->1 is used in the same direction") == 0);
  aq_mesh2d_destroy(m);
  /* bad fourth slot */
  m = make_mesh(1, 4, xy, 1, (const int32_t[]){0, 1, 2, -2}, NULL);
  AQ_CHECK(check(m, NULL, 0, "fourth node") == 0);
  aq_mesh2d_destroy(m);
}

static void test_delaunay(void) {
  /* a thin diamond: split along the short diagonal 1-3 it is Delaunay,
   * along the long diagonal 0-2 it is not */
  const double xy[] = {-1, 0, 0, -0.2, 1, 0, 0, 0.2};
  bnd_fixture f;
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 0, -1};
  const int32_t l[] = {0, 0, 0, 0};
  const int32_t dls[] = {0, 1}, ls[] = {0, 4}, ln[] = {0, 1, 2, 3};
  bnd_init(&f, 1, 4, 4, e, l, 1, dls, ls, ln);
  aq_mesh2d *good = make_mesh(1, 4, xy, 2, (const int32_t[]){0, 1, 3, -1, 1, 2, 3, -1}, NULL);
  aq_mesh2d *bad = make_mesh(1, 4, xy, 2, (const int32_t[]){0, 1, 2, -1, 0, 2, 3, -1}, NULL);
  AQ_CHECK(check(good, &f.b, AQ_CHECK_DELAUNAY, NULL) == 1);
  AQ_CHECK(check(bad, &f.b, 0, NULL) == 1);
  AQ_CHECK(check(bad, &f.b, AQ_CHECK_DELAUNAY, "not Delaunay") == 0);
  AQ_CHECK(check(bad, NULL, AQ_CHECK_DELAUNAY, "not Delaunay") == 0);
  /* the long diagonal as an interface between two domains is a constraint */
  const int32_t e2[] = {0, 1, -1, 1, 2, -1, 2, 3, -1, 3, 0, -1, 2, 0, 1};
  const int32_t l2[] = {0, 0, 1, 1, 0};
  const int32_t dls2[] = {0, 1, 2}, ls2[] = {0, 3, 6}, ln2[] = {0, 1, 2, 2, 3, 0};
  bnd_fixture f2;
  bnd_init(&f2, 2, 4, 5, e2, l2, 2, dls2, ls2, ln2);
  bad->ndomains = 2;
  bad->elem_domain[1] = 1;
  AQ_CHECK(check(bad, &f2.b, AQ_CHECK_DELAUNAY, NULL) == 1);
  AQ_CHECK(check(bad, &f2.b, AQ_CHECK_PARITY, "odd number of triangles") == 0);
  aq_mesh2d_destroy(good);
  aq_mesh2d_destroy(bad);
}

static void test_parity(void) {
  /* square with a centre node: 4 triangles, I = 1, B = 4 */
  const double xy[] = {0, 0, 1, 0, 1, 1, 0, 1, 0.5, 0.5};
  const int32_t c[] = {0, 1, 4, -1, 1, 2, 4, -1, 2, 3, 4, -1, 3, 0, 4, -1};
  aq_mesh2d *m = make_mesh(1, 5, xy, 4, c, NULL);
  m->nbnodes = 4;
  bnd_fixture f;
  square_bnd(&f);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_PARITY | AQ_CHECK_DELAUNAY, NULL) == 1);
  AQ_CHECK(check(m, NULL, AQ_CHECK_PARITY, "needs the boundary") == 0);
  /* loops that disagree with the mesh (an extra loop node): mismatch */
  f.ls[1] = 5;
  f.ln[4] = 4;
  f.b.nnodes = 5;
  m->nbnodes = 5;
  AQ_CHECK(check(m, &f.b, AQ_CHECK_PARITY, "2I + B - 2 + 2H") == 0);
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1); /* only the parity check sees it */
  aq_mesh2d_destroy(m);

  /* a single triangle: the relation holds but T is odd */
  const int32_t e[] = {0, 1, -1, 1, 2, -1, 2, 0, -1};
  const int32_t l[] = {0, 0, 0};
  const int32_t dls[] = {0, 1}, ls[] = {0, 3}, ln[] = {0, 1, 2};
  bnd_init(&f, 1, 3, 3, e, l, 1, dls, ls, ln);
  m = make_mesh(1, 3, xy, 1, (const int32_t[]){0, 1, 2, -1}, NULL);
  AQ_CHECK(check(m, &f.b, 0, NULL) == 1);
  AQ_CHECK(check(m, &f.b, AQ_CHECK_PARITY, "odd number of triangles") == 0);
  aq_mesh2d_destroy(m);
}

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

static void test_grid(void) {
  /* cocircular squares everywhere: Delaunay (nothing strictly inside) */
  aq_mesh2d *m = grid(150);
  AQ_CHECK(check(m, NULL, AQ_CHECK_DELAUNAY, NULL) == 1);
  /* flip one diagonal's triangle to the wrong orientation */
  int32_t e = 2 * (75 * 150 + 75);
  int32_t tmp = m->conn[4 * e + 1];
  m->conn[4 * e + 1] = m->conn[4 * e + 2];
  m->conn[4 * e + 2] = tmp;
  AQ_CHECK(check(m, NULL, 0, "not positively oriented") == 0);
  aq_mesh2d_destroy(m);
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

/* Random jitter and diagonal choices; random single defects must be caught. */
static void test_random_defects(void) {
  const int n = 40;
  uint64_t r = 12345;
  aq_mesh2d *m = grid(n);
  if (aq_mesh2d_reserve(m, m->nnodes, m->nelems + 1) != AQ_OK) abort();
  m->nbnodes = m->nnodes;
  for (int v = 0; v < m->nnodes; v++) {
    int i = v % (n + 1), j = v / (n + 1);
    if (i == 0 || j == 0 || i == n || j == n) continue;
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    m->xy[2 * v] += 0.05 * ((double)(r >> 40) / (double)(1ull << 24) - 0.5);
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    m->xy[2 * v + 1] += 0.05 * ((double)(r >> 40) / (double)(1ull << 24) - 0.5);
  }
  for (int e = 0; e < m->nelems; e += 2) {  /* flip about half the diagonals */
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    if ((r >> 33) & 1) {
      int32_t a = m->conn[4 * e], b = m->conn[4 * e + 1], c = m->conn[4 * e + 2];
      int32_t dd = m->conn[4 * e + 6];
      int32_t t[8] = {a, b, dd, -1, b, c, dd, -1};
      memcpy(m->conn + 4 * e, t, sizeof t);
    }
  }
  grid_bnd g;
  grid_bnd_init(&g, m, n);
  AQ_CHECK(check(m, &g.b, AQ_CHECK_PARITY, NULL) == 1);
  int32_t *keep = malloc(sizeof(int32_t) * 4 * (size_t)m->nelems);
  memcpy(keep, m->conn, sizeof(int32_t) * 4 * (size_t)m->nelems);
  int missed = 0;
  for (int trial = 0; trial < 300; trial++) {
    r = r * 6364136223846793005ull + 1442695040888963407ull;
    int32_t e = (int32_t)((r >> 20) % (uint64_t)m->nelems);
    int kind = trial % 3;
    if (kind == 0) {            /* reverse one triangle */
      int32_t t = m->conn[4 * e];
      m->conn[4 * e] = m->conn[4 * e + 1];
      m->conn[4 * e + 1] = t;
    } else if (kind == 1) {     /* delete one element (swap with the last) */
      memcpy(m->conn + 4 * e, m->conn + 4 * (m->nelems - 1), 4 * sizeof(int32_t));
      m->nelems--;
    } else {                    /* duplicate one element */
      memcpy(m->conn + 4 * m->nelems, m->conn + 4 * e, 4 * sizeof(int32_t));
      m->elem_domain[m->nelems] = 0;
      m->nelems++;
    }
    if (check(m, &g.b, 0, "") != 0) missed++;
    m->nelems = 2 * n * n;
    memcpy(m->conn, keep, sizeof(int32_t) * 4 * (size_t)m->nelems);
  }
  AQ_CHECK_MSG(missed == 0, "%d of 300 defects not reported", missed);
  AQ_CHECK(check(m, &g.b, AQ_CHECK_PARITY, NULL) == 1);
  free(keep);
  grid_bnd_free(&g);
  aq_mesh2d_destroy(m);
}

int main(void) {
  test_two_triangles();
  test_split_outer_edge();
  test_two_quads_two_domains();
  test_conformity_defects();
  test_delaunay();
  test_parity();
  test_grid();
  test_random_defects();
  return aq_test_result("test_mesh2d_check");
}
