/* aq_quad_cleanup.c -- topological clean-up of an all-quad mesh. */
#include "aq_quad_internal.h"

aq_status aq_quad_cleanup(aq_mesh2d *m, const aq_boundary *bnd) { return AQ_OK; }
