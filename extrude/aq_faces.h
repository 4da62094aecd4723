/* aq_faces.h -- internal to extrude/: which cell lies across each face of
 * a 3D mesh (used by the checker and the region boundaries). */
#ifndef AQ_FACES_H
#define AQ_FACES_H

#include <stdint.h>

#include "aq_extrude.h"

/* Face slots: slot = 6*cell + local face (aq_cell_face numbering).
 * Out: *partner [6*ncells], owned by the caller (free): the slot of the
 * same face in the neighbouring cell, -1 if the face has no neighbour or
 * the cell has fewer faces.  Returns AQ_ERR_INTERNAL (d filled) when a face
 * belongs to three or more cells or two cells share it with the same
 * orientation; AQ_ERR_NOMEM on OOM. */
aq_status aq_faces_match(const aq_mesh3d *m, int64_t **partner, aq_diag *d);

/* Global node indices of face slot `slot` into out[4]; returns 3 or 4
 * (0 for a slot past the cell's faces). */
int aq_faces_nodes(const aq_mesh3d *m, int64_t slot, int32_t out[4]);

#endif /* AQ_FACES_H */
