/* aq_tri_tuning.h -- every tuning constant of the triangle stage, once,
 * with the reason for its value (docs/tuning.md lists them).  Lengths are
 * fractions of the local spacing h. */
#ifndef AQ_TRI_TUNING_H
#define AQ_TRI_TUNING_H

/* A triangle is accepted when R * sqrt(3) / h < AQ_RHO_ACCEPT: loose
 * enough that the front stops, tight enough for near-equilateral shapes. */
#define AQ_RHO_ACCEPT 1.40
/* A new point nearer than this fraction of its spacing to a boundary
 * edge is refused: it would make a sliver against the boundary. */
#define AQ_MIN_DIST_BOUNDARY 0.40
/* Area of the equilateral triangle of side 1 (sqrt(3)/4 to 7 digits):
 * the reservation estimate counts triangles of the mean spacing. */
#define AQ_REFINE_EQUI_AREA 0.4330127
/* Cap of the estimate, so that reservations stay within int32 indices. */
#define AQ_REFINE_MAX_EST 1.5e9
/* Triangles reserved per estimated triangle (a little slack: no regrowth). */
#define AQ_REFINE_TRIS_PER_POINT 1.15
/* Points reserved per estimated triangle (about one point per two triangles). */
#define AQ_REFINE_POINTS_PER_EST 0.6
/* The front stops after this many points per estimated triangle (plus
 * 10000): a guard against a spacing field that never closes. */
#define AQ_REFINE_MAX_POINTS_PER_EST 4.0
/* Square placement: a point within this fraction of h of a vertex is
 * dropped (it would only make a short edge for the quad pairing). */
#define AQ_SQUARE_NEAR_VERTEX 0.55
/* Square placement: a front edge whose direction has a cosine above this
 * with an axis of the square field runs along it (cos 22.5 degrees, to 5
 * digits: the value the meshes were made with, so not an exact cosine). */
#define AQ_SQUARE_AXIS_COS 0.92388
/* Spacing grade (aq_tri_grade.c): a node's spacing counts as lowered by
 * the feature size when below its model spacing by this relative margin
 * (rounding of equal values must not count). */
#define AQ_GRADE_LOWERED 1e-9
/* Angle repair (aq_tri_angles.c): interior points of triangles with an
 * angle under this many degrees try to raise their star's smallest angle;
 * a little above the 20 degrees asked of tri mode (issue 20), so that a
 * triangle just over it is not left where a move would help. */
#define AQ_TRI_REPAIR_DEG 24.0
/* Rounds of the repair (each followed by Lawson flips): after the first
 * the flips seldom open new chances, so a few bound the cost. */
#define AQ_TRI_REPAIR_ROUNDS 4
/* A move must raise the star's smallest angle by this many radians
 * (about 0.006 degrees), so rounding cannot make points wander. */
#define AQ_TRI_REPAIR_GAIN 1e-4
/* Stars of more triangles are left as they are (no buffer beyond it). */
#define AQ_TRI_REPAIR_MAX_STAR 64
/* Quality refinement (aq_tri_quality.c): triangles away from model points
 * with an angle under this many degrees get an off-centre point (the 20
 * degrees asked of tri mode, issue 20). */
#define AQ_TRI_QUALITY_DEG 20.0
/* The off-centre is the apex of the isosceles triangle of this angle on
 * the bad triangle's shortest edge (or the circumcentre when nearer):
 * 60 degrees makes the new triangle on that edge equilateral. */
#define AQ_TRI_QUALITY_APEX_DEG 60.0
/* A point nearer a boundary edge than this many times the edge it was
 * placed on is refused (boundary edges are never split; the angle test
 * of the insertion refuses most such points anyway). */
#define AQ_TRI_QUALITY_BND_DIST 0.1
/* Insertions per bad triangle at the start, plus a constant: the step
 * ends even where a boundary cannot be met. */
#define AQ_TRI_QUALITY_MAX_PER_BAD 50
#define AQ_TRI_QUALITY_MAX_EXTRA 1000
/* Rounds of the quality refinement, a repair of the free angles between
 * two (points the insertions left where a move now helps). */
#define AQ_TRI_QUALITY_ROUNDS 2

#endif
