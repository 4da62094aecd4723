/* aq_river_width_loops.c -- the loops of the model with banks: every
 * original loop with each point replaced by its own sector's corner
 * (rw_build_domain_loops), the junction polygons (rw_build_junctions) and,
 * with fill-rivers, the strip domains (rw_build_strips), one after another
 * in one buffer (ibuf), with the new domains' names made unique.
 */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_internal.h"

/* ---------------------------------------------------------------------------
 * Loops
 * ------------------------------------------------------------------------- */

/* Start a new loop at the end of the buffer; returns its first slot. */
static int32_t ib_open(ibuf *b) {
  b->open = b->n;
  return b->open;
}

static void ib_push(ibuf *b, int32_t x) {
  if (b->oom) return;
  if (b->n > b->open && b->v[b->n - 1] == x) return;
  if (b->n == b->cap) {
    int32_t c = b->cap * 2 + 32;
    int32_t *nv = realloc(b->v, (size_t)c * sizeof *nv);
    if (!nv) { b->oom = 1; return; }
    b->v = nv;
    b->cap = c;
  }
  b->v[b->n++] = x;
}

/* Close a loop buffer: drop a last point equal to the first. */
static void ib_close(ibuf *b, int32_t from) {
  while (b->n - from > 1 && b->v[b->n - 1] == b->v[from]) b->n--;
}

static void push_sector(ibuf *b, const sector *s, int reverse) {
  for (int32_t q = 0; q < s->np; q++) ib_push(b, s->pt[reverse ? s->np - 1 - q : q]);
}

/* All sectors of a CCW from sector i0 round to sector i0-1. */
static void push_all(ibuf *b, const apt *a, int32_t i0) {
  for (int32_t t = 0; t < a->k; t++) push_sector(b, &a->sec[(i0 + t) % a->k], 0);
}

/* Sectors i0, i0+1, ... up to but not including i1 (CCW). */
static void push_range(ibuf *b, const apt *a, int32_t i0, int32_t i1) {
  for (int32_t t = i0; t != i1; t = (t + 1) % a->k) push_sector(b, &a->sec[t], 0);
}

/* ---------------------------------------------------------------------------
 * Names of the new domains
 * ------------------------------------------------------------------------- */

static int name_taken(const aq_model *m, char **extra, int32_t nextra, const char *s) {
  for (int32_t i = 0; i < m->ndomains; i++)
    if (strcmp(m->domain_name[i], s) == 0) return 1;
  for (int32_t i = 0; i < nextra; i++)
    if (strcmp(extra[i], s) == 0) return 1;
  return 0;
}

/* printf into a fresh string of the right size (names have no length
 * limit); NULL when out of memory. */
static char *str_printf(const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int n = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (n < 0) return NULL;
  char *buf = malloc((size_t)n + 1);
  if (!buf) return NULL;
  va_start(ap, fmt);
  vsnprintf(buf, (size_t)n + 1, fmt, ap);
  va_end(ap);
  return buf;
}

/* base, or base_2, base_3, ... when taken; NULL when out of memory. */
static char *unique_name(const aq_model *m, char **extra, int32_t nextra, const char *base) {
  char *name = str_printf("%s", base);
  for (int k = 2; name && name_taken(m, extra, nextra, name); k++) {
    free(name);
    name = str_printf("%s_%d", base, k);
  }
  return name;
}

/* ---------------------------------------------------------------------------
 * The loops of the new model
 * ------------------------------------------------------------------------- */

/* Each original loop with every point replaced by its own sector's corner. */
aq_status rw_build_domain_loops(wctx *c) {
  const aq_model *m = c->in;
  ibuf *lb = &c->lb;
  c->loop_of_dom = malloc(((size_t)m->nloops + 1) * 2 * sizeof *c->loop_of_dom);
  if (!c->loop_of_dom) return rw_nomem(c);
  for (int32_t l = 0; l < m->nloops; l++) {
    int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0, from = ib_open(lb), ldm = 0;
    while (ldm + 1 < m->ndomains && m->domain_loop_start[ldm + 1] <= l) ldm++;
    for (int32_t k = 0; k < n; k++) {
      int32_t J = m->loop_pts[s0 + k];
      if (c->aff[J] < 0) { ib_push(lb, J); continue; }
      apt *a = &c->pts[c->aff[J]];
      int32_t A = m->loop_pts[s0 + (k + n - 1) % n], B = m->loop_pts[s0 + (k + 1) % n];
      int32_t ib = rw_edge_ix(a, B);
      if (ib < 0 || a->nbr[(ib + 1) % a->k] != A)
        return aq_diag_set(c->d, AQ_ERR_INTERNAL, m->path, m->loop_line[l], "river width: sector not found");
      push_sector(lb, &a->sec[ib], 1);
    }
    if (lb->oom) return rw_nomem(c);
    ib_close(lb, from);
    c->loop_of_dom[2 * l] = from;
    c->loop_of_dom[2 * l + 1] = lb->n;
    if (lb->n - from < 3)
      return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->loop_line[l],
                         "the river banks leave this loop of domain '%s' with fewer than 3 points",
                         m->domain_name[ldm]);
  }
  return AQ_OK;
}

/* Record the loop lb[from..] as new domain number c->nnd. */
static aq_status add_new_domain(wctx *c, char *base, int32_t material, int32_t owner, int32_t from) {
  if (!base) return rw_nomem(c);
  newdom *nd = &c->nds[c->nnd];
  nd->name = unique_name(c->in, c->ndnames, c->nnd, base);
  free(base);
  if (!nd->name) return rw_nomem(c);
  c->ndnames[c->nnd] = nd->name;
  nd->material = material;
  nd->line = c->in->river_line[owner];
  nd->owner = owner;
  nd->lstart = from;
  nd->lend = c->lb.n;
  c->nnd++;
  return AQ_OK;
}

/* Twice the signed area of the loop lb[from..]. */
static double loop_area2(const wctx *c, int32_t from) {
  const ibuf *lb = &c->lb;
  double area2 = 0;
  for (int32_t z = from; z < lb->n; z++) {
    int32_t p0 = lb->v[z], p1 = lb->v[z + 1 < lb->n ? z + 1 : from];
    area2 += c->txy[2 * p0] * c->txy[2 * p1 + 1] - c->txy[2 * p1] * c->txy[2 * p0 + 1];
  }
  return area2;
}

/* The junction polygon at a (its corners in CCW order) when it has at
 * least three points; a junction domain too with fill-rivers. */
static aq_status build_junction(wctx *c, const apt *a) {
  const aq_model *m = c->in;
  aq_river_map *mp = c->mp;
  ibuf *lb = &c->lb;
  int32_t from = ib_open(lb);
  push_all(lb, a, 0);
  if (lb->oom) return rw_nomem(c);
  ib_close(lb, from);
  int32_t npoly = lb->n - from, owner = -1;
  for (int32_t q = 0; q < a->k && owner < 0; q++) owner = a->reach[q];
  if (npoly >= 3 && !(loop_area2(c, from) > 0))
    return aq_diag_set(c->d, AQ_ERR_GEOMETRY, m->path, m->river_line[owner],
                       "river '%s': no room for a junction polygon at point %d (the banks of "
                       "the reaches meeting there overlap: use smaller widths, and a width on "
                       "every reach meeting there)",
                       m->river_name[owner], (int)m->point_id[a->p]);
  if (npoly >= 3) {
    int32_t jx = mp->njunctions++;
    mp->junction_point[jx] = a->p;
    mp->junction_domain[jx] = -1;
    if (m->fill_rivers) {
      mp->junction_domain[jx] = m->ndomains + c->nnd;
      return add_new_domain(c, str_printf("junction_%d", (int)m->point_id[a->p]),
                            AQ_RIVER_JUNCTION_MATERIAL + jx, owner, from);
    }
  }
  lb->n = from; /* not kept */
  return AQ_OK;
}

aq_status rw_build_junctions(wctx *c) {
  const aq_model *m = c->in;
  size_t cap = (size_t)m->river_start[m->nrivers] + (size_t)c->npts + 1;
  c->nds = calloc(cap, sizeof *c->nds);
  c->ndnames = calloc(cap, sizeof *c->ndnames);
  c->mp->junction_domain = malloc(((size_t)c->npts + 1) * sizeof(int32_t));
  c->mp->junction_point = malloc(((size_t)c->npts + 1) * sizeof(int32_t));
  if (!c->nds || !c->ndnames || !c->mp->junction_domain || !c->mp->junction_point) return rw_nomem(c);
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < c->npts && !s; i++)
    if (c->pts[i].brk && c->pts[i].w >= 2) s = build_junction(c, &c->pts[i]);
  return s;
}

/* Cap of a strip at a, i its edge along the strip: across a junction from
 * one bank to the other, else round the river's end. */
static void push_cap(ibuf *lb, const apt *a, int32_t i) {
  if (a->w >= 2) {
    ib_push(lb, rw_sec_at(a, i)->pt[0]);
    const sector *sb = rw_sec_at(a, i - 1);
    ib_push(lb, sb->pt[sb->np - 1]);
  } else {
    push_all(lb, a, i);
  }
}

/* The outline of reach r's strip from centreline entry ka to kb: start
 * cap, right bank forward, end cap, left bank backward. */
static void push_strip(wctx *c, int32_t ka, int32_t kb) {
  const int32_t *rp = c->in->river_pts;
  ibuf *lb = &c->lb;
  const apt *a0 = rw_apt_of(c, rp[ka]);
  push_cap(lb, a0, rw_edge_ix(a0, rp[ka + 1]));
  for (int32_t k = ka + 1; k < kb; k++) {
    const apt *a = rw_apt_of(c, rp[k]);
    push_range(lb, a, rw_edge_ix(a, rp[k - 1]), rw_edge_ix(a, rp[k + 1]));
  }
  const apt *a1 = rw_apt_of(c, rp[kb]);
  push_cap(lb, a1, rw_edge_ix(a1, rp[kb - 1]));
  for (int32_t k = kb - 1; k > ka; k--) {
    const apt *a = rw_apt_of(c, rp[k]);
    push_range(lb, a, rw_edge_ix(a, rp[k + 1]), rw_edge_ix(a, rp[k - 1]));
  }
}

/* One strip domain per run of reach r between break points. */
static aq_status build_strips_of(wctx *c, int32_t r) {
  const aq_model *m = c->in;
  int32_t k0 = m->river_start[r], k1 = m->river_start[r + 1], piece = 0;
  for (int32_t ka = k0; ka + 1 < k1; piece++) {
    int32_t kb = ka + 1;
    while (kb < k1 - 1 && !rw_apt_of(c, m->river_pts[kb])->brk) kb++;
    int32_t from = ib_open(&c->lb);
    push_strip(c, ka, kb);
    if (c->lb.oom) return rw_nomem(c);
    ib_close(&c->lb, from);
    char *base = piece == 0 && kb == k1 - 1 ? str_printf("river_%s", m->river_name[r])
                                            : str_printf("river_%s_%d", m->river_name[r], (int)piece + 1);
    if (piece == 0) c->mp->strip_domain[r] = m->ndomains + c->nnd;
    aq_status s = add_new_domain(c, base, AQ_RIVER_STRIP_MATERIAL + r, r, from);
    if (s) return s;
    ka = kb;
  }
  return AQ_OK;
}

aq_status rw_build_strips(wctx *c) {
  aq_status s = AQ_OK;
  for (int32_t r = 0; r < c->in->nrivers && c->in->fill_rivers && !s; r++)
    if (c->in->river_width[r] > 0) s = build_strips_of(c, r);
  return s;
}

