/* aq_quad_test.h -- helpers shared by the quad-stage tests. */
#ifndef AQ_QUAD_TEST_H
#define AQ_QUAD_TEST_H

#include "aq_types.h"

/* Sum over the nodes of m of the clean-up's valence cost
 * (aq_q_valence_cost, half units); -1 if out of memory. */
long aq_quad_test_valence_cost(const aq_mesh2d *m);

#endif /* AQ_QUAD_TEST_H */
