/* aq_par.h -- a parallel loop over independent items on POSIX threads.
 *
 * For steps whose items (typically the domains of a mesh) touch disjoint
 * data: the result must not depend on which thread runs which item, so
 * the same call with 1 or N threads gives the same result bit for bit.
 * The threads are made for the call and joined before it returns (no
 * pool, no global state); the calling thread is one of them.
 */
#ifndef AQ_PAR_H
#define AQ_PAR_H

#include <stdint.h>

/* Work on one item: arg as given to aq_par_for, item = order[i] (or i
 * when order is NULL), worker in [0, threads): the index of the thread
 * running it, for per-thread scratch. */
typedef void (*aq_par_fn)(void *arg, int32_t item, int worker);

/* Run fn on every item i in [0, n), in order[] order as threads become
 * free (order: In, may be NULL, borrowed; put the largest items first to
 * balance the load).  threads <= 1, n <= 1 or a thread that cannot be
 * made: the remaining work runs on the threads there are (at worst the
 * calling thread alone), so the call always completes.  Returns the
 * number of threads that ran. */
int aq_par_for(int threads, int32_t n, const int32_t *order, aq_par_fn fn, void *arg);

#endif /* AQ_PAR_H */
