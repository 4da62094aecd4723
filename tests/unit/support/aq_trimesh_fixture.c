/* aq_trimesh_fixture.c -- synthetic triangle meshes and boundaries for
 * the quad-conversion tests (see aq_trimesh_fixture.h). */
#include "aq_trimesh_fixture.h"

#include "aq_boundary_internal.h" /* aq_bgeom: straight segments for aq_boundary_eval */

#include <math.h>
#include <stdlib.h>

#include "aq_boundary.h"
#include <string.h>

aq_trifix_opts aq_trifix_opts_default(void) {
  aq_trifix_opts o;
  memset(&o, 0, sizeof o);
  o.kind = AQ_TRIFIX_EQUI;
  o.nx = 10;
  o.ny = 10;
  o.w = 10.0;
  o.h = 10.0 * 0.8660254037844386;
  o.jitter = 0.1;
  o.seed = 1;
  return o;
}

static uint32_t rnd_next(uint32_t *s) {
  *s ^= *s << 13;
  *s ^= *s >> 17;
  *s ^= *s << 5;
  return *s;
}
static double rnd01(uint32_t *s) { return (rnd_next(s) & 0xffffff) / 16777216.0; }

void aq_trifix_boundary_free(aq_boundary *b) {
  /* every field is allocated the way aq_boundary_build allocates it (the
   * geometry with no splines), so the library's destructor frees it */
  aq_boundary_destroy(b);
}

typedef struct fx_work {
  int32_t nn, nt, capn, capt;
  double *x, *y, *x0, *y0;
  int8_t *onb;   /* node on the outer boundary or a cut line */
  int32_t *tri;  /* 3 per triangle */
  int32_t *tdom;
} fx_work;

static int is_cut(const int *c, int n, double xi) {
  for (int k = 0; k < n; k++)
    if (fabs(xi - c[k]) < 1e-9) return 1;
  return 0;
}

/* zipper two node runs (lower a[0..na), upper b[0..nb)) into triangles */
static void zipper(fx_work *w, const int32_t *a, int na, const int32_t *b, int nb,
                   int32_t dom, uint32_t *seed) {
  int i = 0, k = 0;
  while (i < na - 1 || k < nb - 1) {
    int adv_a;
    if (i == na - 1) adv_a = 0;
    else if (k == nb - 1) adv_a = 1;
    else {
      double da = hypot(w->x[a[i + 1]] - w->x[b[k]], w->y[a[i + 1]] - w->y[b[k]]);
      double db = hypot(w->x[a[i]] - w->x[b[k + 1]], w->y[a[i]] - w->y[b[k + 1]]);
      if (fabs(da - db) < 1e-9 * (da + db)) adv_a = (int)(rnd_next(seed) & 1);
      else adv_a = da < db;
    }
    int32_t *t = w->tri + 3 * w->nt;
    if (adv_a) {
      t[0] = a[i];
      t[1] = a[i + 1];
      t[2] = b[k];
      i++;
    } else {
      t[0] = a[i];
      t[1] = b[k + 1];
      t[2] = b[k];
      k++;
    }
    w->tdom[w->nt++] = dom;
  }
}

static double orient(const fx_work *w, const int32_t *t) {
  return (w->x[t[1]] - w->x[t[0]]) * (w->y[t[2]] - w->y[t[0]]) -
         (w->y[t[1]] - w->y[t[0]]) * (w->x[t[2]] - w->x[t[0]]);
}

/* Build the hand-filled boundary from the mesh's boundary edges. */
static aq_status build_boundary(const aq_trifix_opts *o, aq_mesh2d *m, int32_t nb,
                                const int32_t *nbr, aq_boundary **out);

aq_status aq_trifix_build(const aq_trifix_opts *o, aq_mesh2d **mout, aq_boundary **bout) {
  *mout = NULL;
  *bout = NULL;
  if (o->nx < 1 || o->ny < 1 || o->ncx > 8 || o->ncy > 8) return AQ_ERR_ARG;
  int nx = o->nx, ny = o->ny;
  double dx = o->w / nx, dy = o->h / ny;
  uint32_t seed = o->seed ? o->seed : 1u;
  fx_work w;
  memset(&w, 0, sizeof w);
  w.capn = (ny + 1) * (nx + 4 + o->ncx) + nx + 16;
  w.capt = 2 * (w.capn + 8);
  w.x = malloc(sizeof(double) * (size_t)w.capn);
  w.y = malloc(sizeof(double) * (size_t)w.capn);
  w.x0 = malloc(sizeof(double) * (size_t)w.capn);
  w.y0 = malloc(sizeof(double) * (size_t)w.capn);
  w.onb = calloc((size_t)w.capn, 1);
  w.tri = malloc(sizeof(int32_t) * 3 * (size_t)w.capt);
  w.tdom = malloc(sizeof(int32_t) * (size_t)w.capt);
  int32_t *rstart = malloc(sizeof(int32_t) * (size_t)(ny + 2));
  if (!w.x || !w.y || !w.x0 || !w.y0 || !w.onb || !w.tri || !w.tdom || !rstart) return AQ_ERR_NOMEM;
  /* rows of nodes (x in lattice units) */
  for (int j = 0; j <= ny; j++) {
    rstart[j] = w.nn;
    int odd = o->kind == AQ_TRIFIX_EQUI && (j % 2 == 1);
    int ycut = j == 0 || j == ny || is_cut(o->cy, o->ncy, j);
    double xs[4096 + 16];
    int n = 0;
    xs[n++] = 0.0;
    if (j == 0 && o->extra_bottom) xs[n++] = 0.5;
    for (int i = 1; i <= nx; i++) {
      if (odd) {
        if (is_cut(o->cx, o->ncx, i - 1) && i - 1 > 0) xs[n++] = i - 1;
        xs[n++] = i - 0.5;
      } else {
        xs[n++] = i;
      }
    }
    if (odd) xs[n++] = nx;
    for (int i = 0; i < n; i++) {
      int32_t v = w.nn++;
      w.x[v] = xs[i] * dx;
      w.y[v] = j * dy;
      w.onb[v] = (int8_t)(ycut || xs[i] == 0.0 || xs[i] == nx || is_cut(o->cx, o->ncx, xs[i]));
    }
    if (w.nn + nx + 8 > w.capn) return AQ_ERR_ARG;
  }
  rstart[ny + 1] = w.nn;
  /* strips, band by band */
  int bands[10], nbands = 0;
  bands[nbands++] = 0;
  for (int k = 0; k < o->ncx; k++) bands[nbands++] = o->cx[k];
  bands[nbands++] = nx;
  for (int j = 0; j < ny; j++) {
    int iy = 0;
    for (int k = 0; k < o->ncy; k++)
      if (o->cy[k] <= j) iy++;
    for (int bi = 0; bi + 1 < nbands; bi++) {
      double xl = bands[bi] * dx - 1e-9, xr = bands[bi + 1] * dx + 1e-9;
      int32_t a[8192], b[8192];
      int na = 0, nbb = 0;
      for (int32_t v = rstart[j]; v < rstart[j + 1]; v++)
        if (w.x[v] >= xl && w.x[v] <= xr) a[na++] = v;
      for (int32_t v = rstart[j + 1]; v < rstart[j + 2]; v++)
        if (w.x[v] >= xl && w.x[v] <= xr) b[nbb++] = v;
      zipper(&w, a, na, b, nbb, iy * (o->ncx + 1) + bi, &seed);
    }
  }
  free(rstart);
  /* grading, then jitter of interior nodes (undone where it would fold) */
  for (int32_t v = 0; v < w.nn; v++) {
    if (o->grade != 0.0) w.x[v] = o->w * (exp(o->grade * w.x[v] / o->w) - 1.0) / (exp(o->grade) - 1.0);
    w.x0[v] = w.x[v];
    w.y0[v] = w.y[v];
    if (!w.onb[v] && o->jitter > 0) {
      w.x[v] += (2.0 * rnd01(&seed) - 1.0) * o->jitter * dx;
      w.y[v] += (2.0 * rnd01(&seed) - 1.0) * o->jitter * dy;
    }
  }
  for (int changed = 1; changed;) {
    changed = 0;
    for (int32_t t = 0; t < w.nt; t++) {
      int32_t *c = w.tri + 3 * t;
      if (orient(&w, c) > 1e-12 * dx * dy) continue;
      for (int k = 0; k < 3; k++) {
        w.x[c[k]] = w.x0[c[k]];
        w.y[c[k]] = w.y0[c[k]];
      }
      changed = 1;
    }
  }
  /* renumber: boundary nodes first */
  int32_t *perm = malloc(sizeof(int32_t) * (size_t)w.nn);
  int32_t nb = 0, k2 = 0;
  for (int32_t v = 0; v < w.nn; v++)
    if (w.onb[v]) nb++;
  for (int32_t v = 0; v < w.nn; v++) perm[v] = w.onb[v] ? k2++ : -1;
  for (int32_t v = 0; v < w.nn; v++)
    if (!w.onb[v]) perm[v] = k2++;
  int ndom = (o->ncx + 1) * (o->ncy + 1);
  aq_mesh2d *m = aq_mesh2d_new(ndom, w.nn, w.nt);
  if (!m || !perm) return AQ_ERR_NOMEM;
  m->nnodes = w.nn;
  m->nbnodes = nb;
  for (int32_t v = 0; v < w.nn; v++) {
    int32_t p = perm[v];
    m->xy[2 * p] = w.x[v];
    m->xy[2 * p + 1] = w.y[v];
    m->spacing[p] = dx;
    m->node_kind[p] = w.onb[v] ? AQ_NODE_LINE : AQ_NODE_INTERIOR;
    m->node_seg[p] = -1;
    m->node_u[p] = 0.0;
  }
  m->nelems = w.nt;
  for (int32_t t = 0; t < w.nt; t++) {
    for (int k = 0; k < 3; k++) m->conn[4 * t + k] = perm[w.tri[3 * t + k]];
    m->conn[4 * t + 3] = -1;
    m->elem_domain[t] = w.tdom[t];
  }
  free(perm);
  free(w.x);
  free(w.y);
  free(w.x0);
  free(w.y0);
  free(w.onb);
  free(w.tri);
  free(w.tdom);
  /* triangle adjacency by brute force through node -> triangle lists */
  int32_t *nbr = malloc(sizeof(int32_t) * 3 * (size_t)m->nelems);
  int32_t *st = calloc((size_t)m->nnodes + 1, sizeof *st), *cnt = calloc((size_t)m->nnodes, sizeof *cnt);
  int32_t *li = malloc(sizeof(int32_t) * 3 * (size_t)m->nelems);
  if (!nbr || !st || !cnt || !li) return AQ_ERR_NOMEM;
  for (int32_t t = 0; t < m->nelems; t++)
    for (int k = 0; k < 3; k++) st[m->conn[4 * t + k] + 1]++;
  for (int32_t v = 0; v < m->nnodes; v++) st[v + 1] += st[v];
  for (int32_t t = 0; t < m->nelems; t++)
    for (int k = 0; k < 3; k++) {
      int32_t v = m->conn[4 * t + k];
      li[st[v] + cnt[v]++] = t;
    }
  for (int32_t t = 0; t < m->nelems; t++)
    for (int k = 0; k < 3; k++) {
      int32_t a = m->conn[4 * t + k], b = m->conn[4 * t + (k + 1) % 3], f = -1;
      for (int32_t i = st[b]; i < st[b + 1]; i++) {
        int32_t s = li[i];
        for (int l = 0; l < 3; l++)
          if (m->conn[4 * s + l] == b && m->conn[4 * s + (l + 1) % 3] == a) f = s;
      }
      nbr[3 * t + k] = f;
    }
  free(st);
  free(cnt);
  free(li);
  aq_status s = build_boundary(o, m, nb, nbr, bout);
  free(nbr);
  if (s != AQ_OK) {
    aq_mesh2d_destroy(m);
    return s;
  }
  *mout = m;
  return AQ_OK;
}

static aq_status build_boundary(const aq_trifix_opts *o, aq_mesh2d *m, int32_t nb,
                                const int32_t *nbr, aq_boundary **out) {
  aq_boundary *b = calloc(1, sizeof *b);
  if (!b) return AQ_ERR_NOMEM;
  b->ndomains = m->ndomains;
  b->nnodes = nb;
  /* edges: each boundary edge once, taken from the side with the lower domain */
  int32_t cap = 4 * nb + 8, ne = 0;
  b->edge = malloc(sizeof(int32_t) * 2 * (size_t)cap);
  b->edge_left = malloc(sizeof(int32_t) * (size_t)cap);
  b->edge_right = malloc(sizeof(int32_t) * (size_t)cap);
  b->edge_seg = malloc(sizeof(int32_t) * (size_t)cap);
  for (int32_t t = 0; t < m->nelems; t++)
    for (int k = 0; k < 3; k++) {
      int32_t n = nbr[3 * t + k];
      if (n >= 0 && m->elem_domain[n] <= m->elem_domain[t]) continue;
      if (ne >= cap) return AQ_ERR_ARG;
      b->edge[2 * ne] = m->conn[4 * t + k];
      b->edge[2 * ne + 1] = m->conn[4 * t + (k + 1) % 3];
      b->edge_left[ne] = m->elem_domain[t];
      b->edge_right[ne] = n >= 0 ? m->elem_domain[n] : -1;
      b->edge_seg[ne] = -1;
      ne++;
    }
  b->nedges = ne;
  /* node -> edges */
  int32_t *deg = calloc((size_t)nb, sizeof *deg), *inc = malloc(sizeof(int32_t) * 4 * (size_t)nb);
  for (int32_t e = 0; e < ne; e++)
    for (int k = 0; k < 2; k++) {
      int32_t v = b->edge[2 * e + k];
      if (deg[v] < 4) inc[4 * v + deg[v]] = e;
      deg[v]++;
    }
  b->xy = malloc(sizeof(double) * 2 * (size_t)nb);
  b->spacing = malloc(sizeof(double) * (size_t)nb);
  b->kind = malloc((size_t)nb);
  b->seg = malloc(sizeof(int32_t) * (size_t)nb);
  b->u = malloc(sizeof(double) * (size_t)nb);
  b->model_point = malloc(sizeof(int32_t) * (size_t)nb);
  int32_t nfixed = 0;
  for (int32_t v = 0; v < nb; v++) {
    b->xy[2 * v] = m->xy[2 * v];
    b->xy[2 * v + 1] = m->xy[2 * v + 1];
    b->spacing[v] = m->spacing[v];
    int fixed = deg[v] != 2;
    if (!fixed) {
      const int32_t *e0 = b->edge + 2 * inc[4 * v], *e1 = b->edge + 2 * inc[4 * v + 1];
      int32_t p = e0[0] == v ? e0[1] : e0[0], q = e1[0] == v ? e1[1] : e1[0];
      double cr = (m->xy[2 * p] - m->xy[2 * v]) * (m->xy[2 * q + 1] - m->xy[2 * v + 1]) -
                  (m->xy[2 * p + 1] - m->xy[2 * v + 1]) * (m->xy[2 * q] - m->xy[2 * v]);
      double l = hypot(m->xy[2 * p] - m->xy[2 * q], m->xy[2 * p + 1] - m->xy[2 * q + 1]);
      if (fabs(cr) > 1e-9 * l * l) fixed = 1;
    }
    b->kind[v] = fixed ? AQ_NODE_FIXED : AQ_NODE_LINE;
    b->model_point[v] = fixed ? nfixed++ : -1;
    b->seg[v] = -1;
    b->u[v] = 0.0;
  }
  /* segments: chains of edges between fixed nodes */
  uint8_t *used = calloc((size_t)ne, 1);
  b->seg_node_start = malloc(sizeof(int32_t) * (size_t)(ne + 2));
  b->seg_nodes = malloc(sizeof(int32_t) * (size_t)(2 * ne + 2));
  b->seg_curved = calloc((size_t)ne + 1, 1);
  b->seg_curve = malloc(sizeof(int32_t) * (size_t)(ne + 1));
  b->seg_p0 = malloc(sizeof(int32_t) * (size_t)(ne + 1));
  b->seg_p1 = malloc(sizeof(int32_t) * (size_t)(ne + 1));
  b->seg_left = malloc(sizeof(int32_t) * (size_t)(ne + 1));
  b->seg_right = malloc(sizeof(int32_t) * (size_t)(ne + 1));
  b->seg_parity_points = calloc((size_t)ne + 1, sizeof(int32_t));
  int32_t ns = 0, nsn = 0;
  b->seg_node_start[0] = 0;
  for (int32_t v0 = 0; v0 < nb; v0++) {
    if (b->kind[v0] != AQ_NODE_FIXED) continue;
    for (int k = 0; k < deg[v0] && k < 4; k++) {
      int32_t e = inc[4 * v0 + k];
      if (used[e]) continue;
      int32_t s = ns++, v = v0, first = nsn;
      b->seg_nodes[nsn++] = v0;
      b->seg_curve[s] = -1;
      b->seg_p0[s] = b->model_point[v0];
      int fwd = b->edge[2 * e] == v0;
      b->seg_left[s] = fwd ? b->edge_left[e] : b->edge_right[e];
      b->seg_right[s] = fwd ? b->edge_right[e] : b->edge_left[e];
      if (b->seg_left[s] < 0) { /* keep a domain on the left */
        b->seg_left[s] = b->seg_right[s];
        b->seg_right[s] = -1;
      }
      for (;;) {
        used[e] = 1;
        b->edge_seg[e] = s;
        v = b->edge[2 * e] == v ? b->edge[2 * e + 1] : b->edge[2 * e];
        b->seg_nodes[nsn++] = v;
        if (b->kind[v] == AQ_NODE_FIXED) break;
        int32_t e2 = inc[4 * v] == e ? inc[4 * v + 1] : inc[4 * v];
        e = e2;
      }
      b->seg_p1[s] = b->model_point[v];
      b->seg_node_start[ns] = nsn;
      /* parameters: fraction of the straight distance */
      int32_t p = b->seg_nodes[first], q = b->seg_nodes[nsn - 1];
      double L = hypot(b->xy[2 * q] - b->xy[2 * p], b->xy[2 * q + 1] - b->xy[2 * p + 1]);
      for (int32_t i = first + 1; i < nsn - 1; i++) {
        int32_t u = b->seg_nodes[i];
        b->seg[u] = s;
        b->u[u] = hypot(b->xy[2 * u] - b->xy[2 * p], b->xy[2 * u + 1] - b->xy[2 * p + 1]) / L;
      }
    }
  }
  b->nsegs = ns;
  /* segment geometry in the boundary stage's layout: two points per
   * straight segment, u in [0, 1] (what aq_boundary_eval reads) */
  aq_bgeom *g = calloc(1, sizeof *g);
  if (!g) return AQ_ERR_NOMEM;
  g->nsegs = ns;
  g->pt_start = malloc(sizeof(int32_t) * (size_t)(ns + 1));
  g->pt_u = malloc(sizeof(double) * 2 * (size_t)(ns + 1));
  g->pt_s = malloc(sizeof(double) * 2 * (size_t)(ns + 1));
  g->pt_h = malloc(sizeof(double) * 2 * (size_t)(ns + 1));
  g->pt_xy = malloc(sizeof(double) * 4 * (size_t)(ns + 1));
  b->geom = g;
  if (!g->pt_start || !g->pt_u || !g->pt_s || !g->pt_h || !g->pt_xy) return AQ_ERR_NOMEM;
  for (int32_t s = 0; s <= ns; s++) g->pt_start[s] = 2 * s;
  for (int32_t s = 0; s < ns; s++) {
    int32_t p = b->seg_nodes[b->seg_node_start[s]], q = b->seg_nodes[b->seg_node_start[s + 1] - 1];
    g->pt_u[2 * s] = 0.0;
    g->pt_u[2 * s + 1] = 1.0;
    g->pt_s[2 * s] = 0.0;
    g->pt_s[2 * s + 1] = hypot(b->xy[2 * q] - b->xy[2 * p], b->xy[2 * q + 1] - b->xy[2 * p + 1]);
    g->pt_h[2 * s] = b->spacing[p];
    g->pt_h[2 * s + 1] = b->spacing[q];
    g->pt_xy[4 * s] = b->xy[2 * p];
    g->pt_xy[4 * s + 1] = b->xy[2 * p + 1];
    g->pt_xy[4 * s + 2] = b->xy[2 * q];
    g->pt_xy[4 * s + 3] = b->xy[2 * q + 1];
  }
  free(used);
  free(deg);
  free(inc);
  for (int32_t v = 0; v < nb; v++) {
    m->node_kind[v] = b->kind[v];
    m->node_seg[v] = b->seg[v];
    m->node_u[v] = b->u[v];
  }
  /* loops: each domain's boundary edges, domain on the left */
  int nd = m->ndomains;
  int32_t *next = malloc(sizeof(int32_t) * (size_t)nb * (size_t)nd);
  for (int64_t i = 0; i < (int64_t)nb * nd; i++) next[i] = -1;
  for (int32_t e = 0; e < ne; e++) {
    int32_t a = b->edge[2 * e], c = b->edge[2 * e + 1];
    next[(int64_t)b->edge_left[e] * nb + a] = c;
    if (b->edge_right[e] >= 0) next[(int64_t)b->edge_right[e] * nb + c] = a;
  }
  b->domain_loop_start = malloc(sizeof(int32_t) * (size_t)(nd + 1));
  b->loop_start = malloc(sizeof(int32_t) * (size_t)(nd * 4 + 2));
  b->loop_nodes = malloc(sizeof(int32_t) * (size_t)(2 * ne + 2));
  b->loop_kind = calloc((size_t)nd * 4 + 1, 1);
  b->loop_parity_points = calloc((size_t)nd * 4 + 1, sizeof(int32_t));
  int32_t nl = 0, nln = 0;
  b->loop_start[0] = 0;
  for (int d = 0; d < nd; d++) {
    b->domain_loop_start[d] = nl;
    for (int32_t v0 = 0; v0 < nb; v0++) {
      if (next[(int64_t)d * nb + v0] < 0) continue;
      int32_t v = v0;
      int outer = 0, inner = 0;
      while (next[(int64_t)d * nb + v] >= 0) {
        int32_t w2 = next[(int64_t)d * nb + v];
        next[(int64_t)d * nb + v] = -1;
        b->loop_nodes[nln++] = v;
        int32_t e = -1;
        for (int32_t k = 0; k < ne && e < 0; k++)
          if ((b->edge[2 * k] == v && b->edge[2 * k + 1] == w2) ||
              (b->edge[2 * k] == w2 && b->edge[2 * k + 1] == v))
            e = k;
        if (e >= 0 && b->edge_right[e] < 0) outer = 1;
        else inner = 1;
        v = w2;
      }
      b->loop_kind[nl] = (int8_t)(outer && inner ? AQ_LOOP_COMMON3 : outer ? AQ_LOOP_COMMON1 : AQ_LOOP_SPECIAL);
      b->loop_start[++nl] = nln;
    }
  }
  b->domain_loop_start[nd] = nl;
  b->nloops = nl;
  free(next);
  (void)o;
  *out = b;
  return AQ_OK;
}
