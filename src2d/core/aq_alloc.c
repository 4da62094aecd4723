/* aq_alloc.c -- allocation of big arrays (aq_alloc.h). */
#if defined(__linux__) && !defined(_DEFAULT_SOURCE)
#define _DEFAULT_SOURCE /* madvise(MADV_HUGEPAGE) */
#endif
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "aq_alloc.h"

void *aq_big_alloc(size_t bytes) {
  if (bytes == 0) bytes = 1;
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  if (bytes >= ((size_t)2 << 20)) {
    void *p = NULL;
    size_t huge = (size_t)2 << 20;
    if (posix_memalign(&p, huge, bytes) != 0) return NULL;
    (void)madvise(p, (bytes + huge - 1) / huge * huge, MADV_HUGEPAGE);
    return p;
  }
#endif
  return malloc(bytes);
}

void *aq_big_calloc(size_t n, size_t size) {
  if (size && n > SIZE_MAX / size) return NULL;
  size_t bytes = n * size;
  if (bytes < ((size_t)2 << 20)) return calloc(n ? n : 1, size ? size : 1);
  void *p = aq_big_alloc(bytes);
  if (p) memset(p, 0, bytes);
  return p;
}
