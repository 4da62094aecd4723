/* aq_raster.h -- gridded surfaces (ESRI ASCII grid, GeoTIFF, anything GDAL
 * reads) held in memory and sampled bilinearly.
 *
 * Only aq_raster.c talks to GDAL (its C API).  Built without GDAL,
 * aq_raster_open returns AQ_ERR_UNAVAILABLE; the other functions work on
 * any aq_raster.
 *
 * Geometry: pixel/line coordinates (px, py) of a point (x, y) come from
 * the inverse of GDAL's geotransform; cell (i, j) covers px in [i, i+1),
 * py in [j, j+1) and its value sits at its centre (i+0.5, j+0.5).
 */
#ifndef AQ_RASTER_H
#define AQ_RASTER_H

#include <stdint.h>

#include "aq_status.h"

/* One band in memory.  Everything owned by the raster (aq_raster_close). */
typedef struct aq_raster {
  int32_t nx, ny;   /* columns and rows                                  */
  double gt[6];     /* GDAL geotransform: x = gt[0] + px*gt[1] + py*gt[2], */
                    /*                    y = gt[3] + px*gt[4] + py*gt[5]  */
  double inv[6];    /* its inverse: (x, y) -> (px, py)                   */
  int has_nodata;   /* 1 if the band declares a no-data value            */
  double nodata;    /* the no-data value (rounded to the band's type)    */
  double *z;        /* [nx*ny] values, row py = 0 first (GDAL order)     */
} aq_raster;

/* Where a sample fell. */
typedef enum aq_raster_hit {
  AQ_RASTER_INSIDE = 0,  /* *z is valid                                    */
  AQ_RASTER_OUTSIDE = 1, /* (x, y) lies outside the raster's cells         */
  AQ_RASTER_NODATA = 2   /* a cell with non-zero weight holds no-data/NaN  */
} aq_raster_hit;

/* Read band 1 of path with its geotransform and no-data value.  Out: *out
 * (free with aq_raster_close).  AQ_ERR_IO if the file cannot be opened,
 * AQ_ERR_EXTERNAL if GDAL cannot read it or it has no usable geotransform,
 * AQ_ERR_UNAVAILABLE without GDAL.  GDAL prints nothing. */
aq_status aq_raster_open(const char *path, aq_raster **out, aq_diag *d);

/* Bilinear value at (x, y) between the four nearest cell centres; in the
 * half-cell band along the border the outermost centres are used (the
 * value is held constant across the border).  Out: *z when INSIDE. */
aq_raster_hit aq_raster_sample(const aq_raster *r, double x, double y, double *z);

/* Bounding box of the raster's cells (outer edges).  Out: the four bounds. */
void aq_raster_extent(const aq_raster *r, double *xmin, double *xmax, double *ymin,
                      double *ymax);

/* Free r (NULL allowed). */
void aq_raster_close(aq_raster *r);

#endif /* AQ_RASTER_H */
