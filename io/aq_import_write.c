/* aq_import_write.c -- the model text of an import (aq_import.h): the kept
 * vertices of every border, curves between corners (where they stay
 * within the tolerance of the data), domains, rivers,
 * boundaries, wells, the --layers lines.  The text is read back with
 * aq_model_parse before the file is written; a geometric refusal tightens
 * the simplification of the borders it names and the text is made again. */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_atomic.h"
#include "aq_boundary.h"
#include "aq_bspline.h"
#include "aq_import_grid.h"
#include "aq_import_internal.h"
#include "aq_import_raster.h"
#include "aq_import_simplify.h"
#include "aq_model.h"

enum { L_OTHER = 0, L_POINT, L_CURVE, L_LOOP };

typedef struct text {
  char *s;
  size_t n, cap;
  int line;               /* lines written                         */
  int nl_cap;
  uint8_t *kind;          /* [line] L_*                            */
  int32_t *ref;           /* [line] vertex, chain or ring          */
  int32_t *ref2;          /* [line] a curve: its last chain slot (its first: ref) */
  int nomem;
} text;

#if defined(__GNUC__)
__attribute__((format(printf, 4, 5)))
#endif
static void put(text *t, int kind, int32_t ref, const char *fmt, ...) {
  if (t->nomem) return;
  for (;;) {
    va_list ap;
    va_start(ap, fmt);
    /* (no buffer yet: measure into NULL, not NULL + 0) */
    int k = vsnprintf(t->s ? t->s + t->n : NULL, t->cap - t->n, fmt, ap);
    va_end(ap);
    if (k >= 0 && (size_t)k < t->cap - t->n) {
      t->n += (size_t)k;
      break;
    }
    size_t nc = 2 * t->cap + (size_t)(k > 0 ? k : 0) + 4096;
    char *ns = realloc(t->s, nc);
    if (!ns) {
      t->nomem = 1;
      return;
    }
    t->s = ns;
    t->cap = nc;
  }
  if (t->n && t->s[t->n - 1] != '\n') return; /* a statement is written in pieces */
  if (t->line + 1 >= t->nl_cap) {
    t->nl_cap = 2 * t->nl_cap + 1024;
    uint8_t *nk = realloc(t->kind, (size_t)t->nl_cap);
    int32_t *nr = nk ? realloc(t->ref, (size_t)t->nl_cap * sizeof *nr) : NULL;
    if (nk) t->kind = nk;
    if (nr) t->ref = nr;
    int32_t *nr2 = nr ? realloc(t->ref2, (size_t)t->nl_cap * sizeof *nr2) : NULL;
    if (!nr2) {
      t->nomem = 1;
      return;
    }
    t->ref2 = nr2;
  }
  t->line++;
  t->kind[t->line] = (uint8_t)kind;
  t->ref[t->line] = ref;
  t->ref2[t->line] = ref;
}

/* ---- simplification ---------------------------------------------------- */

/* The tolerance at slot i of chain c: the chain's, halved each time the
 * reader refused the model near that slot; < 0 (keep the vertex) past
 * AQ_IMPORT_MAX_TIGHTEN halvings or with --keep-vertices. */
static double slot_tol(const aq_import_state *st, int32_t c, int32_t i) {
  if (st->chain_tol[c] < 0 || st->slot_tight[i] > AQ_IMPORT_MAX_TIGHTEN) return -1;
  return ldexp(st->chain_tol[c], -(int)st->slot_tight[i]);
}

static aq_status simplify_all(aq_import_state *st) {
  aq_topo *t = &st->topo;
  uint8_t *keep = malloc((size_t)t->chain_start[t->nchains] + 1);
  double *tol = malloc(((size_t)t->chain_start[t->nchains] + 1) * sizeof *tol);
  if (!keep || !tol) {
    free(keep);
    free(tol);
    return AQ_ERR_NOMEM;
  }
  for (int32_t v = 0; v < t->nv; v++)
    t->vflag[v] = (uint8_t)((t->vflag[v] & AQ_TOPO_CHAR) | ((t->vflag[v] & AQ_TOPO_CHAR) ? AQ_TOPO_KEEP : 0));
  aq_status s = AQ_OK;
  for (int32_t c = 0; c < t->nchains && !s; c++) {
    int32_t k0 = t->chain_start[c], n = t->chain_start[c + 1] - k0;
    const int32_t *idx = &t->chain_v[k0];
    for (int32_t i = 0; i < n; i++) tol[i] = slot_tol(st, c, k0 + i);
    s = aq_simplify_dp_local(t->vxy, idx, n, tol, keep);
    for (int32_t i = 0; i < n; i++)
      if (keep[i]) t->vflag[idx[i]] |= AQ_TOPO_KEEP;
  }
  free(keep);
  free(tol);
  return s;
}

/* Two chains between the same two vertices, both straight once simplified,
 * would be one edge twice: each keeps its middle vertex. */
static int32_t kept_inside(const aq_topo *t, int32_t c) {
  int32_t kept = 0;
  for (int32_t i = t->chain_start[c] + 1; i < t->chain_start[c + 1] - 1; i++)
    kept += (t->vflag[t->chain_v[i]] & AQ_TOPO_KEEP) != 0;
  return kept;
}

static void split_twins(aq_import_state *st) {
  aq_topo *t = &st->topo;
  for (int32_t c = 0; c < t->nchains; c++) {
    int32_t a = t->chain_start[c], b = t->chain_start[c + 1] - 1;
    if (b - a < 2 || kept_inside(t, c)) continue;
    for (int32_t e = 0; e < t->nchains; e++) {
      if (e == c || kept_inside(t, e)) continue;
      int32_t p = t->chain_v[t->chain_start[e]], q = t->chain_v[t->chain_start[e + 1] - 1];
      int32_t u = t->chain_v[a], w = t->chain_v[b];
      if ((p == u && q == w) || (p == w && q == u)) {
        t->vflag[t->chain_v[(a + b) / 2]] |= AQ_TOPO_KEEP;
        break;
      }
    }
  }
}

/* ---- the text ------------------------------------------------------------ */

static void put_ids(text *x, const int32_t *pid, const int32_t *v, int32_t n, const aq_topo *t) {
  for (int32_t i = 0; i < n; i++)
    if (t->vflag[v[i]] & AQ_TOPO_KEEP) put(x, L_OTHER, 0, " %d", (int)pid[v[i]]);
}

/* Twice the signed area of ring r. */
static double ring_area2(const aq_topo *t, int32_t r) {
  double a = 0;
  int32_t k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
  for (int32_t k = k0; k < k1; k++) {
    const double *p = &t->vxy[2 * t->ring_v[k]], *q = &t->vxy[2 * t->ring_v[k + 1 < k1 ? k + 1 : k0]];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

/* 1 if chain c lies on the outline and runs against its domain's loop as
 * the reader orients it (domain on the left).  Why it matters: the 2D
 * boundary stage, as it is, grades such an outline curve far below its
 * spacing (a curve `3 2 1` on a loop `1 2 3 ...` took 5,000 boundary nodes
 * instead of 40), so outline curves are written along their loop. */
static int against_loop(const aq_topo *t, int32_t c) {
  int32_t a = t->chain_v[t->chain_start[c]], b = t->chain_v[t->chain_start[c] + 1], e = -1;
  for (int32_t k = t->ve_start[a]; k < t->ve_start[a + 1]; k++) {
    int32_t f = t->ve_e[k];
    if (t->e_v[2 * f] == b || t->e_v[2 * f + 1] == b) e = f;
  }
  if (e < 0 || t->e_use[e] != 1) return 0;
  int32_t r = t->e_ring[2 * e], k0 = t->ring_start[r], k1 = t->ring_start[r + 1];
  int forward = 0;
  for (int32_t k = k0; k < k1; k++)
    if (t->ring_v[k] == a && t->ring_v[k + 1 < k1 ? k + 1 : k0] == b) forward = 1;
  int outer = r == t->part_ring_start[t->ring_part[r]];
  int ccw = ring_area2(t, r) > 0;
  return forward != (outer == ccw); /* the loop runs the ring reversed when its sense is wrong */
}

/* Does the spline through the kept vertices k[a..b] stay within tol of the
 * data (the chain's own vertices between them, at positions ki[])?  The
 * chords do by Douglas-Peucker; a spline may swing wider between distant
 * kept points, and then the run is written straight. */
static int curve_fits(const aq_topo *t, const int32_t *k, const int32_t *ki, int32_t a, int32_t b,
                      double tol, int *nomem) {
  int32_t n = b - a + 1;
  double *xy = malloc(2 * (size_t)n * sizeof *xy);
  aq_bspline *sp = NULL;
  if (!xy) return !(*nomem = 1);
  for (int32_t j = 0; j < n; j++) {
    xy[2 * j] = t->vxy[2 * k[a + j]];
    xy[2 * j + 1] = t->vxy[2 * k[a + j] + 1];
  }
  int fits = aq_bspline_create(xy, n, 0, &sp) == AQ_OK;
  for (int32_t j = 0; fits && j + 1 < n; j++) {
    int32_t i0 = ki[a + j] < ki[a + j + 1] ? ki[a + j] : ki[a + j + 1];
    int32_t i1 = ki[a + j] < ki[a + j + 1] ? ki[a + j + 1] : ki[a + j];
    double u0 = aq_bspline_param(sp, j), u1 = aq_bspline_param(sp, j + 1);
    for (int q = 1; q < AQ_IMPORT_CURVE_SAMPLES && fits; q++) {
      double p[2], best = INFINITY;
      aq_bspline_eval(sp, u0 + (u1 - u0) * q / AQ_IMPORT_CURVE_SAMPLES, p);
      for (int32_t i = i0; i < i1; i++)
        best = fmin(best, aq_grid_seg_dist(p, &t->vxy[2 * t->chain_v[i]], &t->vxy[2 * t->chain_v[i + 1]], NULL));
      fits = best <= tol;
    }
  }
  aq_bspline_destroy(sp);
  free(xy);
  return fits;
}

/* The curves of chain c: runs of kept vertices between corners. */
static void put_curves(text *x, const aq_import_state *st, const int32_t *pid, int32_t c, int32_t *ncurves) {
  const aq_topo *t = &st->topo;
  if (st->o->keep_vertices || st->chain_tol[c] < 0) return;
  size_t len = (size_t)(t->chain_start[c + 1] - t->chain_start[c]);
  int32_t n = 0, *k = malloc(len * sizeof *k), *ki = malloc(len * sizeof *ki);
  if (!k || !ki) {
    free(k);
    free(ki);
    x->nomem = 1;
    return;
  }
  for (int32_t i = t->chain_start[c]; i < t->chain_start[c + 1]; i++)
    if (t->vflag[t->chain_v[i]] & AQ_TOPO_KEEP) {
      ki[n] = i;
      k[n++] = t->chain_v[i];
    }
  if (against_loop(t, c))
    for (int32_t i = 0; i < n / 2; i++) {
      int32_t tmp = k[i], tmpi = ki[i];
      k[i] = k[n - 1 - i];
      ki[i] = ki[n - 1 - i];
      k[n - 1 - i] = tmp;
      ki[n - 1 - i] = tmpi;
    }
  /* a closed chain with no corner is one periodic curve, unless its start
   * is a corner itself: then two curves meeting there and halfway */
  int closed = k[0] == k[n - 1] && n >= 4;
  int sharp0 = closed && aq_simplify_turn(&t->vxy[2 * k[n - 2]], &t->vxy[2 * k[0]],
                                          &t->vxy[2 * k[1]]) > AQ_IMPORT_CORNER_DEG;
  int32_t run0 = 0, nruns = 0;
  for (int32_t i = 1; i < n; i++) {
    int corner = i == n - 1 || aq_simplify_turn(&t->vxy[2 * k[i - 1]], &t->vxy[2 * k[i]],
                                                 &t->vxy[2 * k[i + 1]]) > AQ_IMPORT_CORNER_DEG;
    if (closed && sharp0 && nruns == 0 && i == n / 2) corner = 1;
    if (!corner) continue;
    nruns++;
    int32_t a = run0, b = i;
    /* the run's tolerance: the least of its slots (< 0: every vertex kept there, straight) */
    int32_t lo = ki[a] < ki[b] ? ki[a] : ki[b], hi = ki[a] < ki[b] ? ki[b] : ki[a];
    double tol = INFINITY;
    for (int32_t j = lo; j <= hi && tol >= 0; j++) tol = fmin(tol, slot_tol(st, c, j));
    if (b - a >= 2 && tol >= 0 && curve_fits(t, k, ki, a, b, tol, &x->nomem)) {
      put(x, L_CURVE, lo, "curve");
      for (int32_t j = a; j <= b; j++) put(x, L_OTHER, 0, " %d", (int)pid[k[j]]);
      put(x, L_CURVE, lo, "\n");
      if (!x->nomem) x->ref2[x->line] = hi;
      (*ncurves)++;
    }
    run0 = i;
  }
  free(k);
  free(ki);
}

/* The --layers file, read once, its raster surfaces in the model's CRS
 * (aq_import_raster.h): st->layers_text. */
static aq_status load_layers(aq_import_state *st, aq_diag *d) {
  const char *path = st->o->layers_file;
  FILE *f = fopen(path, "rb");
  if (!f) return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot open the --layers file");
  text x = {0};
  put(&x, L_OTHER, 0, "# surfaces and layers from %s\n", path);
  char line[4096];
  aq_status s = AQ_OK;
  while (!s && fgets(line, sizeof line, f)) {
    char *nl = NULL;
    s = aq_import_raster_line(line, st->o->out, st->data.crs, &nl, &st->data.log, &st->data.nlog, d);
    if (!s) put(&x, L_OTHER, 0, "%s%s", nl ? nl : line, strchr(nl ? nl : line, '\n') ? "" : "\n");
    free(nl);
  }
  if (!s && ferror(f)) s = aq_diag_set(d, AQ_ERR_IO, path, 0, "error reading the --layers file");
  fclose(f);
  free(x.kind);
  free(x.ref);
  free(x.ref2);
  if (!s && x.nomem) s = AQ_ERR_NOMEM;
  if (s) free(x.s);
  else st->layers_text = x.s;
  return s;
}

static aq_status make_text(aq_import_state *st, text *x, aq_import_result *r, aq_diag *d) {
  const aq_topo *t = &st->topo;
  const aq_import_data *g = &st->data;
  int32_t *pid = calloc((size_t)t->nv + 1, sizeof *pid), np = 0;
  if (!pid) return AQ_ERR_NOMEM;
  put(x, L_OTHER, 0, "aqmesh 1\n");
  put(x, L_OTHER, 0, "# written by aqmesh import from %s: %d zone features (%d polygon parts), "
      "%d vertices\n", st->o->zones, (int)g->features, (int)r->zone_parts, (int)r->vertices_read);
  if (g->crs) put(x, L_OTHER, 0, g->crs[0] == 'E' && !strchr(g->crs, '[') ? "crs %s\n" : "crs \"%s\"\n", g->crs);
  for (int32_t v = 0; v < t->nv; v++)
    if (t->vflag[v] & AQ_TOPO_KEEP) {
      pid[v] = ++np;
      put(x, L_POINT, v, "point %d %.17g %.17g %.6g\n", (int)np, t->vxy[2 * v], t->vxy[2 * v + 1], t->vsp[v]);
    }
  for (int32_t w = 0; w < g->nwells; w++)
    put(x, L_OTHER, 0, "point %d %.17g %.17g %.6g\n", (int)(np + 1 + w), g->well_xy[2 * w],
        g->well_xy[2 * w + 1], st->well_sp[w]);
  r->points_written = np + g->nwells;
  r->curves = 0;
  for (int32_t c = 0; c < t->nchains; c++) put_curves(x, st, pid, c, &r->curves);
  for (int32_t p = 0; p < t->nparts; p++) {
    put(x, L_OTHER, 0, "domain %s material %d\n", st->part_name[p], (int)g->part_material[p]);
    for (int32_t ring = t->part_ring_start[p]; ring < t->part_ring_start[p + 1]; ring++) {
      put(x, L_LOOP, ring, "loop");
      put_ids(x, pid, &t->ring_v[t->ring_start[ring]], t->ring_start[ring + 1] - t->ring_start[ring], t);
      put(x, L_LOOP, ring, "\n");
    }
  }
  for (int32_t i = 0; i < st->nriv; i++) {
    const aq_import_chainref *c = &st->riv[i];
    if (c->value > 0) put(x, L_OTHER, 0, "river %s width %.6g", c->name, c->value);
    else put(x, L_OTHER, 0, "river %s", c->name);
    put_ids(x, pid, c->v, c->n, t);
    put(x, L_OTHER, 0, "\n");
  }
  for (int32_t i = 0; i < st->nbnd; i++) {
    put(x, L_OTHER, 0, "boundary %s head %.10g", st->bnd[i].name, st->bnd[i].value);
    put_ids(x, pid, st->bnd[i].v, st->bnd[i].n, t);
    put(x, L_OTHER, 0, "\n");
  }
  for (int32_t w = 0; w < g->nwells; w++) put(x, L_OTHER, 0, "well %d\n", (int)(np + 1 + w));
  free(pid);
  if (st->layers_text) put(x, L_OTHER, 0, "%s", st->layers_text);
  return x->nomem ? AQ_ERR_NOMEM : AQ_OK;
}

/* ---- tightening where the reader refuses the geometry --------------------- */

/* Halve the tolerance at chain slots lo..hi.  Out: the slots tightened. */
static int32_t tighten_slots(aq_import_state *st, int32_t lo, int32_t hi) {
  int32_t n = 0;
  for (int32_t i = lo; i <= hi; i++)
    if (st->slot_tight[i] <= AQ_IMPORT_MAX_TIGHTEN) {
      st->slot_tight[i]++;
      n++;
    }
  return n;
}

/* The pieces of chain c between consecutive kept vertices whose chord or
 * data pass within r of p: their slots halved (a piece that is one edge
 * has nothing to drop and is left). */
static int32_t tighten_near(aq_import_state *st, int32_t c, const double *p, double r) {
  const aq_topo *t = &st->topo;
  int32_t n = 0, a = t->chain_start[c];
  for (int32_t b = a + 1; b < t->chain_start[c + 1]; b++) {
    if (!(t->vflag[t->chain_v[b]] & AQ_TOPO_KEEP) && b + 1 < t->chain_start[c + 1]) continue;
    int near = aq_grid_seg_dist(p, &t->vxy[2 * t->chain_v[a]], &t->vxy[2 * t->chain_v[b]], NULL) <= r;
    for (int32_t i = a + 1; i < b && !near; i++)
      near = hypot(t->vxy[2 * t->chain_v[i]] - p[0], t->vxy[2 * t->chain_v[i] + 1] - p[1]) <= r;
    if (near && b - a >= 2) n += tighten_slots(st, a + 1, b - 1);
    a = b;
  }
  return n;
}

/* Tighten where the refused line points: a curve, the slots under it; a
 * point, the pieces of borders near it; a loop, the chains of its ring;
 * anything else, every chain.  Out: the slots tightened (0: nothing left
 * to tighten). */
static int32_t tighten(aq_import_state *st, const text *x, int line) {
  const aq_topo *t = &st->topo;
  int kind = line > 0 && line <= x->line ? x->kind[line] : L_OTHER;
  int32_t ref = line > 0 && line <= x->line ? x->ref[line] : -1, n = 0;
  if (kind == L_CURVE) return tighten_slots(st, ref, x->ref2[line]);
  for (int32_t c = 0; c < t->nchains; c++) {
    if (kind == L_POINT) {
      n += tighten_near(st, c, &t->vxy[2 * ref], AQ_IMPORT_TIGHTEN_REACH * t->vsp[ref]);
      continue;
    }
    int hit = kind == L_OTHER;
    for (int32_t i = t->chain_start[c]; i < t->chain_start[c + 1] && !hit; i++) {
      int32_t v = t->chain_v[i];
      for (int32_t k = t->ring_start[ref]; k < t->ring_start[ref + 1] && !hit; k++)
        hit = t->ring_v[k] == v && !(t->vflag[v] & AQ_TOPO_CHAR);
    }
    if (hit) n += tighten_slots(st, t->chain_start[c], t->chain_start[c + 1] - 1);
  }
  return n;
}

static aq_status init_tol(aq_import_state *st) {
  const aq_topo *t = &st->topo;
  st->chain_tol = malloc(((size_t)t->nchains + 1) * sizeof *st->chain_tol);
  st->slot_tight = calloc((size_t)t->chain_start[t->nchains] + 1, sizeof *st->slot_tight);
  if (!st->chain_tol || !st->slot_tight) return AQ_ERR_NOMEM;
  for (int32_t c = 0; c < t->nchains; c++) {
    double sp = INFINITY;
    for (int32_t i = t->chain_start[c]; i < t->chain_start[c + 1]; i++)
      sp = fmin(sp, t->vsp[t->chain_v[i]]);
    st->chain_tol[c] = st->o->keep_vertices ? -1
                       : st->o->simplify > 0 ? st->o->simplify : AQ_IMPORT_DP_FRACTION * sp;
  }
  return AQ_OK;
}

static aq_status write_file(const char *path, const text *x, aq_diag *d) {
  aq_atomic a;
  aq_status s = aq_atomic_open(&a, path, d);
  if (s) return s;
  fwrite(x->s, 1, x->n, a.f);
  return aq_atomic_commit(&a, d);
}

aq_status aq_import_write_(aq_import_state *st, aq_import_result *r, aq_diag *d) {
  aq_status s = init_tol(st);
  if (!s && st->o->layers_file) s = load_layers(st, d);
  for (int round = 0; !s; round++) {
    text x = {0};
    s = simplify_all(st);
    if (!s) split_twins(st);
    int32_t refined = 0;
    if (!s) s = aq_import_clear_(st, &refined);
    r->refined = refined; /* of the round that was written */
    if (!s) s = make_text(st, &x, r, d);
    aq_model *m = NULL;
    aq_diag rd;
    aq_diag_clear(&rd);
    if (!s) s = aq_model_parse(x.s, st->o->out, &m, &rd);
    if (!s) { /* the discretisation's own check: curves that bulge over another edge */
      aq_boundary *b = NULL;
      s = aq_boundary_build(m, NULL, &b, &rd);
      aq_boundary_destroy(b);
      if (s) {
        aq_model_destroy(m);
        m = NULL;
      }
    }
    if (!s) {
      r->domains = m->ndomains;
      r->rivers = m->nrivers;
      r->wells = m->nwells;
      r->boundaries = m->nboundaries;
      aq_model_destroy(m);
      s = write_file(st->o->out, &x, d);
    } else if (s == AQ_ERR_GEOMETRY && round < 8 * AQ_IMPORT_MAX_TIGHTEN &&
               tighten(st, &x, rd.line) > 0) {
      r->tightened++;
      s = AQ_OK;
      free(x.s);
      free(x.kind);
      free(x.ref);
      free(x.ref2);
      continue;
    } else if (s != AQ_ERR_NOMEM && rd.status != AQ_OK) {
      char l[200] = "";
      const char *p = x.s;
      for (int i = 1; i < rd.line && p; i++) p = (p = strchr(p, '\n')) ? p + 1 : NULL;
      if (p) snprintf(l, sizeof l, "%.*s", (int)(strcspn(p, "\n") < 150 ? strcspn(p, "\n") : 150), p);
      aq_diag_set(d, s, st->o->out, rd.line, "the model made from the GIS data is refused: %s "
                  "(line %d: %s)", rd.msg, rd.line, l);
    }
    free(x.s);
    free(x.kind);
    free(x.ref);
    free(x.ref2);
    break;
  }
  return s;
}
