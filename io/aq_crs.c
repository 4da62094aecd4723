/* aq_crs.c -- see aq_crs.h.  GDAL's C API (ogr_srs_api.h), no C++. */
#include "aq_crs.h"

#include <stdlib.h>
#include <string.h>

#include "aq_atomic.h"

#ifdef AQ_HAVE_GDAL
#include "aq_gdal.h"

/* A spatial reference from the model's text; NULL with d set. */
static OGRSpatialReferenceH srs_of(const char *crs, aq_diag *d) {
  if (aq_gdal_load(d) != AQ_OK) return NULL;
  OGRSpatialReferenceH h = OSRNewSpatialReference(NULL);
  if (!h) {
    aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (spatial reference)");
    return NULL;
  }
  CPLPushErrorHandler(CPLQuietErrorHandler); /* the library prints nothing */
  CPLErrorReset();
  OGRErr e = OSRSetFromUserInput(h, crs);
  CPLPopErrorHandler();
  if (e != OGRERR_NONE) {
    OSRDestroySpatialReference(h);
    aq_diag_set(d, AQ_ERR_MODEL, NULL, 0,
                "GDAL does not know the coordinate reference system '%.200s' (%.200s)", crs,
                CPLGetLastErrorMsg());
    return NULL;
  }
  return h;
}

/* *out = a malloc'ed copy of a CPL string (which is freed). */
static aq_status take(char *cpl, char **out, aq_diag *d) {
  size_t n = strlen(cpl) + 1;
  *out = malloc(n);
  if (*out) memcpy(*out, cpl, n);
  CPLFree(cpl);
  return *out ? AQ_OK : aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (WKT)");
}

aq_status aq_crs_describe(const char *crs, char **wkt, int *geographic, aq_diag *d) {
  if (wkt) *wkt = NULL;
  if (!crs) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_crs_describe: no crs");
  OGRSpatialReferenceH h = srs_of(crs, d);
  if (!h) return d ? d->status : AQ_ERR_MODEL;
  if (geographic) *geographic = OSRIsGeographic(h) != 0;
  aq_status s = AQ_OK;
  if (wkt) {
    char *w = NULL;
    if (OSRExportToWkt(h, &w) != OGRERR_NONE || !w) {
      CPLFree(w);
      s = aq_diag_set(d, AQ_ERR_MODEL, NULL, 0, "GDAL cannot write '%.200s' as WKT", crs);
    } else {
      s = take(w, wkt, d);
    }
  }
  OSRDestroySpatialReference(h);
  return s;
}

aq_status aq_crs_write_prj(const char *path, const char *crs, aq_diag *d) {
  OGRSpatialReferenceH h = srs_of(crs, d);
  if (!h) return d ? d->status : AQ_ERR_MODEL;
  const char *opts[] = {"FORMAT=WKT1_ESRI", NULL};
  char *w = NULL;
  aq_status s = AQ_OK;
  if (OSRExportToWktEx(h, &w, opts) != OGRERR_NONE || !w)
    s = aq_diag_set(d, AQ_ERR_MODEL, path, 0, "GDAL cannot write '%.200s' as ESRI WKT", crs);
  OSRDestroySpatialReference(h);
  aq_atomic a;
  if (!s) s = aq_atomic_open(&a, path, d);
  if (!s) {
    fputs(w, a.f);
    fputc('\n', a.f);
    s = aq_atomic_commit(&a, d);
  }
  CPLFree(w);
  return s;
}

aq_status aq_crs_check_raster(const char *path, const char *crs, aq_diag *d) {
  aq_status ls = aq_gdal_load(d);
  if (ls) return ls;
  CPLPushErrorHandler(CPLQuietErrorHandler);
  GDALDatasetH ds = GDALOpen(path, GA_ReadOnly);
  CPLPopErrorHandler();
  if (!ds) return aq_diag_set(d, AQ_ERR_IO, path, 0, "GDAL cannot open the raster");
  const char *wkt = GDALGetProjectionRef(ds);
  aq_status s = AQ_OK;
  if (wkt && wkt[0]) {
    OGRSpatialReferenceH m = srs_of(crs, d), r = OSRNewSpatialReference(NULL);
    if (!m) s = d ? d->status : AQ_ERR_MODEL;
    else if (!r || OSRSetFromUserInput(r, wkt) != OGRERR_NONE)
      s = aq_diag_set(d, AQ_ERR_MODEL, path, 0, "the raster's CRS is not readable");
    else if (!OSRIsSame(m, r))
      s = aq_diag_set(d, AQ_ERR_MODEL, path, 0,
                      "the raster %.200s is in the CRS '%.100s', the model in '%.100s': reproject "
                      "it (gdalwarp -t_srs %.100s IN OUT)", path, OSRGetName(r) ? OSRGetName(r) : "?",
                      OSRGetName(m) ? OSRGetName(m) : crs, crs);
    if (m) OSRDestroySpatialReference(m);
    if (r) OSRDestroySpatialReference(r);
  }
  GDALClose(ds);
  return s;
}

#else /* no GDAL */

aq_status aq_crs_check_raster(const char *path, const char *crs, aq_diag *d) {
  (void)crs;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "built without GDAL: cannot check a raster's crs");
}


aq_status aq_crs_describe(const char *crs, char **wkt, int *geographic, aq_diag *d) {
  (void)crs;
  (void)geographic;
  if (wkt) *wkt = NULL;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, NULL, 0, "built without GDAL: cannot interpret a crs");
}

aq_status aq_crs_write_prj(const char *path, const char *crs, aq_diag *d) {
  (void)crs;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "built without GDAL: cannot write a .prj");
}
#endif
