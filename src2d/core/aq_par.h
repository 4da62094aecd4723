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

/* A sequence of work units in a fixed order, each in a group (a domain)
 * or in the group -1, run so that the result is the sequence's own:
 * between two units of group -1, the units of each group run in their
 * order, the groups side by side; a unit of group -1 runs alone, after
 * every unit before it and before every unit after it.  This holds when
 * two units of different groups (not -1) touch no common data but data
 * they only read, which no unit of a group other than -1 writes.  The
 * struct holds the scratch of the runs (owned; aq_par_seq_free). */
typedef struct aq_par_seq {
  int32_t cap, ngroups;
  int32_t *sorted;        /* [cap] a run's units by group                */
  int32_t *gstart;        /* [ngroups + 1] each group's share of sorted  */
  int32_t *gorder;        /* [ngroups] a run's groups, most units first  */
  const int32_t *units;   /* the sequence of the call being run (borrowed) */
  aq_par_fn fn;           /* fn(arg, unit, worker) for one unit          */
  void *arg;
} aq_par_seq;

/* Scratch for sequences of up to cap units in ngroups groups.  Returns
 * 1, or 0 out of memory (s can then still be freed). */
int aq_par_seq_init(aq_par_seq *s, int32_t cap, int32_t ngroups);
void aq_par_seq_free(aq_par_seq *s);

/* Run units[0 .. n) (grp[i]: the group of units[i], -1 or in [0,
 * ngroups)) as above, calling fn(arg, units[i], worker).  A run of
 * consecutive units outside group -1 shorter than min_par (or any run,
 * with threads < 2) runs on the calling thread, worker 0, in order. */
void aq_par_seq_run(aq_par_seq *s, int threads, int32_t n, const int32_t *units, const int32_t *grp,
                    int32_t min_par, aq_par_fn fn, void *arg);

#endif /* AQ_PAR_H */
