/* aq_select.c -- see aq_select.h. */
#include "aq_select.h"

void aq_select_kth(int32_t *idx, int32_t lo, int32_t hi, int32_t k, const double *xy, int axis) {
  while (lo < hi) {
    double pv = xy[2 * idx[lo + (hi - lo) / 2] + axis];
    int32_t i = lo, j = hi;
    while (i <= j) {
      while (xy[2 * idx[i] + axis] < pv) i++;
      while (xy[2 * idx[j] + axis] > pv) j--;
      if (i <= j) {
        int32_t t = idx[i];
        idx[i++] = idx[j];
        idx[j--] = t;
      }
    }
    if (k <= j) hi = j;
    else if (k >= i) lo = i;
    else return;
  }
}
