/* aq_river_width.c -- rivers with a width: the model transformation that
 * gives every such reach two real banks (aq_river_apply_width, see
 * aq_river.h).
 *
 * Method.  Every loop edge gets a half width h: W/2 if it is an edge of a
 * reach with width W, else 0.  At every point J that touches a width edge
 * the edges at J are sorted counter-clockwise; between two consecutive
 * edges lies a sector (one domain, or outside).  The sector's corner is
 * where the two edges, each offset by its h into the sector, meet (a mitre;
 * nearly straight sectors give the two offset foot points instead, or one
 * point, their midpoint, when the two half widths are equal; so do two
 * different width edges at an obtuse sector whose mitre lies beyond
 * AQ_RIVER_MITRE_LIMIT larger half widths from the point, a step instead
 * of a corner far along the narrower reach; the river oracle,
 * aq_river_check.c, rebuilds the same corners).  So:
 *   - an ordinary centreline point gives one bank point on each side;
 *   - a junction (three or more width edges) gives one corner per domain
 *     and the corners, in counter-clockwise order, outline the junction
 *     polygon;
 *   - a mouth on the outline gives the bank ends on the outline edges (the
 *     offset line meets the outline edge, taken straight), and the mouth
 *     point itself stays on the outline of the river strip;
 *   - on an h = 0 interface edge that meets a width edge, both domains
 *     must end at the same point: the farther corner is added to the
 *     nearer domain's corner too.
 * Each domain loop then replaces each of its points by the corner of its
 * own sector there (in loop order), which shortens its edges to the banks.
 * With fill-rivers, every reach becomes one strip domain per run between
 * break points (its ends and junctions it passes through): right bank
 * forward, end cap, left bank backward, start cap; every junction with a
 * polygon of at least three points becomes a junction domain.  Strip
 * material = AQ_RIVER_STRIP_MATERIAL + reach index, junction material =
 * AQ_RIVER_JUNCTION_MATERIAL + junction index; names "river_NAME" and
 * "junction_ID" (made unique with a suffix when taken).
 *
 * The new model is written as model-file text and parsed back with
 * aq_model_parse(), so it is validated exactly like a user's file (bank
 * crossings, overlaps, orientation, interfaces).  Errors found that way
 * are reported at the original file and line (the river statement for
 * anything made from a river).  Curved edges that touch a width point
 * become straight; curves keep their untouched runs of >= 2 edges.
 *
 * Files: this one holds the entry point, the working context and the width
 * edges; the corners per point are in aq_river_width_corner.c, the new
 * loops and domains in aq_river_width_loops.c, the map in
 * aq_river_width_map.c, the model text in aq_river_text.c (what they share:
 * aq_river_internal.h).
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_internal.h"
#include "aq_river_keys_internal.h"

aq_status rw_nomem(wctx *c) {
  return aq_diag_set(c->d, AQ_ERR_NOMEM, c->in->path, 0, "out of memory applying river widths");
}

/* ---------------------------------------------------------------------------
 * Context
 * ------------------------------------------------------------------------- */

static void free_ctx(wctx *c) {
  for (int32_t i = 0; i < c->npts; i++) {
    free(c->pts[i].nbr); free(c->pts[i].h); free(c->pts[i].reach); free(c->pts[i].sec);
  }
  free(c->pts); free(c->txy); free(c->tsp); free(c->tline); free(c->towner); free(c->tsrc); free(c->tid); free(c->free_ids);
  free(c->tused); free(c->aff); free(c->ekeys); free(c->ereach);
  if (c->nds)
    for (int32_t i = 0; i < c->nnd; i++) free(c->nds[i].name);
  free(c->nds); free(c->ndnames); free(c->loop_of_dom); free(c->lb.v);
}

/* Widths must be >= 0 (0: on the interface); a NaN or negative width is refused. */
static aq_status m_check_widths(const aq_model *in, aq_diag *d) {
  for (int32_t r = 0; r < in->nrivers; r++)
    if (!(in->river_width[r] >= 0) || isinf(in->river_width[r]))
      return aq_diag_set(d, AQ_ERR_MODEL, in->path, in->river_line[r],
                         "width of river '%s' must be > 0 (got %g)", in->river_name[r], in->river_width[r]);
  return AQ_OK;
}

/* The point table, the original points first, and room for the width edges. */
static aq_status init_point_table(wctx *c) {
  const aq_model *m = c->in;
  int32_t np = m->npoints, nr = m->nrivers;
  c->cap_tab = np + 16;
  c->np_tab = np;
  c->txy = malloc(2 * (size_t)c->cap_tab * sizeof *c->txy);
  c->tsp = malloc((size_t)c->cap_tab * sizeof *c->tsp);
  c->tline = malloc((size_t)c->cap_tab * sizeof *c->tline);
  c->towner = malloc((size_t)c->cap_tab * sizeof *c->towner);
  c->tsrc = malloc((size_t)c->cap_tab * sizeof *c->tsrc);
  c->tid = malloc((size_t)c->cap_tab * sizeof *c->tid);
  c->tused = calloc((size_t)c->cap_tab, 1);
  c->aff = malloc(((size_t)np + 1) * sizeof *c->aff);
  int32_t nwe = 0;
  for (int32_t r = 0; r < nr; r++)
    if (m->river_width[r] > 0) nwe += m->river_start[r + 1] - m->river_start[r] - 1;
  c->ekeys = malloc(((size_t)nwe + 1) * sizeof *c->ekeys);
  c->ereach = malloc(((size_t)nwe + 1) * sizeof *c->ereach);
  if (!c->txy || !c->tsp || !c->tline || !c->towner || !c->tsrc || !c->tid || !c->tused || !c->aff || !c->ekeys || !c->ereach)
    return rw_nomem(c);
  c->next_id = 1;
  for (int32_t p = 0; p < np; p++) {
    c->txy[2 * p] = m->point_xy[2 * p];
    c->txy[2 * p + 1] = m->point_xy[2 * p + 1];
    c->tsp[p] = m->point_spacing[p];
    c->tline[p] = m->point_line[p];
    c->towner[p] = -1;
    c->tsrc[p] = -1;
    c->tid[p] = m->point_id[p];
    c->aff[p] = -1;
    if (m->point_id[p] >= c->next_id) c->next_id = (int64_t)m->point_id[p] + 1;
  }
  return AQ_OK;
}

/* ---------------------------------------------------------------------------
 * Width edges
 * ------------------------------------------------------------------------- */

/* A reach with a width must have two ends. */
static aq_status check_open_reaches(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1];
    if (m->river_pts[k0] == m->river_pts[k1 - 1])
      return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                         "river '%s' with a width is closed (first point = last); a reach with a width must have two ends",
                         m->river_name[r]);
  }
  return AQ_OK;
}

/* Shell sort of n (key, reach) pairs by key. */
static void sort_edge_keys(uint64_t *key, int32_t *reach, int32_t n) {
  for (int32_t gap = n / 2; gap > 0; gap /= 2)
    for (int32_t i = gap; i < n; i++) {
      uint64_t kk = key[i];
      int32_t rr = reach[i], j = i;
      while (j >= gap && key[j - gap] > kk) {
        key[j] = key[j - gap];
        reach[j] = reach[j - gap];
        j -= gap;
      }
      key[j] = kk;
      reach[j] = rr;
    }
}

/* The sorted width-edge table; an edge in two width reaches is an error. */
static aq_status collect_width_edges(wctx *c) {
  const aq_model *m = c->in;
  int32_t idx = 0;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    for (int32_t k = m->river_start[r]; k + 1 < m->river_start[r + 1]; k++) {
      c->ekeys[idx] = rv_undirected_key(m->river_pts[k], m->river_pts[k + 1]);
      c->ereach[idx] = r;
      idx++;
    }
  }
  sort_edge_keys(c->ekeys, c->ereach, idx);
  c->nekeys = idx;
  for (int32_t i = 1; i < idx; i++)
    if (c->ekeys[i] == c->ekeys[i - 1]) {
      int32_t r = c->ereach[i] > c->ereach[i - 1] ? c->ereach[i] : c->ereach[i - 1];
      return aq_diag_set(c->d, AQ_ERR_MODEL, m->path, m->river_line[r],
                         "river '%s': edge %d-%d is already part of river '%s'", m->river_name[r],
                         (int)m->point_id[(int32_t)(c->ekeys[i] & 0xffffffffu)],
                         (int)m->point_id[(int32_t)(c->ekeys[i] >> 32)],
                         m->river_name[c->ereach[i] == r ? c->ereach[i - 1] : c->ereach[i]]);
    }
  return AQ_OK;
}

/* Strips break at the ends of reaches with a width and at junctions. */
static void mark_breaks(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t r = 0; r < m->nrivers; r++) {
    if (!(m->river_width[r] > 0)) continue;
    int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1];
    for (int32_t k = k0; k < k1; k++) {
      apt *a = &c->pts[c->aff[m->river_pts[k]]];
      if (k == k0 || k == k1 - 1 || a->w >= 3) a->brk = 1;
    }
  }
}

/* Points of the table the new model refers to. */
static void mark_used(wctx *c) {
  const aq_model *m = c->in;
  for (int32_t i = 0; i < c->lb.n; i++) c->tused[c->lb.v[i]] = 1;
  for (int32_t w = 0; w < m->nwells; w++) c->tused[m->well_pt[w]] = 1;
  for (int32_t k = 0; k < m->river_start[m->nrivers]; k++)
    if (c->mp->cl_new[k] >= 0) c->tused[c->mp->cl_new[k]] = 1;
}

/* The new model as text, parsed back (validation), with original lines. */
static aq_status write_model(wctx *c, aq_model **tm) {
  const aq_model *m = c->in;
  uint8_t *touched = malloc((size_t)m->npoints + 1);
  if (!touched) return rw_nomem(c);
  for (int32_t p = 0; p < m->npoints; p++) touched[p] = c->aff[p] >= 0;
  aq_river_text_in ti;
  ti.m = m;
  ti.npt = c->np_tab;
  ti.xy = c->txy;
  ti.sp = c->tsp;
  ti.line = c->tline;
  ti.owner = c->towner;
  ti.src = c->tsrc;
  ti.id = c->tid;
  ti.used = c->tused;
  ti.touched = touched;
  ti.loop_pts = c->lb.v;
  ti.loop_range = c->loop_of_dom;
  ti.nnew = c->nnd;
  ti.nd = c->nds;
  ti.cl_new = c->mp->cl_new;
  aq_status s = aq_river_text_model_(&ti, tm, c->d);
  free(touched);
  if (s) *tm = NULL;
  return s;
}

/* ---------------------------------------------------------------------------
 * Entry point
 * ------------------------------------------------------------------------- */

aq_status aq_river_apply_width(const aq_model *in, aq_model **out, aq_river_map *mp, aq_diag *d) {
  if (out) *out = NULL;
  if (!in || !out || !mp) return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_apply_width: bad argument");
  aq_diag_clear(d);
  wctx c;
  memset(&c, 0, sizeof c);
  c.in = in;
  c.d = d;
  c.mp = mp;
  aq_model *tm = NULL;
  aq_status s = rw_map_alloc(mp, in);
  if (!s) s = rw_map_junctions(mp, in);
  if (s) s = rw_nomem(&c);
  else if (m_check_widths(in, d)) s = d ? d->status : AQ_ERR_MODEL;
  if (!s) s = init_point_table(&c);
  if (!s) s = check_open_reaches(&c);
  if (!s) s = collect_width_edges(&c);
  if (!s) s = rw_build_points(&c);
  if (!s) {
    mark_breaks(&c);
    s = rw_build_domain_loops(&c);
  }
  if (!s) s = rw_build_junctions(&c);
  if (!s) s = rw_build_strips(&c);
  if (!s) s = rw_map_banks_and_corners(&c);
  if (!s) s = rw_keep_zero_reaches(&c);
  if (!s) {
    mark_used(&c);
    s = write_model(&c, &tm);
  }
  if (!s && rw_renumber_map(&c, tm)) s = rw_nomem(&c);
  free_ctx(&c);
  if (s) {
    aq_model_destroy(tm);
    aq_river_map_free(mp);
    return s;
  }
  *out = tm;
  return AQ_OK;
}
