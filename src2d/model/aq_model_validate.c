/* aq_model_validate.c -- semantic checks of a parsed model: names, point
 * references, loops, edges shared by domains, curves, rivers, wells,
 * surfaces and layers.  Geometry is checked by aq_model_geom.c.
 * Also aq_model_check(), the structural checker of a finished model.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"
#include "aq_predicates.h"

/* ======================================================================
 * Semantic checks
 * ==================================================================== */

typedef struct vctx {
  aq_model *m;
  const char *file;
  aq_diag *d;
  int aqmesh_line;
} vctx;

typedef struct named {
  const char *name;
  int32_t ix;
} named;

static int by_name(const void *x, const void *y) {
  const named *a = x, *b = y;
  int c = strcmp(a->name, b->name);
  return c ? c : (a->ix > b->ix) - (a->ix < b->ix);
}

/* Report the first repeated name (at its later statement). */
static aq_status dup_names(vctx *v, char **names, const int32_t *lines, int32_t n,
                           const char *kind) {
  if (n < 2) return AQ_OK;
  named *ix = malloc((size_t)n * sizeof *ix);
  if (!ix) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < n; i++) {
    ix[i].name = names[i];
    ix[i].ix = i;
  }
  qsort(ix, (size_t)n, sizeof *ix, by_name);
  int32_t bad = -1, first = -1;
  for (int32_t i = 1; i < n; i++)
    if (strcmp(ix[i].name, ix[i - 1].name) == 0 && (bad < 0 || ix[i].ix < bad)) {
      bad = ix[i].ix;
      first = ix[i - 1].ix;
    }
  free(ix);
  if (bad < 0) return AQ_OK;
  return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, lines[bad],
                     "duplicate %s name '%s' (first defined on line %d)", kind, names[bad],
                     (int)lines[first]);
}

/* Replace user ids by point indices in a list, reporting unknown ones. */
static aq_status resolve(vctx *v, const aq_hmap *ids, int32_t *pts, int32_t n, int line,
                         const char *what) {
  for (int32_t k = 0; k < n; k++) {
    int32_t ix = aq_hmap_get(ids, (uint64_t)(uint32_t)pts[k]);
    if (ix < 0)
      return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, line, "unknown point id %d in %s",
                         (int)pts[k], what);
    pts[k] = ix;
  }
  return AQ_OK;
}

static aq_status resolve_all(vctx *v) {
  aq_model *m = v->m;
  aq_hmap ids;
  char what[160];
  if (aq_hmap_init(&ids, (size_t)m->npoints) != AQ_OK) return AQ_ERR_NOMEM;
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < m->npoints && !s; i++)
    s = aq_hmap_put(&ids, (uint64_t)(uint32_t)m->point_id[i], i, NULL);
  for (int32_t c = 0; c < m->ncurves && !s; c++)
    s = resolve(v, &ids, m->curve_pts + m->curve_start[c], m->curve_start[c + 1] - m->curve_start[c],
                m->curve_line[c], "curve");
  for (int32_t dm = 0; dm < m->ndomains && !s; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1] && !s; l++) {
      snprintf(what, sizeof what, "loop of domain '%s'", m->domain_name[dm]);
      s = resolve(v, &ids, m->loop_pts + m->loop_start[l], m->loop_start[l + 1] - m->loop_start[l],
                  m->loop_line[l], what);
    }
  for (int32_t r = 0; r < m->nrivers && !s; r++) {
    snprintf(what, sizeof what, "river '%s'", m->river_name[r]);
    s = resolve(v, &ids, m->river_pts + m->river_start[r], m->river_start[r + 1] - m->river_start[r],
                m->river_line[r], what);
  }
  for (int32_t w = 0; w < m->nwells && !s; w++)
    s = resolve(v, &ids, m->well_pt + w, 1, m->well_line[w], "well");
  aq_hmap_free(&ids);
  return s;
}

/* Domains have loops, loops do not repeat points, wells are not loop points. */
static aq_status check_loops(vctx *v) {
  aq_model *m = v->m;
  if (m->ndomains == 0)
    return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, v->aqmesh_line, "the model has no domain");
  for (int32_t dm = 0; dm < m->ndomains; dm++)
    if (m->domain_loop_start[dm + 1] == m->domain_loop_start[dm])
      return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->domain_line[dm],
                         "domain '%s' has no loop", m->domain_name[dm]);
  int32_t *seen = malloc(((size_t)m->npoints + 1) * sizeof *seen);
  if (!seen) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < m->npoints; i++) seen[i] = -1;
  aq_status s = AQ_OK;
  for (int32_t dm = 0; dm < m->ndomains && !s; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1] && !s; l++)
      for (int32_t k = m->loop_start[l]; k < m->loop_start[l + 1]; k++) {
        int32_t p = m->loop_pts[k];
        if (seen[p] == l) {
          s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->loop_line[l],
                          "point %d appears twice in the loop of domain '%s'",
                          (int)m->point_id[p], m->domain_name[dm]);
          break;
        }
        seen[p] = l;
      }
  for (int32_t w = 0; w < m->nwells && !s; w++) {
    int32_t p = m->well_pt[w];
    if (seen[p] >= 0)
      s = aq_diag_set(v->d, AQ_ERR_GEOMETRY, v->file, m->well_line[w],
                      "well point %d lies on a loop (it is a vertex of the loop on line %d); "
                      "a well must be strictly inside a domain",
                      (int)m->point_id[p], (int)m->loop_line[seen[p]]);
  }
  /* a point is a well at most once: reuse `seen` as point -> well index */
  for (int32_t i = 0; i < m->npoints; i++) seen[i] = -1;
  for (int32_t w = 0; w < m->nwells && !s; w++) {
    int32_t p = m->well_pt[w];
    if (seen[p] >= 0)
      s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->well_line[w],
                      "point %d is a well twice (also on line %d)", (int)m->point_id[p],
                      (int)m->well_line[seen[p]]);
    seen[p] = w;
  }
  free(seen);
  return s;
}

static aq_status check_width_edges(vctx *v, const aq_edges *e);

/* Edges: at most two domains, once per domain; curves and rivers on edges. */
static aq_status check_edges(vctx *v) {
  aq_model *m = v->m;
  aq_edges e;
  if (aq_edges_build(m, &e) != AQ_OK) return AQ_ERR_NOMEM;
  aq_status s = AQ_OK;
  const int32_t *id = m->point_id;
  for (int32_t i = 0; i < e.n && !s; i++) {
    int32_t u0 = e.use_start[i], u1 = e.use_start[i + 1];
    for (int32_t u = u0 + 1; u < u1 && !s; u++) {
      int32_t lu = e.use_loop[u], du = e.loop_domain[lu];
      for (int32_t w = u0; w < u && !s; w++)
        if (e.loop_domain[e.use_loop[w]] == du)
          s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->loop_line[lu],
                          "edge %d-%d is used twice by domain '%s' (loops on lines %d and %d)",
                          (int)id[e.a[i]], (int)id[e.b[i]], m->domain_name[du],
                          (int)m->loop_line[e.use_loop[w]], (int)m->loop_line[lu]);
    }
    if (!s && u1 - u0 > 2)
      s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->loop_line[e.use_loop[u0 + 2]],
                      "edge %d-%d is shared by %d domains ('%s', '%s', '%s'%s); an edge "
                      "belongs to at most two domains",
                      (int)id[e.a[i]], (int)id[e.b[i]], (int)(u1 - u0),
                      m->domain_name[e.loop_domain[e.use_loop[u0]]],
                      m->domain_name[e.loop_domain[e.use_loop[u0 + 1]]],
                      m->domain_name[e.loop_domain[e.use_loop[u0 + 2]]], u1 - u0 > 3 ? ", ..." : "");
  }
  /* curves: consecutive pairs are loop edges, each edge in one curve only */
  int32_t *curved = NULL;
  if (!s && m->ncurves) {
    curved = malloc(((size_t)e.n + 1) * sizeof *curved);
    if (!curved) s = AQ_ERR_NOMEM;
    for (int32_t i = 0; i < e.n && !s; i++) curved[i] = -1;
  }
  for (int32_t c = 0; c < m->ncurves && !s; c++)
    for (int32_t k = m->curve_start[c]; k + 1 < m->curve_start[c + 1] && !s; k++) {
      int32_t p = m->curve_pts[k], q = m->curve_pts[k + 1];
      int32_t ed = p == q ? -1 : aq_hmap_get(&e.map, aq_edge_key(p, q));
      if (ed < 0)
        s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->curve_line[c],
                        "curve: %d-%d is not an edge of any loop", (int)id[p], (int)id[q]);
      else if (curved[ed] >= 0)
        s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->curve_line[c],
                        "edge %d-%d is in two curves (lines %d and %d)", (int)id[p], (int)id[q],
                        (int)m->curve_line[curved[ed]], (int)m->curve_line[c]);
      else
        curved[ed] = c;
    }
  free(curved);
  /* rivers: every edge is an interface between exactly two domains */
  for (int32_t r = 0; r < m->nrivers && !s; r++)
    for (int32_t k = m->river_start[r]; k + 1 < m->river_start[r + 1] && !s; k++) {
      int32_t p = m->river_pts[k], q = m->river_pts[k + 1];
      int32_t ed = p == q ? -1 : aq_hmap_get(&e.map, aq_edge_key(p, q));
      int32_t nd = ed < 0 ? 0 : e.use_start[ed + 1] - e.use_start[ed];
      if (nd != 2)
        s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->river_line[r],
                        "edge %d-%d of river '%s' is not an interface edge shared by two "
                        "domains (%s)",
                        (int)id[p], (int)id[q], m->river_name[r],
                        ed < 0 ? "it is no loop edge" : "it is on one domain only");
    }
  if (!s) s = check_width_edges(v, &e);
  aq_edges_free(&e);
  return s;
}

/* A river with a width replaces its centreline edges by its banks, so no
 * other river can follow them: such a river would lie inside the strip,
 * on an edge the mesh no longer has. */
static aq_status check_width_edges(vctx *v, const aq_edges *e) {
  aq_model *m = v->m;
  int any = 0;
  for (int32_t r = 0; r < m->nrivers; r++) any |= m->river_width[r] > 0;
  if (!any) return AQ_OK;
  int32_t *widened = malloc(((size_t)e->n + 1) * sizeof *widened);
  if (!widened) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < e->n; i++) widened[i] = -1;
  aq_status s = AQ_OK;
  for (int pass = 0; pass < 2 && !s; pass++) /* the width rivers' edges first */
    for (int32_t r = 0; r < m->nrivers && !s; r++) {
      if ((m->river_width[r] > 0) != (pass == 0)) continue;
      for (int32_t k = m->river_start[r]; k + 1 < m->river_start[r + 1] && !s; k++) {
        int32_t p = m->river_pts[k], q = m->river_pts[k + 1];
        int32_t ed = aq_hmap_get(&e->map, aq_edge_key(p, q)), w = ed < 0 ? -1 : widened[ed];
        if (w >= 0 && w != r)
          s = aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->river_line[r],
                          "edge %d-%d of river '%s' is also in river '%s' (line %d), whose width "
                          "replaces it by the river's banks; a river cannot follow a river with a width",
                          (int)m->point_id[p], (int)m->point_id[q], m->river_name[r], m->river_name[w],
                          (int)m->river_line[w]);
        else if (pass == 0 && ed >= 0)
          widened[ed] = r;
      }
    }
  free(widened);
  return s;
}

/* Join the model file's folder and a relative path. */
static char *resolve_path(const char *model, const char *rel) {
  const char *slash = strrchr(model, '/');
  size_t dl = (rel[0] == '/' || !slash) ? 0 : (size_t)(slash - model) + 1;
  if (strcmp(model, "<string>") == 0) dl = 0;
  char *s = malloc(dl + strlen(rel) + 1);
  if (!s) return NULL;
  memcpy(s, model, dl);
  strcpy(s + dl, rel);
  return s;
}

static aq_status check_surfaces_layers(vctx *v, aq_model_build *b) {
  aq_model *m = v->m;
  for (int32_t i = 0; i < m->nsurfaces; i++) {
    if (m->surface_kind[i] != AQ_SURF_RASTER) continue;
    char *full = resolve_path(v->file, m->surface_path[i]);
    if (!full) return AQ_ERR_NOMEM;
    free(m->surface_path[i]);
    m->surface_path[i] = full;
    FILE *f = fopen(full, "rb");
    if (!f)
      return aq_diag_set(v->d, AQ_ERR_IO, v->file, m->surface_line[i],
                         "raster file '%s' of surface '%s' cannot be opened", full,
                         m->surface_name[i]);
    fclose(f);
  }
  for (int32_t l = 0; l < m->nlayers; l++) {
    const char *nm[2] = {b->layer_top_name[l], b->layer_bottom_name[l]};
    int32_t *dst[2] = {&m->layer_top[l], &m->layer_bottom[l]};
    for (int t = 0; t < 2; t++) {
      *dst[t] = -1;
      for (int32_t i = 0; i < m->nsurfaces; i++)
        if (strcmp(m->surface_name[i], nm[t]) == 0) *dst[t] = i;
      if (*dst[t] < 0)
        return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->layer_line[l],
                           "layer '%s' names unknown surface '%s'", m->layer_name[l], nm[t]);
    }
    if (m->layer_top[l] == m->layer_bottom[l])
      return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->layer_line[l],
                         "layer '%s' has the same surface '%s' as top and bottom",
                         m->layer_name[l], nm[0]);
    if (l > 0 && m->layer_top[l] != m->layer_bottom[l - 1])
      return aq_diag_set(v->d, AQ_ERR_MODEL, v->file, m->layer_line[l],
                         "layers are not chained: layer '%s' has top '%s' but the layer above "
                         "('%s') has bottom '%s'",
                         m->layer_name[l], nm[0], m->layer_name[l - 1],
                         b->layer_bottom_name[l - 1]);
  }
  return AQ_OK;
}

aq_status aq_model_validate_(aq_model_build *b, aq_diag *d) {
  vctx v = {b->m, b->file, d, b->aqmesh_line};
  aq_model *m = b->m;
  aq_status s;
  if ((s = dup_names(&v, m->domain_name, m->domain_line, m->ndomains, "domain")) ||
      (s = dup_names(&v, m->surface_name, m->surface_line, m->nsurfaces, "surface")) ||
      (s = dup_names(&v, m->layer_name, m->layer_line, m->nlayers, "layer")) ||
      (s = dup_names(&v, m->river_name, m->river_line, m->nrivers, "river")) ||
      (s = resolve_all(&v)) || (s = check_loops(&v)) || (s = check_edges(&v)) ||
      (s = aq_model_check_hydro_(m, b->file, d)) || (s = check_surfaces_layers(&v, b)))
    return s;
  if ((s = aq_model_geom_check_(m, b->file, d))) return s;
  if ((s = aq_model_check_spacings_(m, b->file, d))) return s;
  return aq_model_check(m, d);
}

/* ======================================================================
 * Structural checker
 * ==================================================================== */

static aq_status bad(aq_diag *d, const aq_model *m, const char *what) {
  return aq_diag_set(d, AQ_ERR_INTERNAL, m ? m->path : NULL, 0, "model check: %s", what);
}

static int csr_ok(const int32_t *start, int32_t n, int32_t min_len) {
  if (!start || start[0] != 0) return 0;
  for (int32_t i = 0; i < n; i++)
    if (start[i + 1] - start[i] < min_len) return 0;
  return 1;
}

static int idx_ok(const int32_t *v, int32_t n, int32_t lim) {
  for (int32_t i = 0; i < n; i++)
    if (v[i] < 0 || v[i] >= lim) return 0;
  return 1;
}

aq_status aq_model_check(const aq_model *m, aq_diag *d) {
  if (!m) return bad(d, m, "NULL model");
  if (m->npoints < 0 || m->ndomains < 1 || m->nloops < m->ndomains) return bad(d, m, "counts");
  for (int32_t i = 0; i < m->npoints; i++)
    if (!(m->point_spacing[i] > 0) || m->point_id[i] < 1) return bad(d, m, "point id or spacing");
  if (!csr_ok(m->curve_start, m->ncurves, 3) ||
      !idx_ok(m->curve_pts, m->curve_start[m->ncurves], m->npoints))
    return bad(d, m, "curve lists");
  if (!csr_ok(m->domain_loop_start, m->ndomains, 1) ||
      m->domain_loop_start[m->ndomains] != m->nloops)
    return bad(d, m, "domain loop ranges");
  if (!csr_ok(m->loop_start, m->nloops, 3) ||
      !idx_ok(m->loop_pts, m->loop_start[m->nloops], m->npoints))
    return bad(d, m, "loop lists");
  if (!csr_ok(m->river_start, m->nrivers, 2) ||
      !idx_ok(m->river_pts, m->river_start[m->nrivers], m->npoints))
    return bad(d, m, "river lists");
  for (int32_t r = 0; r < m->nrivers; r++)
    if (m->river_width[r] < 0) return bad(d, m, "river width");
  if (!csr_ok(m->boundary_start, m->nboundaries, 2) ||
      !idx_ok(m->boundary_pts, m->boundary_start[m->nboundaries], m->npoints))
    return bad(d, m, "boundary lists");
  for (int32_t i = 0; i < m->nmatprops; i++)
    if (!(m->matprop_k[i] > 0) || !(m->matprop_k33[i] > 0)) return bad(d, m, "material conductivity");
  if (!idx_ok(m->well_pt, m->nwells, m->npoints) || !idx_ok(m->well_domain, m->nwells, m->ndomains))
    return bad(d, m, "wells");
  if (!idx_ok(m->layer_top, m->nlayers, m->nsurfaces) ||
      !idx_ok(m->layer_bottom, m->nlayers, m->nsurfaces))
    return bad(d, m, "layer surfaces");
  for (int32_t l = 0; l < m->nlayers; l++)
    if (m->layer_sublayers[l] < 1 || (l > 0 && m->layer_top[l] != m->layer_bottom[l - 1]))
      return bad(d, m, "layer stack");
  for (int32_t i = 0; i < m->nsurfaces; i++)
    if ((m->surface_kind[i] == AQ_SURF_RASTER) != (m->surface_path[i] != NULL))
      return bad(d, m, "surface path");
  for (int32_t dm = 0; dm < m->ndomains; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) {
      int want = l == m->domain_loop_start[dm] ? 1 : -1;
      if (aq_loop_orientation(m, l) != want)
        return bad(d, m, "loop orientation (outer loops CCW, holes CW)");
    }
  /* an edge has at most two users, and two users run it in opposite directions */
  aq_edges e;
  if (aq_edges_build(m, &e) != AQ_OK)
    return aq_diag_set(d, AQ_ERR_NOMEM, m->path, 0, "model check: out of memory");
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < e.n && !s; i++) {
    int32_t u0 = e.use_start[i], nu = e.use_start[i + 1] - u0;
    if (nu > 2 || (nu == 2 && e.use_fwd[u0] == e.use_fwd[u0 + 1]))
      s = bad(d, m, "interface edge with more than two users or the same direction twice");
  }
  aq_edges_free(&e);
  return s;
}
