/* aq_import_cut_internal.h -- shared by the two files of the cut along
 * rivers with a width (aq_import_cut.c: where a river crosses a zone;
 * aq_import_cut_ring.c: the zone's ring split in two and the data's arrays
 * rebuilt); not installed. */
#ifndef AQ_IMPORT_CUT_INTERNAL_H
#define AQ_IMPORT_CUT_INTERNAL_H

#include "aq_import_internal.h"

/* A growing array of doubles (owned by its user: free(a)). */
typedef struct dbuf {
  double *a;
  int32_t n, cap;
} dbuf;

/* Append x (and y when two): 0, or 1 out of memory. */
int aq_cut_push_(dbuf *b, double x, double y, int two);

static inline const double *aq_cut_P(const aq_import_data *g, int32_t k) { return &g->xy[2 * k]; }

/* The state of the cut (aq_import_cut_): the import, the snap tolerance,
 * the scratch rings (owned). */
typedef struct cutter {
  aq_import_state *st;
  double tol;
  int32_t *group;    /* [nparts] the original part a piece comes from, -1 none */
  dbuf ring1, ring2; /* the two new outer rings                               */
  dbuf work;
} cutter;

/* The outer ring of part p with A and B inserted (each snapped to a ring
 * vertex within tol), split at them into c->ring1 (A .. B along the ring,
 * then back along chain[2*nch], reversed) and c->ring2 (B .. A, then the
 * chain forward).  0; 1 when A and B are one ring point; -1 out of memory. */
int aq_cut_split_ring_(cutter *c, int32_t p, const double *A, const double *B, const double *chain,
                       int32_t nch);

/* Twice the signed area of the ring b. */
double aq_cut_area2_(const dbuf *b);

/* Part p of c->st becomes c->ring1 (with the holes inside it) and, at
 * p + 1, c->ring2 (with the others), same material, spacing, feature id and
 * name; c->group[] marks both as pieces of one zone.  AQ_ERR_NOMEM. */
aq_status aq_cut_replace_part_(cutter *c, int32_t p);

#endif /* AQ_IMPORT_CUT_INTERNAL_H */
