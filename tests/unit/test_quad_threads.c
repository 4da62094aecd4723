/* test_quad_threads.c -- the 2D pipeline gives the same mesh bit for bit
 * on 1, 2 and 3 threads (issue 19): the quad stage smooths the domains
 * side by side (aq_quad_smooth.c), and the order of its visits must stay
 * the plain one's whatever the thread count.
 *
 * Random multi-domain models (polar: 2 to 40 domains with rings, holes,
 * wells and rivers; grids 4 x 4 and 6 x 6), meshed in
 * quad mode with each thread count: node and element counts, every
 * coordinate, the connectivity and the element domains must be equal
 * (memcmp).  So that the comparison sees domains really smoothed side by
 * side, at least a few models must be large enough that a run of visits
 * between two shared ones is split by domains (AQ_SMOOTH_PAR_MIN_NODES
 * interior nodes in one run at the least). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_pipeline2d.h"
#include "aq_quad_test.h"
#include "aq_quad_tuning.h"
#include "aq_randmodel.h"
#include "aq_test.h"

/* Mesh text with `threads`; NULL on failure (reported). */
static aq_mesh2d *mesh_with(const char *what, const char *text, int threads, aq_pipeline2d *p,
                            aq_model **src) {
  aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
  o.elements = AQ_ELEM_QUAD;
  o.threads = threads;
  return aq_test_mesh_text_checked(what, text, &o, src, p) == AQ_OK ? p->mesh : NULL;
}

static int same_mesh(const aq_mesh2d *a, const aq_mesh2d *b) {
  if (a->nnodes != b->nnodes || a->nelems != b->nelems || a->ndomains != b->ndomains) return 0;
  return !memcmp(a->xy, b->xy, sizeof(double) * 2 * (size_t)a->nnodes) &&
         !memcmp(a->conn, b->conn, sizeof(int32_t) * 4 * (size_t)a->nelems) &&
         !memcmp(a->elem_domain, b->elem_domain, sizeof(int32_t) * (size_t)a->nelems);
}

int main(void) {
  static const int families[] = {-1, -1, -1, -1, -1, -1, 4, 6};
  int large = 0, compared = 0;
  for (size_t i = 0; i < sizeof families / sizeof families[0]; i++) {
    uint64_t seed = 101 + 7 * (uint64_t)i;
    char *text = aq_randmodel_family(families[i], seed);
    AQ_CHECK_MSG(text != NULL, "family %d seed %llu: no model", families[i], (unsigned long long)seed);
    if (!text) continue;
    char what[64];
    snprintf(what, sizeof what, "family %d seed %llu", families[i], (unsigned long long)seed);
    aq_pipeline2d p1;
    aq_model *s1 = NULL;
    aq_mesh2d *m1 = mesh_with(what, text, 1, &p1, &s1);
    for (int t = 2; t <= 3 && m1; t++) {
      aq_pipeline2d pt;
      aq_model *st = NULL;
      aq_mesh2d *mt = mesh_with(what, text, t, &pt, &st);
      if (mt) {
        compared++;
        AQ_CHECK_MSG(same_mesh(m1, mt), "%s: the mesh on %d threads differs from the one on 1 (%d/%d nodes, %d/%d quads)",
                     what, t, (int)m1->nnodes, (int)mt->nnodes, (int)m1->nelems, (int)mt->nelems);
      }
      aq_pipeline2d_free(&pt);
      aq_model_destroy(st);
    }
    if (m1) printf("%-24s %2d domains %7d nodes %7d quads\n", what, (int)m1->ndomains, (int)m1->nnodes,
                   (int)m1->nelems);
    if (m1 && m1->ndomains >= 2 && m1->nnodes - m1->nbnodes >= 4 * AQ_SMOOTH_PAR_MIN_NODES) large++;
    aq_pipeline2d_free(&p1);
    aq_model_destroy(s1);
    free(text);
  }
  AQ_CHECK_MSG(compared >= 12, "only %d comparisons", compared);
  AQ_CHECK_MSG(large >= 3, "only %d models large enough to smooth domains side by side", large);
  printf("test_quad_threads: %d comparisons, %d models large enough for domains side by side\n", compared,
         large);
  return aq_test_result("test_quad_threads");
}
