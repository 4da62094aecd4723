/* aq_svg_draw.c -- the map of the SVG picture (aq_svg_priv.h): elements,
 * domains filled from their boundary loops, outline and interfaces, and
 * the model's rivers, wells and fixed-head chains with their names. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_chain.h"
#include "aq_svg_priv.h"

/* A fixed palette of soft, distinguishable fill colours. */
static const char *const palette[] = {
    "#8dc8c0", "#f2c879", "#b7a8d9", "#ee9a8f", "#8fb4d6", "#f5b86c",
    "#b5d98a", "#f0bdd6", "#c9c9c9", "#c29ac6", "#c6e5bd", "#f7e58e"};
#define AQ_SVG_NPAL ((int)(sizeof palette / sizeof palette[0]))

const char *svg_domain_colour(int32_t dom) { return palette[dom % AQ_SVG_NPAL]; }

void svg_draw_elements(svg_out *o, const aq_mesh2d *m, const svg_groups *g, const uint8_t *keep,
                       double edge_px, double s, const char *prefix) {
  for (int32_t dom = 0; dom < m->ndomains; dom++) {
    int any = 0;
    for (int32_t i = g->start[dom]; i < g->start[dom + 1] && !any; i++)
      any = !keep || keep[g->order[i]];
    if (!any) continue;
    const char *col = svg_domain_colour(dom);
    if (edge_px > 0)
      svg_out_fmt(o, "<path id=\"%sdomain%d\" fill=\"%s\" stroke=\"#2b2b2b\" stroke-width=\"%.6g\" "
                     "stroke-linejoin=\"round\" d=\"", prefix, dom, col, edge_px / s);
    else
      svg_out_fmt(o, "<path id=\"%sdomain%d\" fill=\"%s\" stroke=\"none\" d=\"", prefix, dom, col);
    /* Relative moves between rounded integer positions: short and exact
     * (no drift).  After 'z' the current point is the polygon's first. */
    long long cx = 0, cy = 0;
    for (int32_t i = g->start[dom]; i < g->start[dom + 1]; i++) {
      if (keep && !keep[g->order[i]]) continue;
      const int32_t *c = m->conn + 4 * g->order[i];
      int nv = c[3] >= 0 ? 4 : 3;
      svg_out_str(o, "m");
      long long px = cx, py = cy;
      for (int j = 0; j < nv; j++) {
        long long qx = svg_fx(o, m->xy[2 * c[j]]), qy = svg_fx(o, m->xy[2 * c[j] + 1]);
        svg_out_fixed(o, qx - px, ',');
        svg_out_fixed(o, qy - py, j + 1 < nv ? ' ' : 'z');
        if (j == 0) { cx = qx; cy = qy; }
        px = qx;
        py = qy;
      }
    }
    svg_out_str(o, "\"/>\n");
  }
}

/* The closed loops of one domain's half-edges [lo, hi) (from/to nodes),
 * chained through head/nxt; used marks half-edges already drawn. */
static void emit_loops(svg_out *o, const aq_boundary *b, const int32_t *from, const int32_t *to,
                       int32_t lo, int32_t hi, int32_t *head, int32_t *nxt, uint8_t *used) {
  for (int32_t i = lo; i < hi; i++) {
    nxt[i] = head[from[i]];
    head[from[i]] = i;
  }
  for (int32_t i = lo; i < hi; i++) {
    if (used[i]) continue;
    int32_t cur = i, start = from[i];
    svg_out_str(o, "M");
    svg_out_num(o, b->xy[2 * start], ',');
    svg_out_num(o, b->xy[2 * start + 1], ' ');
    for (;;) {
      used[cur] = 1;
      int32_t v = to[cur];
      if (v == start) { svg_out_str(o, "z"); break; }
      svg_out_num(o, b->xy[2 * v], ',');
      svg_out_num(o, b->xy[2 * v + 1], ' ');
      int32_t j = head[v];
      while (j >= 0 && used[j]) j = nxt[j];
      if (j < 0) break; /* an open chain (not a valid boundary): drawn as far as it goes */
      cur = j;
    }
  }
  for (int32_t i = lo; i < hi; i++) head[from[i]] = -1;
}

aq_status svg_draw_domain_fills(svg_out *o, const aq_boundary *b, int32_t nd) {
  size_t nh = 2 * (size_t)b->nedges + 1;
  int32_t *cnt = calloc((size_t)nd + 2, sizeof *cnt), *head = malloc(((size_t)b->nnodes + 1) * sizeof *head);
  int32_t *from = malloc(nh * sizeof *from), *to = malloc(nh * sizeof *to);
  int32_t *nxt = malloc(nh * sizeof *nxt);
  uint8_t *used = calloc(nh, 1);
  aq_status st = cnt && head && from && to && nxt && used ? AQ_OK : AQ_ERR_NOMEM;
  if (!st) {
    /* half-edges with the domain on their left, grouped by domain */
    for (int32_t k = 0; k < b->nedges; k++) {
      if (b->edge_left[k] >= 0 && b->edge_left[k] < nd) cnt[b->edge_left[k] + 2]++;
      if (b->edge_right[k] >= 0 && b->edge_right[k] < nd) cnt[b->edge_right[k] + 2]++;
    }
    for (int32_t k = 0; k < nd; k++) cnt[k + 2] += cnt[k + 1];
    for (int32_t k = 0; k < b->nedges; k++) {
      int32_t a = b->edge[2 * k], c = b->edge[2 * k + 1], l = b->edge_left[k], r = b->edge_right[k];
      if (l >= 0 && l < nd) { from[cnt[l + 1]] = a; to[cnt[l + 1]++] = c; }
      if (r >= 0 && r < nd) { from[cnt[r + 1]] = c; to[cnt[r + 1]++] = a; }
    }
    for (int32_t v = 0; v < b->nnodes; v++) head[v] = -1;
    for (int32_t dom = 0; dom < nd; dom++) {
      if (cnt[dom] == cnt[dom + 1]) continue;
      svg_out_fmt(o, "<path id=\"domain%d\" fill=\"%s\" fill-rule=\"evenodd\" stroke=\"none\" d=\"",
                  dom, svg_domain_colour(dom));
      emit_loops(o, b, from, to, cnt[dom], cnt[dom + 1], head, nxt, used);
      svg_out_str(o, "\"/>\n");
    }
  }
  free(cnt);
  free(head);
  free(from);
  free(to);
  free(nxt);
  free(used);
  return st;
}

void svg_draw_bnd(svg_out *o, const aq_boundary *b, int interfaces, double px, double s,
                  const char *id, const double *win) {
  int any = 0;
  for (int32_t k = 0; k < b->nedges; k++) {
    if ((b->edge_right[k] >= 0) != interfaces) continue;
    if (win) {
      const double *p = b->xy + 2 * b->edge[2 * k], *q = b->xy + 2 * b->edge[2 * k + 1];
      if (fmax(p[0], q[0]) < win[0] || fmin(p[0], q[0]) > win[0] + win[2] ||
          fmax(p[1], q[1]) < win[1] || fmin(p[1], q[1]) > win[1] + win[2])
        continue;
    }
    if (!any)
      svg_out_fmt(o, "<path id=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.6g\" "
                     "stroke-linecap=\"round\" d=\"", id,
                  interfaces ? AQ_SVG_INTERFACE_COLOUR : AQ_SVG_OUTLINE_COLOUR, px / s);
    any = 1;
    const double *p = b->xy + 2 * b->edge[2 * k], *q = b->xy + 2 * b->edge[2 * k + 1];
    svg_out_str(o, "M");
    svg_out_num(o, p[0], ',');
    svg_out_num(o, p[1], ' ');
    svg_out_num(o, q[0], ',');
    svg_out_num(o, q[1], ' ');
  }
  if (any) svg_out_str(o, "\"/>\n");
}

/* A label at model position (x, y) along direction (dx, dy), kept upright,
 * with a white halo; `cls` names what it labels. */
static void label(svg_out *o, double x, double y, double dx, double dy, double s,
                  const char *colour, const char *cls, const char *name, const char *suffix) {
  double ang = atan2(-dy, dx) * (180.0 / 3.14159265358979323846); /* screen y is down */
  if (ang > 90) ang -= 180;
  if (ang < -90) ang += 180;
  double u = 1.0 / s;
  svg_out_fmt(o, "<text class=\"%s\" x=\"%.10g\" y=\"%.10g\" dy=\"%.6g\" text-anchor=\"middle\" "
                 "fill=\"%s\" stroke=\"white\" stroke-width=\"%.6g\" paint-order=\"stroke\" "
                 "transform=\"rotate(%.1f %.10g %.10g)\">",
              cls, x, -y, -6 * u, colour, 3 * u, ang, x, -y);
  svg_out_text(o, name);
  svg_out_text(o, suffix);
  svg_out_str(o, "</text>\n");
}

/* The model's rivers: one polyline each through its model points. */
static void draw_rivers(svg_out *o, const aq_model *md, double s, int labels) {
  for (int32_t r = 0; r < md->nrivers; r++) {
    int32_t a = md->river_start[r], b = md->river_start[r + 1];
    if (b - a < 2) continue;
    const double *xy = md->point_xy;
    if (labels) {
      int32_t k = a + (b - a - 1) / 2; /* the middle segment */
      const double *p = xy + 2 * md->river_pts[k], *q = xy + 2 * md->river_pts[k + 1];
      label(o, 0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), q[0] - p[0], q[1] - p[1], s,
            AQ_SVG_RIVER_COLOUR, "river-label", md->river_name[r], "");
      continue;
    }
    svg_out_fmt(o, "<path class=\"river\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.6g\" "
                   "stroke-linecap=\"round\" stroke-linejoin=\"round\" d=\"M",
                AQ_SVG_RIVER_COLOUR, 3.5 / s);
    for (int32_t k = a; k < b; k++) {
      svg_out_num(o, xy[2 * md->river_pts[k]], ',');
      svg_out_num(o, xy[2 * md->river_pts[k] + 1], k + 1 < b ? ' ' : '"');
    }
    svg_out_str(o, "/>\n");
  }
}

/* The fixed-head chains along the mesh's outline edges (aq_chain.h). */
static aq_status draw_heads(svg_out *o, const aq_model *md, const aq_mesh2d *m, double s,
                            int labels, aq_diag *d) {
  if (md->nboundaries == 0) return AQ_OK;
  int32_t *lines = NULL, *elems = NULL;
  int32_t *start = malloc(((size_t)md->nboundaries + 1) * sizeof *start);
  aq_status st = start ? aq_chain_edges(md, m, &lines, &elems, start, d)
                       : aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
  for (int32_t bi = 0; !st && bi < md->nboundaries; bi++) {
    int32_t a = start[bi], b = start[bi + 1];
    if (a == b) continue;
    if (labels) {
      int32_t k = a + (b - a) / 2;
      const double *p = m->xy + 2 * lines[2 * k], *q = m->xy + 2 * lines[2 * k + 1];
      char suffix[64];
      snprintf(suffix, sizeof suffix, " (head %g)", md->boundary_head[bi]);
      label(o, 0.5 * (p[0] + q[0]), 0.5 * (p[1] + q[1]), q[0] - p[0], q[1] - p[1], s,
            AQ_SVG_HEAD_COLOUR, "head-label", md->boundary_name[bi], suffix);
      continue;
    }
    svg_out_fmt(o, "<path class=\"fixed-head\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.6g\" "
                   "stroke-dasharray=\"%.6g %.6g\" d=\"", AQ_SVG_HEAD_COLOUR, 7 / s, 14 / s, 5 / s);
    for (int32_t k = a; k < b; k++) {
      const double *p = m->xy + 2 * lines[2 * k], *q = m->xy + 2 * lines[2 * k + 1];
      svg_out_str(o, "M");
      svg_out_num(o, p[0], ',');
      svg_out_num(o, p[1], ' ');
      svg_out_num(o, q[0], ',');
      svg_out_num(o, q[1], ' ');
    }
    svg_out_str(o, "\"/>\n");
  }
  free(start);
  free(lines);
  free(elems);
  return st;
}

/* Wells: a ringed dot and the point id. */
static void draw_wells(svg_out *o, const aq_model *md, double s) {
  double u = 1.0 / s;
  for (int32_t w = 0; w < md->nwells; w++) {
    double x = md->point_xy[2 * md->well_pt[w]], y = md->point_xy[2 * md->well_pt[w] + 1];
    svg_out_fmt(o, "<g class=\"well\"><circle cx=\"%.10g\" cy=\"%.10g\" r=\"%.6g\" fill=\"white\" "
                   "stroke=\"black\" stroke-width=\"%.6g\"/><circle cx=\"%.10g\" cy=\"%.10g\" "
                   "r=\"%.6g\" fill=\"black\"/>",
                x, -y, 6 * u, 2 * u, x, -y, 2.2 * u);
    svg_out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\" stroke=\"white\" stroke-width=\"%.6g\" "
                   "paint-order=\"stroke\">well %d</text></g>\n",
                x + 9 * u, -y + 4 * u, 3 * u, (int)md->point_id[md->well_pt[w]]);
  }
}

aq_status svg_draw_features(svg_out *o, const aq_model *md, const aq_mesh2d *m, double s,
                            aq_diag *d) {
  svg_out_str(o, "<g id=\"features\" transform=\"scale(1,-1)\">\n");
  draw_rivers(o, md, s, 0);
  aq_status st = draw_heads(o, md, m, s, 0, d);
  svg_out_str(o, "</g>\n<g id=\"labels\" font-family=\"sans-serif\" font-size=\"");
  svg_out_fmt(o, "%.6g\" font-style=\"italic\">\n", 13 / s);
  draw_rivers(o, md, s, 1);
  if (!st) st = draw_heads(o, md, m, s, 1, d);
  draw_wells(o, md, s);
  svg_out_str(o, "</g>\n");
  return st;
}
