/* aq_meta.h -- metamorphic variants of a model TEXT: the same basin
 * written another way, or moved or scaled.  A mesher must give the same
 * mesh, or nearly, for every variant.
 *
 *   ROTATE     every loop starts at a random one of its points;
 *   REVERSE    random loops (at least one) listed the other way round;
 *   RENUMBER   point ids permuted among themselves, point statements
 *              shuffled (ids in loops, curves, rivers, wells follow);
 *   REORDER    domain blocks (a domain and its loops) shuffled;
 *   CHAIN      every loop that holds the last point of the loop before it
 *              (in file order) starts there: the order in which a person
 *              walking from one zone into the next writes them;
 *   TRANSLATE  x += a, y += b;
 *   SCALE      x, y, spacings and river widths times a.
 * Only the 2D statements are changed (surfaces and layers are copied as
 * they are); comments are dropped.  Deterministic for a seed.
 */
#ifndef AQ_META_H
#define AQ_META_H

#include <stdint.h>

typedef enum aq_meta_kind {
  AQ_META_ROTATE,
  AQ_META_REVERSE,
  AQ_META_RENUMBER,
  AQ_META_REORDER,
  AQ_META_CHAIN,
  AQ_META_TRANSLATE,
  AQ_META_SCALE
} aq_meta_kind;

/* The variant of `text` (malloc'd, caller frees; NULL when out of
 * memory).  a, b: the translation, or a the scale factor. */
char *aq_meta_variant(const char *text, aq_meta_kind kind, uint64_t seed, double a, double b);

#endif /* AQ_META_H */
