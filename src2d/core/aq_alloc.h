/* aq_alloc.h -- allocation of big arrays.
 *
 * On Linux, arrays of 2 MiB or more are 2 MiB aligned and advised to use
 * transparent huge pages: filling fresh memory is otherwise dominated by
 * first-touch page faults (about half the extrusion time of a 10-million-
 * cell mesh here, and a third of the quad stage on 900,000 triangles).
 * Elsewhere it is plain malloc. */
#ifndef AQ_ALLOC_H
#define AQ_ALLOC_H

#include <stddef.h>

/* Like malloc(bytes) (bytes 0 gives a valid 1-byte block); release with
 * free().  NULL when out of memory. */
void *aq_big_alloc(size_t bytes);

/* Like calloc(n, size) for big arrays (zero-filled); release with
 * free().  NULL when out of memory or when n * size overflows. */
void *aq_big_calloc(size_t n, size_t size);

#endif
