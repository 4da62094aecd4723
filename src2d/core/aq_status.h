/* aq_status.h -- the one status enum of aqmesh, and diagnostics.
 *
 * Every library function that can fail returns an aq_status.  Functions
 * that can fail because of user input also take an aq_diag* (may be NULL)
 * that receives a human-readable message with file and line.  The library
 * never prints and never exits; the CLI turns an aq_diag into a message.
 */
#ifndef AQ_STATUS_H
#define AQ_STATUS_H

#include <stddef.h>

typedef enum aq_status {
  AQ_OK = 0,
  AQ_ERR_NOMEM,       /* an allocation failed                               */
  AQ_ERR_IO,          /* a file could not be read or written                */
  AQ_ERR_SYNTAX,      /* the model file breaks a lexical or statement rule  */
  AQ_ERR_MODEL,       /* the model is inconsistent (ids, references, ...)   */
  AQ_ERR_GEOMETRY,    /* the geometry is invalid (crossing loops, ...)      */
  AQ_ERR_MESH,        /* the triangle mesh could not be built               */
  AQ_ERR_QUAD,        /* the all-quad conversion failed                     */
  AQ_ERR_LAYERS,      /* the layer stack is invalid (crossing surfaces, ...)*/
  AQ_ERR_VOLUME,      /* the volume check failed its bound                  */
  AQ_ERR_UNAVAILABLE, /* an optional dependency was not built in            */
  AQ_ERR_EXTERNAL,    /* VTK, TetGen or GDAL reported an error              */
  AQ_ERR_ARG,         /* an invalid argument was passed (API misuse)        */
  AQ_ERR_INTERNAL,    /* a checker found a broken invariant (a bug)         */
  AQ_STATUS_COUNT
} aq_status;

/* Short, static description of a status ("out of memory", ...). */
const char *aq_strerror(aq_status s);

/* A diagnostic: what went wrong and where.  Plain value type, no heap. */
typedef struct aq_diag {
  aq_status status; /* Out: the status that was returned                  */
  char file[512];   /* Out: file the error is about ("" if none)           */
  int line;         /* Out: 1-based line in that file (0 if none)          */
  char msg[1024];   /* Out: what is wrong, one sentence, no file/line      */
} aq_diag;

/* Clear a diagnostic (status AQ_OK, empty strings).  d may be NULL. */
void aq_diag_clear(aq_diag *d);

/* Fill d (if not NULL) with status s, file (may be NULL), line and a
 * printf-style message; return s so callers can write
 *   return aq_diag_set(d, AQ_ERR_MODEL, path, line, "unknown point %d", id);
 */
aq_status aq_diag_set(aq_diag *d, aq_status s, const char *file, int line,
                      const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 5, 6)))
#endif
    ;

/* Write "file:line: error: msg" (parts omitted when empty) into buf. */
void aq_diag_format(const aq_diag *d, char *buf, size_t n);

#endif /* AQ_STATUS_H */
