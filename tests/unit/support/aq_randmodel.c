/* aq_randmodel.c -- seeded generators of valid .aqm model text (see
 * aq_randmodel.h).  A small in-memory model builder collects points,
 * domains with loops, curves, wells and rivers, caps every spacing at 0.4
 * times the shortest edge at its point, and prints the text.
 */
#include "aq_randmodel.h"
#include "aq_test_rng.h"
#include "aq_tri.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

/* ---- model builder ----------------------------------------------------------- */

typedef struct ilist { int *v; int n, cap; } ilist;

static void ipush(ilist *l, int x) {
  if (l->n == l->cap) {
    l->cap = l->cap ? 2 * l->cap : 64;
    l->v = realloc(l->v, sizeof(int) * (size_t)l->cap);
    if (!l->v) abort();
  }
  l->v[l->n++] = x;
}

typedef struct mb {
  int np, capp;
  double *x, *y, *h;
  ilist loop_pts, loop_start, loop_dom; /* loops, each with its domain */
  int ndom;
  ilist curve_pts, curve_start;
  ilist wells;
  ilist river_pts, river_start;
} mb;

static void mb_init(mb *b) {
  memset(b, 0, sizeof *b);
  ipush(&b->loop_start, 0);
  ipush(&b->curve_start, 0);
  ipush(&b->river_start, 0);
}

static void mb_free(mb *b) {
  free(b->x); free(b->y); free(b->h);
  free(b->loop_pts.v); free(b->loop_start.v); free(b->loop_dom.v);
  free(b->curve_pts.v); free(b->curve_start.v); free(b->wells.v);
  free(b->river_pts.v); free(b->river_start.v);
}

/* Add a point; returns its id (1-based). */
static int mb_point(mb *b, double x, double y, double h) {
  if (b->np == b->capp) {
    b->capp = b->capp ? 2 * b->capp : 256;
    b->x = realloc(b->x, sizeof(double) * (size_t)b->capp);
    b->y = realloc(b->y, sizeof(double) * (size_t)b->capp);
    b->h = realloc(b->h, sizeof(double) * (size_t)b->capp);
    if (!b->x || !b->y || !b->h) abort();
  }
  b->x[b->np] = x; b->y[b->np] = y; b->h[b->np] = h;
  return ++b->np;
}

static int mb_domain(mb *b) { return b->ndom++; }
static void mb_loop_pt(mb *b, int id) { ipush(&b->loop_pts, id); }
static void mb_loop_end(mb *b, int dom) {
  ipush(&b->loop_start, b->loop_pts.n);
  ipush(&b->loop_dom, dom);
}
static void mb_curve_pt(mb *b, int id) { ipush(&b->curve_pts, id); }
static void mb_curve_end(mb *b) { ipush(&b->curve_start, b->curve_pts.n); }

/* Cap spacings at 0.4 times the shortest loop edge at each point. */
static void mb_cap_spacing(mb *b) {
  double *mn = malloc(sizeof(double) * (size_t)(b->np + 1));
  if (!mn) abort();
  for (int i = 0; i < b->np; i++) mn[i] = INFINITY;
  for (int l = 0; l + 1 < b->loop_start.n; l++) {
    int s0 = b->loop_start.v[l], s1 = b->loop_start.v[l + 1];
    for (int i = s0; i < s1; i++) {
      int a = b->loop_pts.v[i] - 1, c = b->loop_pts.v[i + 1 < s1 ? i + 1 : s0] - 1;
      double len = hypot(b->x[a] - b->x[c], b->y[a] - b->y[c]);
      if (len < mn[a]) mn[a] = len;
      if (len < mn[c]) mn[c] = len;
    }
  }
  for (int i = 0; i < b->np; i++)
    if (b->h[i] > 0.4 * mn[i]) b->h[i] = 0.4 * mn[i];
  free(mn);
}

typedef struct sbuf { char *s; size_t n, cap; } sbuf;

static void sb_printf(sbuf *sb, const char *fmt, ...) {
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    int k = vsnprintf(sb->s ? sb->s + sb->n : NULL, sb->s ? sb->cap - sb->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) abort();
    if (sb->s && sb->n + (size_t)k < sb->cap) { sb->n += (size_t)k; return; }
    sb->cap = sb->cap ? 2 * sb->cap + (size_t)k : 4096 + (size_t)k;
    sb->s = realloc(sb->s, sb->cap);
    if (!sb->s) abort();
  }
}

/* Print the model text (takes and frees the builder). */
static char *mb_text(mb *b, const char *title) {
  sbuf sb = {0};
  mb_cap_spacing(b);
  sb_printf(&sb, "aqmesh 1\n# %s\n", title);
  for (int i = 0; i < b->np; i++)
    sb_printf(&sb, "point %d %.12g %.12g %.6g\n", i + 1, b->x[i], b->y[i], b->h[i]);
  for (int c = 0; c + 1 < b->curve_start.n; c++) {
    sb_printf(&sb, "curve");
    for (int i = b->curve_start.v[c]; i < b->curve_start.v[c + 1]; i++) sb_printf(&sb, " %d", b->curve_pts.v[i]);
    sb_printf(&sb, "\n");
  }
  for (int dm = 0; dm < b->ndom; dm++) {
    sb_printf(&sb, "domain D%d material %d\n", dm, 1 + dm % 7);
    for (int l = 0; l < b->loop_dom.n; l++) {
      if (b->loop_dom.v[l] != dm) continue;
      sb_printf(&sb, "loop");
      for (int i = b->loop_start.v[l]; i < b->loop_start.v[l + 1]; i++) sb_printf(&sb, " %d", b->loop_pts.v[i]);
      sb_printf(&sb, "\n");
    }
  }
  for (int r = 0; r + 1 < b->river_start.n; r++) {
    sb_printf(&sb, "river R%d", r);
    for (int i = b->river_start.v[r]; i < b->river_start.v[r + 1]; i++) sb_printf(&sb, " %d", b->river_pts.v[i]);
    sb_printf(&sb, "\n");
  }
  for (int w = 0; w < b->wells.n; w++) sb_printf(&sb, "well %d\n", b->wells.v[w]);
  mb_free(b);
  return sb.s;
}

/* Regular-ish polygon hole of radius rho around (cx, cy) in domain dom. */
static void add_hole(mb *b, rng *r, int dom, double cx, double cy, double rho, double h) {
  int nv = rint_(r, 3, 6);
  double rot = runi(r, 0.0, 2.0 * M_PI);
  for (int k = 0; k < nv; k++) {
    double a = rot + 2.0 * M_PI * k / nv, rr = rho * runi(r, 0.8, 1.0);
    mb_loop_pt(b, mb_point(b, cx + rr * cos(a), cy + rr * sin(a), h));
  }
  mb_loop_end(b, dom);
}

/* ---- polar layout --------------------------------------------------------------- */

#define MAXR 5   /* rings incl. the outline */
#define MAXK 8   /* radial lines            */
#define MAXN 64  /* points per ring         */
#define MAXMID 6 /* intermediate points on a radial piece */

typedef struct dinfo { double fin, fout, ta, tb; int full, hole, well; } dinfo;

char *aq_randmodel_polar(uint64_t seed) {
  rng r = {seed * 0x2545f4914f6cdd1dULL + 12345};
  mb b;
  mb_init(&b);
  double R0 = 100.0 * runi(&r, 0.5, 2.0);
  double a1 = runi(&r, 0.0, 0.15), p1 = runi(&r, 0, 6.3), a2 = runi(&r, 0.0, 0.07), p2 = runi(&r, 0, 6.3);
  int k1 = rint_(&r, 2, 3), k2 = rint_(&r, 4, 5);
  int N = rint_(&r, 24, MAXN);
  int M = rint_(&r, 0, 3); /* inner rings */
  int K = rint_(&r, 0, 4) == 0 ? 0 : rint_(&r, 2, MAXK);
  int jstart = (M >= 1 && rint_(&r, 0, 2) == 0) ? 1 : 0;
  if (K == 0 && M == 0) K = 3;
  while (K > 0 && (K == 0 ? M + 1 : jstart + (M + 1 - jstart) * K) > 40) K--;
  if (K == 1) K = 2;
  double f[MAXR];
  for (int j = 0; j < M; j++) f[j] = (j + 1 + runi(&r, -0.25, 0.25)) / (M + 1.0) * 0.92;
  f[M] = 1.0;
  double th0 = runi(&r, 0.0, 2.0 * M_PI), th[MAXN], Rt[MAXN];
  for (int i = 0; i < N; i++) {
    th[i] = th0 + 2.0 * M_PI * (i + runi(&r, -0.2, 0.2)) / N;
    Rt[i] = R0 * (1.0 + a1 * sin(k1 * th[i] + p1) + a2 * sin(k2 * th[i] + p2));
  }
  /* radial line indices, increasing, at least 2 apart */
  int S[MAXK + 1] = {0};
  int off = rint_(&r, 0, N - 1);
  for (int a = 0; a < K; a++) {
    double step = (double)N / K;
    int jit = step >= 6 ? rint_(&r, -1, 1) : 0;
    S[a] = off + (int)floor(a * step) + (a > 0 ? jit : 0);
  }
  S[K] = S[0] + N;
  /* spacing scale: target node count */
  double Ltot = 0.0;
  for (int j = 0; j <= M; j++) Ltot += 2.0 * M_PI * f[j] * R0;
  Ltot += K * R0;
  double target = exp(runi(&r, log(300.0), log(2500.0)));
  double h0 = Ltot / target;
#define HRAND() (h0 * exp(runi(&r, -0.55, 0.55)))
  int ring[MAXR][MAXN];
  for (int j = 0; j <= M; j++)
    for (int i = 0; i < N; i++)
      ring[j][i] = mb_point(&b, f[j] * Rt[i] * cos(th[i]), f[j] * Rt[i] * sin(th[i]), HRAND());
  int centre = (K > 0 && jstart == 0) ? mb_point(&b, 0.0, 0.0, HRAND()) : 0;
  /* intermediate points on radial pieces: rad[j][a][k], inner to outer */
  int rad[MAXR][MAXK][MAXMID], nrad[MAXR][MAXK];
  memset(nrad, 0, sizeof nrad);
  for (int j = jstart; j <= M && K > 0; j++) {
    for (int a = 0; a < K; a++) {
      int i = S[a] % N;
      double fin = j == 0 ? 0.0 : f[j - 1];
      double L = (f[j] - fin) * Rt[i], step = 2.0 * M_PI * f[j] * Rt[i] / N;
      int nm = (int)(L / (1.5 * step));
      if (nm > MAXMID) nm = MAXMID;
      for (int k = 0; k < nm; k++) {
        double t = fin + (f[j] - fin) * (k + 1.0) / (nm + 1.0);
        rad[j][a][k] = mb_point(&b, t * Rt[i] * cos(th[i]), t * Rt[i] * sin(th[i]), HRAND());
      }
      nrad[j][a] = nm;
    }
  }
  /* domains */
  dinfo info[64];
  int nd = 0;
  for (int j = 0; j <= M; j++) {
    if (K == 0 || j < jstart) {
      int dm = mb_domain(&b);
      for (int i = 0; i < N; i++) mb_loop_pt(&b, ring[j][i]);
      mb_loop_end(&b, dm);
      if (j >= 1) {
        for (int i = N - 1; i >= 0; i--) mb_loop_pt(&b, ring[j - 1][i]);
        mb_loop_end(&b, dm);
      }
      info[nd++] = (dinfo){j == 0 ? 0.0 : f[j - 1], f[j], th0, th0 + 2.0 * M_PI, 1, 0, 0};
      continue;
    }
    for (int a = 0; a < K; a++) {
      int dm = mb_domain(&b);
      int i0 = S[a], i1 = S[a + 1], an = (a + 1) % K;
      for (int i = i0; i <= i1; i++) mb_loop_pt(&b, ring[j][i % N]);
      for (int k = nrad[j][an] - 1; k >= 0; k--) mb_loop_pt(&b, rad[j][an][k]);
      if (j == 0) mb_loop_pt(&b, centre);
      else for (int i = i1; i >= i0; i--) mb_loop_pt(&b, ring[j - 1][i % N]);
      for (int k = 0; k < nrad[j][a]; k++) mb_loop_pt(&b, rad[j][a][k]);
      mb_loop_end(&b, dm);
      info[nd++] = (dinfo){j == 0 ? 0.0 : f[j - 1], f[j], th[i0 % N],
                           th[i0 % N] + 2.0 * M_PI * (i1 - i0) / N, 0, 0, 0};
    }
  }
  /* curves: outline and some rings */
  for (int j = 0; j <= M; j++) {
    if (runi(&r, 0, 1) < (j == M ? 0.5 : 0.35)) {
      for (int i = 0; i <= N; i++) mb_curve_pt(&b, ring[j][i % N]);
      mb_curve_end(&b);
    }
  }
  /* holes and wells: at the middle of a domain, small against its size */
  int nh = rint_(&r, 0, 2), nw = rint_(&r, 0, 3);
  for (int t = 0; t < nh + nw; t++) {
    int dm = rint_(&r, 0, nd - 1);
    dinfo *di = &info[dm];
    if (di->hole || di->well) continue;
    double tc = di->full ? runi(&r, 0, 2 * M_PI) : 0.5 * (di->ta + di->tb);
    double Rc = R0 * (1.0 + a1 * sin(k1 * tc + p1) + a2 * sin(k2 * tc + p2));
    double fc = di->full && di->fin == 0.0 ? 0.0 : 0.5 * (di->fin + di->fout);
    double dr = (di->fout - di->fin) * Rc, width = fc * Rc * (di->tb - di->ta);
    double rho = 0.18 * (di->full ? dr : fmin(dr, width));
    double cx = fc * Rc * cos(tc), cy = fc * Rc * sin(tc);
    if (t < nh) {
      add_hole(&b, &r, dm, cx, cy, rho, HRAND());
      di->hole = 1;
    } else {
      ipush(&b.wells, mb_point(&b, cx, cy, HRAND()));
      di->well = 1;
    }
  }
  /* a river along one radial interface */
  if (K >= 2 && runi(&r, 0, 1) < 0.4) {
    int a = rint_(&r, 0, K - 1), i = S[a] % N;
    ipush(&b.river_pts, jstart == 0 ? centre : ring[jstart - 1][i]);
    for (int j = jstart; j <= M; j++) {
      for (int k = 0; k < nrad[j][a]; k++) ipush(&b.river_pts, rad[j][a][k]);
      ipush(&b.river_pts, ring[j][i]);
    }
    ipush(&b.river_start, b.river_pts.n);
  }
#undef HRAND
  char title[128];
  snprintf(title, sizeof title, "polar seed %llu: %d rings, %d radials, %d domains",
           (unsigned long long)seed, M + 1, K, b.ndom);
  return mb_text(&b, title);
}

/* ---- fixed layouts ------------------------------------------------------------------ */

char *aq_randmodel_grid(uint64_t seed, int nx, int ny) {
  rng r = {seed ^ 0x5bd1e995ULL};
  mb b;
  mb_init(&b);
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) mb_point(&b, 10.0 * i, 10.0 * j, runi(&r, 1.0, 3.0));
#define GID(i, j) ((j) * (nx + 1) + (i) + 1)
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int dm = mb_domain(&b);
      mb_loop_pt(&b, GID(i, j));
      mb_loop_pt(&b, GID(i + 1, j));
      mb_loop_pt(&b, GID(i + 1, j + 1));
      mb_loop_pt(&b, GID(i, j + 1));
      mb_loop_end(&b, dm);
    }
#undef GID
  char title[64];
  snprintf(title, sizeof title, "grid %dx%d", nx, ny);
  return mb_text(&b, title);
}

char *aq_randmodel_touching(uint64_t seed) {
  rng r = {seed ^ 0x1234567ULL};
  mb b;
  mb_init(&b);
  int o[4], in[6];
  const double ox[4] = {0, 30, 30, 0}, oy[4] = {0, 0, 30, 30};
  const double ix[6] = {10, 15, 20, 20, 15, 10}, iy[6] = {10, 10, 10, 20, 20, 20};
  for (int k = 0; k < 4; k++) o[k] = mb_point(&b, ox[k], oy[k], runi(&r, 1.0, 2.5));
  for (int k = 0; k < 6; k++) in[k] = mb_point(&b, ix[k], iy[k], runi(&r, 0.4, 1.2));
  int A = mb_domain(&b), B = mb_domain(&b), C = mb_domain(&b);
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, o[k]);
  mb_loop_end(&b, A);
  for (int k = 5; k >= 0; k--) mb_loop_pt(&b, in[k]);
  mb_loop_end(&b, A);
  int lb[4] = {in[0], in[1], in[4], in[5]}, lc[4] = {in[1], in[2], in[3], in[4]};
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, lb[k]);
  mb_loop_end(&b, B);
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, lc[k]);
  mb_loop_end(&b, C);
  return mb_text(&b, "two touching zones inside an outer square");
}

char *aq_randmodel_holes(uint64_t seed, int nholes) {
  rng r = {seed ^ 0xabcdefULL};
  mb b;
  mb_init(&b);
  if (nholes > 16) nholes = 16;
  int A = mb_domain(&b);
  const double c[4][2] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, mb_point(&b, c[k][0], c[k][1], runi(&r, 2.0, 5.0)));
  mb_loop_end(&b, A);
  int used[16] = {0}, island = rint_(&r, 0, 1);
  for (int h = 0; h < nholes; h++) {
    int cell;
    do cell = rint_(&r, 0, 15); while (used[cell]);
    used[cell] = 1;
    double cx = 12.5 + 25.0 * (cell % 4) + runi(&r, -3, 3), cy = 12.5 + 25.0 * (cell / 4) + runi(&r, -3, 3);
    int start = b.np + 1;
    add_hole(&b, &r, A, cx, cy, runi(&r, 4.0, 8.0), runi(&r, 0.5, 2.0));
    if (h == 0 && island) { /* the first hole is filled by a second domain */
      int D = mb_domain(&b);
      for (int id = b.np; id >= start; id--) mb_loop_pt(&b, id);
      mb_loop_end(&b, D);
    }
  }
  char title[64];
  snprintf(title, sizeof title, "square with %d holes", nholes);
  return mb_text(&b, title);
}

/* The corners of the 100 x 100 square of spacing 5 the well families use. */
static const double well_square[4][2] = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};

/* That square as the one domain of b. */
static void well_square_domain(mb *b) {
  int A = mb_domain(b);
  for (int k = 0; k < 4; k++) mb_loop_pt(b, mb_point(b, well_square[k][0], well_square[k][1], 5.0));
  mb_loop_end(b, A);
}

char *aq_randmodel_well_near_corner(double x, double y) {
  mb b;
  mb_init(&b);
  well_square_domain(&b);
  ipush(&b.wells, mb_point(&b, x, y, 5.0));
  char title[96];
  snprintf(title, sizeof title, "square 100 x 100, spacing 5, a well at (%g, %g)", x, y);
  return mb_text(&b, title);
}

char *aq_randmodel_well_cluster(uint64_t seed) {
  rng r = {seed ^ 0x3c1057e5ULL};
  mb b;
  mb_init(&b);
  well_square_domain(&b);
  const double(*c)[2] = well_square;
  /* a cluster within 8 of a point near a random corner; wells at least
   * 0.05 apart and 0.05 inside the square */
  const double *k = c[rint_(&r, 0, 3)];
  double cx = fabs(k[0] - runi(&r, 0.0, 8.0)), cy = fabs(k[1] - runi(&r, 0.0, 8.0));
  int n = rint_(&r, 3, 8), nw = 0;
  double wx[8], wy[8];
  const double hs[3] = {1.0, 2.0, 5.0};
  for (int t = 0; t < 200 && nw < n; t++) {
    double x = cx + runi(&r, -8.0, 8.0), y = cy + runi(&r, -8.0, 8.0);
    int ok = x > 0.05 && x < 99.95 && y > 0.05 && y < 99.95;
    for (int i = 0; ok && i < nw; i++) ok = hypot(x - wx[i], y - wy[i]) >= 0.05;
    if (!ok) continue;
    wx[nw] = x;
    wy[nw++] = y;
    ipush(&b.wells, mb_point(&b, x, y, hs[rint_(&r, 0, 2)]));
  }
  return mb_text(&b, "square 100 x 100, spacing 5, a cluster of wells near a corner");
}

char *aq_randmodel_strip(uint64_t seed) {
  rng r = {seed ^ 0x77ULL};
  mb b;
  mb_init(&b);
  int p[6];
  const double x[6] = {0, 50, 100, 100, 50, 0}, y[6] = {0, 0, 0, 0.8, 0.8, 0.8};
  for (int k = 0; k < 6; k++) p[k] = mb_point(&b, x[k], y[k], runi(&r, 0.12, 0.3));
  int A = mb_domain(&b), B = mb_domain(&b);
  int la[4] = {p[0], p[1], p[4], p[5]}, lb[4] = {p[1], p[2], p[3], p[4]};
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, la[k]);
  mb_loop_end(&b, A);
  for (int k = 0; k < 4; k++) mb_loop_pt(&b, lb[k]);
  mb_loop_end(&b, B);
  return mb_text(&b, "thin strip 100 x 0.8 in two domains");
}

char *aq_randmodel_graded(uint64_t seed) {
  rng r = {seed ^ 0x99ULL};
  mb b;
  mb_init(&b);
  /* points every 10 units on the lines x, y in {0, 50, 100} */
  int id[11][11];
  memset(id, 0, sizeof id);
  for (int j = 0; j <= 10; j++)
    for (int i = 0; i <= 10; i++) {
      if (i % 5 && j % 5) continue;
      double x = 10.0 * i, y = 10.0 * j;
      double h = 0.04 * pow(100.0, x / 100.0) * runi(&r, 0.9, 1.1);
      id[j][i] = mb_point(&b, x, y, h);
    }
  for (int qj = 0; qj < 2; qj++)
    for (int qi = 0; qi < 2; qi++) {
      int dm = mb_domain(&b), i0 = 5 * qi, j0 = 5 * qj;
      for (int i = i0; i < i0 + 5; i++) mb_loop_pt(&b, id[j0][i]);
      for (int j = j0; j < j0 + 5; j++) mb_loop_pt(&b, id[j][i0 + 5]);
      for (int i = i0 + 5; i > i0; i--) mb_loop_pt(&b, id[j0 + 5][i]);
      for (int j = j0 + 5; j > j0; j--) mb_loop_pt(&b, id[j][i0]);
      mb_loop_end(&b, dm);
    }
  return mb_text(&b, "2x2 domains, spacing graded 100:1 in x");
}

/* ---- parsing --------------------------------------------------------------------------- */

aq_status aq_randmodel_parse(const char *text, aq_model **out, aq_diag *d) {
  return aq_model_parse(text, "<randmodel>", out, d);
}

aq_status aq_randmodel_square_mesh(const char *text, aq_model **mod, aq_boundary **b,
                                   aq_mesh2d **m, aq_diag *d) {
  *mod = NULL;
  *b = NULL;
  *m = NULL;
  aq_status s = aq_randmodel_parse(text, mod, d);
  if (s == AQ_OK) s = aq_boundary_build(*mod, NULL, b, d);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = 1;
  if (s == AQ_OK) s = aq_tri_mesh(*b, &to, m, d);
  return s;
}

void aq_randmodel_square_mesh_free(aq_model *mod, aq_boundary *b, aq_mesh2d *m) {
  aq_mesh2d_destroy(m);
  aq_boundary_destroy(b);
  aq_model_destroy(mod);
}

aq_status aq_randmodel_polar_model(uint64_t seed, aq_model **out, char **text, int *rejected,
                                   aq_diag *d) {
  aq_status st = AQ_ERR_MODEL;
  int rej = 0;
  *out = NULL;
  if (text) *text = NULL;
  for (int attempt = 0; attempt < 20; attempt++) {
    char *t = aq_randmodel_polar(seed + (uint64_t)attempt * 1000003ULL);
    if (!t) return AQ_ERR_NOMEM;
    st = aq_randmodel_parse(t, out, d);
    if (st == AQ_OK) {
      if (text) *text = t; else free(t);
      break;
    }
    free(t);
    rej++;
  }
  if (rejected) *rejected = rej;
  return st;
}

char *aq_randmodel_family(int family, uint64_t seed) {
  switch (family) {
  case -1: return aq_randmodel_polar(seed);
  case 0: return aq_randmodel_grid(seed, 3, 2);
  case 1: return aq_randmodel_touching(seed);
  case 2: return aq_randmodel_holes(seed, 3);
  case 3: return aq_randmodel_strip(seed);
  case 4: return aq_randmodel_grid(seed, 4, 4);
  case 5: return aq_randmodel_holes(seed, 1);
  case 6: return aq_randmodel_grid(seed, 6, 6);
  case 7: return aq_randmodel_graded(seed);
  default: return NULL;
  }
}
