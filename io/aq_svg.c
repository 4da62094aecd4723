/* aq_svg.c -- SVG picture of a 2D mesh (contract in aq_svg.h).
 *
 * Output is built through a small buffered writer with its own fixed-point
 * number formatter (printf is too slow for millions of coordinates); the
 * number of decimals is chosen so one step is about 1/20 of a pixel. */
#include "aq_svg.h"

#include "aq_atomic.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#define AQ_SVG_PX 1600.0 /* longer side of the picture, pixels */

/* A fixed palette of soft, distinguishable fill colours. */
static const char *const palette[] = {
    "#8dc8c0", "#f2c879", "#b7a8d9", "#ee9a8f", "#8fb4d6", "#f5b86c",
    "#b5d98a", "#f0bdd6", "#c9c9c9", "#c29ac6", "#c6e5bd", "#f7e58e"};
#define AQ_SVG_NPAL ((int)(sizeof palette / sizeof palette[0]))

/* ---------------------------------------------------------------------------
 * Buffered writer
 * ------------------------------------------------------------------------- */

typedef struct svg_out {
  FILE *f;         /* not owned */
  size_t n;        /* bytes in buf */
  int dec;         /* decimals of coordinates */
  double scale;    /* 10^dec */
  char buf[1 << 16];
} svg_out;

static void out_flush(svg_out *o) {
  if (o->n) fwrite(o->buf, 1, o->n, o->f);
  o->n = 0;
}

static void out_str(svg_out *o, const char *s) {
  size_t len = strlen(s);
  if (o->n + len > sizeof o->buf) out_flush(o);
  if (len > sizeof o->buf) { fwrite(s, 1, len, o->f); return; }
  memcpy(o->buf + o->n, s, len);
  o->n += len;
}

static void out_fmt(svg_out *o, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Short items go through buf; one longer than tmp is printed straight to
 * the file after a flush, so nothing is ever cut off. */
static void out_fmt(svg_out *o, const char *fmt, ...) {
  char tmp[512];
  va_list ap, again;
  va_start(ap, fmt);
  va_copy(again, ap);
  int n = vsnprintf(tmp, sizeof tmp, fmt, ap);
  va_end(ap);
  if (n >= 0 && (size_t)n < sizeof tmp) {
    out_str(o, tmp);
  } else {
    out_flush(o);
    vfprintf(o->f, fmt, again);
  }
  va_end(again);
}

/* Append q / 10^dec (trailing zero decimals trimmed), then `sep`. */
static void out_fixed(svg_out *o, long long q, char sep) {
  if (o->n + 48 > sizeof o->buf) out_flush(o);
  char *p = o->buf + o->n;
  unsigned long long u = q < 0 ? 0ull - (unsigned long long)q : (unsigned long long)q;
  if (q < 0) *p++ = '-';
  char digits[32];
  int nd = 0;
  do { digits[nd++] = (char)('0' + u % 10); u /= 10; } while (u > 0);
  while (nd <= o->dec) digits[nd++] = '0';        /* at least one integer digit */
  int first = 0;                                   /* trim trailing zero decimals */
  while (first < o->dec && digits[first] == '0') first++;
  for (int i = nd - 1; i >= o->dec; i--) *p++ = digits[i];
  if (first < o->dec) {
    *p++ = '.';
    for (int i = o->dec - 1; i >= first; i--) *p++ = digits[i];
  }
  *p++ = sep;
  o->n = (size_t)(p - o->buf);
}

/* A model coordinate in fixed-point units of 10^-dec. */
static long long fx(const svg_out *o, double v) { return llround(v * o->scale); }

/* Append v with o->dec decimals, then `sep`. */
static void out_num(svg_out *o, double v, char sep) { out_fixed(o, fx(o, v), sep); }

/* ---------------------------------------------------------------------------
 * Drawing
 * ------------------------------------------------------------------------- */

static aq_status validate(const aq_mesh2d *m, const aq_boundary *b, aq_diag *d) {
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

/* One <path> per domain holding all its polygons. */
static void draw_domains(svg_out *o, const aq_mesh2d *m, const int32_t *order,
                         const int32_t *start, double edge_px, double s) {
  for (int32_t dom = 0; dom < m->ndomains; dom++) {
    if (start[dom] == start[dom + 1]) continue;
    const char *col = palette[dom % AQ_SVG_NPAL];
    if (edge_px > 0)
      out_fmt(o, "<path id=\"domain%d\" fill=\"%s\" stroke=\"#2b2b2b\" stroke-width=\"%.6g\" "
                 "stroke-linejoin=\"round\" d=\"", dom, col, edge_px / s);
    else
      out_fmt(o, "<path id=\"domain%d\" fill=\"%s\" stroke=\"none\" d=\"", dom, col);
    /* Relative moves between rounded integer positions: short and exact
     * (no drift).  After 'z' the current point is the polygon's first. */
    long long cx = 0, cy = 0;
    for (int32_t i = start[dom]; i < start[dom + 1]; i++) {
      const int32_t *c = m->conn + 4 * order[i];
      int nv = c[3] >= 0 ? 4 : 3;
      out_str(o, "m");
      long long px = cx, py = cy;
      for (int j = 0; j < nv; j++) {
        long long qx = fx(o, m->xy[2 * c[j]]), qy = fx(o, m->xy[2 * c[j] + 1]);
        out_fixed(o, qx - px, ',');
        out_fixed(o, qy - py, j + 1 < nv ? ' ' : 'z');
        if (j == 0) { cx = qx; cy = qy; }
        px = qx;
        py = qy;
      }
    }
    out_str(o, "\"/>\n");
  }
}

/* Boundary edges of b: outer ones (right < 0) or interfaces. */
static void draw_bnd(svg_out *o, const aq_boundary *b, int interfaces, double px, double s) {
  int any = 0;
  for (int32_t k = 0; k < b->nedges; k++) {
    if ((b->edge_right[k] >= 0) != interfaces) continue;
    if (!any)
      out_fmt(o, "<path id=\"%s\" fill=\"none\" stroke=\"%s\" stroke-width=\"%.6g\" "
                 "stroke-linecap=\"round\" d=\"", interfaces ? "interfaces" : "outer",
              interfaces ? "#b2182b" : "#111111", px / s);
    any = 1;
    const double *p = b->xy + 2 * b->edge[2 * k], *q = b->xy + 2 * b->edge[2 * k + 1];
    out_str(o, "M");
    out_num(o, p[0], ',');
    out_num(o, p[1], ' ');
    out_num(o, q[0], ',');
    out_num(o, q[1], ' ');
  }
  if (any) out_str(o, "\"/>\n");
}

/* The legend, in viewBox units (not flipped), top left. */
static void draw_legend(svg_out *o, const aq_mesh2d *m, const int32_t *ntri,
                        const int32_t *nquad, double x0, double y0, double s) {
  const int max_rows = 40;
  int rows = m->ndomains < max_rows ? m->ndomains : max_rows;
  double u = 1.0 / s, fs = 13 * u, row = 18 * u, pad = 8 * u;
  out_fmt(o, "<g id=\"legend\" font-family=\"sans-serif\" font-size=\"%.6g\">\n", fs);
  out_fmt(o, "<rect x=\"%.10g\" y=\"%.10g\" width=\"%.6g\" height=\"%.6g\" fill=\"white\" "
             "fill-opacity=\"0.85\" stroke=\"#555\" stroke-width=\"%.6g\"/>\n",
          x0, y0, 250 * u, (rows + (m->ndomains > rows)) * row + 2 * pad, u);
  for (int i = 0; i < rows; i++) {
    double y = y0 + pad + i * row;
    out_fmt(o, "<rect x=\"%.10g\" y=\"%.10g\" width=\"%.6g\" height=\"%.6g\" fill=\"%s\" "
               "stroke=\"#333\" stroke-width=\"%.6g\"/>\n",
            x0 + pad, y + 2 * u, 14 * u, 14 * u, palette[i % AQ_SVG_NPAL], 0.5 * u);
    out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\">domain %d: %d triangles, %d quads</text>\n",
            x0 + pad + 20 * u, y + 14 * u, i, ntri[i], nquad[i]);
  }
  if (m->ndomains > rows)
    out_fmt(o, "<text x=\"%.10g\" y=\"%.10g\">... and %d more domains</text>\n",
            x0 + pad, y0 + pad + rows * row + 14 * u, m->ndomains - rows);
  out_str(o, "</g>\n");
}

/* Write the whole document to f.  AQ_ERR_NOMEM with d naming path. */
static aq_status write_svg(FILE *f, const aq_mesh2d *m, const aq_boundary *b, const char *path,
                           aq_diag *d) {
  /* bounding box of all nodes (and boundary nodes) */
  double xmin = INFINITY, xmax = -INFINITY, ymin = INFINITY, ymax = -INFINITY;
  for (int32_t v = 0; v < m->nnodes; v++) {
    double x = m->xy[2 * v], y = m->xy[2 * v + 1];
    if (x < xmin) xmin = x;
    if (x > xmax) xmax = x;
    if (y < ymin) ymin = y;
    if (y > ymax) ymax = y;
  }
  if (b)
    for (int32_t v = 0; v < b->nnodes; v++) {
      double x = b->xy[2 * v], y = b->xy[2 * v + 1];
      if (x < xmin) xmin = x;
      if (x > xmax) xmax = x;
      if (y < ymin) ymin = y;
      if (y > ymax) ymax = y;
    }
  if (!(xmin <= xmax)) xmin = xmax = ymin = ymax = 0;
  double w = xmax - xmin, h = ymax - ymin, big = w > h ? w : h;
  if (!(big > 0)) big = 1;
  double pad = 0.03 * big, vw = w + 2 * pad, vh = h + 2 * pad;
  double s = AQ_SVG_PX / (vw > vh ? vw : vh);     /* pixels per model unit */

  svg_out *o = malloc(sizeof *o);
  int32_t *start = calloc((size_t)m->ndomains + 1, sizeof *start);
  int32_t *order = malloc(((size_t)m->nelems + 1) * sizeof *order);
  int32_t *ntri = calloc((size_t)m->ndomains + 1, sizeof *ntri);
  int32_t *nquad = calloc((size_t)m->ndomains + 1, sizeof *nquad);
  int ok = o && start && order && ntri && nquad;
  if (ok) {
    o->f = f;
    o->n = 0;
    /* decimals: one step ~ 1/20 px, and the scaled value fits an int64 */
    double step = 0.05 / s;
    int dec = (int)ceil(-log10(step));
    if (dec < 0) dec = 0;
    if (dec > 12) dec = 12;
    double amax = fmax(fmax(fabs(xmin), fabs(xmax)), fmax(fabs(ymin), fabs(ymax)));
    while (dec > 0 && amax * pow(10.0, dec) > 1e17) dec--;
    o->dec = dec;
    o->scale = pow(10.0, dec);

    for (int32_t e = 0; e < m->nelems; e++) {
      int32_t dom = m->elem_domain[e];
      start[dom + 1]++;
      if (m->conn[4 * e + 3] >= 0) nquad[dom]++;
      else ntri[dom]++;
    }
    for (int32_t k = 0; k < m->ndomains; k++) start[k + 1] += start[k];
    for (int32_t e = 0; e < m->nelems; e++) order[start[m->elem_domain[e]]++] = e;
    for (int32_t k = m->ndomains; k > 0; k--) start[k] = start[k - 1];
    start[0] = 0;

    /* thin element edges, dropped when elements are about a pixel small */
    double elem_px = m->nelems > 0 ? sqrt(fmax(w * h, big * big * 1e-6) / m->nelems) * s : 0;
    double edge_px = elem_px < 1.5 ? 0 : fmin(0.6, 0.08 * elem_px);
    /* the legend gets its own band above the mesh */
    int rows = m->ndomains < 40 ? m->ndomains : 41;
    double legend_px = rows * 18.0 + 16.0 + 20.0;
    double vx = xmin - pad, vy = -(ymax + pad) - legend_px / s;
    vh += legend_px / s;
    double pw = vw * s, ph = vh * s;
    out_fmt(o, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
               "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%.0f\" height=\"%.0f\" "
               "viewBox=\"%.12g %.12g %.12g %.12g\">\n",
            pw, ph, vx, vy, vw, vh);
    out_fmt(o, "<title>aqmesh: %d nodes, %d elements, %d domains</title>\n", m->nnodes,
            m->nelems, m->ndomains);
    out_fmt(o, "<rect x=\"%.12g\" y=\"%.12g\" width=\"%.12g\" height=\"%.12g\" fill=\"white\"/>\n",
            vx, vy, vw, vh);
    out_str(o, "<g transform=\"scale(1,-1)\">\n");
    draw_domains(o, m, order, start, edge_px, s);
    if (b) {
      draw_bnd(o, b, 0, 1.6, s);
      draw_bnd(o, b, 1, 2.6, s);
    }
    out_str(o, "</g>\n");
    draw_legend(o, m, ntri, nquad, vx + 10 / s, vy + 10 / s, s);
    out_str(o, "</svg>\n");
    out_flush(o);
  }
  free(o);
  free(start);
  free(order);
  free(ntri);
  free(nquad);
  return ok ? AQ_OK : aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory while writing the picture");
}

/* ---------------------------------------------------------------------------
 * Atomic file handling
 * ------------------------------------------------------------------------- */

aq_status aq_svg_write(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                       aq_diag *d) {
  aq_diag_clear(d);
  if (!path || !m || m->ndomains < 0 || m->nnodes < 0 || m->nelems < 0 ||
      (m->nnodes > 0 && !m->xy) || (m->nelems > 0 && (!m->conn || !m->elem_domain)))
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "invalid arguments to aq_svg_write");
  aq_status st = validate(m, bnd, d);
  if (st != AQ_OK) return st;

  aq_atomic a;
  st = aq_atomic_open(&a, path, d);
  if (st != AQ_OK) return st;
  st = write_svg(a.f, m, bnd, path, d);
  if (st != AQ_OK) {
    aq_atomic_abort(&a);
    return st;
  }
  return aq_atomic_commit(&a, d);
}
