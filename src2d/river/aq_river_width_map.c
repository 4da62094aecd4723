/* aq_river_width_map.c -- aq_river_map, what the width transformation
 * did: its arrays (rw_map_alloc, aq_river_map_free), the centreline
 * junctions, every centreline point's corners and every piece's banks
 * (rw_map_banks_and_corners), the width-0 reaches' points
 * (rw_keep_zero_reaches), and at the end the point-table indices turned
 * into the new model's point indices (rw_renumber_map).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_internal.h"

/* ---------------------------------------------------------------------------
 * The map's arrays
 * ------------------------------------------------------------------------- */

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

aq_status rw_map_alloc(aq_river_map *mp, const aq_model *in) {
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
aq_status rw_map_junctions(aq_river_map *mp, const aq_model *in) {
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
    if (!x2) return rw_nomem(c);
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
  int32_t io = rw_edge_ix(a, m->river_pts[k + 1]), ii = rw_edge_ix(b, m->river_pts[k]);
  const sector *la = rw_sec_at(a, io), *ra = rw_sec_at(a, io - 1);
  const sector *lbs = rw_sec_at(b, ii - 1), *rb = rw_sec_at(b, ii);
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
    const apt *a = rw_apt_of(c, m->river_pts[k]);
    const double *J = m->point_xy + 2 * a->p;
    for (int32_t q = 0; q < a->k; q++) {
      const sector *sc = &a->sec[q];
      if (sc->dom < 0) continue;
      aq_status s = push_corner(c, nearest_corner(c, sc, J), sc->dom);
      if (s) return s;
    }
    if (k + 1 < k1) {
      aq_status s = map_bank_pair(c, r, k, a, rw_apt_of(c, m->river_pts[k + 1]));
      if (s) return s;
    }
  }
  return AQ_OK;
}

aq_status rw_map_banks_and_corners(wctx *c) {
  const aq_model *m = c->in;
  c->mp->corner_pt = malloc(16 * sizeof(int32_t));
  c->mp->corner_dom = malloc(16 * sizeof(int32_t));
  if (!c->mp->corner_pt || !c->mp->corner_dom) return rw_nomem(c);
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
aq_status rw_keep_zero_reaches(wctx *c) {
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
        const apt *a = rw_apt_of(c, p);
        int32_t ie = rw_edge_ix(a, k == 0 ? m->river_pts[k0 + 1] : m->river_pts[k0 + k - 1]);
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
aq_status rw_renumber_map(const wctx *c, const aq_model *tm) {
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

