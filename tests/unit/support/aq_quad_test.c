/* aq_quad_test.c -- helpers shared by the quad-stage tests. */
#include "aq_quad_test.h"

#include <stdlib.h>
#include <string.h>

#include "aq_quad_mesh_internal.h"
#include "aq_quad_tuning.h"
#include "aq_test.h"

long aq_quad_test_valence_cost(const aq_mesh2d *m) {
  int32_t *val = malloc(sizeof(int32_t) * ((size_t)m->nnodes + 1));
  int8_t *ideal = malloc((size_t)m->nnodes + 1);
  long c = -1;
  if (val && ideal && aq_q_valences(m, val, ideal) == AQ_OK) {
    c = 0;
    for (int32_t v = 0; v < m->nnodes; v++) c += aq_q_valence_cost(m, v, val[v], ideal[v]);
  }
  free(val);
  free(ideal);
  return c;
}

/* The targets are those of aq_quad_tuning.h (AQ_QUAD_TARGET_*). */
void aq_quad_test_targets(const char *what, const aq_quad_worst *w) {
  AQ_CHECK_MSG(w->sj_min >= AQ_QUAD_TARGET_SJ_MIN, "%s: worst sj_min %.6f < %.2f", what, w->sj_min,
               AQ_QUAD_TARGET_SJ_MIN);
  AQ_CHECK_MSG(w->sj_mean >= AQ_QUAD_TARGET_SJ_MEAN, "%s: worst sj_mean %.4f < %.2f", what, w->sj_mean,
               AQ_QUAD_TARGET_SJ_MEAN);
  AQ_CHECK_MSG(w->ge05 >= AQ_QUAD_TARGET_GOOD_SHARE, "%s: worst share >= %.1f %.4f < %.2f", what,
               AQ_QUAD_GOOD_SJ, w->ge05, AQ_QUAD_TARGET_GOOD_SHARE);
  AQ_CHECK_MSG(w->angle <= AQ_QUAD_TARGET_MAX_ANGLE, "%s: largest angle %.1f > %.1f", what, w->angle,
               AQ_QUAD_TARGET_MAX_ANGLE);
  AQ_CHECK_MSG(w->irr <= AQ_QUAD_TARGET_IRREGULAR, "%s: irregular share %.3f > %.2f", what, w->irr,
               AQ_QUAD_TARGET_IRREGULAR);
  AQ_CHECK_MSG(w->grow <= AQ_QUAD_TARGET_NODE_GROWTH, "%s: node growth %.2f%% > %.0f%%", what,
               100.0 * w->grow, 100.0 * AQ_QUAD_TARGET_NODE_GROWTH);
}

aq_status aq_test_mesh_text(const char *name, const char *text, int elements, aq_model **src,
                            aq_pipeline2d *p, aq_diag *d) {
  aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
  o.elements = elements;
  return aq_test_mesh_text_opts(name, text, &o, src, p, d);
}

aq_status aq_test_mesh_text_opts(const char *name, const char *text, const aq_pipeline2d_opts *o,
                                 aq_model **src, aq_pipeline2d *p, aq_diag *d) {
  memset(p, 0, sizeof *p);
  *src = NULL;
  aq_status s = aq_model_parse(text, name, src, d);
  if (s) return s;
  return aq_pipeline2d_run(*src, o, p, d);
}

aq_status aq_test_mesh_text_checked(const char *name, const char *text, const aq_pipeline2d_opts *o,
                                    aq_model **src, aq_pipeline2d *p) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_test_mesh_text_opts(name, text, o, src, p, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s (%s, feature size %s, %d threads): %s", name,
               o->elements == AQ_ELEM_TRI ? "tri" : "quad", o->feature_size ? "on" : "off", o->threads, d.msg);
  return s;
}
