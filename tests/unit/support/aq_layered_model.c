/* aq_layered_model.c -- seeded layered models for the volume check (see
 * aq_layered_model.h).  Surfaces are z = c + a x + b y (+ a smooth bump
 * for rasters, written on a grid that covers the rectangle with a margin);
 * without min-thickness consecutive surfaces are at least 10 apart in c
 * and vary by less than that over the rectangle, so they never cross.
 */
#include "aq_layered_model.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aq_test_rng.h"

#define MAXS 6 /* surfaces: up to 5 layers */

/* One surface: c + a x + b y, plus amp sin(kx x + px) cos(ky y + py) when
 * it is a raster. */
typedef struct lsurf {
  int raster;
  double c, a, b, amp, kx, ky, px, py;
  double vee, vx, vy, v0;      /* minus vee |vx x + vy y + v0| (a valley)  */
  double lens, lx, ly, lr;     /* minus a paraboloid lens of depth `lens`  */
} lsurf;

static double lsurf_z(const lsurf *s, double x, double y) {
  double z = s->c + s->a * x + s->b * y;
  if (!s->raster) return z;
  z += s->amp * sin(s->kx * x + s->px) * cos(s->ky * y + s->py);
  z -= s->vee * fabs(s->vx * x + s->vy * y + s->v0);
  double r2 = ((x - s->lx) * (x - s->lx) + (y - s->ly) * (y - s->ly)) / (s->lr * s->lr);
  if (s->lens > 0 && r2 < 1) z -= s->lens * (1 - r2);
  return z;
}

/* ESRI ASCII grid over [-20, 140] x [-20, 120], cell 4, values at centres. */
static int write_raster(const char *path, const lsurf *s) {
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  const int nc = 40, nr = 35;
  const double x0 = -20, y0 = -20, cs = 4;
  fprintf(f, "ncols %d\nnrows %d\nxllcorner %g\nyllcorner %g\ncellsize %g\nNODATA_value -9999\n",
          nc, nr, x0, y0, cs);
  for (int r = 0; r < nr; r++) {
    double y = y0 + (nr - 1 - r + 0.5) * cs;
    for (int c = 0; c < nc; c++)
      fprintf(f, "%.15g%c", lsurf_z(s, x0 + (c + 0.5) * cs, y), c + 1 < nc ? ' ' : '\n');
  }
  return fclose(f) == 0 ? 0 : -1;
}

static void gentle(rng *r, lsurf *s, double c, double slope, int raster) {
  memset(s, 0, sizeof *s);
  s->c = c;
  if (rint_(r, 0, 3) > 0) { /* one in four stays constant */
    s->a = runi(r, -slope, slope);
    s->b = runi(r, -slope, slope);
  }
  if (raster && rint_(r, 0, 2) > 0) {
    s->raster = 1;
    s->amp = runi(r, 0.3, 2.0);
    s->kx = runi(r, 0.02, 0.12);
    s->ky = runi(r, 0.02, 0.12);
    s->px = runi(r, 0, 6.28);
    s->py = runi(r, 0, 6.28);
  }
}

/* Surfaces of one style, top down; returns their number; *minth < 0: no
 * min-thickness option. */
static int make_surfaces(rng *r, int style, lsurf *s, double *minth) {
  int raster = style >= AQ_LM_RASTER;
  int n = rint_(r, 2, MAXS), k;
  *minth = -1;
  if (style == AQ_LM_PINCH || style == AQ_LM_VALLEY || style == AQ_LM_LENS) n = 4;
  gentle(r, &s[0], 100, 0.02, raster);
  for (k = 1; k < n; k++) gentle(r, &s[k], s[k - 1].c - runi(r, 10, 25), 0.02, raster);
  if (style == AQ_LM_THIN || style == AQ_LM_RASTER_THIN) {
    static const double th[4] = {1e-6, 1e-5, 1e-3, 1e-2};
    int nthin = 0;
    for (k = 1; k < n; k++)
      if (rint_(r, 0, 1) || (k == n - 1 && nthin == 0)) { /* layer k-1 thin */
        double c = s[k].c, t = th[rint_(r, 0, 3)];
        s[k] = s[k - 1];
        s[k].c -= t;
        for (int j = k + 1; j < n; j++) s[j].c += s[k].c - c; /* keep the gaps below */
        nthin++;
      }
  } else if (style == AQ_LM_CROSSING || style == AQ_LM_RASTER_CROSSING) {
    for (k = 1; k + 1 < n; k++) { /* steep: cross each other, top and bottom */
      s[k].c = runi(r, 100 - 10 * n, 100);
      s[k].a = runi(r, -0.6, 0.6);
      s[k].b = runi(r, -0.6, 0.6);
      if (raster) s[k].amp *= 3;
    }
    static const double mt[3] = {1e-3, 0.5, 2.0};
    *minth = mt[rint_(r, 0, 2)];
  } else if (style == AQ_LM_PINCH) { /* s[2] rises through s[1] over part */
    double dx = runi(r, -1, 1), dy = runi(r, -1, 1), l = hypot(dx, dy) + 1e-9;
    double sl = runi(r, 0.1, 0.4), xc = runi(r, 20, 100), yc = runi(r, 20, 80);
    dx *= sl / l;
    dy *= sl / l;
    s[2] = s[1];
    s[2].c += -8 - dx * xc - dy * yc;
    s[2].a += dx;
    s[2].b += dy;
    *minth = rint_(r, 0, 1) ? 0.1 : 1e-3;
  } else if (style == AQ_LM_VALLEY) { /* s[2] touches s[1] along a line */
    double t = runi(r, 0, 3.14159), xc = runi(r, 30, 90), yc = runi(r, 30, 70);
    s[2] = s[1];
    s[2].raster = 1;
    s[2].vee = runi(r, 0.1, 0.5);
    s[2].vx = cos(t), s[2].vy = sin(t), s[2].v0 = -cos(t) * xc - sin(t) * yc;
    *minth = rint_(r, 0, 1) ? 0.5 : 1e-3;
  } else if (style == AQ_LM_LENS) { /* s[1] to s[2]: a lens, nothing outside */
    s[2] = s[1];
    s[2].raster = 1;
    s[2].lens = runi(r, 2, 6);
    s[2].lx = runi(r, 40, 80), s[2].ly = runi(r, 35, 65), s[2].lr = runi(r, 12, 30);
    *minth = rint_(r, 0, 1) ? 0.1 : 0;
  }
  return n;
}

static const double px[9] = {0, 0, 60, 120, 120, 60, 0, 60, 120};
static const double py[9] = {0, 0, 0, 0, 100, 100, 100, 50, 50};

static void write_geometry(FILE *f, rng *r, aq_lm_info *in) {
  static const int used[3][9] = {{0, 1, 0, 1, 1, 0, 1, 0, 0},
                                 {0, 1, 1, 1, 1, 1, 1, 1, 0},
                                 {0, 1, 1, 1, 1, 1, 1, 1, 1}};
  double h = runi(r, 9, 15);
  for (int p = 1; p <= 8; p++)
    if (used[in->geometry][p]) fprintf(f, "point %d %g %g %g\n", p, px[p], py[p], h);
  const char *w = in->width ? "width 4 " : "";
  if (in->geometry == 0) {
    fprintf(f, "domain A material 1\nloop 1 3 4 6\n");
  } else if (in->geometry == 1) {
    fprintf(f, "domain L material 1\nloop 1 2 7 5 6\ndomain R material 2\nloop 2 3 4 5 7\n");
    fprintf(f, "river R %s2 7 5\n", w);
  } else {
    fprintf(f, "domain L material 1\nloop 1 2 7 5 6\ndomain B material 2\nloop 2 3 8 7\n");
    fprintf(f, "domain T material 3\nloop 7 8 4 5\n");
    fprintf(f, "river S %s2 7\nriver N %s7 5\nriver E %s7 8\n", w, w, w);
  }
  if (in->geometry > 0 && in->split) fprintf(f, "option river-nodes split\n");
  if (in->width == 2) fprintf(f, "option fill-rivers yes\n");
  fprintf(f, "option elements %s\n", in->tri ? "tri" : "quad");
}

int aq_layered_model_write(uint64_t seed, const char *dir, aq_lm_info *info) {
  rng r = {seed * 0x2545f4914f6cdd1dULL + 17};
  aq_lm_info in;
  memset(&in, 0, sizeof in);
  in.style = (int)(seed % AQ_LM_NSTYLES);
  in.geometry = rint_(&r, 0, 2);
  in.split = in.geometry > 0 && rint_(&r, 0, 1);
  in.width = in.geometry > 0 && !in.split && rint_(&r, 0, 2) == 0 ? rint_(&r, 1, 2) : 0;
  in.tri = rint_(&r, 0, 2) == 0;
  lsurf s[MAXS];
  double minth;
  int n = make_surfaces(&r, in.style, s, &minth);
  in.nlayers = n - 1;
  char path[1024];
  snprintf(path, sizeof path, "%s/model.aqm", dir);
  FILE *f = fopen(path, "w");
  if (!f) return -1;
  fprintf(f, "aqmesh 1\n# layered model %llu, style %s\n", (unsigned long long)seed,
          aq_layered_model_style(in.style));
  write_geometry(f, &r, &in);
  int mat[MAXS];
  for (int k = 0; k < n; k++) {
    if (s[k].raster) {
      char rp[1100];
      snprintf(rp, sizeof rp, "%s/s%d.asc", dir, k);
      if (write_raster(rp, &s[k]) != 0) {
        fclose(f);
        return -1;
      }
      fprintf(f, "surface s%d raster s%d.asc\n", k, k);
      in.raster = 1;
    } else if (s[k].a == 0 && s[k].b == 0) {
      fprintf(f, "surface s%d constant %.17g\n", k, s[k].c);
    } else {
      fprintf(f, "surface s%d plane %.17g %.17g %.17g\n", k, s[k].c, s[k].a, s[k].b);
    }
  }
  for (int k = 0; k + 1 < n; k++) { /* materials: sometimes one of a layer above */
    mat[k] = 10 * (k + 1);
    if (k > 0 && rint_(&r, 0, 3) == 0) mat[k] = mat[rint_(&r, 0, k - 1)];
    if (in.style == AQ_LM_LENS && k == 2) mat[k] = mat[0]; /* the lens is a cavity */
    fprintf(f, "layer l%d s%d s%d sublayers %d material %d\n", k, k, k + 1, rint_(&r, 1, 2),
            mat[k]);
  }
  if (minth >= 0) fprintf(f, "option min-thickness %g\n", minth);
  if (info) *info = in;
  return fclose(f) == 0 ? 0 : -1;
}

const char *aq_layered_model_style(int style) {
  static const char *names[AQ_LM_NSTYLES] = {"planes",   "thin",        "crossing",
                                             "pinch",    "raster",      "raster_x",
                                             "raster_thin", "valley",   "lens"};
  return style >= 0 && style < AQ_LM_NSTYLES ? names[style] : "?";
}
