/* aq_layered_model.h -- seeded generator of small layered .aqm models for
 * the tests of the TetGen volume check (test_volume_family.c).
 *
 * A model is a 120 x 100 rectangle in one to three domains with rivers
 * along the interfaces (none; one reach; three reaches meeting at a
 * junction), the river nodes shared or split, sometimes with a width
 * (filled or not), quads or triangles, and a stack of 1..5 layers whose
 * surfaces are drawn in one of these styles:
 *   planes    constants and gentle planes that never cross;
 *   thin      as planes, with some layers 1e-6 .. 1e-2 thick (the same
 *             plane shifted down);
 *   crossing  steep intermediate planes that cross each other and the top
 *             or bottom, `option min-thickness` (pinch-outs over parts of
 *             the domain, layers that vanish and come back);
 *   pinch     a middle layer whose bottom plane rises through its top over
 *             part of the domain, min-thickness set;
 *   raster    smooth random ESRI ASCII grids (written next to the model)
 *             mixed with planes, never crossing;
 *   raster_x  rasters and planes that cross, min-thickness set;
 *   raster_thin  rasters with a layer 1e-6 .. 1e-2 thick (the same grid
 *             shifted down);
 *   valley    a raster middle layer whose bottom is its top minus a V:
 *             thickness 0 along a line, positive on both sides, pinched
 *             (min-thickness) along a strip about one element wide or
 *             less, so the region touches itself at edges and vertices;
 *   lens      a raster middle layer that exists only in a disc, between
 *             two layers of one material: that region has a cavity.
 * Styles from raster on (raster, raster_x, raster_thin, valley, lens)
 * have rasters; the others only constants and planes.
 * The family is valid by construction: aq_model_read and the pipelines
 * accept every model.
 */
#ifndef AQ_LAYERED_MODEL_H
#define AQ_LAYERED_MODEL_H

#include <stdint.h>

enum {
  AQ_LM_PLANES,
  AQ_LM_THIN,
  AQ_LM_CROSSING,
  AQ_LM_PINCH,
  AQ_LM_RASTER,
  AQ_LM_RASTER_CROSSING,
  AQ_LM_RASTER_THIN,
  AQ_LM_VALLEY,
  AQ_LM_LENS,
  AQ_LM_NSTYLES
};

/* What a generated model is, for the test's messages and statistics. */
typedef struct aq_lm_info {
  int style;     /* AQ_LM_* */
  int geometry;  /* 0 one domain, 1 two domains and a river, 2 three domains,
                    a junction and three reaches */
  int split;     /* river-nodes split */
  int width;     /* rivers have a width: 0 none, 1 not filled, 2 filled */
  int tri;       /* elements tri */
  int nlayers;
  int raster;    /* some surface is a raster */
} aq_lm_info;

/* Write model number `seed` as DIR/model.aqm (and DIR/s*.asc rasters);
 * DIR must exist.  Out: *info (may be NULL).  Returns 0 on success, -1 if
 * a file cannot be written.  Deterministic for a seed; the style is
 * seed % AQ_LM_NSTYLES. */
int aq_layered_model_write(uint64_t seed, const char *dir, aq_lm_info *info);

/* Name of a style, for messages. */
const char *aq_layered_model_style(int style);

#endif
