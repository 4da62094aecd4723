/* aq_tri_domains.c -- the triangle stage domain by domain, on threads,
 * merged into one mesh (see aq_tri_domains.h). */
#include "aq_tri_domains.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_par.h"
#include "aq_subdomain_internal.h"

/* One domain's work and result; each thread writes only its domains'. */
typedef struct dom_slot {
  aq_subdomain sub;
  aq_mesh2d *mesh; /* the domain's triangles, in the sub-boundary's numbers */
  int32_t first_own, e0; /* where its interior nodes and its triangles go
                            in the merged mesh                          */
  aq_status st;
  aq_diag diag;
} dom_slot;

typedef struct dom_pool {
  const aq_boundary *g;
  const aq_tri_opts *o;
  dom_slot *slots;
  aq_mesh2d *m; /* the merged mesh, once the domains are meshed */
} dom_pool;

/* aq_par_fn: domain dom into its own slot. */
static void mesh_domain(void *arg, int32_t dom, int worker) {
  (void)worker;
  dom_pool *p = arg;
  dom_slot *s = &p->slots[dom];
  aq_diag_clear(&s->diag);
  s->st = aq_subdomain_build(p->g, dom, &s->sub);
  if (!s->st) s->st = aq_tri_mesh(&s->sub.b, p->o, &s->mesh, &s->diag);
}

/* Work of each domain before it is meshed: its area (the loops' signed
 * areas, holes negative) over the mean squared spacing on its loops, about
 * its number of triangles. */
static void estimate_work(const aq_boundary *g, double *work) {
  for (int32_t dom = 0; dom < g->ndomains; dom++) {
    double area = 0.0, h2 = 0.0;
    int32_t n = 0;
    for (int32_t l = g->domain_loop_start[dom]; l < g->domain_loop_start[dom + 1]; l++)
      for (int32_t i = g->loop_start[l]; i < g->loop_start[l + 1]; i++) {
        int32_t a = g->loop_nodes[i];
        int32_t b = g->loop_nodes[i + 1 < g->loop_start[l + 1] ? i + 1 : g->loop_start[l]];
        area += g->xy[2 * a] * g->xy[2 * b + 1] - g->xy[2 * b] * g->xy[2 * a + 1];
        h2 += g->spacing[a] * g->spacing[a];
        n++;
      }
    work[dom] = n > 0 && h2 > 0.0 ? fabs(0.5 * area) / (h2 / n) : 0.0;
  }
}

/* order[n]: the domains by decreasing work (ties: domain order); an
 * insertion sort, the domains are few.  Only who meshes which domain
 * depends on it, never the mesh. */
static void sort_by_work(int32_t *order, const double *work, int32_t n) {
  for (int32_t i = 0; i < n; i++) order[i] = i;
  for (int32_t i = 1; i < n; i++) {
    int32_t k = order[i], j = i;
    for (; j > 0 && work[order[j - 1]] < work[k]; j--) order[j] = order[j - 1];
    order[j] = k;
  }
}

/* Domain s's node k in the merged numbering: its boundary nodes and
 * wells are the whole's, its interior nodes follow from first_own on. */
static int32_t global_node(const dom_slot *s, int32_t nb, int32_t first_own, int32_t k) {
  int32_t lb = s->sub.b.nnodes, lw = s->sub.b.nwells;
  if (k < lb) return s->sub.node_global[k];
  if (k < lb + lw) return nb + s->sub.well_global[k - lb];
  return first_own + (k - lb - lw);
}

static int32_t own_nodes(const dom_slot *s) { return s->mesh->nnodes - s->sub.b.nnodes - s->sub.b.nwells; }

/* 1 if domain s's boundary nodes and wells are where the whole boundary
 * has them, bit for bit (the triangle stage must not move them). */
static int fixed_in_place(const aq_boundary *g, const dom_slot *s) {
  const aq_mesh2d *dm = s->mesh;
  for (int32_t k = 0; k < s->sub.b.nnodes; k++)
    if (memcmp(dm->xy + 2 * k, g->xy + 2 * s->sub.node_global[k], 2 * sizeof(double))) return 0;
  for (int32_t w = 0; w < s->sub.b.nwells; w++)
    if (memcmp(dm->xy + 2 * (s->sub.b.nnodes + w), g->well_xy + 2 * s->sub.well_global[w],
               2 * sizeof(double)))
      return 0;
  return 1;
}

/* aq_par_fn: domain dom's interior nodes and triangles into the merged
 * mesh at its offsets (the domains' ranges are disjoint), its own mesh
 * freed once copied. */
static void copy_domain(void *arg, int32_t dom, int worker) {
  (void)worker;
  dom_pool *p = arg;
  dom_slot *s = &p->slots[dom];
  aq_mesh2d *m = p->m;
  const aq_mesh2d *dm = s->mesh;
  int32_t lf = s->sub.b.nnodes + s->sub.b.nwells, own = own_nodes(s), fo = s->first_own, nb = p->g->nnodes;
  memcpy(m->xy + 2 * (size_t)fo, dm->xy + 2 * (size_t)lf, 2 * sizeof(double) * (size_t)own);
  memcpy(m->spacing + fo, dm->spacing + lf, sizeof(double) * (size_t)own);
  memcpy(m->node_kind + fo, dm->node_kind + lf, (size_t)own);
  memcpy(m->node_seg + fo, dm->node_seg + lf, sizeof(int32_t) * (size_t)own);
  memcpy(m->node_u + fo, dm->node_u + lf, sizeof(double) * (size_t)own);
  int32_t *conn = m->conn + 4 * (size_t)s->e0, *edom = m->elem_domain + s->e0;
  for (int32_t e = 0; e < dm->nelems; e++) {
    for (int j = 0; j < 4; j++) {
      int32_t k = dm->conn[4 * e + j];
      conn[4 * e + j] = k < 0 ? -1 : global_node(s, nb, fo, k);
    }
    edom[e] = dom;
  }
  aq_mesh2d_destroy(s->mesh);
  s->mesh = NULL;
}

/* One mesh of all domains (numbering: aq_tri_domains.h), the domains
 * copied on `threads` threads in `order`.  Out: p->m. */
static aq_status merge(dom_pool *p, int threads, const int32_t *order, aq_diag *d) {
  const aq_boundary *g = p->g;
  int32_t nd = g->ndomains, nw = g->nwells > 0 ? g->nwells : 0, nn = g->nnodes + nw, ne = 0;
  for (int32_t dom = 0; dom < nd; dom++) {
    dom_slot *s = &p->slots[dom];
    if (!fixed_in_place(g, s))
      return aq_diag_set(d, AQ_ERR_INTERNAL, NULL, 0,
                         "domain %d: the triangle stage moved a boundary node or a well", (int)dom);
    s->first_own = nn;
    s->e0 = ne;
    nn += own_nodes(s);
    ne += s->mesh->nelems;
  }
  aq_mesh2d *m = aq_mesh2d_new(nd, nn + 1, ne + 1);
  if (!m) return AQ_ERR_NOMEM;
  m->nnodes = nn;
  m->nbnodes = g->nnodes;
  m->nelems = ne;
  aq_tri_fixed_nodes(g, nw, m->xy, m->spacing, m->node_kind, m->node_seg, m->node_u);
  p->m = m;
  aq_par_for(threads, nd, order, copy_domain, p);
  return AQ_OK;
}

/* The domains apart.  Out: *failed 1 when a domain failed (no mesh),
 * *ran the threads that ran. */
static aq_status mesh_apart(const aq_boundary *g, const aq_tri_opts *o, int threads,
                            aq_mesh2d **out, int *failed, int *ran, aq_diag *d) {
  int32_t nd = g->ndomains;
  dom_pool p = {.g = g, .o = o, .slots = calloc((size_t)nd + 1, sizeof(dom_slot))};
  int32_t *order = malloc(((size_t)nd + 1) * sizeof *order);
  double *work = malloc(((size_t)nd + 1) * sizeof *work);
  aq_status st = p.slots && order && work ? AQ_OK : AQ_ERR_NOMEM;
  if (!st) {
    estimate_work(g, work);
    sort_by_work(order, work, nd);
    int nt = threads > nd ? nd : threads;
    *ran = aq_par_for(nt, nd, order, mesh_domain, &p);
    for (int32_t dom = 0; dom < nd; dom++) *failed |= p.slots[dom].st != AQ_OK;
    if (!*failed) st = merge(&p, nt, order, d);
    if (!st && !*failed) *out = p.m;
  }
  for (int32_t dom = 0; p.slots && dom < nd; dom++) {
    aq_mesh2d_destroy(p.slots[dom].mesh);
    aq_subdomain_free(&p.slots[dom].sub);
  }
  free(p.slots);
  free(order);
  free(work);
  return st;
}

aq_status aq_tri_domains_mesh(const aq_boundary *g, const aq_tri_opts *o, int threads,
                              aq_mesh2d **out, int *ran, aq_diag *d) {
  if (ran) *ran = 0;
  if (!g || !out) return AQ_ERR_ARG;
  *out = NULL;
  /* one domain: nothing to share out; wells without their domain: cannot
   * be shared out */
  if (g->ndomains < 2 || (g->nwells > 0 && !g->well_domain) || !g->domain_loop_start)
    return aq_tri_mesh(g, o, out, d);
  /* square mode (quad meshes): one mesh of the whole, whose quads the
   * quad stage was tuned on (aq_tri_domains.h) */
  if (o && o->square_points) return aq_tri_mesh(g, o, out, d);
  int failed = 0, n = 0;
  aq_tri_opts oo = o ? *o : aq_tri_opts_default();
  aq_status st = mesh_apart(g, &oo, threads < 1 ? 1 : threads, out, &failed, &n, d);
  if (st == AQ_ERR_NOMEM) return aq_diag_set(d, st, NULL, 0, "out of memory in the triangle mesher");
  if (st) return st;
  if (failed) return aq_tri_mesh(g, o, out, d); /* its own diagnostic */
  if (ran) *ran = n;
  return AQ_OK;
}
