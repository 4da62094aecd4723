/* aq_import_raster.h -- the raster surfaces of an import's --layers file
 * against the model's CRS: a raster in another CRS is reprojected through
 * GDAL (gdalwarp's library form, bilinear) into a GeoTIFF beside the model,
 * and its surface line names that file.  Built without GDAL, returns
 * AQ_ERR_UNAVAILABLE for a raster line. */
#ifndef AQ_IMPORT_RASTER_H
#define AQ_IMPORT_RASTER_H

#include <stdint.h>

#include "aq_status.h"

/* One line of the --layers file.  Not a `surface NAME raster PATH` line, or
 * no model CRS, or a raster already in it: *out = NULL (keep the line).
 * Otherwise the raster (PATH relative to model's folder) is warped to
 * model_dir/STEM_AUTHCODE.tif and *out is the new line (caller frees), and
 * a log line says so.  AQ_ERR_IO (unreadable raster, unwritable output),
 * AQ_ERR_EXTERNAL (GDAL failed), AQ_ERR_NOMEM. */
aq_status aq_import_raster_line(const char *line, const char *model, const char *crs, char **out,
                                char ***log, int32_t *nlog, aq_diag *d);

#endif /* AQ_IMPORT_RASTER_H */
