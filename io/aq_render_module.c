/* aq_render_module.c -- aq_render_vtk (aq_render_priv.h) in a build with
 * VTK's rendering modules: find the shared module aqmesh_render.so where
 * aq_render_priv.h says, open it, check its table, draw, close it.  No
 * state is kept between calls (dlopen keeps what it keeps). */
#include "aq_render_priv.h"

#ifdef AQ_HAVE_VTK_RENDER
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* Room for one candidate path; a longer one is skipped. */
#define AQ_RENDER_PATH_MAX 4096
/* Places searched: the override alone, or beside the executable, the
 * build tree and the install location. */
#define AQ_RENDER_NPLACES 3

typedef struct places {
  char path[AQ_RENDER_NPLACES][AQ_RENDER_PATH_MAX];
  int n;
  int from_env; /* 1: path[0] is $AQMESH_RENDER_MODULE, the only one */
} places;

static void add(places *p, const char *dir, const char *sep, const char *file) {
  int len = snprintf(p->path[p->n], AQ_RENDER_PATH_MAX, "%s%s%s", dir, sep, file);
  if (len > 0 && len < AQ_RENDER_PATH_MAX) p->n++;
}

/* The candidates in aq_render_priv.h's order. */
static void find_places(places *p) {
  memset(p, 0, sizeof *p);
  const char *env = getenv("AQMESH_RENDER_MODULE");
  if (env && *env) {
    add(p, env, "", "");
    p->from_env = 1;
    return;
  }
  char exe[AQ_RENDER_PATH_MAX];
  ssize_t len = readlink("/proc/self/exe", exe, sizeof exe - 1); /* Linux; else skipped */
  if (len > 0) {
    exe[len] = '\0';
    char *slash = strrchr(exe, '/');
    if (slash) {
      *slash = '\0';
      add(p, exe, "/", AQ_RENDER_MODULE_FROM_BIN);
    }
  }
  add(p, AQ_RENDER_MODULE_BUILD, "", "");
  if (strcmp(AQ_RENDER_MODULE_INSTALL, AQ_RENDER_MODULE_BUILD) != 0)
    add(p, AQ_RENDER_MODULE_INSTALL, "", "");
}

/* Open the first candidate that loads.  On failure, why gets the loader's
 * reason for the first candidate that exists (it is there but broken:
 * a missing library, ...), else for the first one. */
static void *open_module(const places *p, int *which, char *why, size_t n) {
  int why_exists = 0;
  why[0] = '\0';
  for (int k = 0; k < p->n; k++) {
    /* RTLD_NODELETE: dlclose leaves the module mapped.  VTK's rendering
     * registers its object factories in vtkCommonCore, which the program
     * itself links and keeps, and the GL drivers are not made to be
     * unloaded; a second picture in the same process reuses the mapping. */
    void *lib = dlopen(p->path[k], RTLD_NOW | RTLD_LOCAL | RTLD_NODELETE);
    if (lib) {
      *which = k;
      return lib;
    }
    const char *e = dlerror();
    int exists = access(p->path[k], F_OK) == 0;
    if (!why[0] || (exists && !why_exists)) {
      snprintf(why, n, "%s", e ? e : p->path[k]);
      why_exists = exists;
    }
  }
  return NULL;
}

static aq_status unavailable(const places *p, const char *png, const char *why, aq_diag *d) {
  char where[3 * 256] = "";
  size_t used = 0;
  for (int k = 0; k < p->n && used < sizeof where; k++) {
    int w = snprintf(where + used, sizeof where - used, "%s%s", k ? ", " : "", p->path[k]);
    if (w < 0) break;
    used += (size_t)w;
  }
  return aq_diag_set(d, AQ_ERR_UNAVAILABLE, png, 0,
                     "cannot load the 3D picture module (%s%s): %s",
                     p->from_env ? "AQMESH_RENDER_MODULE=" : "searched ", where, why);
}

/* The module's table, or NULL with why filled. */
static const aq_render_module *table(void *lib, char *why, size_t n) {
  void *sym = dlsym(lib, AQ_RENDER_MODULE_ENTRY);
  if (!sym) {
    snprintf(why, n, "not an aqmesh picture module: no function %s", AQ_RENDER_MODULE_ENTRY);
    return NULL;
  }
  /* POSIX: a function pointer is stored from dlsym's void * by copying
   * its bytes (ISO C has no conversion between the two) */
  aq_render_module_entry entry;
  _Static_assert(sizeof entry == sizeof sym, "a function pointer is a pointer's size");
  memcpy(&entry, &sym, sizeof sym);
  const aq_render_module *t = entry();
  if (!t || t->abi != AQ_RENDER_MODULE_ABI || t->scene_size != sizeof(aq_render_scene) ||
      t->diag_size != sizeof(aq_diag) || !t->render) {
    snprintf(why, n, "the module was built from other aqmesh sources (interface %d, this "
             "library's %d): rebuild or reinstall it with this aqmesh", t ? t->abi : -1,
             AQ_RENDER_MODULE_ABI);
    return NULL;
  }
  return t;
}

aq_status aq_render_vtk(const aq_render_scene *sc, const char *png, const char *section_png,
                        aq_diag *d) {
  places p;
  find_places(&p);
  char why[768];
  int k = 0;
  void *lib = open_module(&p, &k, why, sizeof why);
  if (!lib) return unavailable(&p, png, why, d);
  const aq_render_module *t = table(lib, why, sizeof why);
  aq_status st = t ? t->render(sc, png, section_png, d)
                   : aq_diag_set(d, AQ_ERR_UNAVAILABLE, png, 0,
                                 "cannot use the 3D picture module %s: %s", p.path[k], why);
  dlclose(lib);
  return st;
}
#else
/* ISO C forbids an empty translation unit */
typedef int aq_render_module_unused;
#endif
