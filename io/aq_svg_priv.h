/* aq_svg_priv.h -- the pieces of the SVG picture (io/aq_svg.h), shared by
 * aq_svg.c (the page: layout, title, legend, scale bar), aq_svg_draw.c (the
 * map: elements, domains, rivers, wells, fixed heads) and aq_svg_out.c
 * (the buffered writer).  Private: not installed. */
#ifndef AQ_SVG_PRIV_H
#define AQ_SVG_PRIV_H

#include <stdint.h>
#include <stdio.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* ---- the buffered writer (aq_svg_out.c) ---------------------------------
 * printf is too slow for millions of coordinates: coordinates go through a
 * fixed-point formatter with `dec` decimals (one step about 1/20 pixel). */
typedef struct svg_out {
  FILE *f;         /* not owned */
  size_t n;        /* bytes in buf */
  int dec;         /* decimals of coordinates */
  double scale;    /* 10^dec */
  char buf[1 << 16];
} svg_out;

/* Decimals so that one step is about 1/20 of a pixel at `px_per_unit`,
 * and coordinates up to amax still fit an int64 once scaled. */
void svg_out_set_precision(svg_out *o, double px_per_unit, double amax);
void svg_out_flush(svg_out *o);
void svg_out_str(svg_out *o, const char *s);
/* Text with &, <, >, " escaped (model names are free text). */
void svg_out_text(svg_out *o, const char *s);
void svg_out_fmt(svg_out *o, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
/* q / 10^dec (trailing zero decimals trimmed), then `sep`. */
void svg_out_fixed(svg_out *o, long long q, char sep);
/* A model coordinate in fixed-point units of 10^-dec. */
long long svg_fx(const svg_out *o, double v);
/* v with o->dec decimals, then `sep`. */
void svg_out_num(svg_out *o, double v, char sep);

/* ---- the map (aq_svg_draw.c); every length argument is in pixels of
 * the nominal picture, s = pixels per model unit -------------------------- */

/* Fill colour of domain dom (a fixed palette of soft colours). */
const char *svg_domain_colour(int32_t dom);

/* Elements grouped by domain: order[start[d] .. start[d+1]) are the
 * elements of domain d (both owned by the caller). */
typedef struct svg_groups {
  int32_t *order;  /* [nelems] */
  int32_t *start;  /* [ndomains+1] */
} svg_groups;

/* One filled <path> per domain of the elements with keep[e] != 0 (keep
 * NULL: all), element edges edge_px wide (0: none); ids get `prefix`. */
void svg_draw_elements(svg_out *o, const aq_mesh2d *m, const svg_groups *g, const uint8_t *keep,
                       double edge_px, double s, const char *prefix);
/* Each domain filled whole from its boundary loops in b (big meshes).
 * AQ_ERR_NOMEM. */
aq_status svg_draw_domain_fills(svg_out *o, const aq_boundary *b, int32_t ndomains);
/* Boundary edges of b: the outline (right < 0) or the interfaces; with
 * win (x0, y0, side; may be NULL) only the edges that meet that square. */
void svg_draw_bnd(svg_out *o, const aq_boundary *b, int interfaces, double px, double s,
                  const char *id, const double *win);
/* The model's rivers (named), fixed-head chains (named, with the head) and
 * wells (marked, with their point id).  m is the mesh the chains follow.
 * AQ_ERR_NOMEM. */
aq_status svg_draw_features(svg_out *o, const aq_model *md, const aq_mesh2d *m, double s,
                            aq_diag *d);

/* Colours of the features, shared by the map and the legend. */
#define AQ_SVG_RIVER_COLOUR "#1f6fd1"
#define AQ_SVG_HEAD_COLOUR "#8e2fb8"
#define AQ_SVG_INTERFACE_COLOUR "#b2182b"
#define AQ_SVG_OUTLINE_COLOUR "#111111"

#endif /* AQ_SVG_PRIV_H */
