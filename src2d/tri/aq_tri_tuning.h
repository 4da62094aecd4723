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
/* Fans (aq_tri_fan.c): a corner at a line or curve node whose two
 * boundary edges differ in length by more than this ratio gets one (the
 * front grades a ratio of 4 within 180 degrees; beside a thin wedge's
 * tip edge the ratio is 1 / sin(angle), 57 at 1 degree). */
#define AQ_FAN_RATIO 4.0
/* ... with a triangle per this many degrees of the corner: 30 degrees
 * and a growth of 2 per triangle give angles of 30, 26 and 124. */
#define AQ_FAN_STEP_DEG 30.0
/* ... and at least one per this growth of the spokes' length (at 30
 * degrees a growth of 2.2 leaves an angle of 20.5: the 0.5-degree wedge,
 * a ratio of 114, takes 7 triangles). */
#define AQ_FAN_MAX_GROWTH 2.0
/* ... in corners up to this many degrees (a line node's is 180, a curve
 * node's a little more or less). */
#define AQ_FAN_MAX_CORNER_DEG 200.0
/* The spokes' spacing, in their length: a fan triangle's circumradius
 * is about 1.2 times its inner spoke, and with 1.5 the front accepts it
 * as it is. */
#define AQ_FAN_H 1.5
/* A corner's walk gives up after this many triangles (a guard: before
 * the front a boundary node's star may hold many long triangles). */
#define AQ_FAN_MAX_STAR 4096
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

#endif
