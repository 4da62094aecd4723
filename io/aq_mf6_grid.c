/* aq_mf6_grid.c -- the DISV grid of a layered mesh (aq_mf6.h): cells,
 * flat tops and bottoms from the node levels, IDOMAIN, conductivities,
 * wells.  The fixed-head cells are in aq_mf6_chd.c. */
#include <stdlib.h>
#include <string.h>

#include "aq_mf6.h"
#include "aq_mf6_priv.h"

void aq_mf6_free(aq_mf6 *g) {
  if (!g) return;
  free(g->cell_start);
  free(g->cell_vert);
  free(g->cell_xy);
  free(g->top);
  free(g->botm);
  free(g->idomain);
  free(g->material);
  free(g->k);
  free(g->k33);
  free(g->missing_k);
  free(g->chd_cell);
  free(g->chd_boundary);
  free(g->boundary_cells2d);
  free(g->well_node);
  free(g->well_start);
  free(g->well_cells);
  memset(g, 0, sizeof *g);
}

aq_status aq_mf6_check_model(const aq_model *m, aq_diag *d) {
  if (m->nlayers > 0) return AQ_OK;
  return aq_diag_set(d, AQ_ERR_MODEL, m->path, 1,
                     "--mf6 needs layers: the model has no 'layer' statement, so there is no "
                     "3D mesh to simulate");
}

/* Elevation of every level at every 2D node: z[k*n2 + i].  A merged 3D
 * node stands for a run of levels from its node_level down. */
static aq_status level_z(const aq_mesh3d *m3, double **out) {
  int64_t n2 = m3->nnodes2d, nl = m3->nlevels;
  double *z = malloc((size_t)(n2 * nl) * sizeof *z);
  uint8_t *set = calloc((size_t)(n2 * nl), 1);
  if (!z || !set) {
    free(z);
    free(set);
    return AQ_ERR_NOMEM;
  }
  for (int32_t v = 0; v < m3->nnodes; v++) {
    int64_t at = (int64_t)m3->node_level[v] * n2 + m3->node2d[v];
    z[at] = m3->elevation[v];
    set[at] = 1;
  }
  for (int64_t k = 1; k < nl; k++)
    for (int64_t i = 0; i < n2; i++)
      if (!set[k * n2 + i]) z[k * n2 + i] = z[(k - 1) * n2 + i];
  free(set);
  *out = z;
  return AQ_OK;
}

/* CELL2D: the base elements' nodes reversed (they are counter-clockwise),
 * centre at the polygon's area centroid. */
static aq_status cells_2d(const aq_mesh2d *b, aq_mf6 *g) {
  g->cell_start = malloc(((size_t)b->nelems + 1) * sizeof *g->cell_start);
  g->cell_vert = malloc((4 * (size_t)b->nelems + 1) * sizeof *g->cell_vert);
  g->cell_xy = malloc((2 * (size_t)b->nelems + 1) * sizeof *g->cell_xy);
  if (!g->cell_start || !g->cell_vert || !g->cell_xy) return AQ_ERR_NOMEM;
  g->cell_start[0] = 0;
  for (int32_t e = 0; e < b->nelems; e++) {
    const int32_t *c = b->conn + 4 * (size_t)e;
    int n = c[3] < 0 ? 3 : 4, at = g->cell_start[e];
    double a2 = 0, cx = 0, cy = 0;
    const double *x0 = b->xy + 2 * (size_t)c[0];
    for (int j = 0; j < n; j++) {
      g->cell_vert[at + j] = c[n - 1 - j];
      const double *p = b->xy + 2 * (size_t)c[j], *q = b->xy + 2 * (size_t)c[(j + 1) % n];
      double px = p[0] - x0[0], py = p[1] - x0[1], qx = q[0] - x0[0], qy = q[1] - x0[1];
      double cr = px * qy - qx * py; /* relative to node 0: no cancellation far from the origin */
      a2 += cr;
      cx += (px + qx) * cr;
      cy += (py + qy) * cr;
    }
    g->cell_xy[2 * e] = x0[0] + cx / (3 * a2);
    g->cell_xy[2 * e + 1] = x0[1] + cy / (3 * a2);
    g->cell_start[e + 1] = at + n;
  }
  return AQ_OK;
}

/* Mean elevation of level k over element e's nodes (always summed in the
 * element's node order, so that a lower level never gives a higher mean). */
static double mean_level(const aq_mesh2d *b, const double *z, int32_t k, int32_t e) {
  const int32_t *c = b->conn + 4 * (size_t)e;
  int n = c[3] < 0 ? 3 : 4;
  double s = 0;
  for (int j = 0; j < n; j++) s += z[(size_t)k * (size_t)b->nnodes + (size_t)c[j]];
  return s / n;
}

/* Add material id to the sorted missing list unless present. */
static aq_status note_missing(aq_mf6 *g, int32_t id) {
  int32_t i = 0;
  while (i < g->nmissing_k && g->missing_k[i] < id) i++;
  if (i < g->nmissing_k && g->missing_k[i] == id) return AQ_OK;
  int32_t *nm = realloc(g->missing_k, ((size_t)g->nmissing_k + 1) * sizeof *nm);
  if (!nm) return AQ_ERR_NOMEM;
  memmove(nm + i + 1, nm + i, (size_t)(g->nmissing_k - i) * sizeof *nm);
  nm[i] = id;
  g->missing_k = nm;
  g->nmissing_k++;
  return AQ_OK;
}

/* Material and conductivity of every cell; sub_layer[s]: model layer. */
static aq_status conductivities(const aq_model *m, const aq_mesh2d *b, const int32_t *sub_layer,
                                aq_mf6 *g) {
  for (int32_t s = 0; s < g->nlay; s++)
    for (int32_t e = 0; e < g->ncpl; e++) {
      size_t at = (size_t)s * (size_t)g->ncpl + (size_t)e;
      int32_t mat = aq_model_cell_material(m, sub_layer[s], b->elem_domain[e]);
      int32_t ix = aq_model_find_matprop(m, mat);
      g->material[at] = mat;
      g->k[at] = ix < 0 ? 1.0 : m->matprop_k[ix];
      g->k33[at] = ix < 0 ? 1.0 : m->matprop_k33[ix];
      if (ix < 0 && note_missing(g, mat)) return AQ_ERR_NOMEM;
    }
  return AQ_OK;
}

/* TOP, BOTM and IDOMAIN from the level elevations z. */
static void elevations(const aq_mesh2d *b, const double *z, aq_mf6 *g) {
  for (int32_t e = 0; e < g->ncpl; e++) {
    double top = mean_level(b, z, 0, e);
    g->top[e] = top;
    for (int32_t s = 0; s < g->nlay; s++) {
      size_t at = (size_t)s * (size_t)g->ncpl + (size_t)e;
      double bot = mean_level(b, z, s + 1, e);
      if (bot > top) bot = top; /* cannot happen (monotonic means); kept as the rule MODFLOW needs */
      g->botm[at] = bot;
      g->idomain[at] = bot < top ? 1 : -1;
      g->npass += bot < top ? 0 : 1;
      top = bot;
    }
  }
}

/* The 2D cells around each well's node (-1 and no cells where a well is
 * no node), in element order: one pass over the elements. */
static aq_status wells(const aq_model *m, const aq_mesh2d *b, aq_mf6 *g) {
  g->nwells = m->nwells;
  g->well_node = malloc(((size_t)m->nwells + 1) * sizeof *g->well_node);
  g->well_start = calloc((size_t)m->nwells + 2, sizeof *g->well_start);
  double *xy = malloc(sizeof(double) * 2 * ((size_t)m->nwells + 1));
  int32_t *well_of = malloc(((size_t)b->nnodes + 1) * sizeof *well_of);
  aq_status s = g->well_node && g->well_start && xy && well_of ? AQ_OK : AQ_ERR_NOMEM;
  for (int32_t w = 0; w < m->nwells && !s; w++) {
    xy[2 * (size_t)w] = m->point_xy[2 * (size_t)m->well_pt[w]];
    xy[2 * (size_t)w + 1] = m->point_xy[2 * (size_t)m->well_pt[w] + 1];
  }
  if (!s) s = aq_mesh2d_nodes_at(b, xy, m->nwells, g->well_node);
  if (!s) {
    for (int32_t i = 0; i < b->nnodes; i++) well_of[i] = -1;
    for (int32_t w = 0; w < m->nwells; w++)
      if (g->well_node[w] >= 0) well_of[g->well_node[w]] = w;
    for (int pass = 0; pass < 2 && !s; pass++) { /* count, then fill (CSR) */
      for (int32_t e = 0; e < b->nelems; e++)
        for (int j = 0; j < 4; j++) {
          int32_t v = b->conn[4 * (size_t)e + j], w = v >= 0 ? well_of[v] : -1;
          if (w < 0) continue;
          if (pass == 0) g->well_start[w + 2]++;
          else g->well_cells[g->well_start[w + 1]++] = e;
        }
      if (pass == 0) {
        for (int32_t w = 0; w < m->nwells; w++) g->well_start[w + 2] += g->well_start[w + 1];
        g->well_cells = malloc(((size_t)g->well_start[m->nwells + 1] + 1) * sizeof *g->well_cells);
        if (!g->well_cells) s = AQ_ERR_NOMEM;
      }
    }
  }
  free(xy);
  free(well_of);
  return s;
}

/* Model layer of every sublayer, top down.  Caller frees. */
static int32_t *sublayer_layers(const aq_model *m, int32_t nsub) {
  int32_t *sl = malloc(((size_t)nsub + 1) * sizeof *sl), s = 0;
  for (int32_t l = 0; sl && l < m->nlayers; l++)
    for (int32_t i = 0; i < m->layer_sublayers[l] && s < nsub; i++) sl[s++] = l;
  return sl;
}

static aq_status alloc_cells(aq_mf6 *g) {
  size_t n = (size_t)g->nlay * (size_t)g->ncpl + 1;
  g->top = malloc(((size_t)g->ncpl + 1) * sizeof *g->top);
  g->botm = malloc(n * sizeof *g->botm);
  g->idomain = malloc(n * sizeof *g->idomain);
  g->material = malloc(n * sizeof *g->material);
  g->k = malloc(n * sizeof *g->k);
  g->k33 = malloc(n * sizeof *g->k33);
  return g->top && g->botm && g->idomain && g->material && g->k && g->k33 ? AQ_OK : AQ_ERR_NOMEM;
}

aq_status aq_mf6_build(const aq_model *m, const aq_mesh3d *m3, const aq_mesh2d *base, aq_mf6 *g,
                       aq_diag *d) {
  memset(g, 0, sizeof *g);
  if (!m || !m3 || !base || m3->nnodes2d != base->nnodes || m->nlayers < 1)
    return aq_diag_set(d, AQ_ERR_ARG, m ? m->path : NULL, 0,
                       "aq_mf6_build: no 3D mesh over this 2D mesh");
  g->nlay = m3->nlevels - 1;
  g->ncpl = base->nelems;
  g->nvert = base->nnodes;
  g->vert_xy = base->xy;
  double *z = NULL;
  int32_t *sl = sublayer_layers(m, g->nlay);
  aq_status s = sl ? AQ_OK : AQ_ERR_NOMEM;
  if (!s) s = level_z(m3, &z);
  if (!s) s = cells_2d(base, g);
  if (!s) s = alloc_cells(g);
  if (!s) elevations(base, z, g);
  if (!s) s = conductivities(m, base, sl, g);
  if (!s) s = aq_mf6_chd_cells_(m, base, g);
  if (!s) s = wells(m, base, g);
  free(z);
  free(sl);
  if (s == AQ_ERR_NOMEM)
    return aq_diag_set(d, s, m->path, 0, "out of memory building the MODFLOW 6 grid");
  return s;
}
