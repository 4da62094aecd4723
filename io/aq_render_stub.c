/* aq_render_stub.c -- aq_render_vtk (aq_render_priv.h) in a build without
 * VTK's rendering modules: the picture is unavailable. */
#include "aq_render_priv.h"

#ifndef AQ_HAVE_VTK_RENDER
aq_status aq_render_vtk(const aq_render_scene *sc, const char *png, const char *section_png,
                        aq_diag *d) {
  (void)sc;
  (void)section_png;
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, png, 0,
                     "built without VTK's rendering modules: no 3D picture");
}
#else
/* ISO C forbids an empty translation unit */
typedef int aq_render_stub_unused;
#endif
