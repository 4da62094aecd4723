/* aq_model.h -- the parsed model file (.aqm, see docs/model-format.md).
 *
 * aq_model_read() parses and validates a whole model file; on any error
 * it returns a status, fills the aq_diag with file, line and reason, and
 * leaves *out NULL.  A returned model is valid: every reference resolves,
 * loops are simple, do not cross each other, holes lie inside their outer
 * loop, interface edges are shared by exactly two domains, and every loop
 * is oriented so that its domain lies to the LEFT of each edge (outer
 * loops counter-clockwise, holes clockwise).
 *
 * Storage: flat 0-based arrays; variable-length lists are CSR pairs
 * (`x_start[n+1]` into `x_items`).  All arrays and strings are owned by
 * the model and freed by aq_model_destroy().  Point references are
 * 0-based indices into the point arrays, never user ids.
 */
#ifndef AQ_MODEL_H
#define AQ_MODEL_H

#include <stdint.h>

#include "aq_status.h"

typedef enum aq_elements { AQ_ELEM_QUAD = 0, AQ_ELEM_TRI = 1 } aq_elements;
typedef enum aq_river_nodes { AQ_RIVER_SHARED = 0, AQ_RIVER_SPLIT = 1 } aq_river_nodes;
typedef enum aq_surface_kind {
  AQ_SURF_CONSTANT = 0, /* param[0] = Z                              */
  AQ_SURF_PLANE = 1,    /* z = param[0] + param[1]*x + param[2]*y     */
  AQ_SURF_RASTER = 2    /* surface_path[i] names the raster file      */
} aq_surface_kind;

typedef struct aq_model {
  char *path; /* file the model came from, as given ("<string>" if parsed from memory) */
  char *crs;  /* `crs`: the coordinate reference system as written, an
                 authority code ("EPSG:32633") or a WKT (without its outer
                 quotes); owned; NULL when the model has no crs statement */

  /* points */
  int32_t npoints;
  int32_t *point_id;      /* [npoints] user id (positive)          */
  double *point_xy;       /* [2*npoints] x, y                       */
  double *point_spacing;  /* [npoints] required spacing, > 0        */
  int32_t *point_line;    /* [npoints] line of the statement        */

  /* curves: each is a list of point indices; closed when first == last */
  int32_t ncurves;
  int32_t *curve_start;   /* [ncurves+1] into curve_pts             */
  int32_t *curve_pts;     /* point indices                          */
  int32_t *curve_line;    /* [ncurves]                              */

  /* domains and their loops (loop 0 of a domain is the outer one) */
  int32_t ndomains;
  char **domain_name;       /* [ndomains] owned strings              */
  int32_t *domain_material; /* [ndomains]                            */
  int32_t *domain_line;     /* [ndomains]                            */
  int32_t *domain_loop_start; /* [ndomains+1] into the loop arrays   */
  int32_t nloops;
  int32_t *loop_start;      /* [nloops+1] into loop_pts              */
  int32_t *loop_pts;        /* point indices, domain on the left, first point not repeated */
  int32_t *loop_line;       /* [nloops]                              */

  /* rivers: polylines along interface edges (width 0: on the interface) */
  int32_t nrivers;
  char **river_name;        /* [nrivers]                             */
  double *river_width;      /* [nrivers] 0 unless `width W` is given */
  int32_t *river_start;     /* [nrivers+1] into river_pts            */
  int32_t *river_pts;
  int32_t *river_line;

  /* wells: points that must become mesh nodes, strictly inside a domain */
  int32_t nwells;
  int32_t *well_pt;         /* [nwells] point index                  */
  int32_t *well_domain;     /* [nwells] domain containing it         */
  int32_t *well_line;

  /* surfaces */
  int32_t nsurfaces;
  char **surface_name;
  aq_surface_kind *surface_kind;
  double *surface_param;    /* [3*nsurfaces], see aq_surface_kind    */
  char **surface_path;      /* [nsurfaces] raster path resolved against the model's folder; NULL otherwise */
  int32_t *surface_line;

  /* layers, from the top down; layer i's bottom is layer i+1's top */
  int32_t nlayers;
  char **layer_name;
  int32_t *layer_top;       /* [nlayers] surface index               */
  int32_t *layer_bottom;    /* [nlayers] surface index               */
  int32_t *layer_sublayers; /* [nlayers] >= 1                        */
  int32_t *layer_material;  /* [nlayers] material id of the layer's cells, unless
                               layer_material_domain[l] */
  uint8_t *layer_material_domain; /* [nlayers] 1: `material domain`, each cell
                               takes its 2D domain's material (aq_model_cell_material) */
  int32_t *layer_line;

  /* fixed-head boundaries: chains of outline edges (edges of one domain
   * only) between model points, for simulators (MODFLOW 6 CHD) */
  int32_t nboundaries;
  char **boundary_name;     /* [nboundaries] owned strings           */
  double *boundary_head;    /* [nboundaries] head H                  */
  int32_t *boundary_start;  /* [nboundaries+1] into boundary_pts     */
  int32_t *boundary_pts;    /* point indices                         */
  int32_t *boundary_line;   /* [nboundaries]                         */

  /* material properties (`material M k K [k33 K33]`) */
  int32_t nmatprops;
  int32_t *matprop_id;      /* [nmatprops] material id M             */
  double *matprop_k;        /* [nmatprops] hydraulic conductivity > 0 */
  double *matprop_k33;      /* [nmatprops] vertical one; k when absent */
  int32_t *matprop_line;    /* [nmatprops]                           */

  /* options (defaults when absent) */
  aq_elements elements;     /* default AQ_ELEM_QUAD                  */
  int has_min_thickness;    /* 0 unless `option min-thickness` given */
  double min_thickness;
  int smoothing;            /* -1: implementation default            */
  aq_river_nodes river_nodes; /* default AQ_RIVER_SHARED             */
  int fill_rivers;          /* 0 unless `option fill-rivers yes`     */
  int feature_size;         /* 1 unless `option feature-size no`: the
                               spacing is limited to the local feature
                               size (aq_feature.c)                    */
  char *units;              /* `option units`: "metres", "feet" or
                               "centimetres"; NULL: metres            */
} aq_model;

/* Parse and validate the model file at `path`.  Out: *out owned by caller
 * (aq_model_destroy).  Returns AQ_ERR_IO, AQ_ERR_SYNTAX, AQ_ERR_MODEL or
 * AQ_ERR_GEOMETRY with d filled (file, line, reason) on error. */
aq_status aq_model_read(const char *path, aq_model **out, aq_diag *d);

/* Same from a NUL-terminated buffer; `name` is used in messages and to
 * resolve raster paths (its folder).  name may be NULL ("<string>"). */
aq_status aq_model_parse(const char *text, const char *name, aq_model **out,
                         aq_diag *d);

/* Free a model and everything it owns.  NULL is allowed. */
void aq_model_destroy(aq_model *m);

/* Index of the point with user id `id`, or -1. */
int32_t aq_model_find_point(const aq_model *m, int32_t id);

/* Material of the 3D cells of layer l over 2D domain dom: the layer's
 * material, or the domain's under `material domain`. */
int32_t aq_model_cell_material(const aq_model *m, int32_t l, int32_t dom);

/* Index of material id `id` in the matprop arrays, or -1. */
int32_t aq_model_find_matprop(const aq_model *m, int32_t id);

/* Re-run the structural checks of a model (orientation, references,
 * CSR bounds).  AQ_OK or AQ_ERR_INTERNAL with a message. */
aq_status aq_model_check(const aq_model *m, aq_diag *d);

#endif /* AQ_MODEL_H */
