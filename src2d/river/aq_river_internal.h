/* aq_river_internal.h -- shared by the files of the width transformation,
 * aq_river_width.c (method and steps), aq_river_width_corner.c (corners
 * per point), aq_river_width_loops.c (the new loops and domains),
 * aq_river_width_map.c (aq_river_map), and aq_river_text.c (model text and
 * parse-back).  Not part of the public API.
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

/* ---------------------------------------------------------------------------
 * The width transformation's working data (aq_river_width*.c)
 * ------------------------------------------------------------------------- */

#define MAXC 6 /* points in one sector corner */

typedef struct sector {
  int32_t dom;     /* domain owning the sector, -1 outside          */
  int32_t np;      /* corner points, counter-clockwise              */
  int32_t pt[MAXC];/* indices into the point table                  */
} sector;

typedef struct apt {  /* a point touching a width edge */
  int32_t p;          /* original point index            */
  int32_t k;          /* edges at p                      */
  int32_t *nbr;       /* [k] neighbour points, CCW order  */
  double *h;          /* [k] half widths                 */
  int32_t *reach;     /* [k] width reach of the edge, -1 */
  sector *sec;        /* [k] sector i between edge i and i+1 */
  int32_t w;          /* width edges at p                */
  int brk;            /* 1 if a strip breaks here (reach end or junction) */
  int32_t first_new;  /* first point-table entry made for this point   */
} apt;

/* One flat buffer holds every loop made, one after the other; `open` is
 * where the loop being built starts.  A point equal to the one before it
 * is a repeat only within that loop: the last entry of the previous loop
 * is another loop's point, however equal. */
typedef struct ibuf { int32_t *v; int32_t n, cap, open; int oom; } ibuf;

typedef struct wctx {
  const aq_model *in;
  aq_diag *d;
  int32_t np_tab, cap_tab;
  double *txy;        /* [2*cap] point table: originals first          */
  double *tsp;        /* spacing                                      */
  int32_t *tline;     /* original line for the point statement          */
  int32_t *towner;    /* river a new point belongs to, -1              */
  int32_t *tsrc;      /* model point a new point is made for, -1       */
  int32_t *tid;       /* id in the generated text                     */
  uint8_t *tused;     /* referenced by the new model                   */
  int32_t *aff;       /* [npoints] index into pts or -1                */
  apt *pts;
  int32_t npts;
  uint64_t *ekeys;    /* sorted width-edge keys                        */
  int32_t *ereach;    /* reach of each                                 */
  int32_t nekeys;
  int64_t next_id;    /* next generated id while ids above the file's fit */
  int32_t *free_ids;  /* else: the file's ids sorted, to hand out the gaps */
  int32_t nfree_ids, free_k;
  int64_t free_cand;  /* next candidate id in the gaps                     */
  aq_river_map *mp;   /* Out: the map being filled (not owned)          */
  ibuf lb;            /* every loop of the new model, one after another */
  int32_t *loop_of_dom; /* [2*nloops] range in lb of each original loop */
  newdom *nds;        /* new strip and junction domains                */
  char **ndnames;     /* [nnd] their names (owned by nds)              */
  int32_t nnd;
  int32_t ncor, ncor_cap; /* corners in the map so far, room            */
} wctx;

/* Index of neighbour q among a's edges. */
static inline int32_t rw_edge_ix(const apt *a, int32_t q) {
  for (int32_t t = 0; t < a->k; t++)
    if (a->nbr[t] == q) return t;
  return -1;
}

/* Sector i of a, i taken modulo a->k. */
static inline const sector *rw_sec_at(const apt *a, int32_t i) { return &a->sec[((i % a->k) + a->k) % a->k]; }

/* The apt of model point p (one that touches a width edge). */
static inline const apt *rw_apt_of(const wctx *c, int32_t p) { return &c->pts[c->aff[p]]; }


/* Out of memory: sets c->d, returns AQ_ERR_NOMEM (aq_river_width.c). */
aq_status rw_nomem(wctx *c);

/* The steps of aq_river_apply_width, in its order; each returns AQ_OK or
 * sets c->d.  aq_river_width_corner.c: */
aq_status rw_build_points(wctx *c);         /* edges, sectors, corners per point */
/* aq_river_width_loops.c: */
aq_status rw_build_domain_loops(wctx *c);   /* the original loops on the banks   */
aq_status rw_build_junctions(wctx *c);      /* junction polygons (and domains)   */
aq_status rw_build_strips(wctx *c);         /* with fill-rivers: strip domains   */
/* aq_river_width_map.c (the map's part; mp is filled, not owned): */
aq_status rw_map_alloc(aq_river_map *mp, const aq_model *in);     /* AQ_ERR_NOMEM only */
aq_status rw_map_junctions(aq_river_map *mp, const aq_model *in); /* AQ_ERR_NOMEM only */
aq_status rw_map_banks_and_corners(wctx *c);
aq_status rw_keep_zero_reaches(wctx *c);
/* The point-table indices in c->mp become tm's point indices (AQ_ERR_NOMEM only). */
aq_status rw_renumber_map(const wctx *c, const aq_model *tm);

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
