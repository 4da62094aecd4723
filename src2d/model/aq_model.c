/* aq_model.c -- reading a model file: lines, tokens, statements.
 *
 * This file only turns text into an aq_model whose references are still
 * user ids and names; aq_model_validate.c resolves and checks them.
 * Status policy: malformed tokens, unknown statements/keywords and wrong
 * argument counts are AQ_ERR_SYNTAX; values out of range, duplicates and
 * references are AQ_ERR_MODEL; an unreadable file is AQ_ERR_IO.
 */
#include "aq_model.h"

#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model_priv.h"

/* ======================================================================
 * Parser state and token helpers that report errors
 * ==================================================================== */

/* Parser state: the model being built plus growth capacities. */
typedef struct parser {
  aq_model_build b;
  aq_model *m;
  const char *file;
  int line;
  aq_diag *d;
  aq_tok *toks;
  size_t ntoks, captoks;
  aq_hmap ids; /* user id -> point index */
  size_t cap_pts, cap_curves, cap_cpts, cap_domains, cap_loops, cap_lpts;
  size_t cap_rivers, cap_rpts, cap_wells, cap_surf, cap_layers;
  int seen_elements, seen_minth, seen_smoothing, seen_rnodes, seen_fill, seen_fsize, seen_units, seen_crs;
} parser;

#if defined(__GNUC__)
__attribute__((format(printf, 3, 4)))
#endif
static aq_status err(parser *p, aq_status s, const char *fmt, ...) {
  char msg[900];
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(msg, sizeof msg, fmt, ap);
  va_end(ap);
  return aq_diag_set(p->d, s, p->file, p->line, "%s", msg);
}

/* Token helpers that report their own errors. */
static aq_status get_number(parser *p, size_t k, const char *what, double *v) {
  char buf[64];
  if (!aq_tok_number(&p->toks[k], v))
    return err(p, AQ_ERR_SYNTAX, "%s must be a decimal number, got '%s'", what,
               aq_tok_show(&p->toks[k], buf, sizeof buf));
  return AQ_OK;
}

static aq_status get_int(parser *p, size_t k, const char *what, int32_t *v) {
  char buf[64];
  if (!aq_tok_int(&p->toks[k], v))
    return err(p, AQ_ERR_SYNTAX, "%s must be an integer, got '%s'", what,
               aq_tok_show(&p->toks[k], buf, sizeof buf));
  return AQ_OK;
}

static aq_status get_id(parser *p, size_t k, int32_t *v) {
  char buf[64];
  if (!aq_tok_int(&p->toks[k], v) || *v < 1)
    return err(p, AQ_ERR_SYNTAX, "point id must be a positive integer, got '%s'",
               aq_tok_show(&p->toks[k], buf, sizeof buf));
  return AQ_OK;
}

static aq_status get_name(parser *p, size_t k, const char *what, char **out) {
  char buf[64];
  if (!aq_tok_name(&p->toks[k]))
    return err(p, AQ_ERR_SYNTAX, "%s must be a name ([A-Za-z_][A-Za-z0-9_.-]*), got '%s'",
               what, aq_tok_show(&p->toks[k], buf, sizeof buf));
  *out = aq_tok_dup(&p->toks[k]);
  return *out ? AQ_OK : AQ_ERR_NOMEM;
}

static aq_status nargs(parser *p, size_t want, const char *usage) {
  if (p->ntoks == want) return AQ_OK;
  char msg[128];
  snprintf(msg, sizeof msg, "%zu", p->ntoks - 1);
  return err(p, AQ_ERR_SYNTAX, "wrong number of arguments: expected '%s', got %s", usage, msg);
}

/* Raise capacity `cap` (doubling) until it holds `need` items. */
#define SETCAP(need, cap)                                                     \
  do {                                                                        \
    if ((size_t)(need) > (cap)) (cap) = (cap) ? 2 * (cap) : 16;               \
    while ((size_t)(need) > (cap)) (cap) *= 2;                                \
  } while (0)
/* Reallocate `arr` to exactly `count` items (return NOMEM on failure). */
#define RS(arr, count)                                                        \
  do {                                                                        \
    void *np_ = realloc((arr), (size_t)(count) * sizeof *(arr));              \
    if (!np_) return AQ_ERR_NOMEM;                                            \
    (arr) = np_;                                                              \
  } while (0)

/* Append user ids of tokens k.. to a CSR list. */
static aq_status push_ids(parser *p, size_t k, int32_t **pts, int32_t *start,
                          size_t *cap) {
  size_t need = (size_t)*start + (p->ntoks - k);
  size_t old = *cap;
  SETCAP(need, *cap);
  if (*cap != old) {
    void *np = realloc(*pts, *cap * sizeof **pts);
    if (!np) return AQ_ERR_NOMEM;
    *pts = np;
  }
  for (; k < p->ntoks; k++) {
    int32_t id;
    aq_status s = get_id(p, k, &id);
    if (s) return s;
    (*pts)[(*start)++] = id;
  }
  return AQ_OK;
}

/* ======================================================================
 * Statements
 * ==================================================================== */

static aq_status st_point(parser *p) {
  aq_model *m = p->m;
  aq_status s = nargs(p, 5, "point ID X Y SPACING");
  if (s) return s;
  int32_t id;
  double x, y, sp;
  if ((s = get_id(p, 1, &id)) || (s = get_number(p, 2, "X", &x)) ||
      (s = get_number(p, 3, "Y", &y)) || (s = get_number(p, 4, "SPACING", &sp)))
    return s;
  if (!(sp > 0))
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "spacing of point %d must be > 0 (got %g)", (int)id, sp);
  if (fabs(x) > 1e50 || fabs(y) > 1e50) /* incircle terms grow with the 4th power: no overflow below 1e50 */
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "coordinates of point %d are out of range (|x|, |y| <= 1e50)", (int)id);
  int32_t old;
  if (aq_hmap_put(&p->ids, (uint64_t)(uint32_t)id, m->npoints, &old)) return AQ_ERR_NOMEM;
  if (old >= 0)
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "duplicate point id %d (already defined on line %d)", (int)id,
                       (int)m->point_line[old]);
  size_t n = (size_t)m->npoints + 1, cap = p->cap_pts;
  SETCAP(n, p->cap_pts);
  if (p->cap_pts != cap) {
    RS(m->point_id, (p->cap_pts));
    RS(m->point_spacing, (p->cap_pts));
    RS(m->point_line, (p->cap_pts));
    RS(m->point_xy, 2 * (p->cap_pts));
  }
  m->point_id[n - 1] = id;
  m->point_xy[2 * n - 2] = x;
  m->point_xy[2 * n - 1] = y;
  m->point_spacing[n - 1] = sp;
  m->point_line[n - 1] = p->line;
  m->npoints = (int32_t)n;
  return AQ_OK;
}

static aq_status st_curve(parser *p) {
  aq_model *m = p->m;
  if (p->ntoks < 2) return nargs(p, 4, "curve ID1 ID2 ... IDn");
  size_t n = (size_t)m->ncurves + 1, cap = p->cap_curves;
  SETCAP(n, p->cap_curves);
  if (p->cap_curves != cap) {
    RS(m->curve_start, (p->cap_curves) + 1);
    RS(m->curve_line, (p->cap_curves));
  }
  if (m->ncurves == 0) m->curve_start[0] = 0;
  int32_t end = m->curve_start[n - 1];
  aq_status s = push_ids(p, 1, &m->curve_pts, &end, &p->cap_cpts);
  if (s) return s;
  if (p->ntoks - 1 < 3)
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "curve has %d points; at least 3 are needed", (int)(p->ntoks - 1));
  m->curve_start[n] = end;
  m->curve_line[n - 1] = p->line;
  m->ncurves = (int32_t)n;
  return AQ_OK;
}

static aq_status st_domain(parser *p) {
  aq_model *m = p->m;
  aq_status s = nargs(p, 4, "domain NAME material M");
  if (s) return s;
  char buf[64];
  if (!aq_tok_is(&p->toks[2], "material"))
    return err(p, AQ_ERR_SYNTAX, "expected 'material' after the domain name, got '%s'",
               aq_tok_show(&p->toks[2], buf, sizeof buf));
  int32_t mat;
  if ((s = get_int(p, 3, "material", &mat))) return s;
  size_t n = (size_t)m->ndomains + 1, cap = p->cap_domains;
  SETCAP(n, p->cap_domains);
  if (p->cap_domains != cap) {
    RS(m->domain_name, (p->cap_domains));
    RS(m->domain_material, (p->cap_domains));
    RS(m->domain_line, (p->cap_domains));
    RS(m->domain_loop_start, (p->cap_domains) + 1);
  }
  m->domain_name[n - 1] = NULL;
  if (m->ndomains == 0) m->domain_loop_start[0] = 0;
  m->domain_loop_start[n] = m->domain_loop_start[n - 1];
  m->ndomains = (int32_t)n;
  m->domain_material[n - 1] = mat;
  m->domain_line[n - 1] = p->line;
  return get_name(p, 1, "domain name", &m->domain_name[n - 1]);
}

static aq_status st_loop(parser *p) {
  aq_model *m = p->m;
  if (m->ndomains == 0)
    return err(p, AQ_ERR_MODEL, "loop before any domain statement (a loop belongs to the domain above it)");
  if (p->ntoks < 2) return nargs(p, 4, "loop ID1 ID2 ID3 ...");
  size_t n = (size_t)m->nloops + 1, cap = p->cap_loops;
  SETCAP(n, p->cap_loops);
  if (p->cap_loops != cap) {
    RS(m->loop_start, (p->cap_loops) + 1);
    RS(m->loop_line, (p->cap_loops));
  }
  if (m->nloops == 0) m->loop_start[0] = 0;
  int32_t end = m->loop_start[n - 1];
  aq_status s = push_ids(p, 1, &m->loop_pts, &end, &p->cap_lpts);
  if (s) return s;
  if (p->ntoks - 1 < 3)
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "loop of domain '%s' has %d points; at least 3 are needed",
                       m->domain_name[m->ndomains - 1], (int)(p->ntoks - 1));
  m->loop_start[n] = end;
  m->loop_line[n - 1] = p->line;
  m->nloops = (int32_t)n;
  m->domain_loop_start[m->ndomains] = (int32_t)n;
  return AQ_OK;
}

static aq_status st_river(parser *p) {
  aq_model *m = p->m;
  if (p->ntoks < 2) return nargs(p, 4, "river NAME [width W] ID1 ID2 ...");
  size_t n = (size_t)m->nrivers + 1, cap = p->cap_rivers;
  SETCAP(n, p->cap_rivers);
  if (p->cap_rivers != cap) {
    RS(m->river_name, (p->cap_rivers));
    RS(m->river_width, (p->cap_rivers));
    RS(m->river_line, (p->cap_rivers));
    RS(m->river_start, (p->cap_rivers) + 1);
  }
  if (m->nrivers == 0) m->river_start[0] = 0;
  m->river_start[n] = m->river_start[n - 1];
  m->river_name[n - 1] = NULL;
  m->river_width[n - 1] = 0;
  m->river_line[n - 1] = p->line;
  m->nrivers = (int32_t)n;
  aq_status s = get_name(p, 1, "river name", &m->river_name[n - 1]);
  if (s) return s;
  size_t k = 2;
  if (p->ntoks > 2 && aq_tok_is(&p->toks[2], "width")) {
    if (p->ntoks < 4) return nargs(p, 6, "river NAME width W ID1 ID2 ...");
    double w;
    if ((s = get_number(p, 3, "river width", &w))) return s;
    if (!(w > 0))
      return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                         "width of river '%s' must be > 0 (got %g)", m->river_name[n - 1], w);
    m->river_width[n - 1] = w;
    k = 4;
  }
  int32_t end = m->river_start[n - 1];
  if ((s = push_ids(p, k, &m->river_pts, &end, &p->cap_rpts))) return s;
  m->river_start[n] = end;
  if (p->ntoks - k < 2)
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "river '%s' lists %d point(s); at least 2 are needed",
                       m->river_name[n - 1], (int)(p->ntoks - k));
  return AQ_OK;
}

static aq_status st_well(parser *p) {
  aq_model *m = p->m;
  aq_status s = nargs(p, 2, "well ID");
  if (s) return s;
  int32_t id;
  if ((s = get_id(p, 1, &id))) return s;
  size_t n = (size_t)m->nwells + 1, cap = p->cap_wells;
  SETCAP(n, p->cap_wells);
  if (p->cap_wells != cap) {
    RS(m->well_pt, (p->cap_wells));
    RS(m->well_domain, (p->cap_wells));
    RS(m->well_line, (p->cap_wells));
  }
  m->well_pt[n - 1] = id;
  m->well_domain[n - 1] = -1;
  m->well_line[n - 1] = p->line;
  m->nwells = (int32_t)n;
  return AQ_OK;
}

static aq_status st_surface(parser *p) {
  aq_model *m = p->m;
  char buf[64];
  if (p->ntoks < 3) return nargs(p, 4, "surface NAME constant|plane|raster ...");
  size_t n = (size_t)m->nsurfaces + 1, cap = p->cap_surf;
  SETCAP(n, p->cap_surf);
  if (p->cap_surf != cap) {
    RS(m->surface_name, (p->cap_surf));
    RS(m->surface_kind, (p->cap_surf));
    RS(m->surface_path, (p->cap_surf));
    RS(m->surface_line, (p->cap_surf));
    RS(m->surface_param, 3 * (p->cap_surf));
  }
  m->surface_name[n - 1] = NULL;
  m->surface_path[n - 1] = NULL;
  m->surface_line[n - 1] = p->line;
  double *par = &m->surface_param[3 * (n - 1)];
  par[0] = par[1] = par[2] = 0;
  m->nsurfaces = (int32_t)n;
  aq_status s = get_name(p, 1, "surface name", &m->surface_name[n - 1]);
  if (s) return s;
  const aq_tok *kind = &p->toks[2];
  if (aq_tok_is(kind, "constant")) {
    m->surface_kind[n - 1] = AQ_SURF_CONSTANT;
    if ((s = nargs(p, 4, "surface NAME constant Z"))) return s;
    return get_number(p, 3, "Z", &par[0]);
  }
  if (aq_tok_is(kind, "plane")) {
    m->surface_kind[n - 1] = AQ_SURF_PLANE;
    if ((s = nargs(p, 6, "surface NAME plane Z0 DZDX DZDY"))) return s;
    if ((s = get_number(p, 3, "Z0", &par[0])) || (s = get_number(p, 4, "DZDX", &par[1])))
      return s;
    return get_number(p, 5, "DZDY", &par[2]);
  }
  if (aq_tok_is(kind, "raster")) {
    m->surface_kind[n - 1] = AQ_SURF_RASTER;
    if ((s = nargs(p, 4, "surface NAME raster PATH"))) return s;
    m->surface_path[n - 1] = aq_tok_dup(&p->toks[3]); /* resolved by the validator */
    return m->surface_path[n - 1] ? AQ_OK : AQ_ERR_NOMEM;
  }
  return err(p, AQ_ERR_SYNTAX, "unknown surface kind '%s' (expected constant, plane or raster)",
             aq_tok_show(kind, buf, sizeof buf));
}

static aq_status st_layer(parser *p) {
  aq_model *m = p->m;
  char buf[64];
  aq_status s = nargs(p, 8, "layer NAME TOP BOTTOM sublayers N material M|domain");
  if (s) return s;
  if (!aq_tok_is(&p->toks[4], "sublayers"))
    return err(p, AQ_ERR_SYNTAX, "expected 'sublayers' in layer statement, got '%s'",
               aq_tok_show(&p->toks[4], buf, sizeof buf));
  if (!aq_tok_is(&p->toks[6], "material"))
    return err(p, AQ_ERR_SYNTAX, "expected 'material' in layer statement, got '%s'",
               aq_tok_show(&p->toks[6], buf, sizeof buf));
  size_t n = (size_t)m->nlayers + 1, cap = p->cap_layers;
  SETCAP(n, p->cap_layers);
  if (p->cap_layers != cap) {
    RS(m->layer_name, (p->cap_layers));
    RS(m->layer_top, (p->cap_layers));
    RS(m->layer_bottom, (p->cap_layers));
    RS(m->layer_sublayers, (p->cap_layers));
    RS(m->layer_material, (p->cap_layers));
    RS(m->layer_material_domain, (p->cap_layers));
    RS(m->layer_line, (p->cap_layers));
    RS(p->b.layer_top_name, (p->cap_layers));
    RS(p->b.layer_bottom_name, (p->cap_layers));
  }
  m->layer_name[n - 1] = NULL;
  p->b.layer_top_name[n - 1] = p->b.layer_bottom_name[n - 1] = NULL;
  m->layer_top[n - 1] = m->layer_bottom[n - 1] = -1;
  m->layer_line[n - 1] = p->line;
  m->nlayers = (int32_t)n;
  if ((s = get_name(p, 1, "layer name", &m->layer_name[n - 1])) ||
      (s = get_name(p, 2, "TOP surface name", &p->b.layer_top_name[n - 1])) ||
      (s = get_name(p, 3, "BOTTOM surface name", &p->b.layer_bottom_name[n - 1])) ||
      (s = get_int(p, 5, "sublayers", &m->layer_sublayers[n - 1])))
    return s;
  m->layer_material_domain[n - 1] = aq_tok_is(&p->toks[7], "domain");
  m->layer_material[n - 1] = -1;
  if (!m->layer_material_domain[n - 1] && !aq_tok_int(&p->toks[7], &m->layer_material[n - 1]))
    return err(p, AQ_ERR_SYNTAX, "layer '%s': material must be an integer or 'domain', got '%s'",
               m->layer_name[n - 1], aq_tok_show(&p->toks[7], buf, sizeof buf));
  if (m->layer_sublayers[n - 1] < 1)
    return aq_diag_set(p->d, AQ_ERR_MODEL, p->file, p->line,
                       "layer '%s': sublayers must be >= 1 (got %d)", m->layer_name[n - 1],
                       (int)m->layer_sublayers[n - 1]);
  return AQ_OK;
}

static aq_status once(parser *p, int *seen, const char *key) {
  if (*seen)
    return err(p, AQ_ERR_MODEL, "option '%s' given twice (first on line %d)", key, *seen);
  *seen = p->line;
  return AQ_OK;
}

static aq_status st_option(parser *p) {
  aq_model *m = p->m;
  char kb[64], vb[64];
  aq_status s = nargs(p, 3, "option KEY VALUE");
  if (s) return s;
  const aq_tok *k = &p->toks[1], *v = &p->toks[2];
  aq_tok_show(k, kb, sizeof kb);
  aq_tok_show(v, vb, sizeof vb);
  if (aq_tok_is(k, "elements")) {
    if (aq_tok_is(v, "quad")) m->elements = AQ_ELEM_QUAD;
    else if (aq_tok_is(v, "tri")) m->elements = AQ_ELEM_TRI;
    else return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'elements' (expected quad or tri)", vb);
    return once(p, &p->seen_elements, kb);
  }
  if (aq_tok_is(k, "min-thickness")) {
    double t;
    if (!aq_tok_number(v, &t))
      return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'min-thickness' (expected a number >= 0)", vb);
    if (!(t >= 0))
      return err(p, AQ_ERR_MODEL, "bad value '%s' for option 'min-thickness' (expected a number >= 0)", vb);
    m->has_min_thickness = 1;
    m->min_thickness = t;
    return once(p, &p->seen_minth, kb);
  }
  if (aq_tok_is(k, "smoothing")) {
    int32_t n;
    if (!aq_tok_int(v, &n))
      return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'smoothing' (expected an integer >= 0)", vb);
    if (n < 0)
      return err(p, AQ_ERR_MODEL, "bad value '%s' for option 'smoothing' (expected an integer >= 0)", vb);
    m->smoothing = n;
    return once(p, &p->seen_smoothing, kb);
  }
  if (aq_tok_is(k, "river-nodes")) {
    if (aq_tok_is(v, "shared")) m->river_nodes = AQ_RIVER_SHARED;
    else if (aq_tok_is(v, "split")) m->river_nodes = AQ_RIVER_SPLIT;
    else return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'river-nodes' (expected shared or split)", vb);
    return once(p, &p->seen_rnodes, kb);
  }
  if (aq_tok_is(k, "fill-rivers")) {
    if (aq_tok_is(v, "yes")) m->fill_rivers = 1;
    else if (aq_tok_is(v, "no")) m->fill_rivers = 0;
    else return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'fill-rivers' (expected yes or no)", vb);
    return once(p, &p->seen_fill, kb);
  }
  if (aq_tok_is(k, "feature-size")) {
    if (aq_tok_is(v, "yes")) m->feature_size = 1;
    else if (aq_tok_is(v, "no")) m->feature_size = 0;
    else return err(p, AQ_ERR_SYNTAX, "bad value '%s' for option 'feature-size' (expected yes or no)", vb);
    return once(p, &p->seen_fsize, kb);
  }
  if (aq_tok_is(k, "units")) {
    if ((s = aq_model_opt_units_(m, v, p->file, p->line, p->d))) return s;
    return once(p, &p->seen_units, kb);
  }
  return err(p, AQ_ERR_SYNTAX, "unknown option '%s' (known: elements, min-thickness, smoothing, river-nodes, fill-rivers, feature-size, units)", kb);
}

/* Run one statement (p->toks holds its tokens, at least one). */
static aq_status statement(parser *p) {
  const aq_tok *kw = &p->toks[0];
  char buf[64];
  if (aq_tok_is(kw, "aqmesh")) {
    if (p->b.aqmesh_line)
      return err(p, AQ_ERR_SYNTAX, "'aqmesh' given twice (it must appear once, first)");
    aq_status s = nargs(p, 2, "aqmesh 1");
    if (s) return s;
    int32_t v;
    if (!aq_tok_int(&p->toks[1], &v) || v != 1)
      return err(p, AQ_ERR_SYNTAX, "unsupported format version '%s' (this program reads 'aqmesh 1')",
                 aq_tok_show(&p->toks[1], buf, sizeof buf));
    p->b.aqmesh_line = p->line;
    return AQ_OK;
  }
  if (!p->b.aqmesh_line)
    return err(p, AQ_ERR_SYNTAX, "the first statement must be 'aqmesh 1', got '%s'",
               aq_tok_show(kw, buf, sizeof buf));
  if (aq_tok_is(kw, "point")) return st_point(p);
  if (aq_tok_is(kw, "curve")) return st_curve(p);
  if (aq_tok_is(kw, "domain")) return st_domain(p);
  if (aq_tok_is(kw, "loop")) return st_loop(p);
  if (aq_tok_is(kw, "river")) return st_river(p);
  if (aq_tok_is(kw, "well")) return st_well(p);
  if (aq_tok_is(kw, "surface")) return st_surface(p);
  if (aq_tok_is(kw, "layer")) return st_layer(p);
  if (aq_tok_is(kw, "option")) return st_option(p);
  if (aq_tok_is(kw, "boundary"))
    return aq_model_st_boundary_(p->m, p->toks, p->ntoks, p->file, p->line, p->d);
  if (aq_tok_is(kw, "crs"))
    return aq_model_st_crs_(p->m, p->toks, p->ntoks, p->file, p->line, &p->seen_crs, p->d);
  if (aq_tok_is(kw, "material"))
    return aq_model_st_material_(p->m, p->toks, p->ntoks, p->file, p->line, p->d);
  return err(p, AQ_ERR_SYNTAX, "unknown statement '%s'", aq_tok_show(kw, buf, sizeof buf));
}

/* Split text into lines and statements. */
static aq_status parse_all(parser *p, const char *text) {
  const char *c = text;
  /* editors on Windows may start a UTF-8 file with a byte-order mark:
   * it is no part of the first statement */
  if (strncmp(c, "\xEF\xBB\xBF", 3) == 0) c += 3;
  p->line = 0;
  while (*c) {
    p->line++;
    const char *eol = c;
    while (*eol && *eol != '\n') eol++;
    const char *end = memchr(c, '#', (size_t)(eol - c));
    if (!end) end = eol;
    p->ntoks = 0;
    const char *q = c;
    while (q < end) {
      while (q < end && (*q == ' ' || *q == '\t' || *q == '\r')) q++;
      if (q >= end) break;
      const char *t0 = q;
      while (q < end && *q != ' ' && *q != '\t' && *q != '\r') q++;
      size_t cap = p->captoks;
      SETCAP(p->ntoks + 1, p->captoks);
      if (p->captoks != cap) RS(p->toks, p->captoks);
      p->toks[p->ntoks].s = t0;
      p->toks[p->ntoks].n = (size_t)(q - t0);
      p->ntoks++;
    }
    if (p->ntoks) {
      aq_status s = statement(p);
      if (s) return s;
    }
    c = *eol ? eol + 1 : eol;
  }
  if (!p->b.aqmesh_line) {
    p->line = 1;
    return err(p, AQ_ERR_SYNTAX, "the file has no statement; the first must be 'aqmesh 1'");
  }
  return AQ_OK;
}

/* ======================================================================
 * Public entry points
 * ==================================================================== */

static void free_names(char **v, int32_t n) {
  if (!v) return;
  for (int32_t i = 0; i < n; i++) free(v[i]);
  free(v);
}

void aq_model_destroy(aq_model *m) {
  if (!m) return;
  free(m->path);
  free(m->crs);
  free(m->point_id);
  free(m->point_xy);
  free(m->point_spacing);
  free(m->point_line);
  free(m->curve_start);
  free(m->curve_pts);
  free(m->curve_line);
  free_names(m->domain_name, m->ndomains);
  free(m->domain_material);
  free(m->domain_line);
  free(m->domain_loop_start);
  free(m->loop_start);
  free(m->loop_pts);
  free(m->loop_line);
  free_names(m->river_name, m->nrivers);
  free(m->river_width);
  free(m->river_start);
  free(m->river_pts);
  free(m->river_line);
  free(m->well_pt);
  free(m->well_domain);
  free(m->well_line);
  free_names(m->surface_name, m->nsurfaces);
  free(m->surface_kind);
  free(m->surface_param);
  free_names(m->surface_path, m->nsurfaces);
  free(m->surface_line);
  free_names(m->layer_name, m->nlayers);
  free(m->layer_top);
  free(m->layer_bottom);
  free(m->layer_sublayers);
  free(m->layer_material);
  free(m->layer_material_domain);
  free(m->layer_line);
  aq_model_free_hydro_(m);
  free(m);
}

/* Give every empty CSR start array its single 0 so users can index [0]. */
static aq_status finish_csr(aq_model *m) {
  int32_t **starts[5] = {&m->curve_start, &m->domain_loop_start, &m->loop_start, &m->river_start,
                         &m->boundary_start};
  for (int i = 0; i < 5; i++)
    if (!*starts[i]) {
      *starts[i] = calloc(1, sizeof(int32_t));
      if (!*starts[i]) return AQ_ERR_NOMEM;
    }
  return AQ_OK;
}

aq_status aq_model_parse(const char *text, const char *name, aq_model **out, aq_diag *d) {
  if (out) *out = NULL;
  aq_diag_clear(d);
  const char *file = name ? name : "<string>";
  if (!text || !out) return aq_diag_set(d, AQ_ERR_ARG, file, 0, "NULL text or output pointer");
  parser p;
  memset(&p, 0, sizeof p);
  p.file = file;
  p.d = d;
  p.m = calloc(1, sizeof *p.m);
  aq_status s = AQ_ERR_NOMEM;
  if (!p.m) goto done;
  p.b.m = p.m;
  p.b.file = file;
  p.m->smoothing = -1;
  p.m->feature_size = 1;
  p.m->path = malloc(strlen(file) + 1);
  if (!p.m->path) goto done;
  strcpy(p.m->path, file);
  if ((s = aq_hmap_init(&p.ids, 64))) goto done;
  s = parse_all(&p, text);
  if (s == AQ_OK) s = finish_csr(p.m);
  if (s == AQ_OK) s = aq_model_validate_(&p.b, d);
done:
  if (s == AQ_ERR_NOMEM && (!d || d->status != AQ_ERR_NOMEM))
    aq_diag_set(d, AQ_ERR_NOMEM, file, p.line, "out of memory while reading the model");
  aq_hmap_free(&p.ids);
  free(p.toks);
  if (p.m) {
    free_names(p.b.layer_top_name, p.m->nlayers);
    free_names(p.b.layer_bottom_name, p.m->nlayers);
  }
  if (s == AQ_OK) *out = p.m;
  else aq_model_destroy(p.m);
  return s;
}

aq_status aq_model_read(const char *path, aq_model **out, aq_diag *d) {
  if (out) *out = NULL;
  aq_diag_clear(d);
  if (!path || !out) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "NULL path or output pointer");
  FILE *f = fopen(path, "rb");
  if (!f) return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot open model file: %s", strerror(errno));
  size_t cap = 1 << 16, n = 0;
  char *buf = malloc(cap);
  aq_status s = AQ_OK;
  int read_errno = 0;
  while (buf) {
    if (n + 1 >= cap) {
      char *nb = cap <= SIZE_MAX / 2 ? realloc(buf, cap * 2) : NULL;
      if (!nb) { /* out of memory is an error, never a shorter model */
        free(buf);
        buf = NULL;
        break;
      }
      buf = nb;
      cap *= 2;
    }
    errno = 0;
    size_t got = fread(buf + n, 1, cap - 1 - n, f);
    read_errno = errno;
    n += got;
    if (got == 0) break;
  }
  if (!buf) s = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory reading the model file");
  else if (ferror(f) && read_errno == EISDIR)
    s = aq_diag_set(d, AQ_ERR_IO, path, 0, "the model path is a folder, not a model file");
  else if (ferror(f)) s = aq_diag_set(d, AQ_ERR_IO, path, 0, "error reading the model file: %s", strerror(read_errno));
  else if (memchr(buf, '\0', n)) s = aq_diag_set(d, AQ_ERR_SYNTAX, path, 0, "the model file contains a NUL byte (not a text file)");
  fclose(f);
  if (s == AQ_OK) {
    buf[n] = '\0';
    s = aq_model_parse(buf, path, out, d);
  }
  free(buf);
  return s;
}

int32_t aq_model_cell_material(const aq_model *m, int32_t l, int32_t dom) {
  return m->layer_material_domain[l] ? m->domain_material[dom] : m->layer_material[l];
}

int32_t aq_model_find_point(const aq_model *m, int32_t id) {
  if (!m) return -1;
  for (int32_t i = 0; i < m->npoints; i++) /* linear: the model keeps no index */
    if (m->point_id[i] == id) return i;
  return -1;
}
