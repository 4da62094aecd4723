/* aq_randmodel.h -- seeded generators of valid .aqm model TEXT for tests.
 *
 * Every generator returns a malloc'd NUL-terminated model text (caller
 * frees), deterministic for a seed.  Models have only 2D statements (no
 * surfaces or layers).  The spacings are chosen well below the edge
 * lengths (at most 0.4 times the shortest edge at a point), so boundary
 * discretisation can meet the spacing within tight bounds.
 *
 *   polar:    star-shaped outline (polygon or closed curve), split into
 *             2..40 domains by rings (closed polylines or curves) and
 *             radial interfaces from a centre point or from the innermost
 *             ring; random spacings (up to ~3x between neighbours), some
 *             holes, wells and a river along a radial interface.
 *   grid:     nx x ny unit squares (side 10), random spacing per point.
 *   touching: two squares sharing an edge inside an outer square.
 *   holes:    a square with nholes polygonal holes (one maybe filled by an
 *             island domain).
 *   strip:    a thin strip 100 x 0.8 in two domains.
 *   graded:   2 x 2 domains over 100 x 100, spacing graded 100:1 in x.
 */
#ifndef AQ_RANDMODEL_H
#define AQ_RANDMODEL_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_types.h"
#include "aq_status.h"

char *aq_randmodel_polar(uint64_t seed);
char *aq_randmodel_grid(uint64_t seed, int nx, int ny);
char *aq_randmodel_touching(uint64_t seed);
char *aq_randmodel_holes(uint64_t seed, int nholes);
char *aq_randmodel_strip(uint64_t seed);
char *aq_randmodel_graded(uint64_t seed);
/* well near corner: the square 100 x 100 of spacing 5 with one well (spacing 5)
 *             at (x, y) (issue 20: wells a fraction of the spacing from
 *             the corner at the origin folded quads).
 * well cluster: that square with 3..8 wells (spacings 1, 2 or 5) within 8
 *             of a point near a random corner, at least 0.05 apart and
 *             0.05 inside. */
char *aq_randmodel_well_near_corner(double x, double y);
char *aq_randmodel_well_cluster(uint64_t seed);

/* The families by number, as the sweeps of the tests walk them: -1 polar,
 * 0 grid 3x2, 1 touching, 2 holes(3), 3 strip, 4 grid 4x4, 5 holes(1),
 * 6 grid 6x6, 7 graded (the large one).  NULL for another number. */
char *aq_randmodel_family(int family, uint64_t seed);

/* Polar model for `seed` parsed by aq_model_parse.  If the parser rejects
 * a generated text, the generator is retried with derived seeds (up to 20
 * times); *rejected (may be NULL) receives the number of rejected texts.
 * Out: *out (aq_model_destroy) and, if text != NULL, *text (free).
 * Returns the last parser status on failure, with d filled. */
aq_status aq_randmodel_polar_model(uint64_t seed, aq_model **out, char **text,
                                   int *rejected, aq_diag *d);

/* Parse a generated text (name "<randmodel>"); convenience for tests. */
aq_status aq_randmodel_parse(const char *text, aq_model **out, aq_diag *d);

/* The aqmesh program's path up to triangles for a generated text: parse,
 * build the boundary, mesh in square mode (the input of the quad stage).
 * Out: *mod, *b, *m (each NULL until made; the caller destroys them, also
 * after a failure, with aq_randmodel_square_mesh_free).  The first
 * failing stage's status, with d filled. */
aq_status aq_randmodel_square_mesh(const char *text, aq_model **mod, aq_boundary **b,
                                   aq_mesh2d **m, aq_diag *d);
/* Destroys what aq_randmodel_square_mesh made (any of them may be NULL). */
void aq_randmodel_square_mesh_free(aq_model *mod, aq_boundary *b, aq_mesh2d *m);

#endif /* AQ_RANDMODEL_H */
