/* aq_svg.h -- a picture of a 2D mesh as an SVG file (for eyes, not tools).
 *
 * The picture is 1600 px on its longer side; the viewBox is in model
 * coordinates with +y up.  Each domain's elements are one filled <path>
 * (colour: domain index modulo a fixed palette), element edges are thin
 * dark lines (left out when elements are smaller than about a pixel), the
 * boundary edges of `bnd` are drawn on top (outer boundary medium,
 * interfaces thicker), and a legend lists each domain with its counts.
 *
 * Writing is atomic: the file is written as PATH.tmp-XXXXXX in the same
 * folder and renamed over `path` when complete; on failure nothing is left.
 */
#ifndef AQ_SVG_H
#define AQ_SVG_H

#include "aq_boundary.h"
#include "aq_status.h"
#include "aq_types.h"

/* Write mesh m (In, not owned) to path; bnd (In, may be NULL) adds the
 * boundary and interface edges.  AQ_ERR_IO if the file cannot be written
 * (d names the path), AQ_ERR_ARG for an invalid mesh (bad node index or
 * domain); AQ_OK otherwise. */
aq_status aq_svg_write(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                       aq_diag *d);

#endif /* AQ_SVG_H */
