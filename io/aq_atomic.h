/* aq_atomic.h -- files written whole or not at all: the one way every
 * writer of aqmesh (.vtu, .svg, rivers.json, report.json) puts a file on
 * disk.  The data go to PATH.tmp-XXXXXX (a unique name, mode 0644) in the
 * same folder, and the commit renames it over PATH; on any error the
 * temporary file is removed, so a reader never sees a half-written file
 * and a failed run leaves nothing behind. */
#ifndef AQ_ATOMIC_H
#define AQ_ATOMIC_H

#include <stdio.h>

#include "aq_status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct aq_atomic {
  const char *path; /* the file to make (not owned)                        */
  char *tmp;        /* the temporary file's name (owned until commit/abort) */
  FILE *f;          /* open on tmp; a writer that writes by name (VTK) may
                     * close it and set it NULL before the commit          */
} aq_atomic;

/* Create the temporary file for path.  AQ_ERR_IO (the folder missing or
 * not writable) or AQ_ERR_NOMEM with d naming path. */
aq_status aq_atomic_open(aq_atomic *a, const char *path, aq_diag *d);

/* Close (if open), check that every write succeeded, rename over path.
 * On failure the temporary file is removed; AQ_ERR_IO with d filled. */
aq_status aq_atomic_commit(aq_atomic *a, aq_diag *d);

/* Close (if open) and remove the temporary file. */
void aq_atomic_abort(aq_atomic *a);

#ifdef __cplusplus
}
#endif

#endif /* AQ_ATOMIC_H */
