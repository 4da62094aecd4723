/* aq_river_check_internal.h -- private to the river oracle's files:
 * aq_river_check.c (the source model's facts, the walk along each reach,
 * the width-0 and junction checks, the entry point) and
 * aq_river_check_width.c (the banks of reaches with a width).  Not part
 * of the public API.
 */
#ifndef AQ_RIVER_CHECK_INTERNAL_H
#define AQ_RIVER_CHECK_INTERNAL_H

#include <stdint.h>

#include "aq_coverage_internal.h"
#include "aq_river.h"

/* What the source model says, built once per check (owned arrays). */
typedef struct src_info {
  const aq_model *md;
  cv_model g;        /* edge table and tolerances of the coverage oracle    */
  int g_ok;
  uint64_t *ekey;    /* sorted directed loop edges p << 32 | q              */
  int32_t *edom;     /* their domain (on the left of p->q)                  */
  int32_t nedge;
  int32_t *pd_start; /* [npoints+1] domains whose loops pass through point  */
  int32_t *pd_dom;
  int32_t *nreach;   /* [npoints] distinct reaches through the point        */
  uint8_t *on_width; /* [npoints] 1: a point of a reach with a width        */
  double rmax;       /* largest coordinate magnitude                        */
} src_info;

/* Elements around each mesh node (CSR, owned). */
typedef struct node_elems { int32_t *start, *list; } node_elems;

/* One check: its inputs (not owned) and its figures (out). */
typedef struct ctx {
  const aq_river_net *net;
  const aq_mesh2d *m;
  const src_info *s;
  node_elems ne;
  aq_river_check *out;
  aq_diag *d;
} ctx;

/* Domain on the left of loop edge p->q, -1 if no loop runs p->q. */
int32_t rc_src_left(const src_info *s, int32_t p, int32_t q);
/* The junction rule of aq_river.h, from the source alone. */
int rc_src_junction(const src_info *s, int32_t p);

/* The checks every overland entry of 1D node i of reach r passes (pt: the
 * source point the node stands on, or -1); AQ_ERR_INTERNAL naming the
 * river otherwise. */
aq_status rc_entries_basic(ctx *c, int32_t r, int32_t i, int32_t pt);

/* Reach r with a width (aq_river_check_width.c): every entry of each 1D
 * node between its ends lies on a bank, in the model's domain on that
 * side, and is the bank node nearest to the node.  edge, pt, par: what
 * the walk along the reach found per node. */
aq_status rc_check_width(ctx *c, int32_t r, const int32_t *edge, const int32_t *pt,
                         const double *par);

#endif /* AQ_RIVER_CHECK_INTERNAL_H */
