/* aq_mf6_chd.c -- the fixed-head cells of the MODFLOW 6 grid: the 2D
 * elements with an outline edge on a `boundary` chain (aq_chain.h), in
 * every layer. */
#include <stdlib.h>
#include <string.h>

#include "aq_chain.h"
#include "aq_mf6_priv.h"

/* owner[e]: the first chain with an outline edge of element e, or -1;
 * an element another chain also reaches stays with the first, counted
 * in *shared. */
static aq_status chain_owners(const aq_model *m, const aq_mesh2d *b, int32_t *owner, int32_t *shared) {
  int32_t *lines = NULL, *elems = NULL;
  int32_t *start = malloc(((size_t)m->nboundaries + 1) * sizeof *start);
  aq_diag d;
  aq_status s = start ? aq_chain_edges(m, b, &lines, &elems, start, &d) : AQ_ERR_NOMEM;
  for (int32_t e = 0; e < b->nelems; e++) owner[e] = -1;
  for (int32_t bi = 0; bi < m->nboundaries && !s; bi++)
    for (int32_t k = start[bi]; k < start[bi + 1]; k++) {
      int32_t e = elems[k];
      if (owner[e] < 0) owner[e] = bi;
      else if (owner[e] != bi) (*shared)++;
    }
  free(start);
  free(lines);
  free(elems);
  return s;
}

/* The fixed-head cells: every active cell of an owned element. */
static aq_status chd_list(const aq_model *m, const int32_t *owner, aq_mf6 *g) {
  size_t n = 0;
  g->boundary_cells2d = calloc((size_t)m->nboundaries + 1, sizeof *g->boundary_cells2d);
  if (!g->boundary_cells2d) return AQ_ERR_NOMEM;
  for (int32_t e = 0; e < g->ncpl; e++)
    if (owner[e] >= 0) g->boundary_cells2d[owner[e]]++;
  for (int32_t e = 0; e < g->ncpl; e++) n += owner[e] >= 0;
  n *= (size_t)g->nlay;
  g->chd_cell = malloc((n + 1) * sizeof *g->chd_cell);
  g->chd_boundary = malloc((n + 1) * sizeof *g->chd_boundary);
  if (!g->chd_cell || !g->chd_boundary) return AQ_ERR_NOMEM;
  for (int32_t k = 0; k < g->nlay; k++)
    for (int32_t e = 0; e < g->ncpl; e++) {
      int32_t c = k * g->ncpl + e;
      if (owner[e] < 0 || g->idomain[c] < 1) continue;
      g->chd_cell[g->nchd] = c;
      g->chd_boundary[g->nchd++] = owner[e];
    }
  return AQ_OK;
}

aq_status aq_mf6_chd_cells_(const aq_model *m, const aq_mesh2d *b, aq_mf6 *g) {
  int32_t *owner = malloc(((size_t)b->nelems + 1) * sizeof *owner);
  aq_status s = owner ? chain_owners(m, b, owner, &g->nchd_shared) : AQ_ERR_NOMEM;
  if (!s) s = chd_list(m, owner, g);
  free(owner);
  return s;
}
