/* aq_render.c -- the plain-C half of aq_render.h: the legend's materials
 * and names, the vertical exaggeration and the gap, the captions, and the
 * files written whole; aq_render_vtk (aq_render_priv.h) draws. */
#include "aq_render.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_atomic.h"
#include "aq_render_priv.h"

/* Exaggerated height as a share of the horizontal extent: a quarter gives
 * an oblique view where layers are thick enough to read and the basin
 * still looks like a basin. */
#define AQ_RENDER_HEIGHT_SHARE 0.25
/* Gap between layers as a share of the exaggerated height over the
 * layers: enough to see each layer's top, small enough to keep them
 * together. */
#define AQ_RENDER_GAP_SHARE 1.0

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void extent(const aq_mesh3d *m, double box[6]) {
  for (int k = 0; k < 3; k++) {
    box[2 * k] = INFINITY;
    box[2 * k + 1] = -INFINITY;
  }
  for (int32_t v = 0; v < m->nnodes; v++)
    for (int k = 0; k < 3; k++) {
      box[2 * k] = fmin(box[2 * k], m->xyz[3 * (size_t)v + k]);
      box[2 * k + 1] = fmax(box[2 * k + 1], m->xyz[3 * (size_t)v + k]);
    }
}

double aq_render_exaggeration(const aq_mesh3d *m) {
  if (!m || m->nnodes == 0) return 1;
  double box[6];
  extent(m, box);
  double h = fmax(box[1] - box[0], box[3] - box[2]), v = box[5] - box[4];
  if (!(v > 0) || !(h > 0)) return 1;
  double t = AQ_RENDER_HEIGHT_SHARE * h / v;
  if (t <= 1) return 1;
  double p = pow(10.0, floor(log10(t)));
  return t >= 5 * p ? 5 * p : t >= 2 * p ? 2 * p : p;
}

/* "10: aquifer" for material id `id`: the layers of that material, or the
 * domains under a `material domain` layer.  Caller frees. */
static char *material_label(const aq_model *md, int32_t id) {
  size_t cap = 256, n = 0;
  char *s = malloc(cap);
  if (!s) return NULL;
  n = (size_t)snprintf(s, cap, "material %d:", (int)id);
  int any_domain_layer = 0, first = 1;
  for (int32_t l = 0; l < md->nlayers; l++) any_domain_layer |= md->layer_material_domain[l];
  for (int pass = 0; pass < 2; pass++) {
    int32_t cnt = pass ? (any_domain_layer ? md->ndomains : 0) : md->nlayers;
    for (int32_t i = 0; i < cnt; i++) {
      int hit = pass ? md->domain_material[i] == id
                     : !md->layer_material_domain[i] && md->layer_material[i] == id;
      if (!hit) continue;
      const char *name = pass ? md->domain_name[i] : md->layer_name[i];
      size_t need = n + strlen(name) + 4;
      if (need > cap) {
        char *t = realloc(s, cap = 2 * need);
        if (!t) { free(s); return NULL; }
        s = t;
      }
      n += (size_t)snprintf(s + n, cap - n, "%s %s", first ? "" : ",", name);
      first = 0;
    }
  }
  return s;
}

/* The materials of the cells, in increasing id order. */
static aq_status legend(const aq_mesh3d *m, const aq_model *md, aq_render_scene *sc,
                        int32_t **cell_mat, char ***labels, aq_diag *d) {
  int32_t *ids = malloc(((size_t)m->ncells + 1) * sizeof *ids);
  *cell_mat = malloc(((size_t)m->ncells + 1) * sizeof **cell_mat);
  *labels = NULL;
  if (!ids || !*cell_mat) { free(ids); return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory"); }
  int32_t nmat = 0;
  for (int32_t c = 0; c < m->ncells; c++) {
    int32_t k = 0; /* few materials: a linear search is enough */
    while (k < nmat && ids[k] != m->material[c]) k++;
    if (k == nmat) ids[nmat++] = m->material[c];
  }
  for (int32_t i = 1; i < nmat; i++) /* insertion sort of the few ids */
    for (int32_t j = i; j > 0 && ids[j - 1] > ids[j]; j--) {
      int32_t t = ids[j]; ids[j] = ids[j - 1]; ids[j - 1] = t;
    }
  for (int32_t c = 0; c < m->ncells; c++) {
    int32_t k = 0;
    while (ids[k] != m->material[c]) k++;
    (*cell_mat)[c] = k;
  }
  *labels = calloc((size_t)nmat + 1, sizeof **labels);
  aq_status st = *labels ? AQ_OK : AQ_ERR_NOMEM;
  for (int32_t k = 0; !st && k < nmat; k++)
    if (!((*labels)[k] = material_label(md, ids[k]))) st = AQ_ERR_NOMEM;
  free(ids);
  sc->nmat = nmat;
  return st ? aq_diag_set(d, st, NULL, 0, "out of memory") : AQ_OK;
}

/* The file name of a path (after its last '/'). */
static const char *base_name(const char *path) {
  const char *slash = path ? strrchr(path, '/') : NULL;
  return slash ? slash + 1 : path;
}

/* Draw into temporary files beside path and section_path, then rename
 * them into place: both appear whole or neither. */
static aq_status render_files(const aq_render_scene *sc, const char *path, const char *section_path,
                              aq_diag *d) {
  aq_atomic a, b;
  aq_status st = aq_atomic_open(&a, path, d);
  if (st) return st;
  if (section_path && (st = aq_atomic_open(&b, section_path, d)) != AQ_OK) {
    aq_atomic_abort(&a);
    return st;
  }
  /* VTK writes by name: close our handles first */
  fclose(a.f);
  a.f = NULL;
  if (section_path) {
    fclose(b.f);
    b.f = NULL;
  }
  st = aq_render_vtk(sc, a.tmp, section_path ? b.tmp : NULL, d);
  if (st) {
    aq_atomic_abort(&a);
    if (section_path) aq_atomic_abort(&b);
    return st;
  }
  st = aq_atomic_commit(&a, d);
  if (section_path) {
    if (st) aq_atomic_abort(&b);
    else st = aq_atomic_commit(&b, d);
  }
  return st;
}

aq_status aq_render_mesh3d_png(const char *path, const char *section_path, const aq_mesh3d *m,
                               const aq_model *md, const aq_render_opts *o, aq_render_info *info,
                               aq_diag *d) {
  aq_diag_clear(d);
  if (!path || !m || !md || m->ncells <= 0 || m->nnodes <= 0)
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "no 3D mesh to draw");
  double t0 = now();
  aq_render_scene sc;
  memset(&sc, 0, sizeof sc);
  sc.m = m;
  sc.width = o && o->width > 0 ? o->width : AQ_RENDER_WIDTH;
  sc.height = o && o->height > 0 ? o->height : AQ_RENDER_HEIGHT;
  sc.title = o && o->title ? o->title : base_name(md->path);
  sc.exaggeration = aq_render_exaggeration(m);
  for (int32_t c = 0; c < m->ncells; c++)
    if (m->layer[c] + 1 > sc.nlayers) sc.nlayers = m->layer[c] + 1;
  double box[6];
  extent(m, box);
  double height = (box[5] - box[4]) * sc.exaggeration;
  sc.gap = sc.nlayers > 1 ? AQ_RENDER_GAP_SHARE * height / sc.nlayers : 0;
  char caption[512], section_caption[512];
  snprintf(caption, sizeof caption,
           "oblique view from the south-south-west, vertical exaggeration %gx; the %d layers "
           "pulled apart by %.3g (model units), the south-west quarter cut away",
           sc.exaggeration, (int)sc.nlayers, sc.gap / sc.exaggeration);
  int along_x = box[1] - box[0] >= box[3] - box[2];
  snprintf(section_caption, sizeof section_caption,
           "vertical section along %s at %s = %.6g, seen from the %s, vertical exaggeration %gx",
           along_x ? "x" : "y", along_x ? "y" : "x",
           along_x ? 0.5 * (box[2] + box[3]) : 0.5 * (box[0] + box[1]), along_x ? "south" : "east",
           sc.exaggeration);
  sc.caption = caption;
  sc.section_caption = section_caption;

  int32_t *cell_mat = NULL;
  char **labels = NULL;
  aq_status st = legend(m, md, &sc, &cell_mat, &labels, d);
  sc.mat_of_cell = cell_mat;
  sc.mat_label = (const char *const *)labels;
  if (!st) st = render_files(&sc, path, section_path, d);
  if (info) {
    info->exaggeration = sc.exaggeration;
    info->gap = sc.gap / sc.exaggeration;
    info->nmaterials = sc.nmat;
    info->seconds = now() - t0;
  }
  for (int32_t k = 0; labels && k < sc.nmat; k++) free(labels[k]);
  free(labels);
  free(cell_mat);
  return st;
}
