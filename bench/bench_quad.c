/* bench_quad.c -- speed and quality of the triangle-to-quad conversion on
 * a synthetic ~400,000-triangle mesh (jittered near-equilateral lattice,
 * 4 domains) and, if the model file exists, on examples/basin.aqm through
 * the real pipeline.  Prints triangles, quads, seconds, quads/s and the
 * quality figures. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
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

static void report(const char *name, aq_mesh2d *m, const aq_boundary *b, int32_t nn0) {
  int32_t nt = m->nelems;
  aq_quad_stats *st = calloc((size_t)m->ndomains, sizeof *st);
  aq_diag d;
  aq_diag_clear(&d);
  double t0 = now();
  clock_t c0 = clock();
  aq_status s = aq_quad_convert(m, b, NULL, st, &d);
  double dt = now() - t0, cpu = (double)(clock() - c0) / CLOCKS_PER_SEC;
  aq_quad_stats all;
  aq_quad_quality(m, -1, &all);
  printf("%-10s triangles %7d quads %7d  wall %.3f s  cpu %.3f s  %.0f quads/s (cpu) | %s%s%s\n",
         name, nt, all.quads, dt, cpu, all.quads / cpu, aq_strerror(s), s ? ": " : "", s ? d.msg : "");
  printf("%-10s sj_min %.3f sj_mean %.3f sj>=0.5 %.4f max angle %.1f irregular %.3f nodes %+.2f%%\n",
         "", all.sj_min, all.sj_mean, all.sj_ge_0_5, all.max_angle_deg, all.irregular_share,
         100.0 * ((double)m->nnodes / nn0 - 1.0));
  free(st);
}

int main(int argc, char **argv) {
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
  aq_mesh2d *m = NULL;
  aq_boundary *b = NULL;
  if (aq_trifix_build(&o, &m, &b) != AQ_OK) {
    fprintf(stderr, "fixture failed\n");
    return 1;
  }
  report("lattice", m, b, m->nnodes);
  aq_mesh2d_destroy(m);
  aq_trifix_boundary_free(b);

  const char *path = argc > 1 ? argv[1] : NULL;
  if (path) {
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *text = malloc((size_t)n + 1);
    size_t got = fread(text, 1, (size_t)n, f);
    text[got] = 0;
    fclose(f);
    aq_model *mod = NULL;
    aq_diag d;
    aq_boundary *bb = NULL;
    aq_mesh2d *mm = NULL;
    aq_tri_opts to = aq_tri_opts_default();
    to.square_points = 1; /* as the aqmesh program does for quads */
    if (aq_model_parse(text, path, &mod, &d) == AQ_OK && aq_boundary_build(mod, NULL, &bb, &d) == AQ_OK &&
        aq_tri_mesh(bb, &to, &mm, &d) == AQ_OK)
      report("model", mm, bb, mm->nnodes);
    else
      printf("model: %s\n", d.msg);
    aq_mesh2d_destroy(mm);
    aq_boundary_destroy(bb);
    aq_model_destroy(mod);
    free(text);
  }
  return 0;
}
