/* aq_bnd_test.h -- boundary checks shared by the boundary tests. */
#ifndef AQ_BND_TEST_H
#define AQ_BND_TEST_H

#include "aq_boundary.h"

/* Number of nodes on interface segments that are not in the loops of
 * both domains of their segment (0 when interface nodes are shared);
 * -1 when out of memory. */
int aq_bnd_test_unshared_interface_nodes(const aq_boundary *b);

#endif
