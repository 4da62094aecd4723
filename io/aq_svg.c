/* aq_svg.c -- the SVG map's page: layout, title, legend, scale bar, north
 * arrow, coordinate ticks and the inset of a big mesh (contract in
 * aq_svg.h; the map itself is drawn by aq_svg_draw.c). */
#include "aq_svg.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_atomic.h"
#include "aq_svg_priv.h"

/* Nominal sizes in pixels of the page (it scales to the window). */
#define AQ_SVG_MAP_PX 1200.0  /* longer side of the map                   */
#define AQ_SVG_PANEL_PX 400.0 /* legend panel right of the map            */
#define AQ_SVG_TITLE_PX 64.0  /* title band above                         */
#define AQ_SVG_FOOT_PX 70.0   /* ticks and scale bar below                 */
#define AQ_SVG_ROW_PX 20.0    /* one legend row                           */
#define AQ_SVG_INSET_PX 360.0 /* side of the inset of a big mesh          */
#define AQ_SVG_MAX_ROWS 40    /* domains listed; the rest are counted     */

/* The page in model units (viewBox; y is down on the page: y_page = -y). */
typedef struct page {
  double s;                      /* nominal pixels per model unit  */
  double x0, x1, y0, y1;         /* the map's extent, padded       */
  double vx, vy, vw, vh;         /* viewBox                        */
  double unit_len;               /* scale bar and tick step        */
  const char *unit;              /* its unit's abbreviation        */
} page;

/* A round length (1, 2 or 5 times a power of ten) near a fifth of w. */
static double round_length(double w) {
  double t = w / 5, p = pow(10.0, floor(log10(t)));
  return t >= 5 * p ? 5 * p : t >= 2 * p ? 2 * p : p;
}

static const char *unit_abbrev(const aq_model *md) {
  if (!md || !md->units) return "m";
  if (!strcmp(md->units, "feet")) return "ft";
  if (!strcmp(md->units, "centimetres") || !strcmp(md->units, "centimeters")) return "cm";
  return "m";
}

/* ---------------------------------------------------------------------------
 * Checks and counts
 * ------------------------------------------------------------------------- */

static aq_status validate(const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                          aq_diag *d) {
  for (int32_t e = 0; e < m->nelems; e++) {
    int nv = m->conn[4 * e + 3] >= 0 ? 4 : 3;
    if (m->elem_domain[e] < 0 || m->elem_domain[e] >= m->ndomains)
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "element %d has domain %d outside [0, %d)",
                         e, m->elem_domain[e], m->ndomains);
    for (int j = 0; j < nv; j++)
      if (m->conn[4 * e + j] < 0 || m->conn[4 * e + j] >= m->nnodes)
        return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "element %d has node %d outside [0, %d)",
                           e, m->conn[4 * e + j], m->nnodes);
  }
  if (md && md->ndomains != m->ndomains)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "model has %d domains, mesh %d",
                       (int)md->ndomains, (int)m->ndomains);
  if (b && ((b->nnodes > 0 && !b->xy) ||
            (b->nedges > 0 && (!b->edge || !b->edge_left || !b->edge_right))))
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "boundary arrays missing");
  if (b)
    for (int32_t k = 0; k < b->nedges; k++)
      if (b->edge[2 * k] < 0 || b->edge[2 * k] >= b->nnodes || b->edge[2 * k + 1] < 0 ||
          b->edge[2 * k + 1] >= b->nnodes)
        return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "boundary edge %d has a bad node", k);
  return AQ_OK;
}

/* Elements grouped by domain, and each domain's triangles and quads. */
static void group(const aq_mesh2d *m, svg_groups *g, int32_t *ntri, int32_t *nquad) {
  for (int32_t e = 0; e < m->nelems; e++) {
    int32_t dom = m->elem_domain[e];
    g->start[dom + 1]++;
    if (m->conn[4 * e + 3] >= 0) nquad[dom]++;
    else ntri[dom]++;
  }
  for (int32_t k = 0; k < m->ndomains; k++) g->start[k + 1] += g->start[k];
  for (int32_t e = 0; e < m->nelems; e++) g->order[g->start[m->elem_domain[e]]++] = e;
  for (int32_t k = m->ndomains; k > 0; k--) g->start[k] = g->start[k - 1];
  g->start[0] = 0;
}

/* Bounding box of the mesh nodes and boundary nodes. */
static void bbox(const aq_mesh2d *m, const aq_boundary *b, double box[4]) {
  box[0] = box[2] = INFINITY;
  box[1] = box[3] = -INFINITY;
  for (int pass = 0; pass < 2; pass++) {
    const double *xy = pass ? (b ? b->xy : NULL) : m->xy;
    int32_t n = pass ? (b ? b->nnodes : 0) : m->nnodes;
    for (int32_t v = 0; v < n; v++) {
      box[0] = fmin(box[0], xy[2 * v]);
      box[1] = fmax(box[1], xy[2 * v]);
      box[2] = fmin(box[2], xy[2 * v + 1]);
      box[3] = fmax(box[3], xy[2 * v + 1]);
    }
  }
  if (!(box[0] <= box[1])) box[0] = box[1] = box[2] = box[3] = 0;
}

/* ---------------------------------------------------------------------------
 * Page furniture: title, ticks, scale bar, north arrow
 * ------------------------------------------------------------------------- */

static void draw_title(svg_out *o, const page *p, const aq_mesh2d *m, const char *title,
                       const char *crs) {
  double u = 1 / p->s;
  svg_out_str(o, "<title>");
  svg_out_text(o, title);
  svg_out_str(o, "</title>\n");
  svg_out_fmt(o, "<text id=\"title\" x=\"%.10g\" y=\"%.10g\" font-family=\"sans-serif\" "
                 "font-size=\"%.6g\" font-weight=\"bold\">", p->x0, p->vy + 30 * u, 24 * u);
  svg_out_text(o, title);
  svg_out_fmt(o, "</text>\n<text id=\"subtitle\" x=\"%.10g\" y=\"%.10g\" font-family=\"sans-serif\" "
                 "font-size=\"%.6g\" fill=\"#333\">%d nodes, %d elements, %d domains; CRS: ",
              p->x0, p->vy + 52 * u, 14 * u, (int)m->nnodes, (int)m->nelems, (int)m->ndomains);
  if (crs && *crs) svg_out_text(o, crs);
  else svg_out_str(o, "unknown (model coordinates)");
  svg_out_fmt(o, "; units: %s</text>\n", p->unit);
}

/* Frame of the map with coordinate ticks every unit_len. */
static void draw_ticks(svg_out *o, const page *p) {
  double u = 1 / p->s, L = p->unit_len;
  svg_out_fmt(o, "<g id=\"ticks\" font-family=\"sans-serif\" font-size=\"%.6g\" fill=\"#444\">\n"
                 "<rect x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.10g\" fill=\"none\" "
                 "stroke=\"#888\" stroke-width=\"%.6g\"/>\n",
              11 * u, p->x0, -p->y1, p->x1 - p->x0, p->y1 - p->y0, u);
  for (double x = ceil(p->x0 / L) * L; x <= p->x1; x += L)
    svg_out_fmt(o, "<path d=\"M%.10g %.10gv%.6g\" stroke=\"#888\" stroke-width=\"%.6g\"/>"
                   "<text x=\"%.10g\" y=\"%.10g\" text-anchor=\"middle\">%.10g</text>\n",
                x, -p->y0, 6 * u, u, x, -p->y0 + 18 * u, x);
  for (double y = ceil(p->y0 / L) * L; y <= p->y1; y += L)
    svg_out_fmt(o, "<path d=\"M%.10g %.10gh%.6g\" stroke=\"#888\" stroke-width=\"%.6g\"/>"
                   "<text x=\"%.10g\" y=\"%.10g\" text-anchor=\"end\">%.10g</text>\n",
                p->x0, -y, -6 * u, u, p->x0 - 8 * u, -y + 4 * u, y);
  svg_out_str(o, "</g>\n");
}

static void draw_scale_bar(svg_out *o, const page *p) {
  double u = 1 / p->s, L = p->unit_len, x = p->x0, y = -p->y0 + 34 * u, h = 8 * u;
  char len[64];
  if (!strcmp(p->unit, "m") && L >= 1000) snprintf(len, sizeof len, "%g km", L / 1000);
  else snprintf(len, sizeof len, "%g %s", L, p->unit);
  svg_out_fmt(o, "<g id=\"scalebar\" font-family=\"sans-serif\" font-size=\"%.6g\">\n"
                 "<rect x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.6g\" fill=\"black\"/>"
                 "<rect x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.6g\" fill=\"white\" "
                 "stroke=\"black\" stroke-width=\"%.6g\"/>\n",
              13 * u, x, y, L / 2, h, x + L / 2, y, L / 2, h, u);
  svg_out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\">0</text><text id=\"scalebar-length\" "
                 "x=\"%.10g\" y=\"%.10g\" text-anchor=\"middle\">%s</text></g>\n",
              x, y + h + 16 * u, x + L, y + h + 16 * u, len);
}

static void draw_north(svg_out *o, const page *p, const char *crs) {
  double u = 1 / p->s, x = p->x1 - 30 * u, y = -p->y1 + 20 * u;
  svg_out_fmt(o, "<g id=\"north\" font-family=\"sans-serif\" text-anchor=\"middle\">"
                 "<path d=\"M%.10g %.10gl%.6g %.6gl%.6g %.6gl%.6g %.6gz\" fill=\"black\"/>"
                 "<text x=\"%.10g\" y=\"%.10g\" font-size=\"%.6g\" font-weight=\"bold\">N</text>"
                 "<text x=\"%.10g\" y=\"%.10g\" font-size=\"%.6g\">%s</text></g>\n",
              x, y + 20 * u, -9 * u, 22 * u, 9 * u, -7 * u, 9 * u, 7 * u, x, y + 16 * u,
              14 * u, x, y + 60 * u, 10 * u, crs && *crs ? "" : "(+y)");
}

/* ---------------------------------------------------------------------------
 * Legend
 * ------------------------------------------------------------------------- */

/* One symbol row: a short line of the colour, then the text. */
static void legend_line(svg_out *o, double x, double y, double u, const char *cls,
                        const char *colour, double width_px, const char *dash, const char *text,
                        const char *suffix) {
  svg_out_fmt(o, "<g class=\"%s\"><path d=\"M%.10g %.10gh%.6g\" stroke=\"%s\" stroke-width=\"%.6g\"%s/>"
                 "<text x=\"%.10g\" y=\"%.10g\">", cls, x, y - 5 * u, 22 * u, colour, width_px * u,
              dash, x + 30 * u, y);
  svg_out_text(o, text);
  svg_out_text(o, suffix);
  svg_out_str(o, "</text></g>\n");
}

/* The domains' rows; returns the y below them. */
static double legend_domains(svg_out *o, const aq_mesh2d *m, const aq_model *md,
                             const int32_t *ntri, const int32_t *nquad, double x, double y,
                             double u) {
  int rows = m->ndomains < AQ_SVG_MAX_ROWS ? m->ndomains : AQ_SVG_MAX_ROWS;
  for (int i = 0; i < rows; i++, y += AQ_SVG_ROW_PX * u) {
    svg_out_fmt(o, "<g class=\"legend-domain\"><rect x=\"%.10g\" y=\"%.10g\" width=\"%.6g\" "
                   "height=\"%.6g\" fill=\"%s\" stroke=\"#333\" stroke-width=\"%.6g\"/>"
                   "<text x=\"%.10g\" y=\"%.10g\"><tspan class=\"name\" font-weight=\"bold\">",
                x, y - 12 * u, 22 * u, 14 * u, svg_domain_colour(i), 0.5 * u, x + 30 * u, y);
    if (md) svg_out_text(o, md->domain_name[i]);
    else svg_out_fmt(o, "domain %d", i);
    svg_out_str(o, "</tspan><tspan>");
    if (md) svg_out_fmt(o, "  material %d,", (int)md->domain_material[i]);
    if (ntri[i] && nquad[i]) svg_out_fmt(o, " %d triangles, %d quads", ntri[i], nquad[i]);
    else if (ntri[i]) svg_out_fmt(o, " %d triangles", ntri[i]);
    else svg_out_fmt(o, " %d quads", nquad[i]);
    svg_out_str(o, "</tspan></text></g>\n");
  }
  if (m->ndomains > rows) {
    svg_out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\">... and %d more domains</text>\n", x, y,
                (int)(m->ndomains - rows));
    y += AQ_SVG_ROW_PX * u;
  }
  return y;
}

/* The legend in the panel at (x, y); returns the y below it. */
static double draw_legend(svg_out *o, const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                          const int32_t *ntri, const int32_t *nquad, int big, double x, double y,
                          double u) {
  svg_out_fmt(o, "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"%.6g\">\n"
                 "<text x=\"%.10g\" y=\"%.10g\" font-weight=\"bold\" font-size=\"%.6g\">Domains</text>\n",
              13 * u, x, y, 15 * u);
  y = legend_domains(o, m, md, ntri, nquad, x, y + 24 * u, u);
  y += 8 * u;
  if (b) {
    legend_line(o, x, y, u, "legend-outline", AQ_SVG_OUTLINE_COLOUR, 1.6, "", "outline", "");
    y += AQ_SVG_ROW_PX * u;
    legend_line(o, x, y, u, "legend-interface", AQ_SVG_INTERFACE_COLOUR, 2.6, "",
                "interface between domains", "");
    y += AQ_SVG_ROW_PX * u;
  }
  for (int32_t r = 0; md && r < md->nrivers && r < 1; r++, y += AQ_SVG_ROW_PX * u)
    legend_line(o, x, y, u, "legend-river", AQ_SVG_RIVER_COLOUR, 3.5, "", "river (named on the map)", "");
  for (int32_t bi = 0; md && bi < md->nboundaries; bi++, y += AQ_SVG_ROW_PX * u) {
    char suffix[80];
    snprintf(suffix, sizeof suffix, ": fixed head %g %s", md->boundary_head[bi], unit_abbrev(md));
    char dash[64];
    snprintf(dash, sizeof dash, " stroke-dasharray=\"%.6g %.6g\"", 8 * u, 3 * u);
    legend_line(o, x, y, u, "legend-head", AQ_SVG_HEAD_COLOUR, 6, dash, md->boundary_name[bi], suffix);
  }
  if (md && md->nwells > 0) {
    svg_out_fmt(o, "<g class=\"legend-well\"><circle cx=\"%.10g\" cy=\"%.10g\" r=\"%.6g\" fill=\"white\" "
                   "stroke=\"black\" stroke-width=\"%.6g\"/><text x=\"%.10g\" y=\"%.10g\">well "
                   "(model point id)</text></g>\n", x + 11 * u, y - 5 * u, 6 * u, 2 * u, x + 30 * u, y);
    y += AQ_SVG_ROW_PX * u;
  }
  if (big) {
    svg_out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\" fill=\"#333\">%d elements are too small to see here:</text>"
                   "<text x=\"%.10g\" y=\"%.10g\" fill=\"#333\">the domains are filled, elements shown "
                   "in the inset</text>\n", x, y + 6 * u, (int)m->nelems, x, y + 6 * u + 16 * u);
    y += 2 * AQ_SVG_ROW_PX * u + 6 * u;
  }
  svg_out_str(o, "</g>\n");
  return y;
}

/* ---------------------------------------------------------------------------
 * The inset of a big mesh
 * ------------------------------------------------------------------------- */

/* The k-th smallest of a[0..n) (0-based), by quickselect with the median
 * of three as pivot (reorders a): linear on average where a full sort of
 * every element's distance took most of the map's time on big meshes. */
static double kth_smallest(double *a, int32_t n, int32_t k) {
  int32_t lo = 0, hi = n - 1;
  while (lo < hi) {
    int32_t mid = lo + (hi - lo) / 2;
    double x = a[lo], y = a[mid], z = a[hi];
    double piv = x < y ? (y < z ? y : (x < z ? z : x)) : (x < z ? x : (y < z ? z : y));
    int32_t i = lo, j = hi;
    while (i <= j) {
      while (a[i] < piv) i++;
      while (a[j] > piv) j--;
      if (i <= j) {
        double t = a[i];
        a[i++] = a[j];
        a[j--] = t;
      }
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return a[k];
  }
  return a[k];
}

/* A square window holding about AQ_SVG_INSET_ELEMS element centres around
 * the first well, else the model point of smallest spacing, else the
 * middle (counted, not estimated: spacing is often finest there).
 * AQ_ERR_NOMEM. */
static aq_status inset_window(const aq_mesh2d *m, const aq_model *md, const double box[4],
                              double win[3]) {
  double cx = 0.5 * (box[0] + box[1]), cy = 0.5 * (box[2] + box[3]);
  int32_t at = -1;
  if (md && md->nwells > 0) at = md->well_pt[0];
  for (int32_t i = 0; md && md->nwells == 0 && i < md->npoints; i++)
    if (at < 0 || md->point_spacing[i] < md->point_spacing[at]) at = i;
  if (at >= 0) { cx = md->point_xy[2 * at]; cy = md->point_xy[2 * at + 1]; }
  double *dist = malloc(((size_t)m->nelems + 1) * sizeof *dist);
  if (!dist) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    int nv = c[3] >= 0 ? 4 : 3;
    double x = 0, y = 0;
    for (int j = 0; j < nv; j++) {
      x += m->xy[2 * c[j]] / nv;
      y += m->xy[2 * c[j] + 1] / nv;
    }
    dist[e] = fmax(fabs(x - cx), fabs(y - cy));
  }
  int32_t k = m->nelems < AQ_SVG_INSET_ELEMS ? m->nelems - 1 : AQ_SVG_INSET_ELEMS - 1;
  double dk = k >= 0 ? kth_smallest(dist, m->nelems, k) : 0;
  double side = fmin(2 * dk, fmin(box[1] - box[0], box[3] - box[2]));
  free(dist);
  if (!(side > 0)) side = fmax(box[1] - box[0], box[3] - box[2]);
  win[0] = fmax(box[0], fmin(cx - side / 2, box[1] - side));
  win[1] = fmax(box[2], fmin(cy - side / 2, box[3] - side));
  win[2] = side;
  return AQ_OK;
}

/* keep[e] = 1 for elements whose box meets the window. */
static void inset_keep(const aq_mesh2d *m, const double win[3], uint8_t *keep) {
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *c = m->conn + 4 * e;
    int nv = c[3] >= 0 ? 4 : 3, in_x = 0, in_y = 0, lo_x = 0, lo_y = 0;
    for (int j = 0; j < nv; j++) {
      double x = m->xy[2 * c[j]], y = m->xy[2 * c[j] + 1];
      lo_x |= x <= win[0] + win[2] ? 1 : 0;
      in_x |= x >= win[0] ? 1 : 0;
      lo_y |= y <= win[1] + win[2] ? 1 : 0;
      in_y |= y >= win[1] ? 1 : 0;
    }
    keep[e] = (uint8_t)(lo_x && in_x && lo_y && in_y);
  }
}

/* The inset at page position (x, y) and its window marked on the map. */
static void draw_inset(svg_out *o, const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                       const svg_groups *g, const uint8_t *keep, const double win[3], double amax,
                       double s, double x, double y) {
  double u = 1 / s, S = AQ_SVG_INSET_PX * u, si = AQ_SVG_INSET_PX / win[2];
  svg_out_fmt(o, "<rect id=\"inset-window\" x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.10g\" "
                 "fill=\"none\" stroke=\"black\" stroke-width=\"%.6g\" stroke-dasharray=\"%.6g %.6g\"/>\n",
              win[0], -(win[1] + win[2]), win[2], win[2], 2 * u, 6 * u, 3 * u);
  svg_out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\" font-family=\"sans-serif\" font-size=\"%.6g\">"
                 "Inset (dashed square): the elements, %.3gx zoom</text>\n",
              x, y - 8 * u, 13 * u, si / s);
  svg_out_fmt(o, "<svg id=\"inset\" x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.10g\" "
                 "viewBox=\"%.12g %.12g %.12g %.12g\" overflow=\"hidden\">\n"
                 "<rect x=\"%.12g\" y=\"%.12g\" width=\"%.12g\" height=\"%.12g\" fill=\"white\"/>\n"
                 "<g transform=\"scale(1,-1)\">\n",
              x, y, S, S, win[0], -(win[1] + win[2]), win[2], win[2], win[0],
              -(win[1] + win[2]), win[2], win[2]);
  svg_out_set_precision(o, si, amax);
  svg_draw_elements(o, m, g, keep, 0.6, si, "inset-");
  if (b) {
    svg_draw_bnd(o, b, 0, 1.6, si, "inset-outer", win);
    svg_draw_bnd(o, b, 1, 2.6, si, "inset-interfaces", win);
  }
  for (int32_t w = 0; md && w < md->nwells; w++) /* wells, as on the map */
    svg_out_fmt(o, "<circle cx=\"%.12g\" cy=\"%.12g\" r=\"%.6g\" fill=\"white\" stroke=\"black\" "
                   "stroke-width=\"%.6g\"/>\n", md->point_xy[2 * md->well_pt[w]],
                md->point_xy[2 * md->well_pt[w] + 1], 5 / si, 2 / si);
  svg_out_set_precision(o, s, amax);
  svg_out_fmt(o, "</g></svg>\n<rect x=\"%.10g\" y=\"%.10g\" width=\"%.10g\" height=\"%.10g\" "
                 "fill=\"none\" stroke=\"black\" stroke-width=\"%.6g\"/>\n", x, y, S, S, u);
}

/* ---------------------------------------------------------------------------
 * The document
 * ------------------------------------------------------------------------- */

/* The page around the map extent box (padded) with room for the panel. */
static void layout(page *p, const double box[4], const aq_model *md, double panel_px) {
  double w = box[1] - box[0], h = box[3] - box[2], big = fmax(w, h);
  if (!(big > 0)) big = 1;
  double pad = 0.03 * big;
  p->x0 = box[0] - pad;
  p->x1 = box[1] + pad;
  p->y0 = box[2] - pad;
  p->y1 = box[3] + pad;
  p->s = AQ_SVG_MAP_PX / fmax(p->x1 - p->x0, p->y1 - p->y0);
  double u = 1 / p->s, left = 70 * u;
  p->vx = p->x0 - left;
  p->vy = -p->y1 - AQ_SVG_TITLE_PX * u;
  p->vw = left + (p->x1 - p->x0) + 30 * u + AQ_SVG_PANEL_PX * u;
  p->vh = fmax((p->y1 - p->y0) + AQ_SVG_FOOT_PX * u, panel_px * u) + AQ_SVG_TITLE_PX * u;
  /* ticks and scale bar: a round length near a fifth of the shorter side */
  double shorter = w > 0 && h > 0 ? fmin(w, h) : fmax(w, h) > 0 ? fmax(w, h) : 1;
  p->unit_len = round_length(1.25 * shorter);
  p->unit = unit_abbrev(md);
}

/* The panel's height in pixels (legend and inset), to size the page. */
static double panel_height(const aq_mesh2d *m, const aq_boundary *b, const aq_model *md, int big) {
  int rows = m->ndomains < AQ_SVG_MAX_ROWS ? m->ndomains : AQ_SVG_MAX_ROWS + 1;
  if (b) rows += 2;
  if (md) rows += (md->nrivers > 0) + md->nboundaries + (md->nwells > 0);
  return 40 + rows * AQ_SVG_ROW_PX + (big ? 2 * AQ_SVG_ROW_PX + 40 + AQ_SVG_INSET_PX : 0);
}

/* Everything after the header: map, features, furniture, legend, inset. */
static aq_status draw_page(svg_out *o, const page *p, const aq_mesh2d *m, const aq_boundary *b,
                           const aq_model *md, const aq_svg_opts *op, const svg_groups *g,
                           const int32_t *ntri, const int32_t *nquad, const double box[4],
                           uint8_t *keep, double amax, const char *title, aq_diag *d) {
  int big = keep != NULL;
  double s = p->s, u = 1 / s, w = box[1] - box[0], h = box[3] - box[2];
  svg_out_fmt(o, "<rect x=\"%.12g\" y=\"%.12g\" width=\"%.12g\" height=\"%.12g\" fill=\"white\"/>\n",
              p->vx, p->vy, p->vw, p->vh);
  svg_out_str(o, "<g id=\"map\" transform=\"scale(1,-1)\">\n");
  aq_status st = AQ_OK;
  if (big) {
    st = svg_draw_domain_fills(o, b, m->ndomains);
  } else {
    /* thin element edges, dropped when elements are about a pixel small */
    double big_side = fmax(w, h) > 0 ? fmax(w, h) : 1;
    double elem_px = m->nelems > 0 ? sqrt(fmax(w * h, big_side * big_side * 1e-6) / m->nelems) * s : 0;
    svg_draw_elements(o, m, g, NULL, elem_px < 1.5 ? 0 : fmin(0.6, 0.08 * elem_px), s, "");
  }
  if (b) {
    svg_draw_bnd(o, b, 0, 1.6, s, "outer", NULL);
    svg_draw_bnd(o, b, 1, 2.6, s, "interfaces", NULL);
  }
  svg_out_str(o, "</g>\n");
  if (!st && md) st = svg_draw_features(o, md, m, s, d);
  if (st) return st == AQ_ERR_NOMEM ? aq_diag_set(d, st, NULL, 0, "out of memory") : st;
  draw_ticks(o, p);
  draw_north(o, p, op->crs);
  draw_scale_bar(o, p);
  draw_title(o, p, m, title, op->crs);
  double px = p->x1 + 30 * u, py = p->vy + (AQ_SVG_TITLE_PX + 20) * u;
  py = draw_legend(o, m, b, md, ntri, nquad, big, px, py, u);
  if (big) {
    double win[3];
    if (inset_window(m, md, box, win)) return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
    inset_keep(m, win, keep);
    draw_inset(o, m, b, md, g, keep, win, amax, s, px, py + 30 * u);
  }
  return AQ_OK;
}

/* The file name of a path (after its last '/'). */
static const char *base_name(const char *path) {
  const char *slash = path ? strrchr(path, '/') : NULL;
  return slash ? slash + 1 : path;
}

/* Write the whole document to f.  AQ_ERR_NOMEM with d naming path. */
static aq_status write_svg(FILE *f, const aq_mesh2d *m, const aq_boundary *b, const aq_model *md,
                           const aq_svg_opts *op, const char *path, aq_diag *d) {
  double box[4];
  bbox(m, b, box);
  int32_t detail_max = op->detail_max > 0 ? op->detail_max : AQ_SVG_DETAIL_MAX;
  int big = b && m->nelems > detail_max;
  page p;
  layout(&p, box, md, panel_height(m, b, md, big));
  double amax = fmax(fmax(fabs(p.x0), fabs(p.x1)), fmax(fabs(p.y0), fabs(p.y1)));
  const char *title = op->title ? op->title : md && md->path ? base_name(md->path) : "aqmesh";

  svg_out *o = malloc(sizeof *o);
  svg_groups g = {malloc(((size_t)m->nelems + 1) * sizeof(int32_t)),
                  calloc((size_t)m->ndomains + 1, sizeof(int32_t))};
  int32_t *ntri = calloc((size_t)m->ndomains + 1, sizeof *ntri);
  int32_t *nquad = calloc((size_t)m->ndomains + 1, sizeof *nquad);
  uint8_t *keep = big ? malloc((size_t)m->nelems) : NULL;
  aq_status st = o && g.order && g.start && ntri && nquad && (keep || !big) ? AQ_OK : AQ_ERR_NOMEM;
  if (!st) {
    o->f = f;
    o->n = 0;
    svg_out_set_precision(o, p.s, amax);
    group(m, &g, ntri, nquad);
    svg_out_fmt(o, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                   "<svg xmlns=\"http://www.w3.org/2000/svg\" viewBox=\"%.12g %.12g %.12g %.12g\" "
                   "preserveAspectRatio=\"xMidYMid meet\">\n", p.vx, p.vy, p.vw, p.vh);
    st = draw_page(o, &p, m, b, md, op, &g, ntri, nquad, box, keep, amax, title, d);
    svg_out_str(o, "</svg>\n");
    svg_out_flush(o);
  }
  free(o);
  free(g.order);
  free(g.start);
  free(ntri);
  free(nquad);
  free(keep);
  if (st == AQ_ERR_NOMEM) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory while writing the picture");
  return st;
}

/* ---------------------------------------------------------------------------
 * Entry points
 * ------------------------------------------------------------------------- */

aq_svg_opts aq_svg_opts_default(void) {
  aq_svg_opts o = {NULL, NULL, AQ_SVG_DETAIL_MAX};
  return o;
}

aq_status aq_svg_write_map(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                           const aq_model *md, const aq_svg_opts *o, aq_diag *d) {
  aq_diag_clear(d);
  if (!path || !m || m->ndomains < 0 || m->nnodes < 0 || m->nelems < 0 ||
      (m->nnodes > 0 && !m->xy) || (m->nelems > 0 && (!m->conn || !m->elem_domain)))
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "invalid arguments to aq_svg_write");
  aq_status st = validate(m, bnd, md, d);
  if (st != AQ_OK) return st;
  aq_svg_opts def = aq_svg_opts_default();
  if (!o) o = &def;

  aq_atomic a;
  st = aq_atomic_open(&a, path, d);
  if (st != AQ_OK) return st;
  st = write_svg(a.f, m, bnd, md, o, path, d);
  if (st != AQ_OK) {
    aq_atomic_abort(&a);
    return st;
  }
  return aq_atomic_commit(&a, d);
}

aq_status aq_svg_write(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                       aq_diag *d) {
  return aq_svg_write_map(path, m, bnd, NULL, NULL, d);
}
