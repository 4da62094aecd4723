/* aq_render.h -- a picture of the layered 3D mesh as PNG, rendered
 * off-screen with VTK (mesh3d.png; optionally mesh3d_section.png).
 *
 * The picture: an oblique view from the south-south-west and above of
 * every layer, pulled apart vertically (an exploded view, so the top and
 * bottom of every layer and its pinch-outs show), the cells coloured by
 * material with their edges, a legend of the material ids with the names
 * of the layers (or domains) that give them, a title (the model's file
 * name) and a caption stating the vertical exaggeration and the gap.  The
 * section: the mesh cut by a vertical plane through the middle along the
 * longer horizontal axis, seen square on, at the same exaggeration.
 *
 * The drawing is a separate shared module, aqmesh_render.so, which links
 * VTK's rendering, GL and X11 so that neither the library nor a program
 * linking it does: it is opened with dlopen() by each call (and closed
 * after), looked for in this order, the first found wins:
 *   - $AQMESH_RENDER_MODULE when set and not empty (that file only);
 *   - beside the running executable as installed:
 *     <bindir>/../<libdir>/aqmesh/aqmesh_render.so;
 *   - the build folder it was built in (a path compiled in);
 *   - the install location, <CMAKE_INSTALL_FULL_LIBDIR>/aqmesh/ (compiled in).
 * (aq_render_priv.h has the reasons and the module's function table.)
 *
 * Debian's VTK 9.1 renders through GLX: off-screen rendering still needs
 * an X server (`xvfb-run -a aqmesh ...` on a machine without a display).
 * Without one, in a build without VTK's rendering modules, or when the
 * module cannot be found or loaded (d gives the loader's reason), the
 * call returns AQ_ERR_UNAVAILABLE and writes nothing; callers may go on.
 * Files are written whole or not at all (aq_atomic.h).
 */
#ifndef AQ_RENDER_H
#define AQ_RENDER_H

#include <stdint.h>

#include "aq_extrude.h"
#include "aq_model.h"
#include "aq_status.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Nominal picture size, pixels: wide enough for the legend beside a
 * basin, small enough to stay a few hundred kB. */
#define AQ_RENDER_WIDTH 1600
#define AQ_RENDER_HEIGHT 1000

typedef struct aq_render_opts {
  int width, height;  /* In: pixels; 0: AQ_RENDER_WIDTH x AQ_RENDER_HEIGHT */
  const char *title;  /* In, not owned, may be NULL: the model's file name   */
} aq_render_opts;

typedef struct aq_render_info {
  double exaggeration; /* Out: vertical exaggeration used                  */
  double gap;          /* Out: gap between the layers, model units (before
                          exaggeration)                                    */
  int32_t nmaterials;  /* Out: materials in the legend                     */
  double seconds;      /* Out: wall time of the rendering                  */
} aq_render_info;

/* Vertical exaggeration for mesh m (In): 1, 2 or 5 times a power of ten,
 * so that the exaggerated height is about a quarter of the horizontal
 * extent (at least 1). */
double aq_render_exaggeration(const aq_mesh3d *m);

/* Render mesh m (In, not owned) of model md (In, not owned: the meshed
 * model, for the layer and material names) to `path` and, when
 * section_path is not NULL, the vertical section to section_path.  o (In)
 * may be NULL (defaults); info (Out) may be NULL.  AQ_ERR_UNAVAILABLE (no
 * VTK rendering in this build, no loadable picture module, or no X
 * display: d says which), AQ_ERR_IO, AQ_ERR_NOMEM, AQ_ERR_ARG (empty
 * mesh), AQ_ERR_INTERNAL (a VTK error). */
aq_status aq_render_mesh3d_png(const char *path, const char *section_path, const aq_mesh3d *m,
                               const aq_model *md, const aq_render_opts *o, aq_render_info *info,
                               aq_diag *d);

#ifdef __cplusplus
}
#endif

#endif /* AQ_RENDER_H */
