/* main.c -- the aqmesh program: command line, messages, exit status.
 *
 *   aqmesh [MODEL.aqm] [-o DIR] [--elements quad|tri] [--compress lz4|zlib|none]
 *          [--check-volume] [--no-feature-size] [--msh | --msh-ascii] [--mf6] [--quiet]
 *
 * Without MODEL the bundled example (examples/basin.aqm) is meshed. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_run.h"

#ifndef AQ_EXAMPLES_DIR
#define AQ_EXAMPLES_DIR "examples"
#endif
#define AQ_DEFAULT_MODEL AQ_EXAMPLES_DIR "/basin.aqm"

static void usage(FILE *f) {
  fprintf(f,
          "usage: aqmesh [MODEL.aqm] [-o DIR] [options]\n"
          "\n"
          "Meshes the model (default: the bundled example %s) and writes\n"
          "DIR/mesh2d.vtu, DIR/mesh2d.svg, DIR/report.json and, when the model has\n"
          "layers, DIR/mesh3d.vtu.  DIR defaults to ./aqmesh-out.\n"
          "\n"
          "options:\n"
          "  -o, --output DIR        output folder (created if missing)\n"
          "  --elements quad|tri     final 2D elements (overrides `option elements`)\n"
          "  --compress lz4|zlib|none  compression of every .vtu (default lz4; zlib for meshio)\n"
          "  --msh                   also write DIR/mesh2d.msh and DIR/mesh3d.msh (gmsh 4.1,\n"
          "                          binary) with physical groups\n"
          "  --msh-ascii             the same as ASCII files\n"
          "  --check-volume          compare the 3D mesh volume with TetGen's\n"
          "  --check                 validate the 3D mesh even when it is big (> 2M cells)\n"
          "  --no-parity-control     skip boundary parity control (for testing)\n"
          "  --no-feature-size       keep the model's spacing in thin features (overrides\n"
          "                          `option feature-size`; default: limited to the local\n"
          "                          feature size)\n"
          "  --no-frame              mesh in world coordinates, not the model's own\n"
          "                          frame (the mesh then depends on position; testing)\n"
          "  --mf6                   also write DIR/mf6/, a steady-state MODFLOW 6\n"
          "                          simulation of the layered mesh (run mf6 there)\n"
          "  --mf6-no-xt3d           the same without NPF's XT3D option\n"
          "  -q, --quiet             no progress messages\n"
          "  -h, --help              this text\n"
          "  --version               print the version\n",
          AQ_DEFAULT_MODEL);
}

static int bad_arg(const char *fmt, const char *arg) {
  fprintf(stderr, "aqmesh: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "\n(try 'aqmesh --help')\n");
  return 2;
}

int main(int argc, char **argv) {
  aq_run run;
  memset(&run, 0, sizeof run);
  aq_run_opts *o = &run.opt;
  o->outdir = "aqmesh-out";
  o->elements = -1;
  o->compress = AQ_VTK_LZ4;
  o->parity_control = 1;
  o->feature_size = 1;
  o->mf6_xt3d = 1;

  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    const char *next = i + 1 < argc ? argv[i + 1] : NULL;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return 0; }
    if (!strcmp(a, "--version")) { printf("aqmesh 0.1.0\n"); return 0; }
    if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) { o->quiet = 1; continue; }
    if (!strcmp(a, "--check-volume")) { o->check_volume = 1; continue; }
    if (!strcmp(a, "--msh")) { o->msh = 1; continue; }
    if (!strcmp(a, "--msh-ascii")) { o->msh = 2; continue; }
    if (!strcmp(a, "--check")) { o->full_check = 1; continue; }
    if (!strcmp(a, "--no-parity-control")) { o->parity_control = 0; continue; }
    if (!strcmp(a, "--no-feature-size")) { o->feature_size = 0; continue; }
    if (!strcmp(a, "--no-frame")) { o->world_frame = 1; continue; }
    if (!strcmp(a, "--mf6")) { o->mf6 = 1; continue; }
    if (!strcmp(a, "--mf6-no-xt3d")) { o->mf6 = 1; o->mf6_xt3d = 0; continue; }
    if (!strcmp(a, "-o") || !strcmp(a, "--output")) {
      if (!next) return bad_arg("%s needs a folder", a);
      o->outdir = next; i++; continue;
    }
    if (!strcmp(a, "--elements")) {
      if (next && !strcmp(next, "quad")) o->elements = AQ_ELEM_QUAD;
      else if (next && !strcmp(next, "tri")) o->elements = AQ_ELEM_TRI;
      else return bad_arg("--elements takes quad or tri, not '%s'", next ? next : "");
      i++; continue;
    }
    if (!strcmp(a, "--compress")) {
      if (next && !strcmp(next, "lz4")) o->compress = AQ_VTK_LZ4;
      else if (next && !strcmp(next, "zlib")) o->compress = AQ_VTK_ZLIB;
      else if (next && !strcmp(next, "none")) o->compress = AQ_VTK_NONE;
      else return bad_arg("--compress takes lz4, zlib or none, not '%s'", next ? next : "");
      i++; continue;
    }
    if (a[0] == '-' && a[1] != '\0') return bad_arg("unknown option '%s'", a);
    if (o->model_path) return bad_arg("only one model file may be given ('%s')", a);
    o->model_path = a;
  }
  if (!o->model_path) o->model_path = AQ_DEFAULT_MODEL;

  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_run_all(&run, &d);
  if (s != AQ_OK) {
    char buf[2048];
    if (d.status == AQ_OK) d.status = s;
    /* meshing errors carry no file of their own: name the model */
    if (!d.file[0] && run.res.source && run.res.source->path)
      snprintf(d.file, sizeof d.file, "%s", run.res.source->path);
    aq_diag_format(&d, buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
    aq_run_free(&run);
    return 1;
  }
  aq_run_progress(&run, "done: results in %s/", o->outdir);
  aq_run_free(&run);
  return 0;
}
