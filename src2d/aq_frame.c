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

void aq_frame_restore(const aq_frame *f, const aq_model *m, aq_boundary *b, aq_mesh2d *mesh) {
  if (f->kind == AQ_FRAME_WORLD) return;
  double L = f->scale;
  b->frame_origin[0] = b->frame_origin[1] = 0.0;
  b->frame_scale = 1.0;
  /* 1. segment geometry: splines are affine invariant, so mapping the
   * control points maps the curve and keeps its parameters; model points
   * and their spacings come from the world model itself */
  aq_bgeom *g = b->geom;
  for (int32_t c = 0; c < g->ncurves; c++) {
    aq_bspline *s = g->spline ? g->spline[c] : NULL;
    if (!s) continue;
    for (int32_t i = 0; i < s->ncp; i++) to_world(f, s->cp + 2 * i, s->cp + 2 * i);
  }
  for (int32_t i = 0; i < g->pt_start[g->nsegs]; i++) {
    int32_t p = g->pt_point[i];
    g->pt_xy[2 * i] = m->point_xy[2 * p];
    g->pt_xy[2 * i + 1] = m->point_xy[2 * p + 1];
    g->pt_h[i] = m->point_spacing[p];
    g->pt_s[i] *= L;
  }
  /* 2. boundary nodes and wells */
  for (int32_t v = 0; v < b->nnodes; v++) {
    int32_t p = b->model_point ? b->model_point[v] : -1;
    if (p >= 0) {
      b->xy[2 * v] = m->point_xy[2 * p];
      b->xy[2 * v + 1] = m->point_xy[2 * p + 1];
      b->spacing[v] = m->point_spacing[p];
      continue;
    }
    if (b->seg && b->u && b->seg[v] >= 0) aq_boundary_eval(b, b->seg[v], b->u[v], b->xy + 2 * v);
    else to_world(f, b->xy + 2 * v, b->xy + 2 * v);
    b->spacing[v] *= L;
  }
  for (int32_t w = 0; w < b->nwells; w++) {
    int32_t p = m->well_pt[w];
    b->well_xy[2 * w] = m->point_xy[2 * p];
    b->well_xy[2 * w + 1] = m->point_xy[2 * p + 1];
    if (b->well_spacing) b->well_spacing[w] = m->point_spacing[p];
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
