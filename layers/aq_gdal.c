/* aq_gdal.c -- GDAL opened with dlopen() on first use (see aq_gdal.h). */
#ifdef AQ_HAVE_GDAL
#define AQ_GDAL_LOADER 1
#include "aq_gdal.h"

#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

/* The library file, from the build (CMake: GDAL's soname, or the file it
 * links to). */
#ifndef AQ_GDAL_LIBRARY
#define AQ_GDAL_LIBRARY "libgdal.so"
#endif

static aq_gdal_api api;
static pthread_once_t once = PTHREAD_ONCE_INIT;
static char why[512]; /* empty: loaded */

static void load_once(void) {
  void *lib = dlopen(AQ_GDAL_LIBRARY, RTLD_NOW | RTLD_LOCAL);
  if (!lib) {
    const char *e = dlerror();
    snprintf(why, sizeof why, "cannot open GDAL (%s): %s", AQ_GDAL_LIBRARY, e ? e : "unknown reason");
    return;
  }
  /* POSIX: a function pointer is stored from dlsym's void * by copying
   * its bytes (ISO C has no conversion between the two) */
#define AQ_GDAL_SYM(f)                                                                  \
  {                                                                                     \
    void *p = dlsym(lib, #f);                                                           \
    if (!p) {                                                                           \
      snprintf(why, sizeof why, "GDAL (%s) has no function %s", AQ_GDAL_LIBRARY, #f);   \
      return;                                                                           \
    }                                                                                   \
    _Static_assert(sizeof api.f == sizeof p, "a function pointer is a pointer's size"); \
    memcpy(&api.f, &p, sizeof p);                                                       \
  }
  AQ_GDAL_FUNCTIONS(AQ_GDAL_SYM)
#undef AQ_GDAL_SYM
  api.GDALAllRegister();
}

aq_status aq_gdal_load(aq_diag *d) {
  if (pthread_once(&once, load_once) != 0)
    return aq_diag_set(d, AQ_ERR_UNAVAILABLE, NULL, 0, "cannot open GDAL");
  if (why[0]) return aq_diag_set(d, AQ_ERR_UNAVAILABLE, NULL, 0, "%s", why);
  return AQ_OK;
}

const aq_gdal_api *aq_gdal_api_table(void) { return &api; }

#endif /* AQ_HAVE_GDAL */
