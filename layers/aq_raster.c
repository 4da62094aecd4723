/* aq_raster.c -- load a raster band through GDAL's C API and sample it.
 *
 * GDAL's error messages are silenced per call with
 * CPLPushErrorHandler(CPLQuietErrorHandler) / CPLPopErrorHandler (a
 * handler stack local to the calling thread), and the last message goes
 * into the aq_diag instead.
 */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_raster.h"

#ifdef AQ_HAVE_GDAL
#include "aq_gdal.h"

/* The last GDAL message, or a fallback. */
static const char *gdal_msg(const char *fallback) {
  const char *m = CPLGetLastErrorMsg();
  return (m && m[0]) ? m : fallback;
}

/* Everything that needs GDAL, with the dataset open; fills r. */
static aq_status load_band(const char *path, GDALDatasetH ds, aq_raster *r, aq_diag *d) {
  r->nx = GDALGetRasterXSize(ds);
  r->ny = GDALGetRasterYSize(ds);
  if (r->nx < 1 || r->ny < 1 || GDALGetRasterCount(ds) < 1)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "the raster has no cells or no band");
  if ((size_t)r->nx > SIZE_MAX / sizeof(double) / (size_t)r->ny)
    return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "the raster is too large");
  if (GDALGetGeoTransform(ds, r->gt) != CE_None)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "the raster has no georeferencing");
  if (!GDALInvGeoTransform(r->gt, r->inv))
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "the raster's geotransform is degenerate");

  GDALRasterBandH band = GDALGetRasterBand(ds, 1);
  int has = 0;
  double nodata = GDALGetRasterNoDataValue(band, &has);
  r->has_nodata = has != 0;
  /* The value stored in a Float32 band is the float nearest to it. */
  r->nodata = GDALGetRasterDataType(band) == GDT_Float32 ? (double)(float)nodata : nodata;

  r->z = malloc((size_t)r->nx * (size_t)r->ny * sizeof(double));
  if (!r->z) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory reading the raster");
  if (GDALRasterIO(band, GF_Read, 0, 0, r->nx, r->ny, r->z, r->nx, r->ny, GDT_Float64, 0, 0) !=
      CE_None)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "cannot read band 1: %s",
                       gdal_msg("GDAL read error"));
  return AQ_OK;
}

aq_status aq_raster_open(const char *path, aq_raster **out, aq_diag *d) {
  if (!path || !out) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "no path or output");
  *out = NULL;
  FILE *f = fopen(path, "rb");
  if (!f) return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot open the raster file");
  fclose(f);
  aq_status ls = aq_gdal_load(d);
  if (ls) return ls;

  aq_raster *r = calloc(1, sizeof *r);
  if (!r) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory");
  CPLPushErrorHandler(CPLQuietErrorHandler);
  CPLErrorReset();
  aq_status s;
  GDALDatasetH ds = GDALOpen(path, GA_ReadOnly);
  if (!ds) {
    s = aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "GDAL cannot read the raster: %s",
                    gdal_msg("unknown format"));
  } else {
    s = load_band(path, ds, r, d);
    GDALClose(ds);
  }
  CPLPopErrorHandler();
  if (s != AQ_OK) {
    aq_raster_close(r);
    return s;
  }
  *out = r;
  return AQ_OK;
}

#else /* no GDAL */

aq_status aq_raster_open(const char *path, aq_raster **out, aq_diag *d) {
  if (out) *out = NULL;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, path, 0, "aqmesh was built without GDAL");
}

#endif

/* Lower centre index and weight along one axis of n cells, for the
 * pixel coordinate p in [0, n]: the value is (1-w)*v[i] + w*v[i+1]. */
static void axis(double p, int32_t n, int32_t *i, double *w) {
  double c = p - 0.5; /* in centre units: centre k sits at c = k */
  if (n == 1 || c <= 0.0) {
    *i = 0, *w = 0.0;
  } else if (c >= n - 1) {
    *i = n - 2, *w = 1.0;
  } else {
    *i = (int32_t)floor(c);
    if (*i > n - 2) *i = n - 2;
    *w = c - *i;
  }
}

aq_raster_hit aq_raster_sample(const aq_raster *r, double x, double y, double *z) {
  const double *v = r->inv;
  double px = v[0] + x * v[1] + y * v[2];
  double py = v[3] + x * v[4] + y * v[5];
  if (!(px >= 0.0 && px <= r->nx && py >= 0.0 && py <= r->ny)) return AQ_RASTER_OUTSIDE;
  int32_t i, j;
  double wx, wy;
  axis(px, r->nx, &i, &wx);
  axis(py, r->ny, &j, &wy);
  double w[4] = {(1 - wx) * (1 - wy), wx * (1 - wy), (1 - wx) * wy, wx * wy};
  int32_t di[4] = {0, 1, 0, 1}, dj[4] = {0, 0, 1, 1};
  double sum = 0.0;
  for (int k = 0; k < 4; k++) {
    if (w[k] == 0.0) continue; /* also keeps i+1 in range when n == 1 */
    double val = r->z[(size_t)(j + dj[k]) * (size_t)r->nx + (size_t)(i + di[k])];
    if (isnan(val) || (r->has_nodata && val == r->nodata)) return AQ_RASTER_NODATA;
    sum += w[k] * val;
  }
  *z = sum;
  return AQ_RASTER_INSIDE;
}

void aq_raster_extent(const aq_raster *r, double *xmin, double *xmax, double *ymin,
                      double *ymax) {
  const double *g = r->gt;
  double cx[4] = {0, (double)r->nx, 0, (double)r->nx}, cy[4] = {0, 0, (double)r->ny, (double)r->ny};
  for (int k = 0; k < 4; k++) {
    double x = g[0] + cx[k] * g[1] + cy[k] * g[2];
    double y = g[3] + cx[k] * g[4] + cy[k] * g[5];
    if (k == 0 || x < *xmin) *xmin = x;
    if (k == 0 || x > *xmax) *xmax = x;
    if (k == 0 || y < *ymin) *ymin = y;
    if (k == 0 || y > *ymax) *ymax = y;
  }
}

void aq_raster_close(aq_raster *r) {
  if (!r) return;
  free(r->z);
  free(r);
}
