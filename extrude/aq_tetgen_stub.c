/* aq_tetgen_stub.c -- aq_tetgen_volume when aqmesh is built without
 * TetGen (AQ_HAVE_TETGEN undefined): reports AQ_ERR_UNAVAILABLE.  With
 * TetGen the function lives in aq_tetgen_adapter.cpp. */
#include "aq_tetgen.h"

#ifndef AQ_HAVE_TETGEN
aq_status aq_tetgen_volume(int32_t npoints, const double *xyz, int32_t ntris,
                           const int32_t *tris, double *volume, int64_t *ntets,
                           aq_diag *d) {
  (void)npoints;
  (void)xyz;
  (void)ntris;
  (void)tris;
  if (volume) *volume = 0.0;
  if (ntets) *ntets = 0;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, NULL, 0, "aqmesh was built without TetGen");
}
#else
typedef int aq_tetgen_stub_unused; /* keeps the translation unit non-empty */
#endif
