/* aq_ticker.h -- the live progress line of a long run on a terminal.
 *
 * While a stage of the pipeline runs longer than AQ_TICKER_SHOW_AFTER_S,
 * a helper thread rewrites one line of stderr in place every
 * AQ_TICKER_PERIOD_S: "aqmesh: quads ... 3.4 s (total 5.1 s)".  Only when
 * stderr is a terminal and the run is not --quiet: a log file or a pipe
 * gets the ordinary per-stage lines only.  Every other line the program
 * prints goes through aq_ticker_print, which erases the live line first,
 * so the two never mix.  CLI only. */
#ifndef AQ_TICKER_H
#define AQ_TICKER_H

#include <stdarg.h>

typedef struct aq_ticker aq_ticker;

/* A ticker for stderr, or NULL when stderr is not a terminal, when
 * enabled is 0, or when the thread cannot start (then the run simply has
 * no live line).  Out: owned by the caller (aq_ticker_stop). */
aq_ticker *aq_ticker_start(int enabled);

/* The stage that begins now (a pipeline's stage callback: user is the
 * aq_ticker, may be NULL).  name: a static string. */
void aq_ticker_stage(void *user, const char *name);

/* Print "aqmesh: " fmt "\n" to stderr, erasing the live line first.
 * t may be NULL (then it just prints). */
void aq_ticker_vprint(aq_ticker *t, const char *fmt, va_list ap);

/* Stop the thread, erase the live line, free t.  NULL allowed. */
void aq_ticker_stop(aq_ticker *t);

#endif
