/* test_aquifer.c -- the 3D mesh a groundwater simulator is given:
 *   - split_river_leaves_the_aquifer_continuous: with `river-nodes split`
 *     the 3D mesh of examples/basin.aqm equals the one with shared river
 *     nodes (the split belongs to the overland mesh), and its boundary
 *     faces are exactly the closed form: the 2D elements on top and at the
 *     bottom, and one face per sublayer under every outline edge of the 2D
 *     mesh (no wall along any river);
 *   - river_nodes_have_a_top_node_under_them: the top-surface node given
 *     for every river node stands at the river node, on the top surface;
 *   - material_domain_gives_each_zone_its_material: `material domain`
 *     gives each cell its 2D domain's material, and per-material volumes
 *     equal the closed forms (domain area times layer thickness);
 *   - boundary_sets_are_the_closed_surface: on tests/data/models/
 *     zones_pinch.aqm (a plane top, a pinch-out) the top set's area is the
 *     plane's over the domains, the bottom's the domains' area, each
 *     lateral set's the integral of the thickness along its outline edges
 *     (closed forms), every outer face is in one set, and every bulk id
 *     names a face of its cell whose nodes are the set's;
 *   - a layer's material that is neither an integer nor `domain` is
 *     refused with the line and the reason. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_pipeline2d.h"
#include "aq_pipeline3d.h"
#include "aq_test.h"

typedef struct built {
  aq_model *src;
  aq_pipeline2d p;
  aq_rivers rv;
  aq_pipeline3d p3;
} built;

static void built_free(built *b) {
  aq_pipeline3d_free(&b->p3);
  aq_rivers_free(&b->rv);
  aq_pipeline2d_free(&b->p);
  aq_model_destroy(b->src);
  memset(b, 0, sizeof *b);
}

/* Mesh text as the program does (2D, rivers, 3D). */
static int build(const char *name, const char *text, built *b) {
  memset(b, 0, sizeof *b);
  aq_diag d = {0};
  aq_status s = aq_model_parse(text, name, &b->src, &d);
  if (!s) s = aq_pipeline2d_run(b->src, NULL, &b->p, &d);
  if (!s && b->src->nrivers > 0) s = aq_pipeline2d_rivers(b->src, &b->p, &b->rv, &d);
  if (!s) s = aq_pipeline3d_run(&b->p, &b->rv, NULL, &b->p3, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: %s", name, d.msg);
  return s == AQ_OK;
}

static char *basin_text(int split) {
  char path[1024];
  snprintf(path, sizeof path, "%s/basin.aqm", AQ_EXAMPLES_DIR);
  char *t = aq_test_read_file(path);
  if (!t || !split) return t;
  const char *opt = "\noption river-nodes split\n";
  char *u = malloc(strlen(t) + strlen(opt) + 1);
  if (u) sprintf(u, "%s%s", t, opt);
  free(t);
  return u;
}

/* Faces of m used by exactly one cell: every face as its sorted node
 * list, sorted, counted. */
typedef struct fkey { int32_t v[4]; } fkey;
static int fkey_cmp(const void *a, const void *b) { return memcmp(a, b, sizeof(fkey)); }
static int pair_cmp(const void *a, const void *b) {
  const int64_t *x = a, *y = b;
  return x[0] != y[0] ? (x[0] < y[0] ? -1 : 1) : x[1] != y[1] ? (x[1] < y[1] ? -1 : 1) : 0;
}

static int64_t count_boundary_faces(const aq_mesh3d *m) {
  int64_t n = 0, cap = 0;
  for (int32_t c = 0; c < m->ncells; c++) cap += aq_cell_nfaces(m->types[c]);
  fkey *k = malloc(sizeof *k * (size_t)(cap + 1));
  if (!k) return -1;
  for (int32_t c = 0; c < m->ncells; c++)
    for (int f = 0; f < aq_cell_nfaces(m->types[c]); f++) {
      int loc[4], nv = aq_cell_face(m->types[c], f, loc);
      fkey key = {{-1, -1, -1, -1}};
      for (int j = 0; j < nv; j++) key.v[j] = m->conn[m->offsets[c] + loc[j]];
      for (int i = 1; i < 4; i++) /* sort ascending, -1 last */
        for (int j = i; j > 0 && (unsigned)key.v[j] < (unsigned)key.v[j - 1]; j--) {
          int32_t t = key.v[j]; key.v[j] = key.v[j - 1]; key.v[j - 1] = t;
        }
      k[n++] = key;
    }
  qsort(k, (size_t)n, sizeof *k, fkey_cmp);
  int64_t once = 0;
  for (int64_t i = 0; i < n;) {
    int64_t j = i + 1;
    while (j < n && !fkey_cmp(&k[i], &k[j])) j++;
    once += j - i == 1;
    i = j;
  }
  free(k);
  return once;
}

/* Edges of the 2D mesh used by one element only. */
static int64_t count_outline_edges(const aq_mesh2d *m) {
  int64_t n = 0;
  int64_t (*e)[2] = malloc(sizeof *e * (size_t)(4 * m->nelems + 1));
  if (!e) return -1;
  for (int32_t t = 0; t < m->nelems; t++) {
    const int32_t *q = m->conn + 4 * (size_t)t;
    int nv = q[3] < 0 ? 3 : 4;
    for (int j = 0; j < nv; j++) {
      int32_t a = q[j], b = q[(j + 1) % nv];
      e[n][0] = a < b ? a : b;
      e[n][1] = a < b ? b : a;
      n++;
    }
  }
  qsort(e, (size_t)n, sizeof *e, pair_cmp);
  int64_t once = 0;
  for (int64_t i = 0; i < n;) {
    int64_t j = i + 1;
    while (j < n && e[j][0] == e[i][0] && e[j][1] == e[i][1]) j++;
    once += j - i == 1;
    i = j;
  }
  free(e);
  return once;
}

/* Sublayers of the whole stack. */
static int32_t total_sublayers(const aq_model *m) {
  int32_t n = 0;
  for (int32_t l = 0; l < m->nlayers; l++) n += m->layer_sublayers[l];
  return n;
}

static void split_river_leaves_the_aquifer_continuous(void) {
  char *ts = basin_text(0), *tp = basin_text(1);
  AQ_CHECK(ts && tp);
  built sh, sp;
  if (ts && tp && build("basin shared", ts, &sh) && build("basin split", tp, &sp)) {
    AQ_CHECK(sp.rv.origin != NULL);                       /* the 2D mesh is split */
    AQ_CHECK(sp.p.mesh->nnodes > sh.p.mesh->nnodes);
    const aq_mesh3d *a = sh.p3.mesh, *b = sp.p3.mesh;
    AQ_CHECK(a->nnodes == b->nnodes && a->ncells == b->ncells);
    if (a->nnodes == b->nnodes && a->ncells == b->ncells) {
      AQ_CHECK(!memcmp(a->xyz, b->xyz, sizeof(double) * 3 * (size_t)a->nnodes));
      AQ_CHECK(!memcmp(a->conn, b->conn, sizeof(int32_t) * (size_t)a->offsets[a->ncells]));
    }
    int64_t nb = count_boundary_faces(b), outline = count_outline_edges(sh.p.mesh);
    int64_t want = 2 * (int64_t)sh.p.mesh->nelems + outline * total_sublayers(sp.p.model);
    printf("split basin: %lld boundary faces, closed form %lld (2 x %d elements + %lld outline "
           "edges x %d sublayers); split 2D mesh %d nodes, 3D %d nodes\n",
           (long long)nb, (long long)want, (int)sh.p.mesh->nelems, (long long)outline,
           (int)total_sublayers(sp.p.model), (int)sp.p.mesh->nnodes, (int)b->nnodes);
    AQ_CHECK(nb == want);
  }
  built_free(&sh);
  built_free(&sp);
  free(ts);
  free(tp);
}

static void river_nodes_have_a_top_node_under_them(void) {
  char *tp = basin_text(1);
  built sp;
  if (tp && build("basin split", tp, &sp)) {
    const aq_river_net *n = sp.rv.net;
    const aq_mesh3d *m = sp.p3.mesh;
    const aq_model *md = sp.p.model;
    AQ_CHECK(n && n->nnodes > 0);
    int bad = 0;
    double *ztop = malloc(sizeof(double) * (size_t)sp.p3.base->nnodes);
    aq_diag d;
    AQ_CHECK(ztop && aq_surface_eval(md, md->layer_top[0], sp.p3.base, ztop, &d) == AQ_OK);
    for (int32_t i = 0; n && ztop && i < n->nnodes; i++) {
      AQ_CHECK(n->ov_start[i] < n->ov_start[i + 1]);
      int32_t t = aq_pipeline3d_top_node(&sp.rv, n->ov_node[n->ov_start[i]]);
      bad += t < 0 || t >= m->nnodes || m->xyz[3 * t] != n->xy[2 * i] ||
             m->xyz[3 * t + 1] != n->xy[2 * i + 1] || m->node_level[t] != 0 ||
             m->xyz[3 * t + 2] != ztop[m->node2d[t]];
    }
    printf("river nodes: %d, %d without their top-surface node\n", n ? (int)n->nnodes : 0, bad);
    AQ_CHECK(bad == 0);
    free(ztop);
  }
  built_free(&sp);
  free(tp);
}

static const char *ZONES =
    "aqmesh 1\n"
    "point 1 0 0 5\npoint 2 60 0 5\npoint 3 100 0 5\npoint 4 100 50 5\npoint 5 60 50 5\npoint 6 0 50 5\n"
    "domain west material 3\nloop 1 2 5 6\n"
    "domain east material 7\nloop 2 3 4 5\n"
    "surface top constant 10\nsurface mid constant 4\nsurface base constant 0\n"
    "layer zoned top mid sublayers 2 material domain\n"
    "layer below mid base sublayers 1 material 5\n";

static void material_domain_gives_each_zone_its_material(void) {
  built b;
  if (build("zones", ZONES, &b)) {
    const aq_mesh3d *m = b.p3.mesh;
    double *vol = malloc(sizeof(double) * (size_t)m->ncells), total = 0;
    AQ_CHECK(vol && aq_mesh3d_volumes(m, vol, &total) == AQ_OK);
    double v3 = 0, v7 = 0, v5 = 0;
    int wrong = 0;
    for (int32_t c = 0; vol && c < m->ncells; c++) {
      int32_t want = m->layer[c] == 1 ? 5 : m->domain[c] == 0 ? 3 : 7;
      wrong += m->material[c] != want;
      if (m->material[c] == 3) v3 += vol[c];
      if (m->material[c] == 7) v7 += vol[c];
      if (m->material[c] == 5) v5 += vol[c];
    }
    printf("zones: %d cells, materials 3/7/5 volumes %.12g %.12g %.12g (closed forms 18000 "
           "12000 20000), %d cells with another material\n", (int)m->ncells, v3, v7, v5, wrong);
    AQ_CHECK(wrong == 0);
    AQ_CHECK(fabs(v3 - 60 * 50 * 6) <= 1e-9 * 18000);
    AQ_CHECK(fabs(v7 - 40 * 50 * 6) <= 1e-9 * 12000);
    AQ_CHECK(fabs(v5 - 100 * 50 * 4) <= 1e-9 * 20000);
    free(vol);
  }
  built_free(&b);
}

static void boundary_sets_are_the_closed_surface(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/models/zones_pinch.aqm", AQ_TEST_DATA);
  char *t = aq_test_read_file(path);
  built b;
  AQ_CHECK(t != NULL);
  if (t && build(path, t, &b)) {
    const aq_bsets *bs = &b.p3.bsets;
    const aq_mesh3d *m = b.p3.mesh;
    /* ground z = 20 + 0.01 x + 0.002 y over [0,1000] x [0,500], base z = 0;
     * west is x in [0,600], east x in [600,1000] */
    double top = 500000.0 * sqrt(1.0 + 0.01 * 0.01 + 0.002 * 0.002), bottom = 500000.0;
    double west = 600 * 20 + 0.005 * 600 * 600                 /* y = 0    */
                  + 600 * 21 + 0.005 * 600 * 600               /* y = 500  */
                  + 500 * 20 + 0.001 * 500 * 500;              /* x = 0    */
    double east = 400 * 26 + 0.005 * 400 * 400                 /* y = 0, x from 600 */
                  + 400 * 27 + 0.005 * 400 * 400               /* y = 500  */
                  + 500 * 30 + 0.001 * 500 * 500;              /* x = 1000 */
    double want[4] = {top, bottom, west, east};
    AQ_CHECK(bs->nsets == 4);
    for (int32_t i = 0; i < bs->nsets && i < 4; i++) {
      const aq_bset *s = &bs->set[i];
      printf("boundary set %d (kind %d, domain %d): %d faces, area %.12g, closed form %.12g\n",
             (int)i, (int)s->kind, (int)s->domain, (int)s->nfaces, s->area, want[i]);
      AQ_CHECK(fabs(s->area - want[i]) <= 1e-12 * want[i]);
      int bad = 0;
      for (int32_t k = 0; k < s->nfaces; k++) {
        int32_t c = s->bulk_elem[k];
        int loc[4], n = aq_cell_face_ogs(m->types[c], s->bulk_face[k], loc);
        bad += n != s->offsets[k + 1] - s->offsets[k];
        for (int j = 0; j < n && !bad; j++)
          bad += m->conn[m->offsets[c] + loc[j]] != s->bulk_node[s->conn[s->offsets[k] + j]];
      }
      AQ_CHECK(bad == 0);
    }
    AQ_CHECK(bs->nfaces == count_boundary_faces(m));
  }
  built_free(&b);
  free(t);
}

static void a_bad_layer_material_is_refused(void) {
  char *t = malloc(strlen(ZONES) + 1);
  strcpy(t, ZONES);
  char *at = strstr(t, "material domain");
  memcpy(at, "material zones!", 15);
  aq_model *m = NULL;
  aq_diag d = {0};
  aq_status s = aq_model_parse(t, "bad.aqm", &m, &d);
  printf("bad layer material: %s\n", d.msg);
  AQ_CHECK(s == AQ_ERR_SYNTAX || s == AQ_ERR_MODEL);
  AQ_CHECK(d.line == 15 && strstr(d.msg, "integer or 'domain'") && strstr(d.msg, "zones!"));
  aq_model_destroy(m);
  free(t);
}

int main(void) {
  split_river_leaves_the_aquifer_continuous();
  river_nodes_have_a_top_node_under_them();
  material_domain_gives_each_zone_its_material();
  boundary_sets_are_the_closed_surface();
  a_bad_layer_material_is_refused();
  return aq_test_result("test_aquifer");
}
