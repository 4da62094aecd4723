/* aq_layer_fixture.h -- hand-made layer stacks for the layers/extrude
 * tests: an aq_model whose surface and layer arrays point into the
 * fixture itself (nothing to free; names are the caller's strings). */
#ifndef AQ_LAYER_FIXTURE_H
#define AQ_LAYER_FIXTURE_H

#include "aq_model.h"

#define AQ_LFX_MAX 8 /* surfaces and layers at most */

typedef struct aq_lfx {
  aq_model m; /* only the surface, layer and option fields are set */
  char *sname[AQ_LFX_MAX], *lname[AQ_LFX_MAX], *spath[AQ_LFX_MAX];
  aq_surface_kind kind[AQ_LFX_MAX];
  double param[3 * AQ_LFX_MAX];
  int32_t sline[AQ_LFX_MAX], top[AQ_LFX_MAX], bot[AQ_LFX_MAX], nsub[AQ_LFX_MAX],
      mat[AQ_LFX_MAX], lline[AQ_LFX_MAX];
  uint8_t matdom[AQ_LFX_MAX];
  int32_t dmat[AQ_LFX_MAX]; /* domains 0..AQ_LFX_MAX-1 (the hand meshes' ids), material 0 */
} aq_lfx;

/* Empty stack of model "hand.aqm". */
void aq_lfx_init(aq_lfx *F);
/* Add a surface (parameters as aq_model's surface_param); its index. */
int aq_lfx_surface(aq_lfx *F, char *name, aq_surface_kind k, double a, double b, double c);
/* Add a layer between surfaces top and bot. */
void aq_lfx_layer(aq_lfx *F, char *name, int top, int bot, int nsub, int mat);

#endif
