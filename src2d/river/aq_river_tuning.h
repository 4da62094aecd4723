/* aq_river_tuning.h -- every tuning constant of the river stage, once,
 * with the reason for its value (docs/tuning.md lists them). */
#ifndef AQ_RIVER_TUNING_H
#define AQ_RIVER_TUNING_H

/* Turns below this sine (about 0.057 degrees) are "straight through" for
 * the banks: the mitre of two nearly parallel offset lines is
 * ill-conditioned, so there the bank joins them at their feet, up to
 * h (1 - cos turn) off either line (5e-7 h at most). */
#define AQ_RIVER_STRAIGHT_SIN 1e-3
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
