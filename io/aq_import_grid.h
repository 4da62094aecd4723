/* aq_import_grid.h -- a uniform hash grid of items (vertices or segments,
 * by their bounding boxes) for the import's neighbour queries.  The grid
 * owns its arrays (aq_grid_free); items are the caller's indices. */
#ifndef AQ_IMPORT_GRID_H
#define AQ_IMPORT_GRID_H

#include <stdint.h>

#include "aq_status.h"

typedef struct aq_grid {
  double cell;               /* cell size, > 0                          */
  size_t cap;                /* slots (power of two)                    */
  int64_t *key;              /* [cap] cell key; slot empty if head < 0  */
  int32_t *head;             /* [cap] first entry of the cell, or -1    */
  int32_t n, capn;           /* entries                                 */
  int32_t *next;             /* [capn] next entry of the same cell      */
  int32_t *item;             /* [capn] the caller's item                */
} aq_grid;

/* An empty grid of cell size cell > 0 for about `expect` entries. */
aq_status aq_grid_init(aq_grid *g, double cell, int32_t expect);
void aq_grid_free(aq_grid *g);
/* Add item to every cell the box [x0,x1]x[y0,y1] overlaps.  AQ_ERR_NOMEM. */
aq_status aq_grid_add(aq_grid *g, int32_t item, double x0, double y0, double x1, double y1);

/* Call fn(item, ctx) for every entry of the cells the box overlaps (an
 * item may come more than once); stop and return fn's value when it is
 * not 0. */
int aq_grid_query(const aq_grid *g, double x0, double y0, double x1, double y1,
                  int (*fn)(int32_t item, void *ctx), void *ctx);

/* Distance from p to segment ab; *u (may be NULL): the parameter in [0, 1]
 * of the nearest point. */
double aq_grid_seg_dist(const double *p, const double *a, const double *b, double *u);
/* A cell size for n points xy[2*n]: about one point per cell, at least
 * min_cell. */
double aq_grid_cell_size(const double *xy, int32_t n, double min_cell);

#endif /* AQ_IMPORT_GRID_H */
