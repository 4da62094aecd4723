/* bench_quad.c -- speed and quality of the triangle-to-quad conversion
 * (pairing, clean-up and smoothing: aq_quad_convert) on a synthetic
 * ~400,000-triangle mesh (jittered near-equilateral lattice, 4 domains)
 * and on every model file given, meshed into triangles the way the aqmesh
 * program does for quads (square points).
 *
 *   bench_quad [MODEL.aqm ...]      (AQ_BENCH_REPEAT=N runs, default 3)
 *
 * Each mesh is converted N times from a fresh triangle mesh; the line
 * gives the fastest run's CPU time (the machine may be busy) and the
 * quality figures, which are the same in every run.  Exit status 1 if
 * an input could not be meshed or converted. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_quad.h"
#include "aq_tri.h"

/* The synthetic mesh generator of the unit tests (a test-support file,
 * compiled in here because benchmarks do not link the test support). */
#include "../tests/unit/support/aq_trimesh_fixture.c"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* One input: the lattice (path NULL) or a model file's triangle mesh.
 * The model text is read once; *text is freed by the caller. */
typedef struct {
  const char *path;
  char *text;
  aq_mesh2d *m;
  aq_boundary *b;
  aq_model *mod;
} input;

static int make(input *in, aq_diag *d) {
  if (!in->path) {
    aq_trifix_opts o = aq_trifix_opts_default();
    o.nx = 448;
    o.ny = 448;
    o.w = 448;
    o.h = 448 * 0.8660254037844386;
    o.jitter = 0.15;
    o.ncx = 1;
    o.cx[0] = 200;
    o.ncy = 1;
    o.cy[0] = 250;
    return aq_trifix_build(&o, &in->m, &in->b) == AQ_OK;
  }
  if (!in->text) {
    FILE *f = fopen(in->path, "rb");
    if (!f) return 0;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    in->text = n >= 0 ? malloc((size_t)n + 1) : NULL;
    size_t got = in->text ? fread(in->text, 1, (size_t)n, f) : 0;
    fclose(f);
    if (!in->text) return 0;
    in->text[got] = 0;
  }
  aq_tri_opts to = aq_tri_opts_default();
  to.square_points = 1; /* as the aqmesh program does for quads */
  return aq_model_parse(in->text, in->path, &in->mod, d) == AQ_OK &&
         aq_boundary_build(in->mod, NULL, &in->b, d) == AQ_OK && aq_tri_mesh(in->b, &to, &in->m, d) == AQ_OK;
}

static void unmake(input *in) {
  aq_mesh2d_destroy(in->m);
  if (in->path) aq_boundary_destroy(in->b);
  else aq_trifix_boundary_free(in->b);
  aq_model_destroy(in->mod);
  in->m = NULL;
  in->b = NULL;
  in->mod = NULL;
}

/* 1 if the conversion ran; 0 (after a message) if the input could not be
 * meshed or converted. */
static int bench(const char *name, input *in, int repeat) {
  double best = INFINITY, best_wall = INFINITY;
  int32_t nt = 0, nn0 = 0;
  aq_status s = AQ_OK;
  aq_diag d;
  aq_diag_clear(&d);
  aq_quad_stats all;
  for (int r = 0; r < repeat && s == AQ_OK; r++) {
    if (!make(in, &d)) {
      if (d.line > 0) printf("%-10s cannot mesh: %s:%d: %s\n", name, d.file, d.line, d.msg);
      else printf("%-10s cannot mesh: %s\n", name, d.msg[0] ? d.msg : "cannot read the file");
      unmake(in);
      return 0;
    }
    nt = in->m->nelems;
    nn0 = in->m->nnodes;
    aq_quad_stats *st = calloc((size_t)in->m->ndomains, sizeof *st);
    double t0 = now();
    clock_t c0 = clock();
    s = aq_quad_convert(in->m, in->b, NULL, st, &d);
    double wall = now() - t0, cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
    if (cpu < best) best = cpu;
    if (wall < best_wall) best_wall = wall;
    aq_quad_quality(in->m, -1, &all);
    free(st);
    if (s != AQ_OK || r + 1 < repeat) unmake(in);
  }
  if (s != AQ_OK) {
    printf("%-10s triangles %7d | %s: %s\n", name, nt, aq_strerror(s), d.msg);
    return 0;
  }
  printf("%-10s triangles %7d quads %7d  best of %d: wall %.3f s  cpu %.3f s  %.0f quads/s (cpu)\n",
         name, nt, all.quads, repeat, best_wall, best, all.quads / best);
  printf("%-10s sj_min %.3f sj_mean %.3f sj>=0.5 %.4f max angle %.1f irregular %.3f nodes %+.2f%%\n",
         "", all.sj_min, all.sj_mean, all.sj_ge_0_5, all.max_angle_deg, all.irregular_share,
         100.0 * ((double)in->m->nnodes / nn0 - 1.0));
  unmake(in);
  return 1;
}

int main(int argc, char **argv) {
  const char *rep = getenv("AQ_BENCH_REPEAT");
  int repeat = rep ? atoi(rep) : 3;
  if (repeat < 1) repeat = 1;
  input lattice = {NULL, NULL, NULL, NULL, NULL};
  int ok = bench("lattice", &lattice, repeat);
  for (int i = 1; i < argc; i++) {
    input in = {argv[i], NULL, NULL, NULL, NULL};
    const char *base = strrchr(argv[i], '/');
    ok &= bench(base ? base + 1 : argv[i], &in, repeat);
    free(in.text);
  }
  return ok ? 0 : 1;
}
