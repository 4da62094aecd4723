/* aq_frame.c -- the model's own frame (see aq_frame.h for why). */
#include "aq_frame.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary_internal.h"
#include "aq_model_priv.h"

/* u rounded to a multiple of 2^-AQ_FRAME_BITS. */
static double snap_abs(double u) {
  return ldexp(nearbyint(ldexp(u, AQ_FRAME_BITS)), -AQ_FRAME_BITS);
}

/* h (> 0) rounded to AQ_FRAME_BITS significant bits. */
static double snap_rel(double h) {
  int e;
  double m = frexp(h, &e); /* h = m 2^e, m in [0.5, 1) */
  return ldexp(nearbyint(ldexp(m, AQ_FRAME_BITS)), e - AQ_FRAME_BITS);
}

/* Fill the view's coordinates and spacings for f's origin and scale. */
static void fill_view(const aq_model *m, aq_frame *f) {
  int snap = f->kind == AQ_FRAME_SNAPPED;
  for (int32_t i = 0; i < m->npoints; i++) {
    double u = (m->point_xy[2 * i] - f->x0) / f->scale;
    double v = (m->point_xy[2 * i + 1] - f->y0) / f->scale;
    double h = m->point_spacing[i] / f->scale;
    f->view.point_xy[2 * i] = snap ? snap_abs(u) : u;
    f->view.point_xy[2 * i + 1] = snap ? snap_abs(v) : v;
    f->view.point_spacing[i] = snap ? snap_rel(h) : h;
  }
  memcpy(f->view.loop_pts, m->loop_pts, sizeof(int32_t) * (size_t)m->loop_start[m->nloops]);
  if (m->nwells > 0) memcpy(f->view.well_domain, m->well_domain, sizeof(int32_t) * (size_t)m->nwells);
}

/* 1 if the view is as valid as the world model and means the same: the
 * geometric checks pass, and they neither reorient a loop nor move a well
 * to another domain. */
static int view_ok(const aq_model *m, aq_frame *f) {
  aq_diag scratch;
  if (aq_model_geom_check_(&f->view, m->path, &scratch) != AQ_OK) return 0;
  /* a gap between a point and an edge that the snapping could change by a
   * large share (a pinch: the mesh is made for the snapped gap and its
   * nodes go back to the exact one, which turns the corners across it) */
  double near = AQ_FRAME_NEAR * ldexp(1.0, -AQ_FRAME_BITS);
  if (f->kind == AQ_FRAME_SNAPPED && aq_model_geom_near_(&f->view, near) != 0) return 0;
  if (memcmp(f->view.loop_pts, m->loop_pts, sizeof(int32_t) * (size_t)m->loop_start[m->nloops]))
    return 0;
  return m->nwells == 0 ||
         !memcmp(f->view.well_domain, m->well_domain, sizeof(int32_t) * (size_t)m->nwells);
}

const char *aq_frame_kind_name(aq_frame_kind k) {
  switch (k) {
    case AQ_FRAME_SNAPPED: return "snapped";
    case AQ_FRAME_SCALED: return "scaled";
    case AQ_FRAME_WORLD: return "world";
  }
  return "unknown";
}

aq_status aq_frame_begin(const aq_model *m, int normalise, aq_frame *f, aq_diag *d) {
  memset(f, 0, sizeof *f);
  f->view = *m;
  f->view.point_xy = malloc(sizeof(double) * 2 * ((size_t)m->npoints + 1));
  f->view.point_spacing = malloc(sizeof(double) * ((size_t)m->npoints + 1));
  f->view.loop_pts = malloc(sizeof(int32_t) * ((size_t)m->loop_start[m->nloops] + 1));
  f->view.well_domain = malloc(sizeof(int32_t) * ((size_t)m->nwells + 1));
  if (!f->view.point_xy || !f->view.point_spacing || !f->view.loop_pts || !f->view.well_domain) {
    aq_frame_free(f);
    return aq_diag_set(d, AQ_ERR_NOMEM, m->path, 0, "out of memory");
  }
  double lo[2] = {INFINITY, INFINITY}, hi[2] = {-INFINITY, -INFINITY};
  for (int32_t i = 0; i < m->npoints; i++)
    for (int k = 0; k < 2; k++) {
      lo[k] = fmin(lo[k], m->point_xy[2 * i + k]);
      hi[k] = fmax(hi[k], m->point_xy[2 * i + k]);
    }
  double ext = fmax(hi[0] - lo[0], hi[1] - lo[1]);
  f->kind = AQ_FRAME_WORLD;
  f->x0 = 0.0;
  f->y0 = 0.0;
  f->scale = 1.0;
  if (normalise && isfinite(ext) && ext > 0.0) {
    f->x0 = lo[0];
    f->y0 = lo[1];
    f->scale = ext;
    for (int k = AQ_FRAME_SNAPPED; k <= AQ_FRAME_SCALED; k++) {
      f->kind = (aq_frame_kind)k;
      fill_view(m, f);
      if (view_ok(m, f)) return AQ_OK;
    }
    f->kind = AQ_FRAME_WORLD;
    f->x0 = 0.0;
    f->y0 = 0.0;
    f->scale = 1.0;
  }
  fill_view(m, f); /* x / 1 and h / 1 are exact: the world model itself */
  return AQ_OK;
}

static void to_world(const aq_frame *f, const double *u, double *x) {
  x[0] = f->x0 + f->scale * u[0];
  x[1] = f->y0 + f->scale * u[1];
}

void aq_frame_tag(const aq_frame *f, aq_boundary *b) {
  b->frame_origin[0] = f->x0;
  b->frame_origin[1] = f->y0;
  b->frame_scale = f->scale;
}

/* Parameter u of the frame spline fs mapped to the world spline ws:
 * linear between the data points' parameters (both pass through the same
 * data points, each at chord-length parameters of its own). */
static double remap_u(const aq_bspline *fs, const aq_bspline *ws, double u) {
  int32_t last = fs->ndata - 1 + fs->closed; /* (closed: the period end) */
  double base = 0.0;
  if (fs->closed) {
    double k = floor((u - fs->umin) / (fs->umax - fs->umin));
    u -= k * (fs->umax - fs->umin);
    base = k * (ws->umax - ws->umin);
  }
  int32_t lo = 0, hi = last;
  while (hi - lo > 1) {
    int32_t mid = (lo + hi) / 2;
    if (aq_bspline_param(fs, mid) <= u) lo = mid;
    else hi = mid;
  }
  double a = aq_bspline_param(fs, lo), b = aq_bspline_param(fs, lo + 1);
  double A = aq_bspline_param(ws, lo), B = aq_bspline_param(ws, lo + 1);
  if (u >= b) return base + B;
  return base + A + (b > a ? (u - a) / (b - a) : 0.0) * (B - A);
}

/* Build the world model's splines, map every curve parameter of b (nodes,
 * model points, edge ends) and of the mesh's curve nodes onto them, and
 * put them in b's segment geometry.  Out of memory: the frame's splines
 * stay (their control points mapped to world coordinates: the same curve
 * within the snapping). */
static void to_world(const aq_frame *f, const double *u, double *x);

static void world_splines(const aq_frame *f, const aq_model *m, aq_boundary *b, aq_mesh2d *mesh) {
  aq_bgeom *g = b->geom;
  aq_bspline **ws = calloc((size_t)g->ncurves + 1, sizeof *ws);
  int ok = ws != NULL;
  for (int32_t c = 0; ok && c < g->ncurves; c++) {
    if (!g->spline[c]) continue;
    int32_t c0 = m->curve_start[c], n = m->curve_start[c + 1] - c0;
    double *xy = malloc(2 * (size_t)n * sizeof *xy);
    ok = xy != NULL;
    for (int32_t i = 0; ok && i < n; i++) {
      xy[2 * i] = m->point_xy[2 * m->curve_pts[c0 + i]];
      xy[2 * i + 1] = m->point_xy[2 * m->curve_pts[c0 + i] + 1];
    }
    ok = ok && aq_bspline_create(xy, n, m->curve_pts[c0] == m->curve_pts[c0 + n - 1], &ws[c]) == AQ_OK;
    free(xy);
  }
  if (!ok) {
    for (int32_t c = 0; ws && c < g->ncurves; c++) aq_bspline_destroy(ws[c]);
    free(ws);
    for (int32_t c = 0; c < g->ncurves; c++) /* (an affine map keeps the parameters) */
      for (int32_t i = 0; g->spline[c] && i < g->spline[c]->ncp; i++)
        to_world(f, g->spline[c]->cp + 2 * i, g->spline[c]->cp + 2 * i);
    return;
  }
#define CURVE_OF(seg) ((seg) >= 0 && b->seg_curved[seg] ? b->seg_curve[seg] : -1)
  for (int32_t v = 0; v < b->nnodes; v++) {
    int32_t c = b->seg ? CURVE_OF(b->seg[v]) : -1;
    if (c >= 0) b->u[v] = remap_u(g->spline[c], ws[c], b->u[v]);
  }
  for (int32_t sg = 0; sg < g->nsegs; sg++) {
    int32_t c = CURVE_OF(sg);
    for (int32_t i = g->pt_start[sg]; c >= 0 && i < g->pt_start[sg + 1]; i++)
      g->pt_u[i] = remap_u(g->spline[c], ws[c], g->pt_u[i]);
  }
  for (int32_t e = 0; g->edge_u && e < b->nedges; e++) {
    int32_t c = CURVE_OF(b->edge_seg[e]);
    for (int k = 0; c >= 0 && k < 2; k++) g->edge_u[2 * e + k] = remap_u(g->spline[c], ws[c], g->edge_u[2 * e + k]);
  }
  for (int32_t v = 0; mesh && mesh->node_seg && v < mesh->nnodes; v++) {
    int32_t c = mesh->node_kind[v] == AQ_NODE_CURVE ? CURVE_OF(mesh->node_seg[v]) : -1;
    if (c >= 0) mesh->node_u[v] = remap_u(g->spline[c], ws[c], mesh->node_u[v]);
  }
#undef CURVE_OF
  for (int32_t c = 0; c < g->ncurves; c++) {
    if (!ws[c]) continue;
    aq_bspline_destroy(g->spline[c]);
    g->spline[c] = ws[c];
  }
  free(ws);
}

void aq_frame_restore(const aq_frame *f, const aq_model *m, aq_boundary *b, aq_mesh2d *mesh) {
  if (f->kind == AQ_FRAME_WORLD) return;
  double L = f->scale;
  b->frame_origin[0] = b->frame_origin[1] = 0.0;
  b->frame_scale = 1.0;
  /* 1. segment geometry: the world model's own splines replace the
   * frame's (snapping moved the frame's data points, and a curve node must
   * lie on the curve the model file defines), every curve parameter mapped
   * along; model points and their spacings come from the world model */
  aq_bgeom *g = b->geom;
  world_splines(f, m, b, mesh);
  for (int32_t i = 0; i < g->pt_start[g->nsegs]; i++) {
    int32_t p = g->pt_point[i];
    g->pt_xy[2 * i] = m->point_xy[2 * p];
    g->pt_xy[2 * i + 1] = m->point_xy[2 * p + 1];
    g->pt_h[i] = m->point_spacing[p];
    g->pt_s[i] *= L;
  }
  /* the feature-size limit's tables: lengths and spacings */
  if (g->lim_start)
    for (int32_t j = 0; j < g->lim_start[g->pt_start[g->nsegs]]; j++) {
      g->lim_s[j] *= L;
      g->lim_h[j] *= L;
    }
  for (int32_t p = 0; g->point_h && p < m->npoints; p++) g->point_h[p] *= L;
  /* 2. boundary nodes and wells */
  for (int32_t v = 0; v < b->nnodes; v++) {
    int32_t p = b->model_point ? b->model_point[v] : -1;
    /* (spacings scale: the feature-size limit may have lowered a model
     * point's below the model's) */
    b->spacing[v] *= L;
    if (b->spacing_model) b->spacing_model[v] *= L;
    if (p >= 0) {
      b->xy[2 * v] = m->point_xy[2 * p];
      b->xy[2 * v + 1] = m->point_xy[2 * p + 1];
      continue;
    }
    if (b->seg && b->u && b->seg[v] >= 0) aq_boundary_eval(b, b->seg[v], b->u[v], b->xy + 2 * v);
    else to_world(f, b->xy + 2 * v, b->xy + 2 * v);
  }
  for (int32_t w = 0; w < b->nwells; w++) {
    int32_t p = m->well_pt[w];
    b->well_xy[2 * w] = m->point_xy[2 * p];
    b->well_xy[2 * w + 1] = m->point_xy[2 * p + 1];
    if (b->well_spacing) b->well_spacing[w] *= L;
    if (b->well_spacing_model) b->well_spacing_model[w] *= L;
  }
  if (!mesh) return;
  /* 3. mesh nodes: fixed ones where the model has them, segment nodes on
   * the world segment at their parameter, the rest by the affine map */
  for (int32_t v = 0; v < mesh->nnodes; v++) {
    int kind = mesh->node_kind ? mesh->node_kind[v] : AQ_NODE_INTERIOR;
    const double *fixed = NULL;
    double hf = 0.0;
    if (kind == AQ_NODE_FIXED && v < mesh->nbnodes && v < b->nnodes) {
      fixed = b->xy + 2 * v;
      hf = b->spacing[v];
    } else if (kind == AQ_NODE_FIXED && v >= mesh->nbnodes && v < mesh->nbnodes + b->nwells) {
      fixed = b->well_xy + 2 * (v - mesh->nbnodes);
      hf = b->well_spacing ? b->well_spacing[v - mesh->nbnodes] : mesh->spacing[v] * L;
    }
    if (fixed) {
      mesh->xy[2 * v] = fixed[0];
      mesh->xy[2 * v + 1] = fixed[1];
      if (mesh->spacing) mesh->spacing[v] = hf;
      continue;
    }
    if ((kind == AQ_NODE_LINE || kind == AQ_NODE_CURVE) && mesh->node_seg && mesh->node_u &&
        mesh->node_seg[v] >= 0)
      aq_boundary_eval(b, mesh->node_seg[v], mesh->node_u[v], mesh->xy + 2 * v);
    else
      to_world(f, mesh->xy + 2 * v, mesh->xy + 2 * v);
    if (mesh->spacing) mesh->spacing[v] *= L;
  }
}

void aq_frame_free(aq_frame *f) {
  if (!f) return;
  free(f->view.point_xy);
  free(f->view.point_spacing);
  free(f->view.loop_pts);
  free(f->view.well_domain);
  memset(f, 0, sizeof *f);
}
