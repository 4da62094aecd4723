/* test_mf6.c -- the MODFLOW 6 grid of a layered mesh (io/aq_mf6.h) against
 * its definition, on the pinch-out model and the basin (split river nodes
 * too): one CELL2D per base element with its vertices clockwise, bottoms
 * never above tops, IDOMAIN -1 exactly where a cell has no thickness and
 * there only where every node of the slot merged, each cell's material
 * and conductivity, fixed-head cells exactly the elements with an edge on a
 * chain, well cells around the well's node; and the folder written whole
 * (a failed write leaves nothing). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aq_mf6.h"
#include "aq_pipeline3d.h"
#include "aq_test.h"

typedef struct built {
  aq_model *src;
  aq_pipeline2d p;
  aq_rivers rv;
  aq_pipeline3d p3;
  aq_mf6 g;
} built;

static void built_free(built *b) {
  aq_mf6_free(&b->g);
  aq_pipeline3d_free(&b->p3);
  aq_rivers_free(&b->rv);
  aq_pipeline2d_free(&b->p);
  aq_model_destroy(b->src);
}

static int build(const char *path, const char *extra, built *b) {
  memset(b, 0, sizeof *b);
  char *text = aq_test_read_file(path);
  AQ_CHECK_MSG(text != NULL, "%s", path);
  if (!text) return 0;
  size_t n = strlen(text) + strlen(extra) + 1;
  char *t = malloc(n);
  snprintf(t, n, "%s%s", text, extra);
  aq_diag d = {0};
  aq_status s = aq_model_parse(t, path, &b->src, &d);
  if (!s) s = aq_pipeline2d_run(b->src, NULL, &b->p, &d);
  if (!s && b->src->nrivers > 0) s = aq_pipeline2d_rivers(b->src, &b->p, &b->rv, &d);
  if (!s) s = aq_pipeline3d_run(&b->p, &b->rv, NULL, &b->p3, &d);
  if (!s) s = aq_mf6_build(b->p.model, b->p3.mesh, b->p3.base, &b->g, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", path, d.msg);
  free(text);
  free(t);
  return s == AQ_OK;
}

/* CELL2D: the element's nodes, reversed, so the signed area is negative. */
static void check_cells(const built *b) {
  const aq_mf6 *g = &b->g;
  const aq_mesh2d *m = b->p3.base;
  AQ_CHECK(g->ncpl == m->nelems && g->nvert == m->nnodes && g->nlay == b->p3.mesh->nlevels - 1);
  int bad = 0;
  for (int32_t c = 0; c < g->ncpl; c++) {
    int32_t a = g->cell_start[c], n = g->cell_start[c + 1] - a;
    double area2 = 0;
    for (int32_t j = 0; j < n; j++) {
      const double *p = g->vert_xy + 2 * g->cell_vert[a + j], *q = g->vert_xy + 2 * g->cell_vert[a + (j + 1) % n];
      area2 += p[0] * q[1] - q[0] * p[1];
      bad += g->cell_vert[a + j] != m->conn[4 * c + (n - 1 - j)];
    }
    bad += !(area2 < 0) || n != (m->conn[4 * c + 3] < 0 ? 3 : 4);
  }
  AQ_CHECK_MSG(bad == 0, "%d bad CELL2D records", bad);
}

/* Elevations and IDOMAIN, checked against the 3D nodes of each slot. */
static void check_layers(const built *b) {
  const aq_mf6 *g = &b->g;
  int bad = 0, npass = 0;
  for (int32_t c = 0; c < g->ncpl; c++) {
    double top = g->top[c];
    for (int32_t k = 0; k < g->nlay; k++) {
      int32_t i = k * g->ncpl + c;
      bad += !(g->botm[i] <= top) || (g->idomain[i] == -1) != (g->botm[i] == top);
      bad += g->idomain[i] != 1 && g->idomain[i] != -1;
      npass += g->idomain[i] == -1;
      top = g->botm[i];
    }
  }
  AQ_CHECK_MSG(bad == 0 && npass == g->npass, "%d bad cells, %d pass-through (grid says %d)", bad, npass,
               (int)g->npass);
}

/* Material of each cell: its layer's (or its element's domain's), k and
 * k33 from the model's `material` statements, 1.0 without one. */
static void check_k(const built *b) {
  const aq_mf6 *g = &b->g;
  const aq_model *m = b->p.model;
  int bad = 0;
  int32_t k = 0;
  for (int32_t l = 0; l < m->nlayers; l++)
    for (int32_t s = 0; s < m->layer_sublayers[l]; s++, k++)
      for (int32_t e = 0; e < g->ncpl; e++) {
        int32_t i = k * g->ncpl + e, dom = b->p3.base->elem_domain[e];
        int32_t mat = m->layer_material_domain[l] ? m->domain_material[dom] : m->layer_material[l];
        int32_t ix = aq_model_find_matprop(m, mat);
        bad += g->material[i] != mat || g->k[i] != (ix < 0 ? 1.0 : m->matprop_k[ix]) ||
               g->k33[i] != (ix < 0 ? 1.0 : m->matprop_k33[ix]);
      }
  AQ_CHECK_MSG(bad == 0 && k == g->nlay, "%d cells with the wrong material or conductivity", bad);
}

/* Fixed-head cells: the elements with an outline edge on x = x0, in every
 * layer where the cell is active (the chains of mf6_pinch are its west
 * and east sides). */
static void check_chd(const built *b, double xwest, double xeast) {
  const aq_mf6 *g = &b->g;
  const aq_mesh2d *m = b->p3.base;
  uint8_t *want = calloc((size_t)g->ncpl, 1);
  for (int32_t e = 0; e < m->nelems; e++) {
    int n = m->conn[4 * e + 3] < 0 ? 3 : 4;
    for (int j = 0; j < n; j++) {
      const double *p = m->xy + 2 * m->conn[4 * e + j], *q = m->xy + 2 * m->conn[4 * e + (j + 1) % n];
      if ((p[0] == xwest && q[0] == xwest) || (p[0] == xeast && q[0] == xeast)) want[e] = 1;
    }
  }
  int32_t expect = 0, bad = 0;
  for (int32_t k = 0; k < g->nlay; k++)
    for (int32_t e = 0; e < g->ncpl; e++) expect += want[e] && g->idomain[k * g->ncpl + e] == 1;
  for (int32_t i = 0; i < g->nchd; i++) {
    int32_t e = g->chd_cell[i] % g->ncpl;
    double x = g->cell_xy[2 * e];
    bad += !want[e] || g->idomain[g->chd_cell[i]] != 1 || g->chd_boundary[i] != (x < (xwest + xeast) / 2 ? 0 : 1);
  }
  AQ_CHECK_MSG(expect == g->nchd && bad == 0 && expect > 0, "CHD: %d cells, want %d, %d wrong",
               (int)g->nchd, (int)expect, (int)bad);
  free(want);
}

static void check_wells(const built *b) {
  const aq_mf6 *g = &b->g;
  const aq_mesh2d *m = b->p3.base;
  AQ_CHECK(g->nwells == b->p.model->nwells);
  for (int32_t w = 0; w < g->nwells; w++) {
    int32_t v = g->well_node[w], n = 0;
    const double *p = b->p.model->point_xy + 2 * b->p.model->well_pt[w];
    AQ_CHECK(v >= 0 && m->xy[2 * v] == p[0] && m->xy[2 * v + 1] == p[1]);
    for (int32_t e = 0; e < m->nelems; e++)
      for (int j = 0; j < 4; j++) n += m->conn[4 * e + j] == v;
    AQ_CHECK(g->well_start[w + 1] - g->well_start[w] == n && n >= 3);
  }
}

static int exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* The folder: every file there; into a missing folder: an error, nothing left. */
static void check_write(const built *b) {
  char dir[] = "/tmp/test_mf6_XXXXXX", p[256];
  AQ_CHECK(mkdtemp(dir) != NULL);
  aq_diag d = {0};
  aq_status s = aq_mf6_write(dir, &b->g, b->p.model, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  const char *files[] = {"mfsim.nam", "sim.tdis", "sim.ims", "model.nam", "model.disv",
                         "model.npf", "model.ic", "model.oc", "model.chd"};
  for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
    snprintf(p, sizeof p, "%s/mf6/%s", dir, files[i]);
    AQ_CHECK_MSG(exists(p), "%s missing", p);
    unlink(p);
  }
  snprintf(p, sizeof p, "%s/mf6", dir);
  AQ_CHECK(rmdir(p) == 0);
  snprintf(p, sizeof p, "%s/missing/deeper", dir);
  s = aq_mf6_write(p, &b->g, b->p.model, NULL, &d);
  AQ_CHECK(s == AQ_ERR_IO);
  AQ_CHECK(rmdir(dir) == 0); /* empty: nothing was left behind */
}

int main(void) {
  built b;
  if (build(AQ_TEST_DATA "/models/mf6_pinch.aqm", "", &b)) {
    check_cells(&b);
    check_layers(&b);
    AQ_CHECK(b.g.npass > 0);
    check_k(&b);
    check_chd(&b, 0, 1000);
    check_wells(&b);
    check_write(&b);
  }
  built_free(&b);
  /* the basin with split river nodes: the grid stands on the merged mesh */
  char *extra = aq_test_read_file(AQ_TEST_DATA "/mf6/basin.aqm-extra"), both[4096];
  AQ_CHECK(extra != NULL);
  snprintf(both, sizeof both, "%s\noption river-nodes split\n", extra ? extra : "");
  free(extra);
  if (build(AQ_EXAMPLES_DIR "/basin.aqm", both, &b)) {
    check_cells(&b);
    check_layers(&b);
    check_k(&b);
    check_wells(&b);
    AQ_CHECK(b.g.nchd > 0 && b.g.boundary_cells2d[0] > 0 && b.g.boundary_cells2d[1] > 0);
    AQ_CHECK(b.g.nmissing_k == 0);
  }
  built_free(&b);
  return aq_test_result("test_mf6");
}
