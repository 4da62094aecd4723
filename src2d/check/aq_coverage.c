/* aq_coverage.c -- the coverage oracle (contract in aq_coverage.h): the
 * mesh side.  The mesh's bounding half-edges (no twin in the same domain)
 * are found in one bucket pass, then walked along the model's loops from
 * model point to model point; the areas come last.
 */
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_alloc.h"
#include "aq_coverage_internal.h"

typedef struct bedge { int32_t a, b, dom; int used; } bedge;

typedef struct cv_mesh {
  const aq_mesh2d *m;
  int32_t nb;        /* bounding half-edges                           */
  bedge *be;         /* [nb], grouped by start node                   */
  int32_t *bstart;   /* [nnodes+1] into be                            */
  int32_t *node_dom; /* [nnodes] domain of an element using the node, -1 */
  int32_t *pnode;    /* [npoints] mesh node at the model point, -1    */
} cv_mesh;

static int nv_of(const aq_mesh2d *m, int32_t e) { return m->conn[4 * e + 3] >= 0 ? 4 : 3; }

/* Half-edge key in the bucket of its smaller node lo: the other node,
 * the domain, and 1 when the half-edge runs towards lo.  Its twin in the
 * same domain has the same key but for the last bit. */
static uint64_t he_key(int32_t a, int32_t b, int32_t dom) {
  return a < b ? ((uint64_t)(uint32_t)b << 32) | ((uint64_t)(uint32_t)dom << 1)
               : ((uint64_t)(uint32_t)a << 32) | ((uint64_t)(uint32_t)dom << 1) | 1u;
}

/* Half-edges bucketed by their smaller node; a half-edge bounds its
 * domain when no half-edge of the same domain runs the other way. */
static int find_bounding(cv_mesh *c) {
  const aq_mesh2d *m = c->m;
  int32_t nn = m->nnodes, nh = 0;
  int32_t *start = aq_big_calloc((size_t)nn + 1, sizeof *start);
  if (!start) return 0;
  for (int32_t e = 0; e < m->nelems; e++) {
    const int32_t *v = m->conn + 4 * e;
    int nv = nv_of(m, e);
    for (int j = 0; j < nv; j++) {
      int32_t a = v[j], b = v[j + 1 < nv ? j + 1 : 0];
      start[(a < b ? a : b) + 1]++;
    }
    nh += nv;
  }
  for (int32_t i = 0; i < nn; i++) start[i + 1] += start[i];
  uint64_t *key = aq_big_alloc(((size_t)nh + 1) * sizeof *key);
  int32_t *fill = aq_big_alloc(((size_t)nn + 1) * sizeof *fill);
  int32_t *bcount = aq_big_calloc((size_t)nn + 1, sizeof *bcount);
  uint8_t *isb = aq_big_alloc((size_t)nh + 1);
  int ok = key && fill && bcount && isb;
  if (ok) {
    memcpy(fill, start, (size_t)nn * sizeof *fill);
    for (int32_t e = 0; e < m->nelems; e++) {
      const int32_t *v = m->conn + 4 * e;
      for (int j = 0, nv = nv_of(m, e); j < nv; j++) {
        int32_t a = v[j], b = v[j + 1 < nv ? j + 1 : 0];
        key[fill[a < b ? a : b]++] = he_key(a, b, m->elem_domain[e]);
      }
    }
    c->nb = 0;
    for (int32_t lo = 0; lo < nn; lo++)
      for (int32_t i = start[lo]; i < start[lo + 1]; i++) {
        uint64_t twin = key[i] ^ 1u;
        int32_t k = start[lo];
        while (k < start[lo + 1] && key[k] != twin) k++;
        isb[i] = k == start[lo + 1];
        if (isb[i]) {
          int32_t other = (int32_t)(key[i] >> 32);
          bcount[((key[i] & 1u) ? other : lo) + 1]++;
          c->nb++;
        }
      }
    c->be = aq_big_alloc(((size_t)c->nb + 1) * sizeof *c->be);
    ok = c->be != NULL;
  }
  if (ok) {
    for (int32_t i = 0; i < nn; i++) bcount[i + 1] += bcount[i];
    memcpy(fill, bcount, (size_t)nn * sizeof *fill);
    for (int32_t lo = 0; lo < nn; lo++)
      for (int32_t i = start[lo]; i < start[lo + 1]; i++) {
        if (!isb[i]) continue;
        int32_t other = (int32_t)(key[i] >> 32), dom = (int32_t)((uint32_t)key[i] >> 1);
        int32_t a = (key[i] & 1u) ? other : lo, b = (key[i] & 1u) ? lo : other;
        c->be[fill[a]++] = (bedge){a, b, dom, 0};
      }
    c->bstart = bcount;
    bcount = NULL;
  }
  free(start); free(key); free(fill); free(bcount); free(isb);
  return ok;
}

/* Mesh node at every model point (exact coordinates: model points are
 * fixed nodes); 0 with *dup set when two nodes share a model point. */
static int find_points(cv_mesh *c, const aq_model *md, int32_t *dup) {
  const aq_mesh2d *m = c->m;
  size_t cap = 16;
  while (cap < 2 * (size_t)md->npoints + 2) cap *= 2;
  int32_t *tab = malloc(cap * sizeof *tab);
  c->pnode = malloc(((size_t)md->npoints + 1) * sizeof *c->pnode);
  if (!tab || !c->pnode) { free(tab); return 0; }
  for (size_t i = 0; i < cap; i++) tab[i] = -1;
  for (int32_t p = 0; p < md->npoints; p++) c->pnode[p] = -1;
  for (int pass = 0; pass < 2; pass++) {
    int32_t n = pass ? m->nnodes : md->npoints;
    for (int32_t i = 0; i < n; i++) {
      const double *x = pass ? m->xy + 2 * i : md->point_xy + 2 * i;
      double xx = x[0] + 0.0, yy = x[1] + 0.0; /* -0 and +0 alike */
      uint64_t bx, by;
      memcpy(&bx, &xx, 8);
      memcpy(&by, &yy, 8);
      uint64_t h = (bx * 0x9E3779B97F4A7C15ull) ^ (by * 0xC2B2AE3D27D4EB4Full);
      /* whole-numbered coordinates have dozens of zero low mantissa bits,
       * so the products above do too: mix the high bits down, or every
       * point lands in one run of slots and the look-up is quadratic) */
      h ^= h >> 32;
      h *= 0xff51afd7ed558ccdULL;
      h ^= h >> 29;
      for (size_t s = (h >> 17) & (cap - 1);; s = (s + 1) & (cap - 1)) {
        int32_t p = tab[s];
        if (p < 0) {
          if (!pass) tab[s] = i;
          break;
        }
        if (md->point_xy[2 * p] != x[0] || md->point_xy[2 * p + 1] != x[1]) continue;
        if (pass) {
          if (c->pnode[p] >= 0) { *dup = p; free(tab); return 0; }
          c->pnode[p] = i;
        }
        break; /* pass 0: a coincident point (none in a valid model) */
      }
    }
  }
  free(tab);
  return 1;
}

/* Walk loop edge e of domain dom along the domain's bounding mesh edges,
 * from the node at e->p to the node at e->q, each step to the nearest
 * node further along e.  1 when q is reached; 0 with *stuck the node
 * where no unused mesh edge goes on along e. */
static int walk_edge(cv_mesh *c, const cv_model *g, const cv_edge *e, int32_t dom,
                     cv_sum *chord, int32_t *stuck) {
  const aq_mesh2d *m = c->m;
  int32_t cur = c->pnode[e->p], tgt = c->pnode[e->q];
  double t_cur = 0.0;
  for (int32_t guard = c->nb; cur != tgt; guard--) {
    int32_t pick = -1;
    double t_pick = INFINITY;
    for (int32_t i = c->bstart[cur]; i < c->bstart[cur + 1]; i++) {
      const bedge *x = &c->be[i];
      double t;
      if (x->used || x->dom != dom) continue;
      if (x->b == tgt) t = 1.0;
      else if (!cv_edge_locate(g, e, m->xy + 2 * x->b, &t) || !(t > t_cur) || !(t < 1.0)) continue;
      if (t < t_pick) { t_pick = t; pick = i; }
    }
    if (pick < 0 || guard == 0) { *stuck = cur; return 0; }
    bedge *x = &c->be[pick];
    x->used = 1;
    if (e->spl)
      cv_sum_add(chord, cv_piece_correction(g, e, cv_edge_param(e, t_cur), cv_edge_param(e, t_pick),
                                            m->xy + 2 * cur, m->xy + 2 * x->b));
    cur = x->b;
    t_cur = t_pick;
  }
  return 1;
}

/* Signed area of element e, taken about its first node. */
static double elem_area(const aq_mesh2d *m, int32_t e) {
  const int32_t *v = m->conn + 4 * e;
  const double *a = m->xy + 2 * v[0], *b = m->xy + 2 * v[1], *c = m->xy + 2 * v[2];
  if (v[3] < 0) return 0.5 * ((b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]));
  const double *q = m->xy + 2 * v[3];
  return 0.5 * ((c[0] - a[0]) * (q[1] - b[1]) - (c[1] - a[1]) * (q[0] - b[0]));
}

/* What went wrong first in one domain's walk. */
typedef struct walk_fault {
  int kind;          /* 0 none, 1 a loop point is no node, 2 stuck on an edge */
  int32_t p, q, loop;
  int32_t node;      /* where the walk stuck                         */
} walk_fault;

static void walk_domain(cv_mesh *c, const cv_model *g, int32_t dom, cv_sum *model_area,
                        cv_sum *chord, double *perimeter, walk_fault *f) {
  const aq_model *md = g->md;
  for (int32_t l = md->domain_loop_start[dom]; l < md->domain_loop_start[dom + 1]; l++) {
    int32_t s0 = md->loop_start[l], n = md->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      cv_edge e = cv_model_edge(g, md->loop_pts[s0 + k], md->loop_pts[s0 + (k + 1) % n]);
      cv_sum_add(model_area, cv_edge_green(g, &e));
      *perimeter += cv_edge_length(g, &e);
      if (f->kind) continue;
      int32_t missing = c->pnode[e.p] < 0 ? e.p : (c->pnode[e.q] < 0 ? e.q : -1);
      if (missing >= 0) {
        *f = (walk_fault){1, missing, -1, l, -1};
        continue;
      }
      int32_t stuck;
      if (!walk_edge(c, g, &e, dom, chord, &stuck)) *f = (walk_fault){2, e.p, e.q, l, stuck};
    }
  }
}

static aq_status domain_fault(const cv_mesh *c, const aq_model *md, int32_t dom,
                              const aq_coverage *cv, const walk_fault *f, aq_diag *d) {
  char where[400] = "";
  if (f->kind == 1)
    snprintf(where, sizeof where, "; its point %d (line %d) is not a node of the mesh",
             (int)md->point_id[f->p], (int)md->point_line[f->p]);
  else if (f->kind == 2)
    snprintf(where, sizeof where,
             "; the mesh does not follow its loop edge from point %d to point %d (loop at line %d) "
             "beyond (%.9g, %.9g)",
             (int)md->point_id[f->p], (int)md->point_id[f->q], (int)md->loop_line[f->loop],
             c->m->xy[2 * f->node], c->m->xy[2 * f->node + 1]);
  double got = cv->mesh_area[dom] + cv->chord_area[dom], want = cv->model_area[dom];
  return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->domain_line[dom],
                     "domain '%s': the mesh covers an area of %.9g where the model's domain has "
                     "%.9g (%.3g missing, relative error %.2e)%s",
                     md->domain_name[dom], got, want, want - got, cv->rel_error[dom], where);
}

void aq_coverage_free(aq_coverage *c) {
  if (!c) return;
  free(c->model_area);
  free(c->mesh_area);
  free(c->chord_area);
  free(c->rel_error);
  memset(c, 0, sizeof *c);
}

static void cv_mesh_free(cv_mesh *c) {
  free(c->be);
  free(c->bstart);
  free(c->node_dom);
  free(c->pnode);
}

/* Structure the walk relies on: indices in range (aq_mesh2d_check says
 * more, but this check must not read out of bounds whatever it is fed). */
static aq_status sane(const aq_mesh2d *m, const aq_model *md, aq_diag *d) {
  if (m->ndomains != md->ndomains)
    return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, 0, "the mesh has %d domains, the model %d",
                       (int)m->ndomains, (int)md->ndomains);
  for (int32_t e = 0; e < m->nelems; e++) {
    int nv = nv_of(m, e);
    int bad = m->elem_domain[e] < 0 || m->elem_domain[e] >= m->ndomains;
    for (int j = 0; j < nv; j++) bad |= m->conn[4 * e + j] < 0 || m->conn[4 * e + j] >= m->nnodes;
    if (bad) return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, 0, "mesh element %d is malformed", (int)e);
  }
  return AQ_OK;
}

static aq_status wells_check(const cv_mesh *c, const aq_model *md, aq_diag *d) {
  for (int32_t w = 0; w < md->nwells; w++) {
    int32_t p = md->well_pt[w], n = c->pnode[p];
    if (n < 0 || c->node_dom[n] != md->well_domain[w])
      return aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->well_line[w],
                         "well at point %d is not a node of %s '%s'", (int)md->point_id[p],
                         n < 0 ? "the mesh of domain" : "the mesh inside domain",
                         md->domain_name[md->well_domain[w]]);
  }
  return AQ_OK;
}

aq_status aq_coverage_check(const aq_mesh2d *m, const aq_model *md, aq_coverage *out,
                            aq_diag *d) {
  aq_coverage local, *cv = out ? out : &local;
  memset(cv, 0, sizeof *cv);
  aq_status s = sane(m, md, d);
  if (s) return s;
  int32_t nd = md->ndomains, dup = -1;
  cv_model g;
  cv_mesh c;
  memset(&g, 0, sizeof g);
  memset(&c, 0, sizeof c);
  c.m = m;
  walk_fault *fault = calloc((size_t)nd + 1, sizeof *fault);
  double *perim = calloc((size_t)nd + 1, sizeof *perim);
  cv->ndomains = nd;
  cv->model_area = calloc((size_t)nd + 1, sizeof(double));
  cv->mesh_area = calloc((size_t)nd + 1, sizeof(double));
  cv->chord_area = calloc((size_t)nd + 1, sizeof(double));
  cv->rel_error = calloc((size_t)nd + 1, sizeof(double));
  c.node_dom = aq_big_alloc(((size_t)m->nnodes + 1) * sizeof *c.node_dom);
  if (!fault || !perim || !cv->model_area || !cv->mesh_area || !cv->chord_area ||
      !cv->rel_error || !c.node_dom || !cv_model_init(&g, md) || !find_bounding(&c) ||
      !find_points(&c, md, &dup)) {
    s = dup >= 0 ? aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->point_line[dup],
                               "two mesh nodes lie at point %d", (int)md->point_id[dup])
                 : aq_diag_set(d, AQ_ERR_NOMEM, md->path, 0, "out of memory checking coverage");
    goto done;
  }
  for (int32_t i = 0; i < m->nnodes; i++) c.node_dom[i] = -1;
  cv_sum *area = calloc((size_t)nd + 1, sizeof *area);
  if (!area) { s = aq_diag_set(d, AQ_ERR_NOMEM, md->path, 0, "out of memory"); goto done; }
  for (int32_t e = 0; e < m->nelems; e++) {
    cv_sum_add(&area[m->elem_domain[e]], elem_area(m, e));
    for (int j = 0, nv = nv_of(m, e); j < nv; j++) c.node_dom[m->conn[4 * e + j]] = m->elem_domain[e];
  }
  for (int32_t dom = 0; dom < nd; dom++) cv->mesh_area[dom] = cv_sum_get(&area[dom]);
  free(area);

  /* walk every loop edge; model areas along */
  double eps_pos = 16.0 * DBL_EPSILON * (g.rmax + g.diag);
  cv_sum um = {0, 0}, ut = {0, 0};
  double uperim = 0;
  for (int32_t dom = 0; dom < nd; dom++) {
    cv_sum ma = {0, 0}, ch = {0, 0};
    walk_domain(&c, &g, dom, &ma, &ch, &perim[dom], &fault[dom]);
    cv->model_area[dom] = cv_sum_get(&ma);
    cv->chord_area[dom] = cv_sum_get(&ch);
    double got = cv->mesh_area[dom] + cv->chord_area[dom], want = cv->model_area[dom];
    cv->rel_error[dom] = fabs(got - want) / fabs(want);
    if (cv->rel_error[dom] > cv->max_rel_error) cv->max_rel_error = cv->rel_error[dom];
    cv_sum_add(&um, got);
    double tol = AQ_COVERAGE_AREA_REL * fabs(want) + eps_pos * perim[dom];
    if (!s && (fault[dom].kind || !(fabs(got - want) <= tol)))
      s = domain_fault(&c, md, dom, cv, &fault[dom], d);
  }
  for (int32_t l = 0; l < md->nloops; l++) {
    int32_t s0 = md->loop_start[l], n = md->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      cv_edge e = cv_model_edge(&g, md->loop_pts[s0 + k], md->loop_pts[s0 + (k + 1) % n]);
      if (!e.outer) continue;
      cv_sum_add(&ut, cv_edge_green(&g, &e));
      uperim += cv_edge_length(&g, &e);
    }
  }
  cv->union_model = cv_sum_get(&ut);
  cv->union_mesh = cv_sum_get(&um);
  for (int32_t i = 0; i < c.nb; i++) cv->nbound_edges += c.be[i].used;
  if (s) goto done;
  for (int32_t i = 0; i < c.nb && !s; i++) {
    const bedge *x = &c.be[i];
    if (x->used) continue;
    s = aq_diag_set(d, AQ_ERR_INTERNAL, md->path, md->domain_line[x->dom],
                    "domain '%s': the mesh edge (%.9g, %.9g)-(%.9g, %.9g) bounds the domain's mesh "
                    "but lies on none of its loop edges",
                    md->domain_name[x->dom], m->xy[2 * x->a], m->xy[2 * x->a + 1], m->xy[2 * x->b],
                    m->xy[2 * x->b + 1]);
  }
  if (!s && !(fabs(cv->union_mesh - cv->union_model) <=
              AQ_COVERAGE_AREA_REL * fabs(cv->union_model) + eps_pos * uperim))
    s = aq_diag_set(d, AQ_ERR_INTERNAL, md->path, 0,
                    "the domains' meshes together cover %.12g, the model's outline encloses %.12g: "
                    "the domains overlap or leave a gap",
                    cv->union_mesh, cv->union_model);
  if (!s) s = wells_check(&c, md, d);
done:
  free(fault);
  free(perim);
  cv_model_free(&g);
  cv_mesh_free(&c);
  if (!out) aq_coverage_free(&local);
  return s;
}

double aq_model_domain_area(const aq_model *md, int32_t dom) {
  cv_model g;
  memset(&g, 0, sizeof g);
  if (!cv_model_init(&g, md)) { cv_model_free(&g); return -1.0; }
  cv_sum a = {0, 0};
  for (int32_t l = md->domain_loop_start[dom]; l < md->domain_loop_start[dom + 1]; l++) {
    int32_t s0 = md->loop_start[l], n = md->loop_start[l + 1] - s0;
    for (int32_t k = 0; k < n; k++) {
      cv_edge e = cv_model_edge(&g, md->loop_pts[s0 + k], md->loop_pts[s0 + (k + 1) % n]);
      cv_sum_add(&a, cv_edge_green(&g, &e));
    }
  }
  cv_model_free(&g);
  return cv_sum_get(&a);
}
