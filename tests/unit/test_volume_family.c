/* test_volume_family.c -- the TetGen volume check on a generated family of
 * layered models (tests/unit/support/aq_layered_model.h): planes, thin
 * layers down to 1e-6, crossing surfaces with min-thickness and pinch-outs,
 * rasters, rivers shared, split and with a width.  Every model is meshed by
 * the library pipeline as the aqmesh program does it, and
 * aq_pipeline3d_check_volume must hold its bound (1e-9 planar, 1e-6 with
 * rasters) per material and in total.
 *
 * Usage: test_volume_family [FIRST [COUNT]] (default: models 0..179). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_layered_model.h"
#include "aq_test.h"
#include "aq_model.h"
#include "aq_pipeline2d.h"
#include "aq_pipeline3d.h"

static double worst[AQ_LM_NSTYLES];
static int count[AQ_LM_NSTYLES];
/* What the family made the check go through. */
static int64_t nwelded, nonmanifold, ncavities, multipiece, nmodels;

static void remove_dir(const char *dir) {
  char p[1100];
  snprintf(p, sizeof p, "%s/model.aqm", dir);
  remove(p);
  for (int k = 0; k < 8; k++) {
    snprintf(p, sizeof p, "%s/s%d.asc", dir, k);
    remove(p);
  }
  rmdir(dir);
}

/* Mesh model `seed` and hold the check to its bound. */
static void run_model(uint64_t seed) {
  char dir[] = "/tmp/aq_test_volfam_XXXXXX", path[1100];
  if (!mkdtemp(dir)) {
    AQ_CHECK(!"mkdtemp");
    return;
  }
  aq_lm_info in;
  AQ_CHECK(aq_layered_model_write(seed, dir, &in) == 0);
  snprintf(path, sizeof path, "%s/model.aqm", dir);
  aq_diag d;
  memset(&d, 0, sizeof d);
  aq_model *md = NULL;
  aq_pipeline2d p2;
  aq_rivers rv;
  aq_pipeline3d p3;
  aq_volume_check *vc = NULL;
  memset(&p2, 0, sizeof p2);
  memset(&rv, 0, sizeof rv);
  memset(&p3, 0, sizeof p3);
  const char *stage = "read";
  aq_status s = aq_model_read(path, &md, &d);
  if (s == AQ_OK) stage = "2d", s = aq_pipeline2d_run(md, NULL, &p2, &d);
  if (s == AQ_OK && md->nrivers > 0) stage = "rivers", s = aq_pipeline2d_rivers(md, &p2, &rv, &d);
  if (s == AQ_OK)
    stage = "3d", s = aq_pipeline3d_run(&p2, md->nrivers > 0 ? &rv : NULL, NULL, &p3, &d);
  double bound = 0;
  if (s == AQ_OK) stage = "volume", s = aq_pipeline3d_check_volume(&p3, p2.model, &vc, &bound, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    aq_pipeline2d_free(&p2);
    aq_rivers_free(&rv);
    aq_pipeline3d_free(&p3);
    aq_model_destroy(md);
    remove_dir(dir);
    return;
  }
  AQ_CHECK_MSG(s == AQ_OK, "model %llu (%s, geometry %d, split %d, width %d, %s, %d layers): %s: %s",
               (unsigned long long)seed, aq_layered_model_style(in.style), in.geometry, in.split,
               in.width, in.tri ? "tri" : "quad", in.nlayers, stage, d.msg);
  if (vc) {
    double e = vc->total_rel_error;
    for (int32_t i = 0; i < vc->nmaterials; i++)
      if (vc->rel_error[i] > e) e = vc->rel_error[i];
    AQ_CHECK(bound == (in.raster ? 1e-6 : 1e-9));
    if (e > worst[in.style]) worst[in.style] = e;
    count[in.style]++;
    nwelded += vc->nwelded;
    nonmanifold += vc->nonmanifold_edges;
    ncavities += vc->ncavities;
    for (int32_t i = 0; i < vc->nmaterials; i++) multipiece += vc->pieces[i] > 1;
  }
  if (s != AQ_OK) { /* keep the model to look at */
    fprintf(stderr, "  kept in %s\n", dir);
    dir[0] = 0;
  }
  aq_volume_check_destroy(vc);
  aq_pipeline2d_free(&p2);
  aq_rivers_free(&rv);
  aq_pipeline3d_free(&p3);
  aq_model_destroy(md);
  if (dir[0]) remove_dir(dir);
}

int main(int argc, char **argv) {
  uint64_t first = argc > 1 ? strtoull(argv[1], NULL, 10) : 0;
  uint64_t n = argc > 2 ? strtoull(argv[2], NULL, 10) : 180;
  for (uint64_t k = first; k < first + n; k++) run_model(k);
  for (int st = 0; st < AQ_LM_NSTYLES; st++) {
    fprintf(stderr, "test_volume_family: %-11s %3d models, worst relative error %.2e\n",
            aq_layered_model_style(st), count[st], worst[st]);
    nmodels += count[st];
  }
  fprintf(stderr, "test_volume_family: %lld nodes welded, %lld non-manifold edges, %lld "
          "cavities, %lld regions in several pieces\n", (long long)nwelded,
          (long long)nonmanifold, (long long)ncavities, (long long)multipiece);
  if (nmodels > 0 && argc <= 1) { /* the default family reaches the paths of the check
                                   * (welding: only meshes with coincident nodes) */
    AQ_CHECK(nmodels >= 100);
    AQ_CHECK(nonmanifold > 0 && ncavities > 0 && multipiece > 0);
  }
  return aq_test_result("test_volume_family");
}
