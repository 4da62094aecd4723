/* aq_import_cut.c -- rivers with a width through the inside of a zone
 * (aq_import_internal.h).  The model format puts every river edge on an
 * interface between two domains, so where a width river crosses a zone
 * from border to border the zone is cut along the river line into two
 * domains of the same material (NAME_a, NAME_b, ...): the river is then a
 * border between them, found by the normal river search.  A line that
 * ends inside a zone cannot become an interface (a loop edge that only one
 * side of a slit would use): it is refused with the point where it ends.
 * The ring split and the data rebuilt: aq_import_cut_ring.c. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import_cut_internal.h"
#include "aq_import_grid.h"
#include "aq_predicates.h"

/* A cut must keep the river this far from the rest of the zone's border:
 * this fraction of the zone's spacing (and at least half the river's
 * width, where its banks go).  Nearer, one of the two pieces would be a
 * sliver no element fits in -- a river digitised beside a border rather
 * than on it, which --snap or the data should fix. */
#define AQ_IMPORT_CUT_NEAR 0.5
/* ... except within this many such distances of where the river enters
 * and leaves the zone, where it meets the border by construction (at an
 * angle down to about asin(1/4), 15 degrees). */
#define AQ_IMPORT_CUT_END 4.0

/* The zones are cut at most this many times in all: each cut
 * turns one interior run of a river into a border, so this only guards
 * against a loop that makes no progress. */
#define AQ_IMPORT_MAX_CUTS 100000

#define P aq_cut_P
#define push aq_cut_push_

/* The point of polyline pl (n points) at parameter s (segment + fraction). */
static void at(const double *pl, int32_t n, double s, double *q) {
  int32_t i = (int32_t)floor(s);
  if (i > n - 2) i = n - 2;
  if (i < 0) i = 0;
  double t = s - i;
  q[0] = pl[2 * i] + t * (pl[2 * i + 2] - pl[2 * i]);
  q[1] = pl[2 * i + 1] + t * (pl[2 * i + 3] - pl[2 * i + 1]);
}

static double ring_dist(const aq_import_data *g, int32_t r, const double *q) {
  double best = INFINITY;
  int32_t k0 = g->ring_start[r], k1 = g->ring_start[r + 1];
  for (int32_t k = k0, j = k1 - 1; k < k1; j = k++)
    best = fmin(best, aq_grid_seg_dist(q, P(g, j), P(g, k), NULL));
  return best;
}

/* Even-odd over every ring of part p. */
static int inside(const aq_import_data *g, int32_t p, const double *q) {
  int in = 0;
  for (int32_t r = g->part_ring_start[p]; r < g->part_ring_start[p + 1]; r++) {
    int32_t k0 = g->ring_start[r], k1 = g->ring_start[r + 1];
    for (int32_t k = k0, j = k1 - 1; k < k1; j = k++) {
      const double *a = P(g, k), *b = P(g, j);
      if ((a[1] > q[1]) != (b[1] > q[1]) &&
          q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
        in = !in;
    }
  }
  return in;
}

static int cmp_double(const void *a, const void *b) {
  double x = *(const double *)a, y = *(const double *)b;
  return x < y ? -1 : x > y;
}

/* The edges of one part's rings in a grid (item k: the edge from the
 * vertex before k in its ring to k), for the queries along a river. */
typedef struct edges {
  const aq_import_data *g;
  int32_t p;
  aq_grid grid;
  /* a query */
  const double *a, *b;  /* the segment, or the point (b NULL) */
  double tol;
  int32_t seg;          /* its index along the line */
  dbuf *s;
  int fail;
} edges;

static int32_t prev_of(const aq_import_data *g, int32_t p, int32_t k) {
  for (int32_t r = g->part_ring_start[p]; r < g->part_ring_start[p + 1]; r++)
    if (k >= g->ring_start[r] && k < g->ring_start[r + 1])
      return k == g->ring_start[r] ? g->ring_start[r + 1] - 1 : k - 1;
  return k;
}

static aq_status edges_init(edges *e, const aq_import_data *g, int32_t p, double tol) {
  int32_t k0 = g->ring_start[g->part_ring_start[p]], k1 = g->ring_start[g->part_ring_start[p + 1]];
  e->g = g;
  e->p = p;
  e->tol = tol;
  aq_status s = aq_grid_init(&e->grid, aq_grid_cell_size(&g->xy[2 * k0], k1 - k0, 4 * tol), k1 - k0);
  for (int32_t k = k0; k < k1 && !s; k++) {
    const double *u = P(g, prev_of(g, p, k)), *v = P(g, k);
    s = aq_grid_add(&e->grid, k, fmin(u[0], v[0]), fmin(u[1], v[1]), fmax(u[0], v[0]), fmax(u[1], v[1]));
  }
  return s;
}

static int near_visit(int32_t k, void *ctx) {
  edges *e = ctx;
  return aq_grid_seg_dist(e->a, P(e->g, prev_of(e->g, e->p, k)), P(e->g, k), NULL) <= e->tol;
}

/* Is q within tol of part p's border? */
static int on_border(edges *e, const double *q) {
  e->a = q;
  e->b = NULL;
  return aq_grid_query(&e->grid, q[0] - e->tol, q[1] - e->tol, q[0] + e->tol, q[1] + e->tol, near_visit, e);
}

/* Segment a-b against edge j-k: a crossing, or vertex k within tol. */
static int seg_visit(int32_t k, void *ctx) {
  edges *e = ctx;
  const double *a = e->a, *b = e->b, *pj = P(e->g, prev_of(e->g, e->p, k)), *pk = P(e->g, k);
  double u, o1 = aq_orient2d(a, b, pj), o2 = aq_orient2d(a, b, pk);
  double o3 = aq_orient2d(pj, pk, a), o4 = aq_orient2d(pj, pk, b);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    e->fail |= push(e->s, e->seg + o3 / (o3 - o4), 0, 0);
  if (aq_grid_seg_dist(pk, a, b, &u) <= e->tol && u > 0 && u < 1) e->fail |= push(e->s, e->seg + u, 0, 0);
  return e->fail;
}

/* Parameters along the line where it meets a ring of part p: crossings,
 * its vertices on a ring, the rings' vertices on it; and both ends. */
static int splits(edges *e, const double *pl, int32_t n, dbuf *s) {
  s->n = 0;
  if (push(s, 0, 0, 0) || push(s, n - 1, 0, 0)) return 1;
  e->s = s;
  e->fail = 0;
  for (int32_t i = 0; i + 1 < n && !e->fail; i++) {
    const double *a = &pl[2 * i], *b = &pl[2 * i + 2];
    if (on_border(e, a) && push(s, i, 0, 0)) return 1;
    e->a = a;
    e->b = b;
    e->seg = i;
    aq_grid_query(&e->grid, fmin(a[0], b[0]) - e->tol, fmin(a[1], b[1]) - e->tol, fmax(a[0], b[0]) + e->tol,
                  fmax(a[1], b[1]) + e->tol, seg_visit, e);
  }
  if (e->fail) return 1;
  qsort(s->a, (size_t)s->n, sizeof *s->a, cmp_double);
  int32_t m = 0;
  for (int32_t i = 0; i < s->n; i++)
    if (!m || s->a[i] - s->a[m - 1] > 1e-12) s->a[m++] = s->a[i];
  s->n = m;
  return 0;
}

static aq_status dangling(const cutter *c, const aq_import_lines *l, int32_t i, int32_t p,
                          const double *q, aq_diag *d) {
  return aq_diag_set(d, AQ_ERR_MODEL, c->st->o->rivers, 0,
                     "river feature %lld (with a width) ends inside zone %s at %.3f %.3f: the zone "
                     "is cut along a river with a width so that the river becomes a border "
                     "between two domains, which needs the line to cross the zone from border to "
                     "border (a model loop cannot end inside its domain); extend the line to the "
                     "zone's border, or end it at a border",
                     (long long)l->fid[i], c->st->part_name[p], q[0], q[1]);
}

/* The first run of line i through the inside of part p, from parameter
 * *sa to *sb: 1 when there is one, 0 when not, -1 out of memory. */
static int interior_run(const cutter *c, int32_t p, const double *pl, int32_t n, dbuf *s, double *sa,
                        double *sb) {
  const aq_import_data *g = &c->st->data;
  edges e;
  memset(&e, 0, sizeof e);
  if (edges_init(&e, g, p, c->tol) || splits(&e, pl, n, s)) {
    aq_grid_free(&e.grid);
    return -1;
  }
  int32_t ka = -1, found = 0;
  for (int32_t k = 0; k + 1 < s->n && !found; k++) {
    double m[2];
    at(pl, n, 0.5 * (s->a[k] + s->a[k + 1]), m);
    int in = !on_border(&e, m) && inside(g, p, m);
    if (in && ka < 0) ka = k;
    if (!in && ka >= 0) {
      *sa = s->a[ka];
      *sb = s->a[k];
      found = 1;
    }
  }
  aq_grid_free(&e.grid);
  if (found || ka < 0) return found;
  *sa = s->a[ka];
  *sb = s->a[s->n - 1];
  return 1;
}

/* The first point of the run [sa, sb] of line pl within `near` of part
 * p's border farther than AQ_IMPORT_CUT_END x near from its ends A and B
 * (the nearest approach of two polylines that do not cross is at a vertex
 * of one of them): 1 and *q, *dist; 0 when none. */
static int beside(const aq_import_data *g, int32_t p, const double *pl, int32_t n, double sa, double sb,
                  const double *A, const double *B, double near, double *q, double *dist) {
  double end = AQ_IMPORT_CUT_END * near;
  int32_t i0 = (int32_t)floor(sa), i1 = (int32_t)ceil(sb);
  for (int32_t i = i0; i < i1 && i + 1 < n; i++) {
    double q0[2], q1[2];
    at(pl, n, fmax(sa, (double)i), q0);
    at(pl, n, fmin(sb, (double)(i + 1)), q1);
    for (int32_t r = g->part_ring_start[p]; r < g->part_ring_start[p + 1]; r++)
      for (int32_t k = g->ring_start[r]; k < g->ring_start[r + 1]; k++) {
        double u, dd = aq_grid_seg_dist(P(g, k), q0, q1, &u);
        double f[2] = {q0[0] + u * (q1[0] - q0[0]), q0[1] + u * (q1[1] - q0[1])};
        if (dd < near && hypot(f[0] - A[0], f[1] - A[1]) > end && hypot(f[0] - B[0], f[1] - B[1]) > end) {
          q[0] = f[0];
          q[1] = f[1];
          *dist = dd;
          return 1;
        }
      }
    if (i == i0) continue;
    double dd = INFINITY; /* the run's own vertex q0 against the rings */
    for (int32_t r = g->part_ring_start[p]; r < g->part_ring_start[p + 1]; r++)
      dd = fmin(dd, ring_dist(g, r, q0));
    if (dd < near && hypot(q0[0] - A[0], q0[1] - A[1]) > end && hypot(q0[0] - B[0], q0[1] - B[1]) > end) {
      q[0] = q0[0];
      q[1] = q0[1];
      *dist = dd;
      return 1;
    }
  }
  return 0;
}

/* Cut part p along the run [sa, sb] of line i. */
static aq_status cut_part(cutter *c, const aq_import_lines *l, int32_t i, int32_t p, double sa, double sb,
                          aq_diag *d) {
  const aq_import_data *g = &c->st->data;
  const double *pl = &l->xy[2 * l->start[i]];
  int32_t n = l->start[i + 1] - l->start[i], outer = g->part_ring_start[p];
  double A[2], B[2];
  at(pl, n, sa, A);
  at(pl, n, sb, B);
  for (int e = 0; e < 2; e++) {
    const double *q = e ? B : A;
    if (ring_dist(g, outer, q) <= c->tol) continue;
    for (int32_t r = outer + 1; r < g->part_ring_start[p + 1]; r++)
      if (ring_dist(g, r, q) <= c->tol)
        return aq_diag_set(d, AQ_ERR_MODEL, c->st->o->rivers, 0,
                           "river feature %lld (with a width) runs from the outer border of zone %s "
                           "to one of its holes at %.3f %.3f: cutting the zone along it would not "
                           "part it; make the river a border in the data (split the zone along it)",
                           (long long)l->fid[i], c->st->part_name[p], q[0], q[1]);
    return dangling(c, l, i, p, q, d);
  }
  double near = fmax(AQ_IMPORT_CUT_NEAR * c->st->part_spacing[p], 0.5 * l->value[i]), qb[2], dist;
  if (beside(g, p, pl, n, sa, sb, A, B, near, qb, &dist))
    return aq_diag_set(d, AQ_ERR_MODEL, c->st->o->rivers, 0,
                       "river feature %lld (with a width) runs %.3g from the border of zone %s at "
                       "%.3f %.3f, inside it: cutting the zone along it would leave a strip narrower "
                       "than %.3g (half the spacing, or half the river's width); put the river on "
                       "the border (within the snap tolerance %g, --snap) or farther from it",
                       (long long)l->fid[i], dist, c->st->part_name[p], qb[0], qb[1], near, c->tol);
  dbuf chain = {0};
  int fail = 0;
  for (int32_t k = (int32_t)floor(sa) + 1; k < sb && !fail; k++) {
    const double *q = &pl[2 * k];
    if (hypot(q[0] - A[0], q[1] - A[1]) > c->tol && hypot(q[0] - B[0], q[1] - B[1]) > c->tol)
      fail = push(&chain, q[0], q[1], 1);
  }
  int sr = fail ? -1 : aq_cut_split_ring_(c, p, A, B, chain.a, chain.n / 2);
  free(chain.a);
  if (sr < 0) return AQ_ERR_NOMEM;
  double tiny = c->tol * c->tol;
  if (sr > 0 || c->ring1.n < 6 || c->ring2.n < 6 || fabs(aq_cut_area2_(&c->ring1)) <= tiny ||
      fabs(aq_cut_area2_(&c->ring2)) <= tiny)
    return aq_diag_set(d, AQ_ERR_MODEL, c->st->o->rivers, 0,
                       "river feature %lld (with a width) enters and leaves zone %s at the same "
                       "point %.3f %.3f: cutting along it would leave no area; make the river a "
                       "border in the data", (long long)l->fid[i], c->st->part_name[p], A[0], A[1]);
  aq_status s = aq_cut_replace_part_(c, p);
  if (!s) {
    aq_import_state *st = c->st;
    s = aq_import_log(&st->data.log, &st->data.nlog,
                      "river feature %lld crosses zone %s from %.3f %.3f to %.3f %.3f: the zone is "
                      "cut along it", (long long)l->fid[i], st->part_name[p], A[0], A[1], B[0], B[1]);
  }
  return s;
}

/* aq_import_internal.h; here since the cut renames its pieces, and the
 * names of aq_import.c use it too. */
void aq_import_uniquify_(char **names, int32_t i) {
  size_t base = strlen(names[i]);
  for (int k = 2; k < 1000000; k++) {
    int dup = 0;
    for (int32_t j = 0; j < i && !dup; j++) dup = !strcmp(names[j], names[i]);
    if (!dup) return;
    snprintf(names[i] + base, 8, "-%d", k);
  }
}

/* The pieces of every cut zone (all still named BASE) become BASE_a,
 * BASE_b, ... in their order (BASE_27, ... past z), then unique. */
static aq_status rename_pieces(cutter *c) {
  aq_import_state *st = c->st;
  int32_t n = st->data.nparts;
  for (int32_t p = 0; p < n;) {
    int32_t last = p;
    while (c->group[p] >= 0 && last + 1 < n && c->group[last + 1] == c->group[p]) last++;
    for (int32_t q = p; c->group[p] >= 0 && q <= last; q++) {
      size_t len = strlen(st->part_name[q]) + 32;
      char *nm = malloc(len);
      if (!nm) return AQ_ERR_NOMEM;
      if (q - p < 26) snprintf(nm, len, "%s_%c", st->part_name[q], 'a' + (int)(q - p));
      else snprintf(nm, len, "%s_%d", st->part_name[q], (int)(q - p + 1));
      free(st->part_name[q]);
      st->part_name[q] = nm;
    }
    p = last + 1;
  }
  for (int32_t p = 0; p < n; p++) aq_import_uniquify_(st->part_name, p);
  return AQ_OK;
}

aq_status aq_import_cut_(aq_import_state *st, double tol, aq_diag *d) {
  const aq_import_lines *l = &st->data.rivers;
  cutter c = {st, tol, NULL, {0}, {0}, {0}};
  c.group = malloc(((size_t)st->data.nparts + 1) * sizeof *c.group);
  if (!c.group) return AQ_ERR_NOMEM;
  for (int32_t p = 0; p < st->data.nparts; p++) c.group[p] = -1;
  dbuf s = {0};
  aq_status st_ = AQ_OK;
  int32_t cuts = 0, any = 0;
  for (int32_t i = 0; i < l->n && !st_; i++) {
    if (!(l->value[i] > 0)) continue; /* without a width: on a border or refused */
    const double *pl = &l->xy[2 * l->start[i]];
    int32_t n = l->start[i + 1] - l->start[i];
    if (n < 2) continue;
    for (int32_t p = 0; p < st->data.nparts && !st_;) {
      double sa, sb;
      int run = interior_run(&c, p, pl, n, &s, &sa, &sb);
      if (run < 0) st_ = AQ_ERR_NOMEM;
      else if (!run) p++;
      else if (++cuts > AQ_IMPORT_MAX_CUTS)
        st_ = aq_diag_set(d, AQ_ERR_INTERNAL, st->o->rivers, 0, "river feature %lld: too many cuts",
                          (long long)l->fid[i]);
      else { /* then p again: its first piece */
        st_ = cut_part(&c, l, i, p, sa, sb, d);
        any = 1;
      }
    }
  }
  if (!st_ && any) st_ = rename_pieces(&c);
  free(s.a);
  free(c.ring1.a);
  free(c.ring2.a);
  free(c.work.a);
  free(c.group);
  return st_;
}
