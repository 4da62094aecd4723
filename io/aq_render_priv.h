/* aq_render_priv.h -- the VTK side of aq_render.h: aq_render.c prepares
 * the scene's numbers and names, aq_render_adapter.cpp (with VTK's
 * rendering modules) or aq_render_stub.c (without) draws it.  Private. */
#ifndef AQ_RENDER_PRIV_H
#define AQ_RENDER_PRIV_H

#include <stdint.h>

#include "aq_extrude.h"
#include "aq_status.h"

/* C++ callers include this header inside extern "C" (as aq_vtk.h). */

typedef struct aq_render_scene {
  const aq_mesh3d *m;        /* not owned                                     */
  int32_t nmat;              /* materials in the legend                       */
  const int32_t *mat_of_cell;/* [m->ncells] index into the legend, 0..nmat-1   */
  const char *const *mat_label; /* [nmat] legend text                         */
  int32_t nlayers;           /* layers (LayerIDs 0..nlayers-1)                */
  double exaggeration;       /* vertical                                      */
  double gap;                /* between layers, exaggerated units             */
  const char *title;         /* picture title                                 */
  const char *caption;       /* oblique view's caption                        */
  const char *section_caption; /* the section's caption                       */
  int width, height;         /* pixels                                        */
} aq_render_scene;

/* Render sc to the PNG file `png` (a temporary name; the caller renames)
 * and, when section_png is not NULL, the section.  Catches every
 * exception.  AQ_ERR_UNAVAILABLE without VTK rendering or without an X
 * display; AQ_ERR_INTERNAL, AQ_ERR_IO, AQ_ERR_NOMEM with d filled. */
aq_status aq_render_vtk(const aq_render_scene *sc, const char *png, const char *section_png,
                        aq_diag *d);

#endif /* AQ_RENDER_PRIV_H */
