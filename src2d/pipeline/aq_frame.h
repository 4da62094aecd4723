/* aq_frame.h -- the model's own frame: the 2D stages (boundary, triangles,
 * quads) run on coordinates that do not depend on where the model sits or
 * on its unit of length.
 *
 * The mesher is a chain of thousands of discrete decisions (a point
 * accepted or not, an edge flipped or not, which of two equal-cost segments
 * takes a parity node).  A change in the last bit of one coordinate can
 * flip one of them and the mesh that follows differs by a few percent: a
 * model translated by (1e6, -5e6) is such a change, because its
 * coordinates carry fewer bits below the unit.  No tolerance can make
 * thousands of thresholds agree; identical input bits can.  So:
 *
 *   u = round_to_grid((x - x0) / L),   h_frame = round_rel(h / L)
 *
 * with (x0, y0) the lower-left corner of the points' bounding box and L its
 * larger side.  x0 and L move and scale with the model, so every
 * translated or scaled copy of a model gives the same frame coordinates up
 * to a few units in the last place, and rounding them to a grid of 2^-20
 * (coordinates, absolute in the frame) and to 20 significant bits
 * (spacings) makes them the same bits, unless a value lies within those
 * few units of a rounding boundary (for a model of size L translated by D
 * the odds per coordinate are about D / L * 2^-32).  The snapping moves a
 * point by at most 2^-21 L (1.2 cm on a 25 km basin); when the snapped
 * model is no longer valid (points that close), or has a point within
 * AQ_FRAME_NEAR grid steps of an edge across, the frame falls back to
 * unsnapped frame coordinates, then to the world coordinates themselves.
 *
 * After the 2D stages, aq_frame_restore maps the boundary and the mesh back
 * to world coordinates: model points and wells exactly where the model
 * puts them, nodes on straight segments on the world segment, nodes on
 * curves on the curve mapped back, interior nodes by x0 + L u.
 */
#ifndef AQ_FRAME_H
#define AQ_FRAME_H

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* Frame coordinates are multiples of 2^-AQ_FRAME_BITS, spacings keep
 * AQ_FRAME_BITS significant bits. */
#define AQ_FRAME_BITS 20
/* The snapped frame is not used when a loop point lies within this many
 * grid steps of a loop edge across (a pinch, issue 20): a snapping move
 * of half a step turns a corner across such a gap by up to 1/128 rad
 * (0.45 degrees) once the nodes are back at the model's coordinates; a
 * 2.6e-7 m gap under a 40 m model (0.007 steps) turned the quads there
 * to scaled Jacobians of 0.008.  Models with points that near are rare
 * (the regression models' nearest, holes_close, are 524 steps apart). */
#define AQ_FRAME_NEAR 64.0

typedef enum aq_frame_kind {
  AQ_FRAME_SNAPPED = 0,  /* normalised and snapped: canonical bits        */
  AQ_FRAME_SCALED = 1,   /* normalised only (the snapped model was invalid) */
  AQ_FRAME_WORLD = 2     /* world coordinates (x0 = y0 = 0, scale 1)       */
} aq_frame_kind;

typedef struct aq_frame {
  double x0, y0;       /* world position of frame point (0, 0)            */
  double scale;        /* world length of one frame unit (> 0)            */
  aq_frame_kind kind;
  /* The model in frame coordinates: a shallow copy of the world model in
   * which point_xy, point_spacing, loop_pts and well_domain are the
   * frame's own arrays (owned, freed by aq_frame_free); every other
   * pointer is the world model's (not owned), which must outlive it. */
  aq_model view;
} aq_frame;

/* Set up the frame of a valid world model `m`; normalise 0 asks for the
 * world frame (the mesh then depends on position and unit: for tests that
 * show it).  Out: *f (aq_frame_free).  AQ_ERR_NOMEM only. */
aq_status aq_frame_begin(const aq_model *m, int normalise, aq_frame *f, aq_diag *d);

/* "snapped", "scaled" or "world". */
const char *aq_frame_kind_name(aq_frame_kind k);

/* Record f in b (frame_origin, frame_scale) so that messages of the later
 * stages can name world positions; b was built from f->view. */
void aq_frame_tag(const aq_frame *f, aq_boundary *b);

/* Map the boundary b and the mesh (both built from f->view; mesh may be
 * NULL) back to world coordinates in place: positions, spacings and the
 * boundary's segment geometry (so aq_boundary_eval gives world positions).
 * m is the world model f was made from. */
void aq_frame_restore(const aq_frame *f, const aq_model *m, aq_boundary *b, aq_mesh2d *mesh);

/* Free the frame's arrays (NULL-safe on a zeroed frame). */
void aq_frame_free(aq_frame *f);

#endif /* AQ_FRAME_H */
