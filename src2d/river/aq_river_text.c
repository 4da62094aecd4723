/* aq_river_text.c -- the second half of aq_river_apply_width(): write the
 * transformed model as model-file text, parse it back with aq_model_parse()
 * (so it is validated exactly like a user's file), and report errors and
 * line numbers in terms of the ORIGINAL file: every generated line records
 * the original line it stands for and the river it comes from.
 */
#include <ctype.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river_internal.h"

/* ---------------------------------------------------------------------------
 * Text buffer with a line map (generated line -> original line)
 * ------------------------------------------------------------------------- */

typedef struct tbuf {
  char *s;
  size_t n, cap;
  int32_t *line;  /* [nlines+1] original line of generated line i (1-based) */
  int32_t *owner; /* [nlines+1] river index a line comes from, or -1       */
  int32_t nlines, cap_lines;
  int oom;
} tbuf;

static void tb_line(tbuf *t, int32_t orig, int32_t owner, const char *fmt, ...) {
  if (t->oom) return;
  va_list ap;
  for (;;) {
    va_start(ap, fmt);
    int k = vsnprintf(t->s ? t->s + t->n : NULL, t->s ? t->cap - t->n : 0, fmt, ap);
    va_end(ap);
    if (k < 0) { t->oom = 1; return; }
    if (t->s && t->n + (size_t)k + 2 < t->cap) {
      t->n += (size_t)k;
      t->s[t->n++] = '\n';
      t->s[t->n] = 0;
      break;
    }
    size_t c = (t->cap + (size_t)k + 64) * 2;
    char *ns = realloc(t->s, c);
    if (!ns) { t->oom = 1; return; }
    t->s = ns;
    t->cap = c;
  }
  if (t->nlines + 2 >= t->cap_lines) {
    int32_t c = t->cap_lines * 2 + 64;
    int32_t *a = realloc(t->line, (size_t)c * sizeof *a), *b = NULL;
    if (a) t->line = a;
    if (a) b = realloc(t->owner, (size_t)c * sizeof *b);
    if (b) t->owner = b;
    if (!a || !b) { t->oom = 1; return; }
    t->cap_lines = c;
  }
  t->nlines++;
  t->line[t->nlines] = orig;
  t->owner[t->nlines] = owner;
}

/* Rewrite "line N" in a message with original lines. */
static void remap_lines(char *msg, size_t cap, const tbuf *t) {
  char out[1024];
  size_t o = 0;
  for (const char *p = msg; *p && o + 16 < sizeof out;) {
    if (strncmp(p, "line ", 5) == 0 && isdigit((unsigned char)p[5])) {
      long v = strtol(p + 5, (char **)&p, 10);
      long w = v >= 1 && v <= t->nlines ? t->line[v] : v;
      o += (size_t)snprintf(out + o, sizeof out - o, "line %ld", w);
    } else {
      out[o++] = *p++;
    }
  }
  out[o] = 0;
  snprintf(msg, cap, "%s", out);
}

/* "HEAD id id ...": the ids id[idx[0..n-1]] on one line. */
static void tb_ids(tbuf *t, int32_t orig, int32_t owner, const char *head, const int32_t *idx, int32_t n,
                   const int32_t *id) {
  if (t->oom) return;
  size_t cap = 16 + strlen(head) + (size_t)n * 12, o = 0;
  char *line = malloc(cap);
  if (!line) { t->oom = 1; return; }
  o += (size_t)snprintf(line, cap, "%s", head);
  for (int32_t z = 0; z < n; z++) o += (size_t)snprintf(line + o, cap - o, " %d", (int)id[idx[z]]);
  tb_line(t, orig, owner, "%s", line);
  free(line);
}

static void write_points(tbuf *t, const aq_river_text_in *ti) {
  for (int32_t i = 0; i < ti->npt; i++)
    if (ti->used[i])
      tb_line(t, ti->line[i], ti->owner[i], "point %d %.17g %.17g %.17g", (int)ti->id[i], ti->xy[2 * i],
              ti->xy[2 * i + 1], ti->sp[i]);
}

/* Curve cv touches a width point: its runs of >= 2 untouched edges stay
 * curves (a touched point ends a run and its edges become straight);
 * closed curves start at a touched point `rot`. */
static void write_curve_runs(tbuf *t, const aq_river_text_in *ti, int32_t cv, int32_t rot) {
  const aq_model *m = ti->m;
  int32_t c0 = m->curve_start[cv], n = m->curve_start[cv + 1] - c0;
  int closed = m->curve_pts[c0] == m->curve_pts[c0 + n - 1];
  int32_t len = closed ? n - 1 : n, start = closed ? rot : 0;
  int32_t last = closed ? len : len - 1, wrap = closed ? len : n;
  int32_t *run = malloc(((size_t)len + 2) * sizeof *run);
  if (!run) { t->oom = 1; return; }
  int32_t nrun = 0;
  for (int32_t q = 0; q <= last; q++) {
    int32_t p = m->curve_pts[c0 + (start + q) % wrap];
    if (ti->touched[p]) {
      nrun = 0;
      continue;
    }
    if (nrun == 0 && q > 0) {
      int32_t pp = m->curve_pts[c0 + (start + q - 1) % wrap];
      if (!ti->touched[pp]) run[nrun++] = pp;
    }
    run[nrun++] = p;
    int32_t nxt = q + 1 <= last ? m->curve_pts[c0 + (start + q + 1) % wrap] : -1;
    if (nxt < 0 || ti->touched[nxt]) {
      if (nrun >= 3) tb_ids(t, m->curve_line[cv], -1, "curve", run, nrun, m->point_id);
      nrun = 0;
    }
  }
  free(run);
}

static void write_curves(tbuf *t, const aq_river_text_in *ti) {
  const aq_model *m = ti->m;
  for (int32_t cv = 0; cv < m->ncurves; cv++) {
    int32_t c0 = m->curve_start[cv], n = m->curve_start[cv + 1] - c0, rot = -1;
    for (int32_t k = 0; k < n && rot < 0; k++)
      if (ti->touched[m->curve_pts[c0 + k]]) rot = k;
    if (rot < 0) tb_ids(t, m->curve_line[cv], -1, "curve", m->curve_pts + c0, n, m->point_id);
    else write_curve_runs(t, ti, cv, rot);
  }
}

/* The original domains with their new loops, then the strips and junctions. */
static void write_domains(tbuf *t, const aq_river_text_in *ti) {
  const aq_model *m = ti->m;
  for (int32_t dm = 0; dm < m->ndomains; dm++) {
    tb_line(t, m->domain_line[dm], -1, "domain %s material %d", m->domain_name[dm], (int)m->domain_material[dm]);
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) {
      int32_t a = ti->loop_range[2 * l], b = ti->loop_range[2 * l + 1];
      tb_ids(t, m->loop_line[l], -1, "loop", ti->loop_pts + a, b - a, ti->id);
    }
  }
  for (int32_t i = 0; i < ti->nnew; i++) {
    const newdom *nd = &ti->nd[i];
    tb_line(t, nd->line, nd->owner, "domain %s material %d", nd->name, (int)nd->material);
    tb_ids(t, nd->line, nd->owner, "loop", ti->loop_pts + nd->lstart, nd->lend - nd->lstart, ti->id);
  }
}

/* Width-0 reaches, wells, surfaces, layers and options as they were. */
static void write_rest(tbuf *t, const aq_river_text_in *ti) {
  const aq_model *m = ti->m;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (m->river_width[r] > 0) continue;
    int32_t k0 = m->river_start[r], n = m->river_start[r + 1] - k0;
    size_t cap = 8 + strlen(m->river_name[r]);
    char *head = malloc(cap);
    if (!head) { t->oom = 1; return; }
    snprintf(head, cap, "river %s", m->river_name[r]);
    tb_ids(t, m->river_line[r], r, head, ti->cl_new + k0, n, ti->id);
    free(head);
  }
  for (int32_t w = 0; w < m->nwells; w++) tb_line(t, m->well_line[w], -1, "well %d", (int)m->point_id[m->well_pt[w]]);
  for (int32_t i = 0; i < m->nsurfaces; i++) {
    const double *q = m->surface_param + 3 * i;
    if (m->surface_kind[i] == AQ_SURF_CONSTANT)
      tb_line(t, m->surface_line[i], -1, "surface %s constant %.17g", m->surface_name[i], q[0]);
    else if (m->surface_kind[i] == AQ_SURF_PLANE)
      tb_line(t, m->surface_line[i], -1, "surface %s plane %.17g %.17g %.17g", m->surface_name[i], q[0], q[1], q[2]);
    else
      tb_line(t, m->surface_line[i], -1, "surface %s raster %s", m->surface_name[i], m->surface_path[i]);
  }
  for (int32_t l = 0; l < m->nlayers; l++) {
    char mat[16];
    if (m->layer_material_domain[l]) snprintf(mat, sizeof mat, "domain");
    else snprintf(mat, sizeof mat, "%d", (int)m->layer_material[l]);
    tb_line(t, m->layer_line[l], -1, "layer %s %s %s sublayers %d material %s", m->layer_name[l],
            m->surface_name[m->layer_top[l]], m->surface_name[m->layer_bottom[l]],
            (int)m->layer_sublayers[l], mat);
  }
  tb_line(t, 0, -1, "option elements %s", m->elements == AQ_ELEM_TRI ? "tri" : "quad");
  if (m->has_min_thickness) tb_line(t, 0, -1, "option min-thickness %.17g", m->min_thickness);
  if (m->smoothing >= 0) tb_line(t, 0, -1, "option smoothing %d", m->smoothing);
  tb_line(t, 0, -1, "option river-nodes %s", m->river_nodes == AQ_RIVER_SPLIT ? "split" : "shared");
  tb_line(t, 0, -1, "option fill-rivers %s", m->fill_rivers ? "yes" : "no");
  tb_line(t, 0, -1, "option feature-size %s", m->feature_size ? "yes" : "no");
  if (m->units) tb_line(t, 0, -1, "option units %s", m->units);
}

/* Fixed-head chains (original points: a chain through a point that a
 * width reach replaced is refused at its line) and conductivities. */
static void write_hydro(tbuf *t, const aq_river_text_in *ti) {
  const aq_model *m = ti->m;
  for (int32_t b = 0; b < m->nboundaries; b++) {
    int32_t k0 = m->boundary_start[b], n = m->boundary_start[b + 1] - k0;
    size_t cap = 48 + strlen(m->boundary_name[b]);
    char *head = malloc(cap);
    if (!head) { t->oom = 1; return; }
    snprintf(head, cap, "boundary %s head %.17g", m->boundary_name[b], m->boundary_head[b]);
    tb_ids(t, m->boundary_line[b], -1, head, m->boundary_pts + k0, n, m->point_id);
    free(head);
  }
  for (int32_t i = 0; i < m->nmatprops; i++)
    tb_line(t, m->matprop_line[i], -1, "material %d k %.17g k33 %.17g", (int)m->matprop_id[i],
            m->matprop_k[i], m->matprop_k33[i]);
}

/* Write the point of generated id v into out (at most cap bytes): the
 * file's own id, or for a point the width step made, which river's bank
 * and which model point it was made for (its id is in no file). */
static size_t name_point(char *out, size_t cap, const aq_river_text_in *ti, long v) {
  const aq_model *m = ti->m;
  for (int32_t i = m->npoints; i < ti->npt; i++)
    if (ti->id[i] == v && ti->src[i] >= 0)
      return ti->owner[i] >= 0
                 ? (size_t)snprintf(out, cap, "[a bank point of river '%s' at point %d]",
                                    m->river_name[ti->owner[i]], (int)m->point_id[ti->src[i]])
                 : (size_t)snprintf(out, cap, "[a junction corner at point %d]",
                                    (int)m->point_id[ti->src[i]]);
  return (size_t)snprintf(out, cap, "%ld", v);
}

/* Rewrite the point ids after "point " and "edge " (and "edge A-B") in a
 * message about the generated text with name_point(). */
static void remap_ids(char *msg, size_t cap, const aq_river_text_in *ti) {
  char out[1024];
  size_t o = 0;
  for (const char *p = msg; *p && o + 160 < sizeof out;) {
    int kw = strncmp(p, "point ", 6) == 0 ? 6 : strncmp(p, "edge ", 5) == 0 ? 5 : 0;
    if (kw && isdigit((unsigned char)p[kw]) && (p == msg || !isalnum((unsigned char)p[-1]))) {
      memcpy(out + o, p, (size_t)kw);
      o += (size_t)kw;
      p += kw;
      for (int k = 0; k < 2; k++) {
        long v = strtol(p, (char **)&p, 10);
        o += name_point(out + o, sizeof out - o, ti, v);
        if (o >= sizeof out) o = sizeof out - 1;
        if (kw != 5 || *p != '-' || !isdigit((unsigned char)p[1])) break;
        out[o++] = *p++;
      }
    } else {
      out[o++] = *p++;
    }
  }
  out[o] = 0;
  snprintf(msg, cap, "%s", out);
}

/* An error in the generated text, told at the original line; blamed on a
 * river when the line or a new point it names comes from one. */
static aq_status report_parse_error(const aq_river_text_in *ti, const tbuf *t, aq_status s, aq_diag *pd,
                                    aq_diag *d) {
  const aq_model *m = ti->m;
  int32_t gl = pd->line;
  int32_t ol = gl >= 1 && gl <= t->nlines ? t->line[gl] : 0;
  int32_t owner = gl >= 1 && gl <= t->nlines ? t->owner[gl] : -1;
  for (const char *p = pd->msg; *p && owner < 0; p++) {
    if (!isdigit((unsigned char)*p) || (p > pd->msg && isdigit((unsigned char)p[-1]))) continue;
    long v = strtol(p, NULL, 10);
    for (int32_t i = m->npoints; i < ti->npt; i++)
      if (ti->id[i] == v && ti->owner[i] >= 0) { owner = ti->owner[i]; break; }
  }
  remap_lines(pd->msg, sizeof pd->msg, t);
  remap_ids(pd->msg, sizeof pd->msg, ti);
  if (owner >= 0)
    return aq_diag_set(d, s == AQ_ERR_NOMEM ? s : AQ_ERR_GEOMETRY, m->path, m->river_line[owner],
                       "the banks of river '%s' (width %g) do not fit: %s", m->river_name[owner],
                       m->river_width[owner], pd->msg);
  return aq_diag_set(d, s, m->path, ol, "after applying river widths: %s", pd->msg);
}

/* The parsed model's lines become original lines, its name the original
 * file's; surface paths as given. */
static aq_status restore_origin(aq_model *tm, const aq_model *m, const tbuf *t) {
  int32_t *arrs[] = {tm->point_line, tm->curve_line, tm->domain_line, tm->loop_line,
                     tm->river_line, tm->well_line, tm->surface_line, tm->layer_line,
                     tm->boundary_line, tm->matprop_line};
  int32_t cnt[] = {tm->npoints, tm->ncurves, tm->ndomains, tm->nloops,
                   tm->nrivers, tm->nwells, tm->nsurfaces, tm->nlayers,
                   tm->nboundaries, tm->nmatprops};
  for (int q = 0; q < 10; q++)
    for (int32_t i = 0; i < cnt[q]; i++)
      if (arrs[q][i] >= 1 && arrs[q][i] <= t->nlines) arrs[q][i] = t->line[arrs[q][i]];
  for (int32_t i = 0; i < tm->nsurfaces && i < m->nsurfaces; i++)
    if (m->surface_path[i]) {
      char *p = strdup(m->surface_path[i]);
      if (!p) return AQ_ERR_NOMEM;
      free(tm->surface_path[i]);
      tm->surface_path[i] = p;
    }
  if (m->path) {
    char *p = strdup(m->path);
    if (!p) return AQ_ERR_NOMEM;
    free(tm->path);
    tm->path = p;
  }
  return AQ_OK;
}

aq_status aq_river_text_model_(const aq_river_text_in *ti, aq_model **out, aq_diag *d) {
  const aq_model *m = ti->m;
  aq_model *tm = NULL;
  aq_status s = AQ_OK;
  tbuf t;
  memset(&t, 0, sizeof t);
  *out = NULL;
  tb_line(&t, 0, -1, "aqmesh 1");
  write_points(&t, ti);
  write_curves(&t, ti);
  write_domains(&t, ti);
  write_rest(&t, ti);
  write_hydro(&t, ti);
  if (t.oom) {
    s = AQ_ERR_NOMEM;
  } else {
    aq_diag pd;
    aq_diag_clear(&pd);
    /* Parsed without a file name: the raster paths in the text are already
     * resolved against the model's folder, and a name with a folder would
     * resolve them a second time. report_parse_error() names the file. */
    s = aq_model_parse(t.s, NULL, &tm, &pd);
    if (s) {
      s = report_parse_error(ti, &t, s, &pd, d);
      tm = NULL;
    } else {
      s = restore_origin(tm, m, &t);
    }
  }
  free(t.s);
  free(t.line);
  free(t.owner);
  if (s == AQ_ERR_NOMEM && (!d || d->status != AQ_ERR_NOMEM))
    aq_diag_set(d, s, m->path, 0, "out of memory applying river widths");
  if (s) {
    aq_model_destroy(tm);
    return s;
  }
  *out = tm;
  return AQ_OK;
}
