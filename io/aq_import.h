/* aq_import.h -- `aqmesh import`: GIS vector data (any format GDAL's OGR
 * reads) into a model file (.aqm, docs/model-format.md).
 *
 * The zone polygons become domains (one per polygon part) whose shared
 * borders are interface edges (aq_import_topo.h: snapping, the missing
 * vertices, overlaps and gaps refused with their location), after the
 * zones that a river with a width crosses are cut along it into two
 * domains each (aq_import_cut.c: NAME_a, NAME_b, ...); each border
 * between characteristic points is simplified (aq_import_simplify.h,
 * Douglas-Peucker at AQ_IMPORT_DP_FRACTION of the local spacing unless
 * --simplify or --keep-vertices) and written as `curve`s through the kept
 * vertices, split at corners sharper than AQ_IMPORT_CORNER_DEG; a run
 * whose spline strays farther than the tolerance from the data (sampled,
 * AQ_IMPORT_CURVE_SAMPLES per span) is written straight instead (its
 * chords are within the tolerance by construction).  River
 * lines along interfaces become `river` reaches (with `width W` from the
 * width field), well points `well`s, boundary lines on the outline
 * `boundary` chains.  Layers in another CRS than the zones are reprojected
 * (a log line says so); a geographic CRS is refused unless opts.crs names
 * a projected one to reproject to.  The written file is read back with
 * aq_model_parse before it is written, and where the model reader finds
 * simplified borders that cross or touch, the tolerance is halved there
 * only: under the curve it names, or on the pieces of borders near the
 * point it names (up to AQ_IMPORT_MAX_TIGHTEN times, then those vertices
 * are kept).
 * Before that, chords of simplified borders that cross or come within the
 * snap tolerance of each other keep their farthest dropped vertex, only
 * there, until none does.
 *
 * The library prints nothing: the log lines are returned in the result.
 */
#ifndef AQ_IMPORT_H
#define AQ_IMPORT_H

#include <stdint.h>

#include "aq_status.h"

/* Options (In; every string not owned, NULL when not given). */
typedef struct aq_import_opts {
  const char *zones;          /* the zone polygons (a file or folder GDAL opens) */
  const char *layer;          /* layer of zones (default: the first)       */
  const char *material_field; /* integer attribute: the material (default: 1, 2, ... per feature) */
  const char *name_field;     /* domain names (default zone_FID)           */
  double spacing;             /* default spacing (<= 0: 1/50 of the zones' extent) */
  const char *spacing_field;  /* per zone spacing attribute (> 0)          */
  const char *rivers;         /* river lines                               */
  const char *river_layer;    /* its layer (default: the first); also
                                 well_layer, boundary_layer              */
  const char *river_name_field;
  const char *width_field;    /* river width attribute (> 0: a river with a width) */
  const char *wells;          /* well points                               */
  const char *well_layer;
  double well_spacing;        /* <= 0: the spacing of the zone it is in    */
  const char *boundaries;     /* fixed-head boundary lines                 */
  const char *boundary_layer;
  const char *head_field;     /* head attribute (default "head")           */
  const char *boundary_name_field; /* boundary names (default bc_FID)      */
  double snap;                /* <= 0: AQ_IMPORT_SNAP_FRACTION x the smallest spacing */
  double simplify;            /* <= 0: AQ_IMPORT_DP_FRACTION x the local spacing */
  int keep_vertices;          /* 1: keep every vertex (no simplification)  */
  const char *layers_file;    /* surface/layer lines copied into the model */
  const char *crs;            /* reproject everything to this CRS          */
  const char *out;            /* the model file to write                   */
} aq_import_opts;

/* What the import did (Out; owned, aq_import_result_free). */
typedef struct aq_import_result {
  int32_t zone_features, zone_parts, river_features, well_features, boundary_features;
  int32_t vertices_read;      /* zone vertices in the data                 */
  int32_t points_written;     /* `point` statements written                */
  int32_t domains, curves, rivers, wells, boundaries;
  int32_t refined;            /* vertices kept where simplified borders would
                                 cross or touch (aq_import_clear.c)        */
  int32_t tightened;          /* rounds that tightened the tolerance somewhere */
  double seconds;             /* wall time of the whole import            */
  int32_t nlog;
  char **log;                 /* [nlog] messages for the user (reprojections, ...) */
} aq_import_result;

/* Run the import and write o->out atomically.  AQ_ERR_IO (unreadable data,
 * unwritable output), AQ_ERR_MODEL (missing field, geographic CRS, a river
 * off the borders, ...), AQ_ERR_GEOMETRY (overlap, gap: with location and
 * feature ids), AQ_ERR_UNAVAILABLE without GDAL, AQ_ERR_NOMEM.  r is
 * filled as far as the import got. */
aq_status aq_import_run(const aq_import_opts *o, aq_import_result *r, aq_diag *d);

void aq_import_result_free(aq_import_result *r);

#endif /* AQ_IMPORT_H */
