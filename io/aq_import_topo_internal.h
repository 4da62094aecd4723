/* aq_import_topo_internal.h -- shared by the files of the import's
 * topology (aq_import_topo.c, aq_import_topo_check.c,
 * aq_import_topo_chain.c); not installed. */
#ifndef AQ_IMPORT_TOPO_INTERNAL_H
#define AQ_IMPORT_TOPO_INTERNAL_H

#include "aq_import_topo.h"

/* Edges from the rings (e_v, e_use, e_ring), replacing the old ones;
 * AQ_ERR_GEOMETRY for an edge in three rings or twice in one ring. */
aq_status aq_topo_edges_(aq_topo *t, aq_diag *d);
/* Refuse crossing edges of two rings (overlaps) and outline edges of two
 * parts closer than the local spacing but farther than tol (gaps). */
aq_status aq_topo_check_(const aq_topo *t, aq_diag *d);

#endif /* AQ_IMPORT_TOPO_INTERNAL_H */
