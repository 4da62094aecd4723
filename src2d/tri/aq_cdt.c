/* aq_cdt.c -- the working triangulation of aq_tri: flat arrays, point
 * location by a visibility walk, Bowyer-Watson insertion with cavities
 * that stop at constrained edges, edge flips, Lawson flipping and the
 * Hilbert order of the boundary nodes.  Every topological decision goes
 * through aq_orient2d / aq_incircle. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE /* madvise */
#endif
#include <math.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <stdint.h>
#include <sys/mman.h>
#endif

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "aq_predicates.h"
#include "aq_tri_internal.h"

/* ------------------------------------------------------------------------
 * Storage
 * ------------------------------------------------------------------------ */

/* Ask for transparent huge pages on a large block (Linux, when the
 * system allows it on request): far fewer page faults on first touch. */
static void advise_huge(void *p, size_t bytes) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  const uintptr_t page = 4096;
  if (bytes < ((size_t)4 << 20)) return;
  uintptr_t lo = ((uintptr_t)p + page - 1) & ~(page - 1);
  uintptr_t hi = ((uintptr_t)p + bytes) & ~(page - 1);
  if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

/* Grow *p to `n` items of `size` bytes (keeps contents); 0 on OOM. */
static int grow(void **p, size_t n, size_t size) {
  void *q = realloc(*p, n * size);
  if (!q) return 0;
  *p = q;
  advise_huge(q, n * size);
  return 1;
}

aq_status aq_cdt_reserve_points(aq_cdt *c, int32_t n) {
  if (n <= c->cap_p) return AQ_OK;
  int64_t want = (int64_t)c->cap_p + c->cap_p / 2;
  if (want < n) want = n;
  if (want > INT32_MAX / 2) return AQ_ERR_NOMEM;
  size_t m = (size_t)want;
  if (!grow((void **)&c->xy, 2 * m, sizeof(double)) ||
      !grow((void **)&c->h, m, sizeof(double)) ||
      !grow((void **)&c->vtri, m, sizeof(int32_t)) ||
      !grow((void **)&c->scratch, m, sizeof(int32_t)) ||
      (c->h0 && !grow((void **)&c->h0, m, sizeof(double))))
    return AQ_ERR_NOMEM;
  c->cap_p = (int32_t)want;
  return AQ_OK;
}

aq_status aq_cdt_reserve_tris(aq_cdt *c, int32_t n) {
  if (n <= c->cap_t) return AQ_OK;
  int64_t want = (int64_t)c->cap_t + c->cap_t / 2;
  if (want < n) want = n;
  if (want > INT32_MAX / 3) return AQ_ERR_NOMEM;
  size_t m = (size_t)want;
  if (!grow((void **)&c->tv, 3 * m, sizeof(int32_t)) ||
      !grow((void **)&c->tn, 3 * m, sizeof(int32_t)) ||
      !grow((void **)&c->tf, m, sizeof(uint8_t)) ||
      !grow((void **)&c->tdom, m, sizeof(int32_t)) ||
      !grow((void **)&c->tstamp, m, sizeof(uint32_t)))
    return AQ_ERR_NOMEM;
  c->cap_t = (int32_t)want;
  return AQ_OK;
}

/* Make room for n more items in an int32 buffer. */
static int buf_room(int32_t **buf, int32_t *cap, int32_t used, int32_t n) {
  if (used + n <= *cap) return 1;
  int32_t want = *cap * 2 > used + n ? *cap * 2 : used + n + 64;
  if (!grow((void **)buf, (size_t)want, sizeof(int32_t))) return 0;
  *cap = want;
  return 1;
}

aq_status aq_cdt_init(aq_cdt *c, int32_t nfixed, const double *xy, const double *h,
                      int32_t cap_p, int32_t cap_t) {
  memset(c, 0, sizeof *c);
  c->rng = 2463534242u;
  if (cap_p < nfixed + 3) cap_p = nfixed + 3;
  if (cap_t < 2 * cap_p) cap_t = 2 * cap_p;
  if (aq_cdt_reserve_points(c, cap_p) != AQ_OK || aq_cdt_reserve_tris(c, cap_t) != AQ_OK)
    return AQ_ERR_NOMEM;
  double lo[2] = {0, 0}, hi[2] = {1, 1};
  for (int32_t i = 0; i < nfixed; i++) {
    for (int k = 0; k < 2; k++) {
      double v = xy[2 * i + k];
      if (i == 0 || v < lo[k]) lo[k] = v;
      if (i == 0 || v > hi[k]) hi[k] = v;
    }
  }
  if (nfixed > 0) memcpy(c->xy, xy, sizeof(double) * 2 * (size_t)nfixed);
  for (int32_t i = 0; i < nfixed; i++) {
    c->h[i] = h ? h[i] : 1.0;
    c->vtri[i] = -1;
  }
  double cx = 0.5 * (lo[0] + hi[0]), cy = 0.5 * (lo[1] + hi[1]);
  double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]);
  if (!(ext > 0)) ext = 1.0;
  double m = 20.0 * ext;
  c->frame = nfixed;
  double f[6] = {cx - 3 * m, cy - m, cx + 3 * m, cy - m, cx, cy + 3 * m};
  memcpy(c->xy + 2 * (size_t)nfixed, f, sizeof f);
  for (int k = 0; k < 3; k++) {
    c->h[nfixed + k] = ext;
    c->vtri[nfixed + k] = 0;
  }
  c->np = nfixed + 3;
  c->nt = 1;
  c->nlive = 1;
  for (int k = 0; k < 3; k++) {
    c->tv[k] = nfixed + k;
    c->tn[k] = -1;
  }
  c->tf[0] = 0;
  c->tdom[0] = -1;
  c->tstamp[0] = 1;
  c->last = 0;
  return AQ_OK;
}

void aq_cdt_free(aq_cdt *c) {
  free(c->xy);
  free(c->h);
  free(c->h0);
  free(c->vtri);
  free(c->scratch);
  free(c->tv);
  free(c->tn);
  free(c->tf);
  free(c->tdom);
  free(c->tstamp);
  free(c->freel);
  free(c->cav);
  free(c->cbnd);
  free(c->stk);
  free(c->ce);
  free(c->newt);
  memset(c, 0, sizeof *c);
}

int32_t aq_cdt_add_point(aq_cdt *c, double x, double y, double h) {
  if (c->np >= c->cap_p && aq_cdt_reserve_points(c, c->np + 1) != AQ_OK) return -1;
  int32_t i = c->np++;
  c->xy[2 * i] = x;
  c->xy[2 * i + 1] = y;
  c->h[i] = h;
  if (c->h0) c->h0[i] = h;
  c->vtri[i] = -1;
  return i;
}

/* Take a triangle slot (free list first); -1 on OOM. */
static int32_t new_slot(aq_cdt *c) {
  if (c->nfree > 0) return c->freel[--c->nfree];
  if (c->nt >= c->cap_t && aq_cdt_reserve_tris(c, c->nt + 1) != AQ_OK) return -1;
  c->tstamp[c->nt] = 0;
  return c->nt++;
}

/* xorshift32 step of the walk's random state. */
static inline uint32_t rnd(uint32_t *state) {
  uint32_t x = *state;
  x ^= x << 13;
  x ^= x >> 17;
  x ^= x << 5;
  *state = x;
  return x;
}

/* ------------------------------------------------------------------------
 * Point location
 * ------------------------------------------------------------------------ */

int32_t aq_cdt_locate(aq_cdt *c, const double p[2], int32_t start, int block) {
  int32_t t = start >= 0 ? start : c->last;
  if (t < 0 || t >= c->nt || (c->tf[t] & AQ_TF_DEAD)) {
    for (t = 0; t < c->nt && (c->tf[t] & AQ_TF_DEAD); t++) {
    }
    if (t >= c->nt) return -1;
  }
  const double *xy = c->xy;
  const int32_t *tv = c->tv, *tn = c->tn;
  const uint8_t *tf = c->tf;
  int32_t from = -1; /* edge handle we entered through (known positive) */
  int64_t guard = 4 * (int64_t)c->nt + 64;
  uint32_t rng = c->rng; /* the random state in a local */
  int32_t found = -1;
  while (guard-- > 0) {
    const int32_t *v = tv + 3 * t;
    int e = (int)(rnd(&rng) % 3u), moved = 0;
    for (int k = 0; k < 3; k++, e = aq_cdt_nextv(e)) {
      if (3 * t + e == from) continue;
      const double *a = xy + 2 * v[e], *b = xy + 2 * v[aq_cdt_nextv(e)];
      if (aq_orient2d_inline(a, b, p) < 0) {
        int32_t n = tn[3 * t + e];
        if ((block && (tf[t] & (1 << e))) || n < 0) {
          c->rng = rng;
          return -1;
        }
        from = n;
        t = aq_cdt_tri_of(n);
        moved = 1;
        break;
      }
    }
    if (!moved) {
      found = t;
      break;
    }
  }
  c->rng = rng;
  return found;
}

/* ------------------------------------------------------------------------
 * Bowyer-Watson insertion
 * ------------------------------------------------------------------------ */

/* Unmark the cavity after a rejected insertion. */
static int reject(aq_cdt *c) {
  for (int32_t i = 0; i < c->ncav; i++) c->tf[c->cav[i]] &= (uint8_t)~AQ_TF_CAV;
  return AQ_INS_REJECT;
}

/* Entries the cavity buffers (cav, stk, cbnd) all have room for. */
static inline int32_t cavity_cap(const aq_cdt *c) {
  int32_t cap = c->cap_cav < c->cap_stk ? c->cap_cav : c->cap_stk;
  return c->cap_cbnd < cap ? c->cap_cbnd : cap;
}

/* Room for the cavity buffers (cav, stk, cbnd) to hold n entries; 0 on
 * OOM. */
static int cavity_room(aq_cdt *c, int32_t n) {
  if (n <= c->cap_cav && n <= c->cap_stk && n <= c->cap_cbnd) return 1;
  if (!buf_room(&c->cav, &c->cap_cav, 0, n) || !buf_room(&c->stk, &c->cap_stk, 0, n)) return 0;
  if (c->cap_cbnd < n) {
    int32_t want = c->cap_cav > n ? c->cap_cav : n;
    if (!grow((void **)&c->cbnd, (size_t)want, 1)) return 0;
    c->cap_cbnd = want;
  }
  return 1;
}

/* Grow the cavity from t0 through edges whose far triangle's
 * circumcircle strictly contains p, and note in c->cbnd which edges of
 * each cavity triangle bound it (a far triangle once refused is refused
 * from every side: the test depends on it and p only).  0, or
 * -AQ_ERR_NOMEM.  The buffers and counts live in locals: a store through
 * the uint8_t flags may alias anything, so members would be reloaded
 * after each one.  The stack holds cav indices. */
static inline int grow_cavity(aq_cdt *c, int32_t t0, const double *p) {
  const int cons = c->constrained;
  const int32_t *tv = c->tv, *tn = c->tn;
  uint8_t *tf = c->tf;
  const double *xy = c->xy;
  c->ncav = 0;
  c->nstk = 0;
  if (!cavity_room(c, 16)) return -AQ_ERR_NOMEM;
  int32_t *cav = c->cav, *stk = c->stk;
  uint8_t *cbnd = c->cbnd;
  int32_t ncav = 0, nstk = 0, cap = cavity_cap(c);
  cav[ncav++] = t0;
  stk[nstk++] = 0;
  tf[t0] |= AQ_TF_CAV;
  while (nstk > 0) {
    int32_t i = stk[--nstk], t = cav[i];
    /* t's constrained bits: the loop only flags other triangles */
    const int tcons = cons ? tf[t] & AQ_TF_CMASK : 0;
    int bnd = tcons;
    for (int e = 0; e < 3; e++) {
      if (tcons & (1 << e)) continue;
      int32_t n = tn[3 * t + e];
      if (n < 0) {
        bnd |= 1 << e;
        continue;
      }
      int32_t u = aq_cdt_tri_of(n);
      if (tf[u] & AQ_TF_CAV) continue;
      const int32_t *w = tv + 3 * u;
      if (!(aq_incircle_inline(xy + 2 * w[0], xy + 2 * w[1], xy + 2 * w[2], p) > 0)) {
        bnd |= 1 << e;
        continue;
      }
      if (ncav >= cap) {
        c->ncav = ncav;
        c->nstk = nstk;
        if (!cavity_room(c, ncav + 1)) {
          reject(c);
          return -AQ_ERR_NOMEM;
        }
        cav = c->cav;
        stk = c->stk;
        cbnd = c->cbnd;
        cap = cavity_cap(c);
      }
      tf[u] |= AQ_TF_CAV;
      stk[nstk++] = ncav;
      cav[ncav++] = u;
    }
    cbnd[i] = (uint8_t)bnd;
  }
  c->ncav = ncav;
  c->nstk = nstk;
  return 0;
}

/* The cavity's boundary edges into c->ce; every edge must see p strictly
 * on its left (a constrained one at least min_dist away) and the cavity
 * must be a disc.  AQ_INS_OK, AQ_INS_REJECT or -AQ_ERR_NOMEM. */
static inline int cavity_boundary(aq_cdt *c, const double *p, double min_dist) {
  const int32_t *tv = c->tv, *tn = c->tn;
  const uint8_t *tf = c->tf, *cbnd = c->cbnd;
  const double *xy = c->xy;
  const int32_t ncav = c->ncav, *cav = c->cav;
  c->nce = 0;
  if (c->cap_ce < ncav + 2) {
    int32_t want = 2 * (ncav + 2) + 32;
    if (!grow((void **)&c->ce, (size_t)want, sizeof(aq_cav_edge))) {
      reject(c);
      return -AQ_ERR_NOMEM;
    }
    c->cap_ce = want;
  }
  aq_cav_edge *ce0 = c->ce;
  int32_t nce = 0;
  for (int32_t i = 0; i < ncav; i++) {
    const int bnd = cbnd[i];
    if (!bnd) continue;
    int32_t t = cav[i];
    const int tc = tf[t];
    for (int e = 0; e < 3; e++) {
      if (!(bnd & (1 << e))) continue;
      if (nce >= ncav + 2) return reject(c); /* not a disc */
      aq_cav_edge *ce = ce0 + nce++;
      ce->a = tv[3 * t + e];
      ce->b = tv[3 * t + aq_cdt_nextv(e)];
      ce->outer = tn[3 * t + e];
      ce->cons = (tc >> e) & 1;
      const double *a = xy + 2 * ce->a, *b = xy + 2 * ce->b;
      double o = aq_orient2d_inline(a, b, p);
      if (!(o > 0)) return reject(c);
      if (ce->cons && min_dist > 0) {
        double lx = b[0] - a[0], ly = b[1] - a[1];
        double len = sqrt(lx * lx + ly * ly);
        if (o < min_dist * len) return reject(c);
      }
    }
  }
  if (nce != ncav + 2) return reject(c);
  c->nce = nce;
  return AQ_INS_OK;
}

/* Slots for the star's triangles: the cavity's, then new ones.  0, or
 * -AQ_ERR_NOMEM with the cavity unmarked. */
static inline int star_slots(aq_cdt *c) {
  if (!buf_room(&c->newt, &c->cap_new, 0, c->nce)) {
    reject(c);
    return -AQ_ERR_NOMEM;
  }
  int32_t *newt = c->newt;
  const int32_t ncav = c->ncav, nce = c->nce;
  memcpy(newt, c->cav, sizeof(int32_t) * (size_t)ncav);
  for (int32_t i = ncav; i < nce; i++) {
    int32_t s = new_slot(c);
    if (s < 0) {
      for (int32_t j = ncav; j < i; j++) {
        c->tf[newt[j]] = AQ_TF_DEAD;
        c->freel[c->nfree++] = newt[j];
      }
      reject(c);
      return -AQ_ERR_NOMEM;
    }
    newt[i] = s;
  }
  return 0;
}

/* Retriangulate the cavity as a star from ip: new triangle k = (a_k, b_k, ip). */
static inline void star_fill(aq_cdt *c, int32_t ip, int32_t dom) {
  int32_t *tv = c->tv, *tn = c->tn; /* after star_slots: arrays may have moved */
  uint8_t *tf = c->tf;
  int32_t *tdom = c->tdom, *scratch = c->scratch, *vtri = c->vtri;
  uint32_t *tstamp = c->tstamp;
  const int32_t *newt = c->newt;
  const aq_cav_edge *ce0 = c->ce;
  const int32_t nce = c->nce;
  c->nnew = nce;
  c->nlive += nce - c->ncav;
  for (int32_t k = 0; k < nce; k++) {
    const aq_cav_edge *ce = ce0 + k;
    int32_t s = newt[k];
    tv[3 * s] = ce->a;
    tv[3 * s + 1] = ce->b;
    tv[3 * s + 2] = ip;
    tf[s] = (uint8_t)(ce->cons ? AQ_TF_C0 : 0);
    tdom[s] = dom;
    tstamp[s]++;
    tn[3 * s] = ce->outer;
    if (ce->outer >= 0) tn[ce->outer] = 3 * s;
    scratch[ce->a] = k;
    vtri[ce->a] = s;
  }
  for (int32_t k = 0; k < nce; k++) {
    int32_t s = newt[k];
    int32_t sj = newt[scratch[ce0[k].b]];
    tn[3 * s + 1] = 3 * sj + 2;
    tn[3 * sj + 2] = 3 * s + 1;
  }
  vtri[ip] = newt[0];
  c->last = newt[0];
}

int aq_cdt_insert(aq_cdt *c, int32_t ip, int32_t start, int block, double min_dist) {
  const double *p = c->xy + 2 * ip;
  int32_t t0 = block == 2 ? start : aq_cdt_locate(c, p, start, block);
  if (t0 < 0) return AQ_INS_REJECT;
  int r = grow_cavity(c, t0, p);
  if (r == 0) r = cavity_boundary(c, p, min_dist);
  if (r != AQ_INS_OK) return r;
  int32_t dom = c->tdom[t0];
  if ((r = star_slots(c)) != 0) return r;
  star_fill(c, ip, dom);
  return AQ_INS_OK;
}

/* ------------------------------------------------------------------------
 * Flips
 * ------------------------------------------------------------------------ */

/* Set the neighbour of handle h to n (and back). */
static inline void link(int32_t *tn, int32_t h, int32_t n) {
  tn[h] = n;
  if (n >= 0) tn[n] = h;
}

void aq_cdt_flip(aq_cdt *c, int32_t t, int e) {
  int32_t *tv = c->tv, *tn = c->tn;
  int32_t nh = tn[3 * t + e];
  int32_t u = nh / 3, j = nh % 3;
  int e1 = aq_cdt_nextv(e), e2 = aq_cdt_prevv(e);
  int j1 = aq_cdt_nextv(j), j2 = aq_cdt_prevv(j);
  int32_t a = tv[3 * t + e], b = tv[3 * t + e1], cc = tv[3 * t + e2];
  int32_t dd = tv[3 * u + j2];
  /* outer neighbours and constrained bits: t edges b->c (e1), c->a (e2);
   * u edges a->d (j1), d->b (j2) */
  int32_t n_bc = tn[3 * t + e1], n_ca = tn[3 * t + e2];
  int32_t n_ad = tn[3 * u + j1], n_db = tn[3 * u + j2];
  int c_bc = (c->tf[t] >> e1) & 1, c_ca = (c->tf[t] >> e2) & 1;
  int c_ad = (c->tf[u] >> j1) & 1, c_db = (c->tf[u] >> j2) & 1;
  uint8_t keep_t = c->tf[t] & (uint8_t)~(AQ_TF_CMASK | AQ_TF_ACCEPT | AQ_TF_HEAP);
  uint8_t keep_u = c->tf[u] & (uint8_t)~(AQ_TF_CMASK | AQ_TF_ACCEPT | AQ_TF_HEAP);
  /* t' = (c, a, d): edges c->a, a->d, d->c;  u' = (d, b, c): d->b, b->c, c->d */
  tv[3 * t] = cc;
  tv[3 * t + 1] = a;
  tv[3 * t + 2] = dd;
  tv[3 * u] = dd;
  tv[3 * u + 1] = b;
  tv[3 * u + 2] = cc;
  link(tn, 3 * t, n_ca);
  link(tn, 3 * t + 1, n_ad);
  link(tn, 3 * u, n_db);
  link(tn, 3 * u + 1, n_bc);
  tn[3 * t + 2] = 3 * u + 2;
  tn[3 * u + 2] = 3 * t + 2;
  c->tf[t] = (uint8_t)(keep_t | (c_ca ? 1 : 0) | (c_ad ? 2 : 0));
  c->tf[u] = (uint8_t)(keep_u | (c_db ? 1 : 0) | (c_bc ? 2 : 0));
  c->tstamp[t]++;
  c->tstamp[u]++;
  c->vtri[a] = t;
  c->vtri[cc] = t;
  c->vtri[dd] = u;
  c->vtri[b] = u;
}

#if !defined(__SSE2__)
/* 1 if the angle at o of triangle (o, a, b) is certainly acute: the dot
 * product of a - o and b - o is certified positive with the orient2d
 * filter's bound, which holds for it as well (the same two products of
 * differences, added instead of subtracted). */
static inline int acute_at(const double *o, const double *a, const double *b) {
  double l = (a[0] - o[0]) * (b[0] - o[0]), r = (a[1] - o[1]) * (b[1] - o[1]);
  return l + r > AQ_ORIENT_BOUND * (fabs(l) + fabs(r));
}
#endif

/* 1 if edge a->b of the positive triangles (a, b, c) and (b, a, d) is
 * certainly locally Delaunay: both angles opposite it are acute, so they
 * sum to less than 180 degrees and d lies strictly outside the circle
 * through a, b, c (aq_incircle < 0).  0: the incircle predicate decides.
 * Most edges of a good mesh pass, for half the cost of the incircle
 * filter. */
static inline int acute_pair(const double *a, const double *b, const double *c, const double *d) {
#if defined(__SSE2__)
  /* both corners side by side, each certified as acute_at below does
   * (element-wise: the same products, sums and bounds) */
  __m128d va = _mm_loadu_pd(a), vb = _mm_loadu_pd(b), vc = _mm_loadu_pd(c), vd = _mm_loadu_pd(d);
  __m128d pc = _mm_mul_pd(_mm_sub_pd(va, vc), _mm_sub_pd(vb, vc)); /* l, r at c */
  __m128d pd = _mm_mul_pd(_mm_sub_pd(va, vd), _mm_sub_pd(vb, vd)); /* l, r at d */
  __m128d l = _mm_unpacklo_pd(pc, pd), r = _mm_unpackhi_pd(pc, pd);
  __m128d abs = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffffLL));
  __m128d sum = _mm_add_pd(_mm_and_pd(l, abs), _mm_and_pd(r, abs));
  __m128d ok = _mm_cmpgt_pd(_mm_add_pd(l, r), _mm_mul_pd(_mm_set1_pd(AQ_ORIENT_BOUND), sum));
  return _mm_movemask_pd(ok) == 3;
#else
  return acute_at(c, a, b) && acute_at(d, a, b);
#endif
}

/* Flip edge e of triangle t if it is not locally Delaunay; returns 1 if
 * flipped (then pushes the four outer edges of the new pair on c->stk). */
static inline int lawson_te(aq_cdt *c, int32_t t, int e, int domains_only) {
  if (c->tf[t] & (AQ_TF_DEAD | (1 << e))) return 0;
  int32_t n = c->tn[3 * t + e];
  if (n < 0) return 0;
  int32_t u = aq_cdt_tri_of(n), j = n - 3 * u;
  if (domains_only && (c->tdom[t] < 0 || c->tdom[u] < 0)) return 0;
  const int32_t *v = c->tv + 3 * t;
  const double *xy = c->xy, *pd = xy + 2 * c->tv[3 * u + aq_cdt_prevv(j)];
  if (acute_pair(xy + 2 * v[e], xy + 2 * v[aq_cdt_nextv(e)], xy + 2 * v[aq_cdt_prevv(e)], pd))
    return 0;
  if (aq_incircle_inline(xy + 2 * v[0], xy + 2 * v[1], xy + 2 * v[2], pd) <= 0) return 0;
  aq_cdt_flip(c, t, e);
  if (buf_room(&c->stk, &c->cap_stk, c->nstk, 4)) {
    c->stk[c->nstk++] = 3 * t;
    c->stk[c->nstk++] = 3 * t + 1;
    c->stk[c->nstk++] = 3 * u;
    c->stk[c->nstk++] = 3 * u + 1;
  }
  return 1;
}

/* 1 if lawson_te(c, t, e, .) would certainly do nothing: the sweep's
 * test, inlined, for edge e of live triangle t (in a domain when
 * domains_only) with neighbour handle n >= 0. */
static AQ_INLINE int lawson_keeps(const aq_cdt *c, int32_t t, int e, int32_t n, int domains_only) {
  if (c->tf[t] & (1 << e)) return 1;
  int32_t u = aq_cdt_tri_of(n);
  if (domains_only && c->tdom[u] < 0) return 1;
  const int32_t *v = c->tv + 3 * t;
  const double *xy = c->xy;
  return acute_pair(xy + 2 * v[e], xy + 2 * v[aq_cdt_nextv(e)], xy + 2 * v[aq_cdt_prevv(e)],
                    xy + 2 * c->tv[3 * u + aq_cdt_prevv(n - 3 * u)]);
}

/* The same for handle h (from the stack). */
static int lawson_edge(aq_cdt *c, int32_t h, int domains_only) {
  int32_t t = aq_cdt_tri_of(h);
  return lawson_te(c, t, h - 3 * t, domains_only);
}

/* Edge e of live triangle t in the sweep, tested from its lower triangle
 * only (n / 3 < t is n < 3t, and so is n < 0 as t >= 0), and the flips it
 * sets off; returns the new flip count.  Inlined for each constant e. */
static AQ_INLINE int64_t sweep_edge(aq_cdt *c, int32_t t, int e, int domains_only, int64_t flips,
                                    int64_t limit) {
  int32_t n = c->tn[3 * t + e];
  if (n < 3 * t || lawson_keeps(c, t, e, n, domains_only)) return flips;
  flips += lawson_te(c, t, e, domains_only);
  while (c->nstk > 0 && flips < limit) flips += lawson_edge(c, c->stk[--c->nstk], domains_only);
  return flips;
}

int64_t aq_cdt_lawson(aq_cdt *c, int domains_only) {
  /* sweep the triangles in memory order; each flip's consequences are
   * settled at once through a small stack */
  int64_t flips = 0;
  int64_t limit = 50 * (int64_t)c->nt + 1000; /* guard against a broken predicate */
  c->nstk = 0;
  for (int32_t t = 0; t < c->nt && flips < limit; t++) {
    if (c->tf[t] & AQ_TF_DEAD) continue;
    if (domains_only && c->tdom[t] < 0) continue;
    flips = sweep_edge(c, t, 0, domains_only, flips, limit);
    flips = sweep_edge(c, t, 1, domains_only, flips, limit);
    flips = sweep_edge(c, t, 2, domains_only, flips, limit);
  }
  return flips;
}

int32_t aq_cdt_find_edge(const aq_cdt *c, int32_t a, int32_t b) {
  int32_t t0 = c->vtri[a];
  if (t0 < 0) return -1;
  int32_t t = t0;
  int i = c->tv[3 * t] == a ? 0 : c->tv[3 * t + 1] == a ? 1 : 2;
  int64_t guard = c->nt + 3;
  /* turn counter-clockwise around a */
  do {
    if (c->tv[3 * t + aq_cdt_nextv(i)] == b) return 3 * t + i;
    int32_t n = c->tn[3 * t + aq_cdt_prevv(i)];
    if (n < 0) break;
    t = n / 3;
    i = n % 3;
  } while (t != t0 && guard-- > 0);
  if (t == t0) return -1;
  /* open fan (a on the frame): turn clockwise from t0 */
  t = t0;
  i = c->tv[3 * t] == a ? 0 : c->tv[3 * t + 1] == a ? 1 : 2;
  while (guard-- > 0) {
    int32_t n = c->tn[3 * t + i];
    if (n < 0) return -1;
    t = n / 3;
    i = aq_cdt_nextv(n % 3);
    if (c->tv[3 * t + aq_cdt_nextv(i)] == b) return 3 * t + i;
  }
  return -1;
}

/* ------------------------------------------------------------------------
 * Hilbert order
 * ------------------------------------------------------------------------ */

/* Index of cell (x, y) along the Hilbert curve of a 2^16 x 2^16 grid. */
static uint32_t hilbert_key(uint32_t x, uint32_t y) {
  const uint32_t n = 1u << 16;
  uint32_t d = 0;
  for (uint32_t s = n >> 1; s > 0; s >>= 1) {
    uint32_t rx = (x & s) ? 1u : 0u, ry = (y & s) ? 1u : 0u;
    d += s * s * ((3u * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = n - 1 - x;
        y = n - 1 - y;
      }
      uint32_t tmp = x;
      x = y;
      y = tmp;
    }
  }
  return d;
}

aq_status aq_cdt_hilbert_sort(const aq_cdt *c, int32_t *idx, int32_t n) {
  if (n < 2) return AQ_OK;
  double lo[2], hi[2];
  for (int k = 0; k < 2; k++) lo[k] = hi[k] = c->xy[2 * idx[0] + k];
  for (int32_t i = 1; i < n; i++)
    for (int k = 0; k < 2; k++) {
      double v = c->xy[2 * idx[i] + k];
      if (v < lo[k]) lo[k] = v;
      if (v > hi[k]) hi[k] = v;
    }
  double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]);
  double sc = ext > 0 ? 65535.0 / ext : 0.0;
  uint32_t *key = malloc(sizeof(uint32_t) * 2 * (size_t)n);
  int32_t *tmp = malloc(sizeof(int32_t) * (size_t)n);
  if (!key || !tmp) {
    free(key);
    free(tmp);
    return AQ_ERR_NOMEM;
  }
  uint32_t *key2 = key + n;
  for (int32_t i = 0; i < n; i++) {
    uint32_t x = (uint32_t)((c->xy[2 * idx[i]] - lo[0]) * sc);
    uint32_t y = (uint32_t)((c->xy[2 * idx[i] + 1] - lo[1]) * sc);
    key[i] = hilbert_key(x > 65535u ? 65535u : x, y > 65535u ? 65535u : y);
  }
  /* LSD radix sort, 4 passes of 8 bits */
  for (int pass = 0; pass < 4; pass++) {
    int32_t cnt[257] = {0};
    int sh = 8 * pass;
    for (int32_t i = 0; i < n; i++) cnt[((key[i] >> sh) & 255u) + 1]++;
    for (int b = 0; b < 256; b++) cnt[b + 1] += cnt[b];
    for (int32_t i = 0; i < n; i++) {
      int32_t pos = cnt[(key[i] >> sh) & 255u]++;
      key2[pos] = key[i];
      tmp[pos] = idx[i];
    }
    memcpy(key, key2, sizeof(uint32_t) * (size_t)n);
    memcpy(idx, tmp, sizeof(int32_t) * (size_t)n);
  }
  free(key);
  free(tmp);
  return AQ_OK;
}
