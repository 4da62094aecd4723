/* aq_subdomain.c -- one domain's sub-boundary (see aq_subdomain_internal.h). */
#include "aq_subdomain_internal.h"

#include <stdlib.h>
#include <string.h>

/* malloc of n items (at least one, so that 0 items is not a failure). */
static void *take(size_t n, size_t size) { return malloc((n + 1) * size); }

/* Local numbers of the domain's loop nodes, in increasing global order.
 * Out: loc[g->nnodes] (-1: not the domain's), s->node_global, s->b's node
 * arrays. */
static aq_status gather_nodes(const aq_boundary *g, aq_subdomain *s, int32_t *loc) {
  aq_boundary *b = &s->b;
  for (int32_t v = 0; v < g->nnodes; v++) loc[v] = -1;
  for (int32_t l = g->domain_loop_start[s->dom]; l < g->domain_loop_start[s->dom + 1]; l++)
    for (int32_t i = g->loop_start[l]; i < g->loop_start[l + 1]; i++) loc[g->loop_nodes[i]] = 0;
  int32_t n = 0;
  for (int32_t v = 0; v < g->nnodes; v++) loc[v] = loc[v] == 0 ? n++ : -1;
  b->nnodes = n;
  s->node_global = take((size_t)n, sizeof(int32_t));
  b->xy = take(2 * (size_t)n, sizeof(double));
  b->spacing = take((size_t)n, sizeof(double));
  b->spacing_model = g->spacing_model ? take((size_t)n, sizeof(double)) : NULL;
  b->kind = take((size_t)n, 1);
  b->seg = take((size_t)n, sizeof(int32_t));
  b->u = take((size_t)n, sizeof(double));
  b->model_point = take((size_t)n, sizeof(int32_t));
  if (!s->node_global || !b->xy || !b->spacing || (g->spacing_model && !b->spacing_model) ||
      !b->kind || !b->seg || !b->u || !b->model_point)
    return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < g->nnodes; v++) {
    int32_t k = loc[v];
    if (k < 0) continue;
    s->node_global[k] = v;
    b->xy[2 * k] = g->xy[2 * v];
    b->xy[2 * k + 1] = g->xy[2 * v + 1];
    b->spacing[k] = g->spacing[v];
    if (b->spacing_model) b->spacing_model[k] = g->spacing_model[v];
    b->kind[k] = g->kind ? g->kind[v] : AQ_NODE_FIXED;
    b->seg[k] = g->seg ? g->seg[v] : -1;
    b->u[k] = g->u ? g->u[v] : 0.0;
    b->model_point[k] = g->model_point ? g->model_point[v] : -1;
  }
  return AQ_OK;
}

/* The domain's edges, the domain on their left.  loc: gather_nodes's. */
static aq_status gather_edges(const aq_boundary *g, aq_subdomain *s, const int32_t *loc) {
  aq_boundary *b = &s->b;
  int32_t n = 0, dom = s->dom;
  for (int32_t k = 0; k < g->nedges; k++) n += g->edge_left[k] == dom || g->edge_right[k] == dom;
  b->nedges = n;
  b->edge = take(2 * (size_t)n, sizeof(int32_t));
  b->edge_left = take((size_t)n, sizeof(int32_t));
  b->edge_seg = take((size_t)n, sizeof(int32_t));
  b->edge_right = take((size_t)n, sizeof(int32_t));
  if (!b->edge || !b->edge_left || !b->edge_seg || !b->edge_right) return AQ_ERR_NOMEM;
  n = 0;
  for (int32_t k = 0; k < g->nedges; k++) {
    int32_t L = g->edge_left[k], R = g->edge_right[k];
    if (L != dom && R != dom) continue;
    int flip = L != dom; /* the domain is on the right of a->b: b->a */
    b->edge[2 * n] = loc[g->edge[2 * k + flip]];
    b->edge[2 * n + 1] = loc[g->edge[2 * k + 1 - flip]];
    b->edge_left[n] = 0;
    b->edge_seg[n] = g->edge_seg[k];
    b->edge_right[n] = L == dom && R == dom ? 0 : -1; /* a line inside the domain has it on both sides */
    n++;
  }
  return AQ_OK;
}

/* The domain's loops, renumbered; and the segments' node lists in local
 * numbers (-1 for another domain's node). */
static aq_status gather_loops(const aq_boundary *g, aq_subdomain *s, const int32_t *loc) {
  aq_boundary *b = &s->b;
  int32_t l0 = g->domain_loop_start[s->dom], l1 = g->domain_loop_start[s->dom + 1];
  int32_t nl = l1 - l0, nln = g->loop_start[l1] - g->loop_start[l0];
  int32_t nsn = g->seg_node_start ? g->seg_node_start[g->nsegs] : 0;
  b->nloops = nl;
  b->domain_loop_start = take(2, sizeof(int32_t));
  b->loop_start = take((size_t)nl + 1, sizeof(int32_t));
  b->loop_nodes = take((size_t)nln, sizeof(int32_t));
  b->loop_kind = take((size_t)nl, 1);
  b->loop_parity_points = take((size_t)nl, sizeof(int32_t));
  b->seg_nodes = g->seg_nodes ? take((size_t)nsn, sizeof(int32_t)) : NULL;
  if (!b->domain_loop_start || !b->loop_start || !b->loop_nodes || !b->loop_kind ||
      !b->loop_parity_points || (g->seg_nodes && !b->seg_nodes))
    return AQ_ERR_NOMEM;
  b->domain_loop_start[0] = 0;
  b->domain_loop_start[1] = nl;
  for (int32_t l = 0; l <= nl; l++) b->loop_start[l] = g->loop_start[l0 + l] - g->loop_start[l0];
  for (int32_t i = 0; i < nln; i++) b->loop_nodes[i] = loc[g->loop_nodes[g->loop_start[l0] + i]];
  for (int32_t l = 0; l < nl; l++) {
    b->loop_kind[l] = g->loop_kind[l0 + l];
    b->loop_parity_points[l] = g->loop_parity_points ? g->loop_parity_points[l0 + l] : 0;
  }
  for (int32_t i = 0; b->seg_nodes && i < nsn; i++) b->seg_nodes[i] = loc[g->seg_nodes[i]];
  return AQ_OK;
}

static aq_status gather_wells(const aq_boundary *g, aq_subdomain *s) {
  aq_boundary *b = &s->b;
  int32_t n = 0;
  for (int32_t w = 0; w < g->nwells; w++) n += !g->well_domain || g->well_domain[w] == s->dom;
  b->nwells = n;
  b->well_xy = take(2 * (size_t)n, sizeof(double));
  b->well_spacing = take((size_t)n, sizeof(double));
  b->well_spacing_model = g->well_spacing_model ? take((size_t)n, sizeof(double)) : NULL;
  b->well_domain = take((size_t)n, sizeof(int32_t));
  s->well_global = take((size_t)n, sizeof(int32_t));
  if (!b->well_xy || !b->well_spacing || (g->well_spacing_model && !b->well_spacing_model) ||
      !b->well_domain || !s->well_global)
    return AQ_ERR_NOMEM;
  n = 0;
  for (int32_t w = 0; w < g->nwells; w++) {
    if (g->well_domain && g->well_domain[w] != s->dom) continue;
    s->well_global[n] = w;
    b->well_xy[2 * n] = g->well_xy[2 * w];
    b->well_xy[2 * n + 1] = g->well_xy[2 * w + 1];
    b->well_spacing[n] = g->well_spacing ? g->well_spacing[w] : g->spacing[0];
    if (b->well_spacing_model) b->well_spacing_model[n] = g->well_spacing_model[w];
    b->well_domain[n] = 0;
    n++;
  }
  return AQ_OK;
}

aq_status aq_subdomain_build(const aq_boundary *g, int32_t dom, aq_subdomain *s) {
  memset(s, 0, sizeof *s);
  s->dom = dom;
  aq_boundary *b = &s->b;
  b->ndomains = 1;
  b->spacing_grade = g->spacing_grade;
  /* segments, geometry, characteristic points: the whole's (global
   * segment indices), except seg_nodes (gather_loops) */
  b->nsegs = g->nsegs;
  b->seg_curved = g->seg_curved;
  b->seg_curve = g->seg_curve;
  b->seg_p0 = g->seg_p0;
  b->seg_p1 = g->seg_p1;
  b->seg_left = g->seg_left;
  b->seg_right = g->seg_right;
  b->seg_node_start = g->seg_node_start;
  b->seg_parity_points = g->seg_parity_points;
  b->geom = g->geom;
  b->nchar = g->nchar;
  b->char_points = g->char_points;
  b->frame_origin[0] = g->frame_origin[0];
  b->frame_origin[1] = g->frame_origin[1];
  b->frame_scale = g->frame_scale;
  int32_t *loc = take((size_t)g->nnodes, sizeof *loc);
  if (!loc) return AQ_ERR_NOMEM;
  aq_status st = gather_nodes(g, s, loc);
  if (!st) st = gather_edges(g, s, loc);
  if (!st) st = gather_loops(g, s, loc);
  if (!st) st = gather_wells(g, s);
  free(loc);
  return st;
}

void aq_subdomain_free(aq_subdomain *s) {
  if (!s) return;
  aq_boundary *b = &s->b;
  void *own[] = {b->xy, b->spacing, b->spacing_model, b->kind, b->seg, b->u, b->model_point,
                 b->edge, b->edge_left, b->edge_right, b->edge_seg, b->seg_nodes, b->domain_loop_start,
                 b->loop_start, b->loop_nodes, b->loop_kind, b->loop_parity_points,
                 b->well_xy, b->well_spacing, b->well_spacing_model, b->well_domain,
                 s->node_global, s->well_global};
  for (size_t i = 0; i < sizeof own / sizeof own[0]; i++) free(own[i]);
  memset(s, 0, sizeof *s);
}
