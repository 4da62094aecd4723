/* aq_river_net.c -- the 1D river network and its overland mapping
 * (aq_river_build_net, see aq_river.h): a width-0 reach's 1D nodes are
 * the mesh nodes of its chain (aq_river_chain_internal.h), each mapped to
 * every copy of it and every domain around it; a width reach's are its
 * centreline points, mapped to their corners, and points on the
 * centreline between them, one per interior node of the bank with more
 * nodes, mapped to that node and the nearest one (by fraction of the
 * length) on the other bank.
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_river.h"
#include "aq_river_chain_internal.h"

void aq_river_net_destroy(aq_river_net *net) {
  if (!net) return;
  for (int32_t r = 0; r < net->nreaches; r++) free(net->name ? net->name[r] : NULL);
  for (int32_t i = 0; i < net->ndomains; i++) free(net->domain_name ? net->domain_name[i] : NULL);
  free(net->name); free(net->width); free(net->node_start); free(net->xy); free(net->junction);
  free(net->ov_start); free(net->ov_node); free(net->ov_domain); free(net->elem_start);
  free(net->elem); free(net->domain_name);
  free(net);
}

/* Growable arrays of the network under construction. */
typedef struct netbuf {
  aq_river_net *n;
  int32_t cap_nodes, cap_ov;
} netbuf;

static aq_status nb_node(netbuf *nb, double x, double y, int8_t junction) {
  aq_river_net *n = nb->n;
  if (n->nnodes + 1 >= nb->cap_nodes) {
    int32_t c = nb->cap_nodes * 2 + 16;
    double *xy = realloc(n->xy, 2 * (size_t)c * sizeof *xy);
    if (xy) n->xy = xy;
    int8_t *j = realloc(n->junction, (size_t)c);
    if (j) n->junction = j;
    int32_t *os = realloc(n->ov_start, ((size_t)c + 1) * sizeof *os);
    if (os) n->ov_start = os;
    if (!xy || !j || !os) return AQ_ERR_NOMEM;
    nb->cap_nodes = c;
  }
  int32_t i = n->nnodes++;
  n->xy[2 * i] = x;
  n->xy[2 * i + 1] = y;
  n->junction[i] = junction;
  n->ov_start[i + 1] = n->ov_start[i];
  return AQ_OK;
}

/* Add overland entry (node, domain) to the last 1D node, once. */
static aq_status nb_ov(netbuf *nb, int32_t node, int32_t dom) {
  aq_river_net *n = nb->n;
  int32_t i = n->nnodes - 1;
  for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++)
    if (n->ov_node[t] == node && n->ov_domain[t] == dom) return AQ_OK;
  if (n->ov_start[i + 1] + 1 >= nb->cap_ov) {
    int32_t c = nb->cap_ov * 2 + 16;
    int32_t *a = realloc(n->ov_node, (size_t)c * sizeof *a);
    if (a) n->ov_node = a;
    int32_t *b = realloc(n->ov_domain, (size_t)c * sizeof *b);
    if (b) n->ov_domain = b;
    if (!a || !b) return AQ_ERR_NOMEM;
    nb->cap_ov = c;
  }
  int32_t t = n->ov_start[i + 1]++;
  n->ov_node[t] = node;
  n->ov_domain[t] = dom;
  return AQ_OK;
}

/* Entries of a shared/split river node v: every copy, every domain around it. */
static aq_status ov_of_node(netbuf *nb, const aq_mesh2d *m, const int32_t *cstart,
                            const int32_t *clist, const int32_t *istart, const int32_t *ilist,
                            int32_t v, int32_t ndom_overland) {
  aq_status s = AQ_OK;
  int32_t ncand = 1 + (cstart ? cstart[v + 1] - cstart[v] : 0);
  for (int32_t c = 0; c < ncand && !s; c++) {
    int32_t u = c == 0 ? v : clist[cstart[v] + c - 1];
    for (int32_t dom = 0; dom < ndom_overland && !s; dom++)
      for (int32_t t = istart[u]; t < istart[u + 1]; t++)
        if (m->elem_domain[ilist[t]] == dom) {
          s = nb_ov(nb, u, dom);
          break;
        }
  }
  return s;
}

/* Index of slot k0..k1 (a width-0 reach) standing for new point p, or -1. */
static int32_t slot_of(const aq_river_map *mp, int32_t k0, int32_t k1, int32_t p) {
  for (int32_t k = k0; k < k1; k++)
    if (mp->cl_new[k] == p) return k;
  return -1;
}

static double chain_len(const aq_mesh2d *m, const int32_t *c, int32_t n, double *s) {
  s[0] = 0;
  for (int32_t i = 1; i < n; i++)
    s[i] = s[i - 1] + hypot(m->xy[2 * c[i]] - m->xy[2 * c[i - 1]], m->xy[2 * c[i] + 1] - m->xy[2 * c[i - 1] + 1]);
  return s[n - 1];
}

/* The 1D nodes of one piece of a width reach (excluding its first point). */
static aq_status width_piece(netbuf *nb, const aq_boundary *b, const loop_index *x,
                             const aq_model *tm, const aq_river_map *mp, const aq_mesh2d *m,
                             const node_elems *ne, int32_t k, const double *ca, const double *cb,
                             aq_diag *d) {
  /* (room for the nodes the quad stage added on the banks) */
  int32_t cap = b->nnodes + (m->nnodes - m->nbnodes) + 2;
  int32_t *L = malloc((size_t)cap * sizeof *L), *R = malloc((size_t)cap * sizeof *R);
  double *sl = malloc((size_t)cap * sizeof *sl), *sr = malloc((size_t)cap * sizeof *sr);
  aq_status s = AQ_OK;
  if (!L || !R || !sl || !sr) { s = AQ_ERR_NOMEM; goto done; }
  L[0] = x->pnode[mp->left_a[k]];
  R[0] = x->pnode[mp->right_a[k]];
  int32_t nl = rv_chain_between(b, x, mp->left_a[k], mp->left_b[k], L + 1);
  int32_t nr = rv_chain_between(b, x, mp->right_a[k], mp->right_b[k], R + 1);
  if (nl < 0 || nr < 0 || L[0] < 0 || R[0] < 0) {
    s = aq_diag_set(d, AQ_ERR_INTERNAL, tm->path, 0, "river bank of piece %d not found in the boundary", (int)k);
    goto done;
  }
  /* the template points the quad stage put on a bank are bank nodes too */
  memcpy(sl, L, ((size_t)nl + 1) * sizeof *L); /* (sl, sr: scratch until chain_len) */
  rv_chain_with_added(m, ne, (const int32_t *)sl, nl, L, cap, &nl);
  memcpy(sr, R, ((size_t)nr + 1) * sizeof *R);
  rv_chain_with_added(m, ne, (const int32_t *)sr, nr, R, cap, &nr);
  double tl = chain_len(m, L, nl + 1, sl), tr = chain_len(m, R, nr + 1, sr);
  int left_primary = nl >= nr;
  int32_t np = left_primary ? nl : nr;
  const double *sp = left_primary ? sl : sr, *so = left_primary ? sr : sl;
  double tp = left_primary ? tl : tr, to = left_primary ? tr : tl;
  int32_t no = left_primary ? nr : nl;
  for (int32_t j = 1; j < np && !s; j++) { /* interior nodes; the end is the next centreline point */
    double f = sp[j] / tp;
    int32_t best = 0;
    for (int32_t i = 1; i <= no; i++)
      if (fabs(so[i] / to - f) < fabs(so[best] / to - f)) best = i;
    int32_t lp = left_primary ? L[j] : L[best], rp = left_primary ? R[best] : R[j];
    if ((s = nb_node(nb, ca[0] + f * (cb[0] - ca[0]), ca[1] + f * (cb[1] - ca[1]), 0))) break;
    if ((s = nb_ov(nb, lp, mp->left_dom[k]))) break;
    s = nb_ov(nb, rp, mp->right_dom[k]);
  }
done:
  free(L); free(R); free(sl); free(sr);
  return s;
}

/* 1D node at centreline slot k of a width reach: its corners. */
static aq_status width_point(netbuf *nb, const loop_index *x, const aq_river_map *mp,
                             const double *c, int32_t k) {
  aq_status s = nb_node(nb, c[0], c[1], mp->cl_junction[k]);
  for (int32_t t = mp->corner_start[k]; t < mp->corner_start[k + 1] && !s; t++)
    s = nb_ov(nb, x->pnode[mp->corner_pt[t]], mp->corner_dom[t]);
  return s;
}

/* What the reaches' 1D nodes are looked up in.  All owned (ctx_free). */
typedef struct net_ctx {
  const aq_model *tm;     /* the transformed model (not owned)              */
  const aq_river_map *mp; /* what aq_river_apply_width did (not owned)      */
  const aq_boundary *b;   /* (not owned)                                    */
  const aq_mesh2d *m;     /* the mesh, split or not (not owned)             */
  loop_index x;           /* the boundary nodes in b's loops                */
  mesh_view view;         /* the unsplit mesh, for the reaches' chains      */
  int32_t *cstart, *clist;/* split only: the copies of every node (CSR)     */
  int32_t *istart, *ilist;/* split only: the elements around every node     */
  node_elems ne;          /* elements around m's nodes (the view's unsplit) */
  int32_t nover;          /* domains with overland entries                  */
} net_ctx;

static void ctx_free(net_ctx *c) {
  rv_loop_index_free(&c->x);
  rv_view_free(&c->view);
  free(c->cstart); free(c->clist); free(c->istart); free(c->ilist);
}

/* The copies of every node (CSR over origin) and the elements around the
 * nodes of the split mesh. */
static aq_status ctx_split_lists(net_ctx *c, const int32_t *origin) {
  const aq_mesh2d *m = c->m;
  uint8_t *want = calloc((size_t)m->nnodes + 1, 1);
  if (!want) return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < m->nnodes; v++) want[v] = 1;
  aq_status s = rv_incidence(m, want, m->nnodes, &c->istart, &c->ilist);
  free(want);
  if (s) return s;
  c->ne.start = c->istart;
  c->ne.list = c->ilist;
  c->cstart = calloc((size_t)m->nnodes + 2, sizeof *c->cstart);
  c->clist = malloc(((size_t)m->nnodes + 1) * sizeof *c->clist);
  if (!c->cstart || !c->clist) return AQ_ERR_NOMEM;
  for (int32_t v = 0; v < m->nnodes; v++)
    if (origin[v] != v) c->cstart[origin[v] + 2]++;
  for (int32_t v = 0; v < m->nnodes; v++) c->cstart[v + 2] += c->cstart[v + 1];
  for (int32_t v = 0; v < m->nnodes; v++)
    if (origin[v] != v) c->clist[c->cstart[origin[v] + 1]++] = v;
  return AQ_OK;
}

/* Fill *c (zeroed first, so that ctx_free applies after any error). */
static aq_status ctx_build(net_ctx *c, const aq_model *tm, const aq_river_map *mp,
                           const aq_boundary *b, const aq_mesh2d *m, const int32_t *origin) {
  memset(c, 0, sizeof *c);
  c->tm = tm;
  c->mp = mp;
  c->b = b;
  c->m = m;
  c->nover = mp->ndomains_in > 0 ? mp->ndomains_in : tm->ndomains;
  if (rv_loop_index_build(b, tm->npoints, &c->x)) return AQ_ERR_NOMEM;
  if (rv_view_build(m, origin, &c->view)) return AQ_ERR_NOMEM;
  /* not split: the unsplit view's elements around nodes are m's */
  c->ne = c->view.ne;
  return origin ? ctx_split_lists(c, origin) : AQ_OK;
}

/* The network's per-reach and per-domain arrays; the domain names. */
static aq_status net_alloc(aq_river_net *net, const aq_model *tm, const aq_river_map *mp,
                           const int32_t *origin) {
  net->split = tm->river_nodes == AQ_RIVER_SPLIT && origin != NULL;
  net->nreaches = mp->nreaches;
  net->ndomains = tm->ndomains;
  net->name = calloc((size_t)mp->nreaches + 1, sizeof *net->name);
  net->width = calloc((size_t)mp->nreaches + 1, sizeof *net->width);
  net->node_start = calloc((size_t)mp->nreaches + 1, sizeof *net->node_start);
  net->elem_start = calloc((size_t)mp->nreaches + 1, sizeof *net->elem_start);
  net->domain_name = calloc((size_t)tm->ndomains + 1, sizeof *net->domain_name);
  net->ov_start = calloc(1, sizeof *net->ov_start);
  if (!net->name || !net->width || !net->node_start || !net->elem_start || !net->domain_name ||
      !net->ov_start)
    return AQ_ERR_NOMEM;
  for (int32_t i = 0; i < tm->ndomains; i++)
    if (!(net->domain_name[i] = strdup(tm->domain_name[i]))) return AQ_ERR_NOMEM;
  return AQ_OK;
}

/* The 1D nodes of width-0 reach r: the mesh nodes of its chain, each with
 * every copy of it and every domain around it. */
static aq_status zero_reach_nodes(netbuf *nb, const net_ctx *c, int32_t r, aq_diag *d) {
  const aq_river_map *mp = c->mp;
  const aq_mesh2d *m = c->m;
  int32_t k0 = mp->reach_start[r], k1 = mp->reach_start[r + 1];
  int32_t *ch = NULL, n = 0;
  aq_status s = rv_mesh_chain_of_reach(c->b, &c->x, c->tm, mp->reach_new[r], &c->view, &ch, &n, d);
  if (s) return s;
  for (int32_t i = 0; i < n && !s; i++) {
    int32_t v = ch[i], p = v < c->b->nnodes ? c->b->model_point[v] : -1;
    int32_t k = p >= 0 ? slot_of(mp, k0, k1, p) : -1;
    if ((s = nb_node(nb, m->xy[2 * v], m->xy[2 * v + 1], k >= 0 ? mp->cl_junction[k] : 0))) break;
    s = ov_of_node(nb, m, c->cstart, c->clist, c->ne.start, c->ne.list, v, c->nover);
  }
  free(ch);
  return s;
}

/* The 1D nodes of width reach r: every centreline point with its corners,
 * and the pieces between them. */
static aq_status width_reach_nodes(netbuf *nb, const net_ctx *c, int32_t r, aq_diag *d) {
  const aq_river_map *mp = c->mp;
  int32_t k0 = mp->reach_start[r], k1 = mp->reach_start[r + 1];
  aq_status s = AQ_OK;
  for (int32_t k = k0; k < k1 && !s; k++) {
    if ((s = width_point(nb, &c->x, mp, mp->cl_xy + 2 * k, k))) break;
    if (k + 1 < k1)
      s = width_piece(nb, c->b, &c->x, c->tm, mp, c->m, &c->ne, k, mp->cl_xy + 2 * k,
                      mp->cl_xy + 2 * k + 2, d);
  }
  return s;
}

/* The 1D elements of reach r, whose nodes start at 1D node first: one
 * between each two consecutive nodes, numbered within the reach.
 * *cap_el: room in net->elem, grown here. */
static aq_status reach_elems(aq_river_net *net, int32_t r, int32_t first, int32_t *cap_el) {
  int32_t nel = net->elem_start[r], nn = net->nnodes - first;
  if (nel + nn + 1 >= *cap_el) {
    int32_t c = 2 * (nel + nn) + 16;
    int32_t *e = realloc(net->elem, 2 * (size_t)c * sizeof *e);
    if (!e) return AQ_ERR_NOMEM;
    net->elem = e;
    *cap_el = c;
  }
  for (int32_t i = 0; i + 1 < nn; i++) {
    net->elem[2 * nel] = i;
    net->elem[2 * nel + 1] = i + 1;
    nel++;
  }
  net->elem_start[r + 1] = nel;
  return AQ_OK;
}

/* Reach r: its name, width, 1D nodes and elements. */
static aq_status add_reach(netbuf *nb, const net_ctx *c, int32_t r, int32_t *cap_el, aq_diag *d) {
  aq_river_net *net = nb->n;
  const aq_river_map *mp = c->mp;
  int32_t first = net->nnodes;
  if (!(net->name[r] = strdup(mp->reach_name[r]))) return AQ_ERR_NOMEM;
  net->width[r] = mp->reach_width[r];
  aq_status s = mp->reach_new[r] >= 0 ? zero_reach_nodes(nb, c, r, d) : width_reach_nodes(nb, c, r, d);
  net->node_start[r + 1] = net->nnodes;
  return s ? s : reach_elems(net, r, first, cap_el);
}

aq_status aq_river_build_net(const aq_model *tm, const aq_river_map *mp, const aq_boundary *b,
                             const aq_mesh2d *m, const int32_t *origin, aq_river_net **out,
                             aq_diag *d) {
  if (out) *out = NULL;
  if (!tm || !mp || !b || !m || !out)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "aq_river_build_net: bad argument");
  aq_river_net *net = calloc(1, sizeof *net);
  if (!net) return AQ_ERR_NOMEM;
  netbuf nb = {net, 1, 0};
  net_ctx c;
  memset(&c, 0, sizeof c);
  aq_status s = net_alloc(net, tm, mp, origin);
  if (!s) s = ctx_build(&c, tm, mp, b, m, origin);
  int32_t cap_el = 0;
  for (int32_t r = 0; r < mp->nreaches && !s; r++) s = add_reach(&nb, &c, r, &cap_el, d);
  ctx_free(&c);
  if (s == AQ_ERR_NOMEM) aq_diag_set(d, s, NULL, 0, "out of memory building the river network");
  if (s) {
    aq_river_net_destroy(net);
    return s;
  }
  *out = net;
  return AQ_OK;
}
