/* aq_faces_internal.h -- internal to extrude/: which cell lies across each face of
 * a 3D mesh (used by the checker and the region boundaries).
 *
 * Faces are bucketed by their smallest node index (CSR over the nodes,
 * 4 bytes per face plus 8 per node), then matched inside each bucket;
 * no hash table and no per-face partner array unless asked for. */
#ifndef AQ_FACES_H
#define AQ_FACES_H

#include <stdint.h>

#include "aq_extrude.h"

/* Face slots: slot = 6*cell + local face (aq_cell_face numbering). */

/* Called once per face: (slot, other) for a face shared with slot
 * `other`, (slot, -1) for an unshared face.  Return 0 to go on, non-zero
 * to stop the scan (aq_faces_scan then returns AQ_ERR_INTERNAL). */
typedef int (*aq_face_visit)(void *ctx, int64_t slot, int64_t other);

/* Visit every face of m once.  AQ_ERR_INTERNAL (d filled) when a face
 * belongs to three or more cells, two cells share it with the same
 * orientation, or the visitor stops; AQ_ERR_NOMEM on OOM. */
aq_status aq_faces_scan(const aq_mesh3d *m, aq_face_visit visit, void *ctx, aq_diag *d);

/* Out: *partner [6*ncells], owned by the caller (free): the slot of the
 * same face in the neighbouring cell, -1 if none (or no such face).
 * Errors as aq_faces_scan. */
aq_status aq_faces_match(const aq_mesh3d *m, int64_t **partner, aq_diag *d);

/* Global node indices of face slot `slot` into out[4]; returns 3 or 4
 * (0 for a slot past the cell's faces). */
int aq_faces_nodes(const aq_mesh3d *m, int64_t slot, int32_t out[4]);

#endif /* AQ_FACES_H */
