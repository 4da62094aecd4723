/* aq_model_tuning.h -- the reader's limits on spacings, with the reason for
 * each value. */
#ifndef AQ_MODEL_TUNING_H
#define AQ_MODEL_TUNING_H

/* A spacing below this share of the model's size (its largest coordinate
 * or extent) is refused: the discretised nodes would lie closer than
 * doubles (2^-52 relative) and the predicates can tell apart, and
 * boundary nodes would coincide. */
#define AQ_SPACING_MIN_REL 1e-9
/* Most triangles a model may need: the meshes index element corners as
 * 4 * element in int32 (2^31 / 4), and 5e8 triangles already need tens of
 * gigabytes. */
#define AQ_MAX_TRIANGLES 5e8
/* Area of the equilateral triangle of side 1: a domain of area A meshed
 * with spacings up to h needs at least about A / (this * h^2) triangles. */
#define AQ_TRIANGLE_AREA_UNIT 0.4330127018922193

#endif
