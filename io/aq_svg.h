/* aq_svg.h -- a map of a 2D mesh as an SVG file, for a modeller's eyes.
 *
 * The page scales to the window (a viewBox and no fixed size; its nominal
 * size is about 1700 px wide).  On it: the title (the model's file name)
 * with the counts and the CRS, the map in model coordinates with +y up and
 * coordinate ticks, a north arrow, a scale bar of a round length in the
 * model's units, and a legend with each domain's name, material and
 * element count and the symbols of the map.  The map shows the elements
 * (one filled <path> per domain, colour by domain index, thin edges unless
 * elements are about a pixel small), the outline and the interfaces, and
 * with a model its rivers (named), fixed-head `boundary` chains (named,
 * with their head) and wells (with their point id).
 *
 * A mesh of more than opts.detail_max elements (default AQ_SVG_DETAIL_MAX)
 * is drawn as its domains filled whole from the boundary's loops, with the
 * outline and interfaces, and its elements only in a zoomed inset of about
 * AQ_SVG_INSET_ELEMS elements (around the first well, else the model point
 * of smallest spacing), marked on the map: the file stays small and quick
 * to render however big the mesh is.  Without a boundary every element is
 * drawn.
 *
 * Elements in the legend carry class "legend-domain" with the name in a
 * <tspan class="name">, so tools can read it.
 *
 * Writing is atomic: the file is written as PATH.tmp-XXXXXX in the same
 * folder and renamed over `path` when complete; on failure nothing is left.
 */
#ifndef AQ_SVG_H
#define AQ_SVG_H

#include "aq_boundary.h"
#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* Elements drawn one by one up to this count.  Measured in headless
 * Chromium (page load to the map drawn on a 1700 x 1150 canvas, median of
 * 5, a shared 2-core machine) on the basin example with its spacing
 * divided (docs/benchmarks.md, "Pictures"): 24,556 quads give 0.84 MB and
 * 0.8-1.2 s, elements about 6 px wide on the 1200 px map; 49,971 give
 * 1.6 MB and 1.4-2.4 s, elements about 4 px, a grey texture with their
 * edges.  Above it the filled map with the inset takes 0.3-0.7 s. */
#define AQ_SVG_DETAIL_MAX 25000
/* Elements in the zoomed inset of a big mesh: about 25 x 25 keep each
 * one readable (about 14 px on the inset's 360 px) and the file small. */
#define AQ_SVG_INSET_ELEMS 600

typedef struct aq_svg_opts {
  const char *title;  /* In, not owned, may be NULL: the model's file name without its folder */
  const char *crs;    /* In, not owned, may be NULL: the coordinate reference system's name
                         (NULL: unknown, said so on the page) */
  int32_t detail_max; /* elements drawn one by one up to this count; 0: AQ_SVG_DETAIL_MAX */
} aq_svg_opts;

/* Title and CRS unknown, AQ_SVG_DETAIL_MAX. */
aq_svg_opts aq_svg_opts_default(void);

/* Write the map of mesh m (In, not owned) to path.  bnd (In, may be NULL)
 * adds the outline and interfaces (and is needed for the filled domains
 * of a big mesh); md (In, may be NULL) is the model that was meshed (the
 * pipeline's, in the mesh's domain order): domain names and materials,
 * rivers, wells, fixed heads and the length unit; o (In, may be NULL:
 * defaults).  AQ_ERR_IO if the file cannot be written (d names the path),
 * AQ_ERR_ARG for an invalid mesh (bad node index or domain) or a model
 * with another domain count, AQ_ERR_NOMEM; AQ_OK otherwise. */
aq_status aq_svg_write_map(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                           const aq_model *md, const aq_svg_opts *o, aq_diag *d);

/* aq_svg_write_map without a model and with the default options. */
aq_status aq_svg_write(const char *path, const aq_mesh2d *m, const aq_boundary *bnd,
                       aq_diag *d);

#endif /* AQ_SVG_H */
