/* aq_layer_volume.h -- the volume oracle: does a 3D mesh hold the MODEL's
 * layers?
 *
 * aq_mesh3d_check() compares a 3D mesh with the 2D mesh it was extruded
 * from (indices, Jacobians, matching faces), and the elevations of its
 * nodes come from the layer stack (aq_stack) that the same code built, so
 * a wrong surface, a wrong pinch-out or a lost column goes unseen.  This
 * validator reads only the 3D mesh's cells (types, nodes, coordinates,
 * LayerIDs, SublayerIDs, MaterialIDs, DomainIDs), the 2D mesh's nodes
 * and elements, and the model's surfaces, layers and `option
 * min-thickness`.  It never reads an aq_stack:
 *
 *   1. At every 2D node it evaluates the model's surfaces itself
 *      (constant: Z; plane: Z0 + DZDX x + DZDY y; raster: bilinear sample
 *      through layers/aq_raster.h), and applies the model format's (docs/model-format.md) pinch-out
 *      rule, restated here per node: with min-thickness T, the top and
 *      bottom surfaces stay, each intermediate surface (top down) is
 *      lowered to the one above it and raised to the bottom; a layer with
 *      thickness <= 0 or < T is thin; if every layer is thin while top >
 *      bottom, the thickest (the topmost of equals) is not; each run of
 *      adjacent thin layers collapses to one elevation: the top's if the
 *      run holds layer 0, the bottom's if it holds the last layer, else
 *      the mean of the two surfaces that bound the run.  Without T only
 *      zero-thickness layers are thin, and a crossing is an error.  A
 *      layer's N sublayer levels lie at equal steps between its surfaces.
 *   2. A column is split into two triangle columns exactly where
 *      extrude/aq_extrude.h says (a quad whose vertical edges collapse in
 *      a pattern other than none, all or two adjacent in some sublayer;
 *      along its shorter diagonal, 0-2 on a tie), decided from those
 *      levels.  The expected volume of layer l is the integral over the
 *      2D mesh of its nodal thickness interpolated on each element: the
 *      isoparametric bilinear interpolant on a quadrilateral (2x2 Gauss,
 *      exact: thickness times Jacobian is at most bicubic), area times
 *      mean thickness on a triangle (and on each half of a split quad).
 *      That is exactly the volume of the cells a column with vertical
 *      edges has, so the sum of aq_cell_volume() over the cells with
 *      LayerIDs == l must agree with it within
 *        AQ_LAYER_VOLUME_REL * expected
 *        + 64 eps * sum over elements (sublayers * area * max |z|
 *                                      + max |x, y| * perimeter * thickness),
 *      the second term being the rounding of the coordinates (no absolute
 *      epsilon).  The total volume must also agree with the integral of
 *      top minus bottom, which does not depend on the pinch-out rule.
 *   3. Every cell sits in one column: its nodes lie vertically over 2D
 *      nodes (x, y bit for bit) that are all nodes of one 2D element (a
 *      triangle footprint inside a quad only when step 2 split that quad,
 *      and then one of its two halves), whose domain is the cell's
 *      DomainIDs; its MaterialIDs is its layer's material.  Per sublayer,
 *      the number of cells and the sum of their footprint areas equal
 *      those of the columns (or column halves) that have some thickness
 *      there (a slot whose vertical edges all collapse has no cell).
 *
 * Cost: linear in the 3D mesh: one pass over the 2D nodes x layers, one
 * over the 2D elements x sublayers, one over the cells (a cell volume
 * each, as aq_mesh3d_volumes), plus reading each raster surface once:
 * 7.1-7.7 s of CPU on 10 million hexahedra (bench_extrude), three
 * quarters of it in aq_cell_volume.
 */
#ifndef AQ_LAYER_VOLUME_H
#define AQ_LAYER_VOLUME_H

#include <stdint.h>

#include "aq_extrude.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* Relative volume tolerance per layer (see item 2 above). */
#define AQ_LAYER_VOLUME_REL 1e-9

/* Figures of one check; arrays owned by the struct (aq_layer_volume_free). */
typedef struct aq_layer_volume {
  int32_t nlayers;
  double *expected;       /* Out: [nlayers] integral of the model's thickness   */
  double *mesh;           /* Out: [nlayers] sum of the cell volumes             */
  double *bound;          /* Out: [nlayers] the tolerance |mesh - expected| met  */
  double *rel_error;      /* Out: [nlayers] |mesh - expected| / expected (0 when
                           *      both are 0, +inf when only expected is 0)     */
  int32_t *expected_cells;/* Out: [nlayers] cells the columns must have         */
  int32_t *mesh_cells;    /* Out: [nlayers] cells with that LayerIDs            */
  double total_expected;  /* Out: integral of top minus bottom surface          */
  double total_mesh;      /* Out: sum of all cell volumes                       */
  double total_rel_error; /* Out: |total_mesh - total_expected| / total_expected */
  double max_rel_error;   /* Out: worst of rel_error and total_rel_error        */
  int32_t nsplit_columns; /* Out: quad columns the rule splits                  */
} aq_layer_volume;

/* Check 3D mesh m3 against 2D mesh m2 (the one it was extruded from) and
 * the model md (its surfaces and layers).  out may be NULL; when given it
 * is filled (free with aq_layer_volume_free) also when the check fails,
 * as far as it got.  AQ_OK; AQ_ERR_INTERNAL with d naming the model file,
 * the layer's line, the layer and the expected and found volume (or the
 * cell, sublayer and count that do not fit); AQ_ERR_LAYERS when a raster
 * does not cover a node or surfaces cross without min-thickness (the
 * stack would have refused the model); raster reader errors; AQ_ERR_ARG,
 * AQ_ERR_NOMEM. */
aq_status aq_mesh3d_check_layers(const aq_mesh3d *m3, const aq_mesh2d *m2,
                                 const aq_model *md, aq_layer_volume *out, aq_diag *d);

/* Free the arrays of a report (the struct is the caller's); zeroes it. */
void aq_layer_volume_free(aq_layer_volume *v);

#endif /* AQ_LAYER_VOLUME_H */
