/* test_extrude.c -- extrusion to 3D, pinch-out, exact volumes, the TetGen
 * comparison and .vtu round trips (extrude/aq_extrude.h), on hand-made
 * models and 2D meshes (independent of the 2D pipeline).
 *
 * Each hand-made stack is extruded once; one function per property then
 * checks the 3D mesh:
 *   - quads give one hexahedron per sublayer; nodes are numbered level by
 *     level above their 2D node; cells sublayer by sublayer with their ids;
 *     constant layer volumes are area times thickness;
 *   - triangles give wedges and quads hexahedra; tilted plane volumes are
 *     the integral between the planes (at large coordinates);
 *   - a pinched layer drops cells and mixes cell types, keeps the volume
 *     between top and base, and has no cell where it vanished;
 *   - crossing random planes give valid meshes of every cell type;
 *   - the checker accepts the extruded mesh and catches an inverted cell
 *     and a broken face;
 *   - TetGen agrees with the cell volumes of each material, also on the
 *     twisted faces of a pinch-out;
 *   - a .vtu reads back identically in every compression;
 *   - crossing surfaces without min-thickness are refused;
 *   - a layer of zero thickness everywhere vanishes (with min-thickness),
 *     one thinning to zero on the boundary gives wedges there;
 *   - a raster top surface extrudes to exact volumes.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_extrude.h"
#include "aq_layer_fixture.h"
#include "aq_layer_volume.h"
#include "aq_test.h"
#include "aq_vtk.h"

/* ---- hand-made model: surfaces and layers only ------------------------- */

/* constant when both slopes are 0, plane otherwise */
static int fx_plane(aq_lfx *F, char *name, double a, double b, double c) {
  return aq_lfx_surface(F, name, (b == 0 && c == 0) ? AQ_SURF_CONSTANT : AQ_SURF_PLANE, a, b, c);
}

/* ---- hand-made 2D meshes ------------------------------------------------ */

static uint32_t rng = 12345u;
static double urand(void) { /* [0, 1) */
  rng = rng * 1664525u + 1013904223u;
  return (rng >> 8) / 16777216.0;
}

/* nx x ny grid over [0, w] x [0, h]; interior nodes moved by up to
 * `jitter` of a cell; every `tri_every`-th cell (0: none) split into two
 * triangles; domain 0 left of x = w/2, domain 1 right of it. */
static aq_mesh2d *grid(int nx, int ny, double w, double h, double jitter, int tri_every) {
  int nn = (nx + 1) * (ny + 1);
  aq_mesh2d *m = aq_mesh2d_new(2, nn, 2 * nx * ny);
  m->nnodes = nn;
  double dx = w / nx, dy = h / ny;
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) {
      int k = j * (nx + 1) + i;
      double x = dx * i, y = dy * j;
      if (i > 0 && i < nx && j > 0 && j < ny && 2 * i != nx) {
        x += jitter * dx * (urand() - 0.5);
        y += jitter * dy * (urand() - 0.5);
      }
      m->xy[2 * k] = x;
      m->xy[2 * k + 1] = y;
    }
  int e = 0;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int a = j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      int dom = 2 * i < nx ? 0 : 1;
      if (tri_every > 0 && (i + 2 * j) % tri_every == 0) {
        int32_t t1[4] = {a, b, c, -1}, t2[4] = {a, c, d, -1};
        memcpy(m->conn + 4 * e, t1, sizeof t1);
        m->elem_domain[e++] = dom;
        memcpy(m->conn + 4 * e, t2, sizeof t2);
        m->elem_domain[e++] = dom;
      } else {
        int32_t q[4] = {a, b, c, d};
        memcpy(m->conn + 4 * e, q, sizeof q);
        m->elem_domain[e++] = dom;
      }
    }
  m->nelems = e;
  aq_diag dg;
  aq_status s2 = aq_mesh2d_check(m, NULL, 0, &dg);
  AQ_CHECK_MSG(s2 == AQ_OK, "2D fixture: %s", dg.msg);
  return m;
}

/* ---- shared checks -------------------------------------------------------- */

static double oracle_worst = 0.0; /* worst relative error of the volume oracle */
static int64_t oracle_split = 0;   /* split columns it saw                      */

/* Validate m3 (aq_mesh3d_check and the volume oracle) and return its total volume (every cell volume must be > 0). */
static double check_all(const aq_mesh3d *m3, const aq_mesh2d *m2, const aq_model *md) {
  aq_diag d;
  aq_status s = aq_mesh3d_check(m3, m2, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  /* and the volume oracle (extrude/aq_layer_volume.h) against the model */
  aq_layer_volume lv;
  s = aq_mesh3d_check_layers(m3, m2, md, &lv, &d);
  AQ_CHECK_MSG(s == AQ_OK, "volume oracle: %s", d.msg);
  if (lv.max_rel_error > oracle_worst) oracle_worst = lv.max_rel_error;
  oracle_split += lv.nsplit_columns;
  AQ_CHECK(s != AQ_OK || lv.nsplit_columns == m3->nsplit_columns);
  aq_layer_volume_free(&lv);
  double total = 0, vmin = INFINITY, jmin = INFINITY;
  for (int32_t c = 0; c < m3->ncells; c++) {
    const int32_t *v = m3->conn + m3->offsets[c];
    double vol = aq_cell_volume(m3->types[c], v, m3->xyz);
    double jac = aq_cell_min_jacobian(m3->types[c], v, m3->xyz);
    vmin = fmin(vmin, vol);
    jmin = fmin(jmin, jac);
    total += vol;
  }
  AQ_CHECK_MSG(m3->ncells == 0 || (vmin > 0 && jmin > 0), "vmin %g jmin %g", vmin, jmin);
  double t2;
  AQ_CHECK(aq_mesh3d_volumes(m3, NULL, &t2) == AQ_OK && t2 == total);
  return total;
}

static double rel(double a, double b) { return fabs(a - b) / fabs(b); }

static aq_mesh3d *build(const aq_lfx *F, const aq_mesh2d *g, aq_stack **stp) {
  aq_stack *st = NULL;
  aq_mesh3d *m3 = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&F->m, g, &st, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  if (s != AQ_OK) return NULL;
  s = aq_extrude(g, st, &m3, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  if (stp) *stp = st; else aq_stack_destroy(st);
  return m3;
}

/* Sum of cell volumes of one material. */
static double material_volume(const aq_mesh3d *m3, int32_t mat) {
  double v = 0;
  for (int32_t c = 0; c < m3->ncells; c++)
    if (m3->material[c] == mat) v += aq_cell_volume(m3->types[c], m3->conn + m3->offsets[c], m3->xyz);
  return v;
}
/* ---- one extrusion: a hand-made stack over a hand-made 2D mesh ----------- */

typedef struct ext {
  aq_lfx F;
  aq_mesh2d *g;
  aq_stack *st;
  aq_mesh3d *m3;
} ext;

/* Extrude x->F over x->g (both set by the caller); 1 when it ran (a failure
 * is a failed check). */
static int ext_build(ext *x) {
  x->st = NULL;
  x->m3 = build(&x->F, x->g, &x->st);
  return x->m3 != NULL;
}

static void ext_free(ext *x) {
  aq_mesh3d_destroy(x->m3);
  aq_stack_destroy(x->st);
  aq_mesh2d_destroy(x->g);
  x->m3 = NULL;
  x->st = NULL;
  x->g = NULL;
}

/* ---- hexahedra: two constant layers (3 + 2 sublayers) over quads --------- */

static int hex_stack(ext *x) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 10, 0, 0), b = fx_plane(&x->F, "mid", 4, 0, 0);
  int c = fx_plane(&x->F, "base", -2, 0, 0);
  aq_lfx_layer(&x->F, "upper", a, b, 3, 5);
  aq_lfx_layer(&x->F, "lower", b, c, 2, 6);
  x->g = grid(6, 4, 600.0, 400.0, 0.4, 0);
  return ext_build(x);
}

static void quads_give_one_hexahedron_per_sublayer(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  int n2 = x->g->nnodes, ne = x->g->nelems;
  AQ_CHECK(m3->nnodes == 6 * n2 && m3->ncells == 5 * ne);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) == 5 * ne);
  AQ_CHECK(m3->nsplit_columns == 0 && m3->ndropped == 0);
}

static void nodes_are_numbered_level_by_level_above_their_2d_node(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  const aq_mesh2d *g = x->g;
  int n2 = g->nnodes;
  for (int k = 0; k < 6; k++)
    for (int i = 0; i < n2; i++) {
      int id = k * n2 + i;
      AQ_CHECK(m3->node2d[id] == i && m3->node_level[id] == k);
      AQ_CHECK(m3->xyz[3 * id] == g->xy[2 * i] && m3->xyz[3 * id + 1] == g->xy[2 * i + 1]);
      AQ_CHECK(m3->xyz[3 * id + 2] == x->st->z[k * n2 + i] && m3->elevation[id] == m3->xyz[3 * id + 2]);
    }
}

/* Cell s * ne + e is element e in sublayer s (from the top), its top face
 * first; material, layer, sublayer and domain come with it. */
static void cells_are_numbered_sublayer_by_sublayer_with_their_ids(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  const aq_mesh2d *g = x->g;
  int n2 = g->nnodes, ne = g->nelems;
  int sub_of[5] = {0, 1, 2, 0, 1};
  for (int s = 0; s < 5; s++)
    for (int e = 0; e < ne; e++) {
      int cc = s * ne + e;
      const int32_t *v = m3->conn + m3->offsets[cc];
      AQ_CHECK(m3->offsets[cc] == 8 * cc);
      for (int j = 0; j < 4; j++) {
        AQ_CHECK(v[j] == (s + 1) * n2 + g->conn[4 * e + j]);
        AQ_CHECK(v[j + 4] == s * n2 + g->conn[4 * e + j]);
      }
      AQ_CHECK(m3->material[cc] == (s < 3 ? 5 : 6) && m3->layer[cc] == (s < 3 ? 0 : 1));
      AQ_CHECK(m3->sublayer[cc] == sub_of[s] && m3->domain[cc] == g->elem_domain[e]);
    }
}

static void constant_layer_volumes_are_area_times_thickness(const ext *x) {
  double area = 600.0 * 400.0;
  double total = check_all(x->m3, x->g, &x->F.m);
  AQ_CHECK_MSG(rel(total, area * 12) < 1e-9, "total %.17g", total);
  AQ_CHECK(rel(material_volume(x->m3, 5), area * 6) < 1e-9);
  AQ_CHECK(rel(material_volume(x->m3, 6), area * 6) < 1e-9);
}

/* ---- mixed quads and triangles, tilted planes, large coordinates --------- */

static const double MIX_W = 90, MIX_H = 60, MIX_X0 = 500000, MIX_Y0 = 4000000;

static int mixed_planes(ext *x) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 20, 0.1, -0.05), b = fx_plane(&x->F, "mid", 5, 0, 0);
  int c = fx_plane(&x->F, "base", -5, 0.02, 0.03);
  aq_lfx_layer(&x->F, "upper", a, b, 2, 1);
  aq_lfx_layer(&x->F, "lower", b, c, 4, 2);
  x->g = grid(9, 6, MIX_W, MIX_H, 0.5, 3);
  for (int i = 0; i < x->g->nnodes; i++) { x->g->xy[2 * i] += MIX_X0; x->g->xy[2 * i + 1] += MIX_Y0; }
  /* keep the planes tame at these coordinates */
  x->F.param[0] = 20 - 0.1 * MIX_X0 + 0.05 * MIX_Y0;
  x->F.param[6] = -5 - 0.02 * MIX_X0 - 0.03 * MIX_Y0;
  return ext_build(x);
}

static void triangles_give_wedges_and_quads_give_hexahedra(const ext *x) {
  int nt = aq_mesh2d_count_tris(x->g, -1), nq = aq_mesh2d_count_quads(x->g, -1);
  AQ_CHECK(nt > 0 && nq > 0);
  AQ_CHECK(aq_mesh3d_count_type(x->m3, AQ_VTK_WEDGE) == 6 * nt);
  AQ_CHECK(aq_mesh3d_count_type(x->m3, AQ_VTK_HEXAHEDRON) == 6 * nq);
  AQ_CHECK(x->m3->nnodes == 7 * x->g->nnodes);
}

/* The parallel fill writes the same mesh, byte for byte, for any number
 * of threads (1, 2, 3 and more threads than sublayers). */
static int same_array(const void *a, const void *b, size_t n) { return n == 0 || memcmp(a, b, n) == 0; }

static void any_thread_count_gives_the_same_mesh(const ext *x) {
  aq_stack *st = NULL;
  aq_diag d;
  if (aq_stack_build(&x->F.m, x->g, &st, &d) != AQ_OK) { AQ_CHECK_MSG(0, "%s", d.msg); return; }
  const aq_mesh3d *a = x->m3;
  for (int nt = 1; nt <= 9; nt += 4) {
    aq_mesh3d *b = NULL;
    AQ_CHECK(aq_extrude_threads(x->g, st, nt, &b, &d) == AQ_OK);
    if (!b) continue;
    size_t nn = (size_t)a->nnodes, nc = (size_t)a->ncells;
    AQ_CHECK_MSG(b->nnodes == a->nnodes && b->ncells == a->ncells, "threads %d", nt);
    if (b->nnodes != a->nnodes || b->ncells != a->ncells) { aq_mesh3d_destroy(b); continue; }
    size_t nconn = (size_t)a->offsets[nc];
    AQ_CHECK_MSG(same_array(a->xyz, b->xyz, 3 * nn * sizeof(double)) &&
                     same_array(a->elevation, b->elevation, nn * sizeof(double)) &&
                     same_array(a->node2d, b->node2d, nn * sizeof(int32_t)) &&
                     same_array(a->node_level, b->node_level, nn * sizeof(int32_t)) &&
                     same_array(a->types, b->types, nc) &&
                     same_array(a->offsets, b->offsets, (nc + 1) * sizeof(int32_t)) &&
                     same_array(a->conn, b->conn, nconn * sizeof(int32_t)) &&
                     same_array(a->material, b->material, nc * sizeof(int32_t)) &&
                     same_array(a->layer, b->layer, nc * sizeof(int32_t)) &&
                     same_array(a->sublayer, b->sublayer, nc * sizeof(int32_t)) &&
                     same_array(a->domain, b->domain, nc * sizeof(int32_t)),
                 "threads %d: the mesh differs from the one-thread mesh", nt);
    aq_mesh3d_destroy(b);
  }
  aq_stack_destroy(st);
}

/* The integral of (top - base) over the rectangle, centroid (X0+W/2, Y0+H/2). */
static void tilted_plane_volumes_are_the_integral_between_the_planes(const ext *x) {
  double total = check_all(x->m3, x->g, &x->F.m);
  double cx = MIX_W / 2, cy = MIX_H / 2, area = MIX_W * MIX_H;
  double want = area * (25 + 0.08 * cx - 0.08 * cy);
  double up = area * (15 + 0.1 * cx - 0.05 * cy), lo = area * (10 - 0.02 * cx - 0.03 * cy);
  AQ_CHECK_MSG(rel(total, want) < 1e-9, "%.17g vs %.17g", total, want);
  AQ_CHECK(rel(material_volume(x->m3, 1), up) < 1e-9);
  AQ_CHECK(rel(material_volume(x->m3, 2), lo) < 1e-9);
}

/* ---- pinch-out: middle layer B thins to zero along an oblique line ------- */

/* Variant 0: quads, T = 0.3; 1: with triangles; 2: T = 0. */
static int pinch_out(ext *x, int variant) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 10, 0, 0), b = fx_plane(&x->F, "s1", 6, -0.4, -0.2);
  int c = fx_plane(&x->F, "s2", 3, 0, 0), e = fx_plane(&x->F, "base", 0, 0, 0);
  aq_lfx_layer(&x->F, "A", a, b, 2, 1);
  aq_lfx_layer(&x->F, "B", b, c, 3, 2);
  aq_lfx_layer(&x->F, "C", c, e, 2, 3);
  x->F.m.has_min_thickness = 1;
  x->F.m.min_thickness = variant == 2 ? 0.0 : 0.3;
  x->g = grid(12, 8, 12.0, 8.0, 0.4, variant == 1 ? 4 : 0);
  return ext_build(x);
}

static void a_pinched_layer_drops_cells_and_mixes_cell_types(const ext *x, int variant) {
  const aq_mesh3d *m3 = x->m3;
  AQ_CHECK(x->st->npinched > 0 && x->st->has_coincident);
  AQ_CHECK(m3->nnodes < 8 * x->g->nnodes && m3->ndropped > 0);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) > 0);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_WEDGE) > 0);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_PYRAMID) + aq_mesh3d_count_type(m3, AQ_VTK_TETRA) > 0);
  if (variant != 1) AQ_CHECK(m3->nsplit_columns > 0);
}

/* B has volume only where it did not pinch; A and C keep the rest. */
static void pinch_out_keeps_the_volume_between_top_and_base(const ext *x, int variant) {
  double total = check_all(x->m3, x->g, &x->F.m);
  AQ_CHECK_MSG(rel(total, 96.0 * 10) < 1e-9, "variant %d total %.17g", variant, total);
  double vb = material_volume(x->m3, 2), va = material_volume(x->m3, 1), vc = material_volume(x->m3, 3);
  AQ_CHECK(vb > 0 && vb < 96.0 * 3 && va > 0 && vc > 0);
  AQ_CHECK(rel(va + vb + vc, total) < 1e-12);
}

static void a_pinched_layer_has_no_cell_where_it_vanished(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  for (int32_t cc = 0; cc < m3->ncells; cc++) {
    if (m3->material[cc] != 2) continue;
    int any = 0;
    for (int32_t k = m3->offsets[cc]; k < m3->offsets[cc + 1]; k++) {
      const double *p = m3->xyz + 3 * m3->conn[k];
      any |= 3 - 0.4 * p[0] - 0.2 * p[1] > 0;
    }
    AQ_CHECK(any);
  }
}

/* Random tilted planes crossing each other in every way: every pattern of
 * collapsed edges shows up; the mesh must stay valid and conforming and
 * the total volume must be that between the (fixed) top and bottom. */
static void crossing_random_planes_give_valid_meshes_of_every_cell_type(void) {
  int seen[15] = {0};
  for (int trial = 0; trial < 40; trial++) {
    aq_lfx F;
    aq_lfx_init(&F);
    char *names[6] = {"s0", "s1", "s2", "s3", "s4", "s5"};
    int s[6];
    s[0] = fx_plane(&F, names[0], 12, 0.05, -0.03);
    for (int j = 1; j < 5; j++)
      s[j] = fx_plane(&F, names[j], 12 - 2.4 * j + 3 * (urand() - 0.5), 0.6 * (urand() - 0.5),
                      0.6 * (urand() - 0.5));
    s[5] = fx_plane(&F, names[5], -1, -0.02, 0.04);
    for (int l = 0; l < 5; l++) aq_lfx_layer(&F, names[l], s[l], s[l + 1], 1 + (l + trial) % 3, l + 1);
    F.m.has_min_thickness = 1;
    F.m.min_thickness = 0.6 * urand();
    aq_mesh2d *g = grid(8, 6, 16.0, 12.0, 0.5, trial % 2 ? 3 : 0);
    aq_mesh3d *m3 = build(&F, g, NULL);
    if (!m3) { aq_mesh2d_destroy(g); continue; }
    double total = check_all(m3, g, &F.m);
    double want = 16.0 * 12.0 * (13 + 0.07 * 8 - 0.07 * 6);
    AQ_CHECK_MSG(rel(total, want) < 1e-9, "trial %d: %.17g vs %.17g", trial, total, want);
    for (int t = 10; t <= 14; t++) seen[t] += aq_mesh3d_count_type(m3, t) > 0;
    aq_mesh3d_destroy(m3);
    aq_mesh2d_destroy(g);
  }
  AQ_CHECK(seen[AQ_VTK_HEXAHEDRON] && seen[AQ_VTK_WEDGE] && seen[AQ_VTK_PYRAMID] && seen[AQ_VTK_TETRA]);
}

/* ---- the checker, on one layer over a 3 x 3 grid with triangles ---------- */

static int one_layer(ext *x) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 1, 0, 0), b = fx_plane(&x->F, "base", 0, 0, 0);
  aq_lfx_layer(&x->F, "only", a, b, 2, 1);
  x->g = grid(3, 3, 3, 3, 0.3, 2);
  return ext_build(x);
}

static void the_checker_accepts_the_extruded_mesh(const ext *x) {
  aq_diag d;
  AQ_CHECK(aq_mesh3d_check(x->m3, x->g, &d) == AQ_OK);
}

/* Swapping two nodes of cell 0 inverts or twists it; swapped back, the
 * mesh passes again. */
static void the_checker_catches_an_inverted_cell(ext *x) {
  aq_diag d;
  int32_t *v = x->m3->conn + x->m3->offsets[0], t = v[1];
  v[1] = v[2];
  v[2] = t;
  AQ_CHECK(aq_mesh3d_check(x->m3, x->g, &d) == AQ_ERR_INTERNAL);
  v[2] = v[1];
  v[1] = t;
  AQ_CHECK(aq_mesh3d_check(x->m3, x->g, &d) == AQ_OK);
}

/* A bottom node of cell 0 moved one level down: its faces no longer match. */
static void the_checker_catches_a_broken_face(ext *x) {
  aq_diag d;
  aq_mesh3d *m3 = x->m3;
  int32_t first = m3->offsets[0], old = m3->conn[first];
  AQ_CHECK(m3->node_level[old] == 1);
  m3->conn[first] = old + x->g->nnodes;
  AQ_CHECK(aq_mesh3d_check(m3, x->g, &d) == AQ_ERR_INTERNAL);
  m3->conn[first] = old;
  AQ_CHECK(aq_mesh3d_check(m3, x->g, &d) == AQ_OK);
}

/* ---- TetGen's volume of each material region against the cell volumes --- */

static int tetgen_planes(ext *x) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 20, 0.1, -0.05), b = fx_plane(&x->F, "mid", 5, 0, 0);
  int c = fx_plane(&x->F, "base", -5, 0.02, 0.03);
  aq_lfx_layer(&x->F, "upper", a, b, 2, 1);
  aq_lfx_layer(&x->F, "lower", b, c, 2, 2);
  x->g = grid(6, 4, 60, 40, 0.4, 3);
  return ext_build(x);
}

/* 0 when built without TetGen (the checks are skipped). */
static int tetgen_agrees_with_the_cell_volumes_of_each_material(const ext *x) {
  aq_volume_check *vc = NULL;
  aq_diag d;
  aq_status s = aq_volume_check_run(x->m3, &vc, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_extrude: TetGen checks skipped (built without TetGen)\n");
    return 0;
  }
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  if (!vc) return 1;
  AQ_CHECK(vc->nmaterials == 2 && vc->material[0] == 1 && vc->material[1] == 2);
  for (int r = 0; r < 2; r++)
    AQ_CHECK_MSG(vc->rel_error[r] < 1e-9 && vc->tetgen_ntets[r] > 0 && vc->boundary_tris[r] > 0,
                 "material %d: %.3g", r, vc->rel_error[r]);
  AQ_CHECK(vc->total_rel_error < 1e-9 && vc->nonplanar_faces == 0);
  for (int r = 0; r < 2; r++) AQ_CHECK(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12);
  AQ_CHECK(rel(vc->total_mesh, 2400 * (25 + 0.08 * 30 - 0.08 * 20)) < 1e-9);
  aq_volume_check_destroy(vc);
  return 1;
}

/* The pinch-out model (T = 0.3, 2 + 2 + 1 sublayers, materials mat0 + 1..3)
 * over an 8 x 6 grid with triangles. */
static int pinch_out_small(ext *x, double base_slope_x, int mat0) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 10, 0, 0), b = fx_plane(&x->F, "s1", 6, -0.4, -0.2);
  int c = fx_plane(&x->F, "s2", 3, 0, 0), e = fx_plane(&x->F, "base", 0, base_slope_x, 0);
  aq_lfx_layer(&x->F, "A", a, b, 2, mat0 + 1);
  aq_lfx_layer(&x->F, "B", b, c, 2, mat0 + 2);
  aq_lfx_layer(&x->F, "C", c, e, 1, mat0 + 3);
  x->F.m.has_min_thickness = 1;
  x->F.m.min_thickness = 0.3;
  x->g = grid(8, 6, 12.0, 8.0, 0.3, 4);
  return ext_build(x);
}

/* Planar surfaces, clipped: faces may twist, and fans around the vertex
 * average keep the volumes exact. */
static void tetgen_agrees_on_twisted_pinch_out_faces(const ext *x) {
  aq_volume_check *vc = NULL;
  aq_diag d;
  aq_status s = aq_volume_check_run(x->m3, &vc, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  if (!vc) return;
  AQ_CHECK_MSG(vc->total_rel_error < 1e-6, "pinch total %.3g", vc->total_rel_error);
  AQ_CHECK(vc->nonplanar_faces > 0);
  for (int r = 0; r < vc->nmaterials; r++)
    AQ_CHECK_MSG(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12, "material %d: %.3g",
                 r, rel(vc->surface_volume[r], vc->mesh_volume[r]));
  for (int r = 0; r < vc->nmaterials; r++)
    AQ_CHECK_MSG(vc->rel_error[r] < 1e-6, "pinch material %d: %.3g", r, vc->rel_error[r]);
  aq_volume_check_destroy(vc);
}

/* ---- .vtu round trip -------------------------------------------------------- */

static void same_cell_arrays(const aq_vtk_read_grid *r, const aq_mesh3d *m3) {
  const char *names[4] = {"MaterialIDs", "LayerIDs", "SublayerIDs", "DomainIDs"};
  const int32_t *arrays[4] = {m3->material, m3->layer, m3->sublayer, m3->domain};
  for (int q = 0; q < 4; q++) {
    int id = aq_vtk_read_grid_find(r, names[q], 0);
    AQ_CHECK_MSG(id >= 0, "%s", names[q]);
    if (id < 0) continue;
    int same = 1;
    for (int32_t cc = 0; cc < m3->ncells; cc++) same &= r->array_data[id][cc] == arrays[q][cc];
    AQ_CHECK_MSG(same, "%s", names[q]);
  }
  int id = aq_vtk_read_grid_find(r, "Elevation", 1);
  AQ_CHECK(id >= 0);
  if (id >= 0) {
    int same = 1;
    for (int32_t i = 0; i < m3->nnodes; i++) same &= r->array_data[id][i] == m3->elevation[i];
    AQ_CHECK(same);
  }
}

/* Written (LZ4, zlib, uncompressed) and read back: counts, connectivity
 * and every array match. */
static void a_vtu_reads_back_identically_in_every_compression(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  char dir[] = "/tmp/aq_test_extrude_XXXXXX";
  if (!mkdtemp(dir)) return;
  aq_vtk_compress modes[3] = {AQ_VTK_LZ4, AQ_VTK_ZLIB, AQ_VTK_NONE};
  for (int k = 0; k < 3; k++) {
    char path[256];
    snprintf(path, sizeof path, "%s/m%d.vtu", dir, k);
    aq_diag d;
    aq_status s = aq_mesh3d_write_vtu(path, m3, NULL, NULL, modes[k], &d);
    if (s == AQ_ERR_UNAVAILABLE) {
      fprintf(stderr, "test_extrude: .vtu checks skipped (built without VTK)\n");
      break;
    }
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    aq_vtk_read_grid *r = NULL;
    s = aq_vtk_read(path, &r, &d);
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    if (!r) continue;
    AQ_CHECK(r->npoints == m3->nnodes && r->ncells == m3->ncells);
    if (r->npoints == m3->nnodes && r->ncells == m3->ncells) {
      AQ_CHECK(memcmp(r->xyz, m3->xyz, sizeof(double) * 3 * (size_t)m3->nnodes) == 0);
      AQ_CHECK(memcmp(r->types, m3->types, (size_t)m3->ncells) == 0);
      AQ_CHECK(memcmp(r->offsets, m3->offsets, sizeof(int32_t) * (size_t)(m3->ncells + 1)) == 0);
      AQ_CHECK(memcmp(r->conn, m3->conn, sizeof(int32_t) * (size_t)m3->offsets[m3->ncells]) == 0);
      same_cell_arrays(r, m3);
    }
    aq_vtk_read_grid_destroy(r);
    remove(path);
  }
  rmdir(dir);
}

/* ---- crossing surfaces -------------------------------------------------------- */

/* Without min-thickness they stop before extrusion, naming both surfaces. */
static void crossing_surfaces_without_min_thickness_are_refused(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "ground", 10, 0, 0), b = fx_plane(&F, "clay_top", 4, 1.0, 0);
  int c = fx_plane(&F, "bedrock", 0, 0, 0);
  aq_lfx_layer(&F, "sand", a, b, 1, 1);
  aq_lfx_layer(&F, "clay", b, c, 1, 2);
  aq_mesh2d *g = grid(4, 2, 8.0, 2.0, 0, 0);
  aq_stack *st = NULL;
  aq_diag d;
  AQ_CHECK(aq_stack_build(&F.m, g, &st, &d) == AQ_ERR_LAYERS && !st);
  AQ_CHECK(strstr(d.msg, "ground") && strstr(d.msg, "clay_top"));
  aq_mesh2d_destroy(g);
}

/* ---- zero thickness ---------------------------------------------------------- */

/* Layer Z has zero thickness everywhere; B's thickness 0.5 x reaches zero
 * on the boundary line x = 0.  Z needs min-thickness (0: nothing else
 * pinches): without it, aq_stack_build refuses such a layer (test_layers). */
static int zero_thickness(ext *x) {
  aq_lfx_init(&x->F);
  int a = fx_plane(&x->F, "top", 10, 0, 0), b = fx_plane(&x->F, "s1", 3, 0.5, 0);
  int c = fx_plane(&x->F, "s2", 3, 0, 0), c2 = fx_plane(&x->F, "s2b", 3, 0, 0);
  int e = fx_plane(&x->F, "base", 0, 0, 0);
  aq_lfx_layer(&x->F, "A", a, b, 2, 1);
  aq_lfx_layer(&x->F, "B", b, c, 2, 2);
  aq_lfx_layer(&x->F, "Z", c, c2, 3, 4);
  aq_lfx_layer(&x->F, "C", c2, e, 1, 3);
  x->F.m.has_min_thickness = 1;
  x->F.m.min_thickness = 0;
  x->g = grid(6, 4, 6.0, 4.0, 0.3, 0);
  return ext_build(x);
}

static void zero_thickness_keeps_the_volume_between_top_and_base(const ext *x) {
  AQ_CHECK(x->st->has_coincident && x->m3->nsplit_columns == 0);
  double total = check_all(x->m3, x->g, &x->F.m);
  AQ_CHECK_MSG(rel(total, 24.0 * 10) < 1e-9, "%.17g", total);
}

static void a_layer_of_zero_thickness_everywhere_vanishes(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  AQ_CHECK(material_volume(m3, 4) == 0.0);
  for (int32_t cc = 0; cc < m3->ncells; cc++) AQ_CHECK(m3->material[cc] != 4);
  AQ_CHECK(m3->ndropped == 3 * x->g->nelems);
}

/* B's wedges sit in the column next to x = 0: 4 elements x 2 sublayers. */
static void a_layer_thinning_to_zero_on_the_boundary_gives_wedges_there(const ext *x) {
  const aq_mesh3d *m3 = x->m3;
  AQ_CHECK(rel(material_volume(m3, 2), 0.5 * 3.0 * 24.0) < 1e-9);
  int wedges = 0;
  for (int32_t cc = 0; cc < m3->ncells; cc++) wedges += m3->material[cc] == 2 && m3->types[cc] == AQ_VTK_WEDGE;
  AQ_CHECK(wedges == 8);
}

/* ---- a raster top surface ------------------------------------------------- */

/* A bumpy 14 x 10 .asc at `path`; 0 when it cannot be written. */
static int write_bumpy_dem(const char *path) {
  FILE *f = fopen(path, "w");
  if (!f) return 0;
  fprintf(f, "ncols 14\nnrows 10\nxllcorner -1\nyllcorner -1\ncellsize 1\n");
  for (int r = 0; r < 10; r++)
    for (int c = 0; c < 14; c++)
      fprintf(f, "%.12g%s", 10 + 0.8 * sin(0.9 * c) * cos(0.7 * r), c == 13 ? "\n" : " ");
  fclose(f);
  return 1;
}

static void raster_volumes_match_tetgen(const aq_mesh3d *m3) {
  aq_volume_check *vc = NULL;
  aq_diag d;
  aq_status s = aq_volume_check_run(m3, &vc, &d);
  AQ_CHECK_MSG(s == AQ_OK || s == AQ_ERR_UNAVAILABLE, "%s", d.msg);
  if (!vc) return;
  AQ_CHECK(vc->nonplanar_faces > 0);
  for (int r = 0; r < vc->nmaterials; r++) {
    AQ_CHECK_MSG(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12, "material %d", r);
    AQ_CHECK_MSG(vc->rel_error[r] < 1e-6, "raster material %d: %.3g", r, vc->rel_error[r]);
  }
  aq_volume_check_destroy(vc);
}

/* The extrusion stays valid, the region surfaces bound the cell volumes
 * exactly, and TetGen agrees within the raster bound of the CLI (1e-6). */
static void a_raster_top_surface_extrudes_to_exact_volumes(void) {
  char dir[] = "/tmp/aq_test_extrude_r_XXXXXX";
  if (!mkdtemp(dir)) return;
  char path[256];
  snprintf(path, sizeof path, "%s/dem.asc", dir);
  if (!write_bumpy_dem(path)) { rmdir(dir); return; }
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "dem", 0, 0, 0);
  F.kind[a] = AQ_SURF_RASTER;
  F.spath[a] = path;
  int b = fx_plane(&F, "mid", 6, 0.5, 0), c = fx_plane(&F, "base", 0, 0, 0);
  aq_lfx_layer(&F, "upper", a, b, 2, 1);
  aq_lfx_layer(&F, "lower", b, c, 2, 2);
  F.m.has_min_thickness = 1;
  F.m.min_thickness = 0.2;
  aq_mesh2d *g = grid(10, 6, 10.0, 6.0, 0.4, 3);
  aq_stack *st = NULL;
  aq_diag d;
  aq_status s = aq_stack_build(&F.m, g, &st, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_extrude: raster checks skipped (built without GDAL)\n");
  } else {
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    aq_mesh3d *m3 = NULL;
    if (st) AQ_CHECK(aq_extrude(g, st, &m3, &d) == AQ_OK);
    if (m3) {
      AQ_CHECK(st->any_raster && st->npinched > 0);
      double total = check_all(m3, g, &F.m);
      AQ_CHECK(total > 0);
      raster_volumes_match_tetgen(m3);
      aq_mesh3d_destroy(m3);
    }
  }
  aq_stack_destroy(st);
  aq_mesh2d_destroy(g);
  remove(path);
  rmdir(dir);
}

/* The fixtures are built in this order: grid() draws from one random
 * sequence, so the order fixes every mesh. */
int main(void) {
  ext x;
  if (hex_stack(&x)) {
    quads_give_one_hexahedron_per_sublayer(&x);
    nodes_are_numbered_level_by_level_above_their_2d_node(&x);
    cells_are_numbered_sublayer_by_sublayer_with_their_ids(&x);
    constant_layer_volumes_are_area_times_thickness(&x);
  }
  ext_free(&x);
  if (mixed_planes(&x)) {
    triangles_give_wedges_and_quads_give_hexahedra(&x);
    tilted_plane_volumes_are_the_integral_between_the_planes(&x);
    any_thread_count_gives_the_same_mesh(&x);
  }
  ext_free(&x);
  for (int variant = 0; variant < 3; variant++) {
    if (pinch_out(&x, variant)) {
      a_pinched_layer_drops_cells_and_mixes_cell_types(&x, variant);
      pinch_out_keeps_the_volume_between_top_and_base(&x, variant);
      a_pinched_layer_has_no_cell_where_it_vanished(&x);
    }
    ext_free(&x);
  }
  crossing_random_planes_give_valid_meshes_of_every_cell_type();
  if (one_layer(&x)) {
    the_checker_accepts_the_extruded_mesh(&x);
    the_checker_catches_an_inverted_cell(&x);
    the_checker_catches_a_broken_face(&x);
  }
  ext_free(&x);
  if (tetgen_planes(&x) && tetgen_agrees_with_the_cell_volumes_of_each_material(&x)) {
    ext p;
    if (pinch_out_small(&p, 0, 0)) tetgen_agrees_on_twisted_pinch_out_faces(&p);
    ext_free(&p);
  }
  ext_free(&x);
  if (pinch_out_small(&x, 0.01, 10)) a_vtu_reads_back_identically_in_every_compression(&x);
  ext_free(&x);
  crossing_surfaces_without_min_thickness_are_refused();
  if (zero_thickness(&x)) {
    zero_thickness_keeps_the_volume_between_top_and_base(&x);
    a_layer_of_zero_thickness_everywhere_vanishes(&x);
    a_layer_thinning_to_zero_on_the_boundary_gives_wedges_there(&x);
  }
  ext_free(&x);
  a_raster_top_surface_extrudes_to_exact_volumes();
  printf("test_extrude: volume oracle worst relative error %.2e, %lld split columns seen\n",
         oracle_worst, (long long)oracle_split);
  return aq_test_result("test_extrude");
}
