/* aq_import_raster.c -- see aq_import_raster.h. */
#include "aq_import_raster.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import_ogr.h"

/* The tokens of a surface raster line: name (buffer of nn bytes) and path
 * (np bytes). */
static int parse_line(const char *line, char *name, size_t nn, char *path, size_t np) {
  char kw[16], kind[16], rest[8];
  char fmt[64];
  snprintf(fmt, sizeof fmt, "%%15s %%%zus %%15s %%%zus %%7s", nn - 1, np - 1);
  int k = sscanf(line, fmt, kw, name, kind, path, rest);
  if (k < 4 || strcmp(kw, "surface") || strcmp(kind, "raster")) return 0;
  return k == 4 || rest[0] == '#';
}

#ifdef AQ_HAVE_GDAL
#include "aq_gdal.h"

/* Folder of path with a trailing '/', or "" (into buf). */
static void folder_of(const char *path, char *buf, size_t n) {
  const char *sl = strrchr(path, '/');
  size_t k = sl ? (size_t)(sl - path) + 1 : 0;
  if (k >= n) k = n - 1;
  memcpy(buf, path, k);
  buf[k] = '\0';
}

/* 1 if the raster has a CRS and it is not crs. */
static int differs(GDALDatasetH ds, const char *crs) {
  const char *wkt = GDALGetProjectionRef(ds);
  if (!wkt || !wkt[0]) return 0;
  OGRSpatialReferenceH a = OSRNewSpatialReference(NULL), b = OSRNewSpatialReference(NULL);
  int diff = a && b && OSRSetFromUserInput(a, wkt) == OGRERR_NONE &&
             OSRSetFromUserInput(b, crs) == OGRERR_NONE && !OSRIsSame(a, b);
  if (a) OSRDestroySpatialReference(a);
  if (b) OSRDestroySpatialReference(b);
  return diff;
}

static aq_status warp(GDALDatasetH src, const char *dst, const char *crs, aq_diag *d) {
  char *argv[] = {"-t_srs", (char *)crs, "-r", "bilinear", "-of", "GTiff", "-overwrite", NULL};
  GDALWarpAppOptions *o = GDALWarpAppOptionsNew(argv, NULL);
  if (!o) return aq_diag_set(d, AQ_ERR_EXTERNAL, dst, 0, "GDAL warp options refused");
  int bad = 0;
  GDALDatasetH out = GDALWarp(dst, NULL, 1, &src, o, &bad);
  GDALWarpAppOptionsFree(o);
  if (!out || bad) {
    if (out) GDALClose(out);
    return aq_diag_set(d, AQ_ERR_EXTERNAL, dst, 0, "GDAL could not reproject the raster (%.300s)",
                       CPLGetLastErrorMsg());
  }
  GDALClose(out);
  return AQ_OK;
}

aq_status aq_import_raster_line(const char *line, const char *model, const char *crs, char **out,
                                char ***log, int32_t *nlog, aq_diag *d) {
  *out = NULL;
  char name[256], path[1024], dir[1024], full[2304], dst[2304], stem[1024];
  if (!crs || !parse_line(line, name, sizeof name, path, sizeof path)) return AQ_OK;
  folder_of(model, dir, sizeof dir);
  snprintf(full, sizeof full, "%s%s", path[0] == '/' ? "" : dir, path);
  aq_status ls = aq_gdal_load(d);
  if (ls) return ls;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDatasetH ds = GDALOpen(full, GA_ReadOnly);
  aq_status s = ds ? AQ_OK : aq_diag_set(d, AQ_ERR_IO, full, 0, "GDAL cannot open the raster");
  if (!s && differs(ds, crs)) {
    const char *base = strrchr(path, '/') ? strrchr(path, '/') + 1 : path;
    snprintf(stem, sizeof stem, "%s", base);
    char *dot = strrchr(stem, '.');
    if (dot) *dot = '\0';
    char tag[64];
    snprintf(tag, sizeof tag, "%s", crs);
    for (char *c = tag; *c; c++)
      if (*c == ':' || *c == '/' || *c == ' ' || *c == '"' || *c == '[') *c = '_';
    if (strlen(tag) > 20) snprintf(tag, sizeof tag, "model_crs");
    snprintf(dst, sizeof dst, "%s%s_%s.tif", dir, stem, tag);
    s = warp(ds, dst, crs, d);
    size_t n = strlen(name) + strlen(stem) + strlen(tag) + 32;
    if (!s && !(*out = malloc(n))) s = AQ_ERR_NOMEM;
    if (!s) snprintf(*out, n, "surface %s raster %s_%s.tif\n", name, stem, tag);
    if (!s && aq_import_log(log, nlog, "%s: reprojected to %s into %s", full, crs, dst)) s = AQ_ERR_NOMEM;
  }
  if (ds) GDALClose(ds);
  CPLPopErrorHandler();
  return s;
}

#else

aq_status aq_import_raster_line(const char *line, const char *model, const char *crs, char **out,
                                char ***log, int32_t *nlog, aq_diag *d) {
  char name[256], path[1024];
  (void)model;
  (void)log;
  (void)nlog;
  *out = NULL;
  if (!crs || !parse_line(line, name, sizeof name, path, sizeof path)) return AQ_OK;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "built without GDAL: cannot check the raster");
}
#endif
