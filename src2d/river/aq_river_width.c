/* aq_river_width.c -- rivers with a width: the model transformation that
 * gives every such reach two real banks (aq_river_apply_width, see
 * aq_river.h).
 *
 * Method.  Every loop edge gets a half width h: W/2 if it is an edge of a
 * reach with width W, else 0.  At every point J that touches a width edge
 * the edges at J are sorted counter-clockwise; between two consecutive
 * edges lies a sector (one domain, or outside).  The sector's corner is
 * where the two edges, each offset by its h into the sector, meet (a mitre;
 * nearly straight sectors give the two offset foot points instead, or one
 * point, their midpoint, when the two half widths are equal; so do two
 * different width edges at an obtuse sector whose mitre lies beyond
 * AQ_RIVER_MITRE_LIMIT larger half widths from the point, a step instead
 * of a corner far along the narrower reach; the river oracle,
 * aq_river_check.c, rebuilds the same corners).  So:
 *   - an ordinary centreline point gives one bank point on each side;
 *   - a junction (three or more width edges) gives one corner per domain
 *     and the corners, in counter-clockwise order, outline the junction
 *     polygon;
 *   - a mouth on the outline gives the bank ends on the outline edges (the
 *     offset line meets the outline edge, taken straight), and the mouth
 *     point itself stays on the outline of the river strip;
 *   - on an h = 0 interface edge that meets a width edge, both domains
 *     must end at the same point: the farther corner is added to the
 *     nearer domain's corner too.
 * Each domain loop then replaces each of its points by the corner of its
 * own sector there (in loop order), which shortens its edges to the banks.
 * With fill-rivers, every reach becomes one strip domain per run between
 * break points (its ends and junctions it passes through): right bank
 * forward, end cap, left bank backward, start cap; every junction with a
 * polygon of at least three points becomes a junction domain.  Strip
 * material = AQ_RIVER_STRIP_MATERIAL + reach index, junction material =
 * AQ_RIVER_JUNCTION_MATERIAL + junction index; names "river_NAME" and
 * "junction_ID" (made unique with a suffix when taken).
 *
 * The new model is written as model-file text and parsed back with
 * aq_model_parse(), so it is validated exactly like a user's file (bank
 * crossings, overlaps, orientation, interfaces).  Errors found that way
 * are reported at the original file and line (the river statement for
 * anything made from a river).  Curved edges that touch a width point
 * become straight; curves keep their untouched runs of >= 2 edges.
 */
#include <ctype.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_internal.h"

/* ---------------------------------------------------------------------------
 * Working data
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

static uint64_t key2(int32_t a, int32_t b) {
  uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
  return ((uint64_t)hi << 32) | lo;
}

static int cmp_u64(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

/* Reach whose width edge is a-b, or -1. */
static int32_t width_reach(const wctx *c, int32_t a, int32_t b) {
  uint64_t k = key2(a, b);
  int32_t lo = 0, hi = c->nekeys;
  while (lo < hi) {
    int32_t mid = (lo + hi) / 2;
    if (c->ekeys[mid] < k) lo = mid + 1;
    else hi = mid;
  }
  return lo < c->nekeys && c->ekeys[lo] == k ? c->ereach[lo] : -1;
}

static aq_status nomem(wctx *c) {
  return aq_diag_set(c->d, AQ_ERR_NOMEM, c->in->path, 0, "out of memory applying river widths");
}

static int cmp_i32(const void *a, const void *b) {
  int32_t x = *(const int32_t *)a, y = *(const int32_t *)b;
  return (x > y) - (x < y);
}

/* An id for a generated point that no point of the file has: the ones after
 * the file's largest id while they fit in an int32, else the gaps between
 * the file's ids from 1 up (a file may use id 2147483647).  -1 when out of
 * memory or of ids. */
static int32_t generated_id(wctx *c) {
  if (c->next_id <= INT32_MAX) return (int32_t)c->next_id++;
  if (!c->free_ids) {
    int32_t n = c->in->npoints;
    c->free_ids = malloc(((size_t)n + 1) * sizeof *c->free_ids);
    if (!c->free_ids) return -1;
    memcpy(c->free_ids, c->in->point_id, (size_t)n * sizeof *c->free_ids);
    qsort(c->free_ids, (size_t)n, sizeof *c->free_ids, cmp_i32);
    c->nfree_ids = n;
    c->free_cand = 1;
  }
  while (c->free_k < c->nfree_ids && c->free_ids[c->free_k] <= c->free_cand) {
    if (c->free_ids[c->free_k] == c->free_cand) c->free_cand++;
    c->free_k++;
  }
  return c->free_cand <= INT32_MAX ? (int32_t)c->free_cand++ : -1;
}

/* New point in the table (or the existing one at exactly these coordinates
 * made for the same point J: J's points are made one after the other). */
static int32_t add_point(wctx *c, apt *a, double x, double y, int32_t owner) {
  for (int32_t i = a->first_new; i < c->np_tab; i++)
    if (c->txy[2 * i] == x && c->txy[2 * i + 1] == y) return i;
  if (c->np_tab == c->cap_tab) {
    int32_t cap = c->cap_tab * 2 + 16;
    double *xy = realloc(c->txy, 2 * (size_t)cap * sizeof *xy);
    if (xy) c->txy = xy;
    double *sp = xy ? realloc(c->tsp, (size_t)cap * sizeof *sp) : NULL;
    if (sp) c->tsp = sp;
    int32_t *ln = sp ? realloc(c->tline, (size_t)cap * sizeof *ln) : NULL;
    if (ln) c->tline = ln;
    int32_t *ow = ln ? realloc(c->towner, (size_t)cap * sizeof *ow) : NULL;
    if (ow) c->towner = ow;
    int32_t *sr = ow ? realloc(c->tsrc, (size_t)cap * sizeof *sr) : NULL;
    if (sr) c->tsrc = sr;
    int32_t *id = sr ? realloc(c->tid, (size_t)cap * sizeof *id) : NULL;
    if (id) c->tid = id;
    uint8_t *us = id ? realloc(c->tused, (size_t)cap) : NULL;
    if (us) c->tused = us;
    if (!us) return -1;
    c->cap_tab = cap;
  }
  int32_t i = c->np_tab++;
  c->txy[2 * i] = x;
  c->txy[2 * i + 1] = y;
  c->tsp[i] = c->in->point_spacing[a->p];
  c->tline[i] = owner >= 0 ? c->in->river_line[owner] : c->in->point_line[a->p];
  c->towner[i] = owner;
  c->tsrc[i] = a->p;
  c->tid[i] = generated_id(c);
  if (c->tid[i] < 0) return -1;
  c->tused[i] = 0;
  return i;
}

/* ---------------------------------------------------------------------------
 * Corners at one point
 * ------------------------------------------------------------------------- */

static const char *rname(const wctx *c, int32_t r) { return r >= 0 ? c->in->river_name[r] : "?"; }

/* The two edges of sector i at a point: unit directions from the point,
 * normals into the sector, lengths and half widths. */
typedef struct sector_edges {
  const double *J;           /* the point                                */
  double ui[2], uj[2];       /* edges i and i+1, away from J             */
  double ni[2], nj[2];       /* left of edge i, right of edge j: inwards */
  double li, lj, hi, hj;     /* their lengths and half widths            */
} sector_edges;

static sector_edges sector_edges_of(const aq_model *m, const apt *a, int32_t i) {
  sector_edges g;
  int32_t j = (i + 1) % a->k;
  g.J = m->point_xy + 2 * a->p;
  const double *J = g.J, *Pi = m->point_xy + 2 * a->nbr[i], *Pj = m->point_xy + 2 * a->nbr[j];
  g.li = hypot(Pi[0] - J[0], Pi[1] - J[1]);
  g.lj = hypot(Pj[0] - J[0], Pj[1] - J[1]);
  g.ui[0] = (Pi[0] - J[0]) / g.li; g.ui[1] = (Pi[1] - J[1]) / g.li;
  g.uj[0] = (Pj[0] - J[0]) / g.lj; g.uj[1] = (Pj[1] - J[1]) / g.lj;
  g.ni[0] = -g.ui[1]; g.ni[1] = g.ui[0];
  g.nj[0] = g.uj[1]; g.nj[1] = -g.uj[0];
  g.hi = a->h[i];
  g.hj = a->h[j];
  return g;
}

/* The corner points of sector i at a where a width edge meets it (see the
 * file comment): the mitre, or the two foot points (one, their midpoint,
 * when the half widths are equal).  Out: X[0..*nx). */
static aq_status corner_points(wctx *c, const apt *a, int32_t i, int32_t owner, const sector_edges *g,
                               double X[2][2], int *nx) {
  const aq_model *m = c->in;
  const double *J = g->J, *ui = g->ui, *uj = g->uj, *ni = g->ni, *nj = g->nj;
  double hi = g->hi, hj = g->hj, li = g->li, lj = g->lj;
  double cr = ui[0] * uj[1] - ui[1] * uj[0], dt = ui[0] * uj[0] + ui[1] * uj[1];
  if (fabs(cr) < AQ_RIVER_STRAIGHT_SIN && dt < 0) { /* straight through: the two foot points */
    X[0][0] = J[0] + hi * ni[0]; X[0][1] = J[1] + hi * ni[1];
    X[1][0] = J[0] + hj * nj[0]; X[1][1] = J[1] + hj * nj[1];
    *nx = 2;
    if (fabs(hi - hj) <= AQ_RIVER_EQUAL_HALF_WIDTH * (hi + hj)) {
      X[0][0] = 0.5 * (X[0][0] + X[1][0]);
      X[0][1] = 0.5 * (X[0][1] + X[1][1]);
      *nx = 1;
    }
    return AQ_OK;
  }
  if (fabs(cr) < AQ_RIVER_OVERLAP_SIN)
    return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->river_line[owner],
                       "river '%s': edges at point %d overlap", rname(c, owner), (int)m->point_id[a->p]);
  /* J + hi ni + s ui = J + hj nj + t uj */
  double rx = hj * nj[0] - hi * ni[0], ry = hj * nj[1] - hi * ni[1];
  double sp = (rx * uj[1] - ry * uj[0]) / cr; /* along edge i */
  double tp = (rx * ui[1] - ry * ui[0]) / cr; /* along edge j */
  double far = hypot(hi * ni[0] + sp * ui[0], hi * ni[1] + sp * ui[1]);
  if (hi > 0 && hj > 0 && dt < 0 && far > AQ_RIVER_MITRE_LIMIT * fmax(hi, hj)) {
    /* two widths meeting nearly straight: a step at the feet, as when
     * straight through (the mitre would run far along the narrower) */
    X[0][0] = J[0] + hi * ni[0]; X[0][1] = J[1] + hi * ni[1];
    X[1][0] = J[0] + hj * nj[0]; X[1][1] = J[1] + hj * nj[1];
    *nx = 2;
  } else if ((cr > 0 && (sp >= li || tp >= lj)) || sp >= li || tp >= lj) {
    return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->river_line[owner],
                       "river '%s': width %g is too large at point %d (the bank corner lies "
                       "beyond edge %d-%d)", rname(c, owner), 2 * (hi > hj ? hi : hj),
                       (int)m->point_id[a->p], (int)m->point_id[a->p],
                       (int)m->point_id[sp >= li ? a->nbr[i] : a->nbr[(i + 1) % a->k]]);
  } else {
    X[0][0] = J[0] + hi * ni[0] + sp * ui[0];
    X[0][1] = J[1] + hi * ni[1] + sp * ui[1];
    *nx = 1;
  }
  return AQ_OK;
}

/* Corner of sector i at a (edges i and i+1). */
static aq_status sector_corner(wctx *c, apt *a, int32_t i) {
  int32_t j = (i + 1) % a->k;
  sector_edges g = sector_edges_of(c->in, a, i);
  sector *s = &a->sec[i];
  s->np = 0;
  int32_t owner = a->reach[j] >= 0 && (a->reach[i] < 0 || a->h[j] > a->h[i]) ? a->reach[j] : a->reach[i];
  if (g.hi == 0 && g.hj == 0) {
    s->pt[s->np++] = a->p;
    return AQ_OK;
  }
  double X[2][2];
  int nx = 0;
  aq_status st = corner_points(c, a, i, owner, &g, X, &nx);
  if (st) return st;
  for (int q = 0; q < nx; q++) {
    int32_t t = (X[q][0] == g.J[0] && X[q][1] == g.J[1]) ? a->p : add_point(c, a, X[q][0], X[q][1], owner);
    if (t < 0) return nomem(c);
    if (s->np == 0 || s->pt[s->np - 1] != t) s->pt[s->np++] = t;
  }
  return AQ_OK;
}

static double along(const wctx *c, const apt *a, int32_t i, int32_t t) {
  const double *J = c->in->point_xy + 2 * a->p, *Q = c->in->point_xy + 2 * a->nbr[i];
  double ux = Q[0] - J[0], uy = Q[1] - J[1], l = hypot(ux, uy);
  return ((c->txy[2 * t] - J[0]) * ux + (c->txy[2 * t + 1] - J[1]) * uy) / l;
}

/* On h = 0 interface edges at a, both neighbouring domains must end at
 * the same (farther) corner. */
static aq_status unify_zero_edges(wctx *c, apt *a) {
  for (int32_t i = 0; i < a->k; i++) {
    if (a->h[i] != 0) continue;
    sector *sb = &a->sec[(i + a->k - 1) % a->k], *sa = &a->sec[i];
    if (sb->dom < 0 || sa->dom < 0 || sb == sa) continue;
    int32_t pb = sb->pt[sb->np - 1], pa = sa->pt[0];
    if (pb == pa) continue;
    double tb = along(c, a, i, pb), ta = along(c, a, i, pa);
    if (sb->np >= MAXC || sa->np >= MAXC)
      return aq_diag_set(c->d, AQ_ERR_GEOMETRY, c->in->path, c->in->point_line[a->p],
                         "too many edges meet the river at point %d", (int)c->in->point_id[a->p]);
    if (ta < tb) { /* sector a is nearer: prepend b's corner */
      memmove(sa->pt + 1, sa->pt, (size_t)sa->np * sizeof *sa->pt);
      sa->pt[0] = pb;
      sa->np++;
    } else {
      sb->pt[sb->np++] = pa;
    }
  }
  return AQ_OK;
}

typedef struct nbr_ang { int32_t q; double ang; } nbr_ang;

static int by_angle(const void *x, const void *y) {
  const nbr_ang *a = x, *b = y;
  return (a->ang > b->ang) - (a->ang < b->ang);
}

/* Every point's neighbours along the loops: directed pairs p << 32 | q,
 * sorted, each once.  Out: *dir_out (caller frees), *nd_out. */
static aq_status loop_neighbours(wctx *c, uint64_t **dir_out, size_t *nd_out) {
  const aq_model *m = c->in;
  int32_t nl = m->loop_start[m->nloops];
  uint64_t *dir = malloc(2 * ((size_t)nl + 1) * sizeof *dir);
  if (!dir) return nomem(c);
  size_t nd = 0;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      uint32_t p = (uint32_t)m->loop_pts[s0 + k], q = (uint32_t)m->loop_pts[s0 + (k + 1) % n];
      dir[nd++] = ((uint64_t)p << 32) | q;
      dir[nd++] = ((uint64_t)q << 32) | p;
    }
  }
  qsort(dir, nd, sizeof *dir, cmp_u64);
  size_t u = 0;
  for (size_t i = 0; i < nd; i++)
    if (u == 0 || dir[i] != dir[u - 1]) dir[u++] = dir[i];
  *dir_out = dir;
  *nd_out = u;
  return AQ_OK;
}

/* Point p, touching w width edges, with its k edges to the neighbours
 * dir[0..k) (low halves): the next entry of c->pts, the edges in
 * counter-clockwise order with their reaches and half widths, the
 * sectors without owner yet. */
static aq_status apt_make(wctx *c, int32_t p, const uint64_t *dir, int32_t k, int32_t w) {
  const aq_model *m = c->in;
  apt *a = &c->pts[c->npts++]; /* counted first: free_ctx frees a partial one */
  a->p = p;
  a->k = k;
  a->w = w;
  nbr_ang *na = malloc((size_t)a->k * sizeof *na);
  a->nbr = malloc((size_t)a->k * sizeof *a->nbr);
  a->h = malloc((size_t)a->k * sizeof *a->h);
  a->reach = malloc((size_t)a->k * sizeof *a->reach);
  a->sec = calloc((size_t)a->k, sizeof *a->sec);
  if (!na || !a->nbr || !a->h || !a->reach || !a->sec) {
    free(na);
    return nomem(c);
  }
  c->aff[p] = c->npts - 1;
  const double *J = m->point_xy + 2 * p;
  for (int32_t t = 0; t < a->k; t++) {
    int32_t q = (int32_t)(dir[t] & 0xffffffffu);
    na[t].q = q;
    na[t].ang = atan2(m->point_xy[2 * q + 1] - J[1], m->point_xy[2 * q] - J[0]);
  }
  qsort(na, (size_t)a->k, sizeof *na, by_angle);
  for (int32_t t = 0; t < a->k; t++) {
    a->nbr[t] = na[t].q;
    a->reach[t] = width_reach(c, p, na[t].q);
    a->h[t] = a->reach[t] >= 0 ? 0.5 * m->river_width[a->reach[t]] : 0.0;
    a->sec[t].dom = -1;
  }
  free(na);
  return AQ_OK;
}

/* Sector owners: loop ... A, J, B ... owns the sector from J->B to J->A. */
static aq_status sector_owners(wctx *c) {
  const aq_model *m = c->in;
  int32_t *ldom = malloc(((size_t)m->nloops + 1) * sizeof *ldom);
  if (!ldom) return nomem(c);
  for (int32_t dm = 0; dm < m->ndomains; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) ldom[l] = dm;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      int32_t J = m->loop_pts[s0 + k];
      if (c->aff[J] < 0) continue;
      apt *a = &c->pts[c->aff[J]];
      int32_t A = m->loop_pts[s0 + (k + n - 1) % n], B = m->loop_pts[s0 + (k + 1) % n];
      for (int32_t t = 0; t < a->k; t++)
        if (a->nbr[t] == B && a->nbr[(t + 1) % a->k] == A) a->sec[t].dom = ldom[l];
    }
  }
  free(ldom);
  return AQ_OK;
}

/* Build the edges, sectors and corners of every point touching a width edge. */
static aq_status build_points(wctx *c) {
  uint64_t *dir = NULL;
  size_t nd = 0;
  aq_status s = loop_neighbours(c, &dir, &nd);
  if (s) return s;
  c->pts = calloc((size_t)c->in->npoints + 1, sizeof *c->pts);
  if (!c->pts) s = nomem(c);
  for (size_t i = 0; i < nd && !s;) {
    int32_t p = (int32_t)(dir[i] >> 32);
    size_t j = i;
    int32_t w = 0;
    while (j < nd && (int32_t)(dir[j] >> 32) == p) {
      if (width_reach(c, p, (int32_t)(dir[j] & 0xffffffffu)) >= 0) w++;
      j++;
    }
    if (w > 0) s = apt_make(c, p, dir + i, (int32_t)(j - i), w);
    i = j;
  }
  free(dir);
  if (!s) s = sector_owners(c);
  for (int32_t i = 0; i < c->npts && !s; i++) {
    apt *a = &c->pts[i];
    a->first_new = c->np_tab;
    for (int32_t t = 0; t < a->k && !s; t++) s = sector_corner(c, a, t);
    if (!s) s = unify_zero_edges(c, a);
  }
  return s;
}

/* Index of neighbour q among a's edges. */
static int32_t edge_ix(const apt *a, int32_t q) {
  for (int32_t t = 0; t < a->k; t++)
    if (a->nbr[t] == q) return t;
  return -1;
}

/* ---------------------------------------------------------------------------
 * Loops
 * ------------------------------------------------------------------------- */

/* Start a new loop at the end of the buffer; returns its first slot. */
static int32_t ib_open(ibuf *b) {
  b->open = b->n;
  return b->open;
}

static void ib_push(ibuf *b, int32_t x) {
  if (b->oom) return;
  if (b->n > b->open && b->v[b->n - 1] == x) return;
  if (b->n == b->cap) {
    int32_t c = b->cap * 2 + 32;
    int32_t *nv = realloc(b->v, (size_t)c * sizeof *nv);
    if (!nv) { b->oom = 1; return; }
    b->v = nv;
    b->cap = c;
  }
  b->v[b->n++] = x;
}

/* Close a loop buffer: drop a last point equal to the first. */
static void ib_close(ibuf *b, int32_t from) {
  while (b->n - from > 1 && b->v[b->n - 1] == b->v[from]) b->n--;
}

static void push_sector(ibuf *b, const sector *s, int reverse) {
  for (int32_t q = 0; q < s->np; q++) ib_push(b, s->pt[reverse ? s->np - 1 - q : q]);
}

/* All sectors of a CCW from sector i0 round to sector i0-1. */
static void push_all(ibuf *b, const apt *a, int32_t i0) {
  for (int32_t t = 0; t < a->k; t++) push_sector(b, &a->sec[(i0 + t) % a->k], 0);
}

/* Sectors i0, i0+1, ... up to but not including i1 (CCW). */
static void push_range(ibuf *b, const apt *a, int32_t i0, int32_t i1) {
  for (int32_t t = i0; t != i1; t = (t + 1) % a->k) push_sector(b, &a->sec[t], 0);
}

static const sector *sec_at(const apt *a, int32_t i) { return &a->sec[((i % a->k) + a->k) % a->k]; }

/* ---------------------------------------------------------------------------
 * Names of the new domains
 * ------------------------------------------------------------------------- */

static int name_taken(const aq_model *m, char **extra, int32_t nextra, const char *s) {
  for (int32_t i = 0; i < m->ndomains; i++)
    if (strcmp(m->domain_name[i], s) == 0) return 1;
  for (int32_t i = 0; i < nextra; i++)
    if (strcmp(extra[i], s) == 0) return 1;
  return 0;
}

/* printf into a fresh string of the right size (names have no length
 * limit); NULL when out of memory. */
static char *str_printf(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) return NULL;
  char *buf = malloc((size_t)n + 1);
  if (!buf) return NULL;
  va_start(ap, fmt);
  vsnprintf(buf, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return buf;
}

/* base, or base_2, base_3, ... when taken; NULL when out of memory. */
static char *unique_name(const aq_model *m, char **extra, int32_t nextra, const char *base) {
  char *name = str_printf("%s", base);
  for (int k = 2; name && name_taken(m, extra, nextra, name); k++) {
    free(name);
    name = str_printf("%s_%d", base, k);
  }
  return name;
}

/* ---------------------------------------------------------------------------
 * Context
 * ------------------------------------------------------------------------- */

static void free_ctx(wctx *c) {
  for (int32_t i = 0; i < c->npts; i++) {
    free(c->pts[i].nbr); free(c->pts[i].h); free(c->pts[i].reach); free(c->pts[i].sec);
  }
  free(c->pts); free(c->txy); free(c->tsp); free(c->tline); free(c->towner); free(c->tsrc); free(c->tid); free(c->free_ids);
  free(c->tused); free(c->aff); free(c->ekeys); free(c->ereach);
  if (c->nds)
    for (int32_t i = 0; i < c->nnd; i++) free(c->nds[i].name);
  free(c->nds); free(c->ndnames); free(c->loop_of_dom); free(c->lb.v);
}

void aq_river_map_free(aq_river_map *mp) {
  if (!mp) return;
  for (int32_t r = 0; r < mp->nreaches; r++) free(mp->reach_name ? mp->reach_name[r] : NULL);
  free(mp->reach_name); free(mp->reach_width); free(mp->cl_xy);
  free(mp->point_new); free(mp->reach_new); free(mp->reach_start); free(mp->cl_point);
  free(mp->cl_junction); free(mp->left_a); free(mp->left_b); free(mp->right_a);
  free(mp->right_b); free(mp->cl_new); free(mp->left_dom); free(mp->right_dom); free(mp->corner_start);
  free(mp->corner_pt); free(mp->corner_dom); free(mp->strip_domain);
  free(mp->junction_domain); free(mp->junction_point);
  memset(mp, 0, sizeof *mp);
}

static aq_status map_alloc(aq_river_map *mp, const aq_model *in) {
  memset(mp, 0, sizeof *mp);
  int32_t nr = in->nrivers, ns = in->river_start[nr], np = in->npoints;
  mp->nreaches = nr;
  mp->npoints_in = np;
  mp->ndomains_in = in->ndomains;
  mp->point_new = malloc(((size_t)np + 1) * sizeof(int32_t));
  mp->reach_new = malloc(((size_t)nr + 1) * sizeof(int32_t));
  mp->reach_start = malloc(((size_t)nr + 1) * sizeof(int32_t));
  mp->reach_name = calloc((size_t)nr + 1, sizeof(char *));
  mp->reach_width = malloc(((size_t)nr + 1) * sizeof(double));
  mp->cl_point = malloc(((size_t)ns + 1) * sizeof(int32_t));
  mp->cl_xy = malloc(2 * ((size_t)ns + 1) * sizeof(double));
  mp->cl_junction = calloc((size_t)ns + 1, 1);
  int32_t **pp[] = {&mp->left_a, &mp->left_b, &mp->right_a, &mp->right_b, &mp->left_dom, &mp->right_dom, &mp->cl_new};
  int ok = mp->point_new && mp->reach_new && mp->reach_start && mp->reach_name && mp->reach_width &&
           mp->cl_point && mp->cl_xy && mp->cl_junction;
  for (int i = 0; i < 7; i++) {
    *pp[i] = malloc(((size_t)ns + 1) * sizeof(int32_t));
    if (!*pp[i]) ok = 0;
    else for (int32_t k = 0; k < ns; k++) (*pp[i])[k] = -1;
  }
  mp->corner_start = calloc((size_t)ns + 2, sizeof(int32_t));
  mp->strip_domain = malloc(((size_t)nr + 1) * sizeof(int32_t));
  if (!ok || !mp->corner_start || !mp->strip_domain) return AQ_ERR_NOMEM;
  for (int32_t r = 0; r <= nr; r++) mp->reach_start[r] = in->river_start[r];
  for (int32_t r = 0; r < nr; r++) {
    mp->reach_width[r] = in->river_width[r];
    mp->strip_domain[r] = -1;
    if (!(mp->reach_name[r] = strdup(in->river_name[r]))) return AQ_ERR_NOMEM;
  }
  for (int32_t k = 0; k < ns; k++) {
    int32_t p = in->river_pts[k];
    mp->cl_point[k] = p;
    mp->cl_xy[2 * k] = in->point_xy[2 * p];
    mp->cl_xy[2 * k + 1] = in->point_xy[2 * p + 1];
  }
  return AQ_OK;
}

/* Centreline junctions: >= 2 reaches or >= 3 domains at the point. */
static aq_status map_junctions(aq_river_map *mp, const aq_model *in) {
  int32_t nr = in->nrivers, ns = in->river_start[nr], np = in->npoints;
  int32_t *nreach = calloc((size_t)np + 1, sizeof *nreach), *ndom = calloc((size_t)np + 1, sizeof *ndom);
  int32_t *lastr = malloc(((size_t)np + 1) * sizeof *lastr), *lastd = malloc(((size_t)np + 1) * sizeof *lastd);
  if (!nreach || !ndom || !lastr || !lastd) {
    free(nreach); free(ndom); free(lastr); free(lastd);
    return AQ_ERR_NOMEM;
  }
  for (int32_t p = 0; p < np; p++) lastr[p] = lastd[p] = -1;
  for (int32_t r = 0; r < nr; r++)
    for (int32_t k = in->river_start[r]; k < in->river_start[r + 1]; k++) {
      int32_t p = in->river_pts[k];
      if (lastr[p] != r) { lastr[p] = r; nreach[p]++; }
    }
  for (int32_t dm = 0; dm < in->ndomains; dm++)
    for (int32_t l = in->domain_loop_start[dm]; l < in->domain_loop_start[dm + 1]; l++)
      for (int32_t k = in->loop_start[l]; k < in->loop_start[l + 1]; k++) {
        int32_t p = in->loop_pts[k];
        if (lastd[p] != dm) { lastd[p] = dm; ndom[p]++; }
      }
  for (int32_t k = 0; k < ns; k++) {
    int32_t p = in->river_pts[k];
    mp->cl_junction[k] = (int8_t)(nreach[p] >= 2 || ndom[p] >= 3);
  }
  free(nreach); free(ndom); free(lastr); free(lastd);
  return AQ_OK;
}

/* Widths must be >= 0 (0: on the interface); a NaN or negative width is refused. */
static aq_status m_check_widths(const aq_model *in, aq_diag *d) {
  for (int32_t r = 0; r < in->nrivers; r++)
    if (!(in->river_width[r] >= 0) || isinf(in->river_width[r]))
      return aq_diag_set(d, AQ_ERR_MODEL, in->path, in->river_line[r],
                         "width of river '%s' must be > 0 (got %g)", in->river_name[r], in->river_width[r]);
  return AQ_OK;
}

/* The point table, the original points first, and room for the width edges. */
static aq_status init_point_table(wctx *c) {
  const aq_model *m = c->in;
  int32_t np = m->npoints, nr = m->nrivers;
  c->cap_tab = np + 16;
  c->np_tab = np;
  c->txy = malloc(2 * (size_t)c->cap_tab * sizeof *c->txy);
  c->tsp = malloc((size_t)c->cap_tab * sizeof *c->tsp);
  c->tline = malloc((size_t)c->cap_tab * sizeof *c->tline);
  c->towner = malloc((size_t)c->cap_tab * sizeof *c->towner);
  c->tsrc = malloc((size_t)c->cap_tab * sizeof *c->tsrc);
  c->tid = malloc((size_t)c->cap_tab * sizeof *c->tid);
  c->tused = calloc((size_t)c->cap_tab, 1);
  c->aff = malloc(((size_t)np + 1) * sizeof *c->aff);
  int32_t nwe = 0;
  for (int32_t r = 0; r < nr; r++)
    if (m->river_width[r] > 0) nwe += m->river_start[r + 1] - m->river_start[r] - 1;
  c->ekeys = malloc(((size_t)nwe + 1) * sizeof *c->ekeys);
  c->ereach = malloc(((size_t)nwe + 1) * sizeof *c->ereach);
  if (!c->txy || !c->tsp || !c->tline || !c->towner || !c->tsrc || !c->tid || !c->tused || !c->aff || !c->ekeys || !c->ereach)
    return nomem(c);
  c->next_id = 1;
  for (int32_t p = 0; p < np; p++) {
    c->txy[2 * p] = m->point_xy[2 * p];
    c->txy[2 * p + 1] = m->point_xy[2 * p + 1];
    c->tsp[p] = m->point_spacing[p];
    c->tline[p] = m->point_line[p];
    c->towner[p] = -1;
    c->tsrc[p] = -1;
    c->tid[p] = m->point_id[p];
    c->aff[p] = -1;
    if (m->point_id[p] >= c->next_id) c->next_id = (int64_t)m->point_id[p] + 1;
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * Width edges
 * ------------------------------------------------------------------------- */

/* A reach with a width must have two ends. */
static aq_status check_open_reaches(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1];
    if (m->river_pts[k0] == m->river_pts[k1 - 1])
      return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                         "river '%s' with a width is closed (first point = last); a reach with a width must have two ends",
                         m->river_name[r]);
  }
  return AQ_OK;
}

/* Shell sort of n (key, reach) pairs by key. */
static void sort_edge_keys(uint64_t *key, int32_t *reach, int32_t n) {
  for (int32_t gap = n / 2; gap > 0; gap /= 2)
    for (int32_t i = gap; i < n; i++) {
      uint64_t kk = key[i];
      int32_t rr = reach[i], j = i;
      while (j >= gap && key[j - gap] > kk) {
        key[j] = key[j - gap];
        reach[j] = reach[j - gap];
        j -= gap;
      }
      key[j] = kk;
      reach[j] = rr;
    }
}

/* The sorted width-edge table; an edge in two width reaches is an error. */
static aq_status collect_width_edges(wctx *c) {
  const aq_model *m = c->in;
  int32_t idx = 0;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    for (int32_t k = m->river_start[r]; k + 1 < m->river_start[r + 1]; k++) {
      c->ekeys[idx] = key2(m->river_pts[k], m->river_pts[k + 1]);
      c->ereach[idx] = r;
      idx++;
    }
  }
  sort_edge_keys(c->ekeys, c->ereach, idx);
  c->nekeys = idx;
  for (int32_t i = 1; i < idx; i++)
    if (c->ekeys[i] == c->ekeys[i - 1]) {
      int32_t r = c->ereach[i] > c->ereach[i - 1] ? c->ereach[i] : c->ereach[i - 1];
      return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                         "river '%s': edge %d-%d is already part of river '%s'", m->river_name[r],
                         (int)m->point_id[(int32_t)(c->ekeys[i] & 0xffffffffu)],
                         (int)m->point_id[(int32_t)(c->ekeys[i] >> 32)],
                         m->river_name[c->ereach[i] == r ? c->ereach[i - 1] : c->ereach[i]]);
    }
  return AQ_OK;
}

/* Strips break at the ends of reaches with a width and at junctions. */
static void mark_breaks(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1];
    for (int32_t k = k0; k < k1; k++) {
      apt *a = &c->pts[c->aff[m->river_pts[k]]];
      if (k == k0 || k == k1 - 1 || a->w >= 3) a->brk = 1;
    }
  }
}

/* ---------------------------------------------------------------------------
 * The loops of the new model
 * ------------------------------------------------------------------------- */

/* Each original loop with every point replaced by its own sector's corner. */
static aq_status build_domain_loops(wctx *c) {
  const aq_model *m = c->in;
  ibuf *lb = &c->lb;
  c->loop_of_dom = malloc(((size_t)m->nloops + 1) * 2 * sizeof *c->loop_of_dom);
  if (!c->loop_of_dom) return nomem(c);
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0, from = ib_open(lb), ldm = 0;
    while (ldm + 1 < m->ndomains && m->domain_loop_start[ldm + 1] <= l) ldm++;
    for (int32_t k = 0; k < n; k++) {
      int32_t J = m->loop_pts[s0 + k];
      if (c->aff[J] < 0) { ib_push(lb, J); continue; }
      apt *a = &c->pts[c->aff[J]];
      int32_t A = m->loop_pts[s0 + (k + n - 1) % n], B = m->loop_pts[s0 + (k + 1) % n];
      int32_t ib = edge_ix(a, B);
      if (ib < 0 || a->nbr[(ib + 1) % a->k] != A)
        return aq_diag_set(c->d, AQ_ERR_INTERNAL, m->path, m->loop_line[l], "river width: sector not found");
      push_sector(lb, &a->sec[ib], 1);
    }
    if (lb->oom) return nomem(c);
    ib_close(lb, from);
    c->loop_of_dom[2 * l] = from;
    c->loop_of_dom[2 * l + 1] = lb->n;
    if (lb->n - from < 3)
      return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->loop_line[l],
                         "the river banks leave this loop of domain '%s' with fewer than 3 points",
                         m->domain_name[ldm]);
  }
  return AQ_OK;
}

/* Record the loop lb[from..] as new domain number c->nnd. */
static aq_status add_new_domain(wctx *c, char *base, int32_t material, int32_t owner, int32_t from) {
  if (!base) return nomem(c);
  newdom *nd = &c->nds[c->nnd];
  nd->name = unique_name(c->in, c->ndnames, c->nnd, base);
  free(base);
  if (!nd->name) return nomem(c);
  c->ndnames[c->nnd] = nd->name;
  nd->material = material;
  nd->line = c->in->river_line[owner];
  nd->owner = owner;
  nd->lstart = from;
  nd->lend = c->lb.n;
  c->nnd++;
  return AQ_OK;
}

/* Twice the signed area of the loop lb[from..]. */
static double loop_area2(const wctx *c, int32_t from) {
  const ibuf *lb = &c->lb;
  double area2 = 0;
  for (int32_t z = from; z < lb->n; z++) {
    int32_t p0 = lb->v[z], p1 = lb->v[z + 1 < lb->n ? z + 1 : from];
    area2 += c->txy[2 * p0] * c->txy[2 * p1 + 1] - c->txy[2 * p1] * c->txy[2 * p0 + 1];
  }
  return area2;
}

/* The junction polygon at a (its corners in CCW order) when it has at
 * least three points; a junction domain too with fill-rivers. */
static aq_status build_junction(wctx *c, const apt *a) {
  const aq_model *m = c->in;
  aq_river_map *mp = c->mp;
  ibuf *lb = &c->lb;
  int32_t from = ib_open(lb);
  push_all(lb, a, 0);
  if (lb->oom) return nomem(c);
  ib_close(lb, from);
  int32_t npoly = lb->n - from, owner = -1;
  for (int32_t q = 0; q < a->k && owner < 0; q++) owner = a->reach[q];
  if (npoly >= 3 && !(loop_area2(c, from) > 0))
    return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->river_line[owner],
                       "river '%s': no room for a junction polygon at point %d (the banks of "
                       "the reaches meeting there overlap: use smaller widths, and a width on "
                       "every reach meeting there)",
                       m->river_name[owner], (int)m->point_id[a->p]);
  if (npoly >= 3) {
    int32_t jx = mp->njunctions++;
    mp->junction_point[jx] = a->p;
    mp->junction_domain[jx] = -1;
    if (m->fill_rivers) {
      mp->junction_domain[jx] = m->ndomains + c->nnd;
      return add_new_domain(c, str_printf("junction_%d", (int)m->point_id[a->p]),
                            AQ_RIVER_JUNCTION_MATERIAL + jx, owner, from);
    }
  }
  lb->n = from; /* not kept */
  return AQ_OK;
}

static aq_status build_junctions(wctx *c) {
  const aq_model *m = c->in;
  size_t cap = (size_t)m->river_start[m->nrivers] + (size_t)c->npts + 1;
  c->nds = calloc(cap, sizeof *c->nds);
  c->ndnames = calloc(cap, sizeof *c->ndnames);
  c->mp->junction_domain = malloc(((size_t)c->npts + 1) * sizeof(int32_t));
  c->mp->junction_point = malloc(((size_t)c->npts + 1) * sizeof(int32_t));
  if (!c->nds || !c->ndnames || !c->mp->junction_domain || !c->mp->junction_point) return nomem(c);
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < c->npts && !s; i++)
    if (c->pts[i].brk && c->pts[i].w >= 2) s = build_junction(c, &c->pts[i]);
  return s;
}

static const apt *apt_of(const wctx *c, int32_t p) { return &c->pts[c->aff[p]]; }

/* Cap of a strip at a, i its edge along the strip: across a junction from
 * one bank to the other, else round the river's end. */
static void push_cap(ibuf *lb, const apt *a, int32_t i) {
  if (a->w >= 2) {
    ib_push(lb, sec_at(a, i)->pt[0]);
    const sector *sb = sec_at(a, i - 1);
    ib_push(lb, sb->pt[sb->np - 1]);
  } else {
    push_all(lb, a, i);
  }
}

/* The outline of reach r's strip from centreline entry ka to kb: start
 * cap, right bank forward, end cap, left bank backward. */
static void push_strip(wctx *c, int32_t ka, int32_t kb) {
  const int32_t *rp = c->in->river_pts;
  ibuf *lb = &c->lb;
  const apt *a0 = apt_of(c, rp[ka]);
  push_cap(lb, a0, edge_ix(a0, rp[ka + 1]));
  for (int32_t k = ka + 1; k < kb; k++) {
    const apt *a = apt_of(c, rp[k]);
    push_range(lb, a, edge_ix(a, rp[k - 1]), edge_ix(a, rp[k + 1]));
  }
  const apt *a1 = apt_of(c, rp[kb]);
  push_cap(lb, a1, edge_ix(a1, rp[kb - 1]));
  for (int32_t k = kb - 1; k > ka; k--) {
    const apt *a = apt_of(c, rp[k]);
    push_range(lb, a, edge_ix(a, rp[k + 1]), edge_ix(a, rp[k - 1]));
  }
}

/* One strip domain per run of reach r between break points. */
static aq_status build_strips_of(wctx *c, int32_t r) {
  const aq_model *m = c->in;
  int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1], piece = 0;
  for (int32_t ka = k0; ka + 1 < k1; piece++) {
    int32_t kb = ka + 1;
    while (kb < k1 - 1 && !apt_of(c, m->river_pts[kb])->brk) kb++;
    int32_t from = ib_open(&c->lb);
    push_strip(c, ka, kb);
    if (c->lb.oom) return nomem(c);
    ib_close(&c->lb, from);
    char *base = piece == 0 && kb == k1 - 1 ? str_printf("river_%s", m->river_name[r])
                                            : str_printf("river_%s_%d", m->river_name[r], (int)piece + 1);
    if (piece == 0) c->mp->strip_domain[r] = m->ndomains + c->nnd;
    aq_status s = add_new_domain(c, base, AQ_RIVER_STRIP_MATERIAL + r, r, from);
    if (s) return s;
    ka = kb;
  }
  return AQ_OK;
}

static aq_status build_strips(wctx *c) {
  aq_status s = AQ_OK;
  for (int32_t r = 0; r < c->in->nrivers && c->in->fill_rivers && !s; r++)
    if (c->in->river_width[r] > 0) s = build_strips_of(c, r);
  return s;
}

/* ---------------------------------------------------------------------------
 * The map: banks and corners per centreline point
 * ------------------------------------------------------------------------- */

/* The sector's corner point nearest to J (the first of equals). */
static int32_t nearest_corner(const wctx *c, const sector *sc, const double *J) {
  int32_t best = sc->pt[0];
  for (int32_t z = 1; z < sc->np; z++) {
    int32_t pz = sc->pt[z];
    if (hypot(c->txy[2 * pz] - J[0], c->txy[2 * pz + 1] - J[1]) <
        hypot(c->txy[2 * best] - J[0], c->txy[2 * best + 1] - J[1]))
      best = pz;
  }
  return best;
}

/* Append (table point, domain) to the map's corner list. */
static aq_status push_corner(wctx *c, int32_t pt, int32_t dom) {
  aq_river_map *mp = c->mp;
  if (c->ncor == c->ncor_cap) {
    int32_t cap = c->ncor_cap ? 2 * c->ncor_cap : 16;
    int32_t *x1 = realloc(mp->corner_pt, (size_t)cap * sizeof *x1);
    if (x1) mp->corner_pt = x1;
    int32_t *x2 = x1 ? realloc(mp->corner_dom, (size_t)cap * sizeof *x2) : NULL;
    if (x2) mp->corner_dom = x2;
    if (!x2) return nomem(c);
    c->ncor_cap = cap;
  }
  mp->corner_pt[c->ncor] = pt; /* table index, renumbered at the end */
  mp->corner_dom[c->ncor++] = dom;
  return AQ_OK;
}

/* Banks of reach r's centreline edge k (from a to b): their ends, their
 * domains; both must run the same way as the centreline edge. */
static aq_status map_bank_pair(wctx *c, int32_t r, int32_t k, const apt *a, const apt *b) {
  const aq_model *m = c->in;
  aq_river_map *mp = c->mp;
  int32_t io = edge_ix(a, m->river_pts[k + 1]), ii = edge_ix(b, m->river_pts[k]);
  const sector *la = sec_at(a, io), *ra = sec_at(a, io - 1);
  const sector *lbs = sec_at(b, ii - 1), *rb = sec_at(b, ii);
  mp->left_a[k] = la->pt[0];
  mp->right_a[k] = ra->pt[ra->np - 1];
  mp->left_b[k] = lbs->pt[lbs->np - 1];
  mp->right_b[k] = rb->pt[0];
  mp->left_dom[k] = la->dom;
  mp->right_dom[k] = ra->dom;
  const double *P0 = m->point_xy + 2 * a->p, *P1 = m->point_xy + 2 * b->p;
  double ux = P1[0] - P0[0], uy = P1[1] - P0[1];
  double dl = (c->txy[2 * mp->left_b[k]] - c->txy[2 * mp->left_a[k]]) * ux +
              (c->txy[2 * mp->left_b[k] + 1] - c->txy[2 * mp->left_a[k] + 1]) * uy;
  double dr = (c->txy[2 * mp->right_b[k]] - c->txy[2 * mp->right_a[k]]) * ux +
              (c->txy[2 * mp->right_b[k] + 1] - c->txy[2 * mp->right_a[k] + 1]) * uy;
  if (!(dl > 0) || !(dr > 0))
    return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->river_line[r],
                       "river '%s': width %g is too large for its edge %d-%d (a bank would "
                       "run backwards between the corners at its ends)", m->river_name[r],
                       m->river_width[r], (int)m->point_id[a->p], (int)m->point_id[b->p]);
  if (la->dom < 0 || ra->dom < 0)
    return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                       "river '%s': edge %d-%d is not between two domains", m->river_name[r],
                       (int)m->point_id[a->p], (int)m->point_id[b->p]);
  return AQ_OK;
}

/* Corners (one per domain around the point) and banks of reach r. */
static aq_status map_reach(wctx *c, int32_t r) {
  const aq_model *m = c->in;
  int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1];
  for (int32_t k = k0; k < k1; k++) {
    c->mp->corner_start[k] = c->ncor;
    if (!(m->river_width[r] > 0)) continue;
    const apt *a = apt_of(c, m->river_pts[k]);
    const double *J = m->point_xy + 2 * a->p;
    for (int32_t q = 0; q < a->k; q++) {
      const sector *sc = &a->sec[q];
      if (sc->dom < 0) continue;
      aq_status s = push_corner(c, nearest_corner(c, sc, J), sc->dom);
      if (s) return s;
    }
    if (k + 1 < k1) {
      aq_status s = map_bank_pair(c, r, k, a, apt_of(c, m->river_pts[k + 1]));
      if (s) return s;
    }
  }
  return AQ_OK;
}

static aq_status map_banks_and_corners(wctx *c) {
  const aq_model *m = c->in;
  c->mp->corner_pt = malloc(16 * sizeof(int32_t));
  c->mp->corner_dom = malloc(16 * sizeof(int32_t));
  if (!c->mp->corner_pt || !c->mp->corner_dom) return nomem(c);
  c->ncor_cap = 16;
  for (int32_t r = 0; r < m->nrivers; r++) {
    aq_status s = map_reach(c, r);
    if (s) return s;
  }
  c->mp->corner_start[m->river_start[m->nrivers]] = c->ncor;
  return AQ_OK;
}

/* Width-0 reaches stay; one ending where reaches with a width meet starts
 * at the common corner of the two domains on its first edge. */
static aq_status keep_zero_reaches(wctx *c) {
  const aq_model *m = c->in;
  aq_river_map *mp = c->mp;
  int32_t nkept = 0;
  for (int32_t r = 0; r < m->nrivers; r++) {
    mp->reach_new[r] = -1;
    if (m->river_width[r] > 0) continue;
    mp->reach_new[r] = nkept++;
    int32_t k0 = m->river_start[r], n = m->river_start[r + 1] - k0;
    for (int32_t k = 0; k < n; k++) {
      int32_t p = m->river_pts[k0 + k], tp = p;
      if (c->aff[p] >= 0) {
        const apt *a = apt_of(c, p);
        int32_t ie = edge_ix(a, k == 0 ? m->river_pts[k0 + 1] : m->river_pts[k0 + k - 1]);
        if ((k > 0 && k < n - 1) || ie < 0)
          return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                             "river '%s' (width 0) passes through point %d where reaches with a width meet; "
                             "split it there into two reaches", m->river_name[r], (int)m->point_id[p]);
        tp = a->sec[ie].pt[0];
      }
      mp->cl_new[k0 + k] = tp;
    }
  }
  return AQ_OK;
}

/* Points of the table the new model refers to. */
static void mark_used(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t i = 0; i < c->lb.n; i++) c->tused[c->lb.v[i]] = 1;
  for (int32_t w = 0; w < m->nwells; w++) c->tused[m->well_pt[w]] = 1;
  for (int32_t k = 0; k < m->river_start[m->nrivers]; k++)
    if (c->mp->cl_new[k] >= 0) c->tused[c->mp->cl_new[k]] = 1;
}

/* The new model as text, parsed back (validation), with original lines. */
static aq_status write_model(wctx *c, aq_model **tm) {
  const aq_model *m = c->in;
  uint8_t *touched = malloc((size_t)m->npoints + 1);
  if (!touched) return nomem(c);
  for (int32_t p = 0; p < m->npoints; p++) touched[p] = c->aff[p] >= 0;
  aq_river_text_in ti;
  ti.m = m;
  ti.npt = c->np_tab;
  ti.xy = c->txy;
  ti.sp = c->tsp;
  ti.line = c->tline;
  ti.owner = c->towner;
  ti.src = c->tsrc;
  ti.id = c->tid;
  ti.used = c->tused;
  ti.touched = touched;
  ti.loop_pts = c->lb.v;
  ti.loop_range = c->loop_of_dom;
  ti.nnew = c->nnd;
  ti.nd = c->nds;
  ti.cl_new = c->mp->cl_new;
  aq_status s = aq_river_text_model_(&ti, tm, c->d);
  free(touched);
  if (s) *tm = NULL;
  return s;
}

typedef struct id_index {
  int32_t id, index;
} id_index;

static int by_id(const void *a, const void *b) {
  int32_t x = ((const id_index *)a)->id, y = ((const id_index *)b)->id;
  return (x > y) - (x < y);
}

/* Index in tm of the point with this id (-1 if none), by binary search in
 * the sorted (id, index) pairs. */
static int32_t find_id(const id_index *pairs, int32_t n, int32_t id) {
  int32_t lo = 0, hi = n;
  while (lo < hi) {
    int32_t mid = lo + (hi - lo) / 2;
    if (pairs[mid].id < id) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && pairs[lo].id == id ? pairs[lo].index : -1;
}

/* The map's point-table indices become point indices of the new model.
 * The model keeps no index by id, so one sorted copy of its ids serves
 * every look-up: O(n log n), where a search per point was quadratic. */
static aq_status renumber_map(const wctx *c, const aq_model *tm) {
  const aq_model *m = c->in;
  aq_river_map *mp = c->mp;
  int32_t n = tm->npoints;
  id_index *pairs = malloc(((size_t)n + 1) * sizeof *pairs);
  if (!pairs) return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < n; i++) {
    pairs[i].id = tm->point_id[i];
    pairs[i].index = i;
  }
  qsort(pairs, (size_t)n, sizeof *pairs, by_id);
  for (int32_t p = 0; p < m->npoints; p++) mp->point_new[p] = c->tused[p] ? find_id(pairs, n, c->tid[p]) : -1;
  int32_t ns = m->river_start[m->nrivers];
  int32_t *arr[] = {mp->left_a, mp->left_b, mp->right_a, mp->right_b};
  for (int q = 0; q < 4; q++)
    for (int32_t k = 0; k < ns; k++)
      if (arr[q][k] >= 0) arr[q][k] = find_id(pairs, n, c->tid[arr[q][k]]);
  for (int32_t z = 0; z < mp->corner_start[ns]; z++)
    mp->corner_pt[z] = find_id(pairs, n, c->tid[mp->corner_pt[z]]);
  for (int32_t k = 0; k < ns; k++)
    if (mp->cl_new[k] >= 0) mp->cl_new[k] = find_id(pairs, n, c->tid[mp->cl_new[k]]);
  free(pairs);
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * Entry point
 * ------------------------------------------------------------------------- */

aq_status aq_river_apply_width(const aq_model *in, aq_model **out, aq_river_map *mp, aq_diag *d) {
  if (out) *out = NULL;
  if (!in || !out || !mp) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_apply_width: bad argument");
  aq_diag_clear(d);
  wctx c;
  memset(&c, 0, sizeof c);
  c.in = in;
  c.d = d;
  c.mp = mp;
  aq_model *tm = NULL;
  aq_status s = map_alloc(mp, in);
  if (!s) s = map_junctions(mp, in);
  if (s) s = nomem(&c);
  else if (m_check_widths(in, d)) s = d ? d->status : AQ_ERR_MODEL;
  if (!s) s = init_point_table(&c);
  if (!s) s = check_open_reaches(&c);
  if (!s) s = collect_width_edges(&c);
  if (!s) s = build_points(&c);
  if (!s) {
    mark_breaks(&c);
    s = build_domain_loops(&c);
  }
  if (!s) s = build_junctions(&c);
  if (!s) s = build_strips(&c);
  if (!s) s = map_banks_and_corners(&c);
  if (!s) s = keep_zero_reaches(&c);
  if (!s) {
    mark_used(&c);
    s = write_model(&c, &tm);
  }
  if (!s && renumber_map(&c, tm)) s = nomem(&c);
  free_ctx(&c);
  if (s) {
    aq_model_destroy(tm);
    aq_river_map_free(mp);
    return s;
  }
  *out = tm;
  return AQ_OK;
}
