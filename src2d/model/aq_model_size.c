/* aq_model_size.c -- the reader's last check: spacings the mesh can be made
 * with (see aq_model_priv.h).  A model whose spacings are too small is
 * refused up front with the point's line and what it would need, instead of
 * failing after minutes of work (out of memory, or nodes that coincide). */
#include <math.h>

#include "aq_model_priv.h"
#include "aq_model_tuning.h"

/* Twice the signed area of loop l's polygon (curves as their chords). */
static double loop_area2(const aq_model *m, int32_t l) {
  int32_t s0 = m->loop_start[l], n = m->loop_start[l + 1] - s0;
  double a = 0.0, ox = m->point_xy[2 * m->loop_pts[s0]], oy = m->point_xy[2 * m->loop_pts[s0] + 1];
  for (int32_t k = 1; k + 1 < n; k++) {
    const double *p = m->point_xy + 2 * m->loop_pts[s0 + k], *q = m->point_xy + 2 * m->loop_pts[s0 + k + 1];
    a += (p[0] - ox) * (q[1] - oy) - (p[1] - oy) * (q[0] - ox);
  }
  return a;
}

/* Every point's spacing resolvable next to the model's coordinates, and no
 * domain needing more than AQ_MAX_TRIANGLES at its largest spacing (the
 * mesh is no coarser than that: a lower bound of the count). */
aq_status aq_model_check_spacings_(const aq_model *m, const char *file, aq_diag *d) {
  double size = 0.0, x0 = INFINITY, x1 = -INFINITY, y0 = INFINITY, y1 = -INFINITY;
  for (int32_t i = 0; i < m->npoints; i++) {
    double x = m->point_xy[2 * i], y = m->point_xy[2 * i + 1];
    size = fmax(size, fmax(fabs(x), fabs(y)));
    x0 = fmin(x0, x); x1 = fmax(x1, x); y0 = fmin(y0, y); y1 = fmax(y1, y);
  }
  if (m->npoints) size = fmax(size, fmax(x1 - x0, y1 - y0));
  double hmin = AQ_SPACING_MIN_REL * size;
  for (int32_t i = 0; i < m->npoints; i++)
    if (m->point_spacing[i] < hmin)
      return aq_diag_set(d, AQ_ERR_MODEL, file, m->point_line[i],
                         "spacing of point %d (%g) is too small for a model of size %g: at least "
                         "%g (%g of its size) is needed to tell the mesh's nodes apart",
                         (int)m->point_id[i], m->point_spacing[i], size, hmin, AQ_SPACING_MIN_REL);
  double total = 0.0;
  int32_t smallest = -1;
  for (int32_t dm = 0; dm < m->ndomains; dm++) {
    double area2 = 0.0, hmax = 0.0;
    for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++) {
      area2 += loop_area2(m, l);
      for (int32_t k = m->loop_start[l]; k < m->loop_start[l + 1]; k++) {
        int32_t p = m->loop_pts[k];
        hmax = fmax(hmax, m->point_spacing[p]);
        if (smallest < 0 || m->point_spacing[p] < m->point_spacing[smallest]) smallest = p;
      }
    }
    total += fabs(0.5 * area2) / (AQ_TRIANGLE_AREA_UNIT * hmax * hmax);
  }
  if (smallest >= 0 && !(total <= AQ_MAX_TRIANGLES))
    return aq_diag_set(d, AQ_ERR_MODEL, file, m->point_line[smallest],
                       "the spacings are too small for the model's area: meshing it would need "
                       "at least %.3g triangles (at most %.3g fit); the smallest spacing is %g, "
                       "at point %d",
                       total, AQ_MAX_TRIANGLES, m->point_spacing[smallest], (int)m->point_id[smallest]);
  return AQ_OK;
}
