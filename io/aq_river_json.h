/* aq_river_json.h -- rivers.json: the 1D river network and its mapping
 * to the 2D overland mesh (format in aq_river_json.c). */
#ifndef AQ_RIVER_JSON_H
#define AQ_RIVER_JSON_H

#include "aq_river.h"
#include "aq_status.h"

/* Write rivers.json whole or not at all (aq_atomic.h).  with_3d: 1 when
 * mesh3d.vtu is written: each river node then gets "mesh3d_node", the
 * node of the 3D mesh's top surface under it, which is origin[v] of its
 * overland node v (origin from aq_river_split_nodes; NULL: v itself).
 * AQ_ERR_IO with d filled on failure (no file left behind). */
aq_status aq_river_write_json(const char *path, const aq_river_net *net, int with_3d,
                              const int32_t *origin, aq_diag *d);

#endif /* AQ_RIVER_JSON_H */
