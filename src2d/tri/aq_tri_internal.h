/* aq_tri_internal.h -- the working triangulation of aq_tri (private to
 * aq_tri.c, aq_cdt.c, aq_cdt_recover.c, aq_refine.c, aq_tri_smooth.c,
 * aq_tri_angles.c).
 *
 * Flat arrays, no per-triangle allocation.  Triangle t has vertices
 * tv[3t..3t+2] (CCW); its edge e joins tv[3t+e] and tv[3t+(e+1)%3], and
 * tn[3t+e] is the handle 3u+j of the same edge seen from the neighbour u
 * (edge j of u), or -1 on the outside of the frame.  Bits 0..2 of tf[t]
 * mark constrained edges (boundary edges of aq_boundary).  Freed slots go
 * to a free list and are reused by the next insertion.
 *
 * Point numbering: [0, nbnd) boundary nodes in aq_boundary order, then
 * the wells, then the three frame vertices, then interior points.
 */
#ifndef AQ_TRI_INTERNAL_H
#define AQ_TRI_INTERNAL_H

#include <math.h>
#include <stdint.h>

#include "aq_predicates.h"
#include "aq_status.h"

/* Triangle flag bits (tf[]). */
enum {
  AQ_TF_C0 = 1, AQ_TF_C1 = 2, AQ_TF_C2 = 4, /* edge e constrained: 1 << e */
  AQ_TF_CMASK = 7,
  AQ_TF_CAV = 8,      /* in the cavity being built                       */
  AQ_TF_ACCEPT = 16,  /* refinement: size accepted                        */
  AQ_TF_HEAP = 32,    /* refinement: queued                               */
  AQ_TF_DEAD = 64     /* slot on the free list                            */
};

/* Result of aq_cdt_insert beyond aq_status. */
enum {
  AQ_INS_OK = 0,
  AQ_INS_REJECT = 1 /* point not inserted (duplicate, on or too near a
                       constraint, behind a constraint, not star-shaped) */
};

/* One edge of the boundary of a cavity. */
typedef struct aq_cav_edge {
  int32_t a, b;     /* vertices, cavity on the left of a->b             */
  int32_t outer;    /* handle on the other side, or -1                   */
  int32_t cons;     /* 1 if the edge is constrained                       */
} aq_cav_edge;

typedef struct aq_cdt {
  /* points (all arrays owned, capacity cap_p) */
  int32_t np, cap_p;
  double *xy;        /* [2*cap_p] coordinates                             */
  double *h;         /* [cap_p] required spacing                          */
  int32_t *vtri;     /* [cap_p] one live triangle incident to the point   */
  int32_t *scratch;  /* [cap_p] work array of the insertion               */
  int32_t nbnd;      /* boundary nodes                                    */
  int32_t nfixed;    /* boundary nodes + wells (never move)               */
  int32_t frame;     /* index of the first of the 3 frame vertices        */
  int32_t nseed;     /* fan spokes right after the frame (aq_tri_fan.c):
                        never moved by the smoothing or the repair        */
  double grade;      /* > 0: the spacing of a new point grows by at most
                        this per unit length from each node the feature
                        size limited (the boundary's spacing_grade,
                        aq_tri_grade.c); 0: off                          */
  double *h0;        /* [cap_p] the model's spacing before the feature-size
                        limit, interpolated for new points (owned); NULL
                        when grade is 0                                   */

  /* triangles (all arrays owned, capacity cap_t) */
  int32_t nt, cap_t; /* slots in use (live + free)                        */
  int32_t nlive;
  int32_t *tv;       /* [3*cap_t] vertices                                */
  int32_t *tn;       /* [3*cap_t] neighbour handles                       */
  uint8_t *tf;       /* [cap_t] flags                                     */
  int32_t *tdom;     /* [cap_t] domain, -1 outside / not yet marked        */
  uint32_t *tstamp;  /* [cap_t] bumped whenever the slot is rewritten      */
  int32_t *freel;    /* [cap_free] free slots                             */
  int32_t nfree, cap_free;

  int32_t last;      /* a live triangle near the last insertion           */
  uint32_t rng;      /* xorshift state for the walk                        */
  int constrained;   /* 1 once constraints exist: cavities stop at them   */

  /* insertion buffers (owned, reused) */
  int32_t *cav; int32_t ncav, cap_cav;
  uint8_t *cbnd; int32_t cap_cbnd; /* [cap_cbnd] per cav entry: bit e set
                                      when its edge e bounds the cavity */
  int32_t *stk; int32_t nstk, cap_stk;
  aq_cav_edge *ce; int32_t nce, cap_ce;
  int32_t *newt; int32_t nnew, cap_new; /* triangles made by the last insertion */
} aq_cdt;

/* --- aq_cdt.c ------------------------------------------------------------ */

/* Prepare a triangulation of the single frame triangle.  Points
 * [0, nfixed) are copied from xy/h (In, not kept) but not inserted yet;
 * the three frame vertices follow them and enclose their box with a wide
 * margin.  Capacities are hints (arrays grow).  */
aq_status aq_cdt_init(aq_cdt *c, int32_t nfixed, const double *xy, const double *h,
                      int32_t cap_p, int32_t cap_t);
void aq_cdt_free(aq_cdt *c);

/* Grow point or triangle capacity to at least n.  AQ_ERR_NOMEM on failure. */
aq_status aq_cdt_reserve_points(aq_cdt *c, int32_t n);
aq_status aq_cdt_reserve_tris(aq_cdt *c, int32_t n);

/* Append a point; returns its index or -1 on OOM. */
int32_t aq_cdt_add_point(aq_cdt *c, double x, double y, double h);

/* Locate the triangle containing p by a visibility walk from `start`
 * (-1: last).  With block != 0 the walk refuses to cross a constrained
 * edge and returns -1.  Returns -1 also when p leaves the frame. */
int32_t aq_cdt_locate(aq_cdt *c, const double p[2], int32_t start, int block);

/* Insert existing point ip (Bowyer-Watson) starting the search at `start`
 * (-1: last).  Cavities never cross constrained edges once c->constrained
 * is set; with block == 1 the walk may not cross one either; block == 2
 * means `start` is the triangle containing p (from aq_cdt_locate).  With
 * min_dist > 0 a point closer than min_dist to a constrained cavity edge
 * is rejected.  Returns AQ_INS_OK (c->newt lists the new triangles),
 * AQ_INS_REJECT (nothing changed) or -AQ_ERR_NOMEM. */
int aq_cdt_insert(aq_cdt *c, int32_t ip, int32_t start, int block, double min_dist);

/* Flip edge e of triangle t (both triangles must form a strictly convex
 * quad); keeps constrained bits, neighbours and vtri consistent.  On
 * return t and its former neighbour hold the new diagonal as edge 2. */
void aq_cdt_flip(aq_cdt *c, int32_t t, int e);

/* Restore the (constrained) Delaunay property by Lawson flips of every
 * non-constrained edge; with domains_only only edges between two
 * triangles of a domain are flipped.  Returns flips done. */
int64_t aq_cdt_lawson(aq_cdt *c, int domains_only);

/* Find the live triangle having the directed edge a->b: returns the
 * handle 3t+e, or -1 if the edge does not exist. */
int32_t aq_cdt_find_edge(const aq_cdt *c, int32_t a, int32_t b);

/* Sort idx[0..n) in place along a Hilbert curve of the points' box. */
aq_status aq_cdt_hilbert_sort(const aq_cdt *c, int32_t *idx, int32_t n);

static inline int32_t aq_cdt_nextv(int e) { return e == 2 ? 0 : e + 1; }
static inline int32_t aq_cdt_prevv(int e) { return e == 0 ? 2 : e - 1; }
/* Inlined whatever the compiler's estimate (the small tests of the hot
 * loops, each called from a few places). */
#if defined(__GNUC__)
#define AQ_INLINE inline __attribute__((always_inline))
#else
#define AQ_INLINE inline
#endif

/* Triangle of edge handle h >= 0 (h / 3 in unsigned arithmetic: a
 * multiply and a shift, where signed division also fixes the sign). */
static inline int32_t aq_cdt_tri_of(int32_t h) { return (int32_t)((uint32_t)h / 3u); }

/* --- aq_cdt_recover.c ------------------------------------------------------ */

struct aq_boundary;
/* Make every boundary edge an edge of the triangulation by flips and mark
 * it constrained.  AQ_ERR_MESH (d filled) if an edge cannot be recovered. */
aq_status aq_cdt_recover(aq_cdt *c, const struct aq_boundary *b, aq_diag *d);
/* Make a-b an edge by flips (within a domain: it may cross no
 * constrained edge) and mark it constrained.  AQ_ERR_MESH if it cannot
 * be recovered (flips may have been made), AQ_ERR_NOMEM. */
aq_status aq_cdt_constrain_edge(aq_cdt *c, int32_t a, int32_t b);
/* Flood-fill domains from every boundary edge; triangles outside every
 * domain keep tdom = -1.  AQ_ERR_MESH if a domain is not closed or two
 * domains meet without a constraint between them. */
aq_status aq_cdt_mark_domains(aq_cdt *c, const struct aq_boundary *b, aq_diag *d);

/* --- aq_refine.c ------------------------------------------------------------ */
/* Insert interior points (frontal Delaunay) until every domain triangle
 * has the size of the spacing field. */
aq_status aq_refine_frontal(aq_cdt *c, int square, aq_diag *d);

/* --- aq_tri_grade.c ---------------------------------------------------------- */
/* Boundary nodes and wells whose spacing the feature-size limit lowered,
 * bucketed for aq_hgrid_limit.  All arrays owned (aq_hgrid_free). */
typedef struct aq_hgrid {
  int32_t n;          /* limited nodes; 0: nothing to limit              */
  double x0, y0, cs;  /* anchor (their box's low corner), cell size      */
  int32_t nx, ny;
  int32_t *cstart;    /* [nx*ny+1] into node                             */
  int32_t *node;      /* [n] point indices of c                          */
} aq_hgrid;
/* Build the grid of c's limited fixed points (h < h0); empty when c has
 * no h0.  AQ_ERR_NOMEM. */
aq_status aq_hgrid_build(aq_hgrid *g, const aq_cdt *c);
void aq_hgrid_free(aq_hgrid *g);
/* min(h, min over limited nodes q of h(q) + c->grade * |p - q|). */
double aq_hgrid_limit(const aq_hgrid *g, const aq_cdt *c, const double p[2], double h);

/* --- aq_tri_smooth.c -------------------------------------------------------- */
/* `passes` passes of Laplacian smoothing of interior points that never
 * invert a triangle, each followed by Lawson flips. */
aq_status aq_tri_smooth(aq_cdt *c, int passes);

/* --- aq_tri_angles.c -------------------------------------------------------- */
/* Move interior points of triangles with an angle under AQ_TRI_REPAIR_DEG
 * where that raises their star's smallest angle, then Lawson flips; never
 * inverts a triangle, never moves boundary nodes or wells. */
void aq_tri_repair_angles(aq_cdt *c);

/* --- aq_tri_fan.c ----------------------------------------------------------- */
/* Tri mode, after the domains are marked and before the front: a graded
 * fan of constrained spokes into each corner at a line or curve node
 * whose two boundary edges differ in length by more than AQ_FAN_RATIO
 * (c->nseed counts the spokes; none unless c has no interior point yet).
 * AQ_ERR_NOMEM. */
aq_status aq_tri_seed_fans(aq_cdt *c, const struct aq_boundary *b);

/* --- aq_tri.c ---------------------------------------------------------------- */
struct aq_tri_opts;
struct aq_mesh2d;
/* aq_tri_mesh with the time of each step in seconds (times may be NULL):
 * [0] boundary insertion, [1] recovery + wells + marking, [2] interior
 * points, [3] smoothing, [4] output.  For bench/bench_tri.c. */
aq_status aq_tri_mesh_timed(const struct aq_boundary *b, const struct aq_tri_opts *opts,
                            struct aq_mesh2d **out, aq_diag *d, double times[5]);

#endif /* AQ_TRI_INTERNAL_H */
