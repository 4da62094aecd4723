/* aq_import_ogr.c -- see aq_import_ogr.h.  GDAL's plain C API (gdal.h,
 * ogr_api.h, ogr_srs_api.h); GDAL's own messages are silenced (the library
 * prints nothing) and their text goes into the diagnostics. */
#include "aq_import_ogr.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

aq_status aq_import_log(char ***log, int32_t *n, const char *fmt, ...) {
  char buf[1024];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(buf, sizeof buf, fmt, ap);
  va_end(ap);
  char **nl = realloc(*log, ((size_t)*n + 1) * sizeof *nl);
  if (!nl) return AQ_ERR_NOMEM;
  *log = nl;
  nl[*n] = malloc(strlen(buf) + 1);
  if (!nl[*n]) return AQ_ERR_NOMEM;
  strcpy(nl[(*n)++], buf);
  return AQ_OK;
}

static void free_lines(aq_import_lines *l) {
  for (int32_t i = 0; i < l->n; i++) free(l->name[i]);
  free(l->name);
  free(l->fid);
  free(l->value);
  free(l->start);
  free(l->xy);
}

void aq_import_data_free(aq_import_data *g) {
  for (int32_t i = 0; i < g->nparts; i++) free(g->part_name[i]);
  free(g->part_name);
  free(g->part_fid);
  free(g->part_spacing);
  free(g->part_material);
  free(g->part_ring_start);
  free(g->ring_start);
  free(g->xy);
  free_lines(&g->rivers);
  free_lines(&g->boundaries);
  free(g->well_fid);
  free(g->well_xy);
  free(g->crs);
  for (int32_t i = 0; i < g->nlog; i++) free(g->log[i]);
  free(g->log);
  memset(g, 0, sizeof *g);
}

#ifdef AQ_HAVE_GDAL
#include "aq_gdal.h"

/* Grow a[] (element size es) to hold n items; capacities double. */
static int grow(void **a, size_t es, int32_t n, int32_t *cap) {
  if (n <= *cap) return 0;
  int32_t nc = *cap ? *cap : 64;
  while (nc < n) nc *= 2;
  void *na = realloc(*a, (size_t)nc * es);
  if (!na) return 1;
  *a = na;
  *cap = nc;
  return 0;
}
#define GROW(a, n, cap) grow((void **)&(a), sizeof *(a), (n), &(cap))

/* ---- layers and CRS ------------------------------------------------------ */

typedef struct src {
  const char *path;
  GDALDatasetH ds;
  OGRLayerH lyr;
  OGRCoordinateTransformationH ct; /* NULL: same CRS as the model */
} src;

static void src_close(src *s) {
  if (s->ct) OCTDestroyCoordinateTransformation(s->ct);
  if (s->ds) GDALClose(s->ds);
  s->ds = NULL;
  s->ct = NULL;
}

static aq_status open_layer(src *s, const char *path, const char *layer, aq_diag *d) {
  memset(s, 0, sizeof *s);
  s->path = path;
  s->ds = GDALOpenEx(path, GDAL_OF_VECTOR | GDAL_OF_READONLY, NULL, NULL, NULL);
  if (!s->ds)
    return aq_diag_set(d, AQ_ERR_IO, path, 0, "GDAL cannot open it as vector data (%.300s)",
                       CPLGetLastErrorMsg());
  s->lyr = layer ? GDALDatasetGetLayerByName(s->ds, layer) : GDALDatasetGetLayer(s->ds, 0);
  if (!s->lyr)
    return aq_diag_set(d, AQ_ERR_MODEL, path, 0, "no layer '%s' (it has %d layer(s))",
                       layer ? layer : "", GDALDatasetGetLayerCount(s->ds));
  return AQ_OK;
}

/* A short name of a CRS for messages. */
static const char *crs_name(OGRSpatialReferenceH h, char *buf, size_t n) {
  const char *a = OSRGetAuthorityName(h, NULL), *c = OSRGetAuthorityCode(h, NULL);
  if (a && c) snprintf(buf, n, "%s:%s", a, c);
  else snprintf(buf, n, "'%s'", OSRGetName(h) ? OSRGetName(h) : "unnamed");
  return buf;
}

/* The transformation from s's CRS to the model's `to` (none when equal or
 * when the layer has no CRS: it is taken to be in the model's). */
static aq_status transform_for(src *s, OGRSpatialReferenceH to, aq_import_data *g, aq_diag *d) {
  OGRSpatialReferenceH from = OGR_L_GetSpatialRef(s->lyr);
  char b1[128], b2[128];
  if (!to || !from) {
    if (to && aq_import_log(&g->log, &g->nlog, "%s: no CRS; taken to be the zones' %s", s->path,
                            crs_name(to, b2, sizeof b2)))
      return AQ_ERR_NOMEM;
    return AQ_OK;
  }
  if (OSRIsSame(from, to)) return AQ_OK;
  OGRSpatialReferenceH f = OSRClone(from);
  OSRSetAxisMappingStrategy(f, OAMS_TRADITIONAL_GIS_ORDER);
  s->ct = OCTNewCoordinateTransformation(f, to);
  OSRDestroySpatialReference(f);
  if (!s->ct)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, s->path, 0, "GDAL cannot transform %s to %s (%.300s)",
                       crs_name(from, b1, sizeof b1), crs_name(to, b2, sizeof b2),
                       CPLGetLastErrorMsg());
  return aq_import_log(&g->log, &g->nlog, "%s: reprojected from %s to %s", s->path,
                       crs_name(from, b1, sizeof b1), crs_name(to, b2, sizeof b2))
             ? AQ_ERR_NOMEM : AQ_OK;
}

/* The model's CRS: --crs, else the zones'; a geographic one is refused. */
static aq_status model_crs(const aq_import_opts *o, src *z, OGRSpatialReferenceH *to,
                           aq_import_data *g, aq_diag *d) {
  OGRSpatialReferenceH zs = OGR_L_GetSpatialRef(z->lyr);
  *to = NULL;
  if (!o->crs && !zs)
    return aq_import_log(&g->log, &g->nlog, "%s: no CRS; the model gets no crs statement",
                         z->path) ? AQ_ERR_NOMEM : AQ_OK;
  *to = o->crs ? OSRNewSpatialReference(NULL) : OSRClone(zs);
  if (!*to) return AQ_ERR_NOMEM;
  if (o->crs && OSRSetFromUserInput(*to, o->crs) != OGRERR_NONE)
    return aq_diag_set(d, AQ_ERR_MODEL, NULL, 0, "--crs: GDAL does not know '%s' (%.300s)",
                       o->crs, CPLGetLastErrorMsg());
  OSRSetAxisMappingStrategy(*to, OAMS_TRADITIONAL_GIS_ORDER);
  char b[128];
  if (OSRIsGeographic(*to))
    return aq_diag_set(d, AQ_ERR_MODEL, o->crs ? NULL : z->path, 0,
                       "the CRS %s is geographic (degrees): aqmesh meshes in lengths; give a "
                       "projected CRS to reproject to with --crs (e.g. the UTM zone of the data, "
                       "--crs EPSG:326NN)", crs_name(*to, b, sizeof b));
  if (OSRAutoIdentifyEPSG(*to) == OGRERR_NONE || OSRGetAuthorityCode(*to, NULL)) {
    const char *a = OSRGetAuthorityName(*to, NULL), *c = OSRGetAuthorityCode(*to, NULL);
    if (a && c) {
      g->crs = malloc(strlen(a) + strlen(c) + 2);
      if (!g->crs) return AQ_ERR_NOMEM;
      sprintf(g->crs, "%s:%s", a, c);
      return transform_for(z, *to, g, d);
    }
  }
  char *w = NULL;
  if (OSRExportToWkt(*to, &w) != OGRERR_NONE || !w || strchr(w, '#') || strchr(w, '\n')) {
    CPLFree(w);
    return aq_diag_set(d, AQ_ERR_MODEL, z->path, 0, "its CRS cannot be written as a one-line WKT");
  }
  g->crs = malloc(strlen(w) + 1);
  if (g->crs) strcpy(g->crs, w);
  CPLFree(w);
  if (!g->crs) return AQ_ERR_NOMEM;
  return transform_for(z, *to, g, d);
}

/* The feature's geometry, linear and in the model's CRS (caller destroys). */
static OGRGeometryH geometry(const src *s, OGRFeatureH f) {
  OGRGeometryH g0 = OGR_F_GetGeometryRef(f);
  if (!g0) return NULL;
  OGRGeometryH g = OGR_GT_IsNonLinear(OGR_G_GetGeometryType(g0)) ? OGR_G_GetLinearGeometry(g0, 0, NULL)
                                                                   : OGR_G_Clone(g0);
  if (g && s->ct && OGR_G_Transform(g, s->ct) != OGRERR_NONE) {
    OGR_G_DestroyGeometry(g);
    return NULL;
  }
  return g;
}

static aq_status field_index(const src *s, const char *name, int *idx, aq_diag *d) {
  *idx = -1;
  if (!name) return AQ_OK;
  *idx = OGR_FD_GetFieldIndex(OGR_L_GetLayerDefn(s->lyr), name);
  if (*idx < 0)
    return aq_diag_set(d, AQ_ERR_MODEL, s->path, 0, "the layer '%s' has no field '%s'",
                       OGR_L_GetName(s->lyr), name);
  return AQ_OK;
}

static char *field_string(OGRFeatureH f, int idx) {
  if (idx < 0 || !OGR_F_IsFieldSetAndNotNull(f, idx)) return NULL;
  const char *v = OGR_F_GetFieldAsString(f, idx);
  char *c = malloc(strlen(v) + 1);
  if (c) strcpy(c, v);
  return c;
}

static double field_double(OGRFeatureH f, int idx) {
  if (idx < 0 || !OGR_F_IsFieldSetAndNotNull(f, idx)) return NAN;
  return OGR_F_GetFieldAsDouble(f, idx);
}

/* ---- zones --------------------------------------------------------------- */

typedef struct zcap {
  int32_t parts, rings, pts;
} zcap;

static aq_status add_ring(aq_import_data *g, zcap *c, OGRGeometryH ring) {
  int n = OGR_G_GetPointCount(ring);
  if (n > 1 && OGR_G_GetX(ring, 0) == OGR_G_GetX(ring, n - 1) &&
      OGR_G_GetY(ring, 0) == OGR_G_GetY(ring, n - 1))
    n--; /* the closing point */
  int32_t k = g->ring_start[g->nrings];
  if (GROW(g->xy, 2 * (k + n), c->pts) || GROW(g->ring_start, g->nrings + 2, c->rings))
    return AQ_ERR_NOMEM;
  for (int i = 0; i < n; i++) {
    g->xy[2 * (k + i)] = OGR_G_GetX(ring, i);
    g->xy[2 * (k + i) + 1] = OGR_G_GetY(ring, i);
  }
  g->ring_start[++g->nrings] = k + n;
  return AQ_OK;
}

static aq_status add_polygon(aq_import_data *g, zcap *c, OGRGeometryH poly, int64_t fid,
                             int32_t mat, double sp, const char *name) {
  int32_t p = g->nparts;
  if (GROW(g->part_fid, p + 1, c->parts)) return AQ_ERR_NOMEM;
  /* the other part arrays follow part_fid's capacity */
  void *a = realloc(g->part_material, (size_t)c->parts * sizeof *g->part_material);
  if (!a) return AQ_ERR_NOMEM;
  g->part_material = a;
  if (!(a = realloc(g->part_spacing, (size_t)c->parts * sizeof *g->part_spacing))) return AQ_ERR_NOMEM;
  g->part_spacing = a;
  if (!(a = realloc(g->part_name, (size_t)c->parts * sizeof *g->part_name))) return AQ_ERR_NOMEM;
  g->part_name = a;
  if (!(a = realloc(g->part_ring_start, ((size_t)c->parts + 1) * sizeof *g->part_ring_start)))
    return AQ_ERR_NOMEM;
  g->part_ring_start = a;
  g->part_fid[p] = fid;
  g->part_material[p] = mat;
  g->part_spacing[p] = sp;
  g->part_name[p] = NULL;
  if (name && !(g->part_name[p] = malloc(strlen(name) + 1))) return AQ_ERR_NOMEM;
  if (name) strcpy(g->part_name[p], name);
  g->part_ring_start[p] = g->nrings;
  g->nparts++;
  for (int i = 0; i < OGR_G_GetGeometryCount(poly); i++) {
    aq_status s = add_ring(g, c, OGR_G_GetGeometryRef(poly, i));
    if (s) return s;
  }
  g->part_ring_start[g->nparts] = g->nrings;
  return AQ_OK;
}

static aq_status read_zones(const aq_import_opts *o, src *z, aq_import_data *g, aq_diag *d) {
  int imat, iname, isp;
  aq_status s;
  if ((s = field_index(z, o->material_field, &imat, d)) || (s = field_index(z, o->name_field, &iname, d)) ||
      (s = field_index(z, o->spacing_field, &isp, d)))
    return s;
  zcap c = {0, 0, 0};
  g->ring_start = malloc(64 * sizeof *g->ring_start);
  if (!g->ring_start) return AQ_ERR_NOMEM;
  c.rings = 64;
  g->ring_start[0] = 0;
  OGR_L_ResetReading(z->lyr);
  OGRFeatureH f;
  while (!s && (f = OGR_L_GetNextFeature(z->lyr))) {
    int64_t fid = OGR_F_GetFID(f);
    g->features++;
    int32_t mat = imat >= 0 ? OGR_F_GetFieldAsInteger(f, imat) : g->features;
    double sp = field_double(f, isp);
    char *name = field_string(f, iname);
    OGRGeometryH geom = geometry(z, f);
    OGRwkbGeometryType t = geom ? wkbFlatten(OGR_G_GetGeometryType(geom)) : wkbUnknown;
    if (t == wkbPolygon) s = add_polygon(g, &c, geom, fid, mat, sp, name);
    else if (t == wkbMultiPolygon)
      for (int i = 0; i < OGR_G_GetGeometryCount(geom) && !s; i++)
        s = add_polygon(g, &c, OGR_G_GetGeometryRef(geom, i), fid, mat, sp, name);
    else
      s = aq_diag_set(d, AQ_ERR_MODEL, z->path, 0, "zone feature %lld has no polygon geometry (%s)",
                      (long long)fid, geom ? OGRGeometryTypeToName(t) : "none or not transformable");
    if (geom) OGR_G_DestroyGeometry(geom);
    free(name);
    OGR_F_Destroy(f);
  }
  if (!s && g->nparts == 0) s = aq_diag_set(d, AQ_ERR_MODEL, z->path, 0, "no zone polygons in it");
  return s;
}

/* ---- lines and points ------------------------------------------------------ */

static aq_status add_line(aq_import_lines *l, int32_t *cap, int32_t *capxy, OGRGeometryH line,
                          int64_t fid, const char *name, double value) {
  int n = OGR_G_GetPointCount(line);
  if (n < 2) return AQ_OK;
  if (GROW(l->fid, l->n + 1, *cap)) return AQ_ERR_NOMEM;
  void *a;
  if (!(a = realloc(l->name, (size_t)*cap * sizeof *l->name))) return AQ_ERR_NOMEM;
  l->name = a;
  if (!(a = realloc(l->value, (size_t)*cap * sizeof *l->value))) return AQ_ERR_NOMEM;
  l->value = a;
  if (!(a = realloc(l->start, ((size_t)*cap + 1) * sizeof *l->start))) return AQ_ERR_NOMEM;
  l->start = a;
  if (l->n == 0) l->start[0] = 0;
  int32_t k = l->start[l->n];
  if (GROW(l->xy, 2 * (k + n), *capxy)) return AQ_ERR_NOMEM;
  for (int i = 0; i < n; i++) {
    l->xy[2 * (k + i)] = OGR_G_GetX(line, i);
    l->xy[2 * (k + i) + 1] = OGR_G_GetY(line, i);
  }
  l->fid[l->n] = fid;
  l->value[l->n] = value;
  l->name[l->n] = NULL;
  if (name && (l->name[l->n] = malloc(strlen(name) + 1))) strcpy(l->name[l->n], name);
  l->start[++l->n] = k + n;
  return AQ_OK;
}

static aq_status read_lines(src *s0, const char *name_field, const char *value_field,
                            aq_import_lines *l, aq_diag *d) {
  int iname, ival;
  aq_status s;
  if ((s = field_index(s0, name_field, &iname, d)) || (s = field_index(s0, value_field, &ival, d)))
    return s;
  int32_t cap = 0, capxy = 0;
  OGRFeatureH f;
  OGR_L_ResetReading(s0->lyr);
  while (!s && (f = OGR_L_GetNextFeature(s0->lyr))) {
    int64_t fid = OGR_F_GetFID(f);
    l->features++;
    char *name = field_string(f, iname);
    double v = field_double(f, ival);
    OGRGeometryH geom = geometry(s0, f);
    OGRwkbGeometryType t = geom ? wkbFlatten(OGR_G_GetGeometryType(geom)) : wkbUnknown;
    if (t == wkbLineString) s = add_line(l, &cap, &capxy, geom, fid, name, v);
    else if (t == wkbMultiLineString)
      for (int i = 0; i < OGR_G_GetGeometryCount(geom) && !s; i++)
        s = add_line(l, &cap, &capxy, OGR_G_GetGeometryRef(geom, i), fid, name, v);
    else
      s = aq_diag_set(d, AQ_ERR_MODEL, s0->path, 0, "feature %lld has no line geometry (%s)",
                      (long long)fid, geom ? OGRGeometryTypeToName(t) : "none or not transformable");
    if (geom) OGR_G_DestroyGeometry(geom);
    free(name);
    OGR_F_Destroy(f);
  }
  return s;
}

static aq_status read_wells(src *w, aq_import_data *g, aq_diag *d) {
  int32_t cap = 0, capxy = 0;
  aq_status s = AQ_OK;
  OGRFeatureH f;
  OGR_L_ResetReading(w->lyr);
  while (!s && (f = OGR_L_GetNextFeature(w->lyr))) {
    int64_t fid = OGR_F_GetFID(f);
    g->well_features++;
    OGRGeometryH geom = geometry(w, f);
    OGRwkbGeometryType t = geom ? wkbFlatten(OGR_G_GetGeometryType(geom)) : wkbUnknown;
    int np = t == wkbPoint ? 1 : t == wkbMultiPoint ? OGR_G_GetGeometryCount(geom) : 0;
    if (np == 0)
      s = aq_diag_set(d, AQ_ERR_MODEL, w->path, 0, "well feature %lld has no point geometry",
                      (long long)fid);
    for (int i = 0; i < np && !s; i++) {
      OGRGeometryH p = t == wkbPoint ? geom : OGR_G_GetGeometryRef(geom, i);
      if (GROW(g->well_fid, g->nwells + 1, cap) || GROW(g->well_xy, 2 * (g->nwells + 1), capxy)) {
        s = AQ_ERR_NOMEM;
        break;
      }
      g->well_fid[g->nwells] = fid;
      g->well_xy[2 * g->nwells] = OGR_G_GetX(p, 0);
      g->well_xy[2 * g->nwells + 1] = OGR_G_GetY(p, 0);
      g->nwells++;
    }
    if (geom) OGR_G_DestroyGeometry(geom);
    OGR_F_Destroy(f);
  }
  return s;
}

/* One of the other layers: open, transform, read. */
static aq_status read_other(const char *path, const char *layer, OGRSpatialReferenceH to, int kind,
                            const aq_import_opts *o, aq_import_data *g, aq_diag *d) {
  src s0;
  aq_status s = open_layer(&s0, path, layer, d);
  if (!s) s = transform_for(&s0, to, g, d);
  if (!s && kind == 0) s = read_lines(&s0, o->river_name_field, o->width_field, &g->rivers, d);
  if (!s && kind == 1)
    s = read_lines(&s0, o->boundary_name_field, o->head_field ? o->head_field : "head",
                   &g->boundaries, d);
  if (!s && kind == 2) s = read_wells(&s0, g, d);
  src_close(&s0);
  return s;
}

aq_status aq_import_read(const aq_import_opts *o, aq_import_data *g, aq_diag *d) {
  memset(g, 0, sizeof *g);
  aq_status ls = aq_gdal_load(d);
  if (ls) return ls;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  src z;
  OGRSpatialReferenceH to = NULL;
  aq_status s = open_layer(&z, o->zones, o->layer, d);
  if (!s) s = model_crs(o, &z, &to, g, d);
  if (!s) s = read_zones(o, &z, g, d);
  src_close(&z);
  if (!s && o->rivers) s = read_other(o->rivers, o->river_layer, to, 0, o, g, d);
  if (!s && o->boundaries) s = read_other(o->boundaries, o->boundary_layer, to, 1, o, g, d);
  if (!s && o->wells) s = read_other(o->wells, o->well_layer, to, 2, o, g, d);
  if (to) OSRDestroySpatialReference(to);
  CPLPopErrorHandler();
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, NULL, 0, "out of memory reading the GIS data");
  return s;
}

#else /* no GDAL */

aq_status aq_import_read(const aq_import_opts *o, aq_import_data *g, aq_diag *d) {
  memset(g, 0, sizeof *g);
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, o ? o->zones : NULL, 0,
                     "built without GDAL: aqmesh import needs it (AQ_WITH_GDAL=ON)");
}
#endif
