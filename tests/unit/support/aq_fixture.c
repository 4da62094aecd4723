/* aq_fixture.c -- hand-built aq_boundary fixtures (see aq_fixture.h). */
#include "aq_fixture.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"

#define FX_PI 3.14159265358979323846

/* A side of a polygon between two corners (an undirected segment). */
typedef struct fx_seg {
  int32_t c0, c1;      /* corners, in the direction of first use      */
  int32_t left, right; /* domain left of c0->c1, right (-1)            */
  int32_t nint;        /* interior nodes                               */
  int32_t first;       /* node index of the first interior node        */
} fx_seg;

void aq_fixture_free(aq_boundary *b) {
  /* every field is allocated the way aq_boundary_build allocates it (the
   * geometry with no splines), so the library's destructor frees it */
  aq_boundary_destroy(b);
}

static double spacing_at(aq_fixture_spacing_fn fn, void *ctx, double h, double x, double y) {
  return fn ? fn(x, y, ctx) : h;
}

/* Fractions in (0, 1) of the interior nodes of segment p->q: equal steps of
 * the integral of 1/h along it.  Returns the count, fills t (may be NULL). */
static int32_t cut_segment(const double *p, const double *q, double h, aq_fixture_spacing_fn fn,
                           void *ctx, double *t, int32_t force) {
  enum { NS = 512 };
  double cum[NS + 1];
  double len = hypot(q[0] - p[0], q[1] - p[1]);
  cum[0] = 0;
  for (int i = 1; i <= NS; i++) {
    double s0 = (i - 1.0) / NS, s1 = (double)i / NS;
    double h0 = spacing_at(fn, ctx, h, p[0] + s0 * (q[0] - p[0]), p[1] + s0 * (q[1] - p[1]));
    double h1 = spacing_at(fn, ctx, h, p[0] + s1 * (q[0] - p[0]), p[1] + s1 * (q[1] - p[1]));
    cum[i] = cum[i - 1] + 0.5 * (1 / h0 + 1 / h1) * len / NS;
  }
  int32_t n = (int32_t)floor(cum[NS] + 0.5);
  if (n < 1) n = 1;
  if (force > 0) n = force + 1;
  if (t) {
    int j = 0;
    for (int32_t k = 1; k < n; k++) {
      double target = cum[NS] * k / n;
      while (j < NS && cum[j + 1] < target) j++;
      double f = (target - cum[j]) / (cum[j + 1] - cum[j]);
      t[k - 1] = (j + f) / NS;
    }
  }
  return n - 1;
}

static int32_t find_corner(const double *cxy, int32_t nc, const double *p) {
  for (int32_t i = 0; i < nc; i++)
    if (cxy[2 * i] == p[0] && cxy[2 * i + 1] == p[1]) return i;
  return -1;
}

aq_status aq_fixture_polygons(const aq_fixture_poly *polys, int32_t npolys, int32_t ndomains,
                              double h, aq_fixture_spacing_fn fn, void *ctx,
                              aq_boundary **out) {
  *out = NULL;
  int32_t ntot = 0;
  for (int32_t k = 0; k < npolys; k++) ntot += polys[k].n;
  double *cxy = malloc(sizeof(double) * 2 * (size_t)ntot);
  int32_t *pc = malloc(sizeof(int32_t) * (size_t)ntot); /* polygon side -> corner */
  int32_t *ps = malloc(sizeof(int32_t) * (size_t)ntot); /* side -> segment (+1, sign = dir) */
  fx_seg *sg = malloc(sizeof(fx_seg) * (size_t)ntot);
  aq_boundary *b = calloc(1, sizeof *b);
  aq_status st = AQ_ERR_NOMEM;
  double *tt = NULL;
  if (!cxy || !pc || !ps || !sg || !b) goto fail;
  int32_t nc = 0, ns = 0;
  for (int32_t k = 0, o = 0; k < npolys; o += polys[k].n, k++) {
    for (int32_t i = 0; i < polys[k].n; i++) {
      const double *p = polys[k].xy + 2 * i;
      int32_t c = find_corner(cxy, nc, p);
      if (c < 0) {
        c = nc++;
        cxy[2 * c] = p[0];
        cxy[2 * c + 1] = p[1];
      }
      pc[o + i] = c;
    }
  }
  st = AQ_ERR_ARG;
  for (int32_t k = 0, o = 0; k < npolys; o += polys[k].n, k++) {
    for (int32_t i = 0; i < polys[k].n; i++) {
      int32_t a = pc[o + i], z = pc[o + (i + 1) % polys[k].n];
      int32_t s = -1;
      if (a == z) goto fail; /* repeated corner */
      for (int32_t j = 0; j < ns; j++)
        if ((sg[j].c0 == a && sg[j].c1 == z) || (sg[j].c0 == z && sg[j].c1 == a)) s = j;
      if (s < 0) {
        s = ns++;
        sg[s].c0 = a;
        sg[s].c1 = z;
        sg[s].left = polys[k].domain;
        sg[s].right = -1;
        ps[o + i] = s + 1;
      } else {
        if (sg[s].c0 == a || sg[s].right >= 0) goto fail;
        sg[s].right = polys[k].domain;
        ps[o + i] = -(s + 1);
      }
    }
  }
  /* pieces per segment; a domain with an odd edge count gets one more
   * piece on its longest outer segment (a cheap parity control) */
  for (int32_t s = 0; s < ns; s++)
    sg[s].nint = cut_segment(cxy + 2 * sg[s].c0, cxy + 2 * sg[s].c1, h, fn, ctx, NULL, 0);
  for (int32_t dm = 0; dm < ndomains; dm++) {
    int32_t cnt = 0, best = -1;
    for (int32_t s = 0; s < ns; s++) {
      if (sg[s].left != dm && sg[s].right != dm) continue;
      cnt += sg[s].nint + 1;
      if (sg[s].right < 0 && (best < 0 || sg[s].nint > sg[best].nint)) best = s;
    }
    if (cnt % 2 == 1 && best >= 0) sg[best].nint++;
  }
  /* nodes: corners, then the interior nodes of every segment */
  int32_t nn = nc;
  for (int32_t s = 0; s < ns; s++) {
    sg[s].first = nn;
    nn += sg[s].nint;
  }
  st = AQ_ERR_NOMEM;
  b->ndomains = ndomains;
  b->nnodes = nn;
  b->xy = malloc(sizeof(double) * 2 * (size_t)nn);
  b->spacing = malloc(sizeof(double) * (size_t)nn);
  b->kind = malloc((size_t)nn);
  b->seg = malloc(sizeof(int32_t) * (size_t)nn);
  b->u = malloc(sizeof(double) * (size_t)nn);
  b->model_point = malloc(sizeof(int32_t) * (size_t)nn);
  int32_t ne = nn - nc + ns; /* every segment: nint + 1 edges */
  b->nedges = ne;
  b->edge = malloc(sizeof(int32_t) * 2 * (size_t)ne);
  b->edge_left = malloc(sizeof(int32_t) * (size_t)ne);
  b->edge_right = malloc(sizeof(int32_t) * (size_t)ne);
  b->edge_seg = malloc(sizeof(int32_t) * (size_t)ne);
  b->nsegs = ns;
  b->seg_curved = calloc((size_t)ns + 1, 1);
  b->seg_curve = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_p0 = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_p1 = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_left = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_right = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_node_start = malloc(sizeof(int32_t) * ((size_t)ns + 1));
  b->seg_nodes = malloc(sizeof(int32_t) * ((size_t)ne + (size_t)ns + 1));
  b->seg_parity_points = calloc((size_t)ns + 1, sizeof(int32_t));
  b->nloops = npolys;
  b->domain_loop_start = calloc((size_t)ndomains + 1, sizeof(int32_t));
  b->loop_start = malloc(sizeof(int32_t) * ((size_t)npolys + 1));
  b->loop_nodes = malloc(sizeof(int32_t) * (size_t)(2 * ne + 1));
  b->loop_kind = malloc((size_t)npolys + 1);
  b->loop_parity_points = calloc((size_t)npolys + 1, sizeof(int32_t));
  tt = malloc(sizeof(double) * ((size_t)nn + 1));
  if (!b->xy || !b->spacing || !b->kind || !b->seg || !b->u || !b->model_point || !b->edge ||
      !b->edge_left || !b->edge_right || !b->edge_seg || !b->seg_curved || !b->seg_curve ||
      !b->seg_p0 || !b->seg_p1 || !b->seg_left || !b->seg_right || !b->seg_node_start ||
      !b->seg_nodes || !b->seg_parity_points || !b->domain_loop_start || !b->loop_start ||
      !b->loop_nodes || !b->loop_kind || !b->loop_parity_points || !tt)
    goto fail;
  for (int32_t c = 0; c < nc; c++) {
    b->xy[2 * c] = cxy[2 * c];
    b->xy[2 * c + 1] = cxy[2 * c + 1];
    b->spacing[c] = spacing_at(fn, ctx, h, cxy[2 * c], cxy[2 * c + 1]);
    b->kind[c] = AQ_NODE_FIXED;
    b->seg[c] = -1;
    b->u[c] = 0;
    b->model_point[c] = c;
  }
  int32_t e = 0, sn = 0;
  for (int32_t s = 0; s < ns; s++) {
    const double *p = cxy + 2 * sg[s].c0, *q = cxy + 2 * sg[s].c1;
    double len = hypot(q[0] - p[0], q[1] - p[1]);
    cut_segment(p, q, h, fn, ctx, tt, sg[s].nint);
    for (int32_t k = 0; k < sg[s].nint; k++) {
      int32_t v = sg[s].first + k;
      double x = p[0] + tt[k] * (q[0] - p[0]), y = p[1] + tt[k] * (q[1] - p[1]);
      b->xy[2 * v] = x;
      b->xy[2 * v + 1] = y;
      b->spacing[v] = spacing_at(fn, ctx, h, x, y);
      b->kind[v] = AQ_NODE_LINE;
      b->seg[v] = s;
      b->u[v] = tt[k] * len;
      b->model_point[v] = -1;
    }
    b->seg_curve[s] = -1;
    b->seg_p0[s] = sg[s].c0;
    b->seg_p1[s] = sg[s].c1;
    b->seg_left[s] = sg[s].left;
    b->seg_right[s] = sg[s].right;
    b->seg_node_start[s] = sn;
    b->seg_nodes[sn++] = sg[s].c0;
    for (int32_t k = 0; k < sg[s].nint; k++) b->seg_nodes[sn++] = sg[s].first + k;
    b->seg_nodes[sn++] = sg[s].c1;
    for (int32_t k = 0; k <= sg[s].nint; k++) {
      int32_t a = k == 0 ? sg[s].c0 : sg[s].first + k - 1;
      int32_t z = k == sg[s].nint ? sg[s].c1 : sg[s].first + k;
      b->edge[2 * e] = a;
      b->edge[2 * e + 1] = z;
      b->edge_left[e] = sg[s].left;
      b->edge_right[e] = sg[s].right;
      b->edge_seg[e] = s;
      e++;
    }
  }
  b->seg_node_start[ns] = sn;
  /* loops */
  int32_t ln = 0;
  for (int32_t k = 0, o = 0; k < npolys; o += polys[k].n, k++) {
    if (polys[k].domain < 0 || polys[k].domain >= ndomains ||
        (k > 0 && polys[k].domain < polys[k - 1].domain)) {
      st = AQ_ERR_ARG;
      goto fail;
    }
    b->domain_loop_start[polys[k].domain + 1] = k + 1;
    b->loop_start[k] = ln;
    int any_shared = 0, any_outer = 0;
    for (int32_t i = 0; i < polys[k].n; i++) {
      int32_t sid = ps[o + i] > 0 ? ps[o + i] - 1 : -ps[o + i] - 1;
      const fx_seg *g = sg + sid;
      if (g->right >= 0) any_shared = 1;
      else any_outer = 1;
      if (ps[o + i] > 0) {
        b->loop_nodes[ln++] = g->c0;
        for (int32_t j = 0; j < g->nint; j++) b->loop_nodes[ln++] = g->first + j;
      } else {
        b->loop_nodes[ln++] = g->c1;
        for (int32_t j = g->nint - 1; j >= 0; j--) b->loop_nodes[ln++] = g->first + j;
      }
    }
    b->loop_kind[k] = (int8_t)(any_shared && any_outer ? AQ_LOOP_COMMON3
                               : any_shared              ? AQ_LOOP_COMMON2
                                                         : AQ_LOOP_COMMON1);
  }
  b->loop_start[npolys] = ln;
  for (int32_t dm = 0; dm < ndomains; dm++)
    if (b->domain_loop_start[dm + 1] < b->domain_loop_start[dm])
      b->domain_loop_start[dm + 1] = b->domain_loop_start[dm];
  free(cxy);
  free(pc);
  free(ps);
  free(sg);
  free(tt);
  *out = b;
  return AQ_OK;
fail:
  free(cxy);
  free(pc);
  free(ps);
  free(sg);
  free(tt);
  aq_fixture_free(b);
  return st;
}

aq_status aq_fixture_add_well(aq_boundary *b, double x, double y, double h, int32_t dom) {
  int32_t n = b->nwells + 1;
  double *wxy = realloc(b->well_xy, sizeof(double) * 2 * (size_t)n);
  if (!wxy) return AQ_ERR_NOMEM;
  b->well_xy = wxy;
  double *ws = realloc(b->well_spacing, sizeof(double) * (size_t)n);
  if (!ws) return AQ_ERR_NOMEM;
  b->well_spacing = ws;
  int32_t *wd = realloc(b->well_domain, sizeof(int32_t) * (size_t)n);
  if (!wd) return AQ_ERR_NOMEM;
  b->well_domain = wd;
  wxy[2 * (n - 1)] = x;
  wxy[2 * (n - 1) + 1] = y;
  ws[n - 1] = h;
  wd[n - 1] = dom;
  b->nwells = n;
  return AQ_OK;
}

static aq_boundary *one(const aq_fixture_poly *p, int32_t np, int32_t nd, double h) {
  aq_boundary *b = NULL;
  if (aq_fixture_polygons(p, np, nd, h, NULL, NULL, &b) != AQ_OK) return NULL;
  return b;
}

aq_boundary *aq_fixture_square(double x0, double y0, double side, double h) {
  double xy[8] = {x0, y0, x0 + side, y0, x0 + side, y0 + side, x0, y0 + side};
  aq_fixture_poly p = {0, 4, xy};
  return one(&p, 1, 1, h);
}

aq_boundary *aq_fixture_two_squares(double h) {
  static const double a[8] = {0, 0, 1, 0, 1, 1, 0, 1};
  static const double c[8] = {1, 0, 2, 0, 2, 1, 1, 1};
  aq_fixture_poly p[2] = {{0, 4, a}, {1, 4, c}};
  return one(p, 2, 2, h);
}

aq_boundary *aq_fixture_grid3x3(double h) {
  double xy[9][8];
  aq_fixture_poly p[9];
  for (int j = 0; j < 3; j++)
    for (int i = 0; i < 3; i++) {
      int k = 3 * j + i;
      double q[8] = {i, j, i + 1, j, i + 1, j + 1, i, j + 1};
      memcpy(xy[k], q, sizeof q);
      p[k].domain = k;
      p[k].n = 4;
      p[k].xy = xy[k];
    }
  return one(p, 9, 9, h);
}

aq_boundary *aq_fixture_hole(double h) {
  static const double outer[8] = {0, 0, 3, 0, 3, 3, 0, 3};
  static const double hole[8] = {1, 1, 1, 2, 2, 2, 2, 1}; /* clockwise */
  aq_fixture_poly p[2] = {{0, 4, outer}, {0, 4, hole}};
  return one(p, 2, 1, h);
}

aq_boundary *aq_fixture_lshape30(double h) {
  /* corner (4,0) has a 30-degree angle */
  double t = 2.0;
  double xy[12] = {0, 0, 4, 0, 4 - t * cos(FX_PI / 6), t * 0.5, 1, 1, 1, 3, 0, 3};
  aq_fixture_poly p = {0, 6, xy};
  return one(&p, 1, 1, h);
}

aq_boundary *aq_fixture_regular_polygon(int32_t n, double r) {
  double *xy = malloc(sizeof(double) * 2 * (size_t)n);
  if (!xy) return NULL;
  for (int32_t i = 0; i < n; i++) {
    xy[2 * i] = r * cos(2 * FX_PI * i / n);
    xy[2 * i + 1] = r * sin(2 * FX_PI * i / n);
  }
  double side = 2 * r * sin(FX_PI / n);
  aq_fixture_poly p = {0, n, xy};
  aq_boundary *b = one(&p, 1, 1, side * 1.01);
  free(xy);
  return b;
}
