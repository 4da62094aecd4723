/* aq_tri_domains.h -- the triangle stage domain by domain, on several
 * threads, merged into one triangle mesh.
 *
 * Once the boundary is discretised (aq_boundary_build: an interface is
 * discretised once, for both its domains) the domains' constrained
 * Delaunay meshes are independent: the triangle stage never adds a
 * boundary node (no boundary edge is split; interior points too near a
 * boundary edge are refused) and never moves one (its smoothing and angle
 * repair move interior points only), so each domain can be meshed from a
 * sub-boundary of its own (aq_subdomain_internal.h) and the meshes glued
 * at the shared boundary nodes.  The merge checks that no boundary node
 * moved.
 *
 * The merged mesh numbers the boundary nodes first, in the boundary's
 * order, then the wells in the boundary's order (as aq_tri_mesh does),
 * then each domain's interior nodes in domain order, and the triangles in
 * domain order.  Every domain is meshed into its own slot, whatever the
 * threads; the threads only choose who meshes which domain (largest
 * first), so the mesh is bit-identical for every thread count.
 *
 * A model of one domain, and square mode (opts->square_points, the
 * triangles of a quad mesh), are meshed by aq_tri_mesh directly, as one
 * mesh of the whole: the quad meshes made from domains triangulated apart
 * were another valid conversion, better on some models and worse on
 * others (docs/benchmarks.md), so quad meshes stay those the quad stage
 * was tuned on.  When a domain fails, the whole boundary is
 * meshed by aq_tri_mesh once more, on the calling thread, and its result
 * is taken: so a failure is reported exactly as aq_tri_mesh reports it
 * (its node and well numbers are the whole boundary's), whatever the
 * threads.
 */
#ifndef AQ_TRI_DOMAINS_H
#define AQ_TRI_DOMAINS_H

#include "aq_boundary.h"
#include "aq_tri.h"
#include "aq_types.h"

/* Mesh every domain of bnd (a boundary as aq_boundary_build gives it) on
 * `threads` threads (>= 1; more than the domains are not started).
 * opts may be NULL.  Out: *out (caller owns, aq_mesh2d_destroy): triangles
 * only, numbered as above; *ran (may be NULL): the threads that meshed
 * the domains apart (at most one per domain), 0 when aq_tri_mesh meshed
 * the whole. */
aq_status aq_tri_domains_mesh(const aq_boundary *bnd, const aq_tri_opts *opts, int threads,
                              aq_mesh2d **out, int *ran, aq_diag *d);

#endif /* AQ_TRI_DOMAINS_H */
