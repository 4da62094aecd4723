/* test_river_check.c -- the river oracle (aq_river_net_check_model):
 * every river node maps to overland nodes at its position, on both banks,
 * of the model file as read (issue 14 item 6).
 *
 *  1. the examples (basin, three_reaches, three_reaches_width with and
 *     without fill-rivers), each also with `river-nodes split`, and two
 *     small models for the cases the examples lack (a width-0 reach that
 *     ends where a reach with a width starts; a river along a curved
 *     interface), through the program's own sequence: aq_pipeline2d_run,
 *     then the river steps of cli/aq_run.c run_rivers; the oracle passes;
 *  2. the oracle is not fooled: on every case, at nodes along every reach,
 *     a net with an overland node moved to another node of the same
 *     domain (or to another bank's copy at the same position), an entry's
 *     domain changed, a 1D node moved off the river, an entry dropped
 *     (one bank missing), or checked against another model, is refused.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_pipeline2d.h"
#include "aq_river.h"
#include "aq_test.h"

typedef struct rcase {
  aq_model *src;
  aq_pipeline2d p;
  int32_t *origin;
  aq_river_net *net;
} rcase;

static void rcase_free(rcase *c) {
  aq_river_net_destroy(c->net);
  free(c->origin);
  aq_pipeline2d_free(&c->p);
  aq_model_destroy(c->src);
  memset(c, 0, sizeof *c);
}

/* The CLI's sequence (cli/aq_run.c: aq_pipeline2d_run, run_rivers). */
static aq_status rcase_run(const char *name, const char *text, rcase *c, aq_diag *d) {
  memset(c, 0, sizeof *c);
  aq_status s = aq_model_parse(text, name, &c->src, d);
  if (s) return s;
  s = aq_pipeline2d_run(c->src, NULL, &c->p, d);
  if (!s && c->p.model->river_nodes == AQ_RIVER_SPLIT) {
    s = aq_river_split_nodes(c->p.mesh, c->p.bnd, c->p.model, &c->origin, d);
    if (!s) s = aq_river_check_split(c->p.mesh, c->p.bnd, c->p.model, c->origin, d);
  }
  if (!s) s = aq_river_build_net(c->p.model, &c->p.rivers, c->p.bnd, c->p.mesh, c->origin, &c->net, d);
  return s;
}

static char *with_lines(const char *text, const char *extra) {
  size_t n = strlen(text), k = strlen(extra);
  char *t = malloc(n + k + 2);
  if (!t) return NULL;
  memcpy(t, text, n);
  t[n] = '\n';
  memcpy(t + n + 1, extra, k + 1);
  return t;
}

/* Drop `fill-rivers yes` from a text (the line becomes a comment). */
static char *without_fill(const char *text) {
  char *t = strdup(text);
  char *p = t ? strstr(t, "option fill-rivers yes") : NULL;
  if (p) *p = '#';
  return t;
}

/* ---------------------------------------------------------------------------
 * Mutations: each changes the net in place, the oracle must refuse it, and
 * the net is restored from a snapshot.
 * ------------------------------------------------------------------------- */

typedef struct snap {
  int32_t n, nov;
  double *xy;
  int32_t *ov_start, *ov_node, *ov_domain;
} snap;

static void snap_take(const aq_river_net *net, snap *s) {
  s->n = net->nnodes;
  s->nov = net->ov_start[net->nnodes];
  s->xy = malloc(2 * (size_t)s->n * sizeof *s->xy);
  s->ov_start = malloc(((size_t)s->n + 1) * sizeof *s->ov_start);
  s->ov_node = malloc(((size_t)s->nov + 1) * sizeof *s->ov_node);
  s->ov_domain = malloc(((size_t)s->nov + 1) * sizeof *s->ov_domain);
  memcpy(s->xy, net->xy, 2 * (size_t)s->n * sizeof *s->xy);
  memcpy(s->ov_start, net->ov_start, ((size_t)s->n + 1) * sizeof *s->ov_start);
  memcpy(s->ov_node, net->ov_node, (size_t)s->nov * sizeof *s->ov_node);
  memcpy(s->ov_domain, net->ov_domain, (size_t)s->nov * sizeof *s->ov_domain);
}

static void snap_restore(aq_river_net *net, const snap *s) {
  memcpy(net->xy, s->xy, 2 * (size_t)s->n * sizeof *s->xy);
  memcpy(net->ov_start, s->ov_start, ((size_t)s->n + 1) * sizeof *s->ov_start);
  memcpy(net->ov_node, s->ov_node, (size_t)s->nov * sizeof *s->ov_node);
  memcpy(net->ov_domain, s->ov_domain, (size_t)s->nov * sizeof *s->ov_domain);
}

static void snap_free(snap *s) { free(s->xy); free(s->ov_start); free(s->ov_node); free(s->ov_domain); }

/* Another node of an element of domain dom that uses v, not v and not at
 * v's position, or -1. */
static int32_t other_node(const aq_mesh2d *m, int32_t v, int32_t dom) {
  for (int32_t e = 0; e < m->nelems; e++) {
    if (m->elem_domain[e] != dom) continue;
    int uses = 0;
    for (int j = 0; j < 4; j++) uses |= m->conn[4 * e + j] == v;
    if (!uses) continue;
    for (int j = 0; j < 4; j++) {
      int32_t u = m->conn[4 * e + j];
      if (u >= 0 && u != v && (m->xy[2 * u] != m->xy[2 * v] || m->xy[2 * u + 1] != m->xy[2 * v + 1]))
        return u;
    }
  }
  return -1;
}

/* A node other than v at v's position (another bank's copy), or -1. */
static int32_t copy_node(const aq_mesh2d *m, int32_t v) {
  for (int32_t u = 0; u < m->nnodes; u++)
    if (u != v && m->xy[2 * u] == m->xy[2 * v] && m->xy[2 * u + 1] == m->xy[2 * v + 1]) return u;
  return -1;
}

static int refused(const char *what, const char *name, const rcase *c, const char *mut, int32_t r,
                   int32_t i) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_river_net_check_model(c->net, c->p.mesh, c->src, NULL, &d);
  AQ_CHECK_MSG(s == AQ_ERR_INTERNAL, "%s: %s (reach %d node %d) was not refused", name, mut, (int)r, (int)i);
  (void)what;
  if (s == AQ_ERR_INTERNAL) {
    /* the error names the river statement */
    AQ_CHECK_MSG(d.line == c->src->river_line[r] || d.line == 0, "%s: %s: error at line %d, river at %d",
                 name, mut, d.line, c->src->river_line[r]);
    AQ_CHECK_MSG(strstr(d.msg, c->src->river_name[r]) != NULL, "%s: %s: message names no river: %s",
                 name, mut, d.msg);
  }
  return s == AQ_ERR_INTERNAL;
}

/* Mutate nodes along every reach (ends excluded where a mutation has no
 * meaning there), one at a time; returns the number of mutants refused. */
static int mutate(const char *name, rcase *c, int *tried) {
  aq_river_net *net = c->net;
  const aq_mesh2d *m = c->p.mesh;
  const aq_model *md = c->src;
  double diag = 0;
  {
    double x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
    for (int32_t p = 0; p < md->npoints; p++) {
      x0 = fmin(x0, md->point_xy[2 * p]); x1 = fmax(x1, md->point_xy[2 * p]);
      y0 = fmin(y0, md->point_xy[2 * p + 1]); y1 = fmax(y1, md->point_xy[2 * p + 1]);
    }
    diag = hypot(x1 - x0, y1 - y0);
  }
  snap sn;
  snap_take(net, &sn);
  int ok = 0;
  for (int32_t r = 0; r < net->nreaches; r++) {
    int32_t i0 = net->node_start[r], nn = net->node_start[r + 1] - i0;
    int32_t picks[4] = {1, nn / 3, nn / 2, nn - 2};
    for (int q = 0; q < 4; q++) {
      int32_t i = picks[q], g = i0 + i;
      if (i <= 0 || i >= nn - 1) continue;
      int32_t t = net->ov_start[g];
      int32_t v = net->ov_node[t], dom = net->ov_domain[t];
      /* 1. an overland node moved to another node of its domain */
      int32_t u = other_node(m, v, dom);
      if (u >= 0) {
        net->ov_node[t] = u;
        (*tried)++, ok += refused("node", name, c, "entry moved to another node", r, i);
        snap_restore(net, &sn);
      }
      /* 1b. split: moved to the other bank's copy at the same position */
      int32_t w = net->split ? copy_node(m, v) : -1;
      if (w >= 0) {
        net->ov_node[t] = w;
        (*tried)++, ok += refused("copy", name, c, "entry moved to the other bank's copy", r, i);
        snap_restore(net, &sn);
      }
      /* 2. an entry's domain changed: to every other domain in turn */
      for (int32_t nd = 0; nd < md->ndomains; nd++) {
        if (nd == dom) continue;
        net->ov_domain[t] = nd;
        (*tried)++, ok += refused("domain", name, c, "entry's domain changed", r, i);
        snap_restore(net, &sn);
      }
      /* 3. the 1D node moved off the river, across it, by 1e-7 of the
       * model's size (100 times the oracle's tolerance) */
      {
        const double *a = net->xy + 2 * (g - 1), *b = net->xy + 2 * (g + 1);
        double dx = b[0] - a[0], dy = b[1] - a[1], l = hypot(dx, dy);
        net->xy[2 * g] += -dy / l * 1e-7 * diag;
        net->xy[2 * g + 1] += dx / l * 1e-7 * diag;
        (*tried)++, ok += refused("off", name, c, "1D node moved off the river", r, i);
        snap_restore(net, &sn);
      }
      /* 3b. the 1D node moved along the river onto the next node's place
       * (out of order) */
      {
        net->xy[2 * g] = sn.xy[2 * (g + 1)];
        net->xy[2 * g + 1] = sn.xy[2 * (g + 1) + 1];
        (*tried)++, ok += refused("order", name, c, "1D node moved onto the next one", r, i);
        snap_restore(net, &sn);
      }
      /* 4. an entry dropped: each entry of the node in turn */
      for (int32_t k = net->ov_start[g]; k < net->ov_start[g + 1]; k++) {
        int32_t tot = net->ov_start[net->nnodes];
        memmove(net->ov_node + k, net->ov_node + k + 1, (size_t)(tot - k - 1) * sizeof *net->ov_node);
        memmove(net->ov_domain + k, net->ov_domain + k + 1, (size_t)(tot - k - 1) * sizeof *net->ov_domain);
        for (int32_t j = g + 1; j <= net->nnodes; j++) net->ov_start[j]--;
        (*tried)++, ok += refused("drop", name, c, "entry dropped", r, i);
        snap_restore(net, &sn);
      }
    }
  }
  /* the untouched net still passes after all the restores */
  aq_diag d;
  AQ_CHECK_MSG(aq_river_net_check_model(net, m, md, NULL, &d) == AQ_OK, "%s: restored net: %s", name, d.msg);
  snap_free(&sn);
  return ok;
}

/* ---------------------------------------------------------------------------
 * Cases
 * ------------------------------------------------------------------------- */

static const char SOFT_END[] =
    "aqmesh 1\n"
    "# a width-0 reach (Down) starting where a reach with a width (Up) ends\n"
    "point 1 0 0 40\npoint 2 1000 0 40\npoint 3 1000 1000 40\npoint 4 0 1000 40\n"
    "point 5 500 0 15\npoint 6 520 500 15\npoint 7 500 1000 15\n"
    "river Up width 20 5 6\nriver Down 6 7\n"
    "domain A material 1\nloop 1 5 6 7 4\n"
    "domain B material 2\nloop 5 2 3 7 6\n";

static const char CURVED[] =
    "aqmesh 1\n"
    "# a river along a curved interface\n"
    "point 1 0 0 50\npoint 2 1000 0 50\npoint 3 1000 1000 50\npoint 4 0 1000 50\n"
    "point 5 500 0 30\npoint 6 650 500 30\npoint 7 500 1000 30\n"
    "curve 5 6 7\nriver Bend 5 6 7\n"
    "domain A material 1\nloop 1 5 6 7 4\n"
    "domain B material 2\nloop 5 2 3 7 6\n";

static double worst_on = 0, worst_bank = 0;

static void one(const char *name, const char *text, int mutants) {
  rcase c;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = rcase_run(name, text, &c, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: pipeline: %s", name, d.msg);
  if (s) { rcase_free(&c); return; }
  aq_river_check rc;
  s = aq_river_net_check_model(c.net, c.p.mesh, c.src, &rc, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s: oracle: %s", name, d.msg);
  AQ_CHECK(rc.nnodes == c.net->nnodes);
  AQ_CHECK(rc.nentries == c.net->ov_start[c.net->nnodes]);
  int any_width = 0;
  for (int32_t r = 0; r < c.src->nrivers; r++) any_width |= c.src->river_width[r] > 0;
  AQ_CHECK_MSG(!any_width || rc.nbank > 0, "%s: no bank entry was checked at W/2", name);
  AQ_CHECK(rc.max_on_river <= AQ_COVERAGE_ON_EDGE && rc.max_bank <= AQ_RIVER_CHECK_BANK);
  if (rc.max_on_river > worst_on) worst_on = rc.max_on_river;
  if (rc.max_bank > worst_bank) worst_bank = rc.max_bank;
  int tried = 0, got = mutants ? mutate(name, &c, &tried) : 0;
  printf("%-28s %4d river nodes, %4d entries (%4d at W/2): on the river %.1e, bank %.1e; "
         "%d of %d mutants refused\n", name, (int)rc.nnodes, (int)rc.nentries, (int)rc.nbank,
         rc.max_on_river, rc.max_bank, got, tried);
  AQ_CHECK_MSG(!mutants || tried > 20, "%s: only %d mutants", name, tried);
  rcase_free(&c);
}

/* A net checked against a model it was not built from is refused. */
static void wrong_model(const char *text_a, const char *text_b) {
  rcase c;
  aq_diag d;
  aq_model *other = NULL;
  AQ_CHECK(rcase_run("a", text_a, &c, &d) == AQ_OK);
  AQ_CHECK(aq_model_parse(text_b, "b", &other, &d) == AQ_OK);
  if (c.net && other)
    AQ_CHECK_MSG(aq_river_net_check_model(c.net, c.p.mesh, other, NULL, &d) == AQ_ERR_INTERNAL,
                 "a net against another model was not refused");
  aq_model_destroy(other);
  rcase_free(&c);
}

int main(void) {
  static const char *FILES[] = {"basin", "three_reaches", "three_reaches_width"};
  char *texts[3] = {NULL, NULL, NULL};
  for (int f = 0; f < 3; f++) {
    char path[1024];
    snprintf(path, sizeof path, "%s/%s.aqm", AQ_EXAMPLES_DIR, FILES[f]);
    texts[f] = aq_test_read_file(path);
    AQ_CHECK_MSG(texts[f] != NULL, "cannot read %s", path);
    if (!texts[f]) return aq_test_result("test_river_check");
  }
  for (int f = 0; f < 3; f++) {
    char name[64];
    for (int fill = 0; fill < (f == 2 ? 2 : 1); fill++) {
      char *base = fill ? without_fill(texts[f]) : strdup(texts[f]);
      char *split = base ? with_lines(base, "option river-nodes split\n") : NULL;
      snprintf(name, sizeof name, "%s%s", FILES[f], fill ? " (no fill)" : "");
      one(name, base, 1);
      snprintf(name, sizeof name, "%s%s split", FILES[f], fill ? " (no fill)" : "");
      one(name, split, 1);
      free(base);
      free(split);
    }
  }
  char *t = with_lines(SOFT_END, "option river-nodes split\n");
  one("soft end", SOFT_END, 1);
  one("soft end split", t, 1);
  free(t);
  t = with_lines(SOFT_END, "option fill-rivers yes\n");
  one("soft end filled", t, 1);
  free(t);
  t = with_lines(CURVED, "option river-nodes split\n");
  one("curved", CURVED, 1);
  one("curved split", t, 1);
  free(t);
  wrong_model(texts[1], texts[2]);
  wrong_model(texts[2], texts[1]);
  printf("worst: 1D nodes %.1e of the model's size off the river, banks %.1e of W off W/2\n", worst_on,
         worst_bank);
  for (int f = 0; f < 3; f++) free(texts[f]);
  return aq_test_result("test_river_check");
}
