/* aq_render_priv.h -- the VTK side of aq_render.h: aq_render.c prepares
 * the scene's numbers and names, aq_render_vtk draws it.  Private.
 *
 * aq_render_vtk is aq_render_module.c (with VTK's rendering modules) or
 * aq_render_stub.c (without).  The drawing itself, aq_render_adapter.cpp,
 * is not in the library: it is the shared module aqmesh_render.so, which
 * links VTK's rendering, GL and X11 (about 50 shared libraries that every
 * run would otherwise load at start, ~20 ms), and which aq_render_module.c
 * opens with dlopen() only when a picture is asked for.  The module and
 * the library meet through the table below and nothing else: the module
 * links no aqmesh library (it carries its own copy of aq_status.c).
 *
 * Where the module is looked for, first found wins:
 *   1. $AQMESH_RENDER_MODULE, when set and not empty: that file, and only
 *      it (a test, or a module kept elsewhere);
 *   2. beside the running program as installed: <dir of the executable>/
 *      AQ_RENDER_MODULE_FROM_BIN (bin/../lib/aqmesh/aqmesh_render.so), so
 *      that an installed tree still works when moved;
 *   3. the build tree it was built in: AQ_RENDER_MODULE_BUILD (a
 *      compile-time path), for the build's own program and tests;
 *   4. the install location: AQ_RENDER_MODULE_INSTALL (a compile-time
 *      path, ${CMAKE_INSTALL_FULL_LIBDIR}/aqmesh/aqmesh_render.so), for
 *      other programs linked against the installed library.
 * The build tree before the install location: a build's tests must run the
 * module just built, not an older one installed from it. */
#ifndef AQ_RENDER_PRIV_H
#define AQ_RENDER_PRIV_H

#include <stddef.h>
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

/* --- the module's interface ------------------------------------------- */

/* Raised whenever aq_render_scene, aq_mesh3d, aq_diag or the table change:
 * a module built from other sources is refused, not called. */
#define AQ_RENDER_MODULE_ABI 1
/* The module's one exported symbol, an aq_render_module_entry. */
#define AQ_RENDER_MODULE_ENTRY "aq_render_module_table"

typedef struct aq_render_module {
  int abi;                /* AQ_RENDER_MODULE_ABI of the module's sources    */
  size_t scene_size;      /* sizeof(aq_render_scene) there                   */
  size_t diag_size;       /* sizeof(aq_diag) there                           */
  /* as aq_render_vtk above (the adapter's; catches every exception) */
  aq_status (*render)(const aq_render_scene *sc, const char *png, const char *section_png,
                      aq_diag *d);
} aq_render_module;

/* Returns the module's table (static, read-only, owned by the module). */
typedef const aq_render_module *(*aq_render_module_entry)(void);

#endif /* AQ_RENDER_PRIV_H */
