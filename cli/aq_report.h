/* aq_report.h -- what a run produced, and DIR/report.json about it. */
#ifndef AQ_REPORT_H
#define AQ_REPORT_H

#include "aq_extrude.h"
#include "aq_mf6.h"
#include "aq_model.h"
#include "aq_pipeline2d.h"
#include "aq_pipeline3d.h"

/* The results of every stage of one run (owned by the run). */
typedef struct aq_results {
  aq_model *source;           /* the model file as read                    */
  aq_pipeline2d p2d;          /* the 2D stages: model with river banks,
                                 boundary, mesh, counts, coverage           */
  aq_rivers rivers;           /* split nodes, the 1D network, its check      */
  aq_pipeline3d p3d;          /* the 3D mesh and its checks, with layers     */
  aq_volume_check *volume;    /* volume check figures, with --check-volume  */
  aq_mf6 mf6;                 /* --mf6: the MODFLOW 6 grid (nlay 0 without) */
  double volume_bound;        /* the relative bound the check was held to   */
  double t_volume, t_write;
  int threads;                /* worker threads the run used (--threads)     */
} aq_results;

/* Write report.json to path, whole or not at all. */
aq_status aq_report_write(const aq_results *r, const char *path, aq_diag *d);

/* The warning for layer l of m when it has no cell in the 3D mesh (it
 * pinches out at every node under min-thickness): "file:line: layer ...". */
void aq_layer_dropped_message(const aq_model *m, int32_t l, char *buf, size_t n);

#endif /* AQ_REPORT_H */
