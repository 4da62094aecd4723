/* test_metamorphic.c -- the same model written another way, moved or
 * scaled, meshes whole, valid and nearly the same (issue 14).
 *
 * Over 200 models (the generated families but the large graded one, and
 * the examples), each variant of
 * aq_meta.h is meshed through the program's pipeline in quad and in tri
 * mode.  Every run must succeed, which means the pipeline's own checks
 * passed: parity, all-quad, conformity and the coverage oracle against
 * the variant's model.  Per domain (matched by name), the element count
 * must stay within 2% (or 2 elements) of the original's for a variant
 * that writes the model another way, and within 0.5% (or 1 element) for
 * one that moves or scales it.  Quad meshes of every variant are held to
 * the quality targets of test_quad.
 *
 * test_metamorphic [--polar N] [SHARD NSHARDS]
 *   --polar N       N polar models instead of 12 (the largest family; for
 *                   wider sweeps by hand)
 *   SHARD NSHARDS   only the models i with i % NSHARDS == SHARD (ctest
 *                   runs the sweep as four shards, label "sweep", so both
 *                   cores work on it)
 */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "aq_meta.h"
#include "aq_pipeline2d.h"
#include "aq_quad_test.h"
#include "aq_randmodel.h"
#include "aq_test.h"

typedef struct variant {
  const char *name;
  aq_meta_kind kind;
  double a, b;
  int moved; /* 1: translation or scale, the tight bound */
} variant;

static const variant VARIANTS[] = {
    {"rotate", AQ_META_ROTATE, 0, 0, 0},        {"reverse", AQ_META_REVERSE, 0, 0, 0},
    {"renumber", AQ_META_RENUMBER, 0, 0, 0},    {"reorder", AQ_META_REORDER, 0, 0, 0},
    {"chain", AQ_META_CHAIN, 0, 0, 0},          {"shift+1e6", AQ_META_TRANSLATE, 1e6, -5e6, 1},
    {"shift-3e5", AQ_META_TRANSLATE, -3e5, 2.7e6, 1}, {"scale1e-3", AQ_META_SCALE, 1e-3, 0, 1},
    {"scale1e3", AQ_META_SCALE, 1e3, 0, 1},
};
enum { NVAR = sizeof VARIANTS / sizeof VARIANTS[0] };

/* Per-variant worst figures, printed at the end. */
typedef struct worst {
  int runs, failed;
  double count_rel;   /* largest relative count difference       */
  int count_abs;      /* largest absolute count difference       */
  double cover;       /* largest coverage area error             */
  double sj_min, sj_mean, ge05, ang, irr, grow;
} worst;

typedef struct result {
  int ok;
  int32_t nd;
  char **names;
  int32_t *count;
  aq_quad_stats q;
  double grow, cover;
} result;

static void result_free(result *r) {
  for (int32_t i = 0; i < r->nd; i++) free(r->names[i]);
  free(r->names);
  free(r->count);
  memset(r, 0, sizeof *r);
}

static result mesh(const char *name, const char *text, int elements, char *err, size_t nerr) {
  result r;
  memset(&r, 0, sizeof r);
  aq_model *src = NULL;
  aq_pipeline2d p;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_test_mesh_text(name, text, elements, &src, &p, &d);
  if (s) {
    snprintf(err, nerr, "%s", d.msg);
  } else {
    r.ok = 1;
    r.nd = p.mesh->ndomains;
    r.names = calloc((size_t)r.nd, sizeof *r.names);
    r.count = calloc((size_t)r.nd, sizeof *r.count);
    for (int32_t i = 0; r.names && r.count && i < r.nd; i++) r.names[i] = strdup(p.model->domain_name[i]);
    for (int32_t e = 0; r.count && e < p.mesh->nelems; e++) r.count[p.mesh->elem_domain[e]]++;
    if (elements == AQ_ELEM_QUAD) aq_quad_quality(p.mesh, -1, &r.q);
    r.grow = (double)p.mesh->nnodes / p.tri_nodes_total - 1.0;
    r.cover = p.coverage.max_rel_error;
  }
  aq_pipeline2d_free(&p);
  aq_model_destroy(src);
  return r;
}

static void compare(const char *name, const variant *v, int elements, const result *o,
                    const result *r, worst *w) {
  double rel = v->moved ? 0.005 : 0.02;
  int abs_ok = v->moved ? 1 : 2;
  AQ_CHECK_MSG(o->nd == r->nd, "%s %s: %d domains, original %d", name, v->name, (int)r->nd, (int)o->nd);
  for (int32_t i = 0; i < o->nd && o->nd == r->nd; i++) {
    int32_t j = 0;
    while (j < r->nd && strcmp(r->names[j], o->names[i])) j++;
    /* a junction's filled domain is named after its point id, which a
     * renumbering changes: such domains keep their place in the list */
    if (j == r->nd && !strncmp(o->names[i], "junction_", 9)) j = i;
    int diff = abs(r->count[j] - o->count[i]);
    double drel = (double)diff / o->count[i];
    if (diff > w->count_abs) w->count_abs = diff;
    if (drel > w->count_rel) w->count_rel = drel;
    AQ_CHECK_MSG(diff <= abs_ok || drel <= rel, "%s %s (%s) domain %s: %d elements, original %d (%.2f%%)",
                 name, v->name, elements == AQ_ELEM_QUAD ? "quad" : "tri", o->names[i],
                 (int)r->count[j], (int)o->count[i], 100.0 * drel);
  }
}

static void quality(const result *r, worst *w) {
  if (w->runs == 1 || r->q.sj_min < w->sj_min) w->sj_min = r->q.sj_min;
  if (w->runs == 1 || r->q.sj_mean < w->sj_mean) w->sj_mean = r->q.sj_mean;
  if (w->runs == 1 || r->q.sj_ge_0_5 < w->ge05) w->ge05 = r->q.sj_ge_0_5;
  if (r->q.max_angle_deg > w->ang) w->ang = r->q.max_angle_deg;
  if (r->q.irregular_share > w->irr) w->irr = r->q.irregular_share;
  if (r->grow > w->grow) w->grow = r->grow;
}

/* One base model: the original and all its variants, in both modes. */
static void sweep(const char *name, const char *text, uint64_t seed, worst *wq, worst *wt) {
  char err[1200];
  for (int el = 0; el < 2; el++) {
    int elements = el ? AQ_ELEM_TRI : AQ_ELEM_QUAD;
    worst *W = el ? wt : wq;
    result o = mesh(name, text, elements, err, sizeof err);
    AQ_CHECK_MSG(o.ok, "%s (%s): %s", name, el ? "tri" : "quad", err);
    if (!o.ok) continue;
    for (int k = 0; k < NVAR; k++) {
      const variant *v = &VARIANTS[k];
      char *vt = aq_meta_variant(text, v->kind, seed * 31 + (uint64_t)k, v->a, v->b);
      AQ_CHECK(vt != NULL);
      if (!vt) continue;
      result r = mesh(name, vt, elements, err, sizeof err);
      worst *w = &W[k];
      w->runs++;
      if (!r.ok) w->failed++;
      AQ_CHECK_MSG(r.ok, "%s %s (%s): %s", name, v->name, el ? "tri" : "quad", err);
      if (r.ok) {
        compare(name, v, elements, &o, &r, w);
        if (r.cover > w->cover) w->cover = r.cover;
        if (!el) quality(&r, w);
      }
      result_free(&r);
      free(vt);
    }
    result_free(&o);
  }
}

static void targets(const char *what, const worst *w) {
  const aq_quad_worst q = {w->sj_min, w->sj_mean, w->ge05, w->ang, w->irr, w->grow};
  aq_quad_test_targets(what, &q);
}

/* the examples, and the regression models of the lost-loop-point defect */
static const char *FILES[] = {AQ_EXAMPLES_DIR "/basin.aqm", AQ_EXAMPLES_DIR "/two_domains.aqm",
                              AQ_EXAMPLES_DIR "/three_reaches.aqm",
                              AQ_EXAMPLES_DIR "/three_reaches_width.aqm",
                              AQ_TEST_DATA "/models/nest.aqm",
                              AQ_TEST_DATA "/models/thin_strip_rotated.aqm",
                              AQ_TEST_DATA "/models/triangle_after_square.aqm"};
enum { NFILES = sizeof FILES / sizeof FILES[0] };

int main(int argc, char **argv) {
  int npolar = 12, shard = 0, nshards = 1, npos = 0;
  for (int i = 1; i < argc; i++) {
    if (!strcmp(argv[i], "--polar") && i + 1 < argc) npolar = atoi(argv[++i]);
    else if (npos == 0) shard = atoi(argv[i]), npos++;
    else if (npos == 1) nshards = atoi(argv[i]), npos++;
  }
  if (npos != 2 || nshards < 1 || shard < 0 || shard >= nshards) shard = 0, nshards = 1;
  worst wq[NVAR], wt[NVAR];
  memset(wq, 0, sizeof wq);
  memset(wt, 0, sizeof wt);
  int nmodels = 0, nfam = 32;
  int idx = 0; /* model index over files and generated models, for the shards */
  for (int i = 0; i < NFILES; i++) {
    if (idx++ % nshards != shard) continue;
    char *t = aq_test_read_file(FILES[i]);
    AQ_CHECK_MSG(t != NULL, "cannot read %s", FILES[i]);
    const char *base = strrchr(FILES[i], '/');
    if (t) sweep(base ? base + 1 : FILES[i], t, (uint64_t)i, wq, wt), nmodels++;
    free(t);
  }
  for (int i = 0; i < npolar + 6 * nfam; i++) {
    if (idx++ % nshards != shard) continue;
    uint64_t seed = 5000 + (uint64_t)i;
    int fam = i < npolar ? -1 : (i - npolar) / nfam;
    char *t = NULL, name[64];
    t = aq_randmodel_family(fam, seed); /* (families -1 to 5: all but the big grid and graded) */
    snprintf(name, sizeof name, "family%d-seed%d", fam, (int)seed);
    AQ_CHECK(t != NULL);
    if (!t) continue;
    /* the generator's own retry rule: a text the parser refuses is not a model */
    aq_model *chk = NULL;
    aq_diag d;
    if (aq_model_parse(t, name, &chk, &d) == AQ_OK) sweep(name, t, seed, wq, wt), nmodels++;
    aq_model_destroy(chk);
    free(t);
  }
  printf("%d models (shard %d of %d of %d), %d variants each, quad and tri\n", nmodels, shard + 1,
         nshards, idx, NVAR);
  printf("%-10s %5s %5s %9s %6s %9s | quad: sj min  mean  >=.5   angle  irr    growth\n",
         "variant", "runs", "fail", "count%", "count", "coverage");
  for (int k = 0; k < NVAR; k++) {
    const worst *q = &wq[k], *t = &wt[k];
    printf("%-10s %5d %5d %8.2f%% %6d %9.1e |       %.3f %.3f %.4f %5.1f %.3f %+.2f%%\n",
           VARIANTS[k].name, q->runs + t->runs, q->failed + t->failed,
           100.0 * fmax(q->count_rel, t->count_rel), q->count_abs > t->count_abs ? q->count_abs : t->count_abs,
           fmax(q->cover, t->cover), q->sj_min, q->sj_mean, q->ge05, q->ang, q->irr, 100.0 * q->grow);
    targets(VARIANTS[k].name, q);
  }
  AQ_CHECK_MSG(idx >= 200 && nmodels * nshards >= idx - nshards, "only %d of %d models", nmodels, idx);
  return aq_test_result("test_metamorphic");
}
