/* aq_mf6_priv.h -- shared by the MODFLOW 6 grid (aq_mf6_grid.c), its
 * fixed-head cells (aq_mf6_chd.c) and its files (aq_mf6.c).  Not part of
 * the public API. */
#ifndef AQ_MF6_PRIV_H
#define AQ_MF6_PRIV_H

#include "aq_mf6.h"

/* Fill g's chd_* and boundary_cells2d from m's boundary chains (g's
 * idomain must be set: only active cells get a head).  AQ_ERR_NOMEM. */
aq_status aq_mf6_chd_cells_(const aq_model *m, const aq_mesh2d *b, aq_mf6 *g);

#endif
