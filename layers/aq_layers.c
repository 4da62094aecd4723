/* aq_layers.c -- surface evaluation and the layer stack (aq_layers.h). */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_alloc.h"
#include "aq_layers.h"
#include "aq_raster.h"


/* ------------------------------------------------------------------------ */
/* Surfaces                                                                  */
/* ------------------------------------------------------------------------ */

static const char *model_path(const aq_model *m) {
  return m->path ? m->path : "<string>";
}

/* Sample a raster surface at every node (see aq_surface_eval). */
static aq_status eval_raster(const aq_model *m, int32_t s, const aq_mesh2d *mesh,
                             double *z, aq_diag *d) {
  const char *path = m->surface_path ? m->surface_path[s] : NULL;
  if (!path)
    return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), m->surface_line[s],
                       "surface '%s': raster without a path", m->surface_name[s]);
  aq_raster *r = NULL;
  aq_diag rd;
  aq_diag_clear(&rd);
  aq_status st = aq_raster_open(path, &r, &rd);
  if (st != AQ_OK)
    return aq_diag_set(d, st, model_path(m), m->surface_line[s],
                       "surface '%s': cannot read raster '%s': %s", m->surface_name[s], path,
                       rd.msg[0] ? rd.msg : aq_strerror(st));
  for (int32_t i = 0; i < mesh->nnodes; i++) {
    double x = mesh->xy[2 * (size_t)i], y = mesh->xy[2 * (size_t)i + 1];
    aq_raster_hit h = aq_raster_sample(r, x, y, &z[i]);
    if (h == AQ_RASTER_INSIDE) continue;
    double x0, x1, y0, y1;
    aq_raster_extent(r, &x0, &x1, &y0, &y1);
    st = aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->surface_line[s],
                     "surface '%s': mesh node at (x, y) = (%.9g, %.9g) %s raster '%s' "
                     "(extent x %.9g .. %.9g, y %.9g .. %.9g)",
                     m->surface_name[s], x, y,
                     h == AQ_RASTER_OUTSIDE ? "lies outside" : "falls on no-data cells of",
                     path, x0, x1, y0, y1);
    break;
  }
  aq_raster_close(r);
  return st;
}

aq_status aq_surface_eval(const aq_model *m, int32_t s, const aq_mesh2d *mesh,
                          double *z, aq_diag *d) {
  if (!m || !mesh || !z || s < 0 || s >= m->nsurfaces)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_surface_eval: bad argument");
  const double *p = m->surface_param + 3 * (size_t)s;
  int32_t n = mesh->nnodes;
  switch (m->surface_kind[s]) {
  case AQ_SURF_CONSTANT:
    for (int32_t i = 0; i < n; i++) z[i] = p[0];
    return AQ_OK;
  case AQ_SURF_PLANE:
    for (int32_t i = 0; i < n; i++)
      z[i] = p[0] + p[1] * mesh->xy[2 * (size_t)i] + p[2] * mesh->xy[2 * (size_t)i + 1];
    return AQ_OK;
  case AQ_SURF_RASTER:
    return eval_raster(m, s, mesh, z, d);
  }
  return aq_diag_set(d, AQ_ERR_ARG, model_path(m), m->surface_line[s],
                     "surface '%s': unknown surface kind", m->surface_name[s]);
}

int aq_layers_any_raster(const aq_model *m) {
  if (!m) return 0;
  for (int32_t l = 0; l < m->nlayers; l++) {
    int32_t a = m->layer_top[l], b = m->layer_bottom[l];
    if (a >= 0 && a < m->nsurfaces && m->surface_kind[a] == AQ_SURF_RASTER) return 1;
    if (b >= 0 && b < m->nsurfaces && m->surface_kind[b] == AQ_SURF_RASTER) return 1;
  }
  return 0;
}

/* ------------------------------------------------------------------------ */
/* Stack                                                                     */
/* ------------------------------------------------------------------------ */

void aq_stack_destroy(aq_stack *st) {
  if (!st) return;
  free(st->layer_level);
  free(st->sub_layer);
  free(st->sub_index);
  free(st->sub_material);
  free(st->sub_material_domain);
  free(st->domain_material);
  free(st->z);
  free(st);
}

/* Check the layer list of m: surfaces in range, sublayers >= 1, each
 * layer's bottom is the next layer's top.  AQ_OK or AQ_ERR_MODEL. */
static aq_status check_layer_list(const aq_model *m, aq_diag *d) {
  if (m->nlayers < 1)
    return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), 0,
                       "the model has no layer statement: nothing to extrude");
  int64_t nsub = 0;
  for (int32_t l = 0; l < m->nlayers; l++) {
    int line = m->layer_line ? m->layer_line[l] : 0;
    if (m->layer_top[l] < 0 || m->layer_top[l] >= m->nsurfaces ||
        m->layer_bottom[l] < 0 || m->layer_bottom[l] >= m->nsurfaces)
      return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), line,
                         "layer '%s': surface index out of range", m->layer_name[l]);
    if (m->layer_sublayers[l] < 1)
      return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), line,
                         "layer '%s': sublayers must be >= 1", m->layer_name[l]);
    if (l + 1 < m->nlayers && m->layer_bottom[l] != m->layer_top[l + 1])
      return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), m->layer_line[l + 1],
                         "layer '%s': its top surface must be the bottom surface '%s' "
                         "of the layer above ('%s')",
                         m->layer_name[l + 1], m->surface_name[m->layer_bottom[l]],
                         m->layer_name[l]);
    nsub += m->layer_sublayers[l];
  }
  if (nsub >= INT32_MAX)
    return aq_diag_set(d, AQ_ERR_MODEL, model_path(m), 0, "too many sublayers");
  return AQ_OK;
}

/* Crossing-surface error for layer l at node i (zt: its top, zb: its bottom). */
static aq_status crossing_error(const aq_model *m, const aq_mesh2d *mesh, int32_t l,
                                int32_t top_s, int32_t bot_s, int32_t i, double zt,
                                double zb, aq_diag *d) {
  return aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->layer_line[l],
                     "layer '%s': surface '%s' (z = %.9g) lies above surface '%s' "
                     "(z = %.9g) at (x, y) = (%.9g, %.9g); crossing surfaces need "
                     "`option min-thickness`",
                     m->layer_name[l], m->surface_name[bot_s], zb, m->surface_name[top_s],
                     zt, mesh->xy[2 * (size_t)i], mesh->xy[2 * (size_t)i + 1]);
}

/* Clip and pinch the layer surfaces at one node.  s[0..n] are the surface
 * elevations top down (In/Out); thin[n] is scratch.  T < 0: no clipping
 * (only zero-thickness layers coincide).  Returns the pinched count. */
static int32_t pinch_node(double *s, int32_t n, double T, unsigned char *thin) {
  if (T >= 0.0) {
    for (int32_t j = 1; j < n; j++) {
      if (s[j] > s[j - 1]) s[j] = s[j - 1];
      if (s[j] < s[n]) s[j] = s[n];
    }
  }
  int32_t count = 0;
  for (int32_t l = 0; l < n; l++) {
    double t = s[l] - s[l + 1];
    thin[l] = (unsigned char)(t <= 0.0 || t < T);
    count += thin[l];
  }
  if (count == 0) return 0;
  if (count == n && s[0] > s[n]) { /* keep the thickest layer */
    int32_t best = 0;
    for (int32_t l = 1; l < n; l++)
      if (s[l] - s[l + 1] > s[best] - s[best + 1]) best = l;
    thin[best] = 0;
    count--;
  }
  for (int32_t a = 0; a < n;) {
    if (!thin[a]) { a++; continue; }
    int32_t b = a;
    while (b < n && thin[b]) b++; /* layers a..b-1, surfaces a..b */
    double pos = a == 0 ? s[0] : b == n ? s[n] : 0.5 * (s[a] + s[b]);
    for (int32_t j = a; j <= b; j++) s[j] = pos;
    a = b;
  }
  return count;
}

/* The stack's arrays and its level numbering (each layer's sublayers). */
static aq_stack *alloc_stack(const aq_model *m, int32_t nn) {
  int32_t nl = m->nlayers, nsub = 0;
  for (int32_t l = 0; l < nl; l++) nsub += m->layer_sublayers[l];
  aq_stack *k = calloc(1, sizeof *k);
  if (!k) return NULL;
  k->nnodes = nn;
  k->nlayers = nl;
  k->nlevels = nsub + 1;
  k->layer_level = malloc(sizeof(int32_t) * (size_t)(nl + 1));
  k->sub_layer = malloc(sizeof(int32_t) * (size_t)nsub);
  k->sub_index = malloc(sizeof(int32_t) * (size_t)nsub);
  k->sub_material = malloc(sizeof(int32_t) * (size_t)nsub);
  k->sub_material_domain = malloc((size_t)nsub);
  k->ndomains = m->ndomains;
  k->domain_material = malloc(sizeof(int32_t) * (size_t)(m->ndomains + 1));
  k->z = aq_big_alloc(sizeof(double) * (size_t)k->nlevels * (size_t)(nn > 0 ? nn : 1));
  if (!k->layer_level || !k->sub_layer || !k->sub_index || !k->sub_material || !k->z ||
      !k->sub_material_domain || !k->domain_material) {
    aq_stack_destroy(k);
    return NULL;
  }
  for (int32_t l = 0, lev = 0; l < nl; l++) {
    k->layer_level[l] = lev;
    for (int32_t j = 0; j < m->layer_sublayers[l]; j++, lev++) {
      k->sub_layer[lev] = l;
      k->sub_index[lev] = j;
      k->sub_material[lev] = m->layer_material[l];
      k->sub_material_domain[lev] = m->layer_material_domain[l];
    }
  }
  if (m->ndomains > 0)
    memcpy(k->domain_material, m->domain_material, sizeof(int32_t) * (size_t)m->ndomains);
  k->layer_level[nl] = nsub;
  k->any_raster = aq_layers_any_raster(m);
  return k;
}

/* Surface j of the stack: layer j's top, the last layer's bottom for j = nl. */
static int32_t stack_surface(const aq_model *m, int32_t j) {
  return j < m->nlayers ? m->layer_top[j] : m->layer_bottom[m->nlayers - 1];
}

/* Node i's surface elevations s[0..nl]: finite, not crossing (without
 * min-thickness T < 0) or bottom not above top (with it); then pinched. */
static aq_status node_column(const aq_model *m, const aq_mesh2d *mesh, aq_stack *k, int32_t i, double T,
                             double *s, unsigned char *thin, aq_diag *d) {
  int32_t nl = m->nlayers, nn = k->nnodes;
  for (int32_t j = 0; j <= nl; j++) {
    s[j] = k->z[(size_t)k->layer_level[j] * (size_t)nn + (size_t)i];
    if (!isfinite(s[j])) {
      int32_t surf = stack_surface(m, j);
      return aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->surface_line[surf],
                         "surface '%s': elevation is not finite at (x, y) = (%.9g, %.9g)",
                         m->surface_name[surf], mesh->xy[2 * (size_t)i], mesh->xy[2 * (size_t)i + 1]);
    }
  }
  if (T < 0.0) {
    for (int32_t l = 0; l < nl; l++)
      if (s[l + 1] > s[l])
        return crossing_error(m, mesh, l, m->layer_top[l], m->layer_bottom[l], i, s[l], s[l + 1], d);
  } else if (s[nl] > s[0]) {
    return aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->layer_line[nl - 1],
                       "the model's bottom surface '%s' (z = %.9g) lies above its top "
                       "surface '%s' (z = %.9g) at (x, y) = (%.9g, %.9g); min-thickness "
                       "never moves these two",
                       m->surface_name[m->layer_bottom[nl - 1]], s[nl],
                       m->surface_name[m->layer_top[0]], s[0], mesh->xy[2 * (size_t)i],
                       mesh->xy[2 * (size_t)i + 1]);
  }
  k->npinched += pinch_node(s, nl, T, thin);
  for (int32_t j = 0; j <= nl; j++) {
    k->z[(size_t)k->layer_level[j] * (size_t)nn + (size_t)i] = s[j];
    if (j < nl && s[j] == s[j + 1]) k->has_coincident = 1;
  }
  return AQ_OK;
}

/* Sublayer levels, row by row (linear between the layer's surfaces). */
static void fill_sublayers(aq_stack *k) {
  int32_t nn = k->nnodes;
  for (int32_t l = 0; l < k->nlayers; l++) {
    int32_t l0 = k->layer_level[l], ns = k->layer_level[l + 1] - l0;
    const double *za = k->z + (size_t)l0 * (size_t)nn, *zb = za + (size_t)ns * (size_t)nn;
    for (int32_t j = 1; j < ns; j++) {
      double f = (double)j / (double)ns;
      double *zj = k->z + (size_t)(l0 + j) * (size_t)nn;
      for (int32_t i = 0; i < nn; i++) {
        double a = za[i], b = zb[i], v = a + (b - a) * f;
        zj[i] = v > a ? a : v < b ? b : v;
      }
    }
  }
  /* sublayer rounding may still make levels meet */
  for (int32_t lev = 0; lev + 1 < k->nlevels && !k->has_coincident; lev++) {
    const double *za = k->z + (size_t)lev * (size_t)nn, *zb = za + nn;
    for (int32_t i = 0; i < nn; i++)
      if (za[i] == zb[i]) { k->has_coincident = 1; break; }
  }
}

/* A layer whose top and bottom surfaces coincide at every node has no cell:
 * without min-thickness that is a mistake in the model (the 3D mesh would
 * lose the layer, or be empty, without a word); with it, pinching out
 * everywhere is what the option asks for, unless the model's top and
 * bottom coincide and nothing is left at all.  Reads the surface rows of
 * k, before any clipping. */
static aq_status check_empty_layers(const aq_model *m, const aq_stack *k, double T, aq_diag *d) {
  int32_t nl = m->nlayers;
  size_t nn = (size_t)k->nnodes;
  if (nn == 0) return AQ_OK;
  for (int32_t l = 0; l < nl; l++) {
    int32_t a = T < 0.0 ? l : 0, b = T < 0.0 ? l + 1 : nl;
    if (T >= 0.0 && l > 0) break;
    const double *za = k->z + (size_t)k->layer_level[a] * nn, *zb = k->z + (size_t)k->layer_level[b] * nn;
    size_t i = 0;
    while (i < nn && za[i] == zb[i]) i++;
    if (i < nn) continue;
    if (T < 0.0)
      return aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->layer_line[l],
                         "layer '%s' has zero thickness everywhere: its surfaces '%s' and '%s' "
                         "coincide at every node of the mesh; remove the layer, or set "
                         "`option min-thickness` to let it pinch out",
                         m->layer_name[l], m->surface_name[m->layer_top[l]],
                         m->surface_name[m->layer_bottom[l]]);
    return aq_diag_set(d, AQ_ERR_LAYERS, model_path(m), m->layer_line[0],
                       "the model's top surface '%s' and bottom surface '%s' coincide at every "
                       "node: every layer pinches out and the 3D mesh would be empty",
                       m->surface_name[m->layer_top[0]], m->surface_name[m->layer_bottom[nl - 1]]);
  }
  return AQ_OK;
}

/* Each layer surface into its level's row (level rows of distinct layers
 * are distinct, so every surface is evaluated once), then node by node:
 * check crossings, clip, pinch; then the sublayer levels. */
static aq_status fill_stack(const aq_model *m, const aq_mesh2d *mesh, aq_stack *k, aq_diag *d) {
  int32_t nl = m->nlayers, nn = k->nnodes;
  for (int32_t j = 0; j <= nl; j++) {
    aq_status st = aq_surface_eval(m, stack_surface(m, j), mesh, k->z + (size_t)k->layer_level[j] * (size_t)nn, d);
    if (st != AQ_OK) return st;
  }
  double *s = malloc(sizeof(double) * (size_t)(nl + 1));
  unsigned char *thin = malloc((size_t)nl);
  if (!s || !thin) {
    free(s);
    free(thin);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (layer stack)");
  }
  double T = m->has_min_thickness ? m->min_thickness : -1.0;
  if (T >= 0.0 && !(T < INFINITY)) T = INFINITY;
  aq_status st = check_empty_layers(m, k, T, d);
  for (int32_t i = 0; i < nn && st == AQ_OK; i++) st = node_column(m, mesh, k, i, T, s, thin, d);
  free(s);
  free(thin);
  if (st == AQ_OK) fill_sublayers(k);
  return st;
}

aq_status aq_stack_build(const aq_model *m, const aq_mesh2d *mesh, aq_stack **out,
                         aq_diag *d) {
  if (!out) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_stack_build: out is NULL");
  *out = NULL;
  if (!m || !mesh || mesh->nnodes < 0)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_stack_build: bad argument");
  aq_status st = check_layer_list(m, d);
  if (st != AQ_OK) return st;
  aq_stack *k = alloc_stack(m, mesh->nnodes);
  if (!k) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (layer stack)");
  st = fill_stack(m, mesh, k, d);
  if (st != AQ_OK) {
    aq_stack_destroy(k);
    return st;
  }
  *out = k;
  return AQ_OK;
}

aq_status aq_stack_check(const aq_stack *st, aq_diag *d) {
  if (!st || st->nlayers < 1 || st->nlevels < 2)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "stack: empty or NULL");
  if (st->layer_level[0] != 0 || st->layer_level[st->nlayers] != st->nlevels - 1)
    return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "stack: layer levels do not span");
  for (int32_t l = 0; l < st->nlayers; l++) {
    if (st->layer_level[l + 1] <= st->layer_level[l])
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0, "stack: layer %d is empty", (int)l);
    for (int32_t lev = st->layer_level[l]; lev < st->layer_level[l + 1]; lev++)
      if (st->sub_layer[lev] != l || st->sub_index[lev] != lev - st->layer_level[l])
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "stack: sublayer %d has a wrong layer or index", (int)lev);
  }
  size_t nn = (size_t)st->nnodes;
  for (int32_t lev = 0; lev < st->nlevels; lev++)
    for (size_t i = 0; i < nn; i++) {
      double v = st->z[(size_t)lev * nn + i];
      if (!isfinite(v))
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "stack: level %d at node %zu is not finite", (int)lev, i);
      if (lev > 0 && v > st->z[(size_t)(lev - 1) * nn + i])
        return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                           "stack: level %d lies above level %d at node %zu", (int)lev,
                           (int)(lev - 1), i);
    }
  return AQ_OK;
}
