/* aq_model_hash.c -- the small open-addressing hash map of the model
 * reader (point ids, edges); see aq_model_priv.h. */
#include <stdlib.h>

#include "aq_model_priv.h"

static uint64_t hmix(uint64_t k) {
  k ^= k >> 33;
  k *= 0xff51afd7ed558ccdULL;
  k ^= k >> 33;
  k *= 0xc4ceb9fe1a85ec53ULL;
  k ^= k >> 33;
  return k;
}

aq_status aq_hmap_init(aq_hmap *h, size_t expect) {
  size_t cap = 16;
  while (cap < 2 * expect + 2) cap *= 2;
  h->keys = malloc(cap * sizeof *h->keys);
  h->vals = malloc(cap * sizeof *h->vals);
  h->cap = cap;
  h->n = 0;
  if (!h->keys || !h->vals) {
    aq_hmap_free(h);
    return AQ_ERR_NOMEM;
  }
  for (size_t i = 0; i < cap; i++) h->vals[i] = -1;
  return AQ_OK;
}

void aq_hmap_free(aq_hmap *h) {
  free(h->keys);
  free(h->vals);
  h->keys = NULL;
  h->vals = NULL;
  h->cap = h->n = 0;
}

int32_t aq_hmap_get(const aq_hmap *h, uint64_t key) {
  if (!h->cap) return -1;
  size_t mask = h->cap - 1, i = (size_t)hmix(key) & mask;
  while (h->vals[i] >= 0) {
    if (h->keys[i] == key) return h->vals[i];
    i = (i + 1) & mask;
  }
  return -1;
}

aq_status aq_hmap_put(aq_hmap *h, uint64_t key, int32_t val, int32_t *old) {
  if (2 * (h->n + 1) > h->cap) { /* grow to keep the load under 1/2 */
    aq_hmap bigger;
    if (aq_hmap_init(&bigger, h->cap) != AQ_OK) return AQ_ERR_NOMEM;
    for (size_t i = 0; i < h->cap; i++)
      if (h->vals[i] >= 0) aq_hmap_put(&bigger, h->keys[i], h->vals[i], NULL);
    aq_hmap_free(h);
    *h = bigger;
  }
  size_t mask = h->cap - 1, i = (size_t)hmix(key) & mask;
  while (h->vals[i] >= 0) {
    if (h->keys[i] == key) {
      if (old) *old = h->vals[i];
      return AQ_OK;
    }
    i = (i + 1) & mask;
  }
  h->keys[i] = key;
  h->vals[i] = val;
  h->n++;
  if (old) *old = -1;
  return AQ_OK;
}

