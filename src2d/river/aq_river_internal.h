/* aq_river_internal.h -- shared by aq_river_width.c (geometry of the
 * width transformation) and aq_river_text.c (model text and parse-back).
 * Not part of the public API.
 */
#ifndef AQ_RIVER_INTERNAL_H
#define AQ_RIVER_INTERNAL_H

#include <stdint.h>

#include "aq_model.h"
#include "aq_river.h"
#include "aq_status.h"

/* A domain made by fill-rivers: a strip or a junction polygon. */
typedef struct newdom {
  char *name;
  int32_t material, line, owner;
  int32_t lstart, lend; /* range in the loop buffer */
} newdom;

/* Everything the text writer needs (all In, not owned).  Points are
 * indices into a point table whose first m->npoints entries are the
 * original points. */
typedef struct aq_river_text_in {
  const aq_model *m;        /* the original model                          */
  int32_t npt;              /* point-table size                            */
  const double *xy, *sp;    /* [2*npt], [npt] position, spacing            */
  const int32_t *line;      /* [npt] original line of each point           */
  const int32_t *owner;     /* [npt] river a new point comes from, or -1   */
  const int32_t *src;       /* [npt] model point a new point is made for, -1 */
  const int32_t *id;        /* [npt] id in the generated text              */
  const uint8_t *used;      /* [npt] 1: written                            */
  const uint8_t *touched;   /* [m->npoints] 1: touches a width edge        */
  const int32_t *loop_pts;  /* point-table indices of all loops            */
  const int32_t *loop_range;/* [2*m->nloops] each original loop's range    */
  int32_t nnew;             /* new domains                                 */
  const newdom *nd;         /* [nnew] their names, materials, loop ranges  */
  const int32_t *cl_new;    /* [river slots] width-0 reach points (table)   */
} aq_river_text_in;

/* Write the transformed model as text and parse it back; on success *out
 * (caller owns) has the original file's line numbers and raster paths.
 * Errors name the original file and line (a river's line for anything made
 * from a river). */
aq_status aq_river_text_model_(const aq_river_text_in *ti, aq_model **out, aq_diag *d);

#endif /* AQ_RIVER_INTERNAL_H */
