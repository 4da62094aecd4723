/* aq_import_topo.h -- the topology of imported zone polygons: one shared
 * vertex set, rings as vertex lists, edges with their users, and the
 * chains between characteristic points.  Pure geometry (no GDAL), used by
 * aq_import.c and the unit tests.
 *
 *   aq_topo_build: snap vertices closer than tol to one vertex, insert into
 *     every ring edge the vertices of other rings within tol of it (so a
 *     shared border has the same vertex list on both sides), count each
 *     edge's rings, and refuse what is no partition: an edge in three rings,
 *     edges of two zones that cross (an overlap), and outline edges of two
 *     zones closer than the local spacing but farther than tol (a gap), and
 *     areas enclosed by zones that belong to none (a gap, unless the area is
 *     one zone's own hole ring).
 *     Every refusal names a point (x y) and the feature ids.
 *   aq_topo_add_point: a point on the borders (a river's or a boundary's
 *     end) as a vertex of every ring through it.
 *   aq_topo_finish: characteristic vertices (degree != 2 in the edge graph,
 *     added points, and corners: a turn sharper than corner_deg between two
 *     edges each at least corner_len x the local spacing long) and the
 *     chains between them.
 *   aq_topo_path: the vertices of the edges that follow a polyline.
 *
 * Everything is owned by the aq_topo (aq_topo_free).
 */
#ifndef AQ_IMPORT_TOPO_H
#define AQ_IMPORT_TOPO_H

#include <stdint.h>

#include "aq_status.h"

/* Zone polygons as read (In, not owned by the topology, copied). */
typedef struct aq_topo_input {
  int32_t nparts;            /* polygon parts: one domain each             */
  const int64_t *part_fid;   /* [nparts] feature id of the part            */
  const double *part_spacing;/* [nparts] spacing, > 0                      */
  const int32_t *part_ring_start; /* [nparts+1] into rings; first: outer   */
  int32_t nrings;
  const int32_t *ring_start; /* [nrings+1] into xy points                  */
  const double *xy;          /* [2*ring_start[nrings]], closing point not repeated */
} aq_topo_input;

enum { AQ_TOPO_CHAR = 1, AQ_TOPO_KEEP = 2, AQ_TOPO_BREAK = 4 };

typedef struct aq_topo {
  double tol;                /* snap tolerance                              */
  double corner_deg;         /* In, before aq_topo_finish: corners (0: none) */
  double corner_len;         /* In: their edges' least length / spacing     */
  int32_t nparts, nrings;
  int64_t *part_fid;         /* [nparts]                                    */
  int32_t *ring_part;        /* [nrings]                                    */
  int32_t *part_ring_start;  /* [nparts+1]                                  */
  int32_t nv, capv;          /* vertices                                    */
  double *vxy;               /* [2*nv]                                      */
  double *vsp;               /* [nv] smallest spacing of the parts using it */
  uint8_t *vflag;            /* [nv] AQ_TOPO_* bits                         */
  int32_t *ring_start;       /* [nrings+1] into ring_v                      */
  int32_t *ring_v;           /* vertex indices, first not repeated          */
  int32_t ne;                /* undirected edges                            */
  int32_t *e_v;              /* [2*ne] end vertices                         */
  int32_t *e_use;            /* [ne] rings using it (1: outline, 2: interface) */
  int32_t *e_ring;           /* [2*ne] the rings using it (-1 if none)      */
  int32_t *ve_start, *ve_e;  /* vertex -> edges (CSR), after aq_topo_finish */
  int32_t nchains;           /* after aq_topo_finish                        */
  int32_t *chain_start;      /* [nchains+1] into chain_v                    */
  int32_t *chain_v;          /* vertices from one characteristic one to the next */
} aq_topo;

/* Build the topology of in with snap tolerance tol > 0.  Out: *t (free
 * with aq_topo_free, also after an error).  AQ_ERR_GEOMETRY with the
 * location and feature ids for an overlap, a gap, an edge in three rings
 * or a ring of fewer than 3 distinct points; AQ_ERR_NOMEM. */
aq_status aq_topo_build(const aq_topo_input *in, double tol, aq_topo *t, aq_diag *d);

/* The vertex at (x, y): an existing one within tol, or a new one on the
 * nearest edge within tol (inserted into every ring using that edge),
 * marked AQ_TOPO_CHAR.  Out: *v.  AQ_ERR_GEOMETRY when no border is within
 * tol; AQ_ERR_NOMEM.  Only before aq_topo_finish. */
aq_status aq_topo_add_point(aq_topo *t, double x, double y, int32_t *v, aq_diag *d);

/* Characteristic vertices, vertex->edge adjacency and chains (every edge
 * in one chain).  AQ_ERR_NOMEM. */
aq_status aq_topo_finish(aq_topo *t, aq_diag *d);

/* The vertices from v0 to v1 along edges of use count `use` (2: interfaces
 * for rivers, 1: the outline for boundaries) whose points all lie within
 * tol of the polyline pl[2*npl].  Out: *path (caller frees), *npath.
 * AQ_ERR_GEOMETRY when no such path exists; AQ_ERR_NOMEM. */
aq_status aq_topo_path(const aq_topo *t, int32_t v0, int32_t v1, int use, const double *pl,
                       int32_t npl, int32_t **path, int32_t *npath, aq_diag *d);

/* Distance from p to the polyline pl[2*n]. */
double aq_topo_dist_polyline(const double *p, const double *pl, int32_t n);

void aq_topo_free(aq_topo *t);

#endif /* AQ_IMPORT_TOPO_H */
