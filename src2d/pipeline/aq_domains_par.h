/* aq_domains_par.h -- the triangle and quad stages domain by domain, on
 * several threads, merged into one mesh.
 *
 * Once the boundary is discretised (aq_boundary_build: an interface is
 * discretised once, for both its domains) the domains are independent:
 * each gets its own sub-boundary (aq_subdomain_internal.h), its own
 * constrained Delaunay mesh (aq_tri_mesh) and, for quads, its own
 * conversion (aq_quad_convert).  Interface nodes are shared, so they must come out
 * of every domain where they went in: the quad stage may slide a boundary
 * node along its segment while smoothing, which is kept for outer
 * segments (one domain owns them) and switched off for interface nodes
 * (their segment is hidden from the quad stage, node_seg -1, and put back
 * afterwards); the merge checks that no interface node moved.  The quad
 * stage adds template points only on outer edges.  Once merged, the quads
 * are smoothed again from the interface nodes (aq_quad_resmooth.h), on one
 * thread, seeing both sides as a conversion of the whole mesh would.
 *
 * The merged mesh numbers the boundary nodes first, in the boundary's
 * order, then the wells in the boundary's order (as aq_tri_mesh does),
 * then each domain's own nodes (template points, interior nodes) in domain
 * order, and the elements in domain order.  Each domain
 * is meshed into its own slot and every domain always takes this path
 * (one thread does the same work in turn), so the result is bit-identical
 * whatever the number of threads; the threads only choose who meshes
 * which domain (largest first).  The stages run one after the other:
 * all triangles, then all quads (wall time per stage).
 */
#ifndef AQ_DOMAINS_PAR_H
#define AQ_DOMAINS_PAR_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_quad.h"
#include "aq_tri.h"
#include "aq_types.h"

typedef struct aq_domains_opts {
  int threads;          /* In: worker threads (>= 1; 0: the online processors) */
  int quads;            /* In: 1 convert to quads after the triangles          */
  int check_parity;     /* In: with quads, check each domain's triangles with
                           parity (AQ_CHECK_PARITY) before converting them     */
  aq_tri_opts tri;      /* In: for aq_tri_mesh                                 */
  aq_quad_opts quad;    /* In: for aq_quad_convert                             */
  void (*stage)(void *user, const char *name); /* In: NULL, or called on the
                           calling thread as each stage begins: "triangles",
                           "quads" (for progress)                            */
  void *stage_user;     /* In: passed to stage, not owned                      */
} aq_domains_opts;

/* Results, owned by the struct (aq_domains_result_free). */
typedef struct aq_domains_result {
  aq_mesh2d *mesh;               /* the merged mesh (NULL on failure)        */
  int32_t *tris_per_domain;      /* [ndomains] triangles of the Delaunay mesh */
  int32_t *tri_nodes_per_domain; /* [ndomains] its nodes per domain          */
  int32_t tri_nodes_total;       /* nodes of all triangle meshes, merged     */
  aq_quad_stats *qstats;         /* [ndomains]; NULL without quads           */
  int threads;                   /* threads that ran                         */
  double t_tri, t_quad;          /* wall seconds of each stage               */
  double *cpu_tri, *cpu_quad;    /* [ndomains] CPU seconds of each domain's
                                    triangles and quads (its thread's clock:
                                    what the threads could share, whatever
                                    else runs on the machine)              */
} aq_domains_result;

/* Mesh every domain of bnd (a boundary as aq_boundary_build gives it).
 * Out: *out (free it with aq_domains_result_free in every case).  On
 * failure: the status and diagnostic of the first failing domain in
 * domain order; a stage's message names it "domain K: ...". */
aq_status aq_domains_mesh(const aq_boundary *bnd, const aq_domains_opts *o,
                          aq_domains_result *out, aq_diag *d);

void aq_domains_result_free(aq_domains_result *r);

/* The number of online processors (at least 1). */
int aq_domains_online_cpus(void);

#endif /* AQ_DOMAINS_PAR_H */
