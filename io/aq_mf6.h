/* aq_mf6.h -- a MODFLOW 6 steady-state simulation of the layered mesh.
 *
 * aq_mf6_build() turns the 3D mesh into MODFLOW 6's DISV grid: the same
 * 2D cells (the 3D mesh's base 2D mesh, one CELL2D each, vertices
 * clockwise, centre at the polygon's centroid) in every layer, one DISV
 * layer per sublayer from the top down.  A DISV cell has a flat top and
 * bottom: the mean of the elevations of its element's nodes at the
 * sublayer's top level and at its bottom level.  Levels never increase
 * downwards at a node and rounding is monotonic, so these means never
 * increase downwards either: no negative thickness.  A (sublayer,
 * element) slot whose nodes all merged (a pinched-out layer) has zero
 * thickness and gets IDOMAIN -1 (vertical pass-through, so the cells
 * above and below it connect); every other cell, partly pinched ones
 * included, is active (IDOMAIN 1).
 *
 * Conductivity of a cell: its material's `material M k K [k33 K33]`
 * (aq_model_cell_material), 1.0 for a material without one (listed in
 * missing_k).  Fixed heads: every active cell, in every layer, whose 2D
 * element has an edge on a `boundary` chain (the outline walked from model
 * point to model point).  Wells: the 2D cells around each well's node.
 *
 * aq_mf6_write() writes DIR/mf6/ (mfsim.nam, sim.tdis, sim.ims,
 * model.nam, model.disv, model.npf, model.ic, model.oc and, with fixed
 * heads, model.chd) whole or not at all: into DIR/mf6.tmp-XXXXXX, renamed
 * over DIR/mf6 at the end; on failure nothing is left.
 */
#ifndef AQ_MF6_H
#define AQ_MF6_H

#include <stdint.h>

#include "aq_extrude.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* The DISV grid and its packages' data; everything owned (aq_mf6_free).
 * Cell (layer k, 2D cell c), both 0-based, is index k*ncpl + c. */
typedef struct aq_mf6 {
  int32_t nlay, ncpl, nvert;
  const double *vert_xy;   /* [2*nvert] the base mesh's nodes (not owned)   */
  int32_t *cell_start;     /* [ncpl+1] into cell_vert                        */
  int32_t *cell_vert;      /* 0-based vertices, clockwise                    */
  double *cell_xy;         /* [2*ncpl] centroids                             */
  double *top;             /* [ncpl] top of layer 1                          */
  double *botm;            /* [nlay*ncpl]                                    */
  int32_t *idomain;        /* [nlay*ncpl] 1 or -1                            */
  int32_t *material;       /* [nlay*ncpl]                                    */
  double *k, *k33;         /* [nlay*ncpl]                                    */
  int32_t npass;           /* cells with IDOMAIN -1                          */
  int32_t nmissing_k;      /* materials without a `material M k` statement   */
  int32_t *missing_k;      /* [nmissing_k] their ids, ascending              */
  int32_t nchd;            /* fixed-head cells                               */
  int32_t *chd_cell;       /* [nchd] cell index (k*ncpl + c)                 */
  int32_t *chd_boundary;   /* [nchd] the model's boundary index              */
  int32_t *boundary_cells2d; /* [nboundaries] 2D cells of each chain          */
  int32_t nchd_shared;     /* 2D cells on two chains (kept on the first)     */
  int32_t nwells;
  int32_t *well_node;      /* [nwells] 0-based vertex of each well           */
  int32_t *well_start;     /* [nwells+1] into well_cells                     */
  int32_t *well_cells;     /* 2D cells that have the well's node             */
} aq_mf6;

typedef struct aq_mf6_opts {
  int xt3d;                /* In: 1 (default): NPF option XT3D; 0: off       */
} aq_mf6_opts;

/* Refuse a model MODFLOW 6 cannot be built from (no layers): AQ_OK or
 * AQ_ERR_MODEL with d naming the file, line and reason. */
aq_status aq_mf6_check_model(const aq_model *m, aq_diag *d);

/* Build the grid of m3 (extruded over base from model m).  Out: *g (free
 * with aq_mf6_free in every case).  AQ_ERR_ARG, AQ_ERR_NOMEM. */
aq_status aq_mf6_build(const aq_model *m, const aq_mesh3d *m3, const aq_mesh2d *base, aq_mf6 *g,
                       aq_diag *d);
void aq_mf6_free(aq_mf6 *g);

/* Write DIR/mf6/ (see the file comment).  opts may be NULL (defaults).
 * AQ_ERR_IO or AQ_ERR_NOMEM with d filled. */
aq_status aq_mf6_write(const char *dir, const aq_mf6 *g, const aq_model *m,
                       const aq_mf6_opts *opts, aq_diag *d);

/* MODFLOW 6 LENGTH_UNITS of the model ("METERS", "FEET", "CENTIMETERS"). */
const char *aq_mf6_length_units(const aq_model *m);

#endif /* AQ_MF6_H */
