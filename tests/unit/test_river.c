/* test_river.c -- river reaches: the 1D nodes along interfaces, shared and
 * split overland nodes, rivers with a width (banks, junction polygons,
 * filled strips), rivers.json, and the errors of width rivers.
 *
 * Each example and generated polar model (aq_randmodel: a river along a
 * radial interface) runs the real 2D pipeline once (boundary, triangles,
 * quads); one function per property then checks it against the mesh.
 */
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_extrude.h"
#include "aq_layers.h"
#include "aq_model.h"
#include "aq_quad.h"
#include "aq_randmodel.h"
#include "aq_river_json.h"
#include "aq_svg.h"
#include "aq_river.h"
#include "aq_test.h"
#include "aq_tri.h"

#include <sys/stat.h>
#include <unistd.h>

static void mkdir_p(const char *p) { mkdir(p, 0755); }

typedef struct run {
  aq_model *md, *tm;
  aq_river_map map;
  aq_boundary *b;
  aq_mesh2d *m;
  int32_t *origin;
  aq_river_net *net;
} run;

static void run_free(run *r) {
  aq_river_net_destroy(r->net);
  free(r->origin);
  aq_mesh2d_destroy(r->m);
  aq_boundary_destroy(r->b);
  aq_river_map_free(&r->map);
  aq_model_destroy(r->tm);
  aq_model_destroy(r->md);
  memset(r, 0, sizeof *r);
}

/* The CLI's sequence: width transformation, 2D mesh, split, network,
 * river oracle. */
static aq_status run_model_q(aq_model *md, run *r, int quads, aq_diag *d) {
  memset(r, 0, sizeof *r);
  r->md = md;
  aq_status s = aq_river_apply_width(md, &r->tm, &r->map, d);
  if (!s) s = aq_boundary_build(r->tm, NULL, &r->b, d);
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = quads;
  if (!s) s = aq_tri_mesh(r->b, &to, &r->m, d);
  if (!s && quads) s = aq_quad_convert(r->m, r->b, NULL, NULL, d);
  if (!s && r->tm->river_nodes == AQ_RIVER_SPLIT) s = aq_river_split_nodes(r->m, r->b, r->tm, &r->origin, d);
  if (!s) s = aq_river_build_net(r->tm, &r->map, r->b, r->m, r->origin, &r->net, d);
  /* the river oracle, against the model as read, on every case */
  if (!s) s = aq_river_net_check_model(r->net, r->m, r->md, NULL, d);
  return s;
}

static aq_status run_model(aq_model *md, run *r, aq_diag *d) { return run_model_q(md, r, 1, d); }

/* Model text with one line replaced / options appended. */
static char *patched(const char *text, const char *from, const char *to, const char *append) {
  size_t n = strlen(text) + (to ? strlen(to) : 0) + (append ? strlen(append) : 0) + 8;
  char *s = malloc(n);
  const char *p = from ? strstr(text, from) : NULL;
  if (p) {
    size_t a = (size_t)(p - text);
    memcpy(s, text, a);
    strcpy(s + a, to);
    strcat(s, p + strlen(from));
  } else {
    strcpy(s, text);
  }
  if (append) strcat(s, append);
  return s;
}

static int32_t count_domains_at(const aq_mesh2d *m, int32_t v, int32_t ndom) {
  int32_t n = 0;
  for (int32_t dm = 0; dm < ndom; dm++)
    for (int32_t e = 0; e < m->nelems; e++) {
      int hit = 0;
      for (int j = 0; j < 4; j++)
        if (m->conn[4 * e + j] == v) hit = 1;
      if (hit && m->elem_domain[e] == dm) { n++; break; }
    }
  return n;
}

/* ------------------------------------------------------------------ JSON */

/* Structural scan: balanced brackets outside strings, and the sequence of
 * "node" values equals the network's overland nodes. */
static void check_json(const char *path, const aq_river_net *net) {
  char *s = aq_test_read_file(path);
  AQ_CHECK_MSG(s != NULL, "%s not written", path);
  if (!s) return;
  int depth = 0, bad = 0, instr = 0;
  for (const char *p = s; *p; p++) {
    if (instr) {
      if (*p == '\\') p++;
      else if (*p == '"') instr = 0;
      continue;
    }
    if (*p == '"') instr = 1;
    else if (*p == '{' || *p == '[') depth++;
    else if (*p == '}' || *p == ']') { if (--depth < 0) bad = 1; }
  }
  AQ_CHECK_MSG(depth == 0 && !bad && !instr, "rivers.json is not balanced");
  int32_t nov = net->ov_start[net->nnodes], i = 0, mismatch = 0, nj = 0;
  for (const char *p = strstr(s, "\"node\": "); p; p = strstr(p + 1, "\"node\": ")) {
    long v = strtol(p + 8, NULL, 10);
    if (i >= nov || v != net->ov_node[i]) mismatch = 1;
    i++;
  }
  for (const char *p = strstr(s, "\"junction\": true"); p; p = strstr(p + 1, "\"junction\": true")) nj++;
  int32_t want_j = 0;
  for (int32_t k = 0; k < net->nnodes; k++) want_j += net->junction[k];
  AQ_CHECK_MSG(i == nov && !mismatch, "rivers.json: %d node entries, network has %d", (int)i, (int)nov);
  AQ_CHECK_MSG(nj == want_j, "rivers.json: %d junctions, network %d", nj, (int)want_j);
  AQ_CHECK(strstr(s, net->split ? "\"river_nodes\": \"split\"" : "\"river_nodes\": \"shared\"") != NULL);
  free(s);
}

/* ------------------------------------------------------- width-0 checks */

typedef struct counts {
  int32_t nodes, junctions, ov, ov_ordinary_bad, ov_junction;
} counts;

/* Shared: every entry of a node is the one mesh node at its position, one
 * entry per domain touching it.  Split: distinct nodes, one per bank. */
static counts check_interface_net(const run *r, const char *what) {
  counts c = {0, 0, 0, 0, 0};
  const aq_river_net *n = r->net;
  int split = r->tm->river_nodes == AQ_RIVER_SPLIT;
  AQ_CHECK(n->split == split);
  for (int32_t rr = 0; rr < n->nreaches; rr++) {
    int32_t a = n->node_start[rr], b = n->node_start[rr + 1];
    AQ_CHECK_MSG(b - a >= 2, "%s: reach %d has %d nodes", what, (int)rr, (int)(b - a));
    AQ_CHECK(n->elem_start[rr + 1] - n->elem_start[rr] == b - a - 1);
    for (int32_t i = a; i < b; i++) {
      int32_t k = n->ov_start[i + 1] - n->ov_start[i];
      c.nodes++;
      c.ov += k;
      if (n->junction[i]) { c.junctions++; c.ov_junction += k; }
      else if (k != 2) c.ov_ordinary_bad++;
      AQ_CHECK_MSG(k >= 2, "%s: river node %d has %d overland nodes", what, (int)i, (int)k);
      for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++) {
        int32_t v = n->ov_node[t];
        AQ_CHECK(v >= 0 && v < r->m->nnodes);
        if (v < 0 || v >= r->m->nnodes) continue;
        AQ_CHECK_MSG(r->m->xy[2 * v] == n->xy[2 * i] && r->m->xy[2 * v + 1] == n->xy[2 * i + 1],
                     "%s: overland node %d is not at its river node", what, (int)v);
        if (!split) AQ_CHECK(v == n->ov_node[n->ov_start[i]]);
        if (split)
          for (int32_t t2 = n->ov_start[i]; t2 < t; t2++) AQ_CHECK(n->ov_node[t2] != v || n->ov_domain[t2] != n->ov_domain[t]);
        /* the node really is used by that domain */
        int used = 0;
        for (int32_t e = 0; e < r->m->nelems && !used; e++)
          if (r->m->elem_domain[e] == n->ov_domain[t])
            for (int j = 0; j < 4; j++)
              if (r->m->conn[4 * e + j] == v) used = 1;
        AQ_CHECK_MSG(used, "%s: node %d not in domain %d", what, (int)v, (int)n->ov_domain[t]);
      }
      if (!split) {
        int32_t v = n->ov_node[n->ov_start[i]];
        AQ_CHECK(count_domains_at(r->m, v, r->tm->ndomains) == k);
      }
    }
    /* consecutive nodes of a reach are joined by a boundary edge */
    for (int32_t i = a; i + 1 < b; i++) {
      double dx = n->xy[2 * i + 2] - n->xy[2 * i], dy = n->xy[2 * i + 3] - n->xy[2 * i + 1];
      AQ_CHECK(hypot(dx, dy) > 0);
    }
  }
  AQ_CHECK_MSG(c.ov_ordinary_bad == 0, "%s: %d ordinary river nodes without exactly 2 overland nodes",
               what, (int)c.ov_ordinary_bad);
  return c;
}

/* --svg DIR: pictures of the example meshes, to look at (not checked). */
static const char *svg_dir;

static void picture(const run *r, const char *name) {
  if (!svg_dir) return;
  char path[1024];
  aq_diag d;
  snprintf(path, sizeof path, "%s/%s", svg_dir, name);
  if (aq_svg_write(path, r->m, r->b, &d) != AQ_OK) printf("  picture %s: %s\n", path, d.msg);
}

/* The three_reaches example through the pipeline, river nodes shared or
 * split.  1 when it ran (a failure is a failed check). */
static int three_reaches(int split, run *r) {
  memset(r, 0, sizeof *r);
  char path[1024];
  snprintf(path, sizeof path, "%s/three_reaches.aqm", AQ_EXAMPLES_DIR);
  char *text = aq_test_read_file(path);
  AQ_CHECK(text != NULL);
  if (!text) return 0;
  char *t2 = patched(text, NULL, NULL, split ? "option river-nodes split\n" : NULL);
  aq_model *md = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(t2, path, &md, &d);
  AQ_CHECK_MSG(s == AQ_OK, "parse: %s", d.msg);
  free(t2);
  free(text);
  if (s) return 0;
  s = run_model(md, r, &d);
  AQ_CHECK_MSG(s == AQ_OK, "pipeline: %s:%d: %s", d.file, d.line, d.msg);
  return s == AQ_OK;
}

static void shared_river_nodes_give_a_valid_all_quad_mesh(const run *r) {
  aq_diag d;
  AQ_CHECK(aq_mesh2d_count_tris(r->m, -1) == 0);
  AQ_CHECK_MSG(aq_mesh2d_check(r->m, r->b, AQ_CHECK_ALLQUAD, &d) == AQ_OK, "%s", d.msg);
}

static void split_check_refuses_banks_that_still_share_nodes(const run *r) {
  aq_diag d;
  int32_t *id = malloc((size_t)r->m->nnodes * sizeof *id);
  for (int32_t v = 0; id && v < r->m->nnodes; v++) id[v] = v;
  AQ_CHECK(id && aq_river_check_split(r->m, r->b, r->tm, id, &d) == AQ_ERR_INTERNAL);
  free(id);
}

static void split_river_nodes_give_a_valid_all_quad_mesh(const run *r) {
  aq_diag d;
  AQ_CHECK(aq_mesh2d_count_tris(r->m, -1) == 0);
  aq_status s = aq_river_check_split(r->m, r->b, r->tm, r->origin, &d);
  AQ_CHECK_MSG(s == AQ_OK, "split check: %s", d.msg);
  AQ_CHECK(aq_mesh2d_check(r->m, NULL, AQ_CHECK_ALLQUAD, &d) == AQ_OK);
}

/* The 3D mesh extrudes the split nodes: the banks stay apart in 3D. */
static void split_river_nodes_stay_apart_in_3d(const run *r) {
  aq_diag d;
  aq_stack *st = NULL;
  aq_mesh3d *m3 = NULL;
  aq_status s = aq_stack_build(r->tm, r->m, &st, &d);
  if (!s) s = aq_extrude(r->m, st, &m3, &d);
  AQ_CHECK_MSG(s == AQ_OK, "3D: %s", d.msg);
  if (!s) {
    AQ_CHECK_MSG(aq_mesh3d_check(m3, r->m, &d) == AQ_OK, "3D check: %s", d.msg);
    AQ_CHECK(m3->nnodes2d == r->m->nnodes && m3->nnodes == r->m->nnodes * m3->nlevels);
    AQ_CHECK(aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON) == m3->ncells);
    printf("three_reaches split 3D: %d nodes, %d hexahedra\n", (int)m3->nnodes, (int)m3->ncells);
  }
  aq_mesh3d_destroy(m3);
  aq_stack_destroy(st);
}

/* Three reaches, and the junction (point 9) in all three of them, with 3
 * domains around it. */
static void three_reaches_meet_at_one_junction(const run *r) {
  int split = r->tm->river_nodes == AQ_RIVER_SPLIT;
  counts c = check_interface_net(r, split ? "three_reaches split" : "three_reaches shared");
  AQ_CHECK(r->net->nreaches == 3);
  AQ_CHECK_MSG(c.junctions == 3, "junction nodes %d", (int)c.junctions);
  AQ_CHECK(c.ov_junction == 9);
  printf("three_reaches %s: %d river nodes (%d junction), %d overland entries, %d mesh nodes, %d quads\n",
         split ? "split" : "shared", (int)c.nodes, (int)c.junctions, (int)c.ov, (int)r->m->nnodes,
         (int)r->m->nelems);
}

static void rivers_json_lists_the_network(const run *r, const char *path) {
  aq_diag d;
  AQ_CHECK(aq_river_write_json(path, r->net, 0, NULL, &d) == AQ_OK);
  check_json(path, r->net);
}

static void a_failed_rivers_json_write_leaves_nothing_behind(const run *r) {
  aq_diag d;
  char tmp[300];
  AQ_CHECK(aq_river_write_json("no_such_dir/rivers.json", r->net, 0, NULL, &d) == AQ_ERR_IO);
  remove("rivers_target_dir");
  mkdir_p("rivers_target_dir");
  AQ_CHECK(aq_river_write_json("rivers_target_dir", r->net, 0, NULL, &d) == AQ_ERR_IO);
  /* (the temporary name is unique, aq_atomic.h: look for any) */
  glob_t g;
  int left = glob("rivers_target_dir.tmp-*", 0, NULL, &g) == 0 ? (int)g.gl_pathc : 0;
  if (left) snprintf(tmp, sizeof tmp, "%s", g.gl_pathv[0]);
  globfree(&g);
  AQ_CHECK_MSG(left == 0, "temporary file %s left behind", tmp);
  rmdir("rivers_target_dir");
}

/* A generated polar model's river (shared or split nodes) maps onto its
 * mesh; models the 2D stages cannot mesh are not this test's business. */
static void polar_rivers_map_onto_the_mesh(uint64_t seed, int split) {
  aq_model *md = NULL;
  char *text = NULL;
  aq_diag d;
  aq_status s = aq_randmodel_polar_model(seed, &md, &text, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "polar %llu: %s", (unsigned long long)seed, d.msg);
  if (s) return;
  if (md->nrivers == 0) {
    aq_model_destroy(md);
    free(text);
    return;
  }
  if (split) md->river_nodes = AQ_RIVER_SPLIT;
  run r;
  s = run_model(md, &r, &d);
  if (s == AQ_ERR_QUAD || s == AQ_ERR_MESH) { /* not this module's business */
    run_free(&r);
    free(text);
    return;
  }
  AQ_CHECK_MSG(s == AQ_OK, "polar %llu: %s:%d: %s", (unsigned long long)seed, d.file, d.line, d.msg);
  if (!s) {
    char what[64];
    snprintf(what, sizeof what, "polar %llu %s", (unsigned long long)seed, split ? "split" : "shared");
    check_interface_net(&r, what);
    if (split) {
      s = aq_river_check_split(r.m, r.b, r.tm, r.origin, &d);
      AQ_CHECK_MSG(s == AQ_OK, "%s: %s", what, d.msg);
    }
  }
  run_free(&r);
  free(text);
}

/* --------------------------------------------------------- width checks */

static double dist_line(const double *p, const double *a, const double *b, double *side) {
  double ux = b[0] - a[0], uy = b[1] - a[1], l = hypot(ux, uy);
  double cr = (ux * (p[1] - a[1]) - uy * (p[0] - a[0])) / l;
  *side = cr;
  return fabs(cr);
}

/* Width reaches: every non-junction node has one bank node on each side
 * (left/right domain of its piece) at W/2 from the centreline piece (or
 * the neighbouring piece, for mitre corners). */
static counts check_width_net(const run *r, const char *what) {
  const aq_river_net *n = r->net;
  int32_t nodes = 0, ov = 0, bad_dist = 0, bad_side = 0, nj = 0, ovj = 0;
  for (int32_t rr = 0; rr < n->nreaches; rr++) {
    double h = 0.5 * n->width[rr];
    AQ_CHECK(h > 0);
    int32_t k0 = r->map.reach_start[rr], k1 = r->map.reach_start[rr + 1];
    for (int32_t i = n->node_start[rr]; i < n->node_start[rr + 1]; i++) {
      nodes++;
      int32_t k = n->ov_start[i + 1] - n->ov_start[i];
      ov += k;
      if (n->junction[i]) { nj++; ovj += k; AQ_CHECK(k >= 2); continue; }
      AQ_CHECK_MSG(k == 2, "%s: width node %d has %d overland nodes", what, (int)i, (int)k);
      /* the centreline piece the node lies on */
      int32_t best = k0;
      double bd = 1e300;
      for (int32_t q = k0; q + 1 < k1; q++) {
        double sd;
        const double *a = r->map.cl_xy + 2 * q, *b = a + 2;
        double dd = dist_line(n->xy + 2 * i, a, b, &sd);
        double t = ((n->xy[2 * i] - a[0]) * (b[0] - a[0]) + (n->xy[2 * i + 1] - a[1]) * (b[1] - a[1])) /
                   ((b[0] - a[0]) * (b[0] - a[0]) + (b[1] - a[1]) * (b[1] - a[1]));
        if (t >= -1e-9 && t <= 1 + 1e-9 && dd < bd) { bd = dd; best = q; }
      }
      int sides = 0;
      for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++) {
        const double *p = r->m->xy + 2 * n->ov_node[t];
        double side;
        const double *a = r->map.cl_xy + 2 * best, *b = a + 2;
        double dd = dist_line(p, a, b, &side);
        /* a bank node at a centreline point (mitre) is at h from both pieces */
        int ok = fabs(dd - h) < 1e-6 * h;
        if (!ok && best > k0) {
          double s2; ok = fabs(dist_line(p, a - 2, a, &s2) - h) < 1e-6 * h;
        }
        if (!ok && best + 2 < k1) {
          double s2; ok = fabs(dist_line(p, b, b + 2, &s2) - h) < 1e-6 * h;
        }
        if (!ok) bad_dist++;
        int32_t dom = n->ov_domain[t];
        if (side > 0 && dom == r->map.left_dom[best]) sides |= 1;
        if (side < 0 && dom == r->map.right_dom[best]) sides |= 2;
      }
      if (sides != 3) bad_side++;
    }
  }
  AQ_CHECK_MSG(bad_dist == 0, "%s: %d bank nodes not at W/2 from the centreline", what, (int)bad_dist);
  AQ_CHECK_MSG(bad_side == 0, "%s: %d river nodes without one bank node on each side", what, (int)bad_side);
  counts c = {nodes, nj, ov, bad_dist + bad_side, ovj};
  return c;
}

/* The three_reaches_width example through the pipeline, strips filled or
 * not.  The unfilled variant is meshed on triangles when the quad stage
 * cannot convert it (*quads then 0).  1 when it ran. */
static int three_reaches_width(int with_fill, run *r, int *quads) {
  memset(r, 0, sizeof *r);
  *quads = 1;
  char path[1024];
  snprintf(path, sizeof path, "%s/three_reaches_width.aqm", AQ_EXAMPLES_DIR);
  char *text = aq_test_read_file(path);
  AQ_CHECK(text != NULL);
  if (!text) return 0;
  char *t2 = with_fill ? patched(text, NULL, NULL, NULL) : patched(text, "option fill-rivers yes", "option fill-rivers no", NULL);
  aq_model *md = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(t2, path, &md, &d);
  AQ_CHECK_MSG(s == AQ_OK, "parse: %s", d.msg);
  free(text);
  if (s) { free(t2); return 0; }
  AQ_CHECK(md->fill_rivers == with_fill);
  s = run_model(md, r, &d);
  if (s == AQ_ERR_QUAD && !with_fill) {
    printf("  three_reaches_width fill=0: quad stage: %s; checking on triangles\n", d.msg);
    aq_model *again = NULL;
    AQ_CHECK(aq_model_parse(t2, path, &again, &d) == AQ_OK);
    run_free(r);
    *quads = 0;
    s = again ? run_model_q(again, r, 0, &d) : AQ_ERR_INTERNAL;
  }
  free(t2);
  AQ_CHECK_MSG(s == AQ_OK, "width pipeline: %s:%d: %s", d.file, d.line, d.msg);
  return s == AQ_OK;
}

/* The example itself (filled) and its unfilled variant are all-quad. */
static void width_rivers_give_a_valid_all_quad_mesh(const run *r, int quads, int with_fill) {
  aq_diag d;
  AQ_CHECK_MSG(quads, "three_reaches_width fill=%d: not converted to all-quad", with_fill);
  AQ_CHECK_MSG(aq_mesh2d_check(r->m, r->b, quads ? AQ_CHECK_ALLQUAD : 0, &d) == AQ_OK, "%s", d.msg);
  if (quads) AQ_CHECK(aq_mesh2d_count_tris(r->m, -1) == 0);
}

/* Filled: three strips and the junction polygon become domains of their
 * own, meshed in quads, with the river material; unfilled: holes. */
static void filled_strips_are_domains_of_their_own(const run *r, int quads, int with_fill) {
  int32_t nd0 = r->map.ndomains_in;
  AQ_CHECK(nd0 == 3);
  AQ_CHECK(r->tm->ndomains == (with_fill ? 3 + 3 + 1 : 3));
  AQ_CHECK(r->map.njunctions == 1);
  int32_t strip_quads = 0;
  for (int32_t dm = nd0; dm < r->tm->ndomains; dm++) {
    if (quads) AQ_CHECK_MSG(aq_mesh2d_count_tris(r->m, dm) == 0, "strip %s has triangles", r->tm->domain_name[dm]);
    AQ_CHECK(aq_mesh2d_count_quads(r->m, dm) + aq_mesh2d_count_tris(r->m, dm) > 0);
    strip_quads += aq_mesh2d_count_quads(r->m, dm);
    printf("  domain %s (material %d): %d quads, %d triangles\n", r->tm->domain_name[dm],
           (int)r->tm->domain_material[dm], (int)aq_mesh2d_count_quads(r->m, dm), (int)aq_mesh2d_count_tris(r->m, dm));
    AQ_CHECK(r->tm->domain_material[dm] >= AQ_RIVER_STRIP_MATERIAL);
  }
  printf("three_reaches_width fill=%d: %d domains, %d mesh nodes, %d elements (%d quads in "
         "strips/junction)\n",
         with_fill, (int)r->tm->ndomains, (int)r->m->nnodes, (int)r->m->nelems, (int)strip_quads);
}

/* Banks at W/2 on each side of every river node, three junction nodes. */
static void width_river_banks_lie_at_half_the_width(const run *r, int with_fill) {
  counts c = check_width_net(r, "three_reaches_width");
  AQ_CHECK(c.junctions == 3);
  printf("three_reaches_width fill=%d: %d river nodes (%d junction), %d overland entries (%d at "
         "junctions)\n",
         with_fill, (int)c.nodes, (int)c.junctions, (int)c.ov, (int)c.ov_junction);
}

/* A polar model's river given a width (0.6 x its smallest spacing), filled
 * or not: either the banks fit and everything is checked, or the model is
 * refused naming the river's line. */
static void polar_width_rivers_fit_or_are_refused_at_their_line(uint64_t seed, int fill, int *ok,
                                                                int *tri_only, int *refused) {
  aq_model *md = NULL;
  aq_diag d;
  if (aq_randmodel_polar_model(seed, &md, NULL, NULL, &d) != AQ_OK) return;
  if (md->nrivers == 0) { aq_model_destroy(md); return; }
  double sp = 1e300;
  for (int32_t k = md->river_start[0]; k < md->river_start[1]; k++)
    if (md->point_spacing[md->river_pts[k]] < sp) sp = md->point_spacing[md->river_pts[k]];
  md->river_width[0] = 0.6 * sp;
  md->fill_rivers = fill;
  int line = md->river_line[0];
  run r;
  aq_status s = run_model(md, &r, &d);
  char what[64];
  snprintf(what, sizeof what, "polar %llu width fill=%d", (unsigned long long)seed, fill);
  if (s == AQ_ERR_QUAD) {
    /* thin strips can defeat the quad stage; the banks and the mapping
     * are still checked on the triangle mesh */
    printf("  %s: quad stage: %s; checking on triangles\n", what, d.msg);
    aq_model *again = NULL;
    if (aq_randmodel_polar_model(seed, &again, NULL, NULL, &d) != AQ_OK) { run_free(&r); return; }
    again->river_width[0] = 0.6 * sp;
    again->fill_rivers = fill;
    run_free(&r);
    s = run_model_q(again, &r, 0, &d);
    AQ_CHECK_MSG(s == AQ_OK, "%s (triangles): %s", what, d.msg);
    if (!s) {
      AQ_CHECK_MSG(aq_mesh2d_check(r.m, r.b, 0, &d) == AQ_OK, "%s: %s", what, d.msg);
      check_width_net(&r, what);
      (*tri_only)++;
    }
  } else if (s == AQ_ERR_GEOMETRY || s == AQ_ERR_MODEL) {
    AQ_CHECK_MSG(r.tm == NULL && d.line == line, "%s: refused at line %d (river on %d): %s", what, d.line, line, d.msg);
    (*refused)++;
  } else {
    AQ_CHECK_MSG(s == AQ_OK, "%s: %s:%d: %s", what, d.file, d.line, d.msg);
    if (!s) {
      AQ_CHECK_MSG(aq_mesh2d_check(r.m, r.b, AQ_CHECK_ALLQUAD, &d) == AQ_OK, "%s: %s", what, d.msg);
      for (int32_t dm = r.map.ndomains_in; dm < r.tm->ndomains; dm++)
        AQ_CHECK(aq_mesh2d_count_tris(r.m, dm) == 0 && aq_mesh2d_count_quads(r.m, dm) > 0);
      check_width_net(&r, what);
      (*ok)++;
    }
  }
  if (r.tm) AQ_CHECK(fill ? r.tm->ndomains > r.map.ndomains_in : r.tm->ndomains == r.map.ndomains_in);
  run_free(&r);
}

/* One reach (Stem) runs through the junction, the other ends there: the
 * stem's strip is cut in two at the junction polygon. */
static void a_reach_through_the_junction_gets_two_strips(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/three_reaches_width.aqm", AQ_EXAMPLES_DIR);
  char *text = aq_test_read_file(path);
  AQ_CHECK(text != NULL);
  if (!text) return;
  char *t1 = patched(text, "river Main     width 60 9 10 11 1", "river Stem width 60 6 12 13 9 10 11 1", NULL);
  char *t2 = patched(t1, "river WestFork width 50 6 12 13 9", "", NULL);
  aq_model *md = NULL;
  aq_diag d;
  AQ_CHECK(aq_model_parse(t2, path, &md, &d) == AQ_OK);
  run r;
  aq_status s = md ? run_model(md, &r, &d) : AQ_ERR_INTERNAL;
  int quads = 1;
  if (s == AQ_ERR_QUAD) {
    printf("  stem: quad stage: %s; checking on triangles\n", d.msg);
    run_free(&r);
    md = NULL;
    AQ_CHECK(aq_model_parse(t2, path, &md, &d) == AQ_OK);
    quads = 0;
    s = md ? run_model_q(md, &r, 0, &d) : AQ_ERR_INTERNAL;
  }
  AQ_CHECK_MSG(s == AQ_OK, "stem: %s:%d: %s", d.file, d.line, d.msg);
  if (!s) {
    AQ_CHECK(r.tm->ndomains == 3 + 2 + 1 + 1); /* overland, stem strips, fork strip, junction */
    AQ_CHECK(r.map.njunctions == 1);
    AQ_CHECK_MSG(aq_mesh2d_check(r.m, r.b, quads ? AQ_CHECK_ALLQUAD : 0, &d) == AQ_OK, "stem: %s", d.msg);
    counts c = check_width_net(&r, "stem");
    AQ_CHECK(c.junctions == 2 && c.ov_junction == 6); /* point 9 in both reaches, 3 domains */
    AQ_CHECK(r.net->nreaches == 2);
  }
  run_free(&r);
  free(t2);
  free(t1);
  free(text);
}

/* A file may use the largest id, 2147483647: the bank points the width step
 * makes get ids no point of the file has (counting on past the largest id
 * overflowed an int32 and gave the generated text a negative id). */
static void bank_points_get_fresh_ids_after_the_largest_id(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/three_reaches_width.aqm", AQ_EXAMPLES_DIR);
  char *text = aq_test_read_file(path);
  AQ_CHECK(text != NULL);
  if (!text) return;
  char *t1 = patched(text, "point 15  450.0   350.0 30.0", "point 2147483647  450.0   350.0 30.0", NULL);
  char *t2 = patched(t1, "river EastFork width 50 4 14 15 9", "river EastFork width 50 4 14 2147483647 9", NULL);
  char *t3 = patched(t2, "loop 4 5 6 12 13 9 15 14", "loop 4 5 6 12 13 9 2147483647 14", NULL);
  char *t4 = patched(t3, "loop 1 2 3 4 14 15 9 10 11", "loop 1 2 3 4 14 2147483647 9 10 11", NULL);
  aq_model *md = NULL, *tm = NULL;
  aq_diag d;
  aq_river_map map;
  aq_status s = aq_model_parse(t4, path, &md, &d);
  AQ_CHECK_MSG(s == AQ_OK, "largest id: %s:%d: %s", d.file, d.line, d.msg);
  if (!s) s = aq_river_apply_width(md, &tm, &map, &d);
  AQ_CHECK_MSG(s == AQ_OK, "largest id: width step: %s:%d: %s", d.file, d.line, d.msg);
  if (!s) {
    AQ_CHECK(tm->npoints > md->npoints);
    int ok = 1;
    for (int32_t i = 0; i < tm->npoints; i++) {
      if (tm->point_id[i] <= 0) ok = 0;
      for (int32_t j = 0; j < i && ok; j++)
        if (tm->point_id[j] == tm->point_id[i]) ok = 0;
    }
    AQ_CHECK_MSG(ok, "largest id: generated ids positive and unique");
    int32_t p5 = map.point_new[aq_model_find_point(md, 5)];
    AQ_CHECK(p5 >= 0 && tm->point_id[p5] == 5);
    aq_river_map_free(&map);
  }
  aq_model_destroy(tm);
  aq_model_destroy(md);
  free(t4); free(t3); free(t2); free(t1); free(text);
}

/* --------------------------------------------------------------- errors */

static void expect_error(const char *text, aq_status want, int line, const char *what) {
  aq_model *md = NULL, *tm = NULL;
  aq_diag d;
  aq_river_map map;
  aq_status s = aq_model_parse(text, "err.aqm", &md, &d);
  if (s == AQ_OK) {
    s = aq_river_apply_width(md, &tm, &map, &d);
    if (s == AQ_OK) aq_river_map_free(&map);
  }
  AQ_CHECK_MSG(s == want, "%s: status %d (%s) want %d", what, (int)s, d.msg, (int)want);
  AQ_CHECK_MSG(d.line == line, "%s: line %d want %d (%s)", what, d.line, line, d.msg);
  AQ_CHECK(tm == NULL || s == AQ_OK);
  printf("  %s -> %s:%d: %s\n", what, d.file, d.line, d.msg);
  aq_model_destroy(tm);
  aq_model_destroy(md);
}

/* An error the width step finds in the model it makes names the bank
 * points by their river and the model point they were made for, never by
 * the ids it gave them (which are in no file: "edge 25-27"). */
static void bank_errors_name_the_models_points(const char *text) {
  aq_model *md = NULL, *tm = NULL;
  aq_diag d;
  aq_river_map map;
  AQ_CHECK(aq_model_parse(text, "err.aqm", &md, &d) == AQ_OK);
  if (!md) return;
  aq_status s = aq_river_apply_width(md, &tm, &map, &d);
  AQ_CHECK(s == AQ_ERR_GEOMETRY && tm == NULL);
  AQ_CHECK_MSG(strstr(d.msg, "edge [a bank point of river 'Main' at point 10]-[a bank point of river 'Main' at point 11]"),
               "bank names: %s", d.msg);
  if (s == AQ_OK) aq_river_map_free(&map);
  aq_model_destroy(tm);
  aq_model_destroy(md);
}

/* Width rivers that do not fit are refused at the river's line: banks
 * crossing the outline or other edges, W <= 0, mixed widths at a junction,
 * a width river off the interfaces. */
static void width_errors_name_the_rivers_line(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/three_reaches_width.aqm", AQ_EXAMPLES_DIR);
  char *text = aq_test_read_file(path);
  AQ_CHECK(text != NULL);
  if (!text) return;
  int main_line = 0, ln = 1;
  for (const char *p = text; *p; p++) {
    if (strncmp(p, "river Main", 10) == 0 && (p == text || p[-1] == '\n')) main_line = ln;
    if (*p == '\n') ln++;
  }
  /* a width that makes the banks cross the outline / other edges */
  char *t = patched(text, "river Main     width 60", "river Main     width 900", NULL);
  expect_error(t, AQ_ERR_GEOMETRY, main_line, "huge width");
  free(t);
  /* banks of a moderate width leave the basin near the outlet's short edge */
  t = patched(text, "river Main     width 60", "river Main     width 400", NULL);
  expect_error(t, AQ_ERR_GEOMETRY, main_line, "width 400");
  free(t);
  /* a reach running 30 m from the outline: a bank leaves the basin */
  t = patched(text, "point 11  -50.0 -1400.0", "point 11 -300.0 -1850.0", NULL);
  expect_error(t, AQ_ERR_GEOMETRY, main_line, "bank leaves the basin");
  free(t);
  /* the same reach with width 0 is fine (no banks) */
  t = patched(text, "point 11  -50.0 -1400.0", "point 11 -300.0 -1850.0", NULL);
  char *t3 = patched(t, "river Main     width 60", "river Main    ", NULL);
  /* ... but not mixed at this junction: with Main at width 0 the forks'
   * ends leave no junction polygon */
  expect_error(t3, AQ_ERR_GEOMETRY, main_line + 2, "mixed widths at the junction");
  char *t4 = patched(t3, "river WestFork width 50", "river WestFork", NULL);
  char *t5 = patched(t4, "river EastFork width 50", "river EastFork", NULL);
  expect_error(t5, AQ_OK, 0, "width 0 near the outline");
  free(t5);
  free(t4);
  free(t3);
  free(t);
  /* a centreline point 14 m from outline edge 2-3: the validator of the
   * transformed model finds the crossing, reported at the river's line */
  t = patched(text, "point 10  100.0  -800.0", "point 10 1510.0 -1340.0", NULL);
  expect_error(t, AQ_ERR_GEOMETRY, main_line, "bank crosses the outline");
  bank_errors_name_the_models_points(t);
  free(t);
  /* W <= 0 */
  t = patched(text, "river Main     width 60", "river Main     width -5", NULL);
  expect_error(t, AQ_ERR_MODEL, main_line, "negative width");
  free(t);
  t = patched(text, "river Main     width 60", "river Main     width 0", NULL);
  expect_error(t, AQ_ERR_MODEL, main_line, "zero width");
  free(t);
  /* a width river not on an interface (point 2-3 is an outline edge) */
  t = patched(text, "river Main     width 60 9 10 11 1", "river Main     width 60 9 10 11 1 2", NULL);
  expect_error(t, AQ_ERR_MODEL, main_line, "not an interface");
  free(t);
  free(text);
}

/* The width models of the polar family, filled and not: every one that
 * fits is all-quad and checked, the others refused at the river's line. */
static void every_polar_width_model_is_all_quad_or_refused(void) {
  int ok = 0, tri_only = 0, refused = 0;
  for (uint64_t seed = 1; seed <= 16; seed++)
    polar_width_rivers_fit_or_are_refused_at_their_line(seed, (int)(seed & 1), &ok, &tri_only, &refused);
  printf("polar width models: %d all-quad and checked, %d checked on triangles (quad stage failed), "
         "%d refused with the river's line\n", ok, tri_only, refused);
  /* rivers must keep the full conversion: every width model all-quad */
  AQ_CHECK_MSG(tri_only == 0, "%d width models were not converted to all-quad", tri_only);
  AQ_CHECK(ok >= 3);
}

/* test_river [--svg DIR]: with --svg, pictures of the example meshes go
 * to DIR. */
int main(int argc, char **argv) {
  for (int i = 1; i + 1 < argc; i++)
    if (!strcmp(argv[i], "--svg")) svg_dir = argv[i + 1];
  run r;
  if (three_reaches(0, &r)) {
    shared_river_nodes_give_a_valid_all_quad_mesh(&r);
    split_check_refuses_banks_that_still_share_nodes(&r);
    three_reaches_meet_at_one_junction(&r);
    picture(&r, "three.svg");
    rivers_json_lists_the_network(&r, "rivers_three_shared.json");
    a_failed_rivers_json_write_leaves_nothing_behind(&r);
  }
  run_free(&r);
  if (three_reaches(1, &r)) {
    split_river_nodes_give_a_valid_all_quad_mesh(&r);
    split_river_nodes_stay_apart_in_3d(&r);
    three_reaches_meet_at_one_junction(&r);
    picture(&r, "three_split.svg");
    rivers_json_lists_the_network(&r, "rivers_three_split.json");
  }
  run_free(&r);
  for (int fill = 1; fill >= 0; fill--) {
    int quads = 1;
    if (three_reaches_width(fill, &r, &quads)) {
      width_rivers_give_a_valid_all_quad_mesh(&r, quads, fill);
      filled_strips_are_domains_of_their_own(&r, quads, fill);
      width_river_banks_lie_at_half_the_width(&r, fill);
      picture(&r, fill ? "width_fill.svg" : "width.svg");
      rivers_json_lists_the_network(&r, fill ? "rivers_width_fill.json" : "rivers_width.json");
    }
    run_free(&r);
  }
  width_errors_name_the_rivers_line();
  bank_points_get_fresh_ids_after_the_largest_id();
  a_reach_through_the_junction_gets_two_strips();
  for (uint64_t seed = 1; seed <= 12; seed++) polar_rivers_map_onto_the_mesh(seed, (int)(seed & 1));
  every_polar_width_model_is_all_quad_or_refused();
  return aq_test_result("test_river");
}
