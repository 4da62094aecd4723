/* aq_river_tuning.h -- every tuning constant of the river stage, once,
 * with the reason for its value (docs/tuning.md lists them). */
#ifndef AQ_RIVER_TUNING_H
#define AQ_RIVER_TUNING_H

/* Turns below this sine (about 0.057 degrees) are "straight through" for
 * the banks: the mitre of two nearly parallel offset lines is
 * ill-conditioned, so there the bank joins them at their feet, up to
 * h (1 - cos turn) off either line (5e-7 h at most). */
#define AQ_RIVER_STRAIGHT_SIN 1e-3
/* Two width edges of different half widths meeting at an obtuse sector
 * (over 90 degrees) whose mitre lies farther than this many times the
 * larger half width from the point join with a step at their two offset
 * feet instead, as when straight through: the mitre of nearly parallel
 * offset lines runs far along the narrower reach (4 to 5 times the half
 * width for widths 260 and 560 m meeting 7 degrees off straight) and
 * leaves a junction polygon with 1-degree corners no quad mesh fits.  2:
 * above the sqrt(2) an obtuse sector between equal half widths reaches,
 * so equal widths keep their mitres. */
#define AQ_RIVER_MITRE_LIMIT 2.0
/* Edges at a point whose directions have a smaller cross product (and do
 * not run straight through) overlap: the model is refused. */
#define AQ_RIVER_OVERLAP_SIN 1e-9
/* Two half widths this close (relative) are equal: straight through, the
 * two foot points become one. */
#define AQ_RIVER_EQUAL_HALF_WIDTH 1e-12
/* River checker: bank offset tolerance, relative to W (plus a few ulps of
 * the largest coordinate). */
#define AQ_RIVER_CHECK_BANK 1e-9

#endif
