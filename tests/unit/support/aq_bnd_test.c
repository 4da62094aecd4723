/* aq_bnd_test.c -- boundary checks shared by the boundary tests. */
#include "aq_bnd_test.h"

#include <stdlib.h>

int aq_bnd_test_unshared_interface_nodes(const aq_boundary *b) {
  size_t nd = (size_t)b->ndomains;
  unsigned char *in = calloc((size_t)b->nnodes * nd + 1, 1);
  if (!in) return -1;
  for (int32_t dm = 0; dm < b->ndomains; dm++)
    for (int32_t l = b->domain_loop_start[dm]; l < b->domain_loop_start[dm + 1]; l++)
      for (int32_t k = b->loop_start[l]; k < b->loop_start[l + 1]; k++)
        in[(size_t)b->loop_nodes[k] * nd + (size_t)dm] = 1;
  int bad = 0;
  for (int32_t s = 0; s < b->nsegs; s++) {
    if (b->seg_right[s] < 0) continue;
    for (int32_t k = b->seg_node_start[s]; k < b->seg_node_start[s + 1]; k++) {
      size_t v = (size_t)b->seg_nodes[k];
      bad += !in[v * nd + (size_t)b->seg_left[s]] || !in[v * nd + (size_t)b->seg_right[s]];
    }
  }
  free(in);
  return bad;
}
