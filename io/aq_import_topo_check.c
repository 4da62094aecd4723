/* aq_import_topo_check.c -- what makes imported zones no partition:
 * overlaps (edges of two rings that cross) and gaps (outline edges of two
 * zones nearer than the local spacing, farther than the snap tolerance,
 * away from where the two zones meet).  See aq_import_topo.h. */
#include <math.h>
#include <stdlib.h>

#include "aq_import_grid.h"
#include "aq_import_topo_internal.h"
#include "aq_predicates.h"

/* A gap is looked for up to this fraction of the local spacing: narrower
 * than that, the outside between two zones could not hold a well-shaped
 * element, so it is a digitising error, not a valley between two zones. */
#define AQ_IMPORT_GAP_WINDOW 0.5
/* ... and not within this many windows of a border the two zones share,
 * where their outlines meet at an angle and are close by construction. */
#define AQ_IMPORT_GAP_MEET 2.0

typedef struct chk {
  const aq_topo *t;
  const aq_grid *g;
  int32_t e;          /* the edge or vertex being tested          */
  int32_t part;       /* its part                                 */
  int32_t other;      /* the other part found                     */
  double x, y, dist, win;
} chk;

static const double *V(const aq_topo *t, int32_t v) { return &t->vxy[2 * v]; }
static int32_t part_of(const aq_topo *t, int32_t ring) { return ring < 0 ? -1 : t->ring_part[ring]; }

static int cross_visit(int32_t f, void *c) {
  chk *s = c;
  const aq_topo *t = s->t;
  if (f <= s->e) return 0;
  const int32_t *a = &t->e_v[2 * s->e], *b = &t->e_v[2 * f];
  if (a[0] == b[0] || a[0] == b[1] || a[1] == b[0] || a[1] == b[1]) return 0;
  double o1 = aq_orient2d(V(t, a[0]), V(t, a[1]), V(t, b[0]));
  double o2 = aq_orient2d(V(t, a[0]), V(t, a[1]), V(t, b[1]));
  double o3 = aq_orient2d(V(t, b[0]), V(t, b[1]), V(t, a[0]));
  double o4 = aq_orient2d(V(t, b[0]), V(t, b[1]), V(t, a[1]));
  if (!((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) || !((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 0;
  double u = o3 / (o3 - o4);
  s->x = V(t, a[0])[0] + u * (V(t, a[1])[0] - V(t, a[0])[0]);
  s->y = V(t, a[0])[1] + u * (V(t, a[1])[1] - V(t, a[0])[1]);
  s->other = part_of(t, t->e_ring[2 * f]);
  return 1;
}

static void box(const aq_topo *t, int32_t e, double r, double *b) {
  const double *p = V(t, t->e_v[2 * e]), *q = V(t, t->e_v[2 * e + 1]);
  b[0] = fmin(p[0], q[0]) - r;
  b[1] = fmin(p[1], q[1]) - r;
  b[2] = fmax(p[0], q[0]) + r;
  b[3] = fmax(p[1], q[1]) + r;
}

/* Is an edge shared by parts s->part and s->other within the meeting
 * distance of (s->x, s->y)? */
static int meet_visit(int32_t f, void *c) {
  chk *s = c;
  const aq_topo *t = s->t;
  int32_t p0 = part_of(t, t->e_ring[2 * f]), p1 = part_of(t, t->e_ring[2 * f + 1]);
  if (!((p0 == s->part && p1 == s->other) || (p1 == s->part && p0 == s->other))) return 0;
  double q[2] = {s->x, s->y};
  return aq_grid_seg_dist(q, V(t, t->e_v[2 * f]), V(t, t->e_v[2 * f + 1]), NULL) <=
         AQ_IMPORT_GAP_MEET * s->win;
}

static int gap_visit(int32_t f, void *c) {
  chk *s = c;
  const aq_topo *t = s->t;
  if (t->e_use[f] != 1) return 0;
  int32_t q = part_of(t, t->e_ring[2 * f]);
  if (q == s->part) return 0;
  double u, p[2] = {s->x, s->y};
  double dd = aq_grid_seg_dist(p, V(t, t->e_v[2 * f]), V(t, t->e_v[2 * f + 1]), &u);
  if (dd <= t->tol || dd > s->win || u <= 0 || u >= 1) return 0;
  chk m = *s;
  m.other = q;
  double r = AQ_IMPORT_GAP_MEET * s->win;
  if (aq_grid_query(s->g, p[0] - r, p[1] - r, p[0] + r, p[1] + r, meet_visit, &m)) return 0;
  s->other = q;
  s->dist = dd;
  return 1;
}

static aq_status crossings(const aq_topo *t, const aq_grid *g, aq_diag *d) {
  for (int32_t e = 0; e < t->ne; e++) {
    chk c = {t, g, e, part_of(t, t->e_ring[2 * e]), -1, 0, 0, 0, 0};
    double b[4];
    box(t, e, 0, b);
    if (!aq_grid_query(g, b[0], b[1], b[2], b[3], cross_visit, &c)) continue;
    if (c.other == c.part)
      return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                         "zone feature %lld: its border crosses itself at %.3f %.3f",
                         (long long)t->part_fid[c.part], c.x, c.y);
    return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                       "zones overlap: the borders of features %lld and %lld cross at %.3f %.3f "
                       "(an overlap wider than the snap tolerance %g; fix the data or raise --snap)",
                       (long long)t->part_fid[c.part], (long long)t->part_fid[c.other], c.x, c.y,
                       t->tol);
  }
  return AQ_OK;
}

/* Even-odd: is p inside part q's rings? */
static int inside_part(const aq_topo *t, int32_t q, const double *p) {
  int in = 0;
  for (int32_t r = t->part_ring_start[q]; r < t->part_ring_start[q + 1]; r++) {
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
    for (int32_t k = k0, j = k1 - 1; k < k1; j = k++) {
      const double *a = V(t, t->ring_v[k]), *b = V(t, t->ring_v[j]);
      if ((a[1] > p[1]) != (b[1] > p[1]) &&
          p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0])
        in = !in;
    }
  }
  return in;
}

static aq_status gaps(const aq_topo *t, const aq_grid *g, aq_diag *d) {
  for (int32_t e = 0; e < t->ne; e++) {
    if (t->e_use[e] != 1) continue;
    for (int k = 0; k < 2; k++) {
      int32_t v = t->e_v[2 * e + k];
      chk c = {t, g, e, part_of(t, t->e_ring[2 * e]), -1, V(t, v)[0], V(t, v)[1], 0,
               AQ_IMPORT_GAP_WINDOW * t->vsp[v]};
      if (!aq_grid_query(g, c.x - c.win, c.y - c.win, c.x + c.win, c.y + c.win, gap_visit, &c))
        continue;
      double p[2] = {c.x, c.y};
      if (inside_part(t, c.other, p))
        return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                           "zones overlap: feature %lld reaches %.3g into feature %lld near %.3f "
                           "%.3f (more than the snap tolerance %g); fix the data or raise --snap "
                           "above the overlap's width", (long long)t->part_fid[c.part], c.dist,
                           (long long)t->part_fid[c.other], c.x, c.y, t->tol);
      return aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                         "gap between zones: features %lld and %lld are %.3g apart near %.3f %.3f "
                         "(more than the snap tolerance %g, less than half the spacing); close "
                         "the gap in the data or raise --snap above its width",
                         (long long)t->part_fid[c.part], (long long)t->part_fid[c.other], c.dist,
                         c.x, c.y, t->tol);
    }
  }
  return AQ_OK;
}

/* Twice the signed area of ring r. */
static double ring_area2(const aq_topo *t, int32_t r) {
  double a = 0;
  int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
  for (int32_t k = k0; k < k1; k++) {
    const double *p = V(t, t->ring_v[k]), *q = V(t, t->ring_v[k + 1 < k1 ? k + 1 : k0]);
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

typedef struct dref {
  int64_t key;
  int32_t ring;
  int dir; /* +1: lo -> hi with the zone on the left */
} dref;

static int cmp_dref(const void *a, const void *b) {
  const dref *x = a, *y = b;
  return x->key < y->key ? -1 : x->key > y->key;
}

/* With every outer ring counter-clockwise and every hole clockwise, the two
 * zones of a shared edge run along it in opposite directions; the same
 * direction means both lie on the same side of it: they overlap (even when
 * no two edges cross, as when a zone reaches over a border it shares). */
static aq_status orientation(const aq_topo *t, aq_diag *d) {
  int32_t n = t->ring_start[t->nrings];
  dref *e = malloc(((size_t)n + 1) * sizeof *e);
  if (!e) return AQ_ERR_NOMEM;
  for (int32_t r = 0; r < t->nrings; r++) {
    int outer = r == t->part_ring_start[t->ring_part[r]];
    int flip = outer ? ring_area2(t, r) < 0 : ring_area2(t, r) > 0;
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
    for (int32_t k = k0; k < k1; k++) {
      int32_t a = t->ring_v[k], b = t->ring_v[k + 1 < k1 ? k + 1 : k0];
      e[k].key = (int64_t)(a < b ? a : b) * t->nv + (a < b ? b : a);
      e[k].ring = r;
      e[k].dir = ((a < b) != flip) ? 1 : -1;
    }
  }
  qsort(e, (size_t)n, sizeof *e, cmp_dref);
  aq_status s = AQ_OK;
  for (int32_t i = 0; i + 1 < n && !s; i++) {
    if (e[i].key != e[i + 1].key || e[i].dir != e[i + 1].dir) continue;
    int32_t a = (int32_t)(e[i].key / t->nv), b = (int32_t)(e[i].key % t->nv);
    s = aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                    "zones overlap: features %lld and %lld lie on the same side of their common "
                    "border at %.3f %.3f (an overlap wider than the snap tolerance %g; fix the data "
                    "or raise --snap)", (long long)t->part_fid[t->ring_part[e[i].ring]],
                    (long long)t->part_fid[t->ring_part[e[i + 1].ring]],
                    0.5 * (V(t, a)[0] + V(t, b)[0]), 0.5 * (V(t, a)[1] + V(t, b)[1]), t->tol);
  }
  free(e);
  return s;
}

/* Walk the outline (edges of one ring each, run with their zone on the
 * left) into cycles.  A clockwise cycle is a hole of the union of the
 * zones: fine when it is one zone's own hole ring, a gap enclosed by zones
 * otherwise (an area that belongs to none of them). */
static aq_status enclosed(const aq_topo *t, aq_diag *d) {
  int32_t n = t->ring_start[t->nrings];
  int32_t *from = malloc(((size_t)n + 1) * sizeof *from), *to = malloc(((size_t)n + 1) * sizeof *to);
  int32_t *ring = malloc(((size_t)n + 1) * sizeof *ring), *first = malloc(((size_t)t->nv + 1) * sizeof *first);
  int32_t *nxt = malloc(((size_t)n + 1) * sizeof *nxt);
  uint8_t *done = calloc((size_t)n + 1, 1);
  aq_status s = from && to && ring && first && nxt && done ? AQ_OK : AQ_ERR_NOMEM;
  int32_t m = 0;
  for (int32_t v = 0; !s && v < t->nv; v++) first[v] = -1;
  for (int32_t e = 0; !s && e < t->ne; e++) {
    if (t->e_use[e] != 1) continue;
    int32_t r = t->e_ring[2 * e], a = t->e_v[2 * e], b = t->e_v[2 * e + 1];
    int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1], fwd = 0;
    for (int32_t k = k0; k < k1 && !fwd; k++)
      fwd = t->ring_v[k] == a && t->ring_v[k + 1 < k1 ? k + 1 : k0] == b;
    int outer = r == t->part_ring_start[t->ring_part[r]];
    int flip = outer ? ring_area2(t, r) < 0 : ring_area2(t, r) > 0;
    if (fwd == flip) { /* run b -> a: the zone on the left */
      int32_t c = a;
      a = b;
      b = c;
    }
    from[m] = a;
    to[m] = b;
    ring[m] = r;
    nxt[m] = first[a];
    first[a] = m++;
  }
  for (int32_t e0 = 0; e0 < m && !s; e0++) {
    if (done[e0]) continue;
    double area = 0;
    int32_t e = e0, r0 = ring[e0], one_ring = 1, other = -1;
    for (int32_t steps = 0; e >= 0 && !done[e] && steps <= m; steps++) {
      done[e] = 1;
      const double *p = V(t, from[e]), *q = V(t, to[e]);
      area += p[0] * q[1] - q[0] * p[1];
      if (ring[e] != r0) {
        one_ring = 0;
        other = ring[e];
      }
      int32_t f = first[to[e]];
      while (f >= 0 && done[f]) f = nxt[f];
      e = f;
    }
    int hole_ring = r0 != t->part_ring_start[t->ring_part[r0]];
    if (area < 0 && !(one_ring && hole_ring))
      s = aq_diag_set(d, AQ_ERR_GEOMETRY, NULL, 0,
                      "gap between zones: an area enclosed by features %lld and %lld (its border "
                      "passes %.3f %.3f) belongs to no zone; add it as a zone, or as a hole of "
                      "one zone", (long long)t->part_fid[t->ring_part[r0]],
                      (long long)t->part_fid[t->ring_part[other >= 0 ? other : r0]],
                      V(t, from[e0])[0], V(t, from[e0])[1]);
  }
  free(from);
  free(to);
  free(ring);
  free(first);
  free(nxt);
  free(done);
  return s;
}

aq_status aq_topo_check_(const aq_topo *t, aq_diag *d) {
  aq_grid g;
  aq_status s = aq_grid_init(&g, aq_grid_cell_size(t->vxy, t->nv, 4 * t->tol), t->ne);
  for (int32_t e = 0; e < t->ne && !s; e++) {
    double b[4];
    box(t, e, 0, b);
    s = aq_grid_add(&g, e, b[0], b[1], b[2], b[3]);
  }
  if (!s) s = orientation(t, d);
  if (!s) s = crossings(t, &g, d);
  if (!s) s = gaps(t, &g, d);
  if (!s) s = enclosed(t, d);
  aq_grid_free(&g);
  return s;
}
