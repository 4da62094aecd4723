/* aq_par.c -- see aq_par.h. */
#include <pthread.h>
#include <stdatomic.h>

#include "aq_par.h"

/* The largest thread count one call makes (the work items are domains:
 * more threads than that find nothing to do). */
#define AQ_PAR_MAX_THREADS 64

typedef struct par_job {
  atomic_int next; /* the next index of order[] to take */
  int32_t n;
  const int32_t *order;
  aq_par_fn fn;
  void *arg;
} par_job;

typedef struct par_worker {
  par_job *job;
  int index;
} par_worker;

static void run_items(par_job *j, int worker) {
  for (;;) {
    int i = atomic_fetch_add(&j->next, 1);
    if (i >= j->n) return;
    j->fn(j->arg, j->order ? j->order[i] : (int32_t)i, worker);
  }
}

static void *worker_main(void *p) {
  par_worker *w = p;
  run_items(w->job, w->index);
  return NULL;
}

int aq_par_for(int threads, int32_t n, const int32_t *order, aq_par_fn fn, void *arg) {
  par_job j;
  atomic_init(&j.next, 0);
  j.n = n;
  j.order = order;
  j.fn = fn;
  j.arg = arg;
  int nt = threads < 1 ? 1 : threads;
  if (nt > n) nt = n < 1 ? 1 : (int)n;
  if (nt > AQ_PAR_MAX_THREADS) nt = AQ_PAR_MAX_THREADS;
  pthread_t th[AQ_PAR_MAX_THREADS];
  par_worker w[AQ_PAR_MAX_THREADS];
  int made = 1;
  for (int t = 1; t < nt; t++) {
    w[made] = (par_worker){&j, made};
    if (pthread_create(&th[made], NULL, worker_main, &w[made]) != 0) break;
    made++;
  }
  run_items(&j, 0);
  for (int t = 1; t < made; t++) pthread_join(th[t], NULL);
  return made;
}
