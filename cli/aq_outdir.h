/* aq_outdir.h -- the output folder made whole or not at all.
 *
 * A run's files (mesh2d.vtu ... report.json, mf6/) are written into a
 * staging folder FINAL.tmp-PID-XXXXXX beside FINAL, and the commit swaps it
 * with FINAL in one rename (renameat2 RENAME_EXCHANGE), so a reader sees the
 * old folder or the new one, never a mix.  The old folder's contents end up
 * under the staging name and are removed.  Staging folders of runs whose
 * process is gone (killed with SIGKILL) are removed by the next run into
 * the same FINAL.
 *
 * FINAL is replaced as a whole: the files and symbolic links in it that
 * aqmesh did not write (a user's notes, a script) are carried into the new
 * folder by hard links just before the swap; a folder in it that aqmesh
 * did not write is refused (so `-o ~` cannot throw a home folder away). */
#ifndef AQ_OUTDIR_H
#define AQ_OUTDIR_H

#include <sys/types.h>

#include "aq_status.h"

typedef struct aq_outdir {
  char *final; /* the output folder, trailing '/' removed (owned)        */
  char *stage; /* the staging folder while it exists (owned), else NULL  */
} aq_outdir;

/* Check that final can be replaced by a run's outputs: absent, or a folder
 * holding no folder aqmesh did not write, and not "." or "..".
 * AQ_ERR_IO / AQ_ERR_ARG naming the path. */
aq_status aq_outdir_check(const char *final, aq_diag *d);

/* aq_outdir_check, create final's parent folders, remove stale staging
 * folders of dead runs, create the staging folder.  On failure o holds
 * nothing (aq_outdir_free is still allowed). */
aq_status aq_outdir_begin(aq_outdir *o, const char *final, aq_diag *d);

/* Carry final's foreign files into the staging folder, put it in place of
 * final and remove the old contents.
 * On failure final is as it was and the staging folder is removed. */
aq_status aq_outdir_commit(aq_outdir *o, aq_diag *d);

/* Remove the staging folder (if any) and free o. */
void aq_outdir_free(aq_outdir *o);

/* Remove the staging folders of final made by process pid, or with pid 0
 * those of every process that no longer exists; if final is missing
 * because pid was stopped between the two renames of the fallback swap,
 * the old folder is put back first. */
void aq_outdir_remove_stale(const char *final, pid_t pid);

#endif /* AQ_OUTDIR_H */
