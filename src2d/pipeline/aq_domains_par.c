/* aq_domains_par.c -- the domains meshed apart, on threads, and merged
 * (see aq_domains_par.h). */
#include "aq_domains_par.h"

#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "aq_quad_resmooth.h"
#include "aq_subdomain_internal.h"

/* Most threads one call starts (the thread ids live on the stack); more
 * threads than domains would have nothing to do anyway. */
#define AQ_DOMAINS_MAX_THREADS 64

/* One domain's work and results; each thread writes only its domain's. */
typedef struct dom_slot {
  aq_subdomain sub;
  aq_mesh2d *mesh;      /* the domain's mesh, in the sub-boundary's numbers */
  aq_quad_stats qs;
  int32_t tris, tri_nodes;
  double cpu[2];        /* CPU seconds of its triangles and of its quads   */
  aq_status st;
  aq_diag diag;
} dom_slot;

typedef struct dom_pool {
  const aq_boundary *g;
  const aq_domains_opts *o;
  dom_slot *slots;
  int32_t *order;       /* domains, largest first                          */
  int32_t n, next;      /* domains; the next one in `order` to take        */
  int phase;            /* 0 triangles, 1 quads                            */
  pthread_mutex_t lock; /* guards next                                     */
} dom_pool;

static double clock_s(clockid_t id) {
  struct timespec ts;
  clock_gettime(id, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}
static double now(void) { return clock_s(CLOCK_MONOTONIC); }

int aq_domains_online_cpus(void) {
  long n = sysconf(_SC_NPROCESSORS_ONLN);
  return n < 1 ? 1 : (n > AQ_DOMAINS_MAX_THREADS ? AQ_DOMAINS_MAX_THREADS : (int)n);
}

/* Distinct nodes used by the elements of m. */
static aq_status used_nodes(const aq_mesh2d *m, int32_t *count) {
  uint8_t *mark = calloc((size_t)m->nnodes + 1, 1);
  if (!mark) return AQ_ERR_NOMEM;
  int32_t n = 0;
  for (int32_t i = 0; i < 4 * m->nelems; i++) {
    int32_t v = m->conn[i];
    if (v >= 0 && !mark[v]) mark[v] = 1, n++;
  }
  free(mark);
  *count = n;
  return AQ_OK;
}

/* Triangles of domain dom: sub-boundary, Delaunay mesh, with quads the
 * check of the quad stage's input. */
static aq_status tri_phase(dom_pool *p, int32_t dom) {
  dom_slot *s = &p->slots[dom];
  aq_status st = aq_subdomain_build(p->g, dom, &s->sub);
  if (st) return st;
  const aq_boundary *b = aq_subdomain_for_tri(&s->sub);
  st = aq_tri_mesh(b, &p->o->tri, &s->mesh, &s->diag);
  if (!st && p->o->quads)
    st = aq_mesh2d_check(s->mesh, b, p->o->check_parity ? AQ_CHECK_PARITY : 0, &s->diag);
  if (!st) {
    s->tris = s->mesh->nelems;
    st = used_nodes(s->mesh, &s->tri_nodes);
  }
  return st;
}

/* Quads of domain dom.  Interface nodes are hidden from the smoothing's
 * sliding (no segment) during the conversion, and must not have moved. */
static aq_status quad_phase(dom_pool *p, int32_t dom) {
  dom_slot *s = &p->slots[dom];
  aq_subdomain *sd = &s->sub;
  aq_mesh2d *m = s->mesh;
  for (int32_t k = 0; k < sd->b.nnodes; k++)
    if (sd->interface_node[k]) m->node_seg[k] = -1;
  aq_status st = aq_quad_convert(m, aq_subdomain_for_quad(sd), &p->o->quad, &s->qs, &s->diag);
  for (int32_t k = 0; k < sd->b.nnodes; k++) m->node_seg[k] = sd->b.seg[k];
  for (int32_t k = 0; k < sd->b.nnodes && !st; k++)
    if (sd->interface_node[k] &&
        (m->xy[2 * k] != sd->b.xy[2 * k] || m->xy[2 * k + 1] != sd->b.xy[2 * k + 1]))
      st = aq_diag_set(&s->diag, AQ_ERR_INTERNAL, NULL, 0,
                       "domain 0: the quad stage moved interface node %d", (int)sd->node_global[k]);
  return st;
}

static void *worker(void *arg) {
  dom_pool *p = arg;
  for (;;) {
    pthread_mutex_lock(&p->lock);
    int32_t k = p->next < p->n ? p->next++ : -1;
    pthread_mutex_unlock(&p->lock);
    if (k < 0) return NULL;
    dom_slot *s = &p->slots[p->order[k]];
    if (s->st) continue; /* failed in an earlier stage */
    double c0 = clock_s(CLOCK_THREAD_CPUTIME_ID);
    s->st = p->phase == 0 ? tri_phase(p, p->order[k]) : quad_phase(p, p->order[k]);
    s->cpu[p->phase] = clock_s(CLOCK_THREAD_CPUTIME_ID) - c0;
    if (s->st && s->diag.status == AQ_OK) aq_diag_set(&s->diag, s->st, NULL, 0, "out of memory");
  }
}

/* Run one phase on `threads` threads (the caller is one of them).
 * Returns the threads that ran (fewer when one cannot be started). */
static int run_phase(dom_pool *p, int phase, int threads) {
  pthread_t th[AQ_DOMAINS_MAX_THREADS];
  int n = 0;
  p->phase = phase;
  p->next = 0;
  for (int i = 1; i < threads; i++)
    if (pthread_create(&th[n], NULL, worker, p) == 0) n++;
  worker(p);
  for (int i = 0; i < n; i++) pthread_join(th[i], NULL);
  return n + 1;
}

/* order[n]: the domains by decreasing work (ties: domain order); an
 * insertion sort, the domains are few. */
static void sort_by_work(int32_t *order, const double *work, int32_t n) {
  for (int32_t i = 0; i < n; i++) order[i] = i;
  for (int32_t i = 1; i < n; i++) {
    int32_t k = order[i], j = i;
    for (; j > 0 && work[order[j - 1]] < work[k]; j--) order[j] = order[j - 1];
    order[j] = k;
  }
}

/* Work of each domain before it is meshed: its area (the loops' signed
 * areas, holes negative) over the mean squared spacing on its loops, about
 * its number of elements. */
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

/* The first failure in domain order into d, its message naming the
 * domain "domain K" (the stages saw it as domain 0 of its own). */
static aq_status first_failure(const dom_slot *slots, int32_t nd, aq_diag *d) {
  for (int32_t dom = 0; dom < nd; dom++) {
    const dom_slot *s = &slots[dom];
    if (!s->st) continue;
    if (!d) return s->st;
    *d = s->diag;
    int k, n = 0;
    const char *rest = s->diag.msg;
    if (sscanf(rest, "domain %d%n", &k, &n) == 1 && n > 0) rest += n;
    else rest = NULL;
    if (rest) snprintf(d->msg, sizeof d->msg, "domain %d%.1000s", (int)dom, rest);
    else snprintf(d->msg, sizeof d->msg, "domain %d: %.1000s", (int)dom, s->diag.msg);
    d->status = s->st;
    return s->st;
  }
  return AQ_OK;
}

/* Domain dom's node k in the merged numbering: its boundary nodes and
 * wells are the whole's, its other nodes follow from first_own on. */
static int32_t global_node(const dom_slot *s, int32_t nb, int32_t first_own, int32_t k) {
  int32_t lb = s->sub.b.nnodes, lw = s->sub.b.nwells;
  if (k < lb) return s->sub.node_global[k];
  if (k < lb + lw) return nb + s->sub.well_global[k - lb];
  return first_own + (k - lb - lw);
}

/* A domain's nodes that are its own (not boundary nodes, not wells). */
static int32_t own_nodes(const dom_slot *s) {
  return s->mesh->nnodes - s->sub.b.nnodes - s->sub.b.nwells;
}

/* One mesh of all domains (numbering: aq_domains_par.h). */
static aq_status merge(const aq_boundary *g, const dom_slot *slots, aq_mesh2d **out) {
  int32_t nd = g->ndomains, nw = g->nwells > 0 ? g->nwells : 0, nn = g->nnodes + nw, ne = 0;
  for (int32_t dom = 0; dom < nd; dom++) {
    nn += own_nodes(&slots[dom]);
    ne += slots[dom].mesh->nelems;
  }
  aq_mesh2d *m = aq_mesh2d_new(nd, nn + 1, ne + 1);
  if (!m) return AQ_ERR_NOMEM;
  m->nnodes = nn;
  m->nbnodes = g->nnodes;
  m->nelems = ne;
  for (int32_t v = 0; v < g->nnodes; v++) { /* a node of no loop keeps the boundary's */
    m->xy[2 * v] = g->xy[2 * v];
    m->xy[2 * v + 1] = g->xy[2 * v + 1];
    m->spacing[v] = g->spacing[v];
    m->node_kind[v] = g->kind ? g->kind[v] : AQ_NODE_FIXED;
    m->node_seg[v] = g->seg ? g->seg[v] : -1;
    m->node_u[v] = g->u ? g->u[v] : 0.0;
  }
  for (int32_t w = 0; w < nw; w++) { /* (each well is one domain's) */
    int32_t v = g->nnodes + w;
    m->xy[2 * v] = g->well_xy[2 * w];
    m->xy[2 * v + 1] = g->well_xy[2 * w + 1];
    m->spacing[v] = g->well_spacing ? g->well_spacing[w] : g->spacing[0];
    m->node_kind[v] = AQ_NODE_FIXED;
    m->node_seg[v] = -1;
    m->node_u[v] = 0.0;
  }
  int32_t first_own = g->nnodes + nw, e0 = 0;
  for (int32_t dom = 0; dom < nd; dom++) {
    const dom_slot *s = &slots[dom];
    const aq_mesh2d *dm = s->mesh;
    for (int32_t k = 0; k < dm->nnodes; k++) {
      int32_t v = global_node(s, g->nnodes, first_own, k);
      m->xy[2 * v] = dm->xy[2 * k];
      m->xy[2 * v + 1] = dm->xy[2 * k + 1];
      m->spacing[v] = dm->spacing[k];
      m->node_kind[v] = dm->node_kind[k];
      m->node_seg[v] = dm->node_seg[k];
      m->node_u[v] = dm->node_u[k];
    }
    for (int32_t e = 0; e < dm->nelems; e++) {
      for (int j = 0; j < 4; j++) {
        int32_t k = dm->conn[4 * e + j];
        m->conn[4 * (e0 + e) + j] = k < 0 ? -1 : global_node(s, g->nnodes, first_own, k);
      }
      m->elem_domain[e0 + e] = dom;
    }
    first_own += own_nodes(s);
    e0 += dm->nelems;
  }
  *out = m;
  return AQ_OK;
}

/* The merged quads smoothed again from the interface nodes, which could
 * not slide while each domain was converted alone; then every domain's
 * quality figures anew.  Serial, so the same whatever the threads. */
static aq_status resmooth(const aq_boundary *g, const aq_domains_opts *o, aq_mesh2d *m,
                          aq_quad_stats *qs) {
  uint8_t *seed = calloc((size_t)m->nnodes + 1, 1);
  if (!seed) return AQ_ERR_NOMEM;
  int any = 0;
  for (int32_t v = 0; v < g->nnodes; v++) {
    int k = m->node_kind[v], sg = m->node_seg[v];
    seed[v] = (uint8_t)((k == AQ_NODE_LINE || k == AQ_NODE_CURVE) && sg >= 0 && g->seg_right[sg] >= 0);
    any |= seed[v];
  }
  int passes = o->quad.smoothing_passes;
  aq_status st = any && passes > 0 ? aq_quad_resmooth(m, g, passes, seed) : AQ_OK;
  free(seed);
  for (int32_t dom = 0; dom < m->ndomains && !st && any; dom++) {
    aq_quad_stats q;
    st = aq_quad_quality(m, dom, &q);
    qs[dom].sj_min = q.sj_min;
    qs[dom].sj_mean = q.sj_mean;
    qs[dom].sj_ge_0_5 = q.sj_ge_0_5;
    qs[dom].irregular_share = q.irregular_share;
    qs[dom].max_angle_deg = q.max_angle_deg;
  }
  return st;
}

/* Figures of the triangle stage into r. */
static aq_status tri_figures(const dom_slot *slots, int32_t nd, int32_t nb, int32_t nw,
                             aq_domains_result *r) {
  r->tris_per_domain = calloc((size_t)nd + 1, sizeof(int32_t));
  r->tri_nodes_per_domain = calloc((size_t)nd + 1, sizeof(int32_t));
  r->cpu_tri = calloc((size_t)nd + 1, sizeof(double));
  r->cpu_quad = calloc((size_t)nd + 1, sizeof(double));
  if (!r->tris_per_domain || !r->tri_nodes_per_domain || !r->cpu_tri || !r->cpu_quad)
    return AQ_ERR_NOMEM;
  r->tri_nodes_total = nb + nw;
  for (int32_t dom = 0; dom < nd; dom++) {
    r->tris_per_domain[dom] = slots[dom].tris;
    r->tri_nodes_per_domain[dom] = slots[dom].tri_nodes;
    r->cpu_tri[dom] = slots[dom].cpu[0];
    r->tri_nodes_total += own_nodes(&slots[dom]);
  }
  return AQ_OK;
}

/* Both stages on the pool's domains; the per-domain results in p->slots. */
static aq_status run_stages(dom_pool *p, int threads, aq_domains_result *r, aq_diag *d) {
  int32_t nd = p->n;
  double *work = malloc(((size_t)nd + 1) * sizeof *work);
  if (!work) return AQ_ERR_NOMEM;
  estimate_work(p->g, work);
  sort_by_work(p->order, work, nd);
  if (p->o->stage) p->o->stage(p->o->stage_user, "triangles");
  double t0 = now();
  r->threads = run_phase(p, 0, threads);
  r->t_tri = now() - t0;
  aq_status st = first_failure(p->slots, nd, d);
  if (!st) st = tri_figures(p->slots, nd, p->g->nnodes, p->g->nwells > 0 ? p->g->nwells : 0, r);
  if (!st && p->o->quads) {
    for (int32_t dom = 0; dom < nd; dom++) work[dom] = p->slots[dom].tris; /* now known */
    sort_by_work(p->order, work, nd);
    if (p->o->stage) p->o->stage(p->o->stage_user, "quads");
    t0 = now();
    int n = run_phase(p, 1, threads);
    if (n > r->threads) r->threads = n;
    r->t_quad = now() - t0;
    st = first_failure(p->slots, nd, d);
  }
  free(work);
  return st;
}

aq_status aq_domains_mesh(const aq_boundary *g, const aq_domains_opts *o, aq_domains_result *r,
                          aq_diag *d) {
  memset(r, 0, sizeof *r);
  int32_t nd = g->ndomains;
  int threads = o->threads > 0 ? o->threads : aq_domains_online_cpus();
  if (threads > AQ_DOMAINS_MAX_THREADS) threads = AQ_DOMAINS_MAX_THREADS;
  if (threads > nd) threads = nd > 0 ? nd : 1;
  dom_pool p;
  memset(&p, 0, sizeof p);
  p.g = g;
  p.o = o;
  p.n = nd;
  p.slots = calloc((size_t)nd + 1, sizeof *p.slots);
  p.order = malloc(((size_t)nd + 1) * sizeof *p.order);
  if (!p.slots || !p.order || pthread_mutex_init(&p.lock, NULL) != 0) {
    free(p.slots);
    free(p.order);
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory");
  }
  aq_status st = run_stages(&p, threads, r, d);
  if (!st && o->quads) {
    r->qstats = calloc((size_t)nd + 1, sizeof *r->qstats);
    if (!r->qstats) st = AQ_ERR_NOMEM;
    for (int32_t dom = 0; dom < nd && !st; dom++) {
      r->qstats[dom] = p.slots[dom].qs;
      r->cpu_quad[dom] = p.slots[dom].cpu[1];
    }
  }
  if (!st) st = merge(g, p.slots, &r->mesh);
  if (!st && o->quads) {
    double t0 = now();
    st = resmooth(g, o, r->mesh, r->qstats);
    r->t_quad += now() - t0;
  }
  if (st == AQ_ERR_NOMEM && (!d || d->status != AQ_ERR_NOMEM)) aq_diag_set(d, st, NULL, 0, "out of memory");
  for (int32_t dom = 0; dom < nd; dom++) {
    aq_mesh2d_destroy(p.slots[dom].mesh);
    aq_subdomain_free(&p.slots[dom].sub);
  }
  pthread_mutex_destroy(&p.lock);
  free(p.slots);
  free(p.order);
  return st;
}

void aq_domains_result_free(aq_domains_result *r) {
  if (!r) return;
  aq_mesh2d_destroy(r->mesh);
  free(r->tris_per_domain);
  free(r->tri_nodes_per_domain);
  free(r->qstats);
  free(r->cpu_tri);
  free(r->cpu_quad);
  memset(r, 0, sizeof *r);
}
