/* aq_feature_internal.h -- what the two halves of the feature-size limit
 * share (aq_feature.c: sampling and grading, the entry point;
 * aq_feature_grid.c: the grid of sub-edges and wells and its distance
 * queries).  Private to src2d/boundary. */
#ifndef AQ_FEATURE_INTERNAL_H
#define AQ_FEATURE_INTERNAL_H

#include "aq_boundary_internal.h"

typedef struct fs_sub {
  double a[2], b[2]; /* ends, in the model edge's a->b direction */
  int32_t e;         /* model edge (aq_ganalysis index) */
} fs_sub;

typedef struct fs_grid {
  fs_sub *sub;
  int32_t nsub, capsub;
  double x0, y0, cs;   /* anchor (box low corner) and cell size */
  int32_t nx, ny;
  int32_t *cstart;     /* [nx*ny+1] */
  int32_t *cl;         /* sub-edges per cell */
  uint32_t *mark;      /* [nsub] query stamps */
  uint32_t stamp;
  const aq_ganalysis *a;
  const int8_t *outer; /* [nedges] 1 if no domain on the right */
  /* wells bucketed in the same cells (a well closer to the boundary
   * than the spacing limits it there, as a near edge does) */
  const double *wxy;   /* [2 nw] well positions (borrowed)       */
  int32_t nw;
  int32_t *wstart;     /* [nx*ny+1] */
  int32_t *wl;         /* wells per cell */
  /* thin tips (tri mode, aq_feature.c): the sides of a corner under
   * AQ_FS_THIN_DEG limit each other beyond the tip's length */
  int thin;            /* 1: on */
  int allow_thin;      /* the current sample is outside every tip zone */
  int32_t probe;       /* >= 0: only the corner at this model point counts */
  const double *pxy;   /* [2 npoints] model points (borrowed)     */
  const double *ph;    /* [npoints] model spacing (borrowed)      */
  double *elen;        /* [nedges] model edge lengths (owned)     */
  double *ptip;        /* [npoints] tip length at each point: the
                          spacing's, capped by the shortest model edge
                          there, shortened where another feature limits
                          the tip (owned)                          */
  int tip_changed;     /* a tip got shorter in this sampling round */
} fs_grid;

/* Cut every model edge into sub-edges and bucket them (G->a, G->outer,
 * G->thin and the borrowed arrays set by the caller); 0 on OOM. */
int aq_fs_grid_build(fs_grid *G, const aq_ganalysis *a, const aq_bgeom *g);
/* Bucket the model's wells in the same cells; 0 on OOM. */
int aq_fs_wells_build(fs_grid *G, const aq_model *m);
/* Local feature size at p (tangent t) on model edge e, or with e < 0 the
 * plain distance to the boundary (wells); rmax if nothing is nearer. */
double aq_fs_grid_lfs(fs_grid *G, const double p[2], const double t[2], int32_t e, double rmax);
/* Distance from p to the nearest well other than model point self (-1:
 * none excluded); rmax if none is nearer. */
double aq_fs_grid_well_dist(const fs_grid *G, const double p[2], int32_t self, double rmax);
/* Length of the tip of the corner at model point P (thin tips: the
 * first boundary edge of each side), the same on every edge at P. */
double aq_fs_tip_length(const fs_grid *G, int32_t P);
/* Thin tips: every entry (sample or model point at xy[2v]) not frozen
 * (fz) gets h[v] = min(h[v], min over limited q (h[q] < h0[q]) of
 * h[q] + grade |v - q|), the tri stage's interior rule
 * (aq_feature_spread.c); 0 on OOM. */
int aq_fs_spread(int32_t n, const double *xy, double *h, const double *h0, const int8_t *fz,
                 double grade);
/* Position and unit tangent at arc length sl of piece i (segment s). */
void aq_fs_piece_point(const aq_bgeom *g, const aq_bspline *sp, int32_t i, double u, double sl,
                        double x[2], double t[2]);

#endif
