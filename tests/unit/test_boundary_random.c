/* test_boundary_random.c -- the boundary stage on random polar models (see
 * tests/unit/support/aq_randmodel.h), parsed from .aqm text: every model must
 * pass aq_boundary_check with parity, have even domains, share interface
 * nodes and keep the spacing bounds.  With parity control off, some models
 * must have odd loops (so the control is really doing something). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_randmodel.h"
#include "aq_bnd_test.h"
#include "aq_test.h"

#define NMODELS 240

int main(void) {
  double mean_lo = 1e9, mean_hi = 0, rmin = 1e9, rmax = 0;
  long parity_pts = 0, nodes = 0, odd_loops_off = 0, models_odd_off = 0;
  int nmodels = 0, rejected_total = 0, maxdom = 0, nchar_models = 0, curved_models = 0;
  int kinds[4] = {0, 0, 0, 0};
  for (uint64_t seed = 1; seed <= NMODELS; seed++) {
    aq_model *m = NULL;
    aq_diag d;
    aq_diag_clear(&d);
    int rej = 0;
    aq_status st = aq_randmodel_polar_model(seed, &m, NULL, &rej, &d);
    rejected_total += rej;
    AQ_CHECK_MSG(st == AQ_OK, "seed %llu: no valid model: line %d: %s", (unsigned long long)seed,
                 d.line, d.msg);
    if (st != AQ_OK) continue;
    aq_boundary *b = NULL;
    st = aq_boundary_build(m, NULL, &b, &d);
    AQ_CHECK_MSG(st == AQ_OK, "seed %llu: build: line %d: %s", (unsigned long long)seed, d.line, d.msg);
    if (st != AQ_OK) { aq_model_destroy(m); continue; }
    nmodels++;
    st = aq_boundary_check(b, 1, &d);
    AQ_CHECK_MSG(st == AQ_OK, "seed %llu: check: %s", (unsigned long long)seed, d.msg);
    for (int32_t dm = 0; dm < b->ndomains; dm++)
      AQ_CHECK_MSG(aq_boundary_domain_edges(b, dm) % 2 == 0, "seed %llu: domain %d odd",
                   (unsigned long long)seed, dm);
    /* interface nodes: same node index in both domains */
    int bad = aq_bnd_test_unshared_interface_nodes(b);
    AQ_CHECK_MSG(bad == 0, "seed %llu: %d interface nodes not shared", (unsigned long long)seed, bad);
    /* spacing_at agrees with the spacing stored at every segment node, and
     * eval/spacing_at work between nodes too */
    int badh = 0;
    for (int32_t v = 0; v < b->nnodes; v++) {
      if (b->seg[v] < 0) continue;
      double h = aq_boundary_spacing_at(b, b->seg[v], b->u[v]);
      badh += !(fabs(h - b->spacing[v]) <= 1e-6 * b->spacing[v]);
    }
    AQ_CHECK_MSG(badh == 0, "seed %llu: %d nodes where spacing_at disagrees", (unsigned long long)seed, badh);
    for (int32_t s = 0; s < b->nsegs; s++) {
      int32_t k0 = b->seg_node_start[s], k1 = b->seg_node_start[s + 1];
      for (int32_t k = k0 + 1; k + 2 < k1; k++) {
        int32_t v = b->seg_nodes[k], w = b->seg_nodes[k + 1];
        if (b->seg[v] != s || b->seg[w] != s) continue;
        double um = 0.5 * (b->u[v] + b->u[w]), xy[2];
        aq_boundary_eval(b, s, um, xy);
        double hv = b->spacing[v], hw = b->spacing[w], h = aq_boundary_spacing_at(b, s, um);
        double lv = hypot(xy[0] - b->xy[2 * v], xy[1] - b->xy[2 * v + 1]);
        double lw = hypot(xy[0] - b->xy[2 * w], xy[1] - b->xy[2 * w + 1]);
        badh += !(h >= fmin(hv, hw) * (1 - 1e-9) && h <= fmax(hv, hw) * (1 + 1e-9));
        badh += !(fabs(lv - lw) <= 0.2 * (lv + lw)); /* the mid parameter is near the middle */
      }
    }
    AQ_CHECK_MSG(badh == 0, "seed %llu: %d bad mid-edge evaluations", (unsigned long long)seed, badh);
    aq_spacing_stats ss = aq_boundary_spacing_stats(b);
    AQ_CHECK_MSG(ss.mean >= 0.85 && ss.mean <= 1.2 && ss.min >= 0.5 && ss.max <= 2.0,
                 "seed %llu: spacing ratio mean %g in [%g, %g]", (unsigned long long)seed, ss.mean,
                 ss.min, ss.max);
    mean_lo = fmin(mean_lo, ss.mean);
    mean_hi = fmax(mean_hi, ss.mean);
    rmin = fmin(rmin, ss.min);
    rmax = fmax(rmax, ss.max);
    for (int32_t s = 0; s < b->nsegs; s++) parity_pts += b->seg_parity_points[s];
    /* loop_parity_points agree with seg_parity_points */
    long lp = 0, sp2 = 0;
    for (int32_t l = 0; l < b->nloops; l++) lp += b->loop_parity_points[l];
    for (int32_t s = 0; s < b->nsegs; s++) sp2 += b->seg_parity_points[s] * (b->seg_right[s] >= 0 ? 2 : 1);
    AQ_CHECK(lp == sp2);
    for (int32_t l = 0; l < b->nloops; l++) kinds[b->loop_kind[l]]++;
    nodes += b->nnodes;
    if (b->ndomains > maxdom) maxdom = b->ndomains;
    nchar_models += b->nchar > 0;
    int curved = 0;
    for (int32_t s = 0; s < b->nsegs; s++) curved |= b->seg_curved[s];
    curved_models += curved;

    /* parity control off: still a valid boundary, but loops may be odd */
    aq_boundary_opts off = aq_boundary_opts_default();
    off.parity_control = 0;
    aq_boundary *b0 = NULL;
    st = aq_boundary_build(m, &off, &b0, &d);
    AQ_CHECK(st == AQ_OK);
    if (b0) {
      AQ_CHECK(aq_boundary_check(b0, 0, &d) == AQ_OK);
      int odd = 0;
      for (int32_t l = 0; l < b0->nloops; l++) odd += (b0->loop_start[l + 1] - b0->loop_start[l]) & 1;
      odd_loops_off += odd;
      models_odd_off += odd > 0;
      if (odd) AQ_CHECK(aq_boundary_check(b0, 1, &d) != AQ_OK);
      /* control adds exactly its parity points */
      long added = 0;
      for (int32_t s = 0; s < b->nsegs; s++) added += b->seg_parity_points[s];
      AQ_CHECK(b->nedges - b0->nedges == added);
      aq_boundary_destroy(b0);
    }
    aq_boundary_destroy(b);
    aq_model_destroy(m);
  }
  printf("random models: %d built (%d generated texts rejected by the parser), up to %d domains, "
         "%d with characteristic points, %d with curves, %ld nodes in all\n",
         nmodels, rejected_total, maxdom, nchar_models, curved_models, nodes);
  printf("loop kinds: special %d, common1 %d, common2 %d, common3 %d\n", kinds[0], kinds[1], kinds[2],
         kinds[3]);
  printf("spacing ratio: mean in [%.3f, %.3f], edges in [%.3f, %.3f]\n", mean_lo, mean_hi, rmin, rmax);
  printf("parity points: %ld in all; without control %ld odd loops in %ld models\n", parity_pts,
         odd_loops_off, models_odd_off);
  AQ_CHECK(nmodels >= 200);
  AQ_CHECK(models_odd_off > 0);
  AQ_CHECK(nchar_models > 0 && curved_models > 0);
  return aq_test_result("test_boundary_random");
}
