/* test_extrude.c -- extrusion to 3D, pinch-out, exact volumes, the TetGen
 * comparison and .vtu round trips (extrude/aq_extrude.h), on hand-made
 * models and 2D meshes (independent of the 2D pipeline). */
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

/* ---- tests ------------------------------------------------------------------ */

/* Hexahedra: counts, numbering, cell data, closed-form volumes. */
static void test_hex_stack(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 10, 0, 0), b = fx_plane(&F, "mid", 4, 0, 0);
  int c = fx_plane(&F, "base", -2, 0, 0);
  aq_lfx_layer(&F, "upper", a, b, 3, 5);
  aq_lfx_layer(&F, "lower", b, c, 2, 6);
  aq_mesh2d *g = grid(6, 4, 600.0, 400.0, 0.4, 0);
  aq_stack *st = NULL;
  aq_mesh3d *m3 = build(&F, g, &st);
  if (!m3) { aq_mesh2d_destroy(g); return; }
  int n2 = g->nnodes, ne = g->nelems;
  AQ_CHECK(m3->nnodes == 6 * n2 && m3->ncells == 5 * ne);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) == 5 * ne);
  AQ_CHECK(m3->nsplit_columns == 0 && m3->ndropped == 0);
  for (int k = 0; k < 6; k++)
    for (int i = 0; i < n2; i++) {
      int id = k * n2 + i;
      AQ_CHECK(m3->node2d[id] == i && m3->node_level[id] == k);
      AQ_CHECK(m3->xyz[3 * id] == g->xy[2 * i] && m3->xyz[3 * id + 1] == g->xy[2 * i + 1]);
      AQ_CHECK(m3->xyz[3 * id + 2] == st->z[k * n2 + i] && m3->elevation[id] == m3->xyz[3 * id + 2]);
    }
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
  double area = 600.0 * 400.0;
  double total = check_all(m3, g, &F.m);
  AQ_CHECK_MSG(rel(total, area * 12) < 1e-9, "total %.17g", total);
  AQ_CHECK(rel(material_volume(m3, 5), area * 6) < 1e-9);
  AQ_CHECK(rel(material_volume(m3, 6), area * 6) < 1e-9);
  aq_mesh3d_destroy(m3);
  aq_stack_destroy(st);
  aq_mesh2d_destroy(g);
}

/* Mixed quads and triangles, tilted planes, large coordinates. */
static void test_mixed_planes(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 20, 0.1, -0.05), b = fx_plane(&F, "mid", 5, 0, 0);
  int c = fx_plane(&F, "base", -5, 0.02, 0.03);
  aq_lfx_layer(&F, "upper", a, b, 2, 1);
  aq_lfx_layer(&F, "lower", b, c, 4, 2);
  double W = 90, H = 60, X0 = 500000, Y0 = 4000000;
  aq_mesh2d *g = grid(9, 6, W, H, 0.5, 3);
  for (int i = 0; i < g->nnodes; i++) { g->xy[2 * i] += X0; g->xy[2 * i + 1] += Y0; }
  /* keep the planes tame at these coordinates */
  F.param[0] = 20 - 0.1 * X0 + 0.05 * Y0;
  F.param[6] = -5 - 0.02 * X0 - 0.03 * Y0;
  aq_mesh3d *m3 = build(&F, g, NULL);
  if (!m3) { aq_mesh2d_destroy(g); return; }
  int nt = aq_mesh2d_count_tris(g, -1), nq = aq_mesh2d_count_quads(g, -1);
  AQ_CHECK(nt > 0 && nq > 0);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_WEDGE) == 6 * nt);
  AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) == 6 * nq);
  AQ_CHECK(m3->nnodes == 7 * g->nnodes);
  double total = check_all(m3, g, &F.m);
  /* integral of (top - base) over the rectangle, centroid (X0+W/2, Y0+H/2) */
  double cx = W / 2, cy = H / 2, area = W * H;
  double want = area * (25 + 0.08 * cx - 0.08 * cy);
  double up = area * (15 + 0.1 * cx - 0.05 * cy), lo = area * (10 - 0.02 * cx - 0.03 * cy);
  AQ_CHECK_MSG(rel(total, want) < 1e-9, "%.17g vs %.17g", total, want);
  AQ_CHECK(rel(material_volume(m3, 1), up) < 1e-9);
  AQ_CHECK(rel(material_volume(m3, 2), lo) < 1e-9);
  aq_mesh3d_destroy(m3);
  aq_mesh2d_destroy(g);
}

/* A middle layer that thins to zero along an oblique line and vanishes
 * beyond it; also with triangles, and with T = 0. */
static void test_pinch_out(void) {
  for (int variant = 0; variant < 3; variant++) {
    aq_lfx F;
    aq_lfx_init(&F);
    int a = fx_plane(&F, "top", 10, 0, 0), b = fx_plane(&F, "s1", 6, -0.4, -0.2);
    int c = fx_plane(&F, "s2", 3, 0, 0), e = fx_plane(&F, "base", 0, 0, 0);
    aq_lfx_layer(&F, "A", a, b, 2, 1);
    aq_lfx_layer(&F, "B", b, c, 3, 2);
    aq_lfx_layer(&F, "C", c, e, 2, 3);
    F.m.has_min_thickness = 1;
    F.m.min_thickness = variant == 2 ? 0.0 : 0.3;
    aq_mesh2d *g = grid(12, 8, 12.0, 8.0, 0.4, variant == 1 ? 4 : 0);
    aq_stack *st = NULL;
    aq_mesh3d *m3 = build(&F, g, &st);
    if (!m3) { aq_mesh2d_destroy(g); continue; }
    AQ_CHECK(st->npinched > 0 && st->has_coincident);
    AQ_CHECK(m3->nnodes < 8 * g->nnodes && m3->ndropped > 0);
    AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) > 0);
    AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_WEDGE) > 0);
    AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_PYRAMID) + aq_mesh3d_count_type(m3, AQ_VTK_TETRA) > 0);
    if (variant != 1) AQ_CHECK(m3->nsplit_columns > 0);
    double total = check_all(m3, g, &F.m);
    AQ_CHECK_MSG(rel(total, 96.0 * 10) < 1e-9, "variant %d total %.17g", variant, total);
    /* layer B has volume only where it did not pinch; A and C keep the rest */
    double vb = material_volume(m3, 2), va = material_volume(m3, 1), vc = material_volume(m3, 3);
    AQ_CHECK(vb > 0 && vb < 96.0 * 3 && va > 0 && vc > 0);
    AQ_CHECK(rel(va + vb + vc, total) < 1e-12);
    /* no cell of B where B pinched at all its nodes */
    for (int32_t cc = 0; cc < m3->ncells; cc++) {
      if (m3->material[cc] != 2) continue;
      int any = 0;
      for (int32_t k = m3->offsets[cc]; k < m3->offsets[cc + 1]; k++) {
        const double *p = m3->xyz + 3 * m3->conn[k];
        any |= 3 - 0.4 * p[0] - 0.2 * p[1] > 0;
      }
      AQ_CHECK(any);
    }
    aq_mesh3d_destroy(m3);
    aq_stack_destroy(st);
    aq_mesh2d_destroy(g);
  }
}

/* Random tilted planes crossing each other in every way: every pattern of
 * collapsed edges shows up; the mesh must stay valid and conforming and
 * the total volume must be that between the (fixed) top and bottom. */
static void test_pinch_random(void) {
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

/* The checker must catch an inverted cell and a broken face. */
static void test_checker_fails(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 1, 0, 0), b = fx_plane(&F, "base", 0, 0, 0);
  aq_lfx_layer(&F, "only", a, b, 2, 1);
  aq_mesh2d *g = grid(3, 3, 3, 3, 0.3, 2);
  aq_mesh3d *m3 = build(&F, g, NULL);
  if (!m3) { aq_mesh2d_destroy(g); return; }
  aq_diag d;
  AQ_CHECK(aq_mesh3d_check(m3, g, &d) == AQ_OK);
  int32_t *v = m3->conn + m3->offsets[0], t = v[1];
  v[1] = v[2]; /* swap two nodes: inverted or twisted cell */
  v[2] = t;
  AQ_CHECK(aq_mesh3d_check(m3, g, &d) == AQ_ERR_INTERNAL);
  v[2] = v[1];
  v[1] = t;
  AQ_CHECK(aq_mesh3d_check(m3, g, &d) == AQ_OK);
  /* move a bottom node of cell 0 one level down: its faces no longer match */
  int32_t first = m3->offsets[0], old = m3->conn[first];
  AQ_CHECK(m3->node_level[old] == 1);
  m3->conn[first] = old + g->nnodes;
  AQ_CHECK(aq_mesh3d_check(m3, g, &d) == AQ_ERR_INTERNAL);
  m3->conn[first] = old;
  AQ_CHECK(aq_mesh3d_check(m3, g, &d) == AQ_OK);
  aq_mesh3d_destroy(m3);
  aq_mesh2d_destroy(g);
}

/* TetGen's volume of each material region against the cell volumes. */
static void test_tetgen(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 20, 0.1, -0.05), b = fx_plane(&F, "mid", 5, 0, 0);
  int c = fx_plane(&F, "base", -5, 0.02, 0.03);
  aq_lfx_layer(&F, "upper", a, b, 2, 1);
  aq_lfx_layer(&F, "lower", b, c, 2, 2);
  aq_mesh2d *g = grid(6, 4, 60, 40, 0.4, 3);
  aq_mesh3d *m3 = build(&F, g, NULL);
  if (!m3) { aq_mesh2d_destroy(g); return; }
  aq_volume_check *vc = NULL;
  aq_diag d;
  aq_status s = aq_volume_check_run(m3, &vc, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    fprintf(stderr, "test_extrude: TetGen checks skipped (built without TetGen)\n");
  } else {
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    if (vc) {
      AQ_CHECK(vc->nmaterials == 2 && vc->material[0] == 1 && vc->material[1] == 2);
      for (int r = 0; r < 2; r++)
        AQ_CHECK_MSG(vc->rel_error[r] < 1e-9 && vc->tetgen_ntets[r] > 0 && vc->boundary_tris[r] > 0,
                     "material %d: %.3g", r, vc->rel_error[r]);
      AQ_CHECK(vc->total_rel_error < 1e-9 && vc->nonplanar_faces == 0);
      for (int r = 0; r < 2; r++) AQ_CHECK(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12);
      AQ_CHECK(rel(vc->total_mesh, 2400 * (25 + 0.08 * 30 - 0.08 * 20)) < 1e-9);
      aq_volume_check_destroy(vc);
    }
    /* the pinch-out model: planar surfaces, clipped (faces may twist) */
    aq_lfx P;
    aq_lfx_init(&P);
    int pa = fx_plane(&P, "top", 10, 0, 0), pb = fx_plane(&P, "s1", 6, -0.4, -0.2);
    int pc = fx_plane(&P, "s2", 3, 0, 0), pe = fx_plane(&P, "base", 0, 0, 0);
    aq_lfx_layer(&P, "A", pa, pb, 2, 1);
    aq_lfx_layer(&P, "B", pb, pc, 2, 2);
    aq_lfx_layer(&P, "C", pc, pe, 1, 3);
    P.m.has_min_thickness = 1;
    P.m.min_thickness = 0.3;
    aq_mesh2d *h = grid(8, 6, 12.0, 8.0, 0.3, 4);
    aq_mesh3d *p3 = build(&P, h, NULL);
    if (p3) {
      s = aq_volume_check_run(p3, &vc, &d);
      AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
      if (vc) {
        AQ_CHECK_MSG(vc->total_rel_error < 1e-6, "pinch total %.3g", vc->total_rel_error);
        AQ_CHECK(vc->nonplanar_faces > 0);
        /* twisted faces: fans around the vertex average keep volumes exact */
        for (int r = 0; r < vc->nmaterials; r++)
          AQ_CHECK_MSG(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12, "material %d: %.3g",
                       r, rel(vc->surface_volume[r], vc->mesh_volume[r]));
        for (int r = 0; r < vc->nmaterials; r++)
          AQ_CHECK_MSG(vc->rel_error[r] < 1e-6, "pinch material %d: %.3g", r, vc->rel_error[r]);
        aq_volume_check_destroy(vc);
      }
      aq_mesh3d_destroy(p3);
    }
    aq_mesh2d_destroy(h);
  }
  aq_mesh3d_destroy(m3);
  aq_mesh2d_destroy(g);
}

/* Write and read back: counts, connectivity and every array must match. */
static void test_vtu_roundtrip(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 10, 0, 0), b = fx_plane(&F, "s1", 6, -0.4, -0.2);
  int c = fx_plane(&F, "s2", 3, 0, 0), e = fx_plane(&F, "base", 0, 0.01, 0);
  aq_lfx_layer(&F, "A", a, b, 2, 11);
  aq_lfx_layer(&F, "B", b, c, 2, 12);
  aq_lfx_layer(&F, "C", c, e, 1, 13);
  F.m.has_min_thickness = 1;
  F.m.min_thickness = 0.3;
  aq_mesh2d *g = grid(8, 6, 12.0, 8.0, 0.3, 4);
  aq_mesh3d *m3 = build(&F, g, NULL);
  char dir[] = "/tmp/aq_test_extrude_XXXXXX";
  if (!m3 || !mkdtemp(dir)) { aq_mesh3d_destroy(m3); aq_mesh2d_destroy(g); return; }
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
    aq_vtk_read_grid_destroy(r);
    remove(path);
  }
  rmdir(dir);
  aq_mesh3d_destroy(m3);
  aq_mesh2d_destroy(g);
}

/* Without min-thickness: a layer of zero thickness everywhere vanishes,
 * and a layer whose thickness reaches zero on the boundary line x = 0
 * gives wedges on their side there. */
static void test_zero_thickness(void) {
  aq_lfx F;
  aq_lfx_init(&F);
  int a = fx_plane(&F, "top", 10, 0, 0), b = fx_plane(&F, "s1", 3, 0.5, 0);
  int c = fx_plane(&F, "s2", 3, 0, 0), c2 = fx_plane(&F, "s2b", 3, 0, 0);
  int e = fx_plane(&F, "base", 0, 0, 0);
  aq_lfx_layer(&F, "A", a, b, 2, 1);
  aq_lfx_layer(&F, "B", b, c, 2, 2);  /* thickness 0.5 x, zero at x = 0 */
  aq_lfx_layer(&F, "Z", c, c2, 3, 4); /* zero thickness everywhere */
  aq_lfx_layer(&F, "C", c2, e, 1, 3);
  aq_mesh2d *g = grid(6, 4, 6.0, 4.0, 0.3, 0);
  aq_stack *st = NULL;
  aq_mesh3d *m3 = build(&F, g, &st);
  if (!m3) { aq_mesh2d_destroy(g); return; }
  AQ_CHECK(st->has_coincident && m3->nsplit_columns == 0);
  double total = check_all(m3, g, &F.m);
  AQ_CHECK_MSG(rel(total, 24.0 * 10) < 1e-9, "%.17g", total);
  AQ_CHECK(material_volume(m3, 4) == 0.0);
  for (int32_t cc = 0; cc < m3->ncells; cc++) AQ_CHECK(m3->material[cc] != 4);
  AQ_CHECK(rel(material_volume(m3, 2), 0.5 * 3.0 * 24.0) < 1e-9);
  /* B's wedges sit in the column next to x = 0: 4 elements x 2 sublayers */
  int wedges = 0;
  for (int32_t cc = 0; cc < m3->ncells; cc++) wedges += m3->material[cc] == 2 && m3->types[cc] == AQ_VTK_WEDGE;
  AQ_CHECK(wedges == 8);
  AQ_CHECK(m3->ndropped == 3 * g->nelems);
  aq_mesh3d_destroy(m3);
  aq_stack_destroy(st);
  aq_mesh2d_destroy(g);
}

/* A raster top surface (a bumpy .asc written here): the extrusion stays
 * valid, the region surfaces bound the cell volumes exactly, and TetGen
 * agrees within the raster bound of the CLI (1e-6). */
static void test_raster_extrusion(void) {
  char dir[] = "/tmp/aq_test_extrude_r_XXXXXX";
  if (!mkdtemp(dir)) return;
  char path[256];
  snprintf(path, sizeof path, "%s/dem.asc", dir);
  FILE *f = fopen(path, "w");
  if (!f) { rmdir(dir); return; }
  fprintf(f, "ncols 14\nnrows 10\nxllcorner -1\nyllcorner -1\ncellsize 1\n");
  for (int r = 0; r < 10; r++)
    for (int c = 0; c < 14; c++)
      fprintf(f, "%.12g%s", 10 + 0.8 * sin(0.9 * c) * cos(0.7 * r), c == 13 ? "\n" : " ");
  fclose(f);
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
      aq_volume_check *vc = NULL;
      s = aq_volume_check_run(m3, &vc, &d);
      AQ_CHECK_MSG(s == AQ_OK || s == AQ_ERR_UNAVAILABLE, "%s", d.msg);
      if (vc) {
        AQ_CHECK(vc->nonplanar_faces > 0);
        for (int r = 0; r < vc->nmaterials; r++) {
          AQ_CHECK_MSG(rel(vc->surface_volume[r], vc->mesh_volume[r]) < 1e-12, "material %d", r);
          AQ_CHECK_MSG(vc->rel_error[r] < 1e-6, "raster material %d: %.3g", r, vc->rel_error[r]);
        }
        aq_volume_check_destroy(vc);
      }
      aq_mesh3d_destroy(m3);
    }
  }
  aq_stack_destroy(st);
  aq_mesh2d_destroy(g);
  remove(path);
  rmdir(dir);
}

/* Crossing surfaces without min-thickness stop before extrusion. */
static void test_crossing(void) {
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

int main(void) {
  test_hex_stack();
  test_mixed_planes();
  test_pinch_out();
  test_pinch_random();
  test_checker_fails();
  test_tetgen();
  test_vtu_roundtrip();
  test_crossing();
  test_zero_thickness();
  test_raster_extrusion();
  printf("test_extrude: volume oracle worst relative error %.2e, %lld split columns seen\n",
         oracle_worst, (long long)oracle_split);
  return aq_test_result("test_extrude");
}
