/* aq_ticker.c -- see aq_ticker.h. */
#include "aq_ticker.h"

#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <time.h>
#include <unistd.h>

/* A stage shorter than this never shows a live line (most runs finish
 * their stages in well under a second: no flicker for them). */
#define AQ_TICKER_SHOW_AFTER_S 1.0
/* Refresh period: often enough to look alive, rarely enough to cost nothing. */
#define AQ_TICKER_PERIOD_S 0.25

struct aq_ticker {
  pthread_t thread;
  pthread_mutex_t lock;
  pthread_cond_t wake;
  const char *stage; /* guarded by lock */
  double stage_t0, run_t0;
  int shown;         /* 1 while the live line is on the terminal */
  int stop;
};

static double now(void) {
  struct timespec ts;
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static void erase(aq_ticker *t) {
  if (!t->shown) return;
  fputs("\r\033[K", stderr);
  t->shown = 0;
}

static void *run(void *arg) {
  aq_ticker *t = arg;
  pthread_mutex_lock(&t->lock);
  while (!t->stop) {
    struct timespec until;
    clock_gettime(CLOCK_REALTIME, &until);
    long ns = until.tv_nsec + (long)(AQ_TICKER_PERIOD_S * 1e9);
    until.tv_sec += ns / 1000000000L;
    until.tv_nsec = ns % 1000000000L;
    pthread_cond_timedwait(&t->wake, &t->lock, &until);
    double tn = now();
    if (t->stop || !t->stage || tn - t->stage_t0 < AQ_TICKER_SHOW_AFTER_S) continue;
    fprintf(stderr, "\r\033[Kaqmesh: %s ... %.1f s (total %.1f s)", t->stage, tn - t->stage_t0,
            tn - t->run_t0);
    fflush(stderr);
    t->shown = 1;
  }
  erase(t);
  pthread_mutex_unlock(&t->lock);
  return NULL;
}

aq_ticker *aq_ticker_start(int enabled) {
  if (!enabled || !isatty(STDERR_FILENO)) return NULL;
  aq_ticker *t = calloc(1, sizeof *t);
  if (!t) return NULL;
  pthread_mutex_init(&t->lock, NULL);
  pthread_cond_init(&t->wake, NULL);
  t->run_t0 = t->stage_t0 = now();
  if (pthread_create(&t->thread, NULL, run, t) != 0) {
    pthread_mutex_destroy(&t->lock);
    pthread_cond_destroy(&t->wake);
    free(t);
    return NULL;
  }
  return t;
}

void aq_ticker_stage(void *user, const char *name) {
  aq_ticker *t = user;
  if (!t) return;
  pthread_mutex_lock(&t->lock);
  t->stage = name;
  t->stage_t0 = now();
  pthread_mutex_unlock(&t->lock);
}

void aq_ticker_vprint(aq_ticker *t, const char *fmt, va_list ap) {
  if (t) pthread_mutex_lock(&t->lock);
  if (t) erase(t);
  fputs("aqmesh: ", stderr);
  vfprintf(stderr, fmt, ap);
  fputc('\n', stderr);
  if (t) pthread_mutex_unlock(&t->lock);
}

void aq_ticker_stop(aq_ticker *t) {
  if (!t) return;
  pthread_mutex_lock(&t->lock);
  t->stop = 1;
  pthread_cond_signal(&t->wake);
  pthread_mutex_unlock(&t->lock);
  pthread_join(t->thread, NULL);
  pthread_mutex_destroy(&t->lock);
  pthread_cond_destroy(&t->wake);
  free(t);
}
