/* aq_import_internal.h -- the state of one import shared by aq_import.c
 * (reading, topology, rivers, wells, boundaries) and aq_import_write.c (the
 * model text, read back and tightened); not installed. */
#ifndef AQ_IMPORT_INTERNAL_H
#define AQ_IMPORT_INTERNAL_H

#include "aq_import.h"
#include "aq_import_ogr.h"
#include "aq_import_topo.h"

/* Douglas-Peucker tolerance: this fraction of the smallest spacing along a
 * border.  A tenth keeps the mesh within a tenth of an element of the
 * data's border while dropping the vertices closer than the mesh wants. */
#define AQ_IMPORT_DP_FRACTION 0.1
/* Default snap tolerance: this fraction of the smallest zone spacing --
 * digitising noise, far below anything the mesh resolves. */
#define AQ_IMPORT_SNAP_FRACTION 1e-3
/* A vertex where the data turn by more than this (degrees) between two
 * edges each at least the simplification tolerance long (AQ_IMPORT_DP_FRACTION
 * of the spacing) is a characteristic point: a corner of the zone, kept, and
 * an end of the borders' curves. */
#define AQ_IMPORT_CHAR_CORNER_DEG 60.0
/* A kept vertex where the border turns by more than this (degrees) ends a
 * curve: a B-spline through it would round the corner off. */
#define AQ_IMPORT_CORNER_DEG 30.0
/* A curve is sampled this many times per span to check that it stays within
 * the tolerance of the data (else its run is written straight). */
#define AQ_IMPORT_CURVE_SAMPLES 8
/* Where the model reader refuses a simplified border (crossing or touching
 * another), the tolerance there -- under the curve it names, or on the
 * pieces of borders near the point it names -- is halved at most this many
 * times; then those vertices are kept and written straight. */
#define AQ_IMPORT_MAX_TIGHTEN 6
/* "Near the point": the pieces of borders whose chord or data pass within
 * this many spacings of it (the point's own), where a chord that crosses
 * or touches there must lie. */
#define AQ_IMPORT_TIGHTEN_REACH 2.0

/* A river or boundary found along the borders. */
typedef struct aq_import_chainref {
  char *name;     /* owned */
  double value;   /* width (0: none) or head */
  int32_t n;
  int32_t *v;     /* [n] topology vertices, owned */
} aq_import_chainref;

typedef struct aq_import_state {
  const aq_import_opts *o;
  aq_import_data data;
  aq_topo topo;
  double default_spacing;
  double *part_spacing;      /* [nparts] resolved                      */
  char **part_name;          /* [nparts] unique domain names, owned     */
  int32_t nriv, nbnd;
  aq_import_chainref *riv, *bnd;
  double *well_sp;           /* [nwells]                               */
  double *chain_tol;         /* [nchains] <0: keep every vertex         */
  uint8_t *slot_tight;       /* [chain slots] times the tolerance there was halved */
  char *layers_text;         /* the --layers lines (rasters reprojected), owned */
} aq_import_state;

/* Cut every zone that a river with a width crosses (through its inside,
 * from border to border) along the river line into two domains of the
 * same material, named NAME_a, NAME_b, ... (aq_import_cut.c); tol: the
 * snap tolerance.  AQ_ERR_MODEL naming the feature and the point for a
 * line that ends inside a zone or runs to one of its holes; AQ_ERR_NOMEM. */
aq_status aq_import_cut_(aq_import_state *st, double tol, aq_diag *d);

/* Make names[i] unique among names[0..i) by a suffix -2, -3, ... (names[i]
 * needs 8 bytes of room past its end). */
void aq_import_uniquify_(char **names, int32_t i);

/* Refine the kept vertices where simplified borders cross or come within
 * the snap tolerance of each other (aq_import_clear.c).  Out: *refined,
 * vertices kept for it.  AQ_ERR_NOMEM. */
aq_status aq_import_clear_(aq_import_state *st, int32_t *refined);

/* Simplify, write the model text, read it back with aq_model_parse and
 * tighten where the reader refuses it; then write o->out.  Fills r's
 * counts.  Statuses of aq_import_run. */
aq_status aq_import_write_(aq_import_state *st, aq_import_result *r, aq_diag *d);

#endif /* AQ_IMPORT_INTERNAL_H */
