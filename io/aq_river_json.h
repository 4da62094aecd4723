/* aq_river_json.h -- rivers.json: the 1D river network and its mapping
 * to the 2D overland mesh (format in aq_river_json.c). */
#ifndef AQ_RIVER_JSON_H
#define AQ_RIVER_JSON_H

#include "aq_river.h"
#include "aq_status.h"

/* Write rivers.json whole or not at all (aq_atomic.h).  AQ_ERR_IO with
 * d filled on failure (no file left behind). */
aq_status aq_river_write_json(const char *path, const aq_river_net *net, aq_diag *d);

#endif /* AQ_RIVER_JSON_H */
