/* aq_layer_volume.c -- the volume oracle (aq_layer_volume.h): layer
 * volumes of a 3D mesh against the model's surfaces, never the stack. */
#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_alloc.h"
#include "aq_layer_volume.h"
#include "aq_raster.h"

static const char *mpath(const aq_model *m) { return m->path ? m->path : "<string>"; }

/* Compensated (Neumaier) sum: per-layer sums of a million cell volumes
 * stay exact to a few ulps, far inside the tolerance. */
typedef struct ksum {
  double s, c;
} ksum;

static void kadd(ksum *k, double v) {
  double t = k->s + v;
  if (fabs(k->s) >= fabs(v))
    k->c += (k->s - t) + v;
  else
    k->c += (v - t) + k->s;
  k->s = t;
}

static double kval(const ksum *k) { return k->s + k->c; }

void aq_layer_volume_free(aq_layer_volume *v) {
  if (!v) return;
  free(v->expected);
  free(v->mesh);
  free(v->bound);
  free(v->rel_error);
  free(v->expected_cells);
  free(v->mesh_cells);
  memset(v, 0, sizeof *v);
}

/* ------------------------------------------------------------------------ */
/* Surfaces and the pinch-out rule, per node                                 */
/* ------------------------------------------------------------------------ */

/* Surface j of the chain (0: layer 0's top .. nl: the last layer's bottom). */
static int32_t chain_surface(const aq_model *md, int32_t j) {
  return j < md->nlayers ? md->layer_top[j] : md->layer_bottom[md->nlayers - 1];
}

/* Elevation of every chain surface at every 2D node, from the model's
 * own parameters: S[i*(nl+1) + j].  Rasters are read once per surface. */
static aq_status eval_chain(const aq_model *md, const aq_mesh2d *m2, double *S, aq_diag *d) {
  int32_t nl = md->nlayers, nn = m2->nnodes;
  size_t w = (size_t)nl + 1;
  for (int32_t j = 0; j <= nl; j++) {
    int32_t s = chain_surface(md, j);
    const double *p = md->surface_param + 3 * (size_t)s;
    if (md->surface_kind[s] == AQ_SURF_CONSTANT) {
      for (int32_t i = 0; i < nn; i++) S[(size_t)i * w + (size_t)j] = p[0];
    } else if (md->surface_kind[s] == AQ_SURF_PLANE) {
      for (int32_t i = 0; i < nn; i++) {
        double x = m2->xy[2 * (size_t)i], y = m2->xy[2 * (size_t)i + 1];
        S[(size_t)i * w + (size_t)j] = p[0] + p[1] * x + p[2] * y;
      }
    } else if (md->surface_kind[s] == AQ_SURF_RASTER) {
      const char *path = md->surface_path ? md->surface_path[s] : NULL;
      aq_raster *r = NULL;
      aq_diag rd;
      aq_diag_clear(&rd);
      aq_status st = path ? aq_raster_open(path, &r, &rd) : AQ_ERR_MODEL;
      if (st != AQ_OK)
        return aq_diag_set(d, st, mpath(md), md->surface_line[s],
                           "layer volume check: surface '%s': cannot read its raster: %s",
                           md->surface_name[s], rd.msg[0] ? rd.msg : aq_strerror(st));
      for (int32_t i = 0; i < nn; i++) {
        double x = m2->xy[2 * (size_t)i], y = m2->xy[2 * (size_t)i + 1];
        if (aq_raster_sample(r, x, y, &S[(size_t)i * w + (size_t)j]) != AQ_RASTER_INSIDE) {
          aq_raster_close(r);
          return aq_diag_set(d, AQ_ERR_LAYERS, mpath(md), md->surface_line[s],
                             "layer volume check: surface '%s': its raster has no value at "
                             "(x, y) = (%.9g, %.9g)",
                             md->surface_name[s], x, y);
        }
      }
      aq_raster_close(r);
    } else {
      return aq_diag_set(d, AQ_ERR_ARG, mpath(md), md->surface_line[s],
                         "layer volume check: surface '%s' has an unknown kind", md->surface_name[s]);
    }
  }
  return AQ_OK;
}

/* The min-thickness rule of docs/model-format.md at one node (aq_layer_volume.h, item
 * 1).  s[0..n]: chain surfaces top down (In/Out: the layer surfaces after
 * clipping and pinching).  T < 0: no min-thickness.  thin[n]: scratch.
 * Returns 0, or the 1-based layer whose bottom lies above its top when
 * that is an error (without T: that layer; with T: n, the model's own
 * top and bottom). */
static int32_t pinch_rule(double *s, int32_t n, double T, unsigned char *thin) {
  if (T < 0.0) {
    for (int32_t l = 0; l < n; l++)
      if (s[l + 1] > s[l]) return l + 1;
  } else {
    if (s[n] > s[0]) return n;
    for (int32_t j = 1; j < n; j++) { /* top down: never above the one over it */
      s[j] = s[j] > s[j - 1] ? s[j - 1] : s[j];
      s[j] = s[j] < s[n] ? s[n] : s[j];
    }
  }
  int32_t nthin = 0;
  for (int32_t l = 0; l < n; l++) {
    double t = s[l] - s[l + 1];
    thin[l] = (unsigned char)(!(t > 0.0) || (T >= 0.0 && t < T));
    nthin += thin[l];
  }
  if (nthin == n && s[0] > s[n]) { /* all thin: the thickest stays */
    int32_t keep = 0;
    for (int32_t l = 1; l < n; l++)
      if (s[l] - s[l + 1] > s[keep] - s[keep + 1]) keep = l;
    thin[keep] = 0;
  }
  int32_t l = 0;
  while (l < n) {
    if (!thin[l]) {
      l++;
      continue;
    }
    int32_t a = l;
    while (l < n && thin[l]) l++;
    double z = a == 0 ? s[0] : l == n ? s[n] : 0.5 * (s[a] + s[l]);
    for (int32_t j = a; j <= l; j++) s[j] = z;
  }
  return 0;
}

/* Level j (0..ns) of a layer between elevations a (top) and b (bottom):
 * N equal sublayers, as docs/model-format.md defines them. */
static double sub_level(double a, double b, int32_t j, int32_t ns) {
  if (j == 0) return a;
  if (j == ns) return b;
  double v = a + (b - a) * ((double)j / (double)ns);
  return v > a ? a : v < b ? b : v;
}

/* ------------------------------------------------------------------------ */
/* 2D pieces: a triangle, a quadrilateral, or half of a split quad           */
/* ------------------------------------------------------------------------ */

/* Weights w[k] with integral over the piece of the interpolant of nodal
 * values f = sum w[k] f[k]: area/3 on a triangle; on a quadrilateral the
 * isoparametric bilinear interpolant with 2x2 Gauss (exact).  Returns the
 * piece's area.  x, y relative to the first corner. */
static double piece_weights(int nv, const double *x, const double *y, double *w) {
  if (nv == 3) {
    double a = 0.5 * fabs(x[1] * y[2] - x[2] * y[1]);
    w[0] = w[1] = w[2] = a / 3.0;
    return a;
  }
  static const double sx[4] = {-1, 1, 1, -1}, sy[4] = {-1, -1, 1, 1};
  const double g = 0.57735026918962576451; /* 1/sqrt(3) */
  double area = 0.0;
  w[0] = w[1] = w[2] = w[3] = 0.0;
  for (int p = 0; p < 4; p++) {
    double xi = g * sx[p], eta = g * sy[p];
    double xr = 0, xs = 0, yr = 0, ys = 0, N[4];
    for (int k = 0; k < 4; k++) {
      N[k] = 0.25 * (1 + sx[k] * xi) * (1 + sy[k] * eta);
      double dr = 0.25 * sx[k] * (1 + sy[k] * eta), ds = 0.25 * sy[k] * (1 + sx[k] * xi);
      xr += dr * x[k], yr += dr * y[k], xs += ds * x[k], ys += ds * y[k];
    }
    double J = xr * ys - xs * yr;
    for (int k = 0; k < 4; k++) w[k] += J * N[k];
    area += J;
  }
  return fabs(area);
}

/* Area of the triangle of 2D nodes a, b, c. */
static double tri_area(const aq_mesh2d *m2, int32_t a, int32_t b, int32_t c) {
  const double *p = m2->xy + 2 * (size_t)a, *q = m2->xy + 2 * (size_t)b,
               *r = m2->xy + 2 * (size_t)c;
  return 0.5 * fabs((q[0] - p[0]) * (r[1] - p[1]) - (r[0] - p[0]) * (q[1] - p[1]));
}

/* Area of quadrilateral element e (shoelace on its diagonals). */
static double quad_area(const aq_mesh2d *m2, const int32_t *q) {
  const double *p0 = m2->xy + 2 * (size_t)q[0], *p1 = m2->xy + 2 * (size_t)q[1];
  const double *p2 = m2->xy + 2 * (size_t)q[2], *p3 = m2->xy + 2 * (size_t)q[3];
  return 0.5 * fabs((p2[0] - p0[0]) * (p3[1] - p1[1]) - (p3[0] - p1[0]) * (p2[1] - p0[1]));
}

/* ------------------------------------------------------------------------ */
/* The check                                                                 */
/* ------------------------------------------------------------------------ */

typedef struct work {
  double *S;          /* [nn*(nl+1)] chain surfaces after the rule     */
  double *top, *bot;  /* [nn] the model's top and bottom, unpinched    */
  int32_t *lay_sub0;  /* [nl+1] first global sublayer of each layer     */
  int32_t *sub_lay;   /* [nsub] layer of each global sublayer           */
  uint8_t *split;     /* [ne] 0, 1 (diagonal 0-2) or 2 (1-3)            */
  uint8_t *mask;      /* [nsub] collapse masks of one column            */
  int32_t *n2e_start; /* [nn+1] 2D node -> elements (CSR)               */
  int32_t *n2e;       /* [4*ne]                                         */
  int64_t *cells_exp, *cells_mesh; /* [nsub]                            */
  ksum *area_exp, *area_mesh;      /* [nsub]                            */
  ksum *vol_exp, *vol_mesh;        /* [nl]                              */
  double *vol_bnd;                 /* [nl] rounding term of the bound   */
  unsigned char *thin;             /* [nl]                              */
  int32_t nl, nn, ne, nsub;        /* layers, 2D nodes and elements, sublayers */
  ksum tot_exp, tot_mesh;          /* expected and found volume, all layers */
  double tot_bnd, area_bnd;        /* rounding terms of the total's and the
                                      footprints' bounds                 */
  double area2d;                   /* area of the 2D mesh               */
} work;

static void work_free(work *W) {
  free(W->S);
  free(W->top);
  free(W->bot);
  free(W->lay_sub0);
  free(W->sub_lay);
  free(W->split);
  free(W->mask);
  free(W->n2e_start);
  free(W->n2e);
  free(W->cells_exp);
  free(W->cells_mesh);
  free(W->area_exp);
  free(W->area_mesh);
  free(W->vol_exp);
  free(W->vol_mesh);
  free(W->vol_bnd);
  free(W->thin);
}

/* Collapse mask of global sublayer g (layer l, local j of ns) over the
 * corners q[0..nv): bit k set where its top and bottom levels meet. */
static int column_mask(const work *W, int32_t nl, const int32_t *q, int nv, int32_t l,
                       int32_t j, int32_t ns) {
  int mask = 0;
  size_t w = (size_t)nl + 1;
  for (int k = 0; k < nv; k++) {
    const double *s = W->S + (size_t)q[k] * w;
    if (sub_level(s[l], s[l + 1], j, ns) == sub_level(s[l], s[l + 1], j + 1, ns))
      mask |= 1 << k;
  }
  return mask;
}

/* 1 if a quad collapse pattern needs the column split (aq_extrude.h). */
static int pattern_splits(int mask) {
  return !(mask == 0 || mask == 15 || mask == 3 || mask == 6 || mask == 12 || mask == 9);
}

/* Expected side, one 2D element: split decision, pieces, per-layer
 * integrals and bound terms, per-sublayer cells and footprint areas. */
static void expect_element(work *W, const aq_mesh2d *m2, const aq_model *md, int32_t e,
                           ksum *tot_exp, double *tot_bnd, double *area_bnd) {
  int32_t nl = md->nlayers;
  size_t w = (size_t)nl + 1;
  const int32_t *q = m2->conn + 4 * (size_t)e;
  int nv = q[3] < 0 ? 3 : 4;
  int split = 0;
  for (int32_t l = 0, g = 0; l < nl; l++) {
    int32_t ns = md->layer_sublayers[l];
    for (int32_t j = 0; j < ns; j++, g++) {
      W->mask[g] = (uint8_t)column_mask(W, nl, q, nv, l, j, ns);
      if (nv == 4 && pattern_splits(W->mask[g])) split = 1;
    }
  }
  if (split) {
    const double *p0 = m2->xy + 2 * (size_t)q[0], *p1 = m2->xy + 2 * (size_t)q[1];
    const double *p2 = m2->xy + 2 * (size_t)q[2], *p3 = m2->xy + 2 * (size_t)q[3];
    double d02 = (p2[0] - p0[0]) * (p2[0] - p0[0]) + (p2[1] - p0[1]) * (p2[1] - p0[1]);
    double d13 = (p3[0] - p1[0]) * (p3[0] - p1[0]) + (p3[1] - p1[1]) * (p3[1] - p1[1]);
    split = d02 <= d13 ? 1 : 2;
  }
  W->split[e] = (uint8_t)split;
  /* pieces as corner positions k within the element */
  int npieces = split ? 2 : 1, pk[2][4], pnv = split ? 3 : nv;
  if (!split) {
    for (int k = 0; k < 4; k++) pk[0][k] = k;
  } else {
    int a0 = split == 1 ? 0 : 1;
    pk[0][0] = a0, pk[0][1] = a0 + 1, pk[0][2] = a0 + 2;
    pk[1][0] = a0, pk[1][1] = a0 + 2, pk[1][2] = (a0 + 3) & 3;
  }
  for (int p = 0; p < npieces; p++) {
    double x[4], y[4], wt[4], xabs = 0.0, perim = 0.0;
    const double *o = m2->xy + 2 * (size_t)q[pk[p][0]];
    for (int k = 0; k < pnv; k++) {
      const double *c = m2->xy + 2 * (size_t)q[pk[p][k]];
      x[k] = c[0] - o[0], y[k] = c[1] - o[1];
      xabs = fmax(xabs, fmax(fabs(c[0]), fabs(c[1])));
    }
    for (int k = 0; k < pnv; k++) {
      int k1 = (k + 1) % pnv;
      perim += hypot(x[k1] - x[k], y[k1] - y[k]);
    }
    double area = piece_weights(pnv, x, y, wt);
    *area_bnd += xabs * perim;
    /* per layer: integral of the thickness, rounding term */
    double ft[4];
    for (int32_t l = 0; l < nl; l++) {
      double integral = 0.0, zabs = 0.0, tmax = 0.0;
      for (int k = 0; k < pnv; k++) {
        const double *s = W->S + (size_t)q[pk[p][k]] * w;
        double t = s[l] - s[l + 1];
        integral += wt[k] * t;
        zabs = fmax(zabs, fmax(fabs(s[l]), fabs(s[l + 1])));
        tmax = fmax(tmax, t);
      }
      kadd(&W->vol_exp[l], integral);
      W->vol_bnd[l] += (double)md->layer_sublayers[l] * area * zabs + xabs * perim * tmax;
    }
    double zabs = 0.0, tmax = 0.0;
    for (int k = 0; k < pnv; k++) {
      int32_t i = q[pk[p][k]];
      ft[k] = W->top[i] - W->bot[i];
      zabs = fmax(zabs, fmax(fabs(W->top[i]), fabs(W->bot[i])));
      tmax = fmax(tmax, ft[k]);
    }
    double integral = 0.0;
    for (int k = 0; k < pnv; k++) integral += wt[k] * ft[k];
    kadd(tot_exp, integral);
    *tot_bnd += (double)W->lay_sub0[nl] * area * zabs + xabs * perim * tmax;
    /* per sublayer: a cell unless every vertical edge of the piece collapsed */
    int full = 0;
    for (int k = 0; k < pnv; k++) full |= 1 << pk[p][k];
    for (int32_t g = 0; g < W->lay_sub0[nl]; g++) {
      if ((W->mask[g] & full) == full) continue;
      W->cells_exp[g]++;
      kadd(&W->area_exp[g], area);
    }
  }
}

/* 1 if the column (or, for a split quad, a half column) of element e
 * stands on exactly the distinct 2D nodes v[0..nv) (nv 3 or 4): all of
 * e's nodes, or the three of one half of the split the rule chose. */
static int column_fits(const work *W, const aq_mesh2d *m2, int32_t e, const int32_t *v, int nv) {
  const int32_t *q = m2->conn + 4 * (size_t)e;
  int env = q[3] < 0 ? 3 : 4, found = 0;
  unsigned present = 0;
  for (int a = 0; a < nv; a++)
    for (int k = 0; k < env; k++)
      if (q[k] == v[a]) {
        present |= 1u << k;
        found++;
      }
  if (found != nv) return 0;
  if (nv == env) return 1;
  if (env == 4 && nv == 3 && W->split[e]) {
    int a0 = W->split[e] == 1 ? 0 : 1;
    return (present >> a0 & 1) && (present >> (a0 + 2) & 1);
  }
  return 0;
}

/* The element whose column holds a cell over the distinct 2D nodes
 * v[0..nv); -1 if none.  In a valid 2D mesh at most one element fits, so
 * trying first the element after the previous cell's (and that one
 * itself, for the second half of a split column) changes nothing but the
 * speed: cells listed column by column then read the 2D mesh in order. */
static int32_t find_column(const work *W, const aq_mesh2d *m2, const int32_t *v, int nv,
                           int32_t hint) {
  if (hint >= 0 && hint < m2->nelems && column_fits(W, m2, hint, v, nv)) return hint;
  if (hint + 1 >= 0 && hint + 1 < m2->nelems && column_fits(W, m2, hint + 1, v, nv))
    return hint + 1;
  for (int32_t t = W->n2e_start[v[0]]; t < W->n2e_start[v[0] + 1]; t++)
    if (column_fits(W, m2, W->n2e[t], v, nv)) return W->n2e[t];
  return -1;
}

/* The arguments, and the 3D mesh's levels against the model's sublayers.
 * Out: *nsub, the number of sublayers of all layers. */
static aq_status check_arguments(const aq_mesh3d *m3, const aq_mesh2d *m2, const aq_model *md,
                                 int32_t *nsub, aq_diag *d) {
  if (!m3 || !m2 || !md || md->nlayers < 1 || m3->nnodes2d != m2->nnodes)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                       "layer volume check: no mesh or model, no layers, or a 3D mesh not "
                       "extruded from this 2D mesh");
  int64_t nsub64 = 0;
  for (int32_t l = 0; l < md->nlayers; l++) {
    int32_t a = md->layer_top[l], b = md->layer_bottom[l];
    if (a < 0 || a >= md->nsurfaces || b < 0 || b >= md->nsurfaces ||
        md->layer_sublayers[l] < 1)
      return aq_diag_set(d, AQ_ERR_ARG, mpath(md), md->layer_line[l],
                         "layer volume check: layer '%s' has a bad surface or sublayer count",
                         md->layer_name[l]);
    nsub64 += md->layer_sublayers[l];
  }
  if (nsub64 + 1 != m3->nlevels)
    return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), 0,
                       "layer volume check: the 3D mesh has %d levels, the model's layers %lld",
                       (int)m3->nlevels, (long long)(nsub64 + 1));
  *nsub = (int32_t)nsub64;
  return AQ_OK;
}

/* The work arrays and the report's, with the layer <-> sublayer tables.
 * AQ_ERR_NOMEM (the caller frees what was allocated). */
static aq_status work_alloc(work *W, aq_layer_volume *V, const aq_model *md, aq_diag *d) {
  int32_t nl = W->nl, nsub = W->nsub;
  size_t wn = (size_t)nl + 1, nnz = W->nn > 0 ? (size_t)W->nn : 1;
  size_t nez = W->ne > 0 ? (size_t)W->ne : 1;
  W->S = aq_big_alloc(sizeof(double) * wn * nnz);
  W->top = aq_big_alloc(sizeof(double) * nnz);
  W->bot = aq_big_alloc(sizeof(double) * nnz);
  W->lay_sub0 = malloc(sizeof(int32_t) * wn);
  W->sub_lay = malloc(sizeof(int32_t) * (size_t)nsub);
  W->split = aq_big_alloc(nez);
  W->mask = malloc((size_t)nsub);
  W->n2e_start = aq_big_alloc(sizeof(int32_t) * (nnz + 1));
  W->n2e = aq_big_alloc(sizeof(int32_t) * 4 * nez);
  W->cells_exp = calloc((size_t)nsub, sizeof(int64_t));
  W->cells_mesh = calloc((size_t)nsub, sizeof(int64_t));
  W->area_exp = calloc((size_t)nsub, sizeof(ksum));
  W->area_mesh = calloc((size_t)nsub, sizeof(ksum));
  W->vol_exp = calloc((size_t)nl, sizeof(ksum));
  W->vol_mesh = calloc((size_t)nl, sizeof(ksum));
  W->vol_bnd = calloc((size_t)nl, sizeof(double));
  W->thin = malloc((size_t)nl);
  V->nlayers = nl;
  V->expected = calloc((size_t)nl, sizeof(double));
  V->mesh = calloc((size_t)nl, sizeof(double));
  V->bound = calloc((size_t)nl, sizeof(double));
  V->rel_error = calloc((size_t)nl, sizeof(double));
  V->expected_cells = calloc((size_t)nl, sizeof(int32_t));
  V->mesh_cells = calloc((size_t)nl, sizeof(int32_t));
  if (!W->S || !W->top || !W->bot || !W->lay_sub0 || !W->sub_lay || !W->split || !W->mask ||
      !W->n2e_start || !W->n2e || !W->cells_exp || !W->cells_mesh || !W->area_exp ||
      !W->area_mesh || !W->vol_exp || !W->vol_mesh || !W->vol_bnd || !W->thin ||
      !V->expected || !V->mesh || !V->bound || !V->rel_error || !V->expected_cells ||
      !V->mesh_cells)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory (volume check)");
  for (int32_t l = 0, g = 0; l < nl; l++) {
    W->lay_sub0[l] = g;
    for (int32_t j = 0; j < md->layer_sublayers[l]; j++) W->sub_lay[g++] = l;
  }
  W->lay_sub0[nl] = nsub;
  return AQ_OK;
}

/* Step 1: the model's surfaces at every node, and the pinch-out rule.
 * AQ_ERR_LAYERS where a layer's bottom lies above its top. */
static aq_status surfaces_at_nodes(work *W, const aq_mesh2d *m2, const aq_model *md,
                                   aq_diag *d) {
  aq_status st = eval_chain(md, m2, W->S, d);
  if (st != AQ_OK) return st;
  int32_t nl = W->nl;
  size_t wn = (size_t)nl + 1;
  double T = md->has_min_thickness ? md->min_thickness : -1.0;
  if (md->has_min_thickness && !(T >= 0.0)) T = 0.0;
  for (int32_t i = 0; i < W->nn; i++) {
    double *s = W->S + (size_t)i * wn;
    W->top[i] = s[0];
    W->bot[i] = s[nl];
    int32_t bad = pinch_rule(s, nl, T, W->thin);
    if (bad)
      return aq_diag_set(d, AQ_ERR_LAYERS, mpath(md), md->layer_line[bad - 1],
                         "layer volume check: at (x, y) = (%.9g, %.9g) the bottom of %s '%s' "
                         "lies above its top",
                         m2->xy[2 * (size_t)i], m2->xy[2 * (size_t)i + 1],
                         T < 0.0 ? "layer" : "the model, in its last layer",
                         md->layer_name[bad - 1]);
  }
  return AQ_OK;
}

/* Step 2: expected volumes, cells and footprints, element by element.
 * AQ_ERR_ARG for a bad node index in the 2D mesh. */
static aq_status expect_columns(work *W, aq_layer_volume *V, const aq_mesh2d *m2,
                                const aq_model *md, aq_diag *d) {
  for (int32_t e = 0; e < W->ne; e++) {
    const int32_t *q = m2->conn + 4 * (size_t)e;
    for (int k = 0; k < 4; k++)
      if ((k < 3 || q[3] >= 0) && (q[k] < 0 || q[k] >= W->nn))
        return aq_diag_set(d, AQ_ERR_ARG, NULL, 0,
                           "layer volume check: 2D element %d has a bad node index", (int)e);
    W->area2d += q[3] < 0 ? tri_area(m2, q[0], q[1], q[2]) : quad_area(m2, q);
    expect_element(W, m2, md, e, &W->tot_exp, &W->tot_bnd, &W->area_bnd);
    V->nsplit_columns += W->split[e] != 0;
  }
  return AQ_OK;
}

/* 2D node -> the elements around it (CSR in n2e_start, n2e), for
 * find_column. */
static void node_elements(work *W, const aq_mesh2d *m2) {
  int32_t nn = W->nn, ne = W->ne;
  memset(W->n2e_start, 0, sizeof(int32_t) * ((nn > 0 ? (size_t)nn : 1) + 1));
  for (int32_t e = 0; e < ne; e++)
    for (int k = 0; k < 4; k++)
      if (m2->conn[4 * (size_t)e + k] >= 0) W->n2e_start[m2->conn[4 * (size_t)e + k] + 1]++;
  for (int32_t i = 0; i < nn; i++) W->n2e_start[i + 1] += W->n2e_start[i];
  for (int32_t e = 0; e < ne; e++)
    for (int k = 0; k < 4; k++) {
      int32_t v = m2->conn[4 * (size_t)e + k];
      if (v >= 0) W->n2e[W->n2e_start[v]++] = e;
    }
  for (int32_t i = nn; i > 0; i--) W->n2e_start[i] = W->n2e_start[i - 1];
  W->n2e_start[0] = 0;
}

/* Step 3: every 3D node vertically over its 2D node (one sequential pass,
 * so the cells need not look at 2D coordinates again). */
static aq_status check_nodes(const work *W, const aq_mesh3d *m3, const aq_mesh2d *m2,
                             const aq_model *md, aq_diag *d) {
  for (int32_t n = 0; n < m3->nnodes; n++) {
    int32_t i = m3->node2d[n];
    if (i < 0 || i >= W->nn || m3->xyz[3 * (size_t)n] != m2->xy[2 * (size_t)i] ||
        m3->xyz[3 * (size_t)n + 1] != m2->xy[2 * (size_t)i + 1])
      return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), 0,
                         "layer volume check: 3D node %d does not lie over its 2D node %d",
                         (int)n, (int)i);
  }
  return AQ_OK;
}

/* Cell c's type, layer, sublayer and material against the model's layers. */
static aq_status check_cell_layer(const aq_mesh3d *m3, const aq_model *md, int32_t c,
                                  aq_diag *d) {
  int type = m3->types[c], nv3 = aq_cell_nnodes(type);
  int32_t l = m3->layer[c];
  if (nv3 == 0 || m3->offsets[c + 1] - m3->offsets[c] != nv3 || l < 0 || l >= md->nlayers ||
      m3->sublayer[c] < 0 || m3->sublayer[c] >= md->layer_sublayers[l] ||
      m3->domain[c] < 0 || m3->domain[c] >= md->ndomains)
    return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), 0,
                       "layer volume check: cell %d has type %d, layer %d, sublayer %d, "
                       "domain %d: not a cell of the model's layers",
                       (int)c, type, (int)l, (int)m3->sublayer[c], (int)m3->domain[c]);
  int32_t want = aq_model_cell_material(md, l, m3->domain[c]);
  if (m3->material[c] != want)
    return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), md->layer_line[l],
                       "layer volume check: cell %d of layer '%s' has material %d, the model %d",
                       (int)c, md->layer_name[l], (int)m3->material[c], (int)want);
  return AQ_OK;
}

/* The distinct 2D nodes under cell c, in the cell's order.  Out: v[0..*nd)
 * (v has room for 8).  AQ_ERR_INTERNAL for a bad node index. */
static aq_status cell_footprint(const aq_mesh3d *m3, const aq_model *md, int32_t c,
                                int32_t v[8], int *nd, aq_diag *d) {
  int32_t l = m3->layer[c];
  const int32_t *cn = m3->conn + m3->offsets[c];
  int nv3 = aq_cell_nnodes(m3->types[c]);
  *nd = 0;
  for (int k = 0; k < nv3; k++) {
    int32_t n = cn[k];
    if (n < 0 || n >= m3->nnodes)
      return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), md->layer_line[l],
                         "layer volume check: cell %d of layer '%s' has a bad node index %d",
                         (int)c, md->layer_name[l], (int)n);
    int32_t i = m3->node2d[n];
    int seen = 0;
    for (int a = 0; a < *nd; a++) seen |= v[a] == i;
    if (!seen) v[(*nd)++] = i;
  }
  return AQ_OK;
}

/* Step 4: every cell in one column of its domain, its volume added to its
 * layer, its footprint to its sublayer. */
static aq_status measure_cells(work *W, const aq_mesh3d *m3, const aq_mesh2d *m2,
                               const aq_model *md, aq_diag *d) {
  int32_t hint = -1;
  for (int32_t c = 0; c < m3->ncells; c++) {
    aq_status st = check_cell_layer(m3, md, c, d);
    if (st != AQ_OK) return st;
    int32_t l = m3->layer[c], g = W->lay_sub0[l] + m3->sublayer[c];
    int32_t v[8];
    int nd = 0;
    st = cell_footprint(m3, md, c, v, &nd, d);
    if (st != AQ_OK) return st;
    int32_t e = nd == 3 || nd == 4 ? find_column(W, m2, v, nd, hint) : -1;
    hint = e;
    if (e < 0 || m2->elem_domain[e] != m3->domain[c])
      return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), md->layer_line[l],
                         "layer volume check: cell %d of layer '%s' (domain %d) stands on %d "
                         "2D nodes that are %s",
                         (int)c, md->layer_name[l], (int)m3->domain[c], nd,
                         e < 0 ? "no 2D element's column (or half column)"
                               : "an element of another domain");
    double vol = aq_cell_volume(m3->types[c], m3->conn + m3->offsets[c], m3->xyz);
    kadd(&W->vol_mesh[l], vol);
    kadd(&W->tot_mesh, vol);
    W->cells_mesh[g]++;
    kadd(&W->area_mesh[g], nd == 4 ? quad_area(m2, m2->conn + 4 * (size_t)e)
                                   : tri_area(m2, v[0], v[1], v[2]));
  }
  return AQ_OK;
}

/* |mesh - expected| / expected; 0 when both are 0, +inf when only
 * expected is. */
static double relative_error(double mesh, double expected) {
  double diff = fabs(mesh - expected);
  return expected != 0.0 ? diff / fabs(expected) : diff == 0.0 ? 0.0 : INFINITY;
}

/* Step 5a: the report's figures from the sums. */
static void fill_report(const work *W, aq_layer_volume *V) {
  for (int32_t l = 0; l < W->nl; l++) {
    double ex = kval(&W->vol_exp[l]), me = kval(&W->vol_mesh[l]);
    V->expected[l] = ex;
    V->mesh[l] = me;
    V->bound[l] = AQ_LAYER_VOLUME_REL * fabs(ex) + 64.0 * DBL_EPSILON * W->vol_bnd[l];
    V->rel_error[l] = relative_error(me, ex);
    if (V->rel_error[l] > V->max_rel_error) V->max_rel_error = V->rel_error[l];
    int64_t ce = 0, cm = 0;
    for (int32_t g = W->lay_sub0[l]; g < W->lay_sub0[l + 1]; g++)
      ce += W->cells_exp[g], cm += W->cells_mesh[g];
    V->expected_cells[l] = ce > INT32_MAX ? INT32_MAX : (int32_t)ce;
    V->mesh_cells[l] = cm > INT32_MAX ? INT32_MAX : (int32_t)cm;
  }
  V->total_expected = kval(&W->tot_exp);
  V->total_mesh = kval(&W->tot_mesh);
  V->total_rel_error = relative_error(V->total_mesh, V->total_expected);
  if (V->total_rel_error > V->max_rel_error) V->max_rel_error = V->total_rel_error;
}

/* Step 5b: each layer's volume, each sublayer's cells and footprint, the
 * total volume, each within its bound.  AQ_ERR_INTERNAL naming the first
 * that is not. */
static aq_status compare(const work *W, const aq_layer_volume *V, const aq_model *md,
                         aq_diag *d) {
  const double eps = DBL_EPSILON;
  for (int32_t l = 0; l < W->nl; l++)
    if (!(fabs(V->mesh[l] - V->expected[l]) <= V->bound[l]))
      return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), md->layer_line[l],
                         "layer volume check: layer '%s': its cells hold a volume of %.12g, the "
                         "model's surfaces give %.12g (relative difference %.3e, bound %.3e)",
                         md->layer_name[l], V->mesh[l], V->expected[l], V->rel_error[l],
                         V->bound[l] / fmax(fabs(V->expected[l]), DBL_MIN));
  double abnd = 1e-12 * W->area2d + 16.0 * eps * W->area_bnd;
  for (int32_t g = 0; g < W->nsub; g++) {
    int32_t l = W->sub_lay[g];
    double ae = kval(&W->area_exp[g]), am = kval(&W->area_mesh[g]);
    if (W->cells_exp[g] != W->cells_mesh[g] || !(fabs(ae - am) <= abnd))
      return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), md->layer_line[l],
                         "layer volume check: layer '%s', sublayer %d: %lld cells over %.12g of "
                         "the 2D mesh, the columns with thickness there need %lld cells over "
                         "%.12g",
                         md->layer_name[l], (int)(g - W->lay_sub0[l]),
                         (long long)W->cells_mesh[g], am, (long long)W->cells_exp[g], ae);
  }
  double tb = AQ_LAYER_VOLUME_REL * fabs(V->total_expected) + 64.0 * eps * W->tot_bnd;
  if (!(fabs(V->total_mesh - V->total_expected) <= tb))
    return aq_diag_set(d, AQ_ERR_INTERNAL, mpath(md), 0,
                       "layer volume check: the cells hold a volume of %.12g, the model's top "
                       "and bottom surfaces enclose %.12g (relative difference %.3e)",
                       V->total_mesh, V->total_expected, V->total_rel_error);
  return AQ_OK;
}

aq_status aq_mesh3d_check_layers(const aq_mesh3d *m3, const aq_mesh2d *m2,
                                 const aq_model *md, aq_layer_volume *out, aq_diag *d) {
  if (out) memset(out, 0, sizeof *out);
  int32_t nsub = 0;
  aq_status st = check_arguments(m3, m2, md, &nsub, d);
  if (st != AQ_OK) return st;
  aq_layer_volume R = {0}, *V = out ? out : &R;
  work W;
  memset(&W, 0, sizeof W);
  W.nl = md->nlayers;
  W.nn = m2->nnodes;
  W.ne = m2->nelems;
  W.nsub = nsub;
  st = work_alloc(&W, V, md, d);
  if (st == AQ_OK) st = surfaces_at_nodes(&W, m2, md, d);
  if (st == AQ_OK) st = expect_columns(&W, V, m2, md, d);
  if (st == AQ_OK) {
    node_elements(&W, m2);
    st = check_nodes(&W, m3, m2, md, d);
  }
  if (st == AQ_OK) st = measure_cells(&W, m3, m2, md, d);
  if (st == AQ_OK) {
    fill_report(&W, V);
    st = compare(&W, V, md, d);
  }
  work_free(&W);
  if (!out) aq_layer_volume_free(&R);
  return st;
}
