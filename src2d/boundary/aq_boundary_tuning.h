/* aq_boundary_tuning.h -- every tuning constant of the boundary stage,
 * once, with the reason for its value (docs/tuning.md lists them).
 * Angles in degrees where the value is an exact function of one
 * (tests/unit/test_boundary.c checks the double). */
#ifndef AQ_BOUNDARY_TUNING_H
#define AQ_BOUNDARY_TUNING_H

/* Feature-size limit (aq_feature.c): the spacing is at most AQ_FS_FACTOR
 * times the local feature size: one boundary edge across a thin strip. */
#define AQ_FS_FACTOR 1.0
/* ... and at least AQ_FS_FLOOR times the model's: a near-touching pair of
 * edges must not explode the node count. */
#define AQ_FS_FLOOR 1e-3
/* ... and grows by at most AQ_FS_GRADE per unit length: out of a thin part
 * by a factor 1.5 per spacing, smooth for the triangles. */
#define AQ_FS_GRADE 0.5
/* A boundary node whose edges are all shorter than this share of its
 * spacing takes the longest as its spacing (aq_boundary.c,
 * limit_to_close_points): model points four times closer than the
 * spacing; the discretiser's own edges are never that much shorter. */
#define AQ_CLOSE_POINTS 0.25
/* Relative margin below which a spacing counts as unchanged by the limit
 * (rounding of equal values must not make a limited table). */
#define AQ_FS_CHANGED 1e-12
/* Half-angle of the cone around a point's tangent line whose points do not
 * limit its spacing: a chain of gently turning edges is one feature. */
#define AQ_FS_CONE_DEG 40.0
/* Its cosine, cos(AQ_FS_CONE_DEG * pi / 180) as a double. */
#define AQ_FS_CONE 0.766044443118978
/* Its sine, sin 40 degrees to 15 digits: not the exact double (that is
 * ...5393), kept as the meshes were made with it. */
#define AQ_FS_CONE_SIN 0.642787609686539
/* A point on the cone's edge, within this cosine, counts as outside it
 * (the cone's edge points are computed with rounding). */
#define AQ_FS_CONE_SLACK 1e-9
/* Thin tips (tri mode only, aq_feature.c): the two sides of a corner
 * under this angle limit each other's spacing (the strip between them is
 * as wide as its boundary edges), so triangles away from the tip keep
 * their 20 degrees.  Wider corners get no tip (their triangles were
 * over 20 degrees already; up to AQ_FS_WEDGE_DEG their sides still limit
 * each other, below), and at 25 degrees a river junction's bank
 * corners (tests/data/models/basin_strip_residual.aqm) lost 1.3 degrees
 * of their smallest angle. */
#define AQ_FS_THIN_DEG 20.0
/* Its sine, sin(AQ_FS_THIN_DEG * pi / 180) as a double. */
#define AQ_FS_THIN_SIN 0.3420201433256687
/* Wedges (tri mode, aq_feature_grid.c): the two sides of a corner under
 * this angle but not thin (no frozen tip) also limit each other beyond
 * half the tip's length.  A 30 to 38 degree river junction corner, its
 * sides graded along the boundary only, kept one triangle with its three
 * nodes on the boundary spanning the wedge, of 18.4 to 18.7 degrees
 * (test_river_sweep's basin variants); 40 degrees is where the angle
 * check (tests/cli/thin_tri_angles.py) stops exempting a corner. */
#define AQ_FS_WEDGE_DEG 40.0
/* Its sine, sin(AQ_FS_WEDGE_DEG * pi / 180) as a double. */
#define AQ_FS_WEDGE_SIN 0.6427876096865393
/* ... and only where the other side runs beside the point: its part
 * nearest the point reaches this share of the point's distance to the
 * tip (a wedge's foot lies at cos(angle) > 0.93 of it; a short edge that
 * turns away at once is no wedge). */
#define AQ_FS_THIN_REACH 0.5
/* The tip's length, in the tip point's spacing: the first boundary edge
 * from the tip is as long as the spacing asks there, and the spacing
 * follows the width only beyond it (finite node count: about
 * ln(L / tip) / sin(angle) per side). */
#define AQ_FS_TIP 1.0
/* ... at most this share of the shortest model edge at the tip point, so
 * that a short edge keeps a part that follows the width (two thin ends
 * leave a fifth between them), and the same on both sides of the tip. */
#define AQ_FS_TIP_MAX 0.4
/* The tip's spacing, in its length: the integral of 1/h over the tip is
 * 0.8, so rounding of the edge count puts the first node past the tip's
 * end (into the part that follows the width), not inside it, on every
 * piece of 6 edges or more (parity's extra edge included). */
#define AQ_FS_TIP_STRETCH 1.25
/* A tip that another feature limits below its spacing is shortened to
 * this share under the length whose spacing meets the limit (the limit
 * grows towards the tip, so the shorter zone is met; the margin keeps the
 * comparison away from rounding) ... */
#define AQ_FS_TIP_SHORTEN_MARGIN 0.01
/* ... but not below this share of its length (a well or an edge at the
 * tip: the zone is then not frozen, the spacing graded from the limit). */
#define AQ_FS_TIP_SHORTEN_MAX 0.1
/* Walks of a piece while its tip zones shorten (then the zone is not
 * frozen), and rounds over all pieces while a tip shortened (every side
 * of a corner the same tip). */
#define AQ_FS_TIP_PASSES 4
#define AQ_FS_TIP_ROUNDS 4
/* The two samples at a tip's end are this share of its length apart (a
 * jump in the spacing table; the node placement needs a length > 0). */
#define AQ_FS_TIP_GAP 1e-9
/* Discretisation: a piece whose end spacings differ by less than this
 * relative amount has constant spacing (the log formula would cancel). */
#define AQ_SPACING_CONSTANT_REL 1e-12
/* Validator: a node may lie this fraction of its spacing off the point its
 * segment parameter gives (arc-length inversion is iterative). */
#define AQ_BOUNDARY_CHECK_ON_SEG 1e-6

#endif
