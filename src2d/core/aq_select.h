/* aq_select.h -- the k-th smallest of a set of points by one coordinate.
 *
 * For the median splits of the spatial trees (the model's edge hierarchy,
 * the feature-size spread's sample tree): deterministic (Hoare's
 * quickselect, the middle entry as pivot), so a tree is the same on every
 * run and every thread count.
 */
#ifndef AQ_SELECT_H
#define AQ_SELECT_H

#include <stdint.h>

/* Reorder idx[lo..hi] (inclusive; In/Out) so that idx[k], lo <= k <= hi,
 * has the k-th smallest key xy[2 * idx[.] + axis] (axis 0 or 1), those
 * before it no larger and those after it no smaller.  xy: In, borrowed. */
void aq_select_kth(int32_t *idx, int32_t lo, int32_t hi, int32_t k, const double *xy, int axis);

#endif
