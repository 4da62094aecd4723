/* aq_import.c -- `aqmesh import` (aq_import.h): read the layers, resolve
 * spacings and names, build the topology, find the rivers and boundaries
 * along the borders and the zones of the wells; aq_import_write.c writes
 * the model. */
#include "aq_import.h"

#include <ctype.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_import_internal.h"

/* Default spacing without --spacing: this fraction of the zones' extent
 * (diagonal), a coarse first mesh the user refines. */
#define AQ_IMPORT_DEFAULT_SPACING_FRACTION 0.02

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A model name ([A-Za-z_][A-Za-z0-9_.-]*) from an attribute, or
 * PREFIX_FID[_PART] without one.  Caller frees; NULL on OOM. */
static char *make_name(const char *attr, const char *prefix, long long fid, int part) {
  char buf[160];
  if (attr && *attr) {
    size_t k = 0;
    if (!isalpha((unsigned char)attr[0]) && attr[0] != '_') buf[k++] = '_';
    for (const char *c = attr; *c && k < 100; c++)
      buf[k++] = (isalnum((unsigned char)*c) || *c == '_' || *c == '.' || *c == '-') ? *c : '_';
    buf[k] = '\0';
  } else {
    snprintf(buf, sizeof buf, "%s_%lld", prefix, fid);
  }
  if (part > 0) snprintf(buf + strlen(buf), sizeof buf - strlen(buf), "_%d", part + 1);
  char *s = malloc(strlen(buf) + 8);
  if (s) strcpy(s, buf);
  return s;
}

static aq_status names_and_spacing(aq_import_state *st, aq_diag *d) {
  const aq_import_data *g = &st->data;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (int32_t k = 0; k < g->ring_start[g->nrings]; k++) {
    x0 = fmin(x0, g->xy[2 * k]);
    x1 = fmax(x1, g->xy[2 * k]);
    y0 = fmin(y0, g->xy[2 * k + 1]);
    y1 = fmax(y1, g->xy[2 * k + 1]);
  }
  st->default_spacing = st->o->spacing > 0 ? st->o->spacing
                                           : AQ_IMPORT_DEFAULT_SPACING_FRACTION * hypot(x1 - x0, y1 - y0);
  st->part_spacing = malloc(((size_t)g->nparts + 1) * sizeof *st->part_spacing);
  st->part_name = calloc((size_t)g->nparts + 1, sizeof *st->part_name);
  if (!st->part_spacing || !st->part_name) return AQ_ERR_NOMEM;
  for (int32_t p = 0; p < g->nparts; p++) {
    double sp = g->part_spacing[p];
    if (!isnan(sp) && !(sp > 0))
      return aq_diag_set(d, AQ_ERR_MODEL, st->o->zones, 0, "zone feature %lld: spacing %g is not > 0",
                         (long long)g->part_fid[p], sp);
    st->part_spacing[p] = isnan(sp) ? st->default_spacing : sp;
    int part = 0;
    for (int32_t q = p - 1; q >= 0 && g->part_fid[q] == g->part_fid[p]; q--) part++;
    if (!(st->part_name[p] = make_name(g->part_name[p], "zone", (long long)g->part_fid[p], part)))
      return AQ_ERR_NOMEM;
    aq_import_uniquify_(st->part_name, p);
  }
  return AQ_OK;
}

/* Even-odd point in the rings of part p (the data's coordinates). */
static int in_part(const aq_import_data *g, int32_t p, const double *q) {
  int in = 0;
  for (int32_t r = g->part_ring_start[p]; r < g->part_ring_start[p + 1]; r++) {
    int32_t k0 = g->ring_start[r], k1 = g->ring_start[r + 1];
    for (int32_t k = k0, j = k1 - 1; k < k1; j = k++) {
      const double *a = &g->xy[2 * k], *b = &g->xy[2 * j];
      if ((a[1] > q[1]) != (b[1] > q[1]) &&
          q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
        in = !in;
    }
  }
  return in;
}

static aq_status wells(aq_import_state *st, aq_diag *d) {
  const aq_import_data *g = &st->data;
  st->well_sp = malloc(((size_t)g->nwells + 1) * sizeof *st->well_sp);
  if (!st->well_sp) return AQ_ERR_NOMEM;
  for (int32_t w = 0; w < g->nwells; w++) {
    int32_t p = 0;
    while (p < g->nparts && !in_part(g, p, &g->well_xy[2 * w])) p++;
    if (p == g->nparts)
      return aq_diag_set(d, AQ_ERR_MODEL, st->o->wells, 0,
                         "well feature %lld at %.3f %.3f lies in no zone (remove it or extend "
                         "the zones)", (long long)g->well_fid[w], g->well_xy[2 * w], g->well_xy[2 * w + 1]);
    st->well_sp[w] = st->o->well_spacing > 0 ? st->o->well_spacing : st->part_spacing[p];
  }
  return AQ_OK;
}

/* The ends of every river and boundary line as vertices of the borders. */
static aq_status line_ends(aq_import_state *st, const aq_import_lines *l, const char *what,
                           const char *path, int32_t *ends, aq_diag *d) {
  for (int32_t i = 0; i < l->n; i++)
    for (int k = 0; k < 2; k++) {
      int32_t at = k ? l->start[i + 1] - 1 : l->start[i];
      aq_status s = aq_topo_add_point(&st->topo, l->xy[2 * at], l->xy[2 * at + 1], &ends[2 * i + k], d);
      int32_t p = 0;
      while (s == AQ_ERR_GEOMETRY && p < st->data.nparts && !in_part(&st->data, p, &l->xy[2 * at])) p++;
      if (s == AQ_ERR_GEOMETRY && p == st->data.nparts)
        return aq_diag_set(d, s, path, 0,
                           "%s feature %lld: its %s end %.3f %.3f lies outside every zone: end the "
                           "line on the zones' border (clip it to the zones)", what,
                           (long long)l->fid[i], k ? "last" : "first", l->xy[2 * at], l->xy[2 * at + 1]);
      if (s == AQ_ERR_GEOMETRY)
        return aq_diag_set(d, s, path, 0,
                           "%s feature %lld: its %s end %.3f %.3f is on no zone border (within the "
                           "snap tolerance %g); a %s must run along zone borders: make it one (split "
                           "the zone along it%s) or raise --snap", what, (long long)l->fid[i],
                           k ? "last" : "first", l->xy[2 * at], l->xy[2 * at + 1], st->topo.tol, what,
                           l == &st->data.rivers ? ", or give the river a width and let it cross the "
                                                   "zone from border to border" : "");
      if (s) return s;
    }
  return AQ_OK;
}

/* Does river line i follow the outline instead of interfaces? */
static int on_outline(const aq_import_state *st, const aq_import_lines *l, int32_t i,
                      const int32_t *ends) {
  int32_t *v = NULL, n = 0;
  aq_diag quiet;
  aq_diag_clear(&quiet);
  aq_status s = aq_topo_path(&st->topo, ends[2 * i], ends[2 * i + 1], 1, &l->xy[2 * l->start[i]],
                             l->start[i + 1] - l->start[i], &v, &n, &quiet);
  free(v);
  return s == AQ_OK;
}

static aq_status follow(aq_import_state *st, const aq_import_lines *l, const int32_t *ends,
                        int river, aq_import_chainref *out, aq_diag *d) {
  const char *path = river ? st->o->rivers : st->o->boundaries;
  for (int32_t i = 0; i < l->n; i++) {
    aq_import_chainref *c = &out[i];
    int part = 0;
    for (int32_t q = i - 1; q >= 0 && l->fid[q] == l->fid[i]; q--) part++;
    if (!(c->name = make_name(l->name[i], river ? "river" : "bc", (long long)l->fid[i], part)))
      return AQ_ERR_NOMEM;
    c->value = l->value[i];
    aq_status s = aq_topo_path(&st->topo, ends[2 * i], ends[2 * i + 1], river ? 2 : 1,
                               &l->xy[2 * l->start[i]], l->start[i + 1] - l->start[i], &c->v, &c->n, d);
    if (s == AQ_ERR_GEOMETRY && river && on_outline(st, l, i, ends))
      return aq_diag_set(d, s, path, 0,
                         "river feature %lld runs along the outer boundary of the zones: a model "
                         "river lies on an interface between two domains (water exchanged with "
                         "the land on both sides), and the outline has land on one side only; "
                         "add the zone beyond the river to the data, or give a fixed head "
                         "there with --boundaries", (long long)l->fid[i]);
    if (s == AQ_ERR_GEOMETRY && river)
      return aq_diag_set(d, s, path, 0,
                         "river feature %lld follows no chain of zone borders between two zones "
                         "(within the snap tolerance %g)%s: make the river a border (split the "
                         "zone along it)%s, or raise --snap if it is digitised beside the border",
                         (long long)l->fid[i], st->topo.tol,
                         isnan(c->value) || c->value <= 0 ? " and has no width" : "",
                         isnan(c->value) || c->value <= 0
                             ? ", give it a width (--width-field: the import cuts a zone along a "
                               "river with a width that crosses it)"
                             : "");
    if (s == AQ_ERR_GEOMETRY)
      return aq_diag_set(d, s, path, 0,
                         "boundary feature %lld does not follow the outer boundary of the zones "
                         "(within the snap tolerance %g): a fixed head lies on the outline",
                         (long long)l->fid[i], st->topo.tol);
    if (s) return s;
    if (!river && isnan(c->value))
      return aq_diag_set(d, AQ_ERR_MODEL, path, 0, "boundary feature %lld has no head (field '%s')",
                         (long long)l->fid[i], st->o->head_field ? st->o->head_field : "head");
    if (river) c->value = isnan(c->value) || c->value <= 0 ? 0 : c->value;
  }
  return AQ_OK;
}

static aq_status lines(aq_import_state *st, aq_diag *d) {
  const aq_import_data *g = &st->data;
  int32_t *re = malloc(2 * ((size_t)g->rivers.n + 1) * sizeof *re);
  int32_t *be = malloc(2 * ((size_t)g->boundaries.n + 1) * sizeof *be);
  st->riv = calloc((size_t)g->rivers.n + 1, sizeof *st->riv);
  st->bnd = calloc((size_t)g->boundaries.n + 1, sizeof *st->bnd);
  aq_status s = (!re || !be || !st->riv || !st->bnd) ? AQ_ERR_NOMEM : AQ_OK;
  st->nriv = g->rivers.n;
  st->nbnd = g->boundaries.n;
  st->topo.corner_deg = AQ_IMPORT_CHAR_CORNER_DEG;
  st->topo.corner_len = AQ_IMPORT_DP_FRACTION;
  if (!s) s = line_ends(st, &g->rivers, "river", st->o->rivers, re, d);
  if (!s) s = line_ends(st, &g->boundaries, "boundary", st->o->boundaries, be, d);
  if (!s) s = aq_topo_finish(&st->topo, d);
  if (!s) s = follow(st, &g->rivers, re, 1, st->riv, d);
  if (!s) s = follow(st, &g->boundaries, be, 0, st->bnd, d);
  free(re);
  free(be);
  return s;
}

/* The snap tolerance: --snap, or a fraction of the smallest spacing. */
static double snap_tol(const aq_import_state *st) {
  double minsp = INFINITY;
  for (int32_t p = 0; p < st->data.nparts; p++) minsp = fmin(minsp, st->part_spacing[p]);
  return st->o->snap > 0 ? st->o->snap : AQ_IMPORT_SNAP_FRACTION * minsp;
}

static aq_status topology(aq_import_state *st, aq_diag *d) {
  const aq_import_data *g = &st->data;
  double tol = snap_tol(st);
  aq_topo_input in = {g->nparts, g->part_fid, st->part_spacing, g->part_ring_start,
                      g->nrings, g->ring_start, g->xy};
  aq_status s = aq_topo_build(&in, tol, &st->topo, d);
  if (s && s != AQ_ERR_NOMEM) snprintf(d->file, sizeof d->file, "%s", st->o->zones);
  return s;
}

static void state_free(aq_import_state *st) {
  for (int32_t i = 0; i < st->nriv; i++) {
    free(st->riv[i].name);
    free(st->riv[i].v);
  }
  for (int32_t i = 0; i < st->nbnd; i++) {
    free(st->bnd[i].name);
    free(st->bnd[i].v);
  }
  free(st->riv);
  free(st->bnd);
  if (st->part_name)
    for (int32_t p = 0; p < st->data.nparts; p++) free(st->part_name[p]);
  free(st->part_name);
  free(st->part_spacing);
  free(st->well_sp);
  free(st->chain_tol);
  free(st->slot_tight);
  free(st->layers_text);
  aq_topo_free(&st->topo);
  aq_import_data_free(&st->data);
}

aq_status aq_import_run(const aq_import_opts *o, aq_import_result *r, aq_diag *d) {
  double t0 = now();
  memset(r, 0, sizeof *r);
  aq_diag_clear(d);
  if (!o || !o->zones || !o->out) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "import: no zones or output");
  aq_import_state st;
  memset(&st, 0, sizeof st);
  st.o = o;
  aq_status s = aq_import_read(o, &st.data, d);
  r->zone_features = st.data.features;
  r->zone_parts = st.data.nparts;
  r->river_features = st.data.rivers.features;
  r->boundary_features = st.data.boundaries.features;
  r->well_features = st.data.well_features;
  r->vertices_read = st.data.nrings ? st.data.ring_start[st.data.nrings] : 0;
  if (!s) s = names_and_spacing(&st, d);
  if (!s && st.data.rivers.n) s = aq_import_cut_(&st, snap_tol(&st), d);
  if (!s) s = wells(&st, d);
  if (!s) s = topology(&st, d);
  if (!s) s = lines(&st, d);
  if (!s) s = aq_import_write_(&st, r, d);
  /* the log goes to the caller whatever happened */
  r->log = st.data.log;
  r->nlog = st.data.nlog;
  st.data.log = NULL;
  st.data.nlog = 0;
  state_free(&st);
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, o->out, 0, "out of memory during the import");
  r->seconds = now() - t0;
  return s;
}

void aq_import_result_free(aq_import_result *r) {
  for (int32_t i = 0; i < r->nlog; i++) free(r->log[i]);
  free(r->log);
  memset(r, 0, sizeof *r);
}
