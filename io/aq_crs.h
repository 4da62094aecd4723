/* aq_crs.h -- a model's coordinate reference system (aq_model.crs: an
 * authority code or a WKT) interpreted through GDAL's OGR spatial
 * references, for the program's checks and for the outputs (.prj files,
 * the "CRS" field data of the .vtu files).  Built without GDAL, every
 * function returns AQ_ERR_UNAVAILABLE. */
#ifndef AQ_CRS_H
#define AQ_CRS_H

#include "aq_status.h"

/* Interpret crs.  Out: *wkt (OGC WKT 1 on one line, caller frees with
 * free()), *geographic (1 when the coordinates are angles, latitude and
 * longitude, which no mesh spacing in metres fits).  Either out pointer may
 * be NULL.  AQ_ERR_MODEL when GDAL does not know crs, AQ_ERR_NOMEM. */
aq_status aq_crs_describe(const char *crs, char **wkt, int *geographic, aq_diag *d);

/* Write path (a .prj file: the ESRI flavour of WKT 1 that GIS programs read
 * beside a data file), atomically (aq_atomic.h).  AQ_ERR_MODEL, AQ_ERR_IO. */
aq_status aq_crs_write_prj(const char *path, const char *crs, aq_diag *d);

/* Is the raster at path in crs?  A raster without a CRS is taken to be in
 * the model's.  AQ_OK; AQ_ERR_MODEL naming both CRS and how to reproject
 * the raster (gdalwarp) when it has another; AQ_ERR_IO when GDAL cannot
 * open it. */
aq_status aq_crs_check_raster(const char *path, const char *crs, aq_diag *d);

#endif /* AQ_CRS_H */
