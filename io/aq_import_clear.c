/* aq_import_clear.c -- simplified borders that cross or touch, refined
 * where they do (aq_import_internal.h): the chords between kept vertices of
 * different borders (or of one border, away from each other) must neither
 * cross nor come within the snap tolerance of each other; a chord that
 * does keeps its farthest dropped vertex (one more Douglas-Peucker step,
 * only there), until none does.  What is left to the model reader (curves
 * bulging once discretised) tightens the borders there (aq_import_write.c). */
#include <math.h>
#include <stdlib.h>

#include "aq_import_grid.h"
#include "aq_import_internal.h"
#include "aq_predicates.h"

/* Refinement rounds at most: each keeps one more vertex per bad chord. */
#define AQ_IMPORT_CLEAR_ROUNDS 64

typedef struct span {
  int32_t chain, i0, i1; /* chain positions of the kept ends */
} span;

typedef struct clr {
  const aq_topo *t;
  const span *sp;
  int32_t s;       /* the span tested */
  uint8_t *bad;    /* [nspans] */
} clr;

static const double *P(const aq_topo *t, const span *s, int end) {
  return &t->vxy[2 * t->chain_v[end ? s->i1 : s->i0]];
}

static int32_t V(const aq_topo *t, const span *s, int end) { return t->chain_v[end ? s->i1 : s->i0]; }

/* Do spans a and b cross, or come within tol (not sharing an end)? */
static int conflict(const aq_topo *t, const span *a, const span *b) {
  for (int i = 0; i < 2; i++)
    for (int j = 0; j < 2; j++)
      if (V(t, a, i) == V(t, b, j)) return 0;
  const double *a0 = P(t, a, 0), *a1 = P(t, a, 1), *b0 = P(t, b, 0), *b1 = P(t, b, 1);
  double o1 = aq_orient2d(a0, a1, b0), o2 = aq_orient2d(a0, a1, b1);
  double o3 = aq_orient2d(b0, b1, a0), o4 = aq_orient2d(b0, b1, a1);
  if (((o1 > 0 && o2 < 0) || (o1 < 0 && o2 > 0)) && ((o3 > 0 && o4 < 0) || (o3 < 0 && o4 > 0)))
    return 1;
  return aq_grid_seg_dist(a0, b0, b1, NULL) <= t->tol || aq_grid_seg_dist(a1, b0, b1, NULL) <= t->tol ||
         aq_grid_seg_dist(b0, a0, a1, NULL) <= t->tol || aq_grid_seg_dist(b1, a0, a1, NULL) <= t->tol;
}

static int visit(int32_t o, void *c) {
  clr *x = c;
  if (o <= x->s) return 0;
  if (conflict(x->t, &x->sp[x->s], &x->sp[o])) x->bad[x->s] = x->bad[o] = 1;
  return 0;
}

/* The kept chords of every chain as spans. */
static span *spans_of(const aq_import_state *st, int32_t *n) {
  const aq_topo *t = &st->topo;
  span *sp = malloc(((size_t)t->chain_start[t->nchains] + 1) * sizeof *sp);
  *n = 0;
  if (!sp) return NULL;
  for (int32_t c = 0; c < t->nchains; c++) {
    int32_t last = t->chain_start[c];
    for (int32_t i = last + 1; i < t->chain_start[c + 1]; i++)
      if (t->vflag[t->chain_v[i]] & AQ_TOPO_KEEP) {
        sp[(*n)++] = (span){c, last, i};
        last = i;
      }
  }
  return sp;
}

/* Keep the dropped vertex of span s farthest from its chord; 0 if none. */
static int refine(aq_topo *t, const span *s) {
  double worst = -1;
  int32_t at = -1;
  for (int32_t i = s->i0 + 1; i < s->i1; i++) {
    double dd = aq_grid_seg_dist(&t->vxy[2 * t->chain_v[i]], P(t, s, 0), P(t, s, 1), NULL);
    if (dd > worst) {
      worst = dd;
      at = i;
    }
  }
  if (at < 0) return 0;
  t->vflag[t->chain_v[at]] |= AQ_TOPO_KEEP;
  return 1;
}

aq_status aq_import_clear_(aq_import_state *st, int32_t *refined) {
  aq_topo *t = &st->topo;
  *refined = 0;
  double cell = aq_grid_cell_size(t->vxy, t->nv, 4 * t->tol);
  for (int round = 0; round < AQ_IMPORT_CLEAR_ROUNDS; round++) {
    int32_t n;
    span *sp = spans_of(st, &n);
    uint8_t *bad = calloc((size_t)n + 1, 1);
    aq_grid g;
    aq_status s = sp && bad ? aq_grid_init(&g, cell, n) : AQ_ERR_NOMEM;
    for (int32_t i = 0; i < n && !s; i++) {
      const double *a = P(t, &sp[i], 0), *b = P(t, &sp[i], 1);
      s = aq_grid_add(&g, i, fmin(a[0], b[0]) - t->tol, fmin(a[1], b[1]) - t->tol,
                      fmax(a[0], b[0]) + t->tol, fmax(a[1], b[1]) + t->tol);
    }
    for (int32_t i = 0; i < n && !s; i++) {
      const double *a = P(t, &sp[i], 0), *b = P(t, &sp[i], 1);
      clr x = {t, sp, i, bad};
      aq_grid_query(&g, fmin(a[0], b[0]) - t->tol, fmin(a[1], b[1]) - t->tol,
                    fmax(a[0], b[0]) + t->tol, fmax(a[1], b[1]) + t->tol, visit, &x);
    }
    int32_t more = 0;
    for (int32_t i = 0; i < n && !s; i++)
      if (bad[i]) more += refine(t, &sp[i]);
    if (sp && bad) aq_grid_free(&g);
    free(sp);
    free(bad);
    if (s) return s;
    *refined += more;
    if (!more) break;
  }
  return AQ_OK;
}
