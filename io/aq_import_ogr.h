/* aq_import_ogr.h -- reading the import's layers through GDAL's OGR C API
 * (aq_import.h): zone polygons with their attributes, river and boundary
 * lines, well points, all in one projected CRS (reprojected when a layer
 * has another).  Built without GDAL, aq_import_read returns
 * AQ_ERR_UNAVAILABLE. */
#ifndef AQ_IMPORT_OGR_H
#define AQ_IMPORT_OGR_H

#include <stdint.h>

#include "aq_import.h"
#include "aq_status.h"

/* Lines (one entry per line part: a multi-line gives one per part). */
typedef struct aq_import_lines {
  int32_t n, features;
  int64_t *fid;     /* [n] feature id                                  */
  char **name;      /* [n] the name attribute, or NULL                  */
  double *value;    /* [n] width or head; NAN when absent               */
  int32_t *start;   /* [n+1] into xy                                    */
  double *xy;
} aq_import_lines;

/* Everything read; every array owned (aq_import_data_free). */
typedef struct aq_import_data {
  int32_t features;          /* zone features read                        */
  int32_t nparts;            /* polygon parts                             */
  int64_t *part_fid;         /* [nparts]                                  */
  double *part_spacing;      /* [nparts] the spacing field; NAN when absent */
  int32_t *part_material;    /* [nparts]                                  */
  char **part_name;          /* [nparts] the name field, or NULL          */
  int32_t *part_ring_start;  /* [nparts+1] into the rings; first: outer   */
  int32_t nrings;
  int32_t *ring_start;       /* [nrings+1] into xy                        */
  double *xy;                /* closing point not repeated                */
  aq_import_lines rivers, boundaries;
  int32_t nwells, well_features;
  int64_t *well_fid;
  double *well_xy;           /* [2*nwells]                                */
  char *crs;                 /* "EPSG:n" or a one-line WKT; NULL: none    */
  int32_t nlog;
  char **log;                /* messages for the user                     */
} aq_import_data;

/* Read every layer the options name.  Out: *data (free with
 * aq_import_data_free, also after an error).  AQ_ERR_IO, AQ_ERR_MODEL
 * (missing layer or field, geographic CRS, a geometry of the wrong type),
 * AQ_ERR_EXTERNAL (GDAL failed), AQ_ERR_UNAVAILABLE, AQ_ERR_NOMEM. */
aq_status aq_import_read(const aq_import_opts *o, aq_import_data *data, aq_diag *d);
void aq_import_data_free(aq_import_data *data);

/* Append a printf-formatted message to a log.  AQ_ERR_NOMEM. */
aq_status aq_import_log(char ***log, int32_t *n, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;

#endif /* AQ_IMPORT_OGR_H */
