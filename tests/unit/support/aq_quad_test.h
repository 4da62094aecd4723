/* aq_quad_test.h -- helpers shared by the quad-stage tests. */
#ifndef AQ_QUAD_TEST_H
#define AQ_QUAD_TEST_H

#include "aq_pipeline2d.h"
#include "aq_types.h"

/* Sum over the nodes of m of the clean-up's valence cost
 * (aq_q_valence_cost, half units); -1 if out of memory. */
long aq_quad_test_valence_cost(const aq_mesh2d *m);

/* The worst quality figures over a set of quad meshes. */
typedef struct aq_quad_worst {
  double sj_min;   /* smallest scaled Jacobian                    */
  double sj_mean;  /* smallest per-mesh mean                      */
  double ge05;     /* smallest share of quads with sj >= 0.5       */
  double angle;    /* largest interior angle, degrees             */
  double irr;      /* largest share of irregular interior nodes    */
  double grow;     /* largest node growth over the triangle mesh   */
} aq_quad_worst;

/* Assert the project's quality targets on a set (AQ_CHECK_MSG, named
 * `what`): AQ_QUAD_TARGET_* of aq_quad_tuning.h (sj min, worst mean,
 * share of good quads, largest angle, irregular share, node growth: the
 * clean-up gives back what the templates of leftover triangles add). */
void aq_quad_test_targets(const char *what, const aq_quad_worst *w);

/* Parse model `text` (named `name` in messages) and run the program's 2D
 * pipeline on it with elements (aq_elements).  Out: *src and *p, which
 * the caller frees in every case (aq_model_destroy, aq_pipeline2d_free);
 * d names what failed. */
aq_status aq_test_mesh_text(const char *name, const char *text, int elements, aq_model **src,
                            aq_pipeline2d *p, aq_diag *d);

/* The same with the pipeline's options o (e.g. the feature size off). */
aq_status aq_test_mesh_text_opts(const char *name, const char *text, const aq_pipeline2d_opts *o,
                                 aq_model **src, aq_pipeline2d *p, aq_diag *d);

/* aq_test_mesh_text_opts with a failure a failed check (AQ_CHECK_MSG:
 * name, the elements, the feature-size mode, the threads and d's
 * message).  Out as there. */
aq_status aq_test_mesh_text_checked(const char *name, const char *text, const aq_pipeline2d_opts *o,
                                    aq_model **src, aq_pipeline2d *p);

#endif /* AQ_QUAD_TEST_H */
