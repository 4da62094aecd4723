/* aq_river_width_corner.c -- the corners at every point that touches a
 * width edge (rw_build_points): the edges around the point in
 * counter-clockwise order, the sectors between them with their owners,
 * and each sector's corner (the mitre, or the foot points) added to the
 * point table.  The method is in the file comment of aq_river_width.c.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_internal.h"
#include "aq_river_keys_internal.h"

/* ---------------------------------------------------------------------------
 * Width edges, and the point table
 * ------------------------------------------------------------------------- */

/* Reach whose width edge is a-b, or -1. */
static int32_t width_reach(const wctx *c, int32_t a, int32_t b) {
  int32_t i = rv_find_key(c->ekeys, c->nekeys, rv_undirected_key(a, b));
  return i >= 0 ? c->ereach[i] : -1;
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
    if (t < 0) return rw_nomem(c);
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
  if (!dir) return rw_nomem(c);
  size_t nd = 0;
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      uint32_t p = (uint32_t)m->loop_pts[s0 + k], q = (uint32_t)m->loop_pts[s0 + (k + 1) % n];
      dir[nd++] = ((uint64_t)p << 32) | q;
      dir[nd++] = ((uint64_t)q << 32) | p;
    }
  }
  qsort(dir, nd, sizeof *dir, rv_cmp_key);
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
    return rw_nomem(c);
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
  if (!ldom) return rw_nomem(c);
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
aq_status rw_build_points(wctx *c) {
  uint64_t *dir = NULL;
  size_t nd = 0;
  aq_status s = loop_neighbours(c, &dir, &nd);
  if (s) return s;
  c->pts = calloc((size_t)c->in->npoints + 1, sizeof *c->pts);
  if (!c->pts) s = rw_nomem(c);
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

