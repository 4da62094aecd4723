/* aq_discretise.c -- boundary nodes on every segment (paper section 2.3.1).
 *
 * The required spacing h varies linearly in arc length between the model
 * points a segment passes through (the paper's Eq. 6).  Instead of the
 * paper's repeated bisection, every model edge (one piece of a segment)
 * gets n = max(1, round(I)) boundary edges, where I is the integral of 1/h
 * over its arc length, and the nodes sit at equal increments of that
 * integral.  Then each boundary edge is about one local spacing long, also
 * where the spacing is strongly graded.  On a curve the arc length comes
 * from adaptive quadrature of the B-spline and is inverted to a parameter.
 * Each segment is discretised once, so an interface's nodes are shared by
 * the two domains.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"
#include "aq_predicates.h"

void aq_bgeom_free(aq_bgeom *g) {
  if (!g) return;
  for (int32_t c = 0; c < g->ncurves; c++) aq_bspline_destroy(g->spline[c]);
  free(g->spline);
  free(g->pt_start); free(g->pt_u); free(g->pt_s); free(g->pt_h); free(g->pt_xy); free(g->pt_point);
  free(g->edge_u);
  free(g->lim_start); free(g->lim_s); free(g->lim_h); free(g->point_h);
  free(g);
}

aq_status aq_bgeom_build(const aq_model *m, const aq_ganalysis *a, aq_bspline **splines,
                         aq_bgeom **out) {
  aq_bgeom *g = calloc(1, sizeof *g);
  if (!g) return AQ_ERR_NOMEM;
  size_t npt = (size_t)a->seg_start[a->nsegs] + (size_t)a->nsegs + 1;
  g->nsegs = a->nsegs;
  g->pt_start = malloc(sizeof(int32_t) * ((size_t)a->nsegs + 1));
  g->pt_u = malloc(sizeof(double) * npt);
  g->pt_s = malloc(sizeof(double) * npt);
  g->pt_h = malloc(sizeof(double) * npt);
  g->pt_xy = malloc(sizeof(double) * 2 * npt);
  g->pt_point = malloc(sizeof(int32_t) * npt);
  if (!g->pt_start || !g->pt_u || !g->pt_s || !g->pt_h || !g->pt_xy || !g->pt_point) {
    aq_bgeom_free(g);
    return AQ_ERR_NOMEM;
  }
  for (int32_t s = 0; s <= a->nsegs; s++) g->pt_start[s] = a->seg_start[s] + s;
  for (int32_t s = 0; s < a->nsegs; s++) {
    int32_t i0 = g->pt_start[s], i1 = a->seg_start[s + 1] + s; /* last point */
    const aq_bspline *sp = a->seg_curve[s] >= 0 ? splines[a->seg_curve[s]] : NULL;
    for (int32_t i = i0; i <= i1; i++) {
      int32_t p = a->seg_pts[i];
      g->pt_u[i] = a->seg_pu[i];
      g->pt_point[i] = p;
      g->pt_h[i] = m->point_spacing[p];
      g->pt_xy[2 * i] = m->point_xy[2 * p];
      g->pt_xy[2 * i + 1] = m->point_xy[2 * p + 1];
      if (i == i0) { g->pt_s[i] = 0.0; continue; }
      double len;
      if (sp) {
        len = fabs(aq_bspline_arclen(sp, g->pt_u[i - 1], g->pt_u[i]));
      } else {
        double dx = g->pt_xy[2 * i] - g->pt_xy[2 * i - 2], dy = g->pt_xy[2 * i + 1] - g->pt_xy[2 * i - 1];
        len = sqrt(dx * dx + dy * dy);
      }
      g->pt_s[i] = g->pt_s[i - 1] + len;
    }
  }
  g->ncurves = m->ncurves;
  g->spline = splines; /* ownership moves to the geometry */
  *out = g;
  return AQ_OK;
}

/* Integral of 1/h over length L with h linear from ha to hb. */
static double inv_integral(double L, double ha, double hb) {
  if (fabs(hb - ha) <= AQ_SPACING_CONSTANT_REL * ha) return L / (0.5 * (ha + hb));
  return L * log(hb / ha) / (hb - ha);
}

/* The limited-spacing table of piece i (aq_feature.c fills it): does the
 * piece have one, and its spacing at arc length sl from the piece start
 * (linear between the entries). */
int aq_bgeom_limited(const aq_bgeom *g, int32_t i) {
  return g->lim_start && g->lim_start[i + 1] > g->lim_start[i];
}

double aq_bgeom_limited_h(const aq_bgeom *g, int32_t i, double sl) {
  int32_t lo = g->lim_start[i], hi = g->lim_start[i + 1] - 1;
  const double *s = g->lim_s, *h = g->lim_h;
  if (sl <= s[lo]) return h[lo];
  if (sl >= s[hi]) return h[hi];
  while (hi - lo > 1) {
    int32_t mid = lo + (hi - lo) / 2;
    if (s[mid] <= sl) lo = mid; else hi = mid;
  }
  double f = s[hi] > s[lo] ? (sl - s[lo]) / (s[hi] - s[lo]) : 0.0;
  return h[lo] + f * (h[hi] - h[lo]);
}

double aq_bgeom_piece_integral(const aq_bgeom *g, int32_t s, int32_t k) {
  int32_t i = g->pt_start[s] + k;
  if (aq_bgeom_limited(g, i)) { /* piecewise linear: the sum over its pieces */
    double I = 0.0;
    for (int32_t j = g->lim_start[i]; j + 1 < g->lim_start[i + 1]; j++)
      I += inv_integral(g->lim_s[j + 1] - g->lim_s[j], g->lim_h[j], g->lim_h[j + 1]);
    return I;
  }
  return inv_integral(g->pt_s[i + 1] - g->pt_s[i], g->pt_h[i], g->pt_h[i + 1]);
}

void aq_discretise_counts(const aq_ganalysis *a, const aq_bgeom *g, int32_t *ne, double *ideal) {
  for (int32_t s = 0; s < a->nsegs; s++) {
    for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++) {
      int32_t e = a->seg_edges[k];
      double I = aq_bgeom_piece_integral(g, s, k - a->seg_start[s]);
      ideal[e] = I;
      long n = lround(I);
      ne[e] = (int32_t)(n < 1 ? 1 : n);
    }
  }
}

/* ---- public evaluation --------------------------------------------------- */

/* Piece k of segment s containing u (parameters may decrease along s). */
static int32_t find_piece(const aq_bgeom *g, int32_t s, double u) {
  int32_t i0 = g->pt_start[s], i1 = g->pt_start[s + 1] - 1;
  int up = g->pt_u[i1] >= g->pt_u[i0];
  /* first piece i in [i0, i1-1) whose end pt_u[i+1] is at or past u, else
   * the last one; binary search as the parameters are monotonic */
  int32_t lo = i0, hi = i1 - 1;
  while (lo < hi) {
    int32_t mid = lo + (hi - lo) / 2;
    if (up ? u <= g->pt_u[mid + 1] : u >= g->pt_u[mid + 1]) hi = mid; else lo = mid + 1;
  }
  return lo - i0;
}

void aq_boundary_eval(const aq_boundary *b, int32_t seg, double u, double xy[2]) {
  const aq_bgeom *g = b->geom;
  if (b->seg_curved[seg]) {
    aq_bspline_eval(g->spline[b->seg_curve[seg]], u, xy);
    return;
  }
  int32_t i = g->pt_start[seg];
  xy[0] = g->pt_xy[2 * i] + u * (g->pt_xy[2 * i + 2] - g->pt_xy[2 * i]);
  xy[1] = g->pt_xy[2 * i + 1] + u * (g->pt_xy[2 * i + 3] - g->pt_xy[2 * i + 1]);
}

double aq_boundary_seg_end_u(const aq_boundary *b, int32_t seg, int end) {
  if (!b->seg_curved[seg]) return end ? 1.0 : 0.0;
  const aq_bgeom *g = b->geom;
  return end ? g->pt_u[g->pt_start[seg + 1] - 1] : g->pt_u[g->pt_start[seg]];
}

double aq_boundary_spacing_at(const aq_boundary *b, int32_t seg, double u) {
  const aq_bgeom *g = b->geom;
  int32_t i = g->pt_start[seg];
  if (!b->seg_curved[seg]) {
    double t = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    if (aq_bgeom_limited(g, i)) return aq_bgeom_limited_h(g, i, t * (g->pt_s[i + 1] - g->pt_s[i]));
    return g->pt_h[i] + t * (g->pt_h[i + 1] - g->pt_h[i]);
  }
  i += find_piece(g, seg, u);
  int lim = aq_bgeom_limited(g, i);
  if (!lim && g->pt_h[i] == g->pt_h[i + 1]) return g->pt_h[i]; /* constant: no arc length needed */
  const aq_bspline *sp = g->spline[b->seg_curve[seg]];
  double L = g->pt_s[i + 1] - g->pt_s[i];
  double lo = g->pt_u[i] < g->pt_u[i + 1] ? g->pt_u[i] : g->pt_u[i + 1];
  double hi = g->pt_u[i] < g->pt_u[i + 1] ? g->pt_u[i + 1] : g->pt_u[i];
  double uc = u < lo ? lo : (u > hi ? hi : u);
  double sl = fabs(aq_bspline_arclen(sp, g->pt_u[i], uc));
  if (lim) return aq_bgeom_limited_h(g, i, sl);
  double t = L > 0.0 ? sl / L : 0.0;
  if (t > 1.0) t = 1.0;
  return g->pt_h[i] + t * (g->pt_h[i + 1] - g->pt_h[i]);
}

/* ---- node placement --------------------------------------------------------- */

/* The same with the limited spacing table of piece i: equal steps of the
 * integral over the table's linear pieces. */
static void limited_positions(const aq_bgeom *g, int32_t i, int32_t n, double *sj) {
  int32_t j0 = g->lim_start[i], j1 = g->lim_start[i + 1];
  const double *s = g->lim_s, *h = g->lim_h;
  double I = 0.0;
  for (int32_t j = j0; j + 1 < j1; j++) I += inv_integral(s[j + 1] - s[j], h[j], h[j + 1]);
  int32_t j = j0;
  double F0 = 0.0; /* integral up to s[j] */
  for (int32_t k = 1; k < n; k++) {
    double F = I * (double)k / (double)n, Fj;
    while (j + 2 < j1 && F0 + (Fj = inv_integral(s[j + 1] - s[j], h[j], h[j + 1])) < F) {
      F0 += Fj;
      j++;
    }
    double l = s[j + 1] - s[j], ha = h[j], hb = h[j + 1], r = F - F0;
    double x;
    if (fabs(hb - ha) <= AQ_SPACING_CONSTANT_REL * ha) x = r * 0.5 * (ha + hb);
    else x = (ha * exp(r * (hb - ha) / l) - ha) * l / (hb - ha);
    if (x > l) x = l;
    if (x < 0.0) x = 0.0;
    sj[k] = s[j] + x;
  }
}

/* Arc length positions of the n-1 interior nodes of a piece of length L
 * with spacing from ha to hb (equal steps of the integral of 1/h). */
static void piece_positions(double L, double ha, double hb, int32_t n, double *sj) {
  double I = inv_integral(L, ha, hb);
  for (int32_t j = 1; j < n; j++) {
    double F = I * (double)j / (double)n;
    if (fabs(hb - ha) <= AQ_SPACING_CONSTANT_REL * ha) sj[j] = L * (double)j / (double)n;
    else sj[j] = (ha * exp(F * (hb - ha) / L) - ha) * L / (hb - ha);
  }
}

/* Working tables of aq_discretise_nodes. */
typedef struct dwork {
  int32_t *pnode;      /* [npoints] node of a model point on the boundary, -1 */
  int32_t *en_start;   /* [nedges+1] first slot of a model edge in en/eu  */
  int32_t *loop_dom;   /* [nloops] domain of each loop                    */
  int32_t *en;         /* nodes of each model edge, a to b                */
  double *eu;          /* their parameters                                */
  double *sj, *uj;     /* [maxn+1] arc lengths, parameters along a piece  */
  int32_t nfix;        /* nodes at model points                           */
} dwork;

static void dwork_free(dwork *w) {
  free(w->pnode); free(w->en_start); free(w->loop_dom);
  free(w->en); free(w->eu); free(w->sj); free(w->uj);
}

/* Node numbers of the model points, slots per model edge, the counts. */
static int number_nodes(const aq_model *m, const aq_ganalysis *a, const int32_t *ne, dwork *w,
                        aq_boundary *b) {
  int32_t np = m->npoints, nE = a->nedges;
  w->pnode = malloc(sizeof(int32_t) * ((size_t)np + 1));
  w->en_start = malloc(sizeof(int32_t) * ((size_t)nE + 1));
  w->loop_dom = malloc(sizeof(int32_t) * ((size_t)m->nloops + 1));
  if (!w->pnode || !w->en_start || !w->loop_dom) return 0;
  for (int32_t dm = 0; dm < m->ndomains; dm++)
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) w->loop_dom[l] = dm;
  for (int32_t p = 0; p < np; p++) w->pnode[p] = a->pdeg[p] > 0 ? w->nfix++ : -1;
  int64_t nn = w->nfix, nb = 0;
  w->en_start[0] = 0;
  for (int32_t e = 0; e < nE; e++) {
    nn += ne[e] - 1;
    nb += ne[e];
    w->en_start[e + 1] = w->en_start[e] + ne[e] + 1;
  }
  if (nn > INT32_MAX / 4 || nb > INT32_MAX / 4) return 0;
  b->nnodes = (int32_t)nn;
  b->nedges = (int32_t)nb;
  return 1;
}

static int alloc_nodes(const aq_model *m, const aq_ganalysis *a, const int32_t *ne, dwork *w, aq_boundary *b) {
  aq_bgeom *g = b->geom;
  size_t nn = (size_t)b->nnodes, nb = (size_t)b->nedges;
  int32_t nE = a->nedges;
  b->xy = malloc(sizeof(double) * 2 * nn);
  b->spacing = malloc(sizeof(double) * nn);
  if (g->lim_start) b->spacing_model = malloc(sizeof(double) * nn);
  b->kind = malloc(nn);
  b->seg = malloc(sizeof(int32_t) * nn);
  b->u = malloc(sizeof(double) * nn);
  b->model_point = malloc(sizeof(int32_t) * nn);
  b->edge = malloc(sizeof(int32_t) * 2 * nb);
  b->edge_left = malloc(sizeof(int32_t) * nb);
  b->edge_right = malloc(sizeof(int32_t) * nb);
  b->edge_seg = malloc(sizeof(int32_t) * nb);
  g->edge_u = malloc(sizeof(double) * 2 * nb);
  b->seg_node_start = malloc(sizeof(int32_t) * ((size_t)a->nsegs + 1));
  b->seg_nodes = malloc(sizeof(int32_t) * (nb + (size_t)a->nsegs));
  w->en = malloc(sizeof(int32_t) * (size_t)w->en_start[nE] + 1);
  w->eu = malloc(sizeof(double) * (size_t)w->en_start[nE] + 1);
  int32_t maxn = 1;
  for (int32_t e = 0; e < nE; e++) if (ne[e] > maxn) maxn = ne[e];
  w->sj = malloc(sizeof(double) * ((size_t)maxn + 1));
  w->uj = malloc(sizeof(double) * ((size_t)maxn + 1));
  b->loop_start = malloc(sizeof(int32_t) * ((size_t)m->nloops + 1));
  int64_t nln = 0;
  for (int32_t i = 0; i < m->loop_start[m->nloops]; i++) nln += ne[a->loop_edge[i]];
  b->loop_nodes = malloc(sizeof(int32_t) * ((size_t)nln + 1));
  return b->xy && b->spacing && b->kind && b->seg && b->u && b->model_point && b->edge &&
         b->edge_left && b->edge_right && b->edge_seg && g->edge_u && b->seg_node_start &&
         b->seg_nodes && w->en && w->eu && w->sj && w->uj && b->loop_start && b->loop_nodes &&
         (!g->lim_start || b->spacing_model);
}

/* The nodes at model points come first. */
static void fixed_nodes(const aq_model *m, const dwork *w, aq_boundary *b) {
  const aq_bgeom *g = b->geom;
  for (int32_t p = 0; p < m->npoints; p++) {
    int32_t v = w->pnode[p];
    if (v < 0) continue;
    b->xy[2 * v] = m->point_xy[2 * p];
    b->xy[2 * v + 1] = m->point_xy[2 * p + 1];
    b->spacing[v] = g->point_h ? g->point_h[p] : m->point_spacing[p];
    if (b->spacing_model) b->spacing_model[v] = m->point_spacing[p];
    b->kind[v] = AQ_NODE_FIXED;
    b->seg[v] = -1;
    b->u[v] = 0.0;
    b->model_point[v] = p;
  }
}

/* Arc lengths sj and parameters uj of the n+1 nodes of piece i. */
static void piece_params(const aq_bgeom *g, const aq_bspline *sp, int32_t i, int32_t n, double *sj, double *uj) {
  double uP = g->pt_u[i], uQ = g->pt_u[i + 1];
  double L = g->pt_s[i + 1] - g->pt_s[i];
  if (aq_bgeom_limited(g, i)) limited_positions(g, i, n, sj);
  else piece_positions(L, g->pt_h[i], g->pt_h[i + 1], n, sj);
  sj[0] = 0.0;
  sj[n] = L;
  uj[0] = uP;
  uj[n] = uQ;
  if (!sp) {
    for (int32_t j = 1; j < n; j++) uj[j] = uP + (uQ - uP) * sj[j] / L;
  } else if (uQ >= uP) {
    for (int32_t j = 1; j < n; j++)
      uj[j] = aq_bspline_param_at_length(sp, uj[j - 1], sj[j] - sj[j - 1]);
  } else {
    for (int32_t j = n - 1; j >= 1; j--)
      uj[j] = aq_bspline_param_at_length(sp, uj[j + 1], sj[j + 1] - sj[j]);
  }
}

/* Interior node v of piece i at arc length sl, parameter u. */
static void interior_node(aq_boundary *b, const aq_bspline *sp, int32_t s, int32_t i, int32_t v, double sl,
                          double u) {
  const aq_bgeom *g = b->geom;
  double hP = g->pt_h[i], hQ = g->pt_h[i + 1], L = g->pt_s[i + 1] - g->pt_s[i];
  if (sp) aq_bspline_eval(sp, u, b->xy + 2 * v);
  else {
    double t = sl / L;
    b->xy[2 * v] = g->pt_xy[2 * i] + t * (g->pt_xy[2 * i + 2] - g->pt_xy[2 * i]);
    b->xy[2 * v + 1] = g->pt_xy[2 * i + 1] + t * (g->pt_xy[2 * i + 3] - g->pt_xy[2 * i + 1]);
  }
  b->spacing[v] = aq_bgeom_limited(g, i) ? aq_bgeom_limited_h(g, i, sl) : hP + (hQ - hP) * sl / L;
  if (b->spacing_model) b->spacing_model[v] = hP + (hQ - hP) * sl / L;
  b->kind[v] = (int8_t)(sp ? AQ_NODE_CURVE : AQ_NODE_LINE);
  b->seg[v] = s;
  b->u[v] = u;
  b->model_point[v] = -1;
}

/* Nodes of every segment, in segment order: P, interior..., (Q is the next
 * piece's P); also stored per model edge, a to b. */
static void segment_nodes(const aq_ganalysis *a, const int32_t *ne, dwork *w, aq_boundary *b) {
  const aq_bgeom *g = b->geom;
  int32_t next = w->nfix, sn = 0;
  for (int32_t s = 0; s < a->nsegs; s++) {
    const aq_bspline *sp = a->seg_curve[s] >= 0 ? g->spline[a->seg_curve[s]] : NULL;
    b->seg_node_start[s] = sn;
    for (int32_t k = a->seg_start[s]; k < a->seg_start[s + 1]; k++) {
      int32_t e = a->seg_edges[k], n = ne[e];
      int32_t i = g->pt_start[s] + (k - a->seg_start[s]);
      piece_params(g, sp, i, n, w->sj, w->uj);
      int32_t base = w->en_start[e];
      int fwd = a->seg_efwd[k];
      for (int32_t j = 0; j <= n; j++) {
        int32_t v;
        if (j == 0) v = w->pnode[a->seg_pts[i]];
        else if (j == n) v = w->pnode[a->seg_pts[i + 1]];
        else interior_node(b, sp, s, i, v = next++, w->sj[j], w->uj[j]);
        if (j < n || k == a->seg_start[s + 1] - 1) b->seg_nodes[sn++] = v;
        int32_t slot = base + (fwd ? j : n - j);
        w->en[slot] = v;
        w->eu[slot] = w->uj[j];
      }
    }
  }
  b->seg_node_start[a->nsegs] = sn;
}

/* Boundary edges, model edge by model edge, then the loops' nodes. */
static void edges_and_loops(const aq_model *m, const aq_ganalysis *a, const int32_t *ne, const dwork *w,
                            aq_boundary *b) {
  aq_bgeom *g = b->geom;
  int32_t be = 0;
  for (int32_t e = 0; e < a->nedges; e++) {
    int32_t l = w->loop_dom[a->eloop_l[e]], r = a->eloop_r[e] >= 0 ? w->loop_dom[a->eloop_r[e]] : -1;
    const int32_t *en = w->en + w->en_start[e];
    const double *eu = w->eu + w->en_start[e];
    for (int32_t j = 0; j < ne[e]; j++, be++) {
      b->edge[2 * be] = en[j];
      b->edge[2 * be + 1] = en[j + 1];
      g->edge_u[2 * be] = eu[j];
      g->edge_u[2 * be + 1] = eu[j + 1];
      b->edge_left[be] = l;
      b->edge_right[be] = r;
      b->edge_seg[be] = a->eseg[e];
    }
  }
  int32_t ln = 0;
  for (int32_t l = 0; l < m->nloops; l++) {
    b->loop_start[l] = ln;
    for (int32_t i = m->loop_start[l]; i < m->loop_start[l + 1]; i++) {
      int32_t e = a->loop_edge[i], n = ne[e];
      const int32_t *en = w->en + w->en_start[e];
      for (int32_t j = 0; j < n; j++) b->loop_nodes[ln++] = a->loop_fwd[i] ? en[j] : en[n - j];
    }
  }
  b->loop_start[m->nloops] = ln;
}

aq_status aq_discretise_nodes(const aq_model *m, const aq_ganalysis *a, const int32_t *ne,
                              aq_boundary *b) {
  dwork w;
  memset(&w, 0, sizeof w);
  if (!number_nodes(m, a, ne, &w, b) || !alloc_nodes(m, a, ne, &w, b)) {
    dwork_free(&w);
    return AQ_ERR_NOMEM;
  }
  fixed_nodes(m, &w, b);
  segment_nodes(a, ne, &w, b);
  edges_and_loops(m, a, ne, &w, b);
  dwork_free(&w);
  return AQ_OK;
}

/* ---- crossing check ------------------------------------------------------------ */

typedef struct ebox { double x0, x1, y0, y1; int32_t e; } ebox;

/* 1 if edges (p,q) and (r,s) (no shared node) touch or cross. */
static int edges_meet(const double *p, const double *q, const double *r, const double *s) {
  int o1 = aq_orient2d_exact_sign(p, q, r), o2 = aq_orient2d_exact_sign(p, q, s);
  int o3 = aq_orient2d_exact_sign(r, s, p), o4 = aq_orient2d_exact_sign(r, s, q);
  /* collinear edges whose boxes overlap (tested by the caller) overlap */
  return !(o1 * o2 > 0 || o3 * o4 > 0);
}

/* 1 if boundary edges e and f (boxes overlapping) touch improperly. */
static int pair_meets(const aq_boundary *b, int32_t e, int32_t f) {
  int32_t a0 = b->edge[2 * e], a1 = b->edge[2 * e + 1];
  int32_t c0 = b->edge[2 * f], c1 = b->edge[2 * f + 1];
  if (a0 == c0 || a0 == c1 || a1 == c0 || a1 == c1) {
    /* one shared node s: the edges must not fold onto each other */
    int32_t sn = (a0 == c0 || a0 == c1) ? a0 : a1, p = sn == a0 ? a1 : a0,
            q = (c0 == sn) ? c1 : c0;
    if (p == q) return 0;
    const double *xs = b->xy + 2 * sn, *xp = b->xy + 2 * p, *xq = b->xy + 2 * q;
    return aq_orient2d_exact_sign(xs, xp, xq) == 0 &&
           (xp[0] - xs[0]) * (xq[0] - xs[0]) + (xp[1] - xs[1]) * (xq[1] - xs[1]) > 0.0;
  }
  return edges_meet(b->xy + 2 * a0, b->xy + 2 * a1, b->xy + 2 * c0, b->xy + 2 * c1);
}

static int32_t cell_of(double v, double lo, double cs, int32_t n) {
  double c = (v - lo) / cs;
  if (!(c > 0.0)) return 0;
  if (c >= (double)n) return n - 1;
  return (int32_t)c;
}

/* The pairs are found with a uniform grid over the box of the curved
 * edges: every edge that reaches that box is listed in the cells its box
 * covers, and a pair with at least one curved edge is tested once, in the
 * cell holding the low corner of the intersection of their boxes.  About
 * one edge per cell, so the work is linear in the number of edges for
 * boundaries whose edges are about as long as their neighbours. */
aq_status aq_discretise_check_crossings(const aq_model *m, const aq_boundary *b, aq_diag *d) {
  int32_t n = b->nedges, ncurved = 0;
  for (int32_t s = 0; s < b->nsegs; s++) ncurved += b->seg_curved[s] != 0;
  if (ncurved == 0) return AQ_OK; /* straight edges were checked by the model validator */
  ebox *bx = malloc(sizeof *bx * ((size_t)n + 1));
  if (!bx) return AQ_ERR_NOMEM;
  double X0 = INFINITY, X1 = -INFINITY, Y0 = INFINITY, Y1 = -INFINITY;
  for (int32_t e = 0; e < n; e++) {
    const double *p = b->xy + 2 * b->edge[2 * e], *q = b->xy + 2 * b->edge[2 * e + 1];
    bx[e].x0 = p[0] < q[0] ? p[0] : q[0];
    bx[e].x1 = p[0] < q[0] ? q[0] : p[0];
    bx[e].y0 = p[1] < q[1] ? p[1] : q[1];
    bx[e].y1 = p[1] < q[1] ? q[1] : p[1];
    bx[e].e = e;
    if (b->seg_curved[b->edge_seg[e]]) {
      if (bx[e].x0 < X0) X0 = bx[e].x0;
      if (bx[e].x1 > X1) X1 = bx[e].x1;
      if (bx[e].y0 < Y0) Y0 = bx[e].y0;
      if (bx[e].y1 > Y1) Y1 = bx[e].y1;
    }
  }
  /* candidates: edges whose box reaches the curved edges' box */
  int32_t nc = 0;
  double ext = 0.0;
  for (int32_t e = 0; e < n; e++) {
    if (bx[e].x1 < X0 || bx[e].x0 > X1 || bx[e].y1 < Y0 || bx[e].y0 > Y1) continue;
    bx[nc++] = bx[e];
    ext += fmax(bx[e].x1 - bx[e].x0, bx[e].y1 - bx[e].y0);
  }
  double W = X1 - X0, H = Y1 - Y0;
  double cs = fmax(ext / (double)nc, sqrt(W * H / (double)nc));
  if (!(cs > 0.0)) cs = fmax(W, H) > 0.0 ? fmax(W, H) / (double)nc : 1.0;
  double fx = W / cs + 1.0, fy = H / cs + 1.0;
  double cap = 4.0 * (double)nc + 16.0;
  if (fx * fy > cap) { double r = sqrt(fx * fy / cap); fx /= r; fy /= r; }
  int32_t nx = fx < 1.0 ? 1 : (int32_t)fx, ny = fy < 1.0 ? 1 : (int32_t)fy;
  double csx = W > 0.0 ? W / nx : 1.0, csy = H > 0.0 ? H / ny : 1.0;
  size_t ncell = (size_t)nx * (size_t)ny;
  int64_t *cstart = calloc(ncell + 1, sizeof(int64_t));
  if (!cstart) { free(bx); return AQ_ERR_NOMEM; }
  for (int32_t i = 0; i < nc; i++) {
    int32_t ix0 = cell_of(bx[i].x0, X0, csx, nx), ix1 = cell_of(bx[i].x1, X0, csx, nx);
    int32_t iy0 = cell_of(bx[i].y0, Y0, csy, ny), iy1 = cell_of(bx[i].y1, Y0, csy, ny);
    for (int32_t iy = iy0; iy <= iy1; iy++)
      for (int32_t ix = ix0; ix <= ix1; ix++) cstart[(size_t)iy * (size_t)nx + (size_t)ix + 1]++;
  }
  for (size_t c = 0; c < ncell; c++) cstart[c + 1] += cstart[c];
  int32_t *cl = malloc(sizeof(int32_t) * ((size_t)cstart[ncell] + 1));
  int64_t *fill = malloc(sizeof(int64_t) * (ncell + 1));
  if (!cl || !fill) { free(bx); free(cstart); free(cl); free(fill); return AQ_ERR_NOMEM; }
  memcpy(fill, cstart, sizeof(int64_t) * ncell);
  for (int32_t i = 0; i < nc; i++) {
    int32_t ix0 = cell_of(bx[i].x0, X0, csx, nx), ix1 = cell_of(bx[i].x1, X0, csx, nx);
    int32_t iy0 = cell_of(bx[i].y0, Y0, csy, ny), iy1 = cell_of(bx[i].y1, Y0, csy, ny);
    for (int32_t iy = iy0; iy <= iy1; iy++)
      for (int32_t ix = ix0; ix <= ix1; ix++) cl[fill[(size_t)iy * (size_t)nx + (size_t)ix]++] = i;
  }
  free(fill);
  int32_t hit_seg = -1;
  for (size_t c = 0; c < ncell && hit_seg < 0; c++) {
    int32_t cx = (int32_t)(c % (size_t)nx), cy = (int32_t)(c / (size_t)nx);
    for (int64_t p = cstart[c]; p < cstart[c + 1] && hit_seg < 0; p++) {
      const ebox *A = &bx[cl[p]];
      int ca = b->seg_curved[b->edge_seg[A->e]] != 0;
      for (int64_t q = p + 1; q < cstart[c + 1]; q++) {
        const ebox *B = &bx[cl[q]];
        int cb = b->seg_curved[b->edge_seg[B->e]] != 0;
        if (!ca && !cb) continue;
        if (B->x0 > A->x1 || B->x1 < A->x0 || B->y0 > A->y1 || B->y1 < A->y0) continue;
        /* test the pair only in the cell of its boxes' common low corner */
        if (cell_of(fmax(A->x0, B->x0), X0, csx, nx) != cx ||
            cell_of(fmax(A->y0, B->y0), Y0, csy, ny) != cy)
          continue;
        if (pair_meets(b, A->e, B->e)) {
          hit_seg = ca ? b->edge_seg[A->e] : b->edge_seg[B->e];
          break;
        }
      }
    }
  }
  free(bx);
  free(cstart);
  free(cl);
  if (hit_seg >= 0)
    return aq_diag_set(d, AQ_ERR_GEOMETRY, m->path, m->curve_line[b->seg_curve[hit_seg]],
                       "curve crosses another boundary edge once discretised "
                       "(it bulges over a nearby edge; add points to the curve)");
  return AQ_OK;
}
