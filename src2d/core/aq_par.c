/* aq_par.c -- see aq_par.h. */
#include <pthread.h>
#include <stdatomic.h>
#include <stdlib.h>
#include <string.h>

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

int aq_par_seq_init(aq_par_seq *s, int32_t cap, int32_t ngroups) {
  memset(s, 0, sizeof *s);
  s->cap = cap;
  s->ngroups = ngroups > 0 ? ngroups : 1;
  s->sorted = malloc(sizeof(int32_t) * ((size_t)cap + 1));
  s->gstart = malloc(sizeof(int32_t) * ((size_t)s->ngroups + 1));
  s->gorder = malloc(sizeof(int32_t) * (size_t)s->ngroups);
  return s->sorted && s->gstart && s->gorder;
}

void aq_par_seq_free(aq_par_seq *s) {
  free(s->sorted);
  free(s->gstart);
  free(s->gorder);
  memset(s, 0, sizeof *s);
}

static void seq_group(void *arg, int32_t g, int worker) {
  aq_par_seq *s = arg;
  for (int32_t i = s->gstart[g]; i < s->gstart[g + 1]; i++) s->fn(s->arg, s->sorted[i], worker);
}

/* Units [a, b) of the sequence (none in group -1): by groups side by
 * side, the largest group first (the order only balances the load). */
static void seq_parallel(aq_par_seq *s, int threads, int32_t a, int32_t b, const int32_t *grp) {
  int32_t ng = s->ngroups, *gs = s->gstart, *go = s->gorder, used = 0;
  memset(gs, 0, sizeof(int32_t) * ((size_t)ng + 1));
  for (int32_t i = a; i < b; i++) gs[grp[i] + 1]++;
  for (int32_t g = 0; g < ng; g++) {
    int32_t cnt = gs[g + 1], k = used;
    if (!cnt) continue;
    for (; k > 0 && gs[go[k - 1] + 1] < cnt; k--) go[k] = go[k - 1];
    go[k] = g;
    used++;
  }
  for (int32_t g = 0; g < ng; g++) gs[g + 1] += gs[g];
  for (int32_t i = a; i < b; i++) s->sorted[gs[grp[i]]++] = s->units[i];
  for (int32_t g = ng; g > 0; g--) gs[g] = gs[g - 1];
  gs[0] = 0;
  aq_par_for(threads, used, go, seq_group, s);
}

void aq_par_seq_run(aq_par_seq *s, int threads, int32_t n, const int32_t *units, const int32_t *grp,
                    int32_t min_par, aq_par_fn fn, void *arg) {
  s->units = units;
  s->fn = fn;
  s->arg = arg;
  int32_t a = 0;
  while (a < n) {
    int32_t b = a;
    while (b < n && grp[b] >= 0) b++;
    if (threads < 2 || b - a < min_par || b - a > s->cap) {
      for (int32_t i = a; i < b; i++) fn(arg, units[i], 0);
    } else {
      seq_parallel(s, threads, a, b, grp);
    }
    for (; b < n && grp[b] < 0; b++) fn(arg, units[b], 0);
    a = b;
  }
}
