/* fuzz_pipeline2d.c -- libFuzzer target: model text -> the whole 2D
 * pipeline (boundary, triangles, quads, coverage) and the rivers.  A model
 * the reader accepts must mesh or fail with a message; AQ_ERR_INTERNAL
 * (a checker found a broken invariant) counts as a crash, like ASan's and
 * UBSan's reports. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_pipeline2d.h"

/* Models whose mesh would be large are skipped so that one input stays
 * well under a second under the sanitizers: the bound is the bounding
 * box's area over the smallest spacing squared (about the triangle count). */
#define FUZZ_MAX_CELLS 20000.0

static int small_enough(const aq_model *m) {
  if (m->npoints == 0) return 1;
  double x0 = m->point_xy[0], x1 = x0, y0 = m->point_xy[1], y1 = y0, h = m->point_spacing[0];
  for (int32_t i = 1; i < m->npoints; i++) {
    double x = m->point_xy[2 * i], y = m->point_xy[2 * i + 1];
    x0 = x < x0 ? x : x0; x1 = x > x1 ? x : x1;
    y0 = y < y0 ? y : y0; y1 = y > y1 ? y : y1;
    h = m->point_spacing[i] < h ? m->point_spacing[i] : h;
  }
  double span = (x1 - x0) > (y1 - y0) ? (x1 - x0) : (y1 - y0);
  /* also counts the boundary: a long thin box has few cells but many edges */
  return h > 0 && span / h < FUZZ_MAX_CELLS && (x1 - x0) * (y1 - y0) / (h * h) < FUZZ_MAX_CELLS;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  char *text = malloc(size + 1);
  if (!text) return 0;
  memcpy(text, data, size);
  text[size] = '\0';
  aq_model *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  if (aq_model_parse(text, "fuzz.aqm", &m, &d) == AQ_OK && small_enough(m)) {
    aq_pipeline2d p;
    memset(&p, 0, sizeof p);
    aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
    aq_status s = aq_pipeline2d_run(m, &o, &p, &d);
    aq_rivers r;
    memset(&r, 0, sizeof r);
    if (s == AQ_OK && m->nrivers > 0) s = aq_pipeline2d_rivers(m, &p, &r, &d);
    if (s == AQ_ERR_INTERNAL || (s != AQ_OK && !d.msg[0])) abort();
    aq_rivers_free(&r);
    aq_pipeline2d_free(&p);
  }
  aq_model_destroy(m);
  free(text);
  return 0;
}
