/* main.c -- the aqmesh program: command line, messages, exit status.
 *
 *   aqmesh [MODEL.aqm] [-o DIR] [--elements quad|tri] [--compress lz4|zlib|none]
 *          [--check-volume] [--no-feature-size] [--msh | --msh-ascii] [--mf6] [--quiet]
 *   aqmesh import ZONES -o MODEL.aqm [options]     (aq_import_cli.h)
 *
 * Without MODEL the bundled example (examples/basin.aqm) is meshed. */
#include <errno.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif
#include <unistd.h>

#include "aq_import_cli.h"
#include "aq_outdir.h"
#include "aq_run.h"

#ifndef AQ_EXAMPLES_DIR
#define AQ_EXAMPLES_DIR "examples"
#endif
#define AQ_DEFAULT_MODEL AQ_EXAMPLES_DIR "/basin.aqm"

static void usage(FILE *f) {
  fprintf(f,
          "usage: aqmesh [MODEL.aqm] [-o DIR] [options]\n"
          "       aqmesh import ZONES -o MODEL.aqm [options]   (GIS data to a model;\n"
          "                                  'aqmesh import --help')\n"
          "\n"
          "Meshes the model (default: the bundled example %s) and writes\n"
          "DIR/mesh2d.vtu, DIR/mesh2d.svg, DIR/report.json and, when the model has\n"
          "layers, DIR/mesh3d.vtu.  DIR defaults to ./aqmesh-out.\n"
          "\n"
          "options:\n"
          "  -o, --output DIR        output folder, replaced whole by the run's files\n"
          "                          (created if missing; your own files in it are kept)\n"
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
          "  --threads N             threads of the parallel stages (the 2D domains'\n"
          "                          triangles with --elements tri, the quad stage's\n"
          "                          smoothing and swap sequences, the final 2D checks,\n"
          "                          the 3D extrusion;\n"
          "                          default: all cores); the results are\n"
          "                          the same for every N\n"
          "  --png                   with layers, also DIR/mesh3d.png (an exploded oblique\n"
          "                          view of the layers by material) and\n"
          "                          DIR/mesh3d_section.png (a vertical section), drawn\n"
          "                          off-screen with VTK; needs an X server (xvfb-run -a),\n"
          "                          without one they are skipped with a warning\n"
          "  --svg-elements N        draw the elements one by one in mesh2d.svg up to N\n"
          "                          (default 25000; above, filled domains and an inset)\n"
          "  -q, --quiet             no progress messages (warnings and errors still print;\n"
          "                          without it, a stage running over a second shows a\n"
          "                          live line with its time when stderr is a terminal)\n"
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

/* Mesh and write; the exit status (0 done, 1 failed). */
static int run_and_report(aq_run *run) {
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_run_all(run, &d);
  if (s != AQ_OK) {
    char buf[2048];
    if (d.status == AQ_OK) d.status = s;
    /* meshing errors carry no file of their own: name the model */
    if (!d.file[0] && run->res.source && run->res.source->path)
      snprintf(d.file, sizeof d.file, "%s", run->res.source->path);
    aq_diag_format(&d, buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
    aq_run_free(run);
    return 1;
  }
  aq_run_progress(run, "done: results in %s/", run->opt.outdir);
  aq_run_free(run);
  return 0;
}

/* SIGINT/SIGTERM: the run works in a child process and the program waits
 * for it.  On a signal it stops the child and removes the child's staging
 * folder (aq_outdir.h), so an interrupted run leaves the output folder as
 * it was; the library itself keeps no state a handler could clean up. */
static volatile sig_atomic_t got_signal;
static void on_signal(int sig) { got_signal = sig; }

static int run_supervised(aq_run *run) {
  sigset_t stop, old;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  sigprocmask(SIG_BLOCK, &stop, &old); /* no signal lost between fork and handlers */
  fflush(NULL);
  pid_t parent = getpid(), child = fork();
  if (child <= 0) { /* the child, or no child possible: run here */
#ifdef __linux__
    /* SIGKILL of the program stops the run too (its staging folder is
     * removed by the next run into the same folder) */
    if (child == 0 && (prctl(PR_SET_PDEATHSIG, SIGKILL) != 0 || getppid() != parent)) _exit(1);
#endif
    sigprocmask(SIG_SETMASK, &old, NULL);
    int rc = run_and_report(run);
    if (child == 0) exit(rc); /* exit, not _exit: LeakSanitizer checks the run at exit */
    return rc;
  }
  struct sigaction sa;
  memset(&sa, 0, sizeof sa);
  sa.sa_handler = on_signal; /* no SA_RESTART: the signal interrupts waitpid */
  sigaction(SIGINT, &sa, NULL);
  sigaction(SIGTERM, &sa, NULL);
  sigprocmask(SIG_SETMASK, &old, NULL);
  int st = 0, killed = 0;
  while (waitpid(child, &st, 0) < 0) {
    if (errno != EINTR) return 1;
    if (got_signal && !killed) {
      kill(child, SIGKILL);
      killed = 1;
    }
  }
  if (WIFEXITED(st) && !killed) return WEXITSTATUS(st);
  aq_outdir_remove_stale(run->opt.outdir, child);
  if (!got_signal) { /* the run crashed: report it, leave no core of this process */
    int sig = WIFSIGNALED(st) ? WTERMSIG(st) : 0;
    fprintf(stderr, "aqmesh: the run died of signal %d (%s); %s holds no partial output\n", sig,
            strsignal(sig), run->opt.outdir);
    return 128 + sig;
  }
  fprintf(stderr, "aqmesh: stopped by signal %d (%s); %s holds no partial output\n",
          (int)got_signal, strsignal(got_signal), run->opt.outdir);
  signal(got_signal, SIG_DFL); /* die of the signal, so the caller sees why */
  raise(got_signal);
  return 128 + got_signal;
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
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  o->threads = ncpu >= 1 && ncpu <= 256 ? (int)ncpu : 1;
  if (argc > 1 && !strcmp(argv[1], "import")) return aq_import_main(argc - 1, argv + 1);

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
    if (!strcmp(a, "--png")) { o->png = 1; continue; }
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
    if (!strcmp(a, "--threads")) {
      char *end = NULL;
      long n = next ? strtol(next, &end, 10) : 0;
      if (!next || *end || n < 1 || n > 256)
        return bad_arg("--threads takes a number of threads from 1 to 256, not '%s'", next ? next : "");
      o->threads = (int)n;
      i++; continue;
    }
    if (!strcmp(a, "--svg-elements")) {
      char *end = NULL;
      long n = next ? strtol(next, &end, 10) : 0;
      if (!next || *end || n < 1 || n > INT32_MAX)
        return bad_arg("--svg-elements takes a positive element count, not '%s'", next ? next : "");
      o->svg_elements = (int32_t)n;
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
  return run_supervised(&run);
}
