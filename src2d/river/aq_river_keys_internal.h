/* aq_river_keys_internal.h -- sorted 64-bit edge keys, shared by the
 * river folder's files: the width transformation's width edges, the
 * split's river edges and the oracle's model edges are each a sorted
 * array of keys looked up by binary search.  Private to src2d/river. */
#ifndef AQ_RIVER_KEYS_INTERNAL_H
#define AQ_RIVER_KEYS_INTERNAL_H

#include <stdint.h>

/* Undirected edge key: lo | hi << 32. */
static inline uint64_t rv_undirected_key(int32_t a, int32_t b) {
  uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
  return ((uint64_t)hi << 32) | lo;
}

/* Directed edge key p -> q: q | p << 32. */
static inline uint64_t rv_directed_key(int32_t p, int32_t q) {
  return ((uint64_t)(uint32_t)p << 32) | (uint32_t)q;
}

/* qsort order of keys, ascending. */
static inline int rv_cmp_key(const void *a, const void *b) {
  uint64_t x = *(const uint64_t *)a, y = *(const uint64_t *)b;
  return (x > y) - (x < y);
}

/* Index of k in keys[0..n-1] (ascending), or -1. */
static inline int32_t rv_find_key(const uint64_t *keys, int32_t n, uint64_t k) {
  int32_t lo = 0, hi = n;
  while (lo < hi) {
    int32_t mid = (lo + hi) / 2;
    if (keys[mid] < k) lo = mid + 1;
    else hi = mid;
  }
  return lo < n && keys[lo] == k ? lo : -1;
}

#endif
