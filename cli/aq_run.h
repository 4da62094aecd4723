/* aq_run.h -- one run of the aqmesh program: options, the pipeline stages
 * and their results.  CLI only: this is the one place that prints. */
#ifndef AQ_RUN_H
#define AQ_RUN_H

#include <stdint.h>

#include "aq_boundary.h"
#include "aq_extrude.h"
#include "aq_model.h"
#include "aq_pipeline2d.h"
#include "aq_pipeline3d.h"
#include "aq_report.h"
#include "aq_quad.h"
#include "aq_river.h"
#include "aq_ticker.h"
#include "aq_types.h"
#include "aq_vtk.h"

typedef struct aq_run_opts {
  const char *model_path;  /* model file (the bundled example if none given) */
  const char *outdir;      /* output folder                                  */
  int elements;            /* -1: from the model; else aq_elements          */
  aq_vtk_compress compress;/* 3D .vtu compression                           */
  int check_volume;        /* --check-volume                                 */
  int parity_control;      /* 1; --no-parity-control turns it off (testing)  */
  int feature_size;        /* 1; --no-feature-size turns the limit off       */
  int quiet;               /* no progress lines                              */
  int full_check;          /* --check: validate big 3D meshes too            */
  int world_frame;         /* --no-frame: 2D stages in world coordinates     */
  int msh;                 /* --msh: 1 binary, --msh-ascii: 2; 0 none       */
  int mf6;                 /* --mf6: write DIR/mf6/, a MODFLOW 6 simulation  */
  int mf6_xt3d;            /* 1; --mf6-no-xt3d leaves NPF's XT3D out         */
  int threads;             /* worker threads (--threads; default: all cores)  */
} aq_run_opts;


/* One run: the options and the results of each stage (aq_report.h),
 * owned by the run (aq_run_free). */
typedef struct aq_run {
  aq_run_opts opt;
  aq_results res;
  aq_ticker *ticker;       /* the live progress line (NULL: none)            */
} aq_run;

/* Print a progress line to stderr unless quiet. */
void aq_run_progress(const aq_run *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Print a warning line to stderr, also when quiet. */
void aq_run_warn(const aq_run *r, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* Run every stage and write the outputs.  0 on success; on failure the
 * message is in d and no output file is left half-written. */
aq_status aq_run_all(aq_run *r, aq_diag *d);
void aq_run_free(aq_run *r);


#endif
