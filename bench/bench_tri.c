/* bench_tri.c -- speed and memory of the triangle stage (aq_tri_mesh) on
 * a square basin with constant and with mildly graded spacing, at least
 * 1,000,000 triangles each.  One core; "seconds" is the CPU time of the
 * process (clock_gettime CLOCK_PROCESS_CPUTIME_ID, robust to a loaded
 * machine), wall time is printed too; stage times are CPU times; peak
 * memory from getrusage (ru_maxrss, the whole process).
 *
 * Usage: bench_tri [triangles_wanted [first-case-only]]   (default 1200000) */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <time.h>

#include "../tests/unit/support/aq_fixture.h"
#include "aq_tri.h"
#include "aq_tri_internal.h"

/* The fixture builder is test support; the bench compiles it in. */
#include "../tests/unit/support/aq_fixture.c"

static double mild(double x, double y, void *ctx) {
  double h0 = *(const double *)ctx;
  /* 1x at the left side to 2x at the right side, smooth */
  (void)y;
  return h0 * (0.75 + 0.75 * x);
}

static double peak_mb(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return (double)ru.ru_maxrss / 1024.0; /* Linux: kilobytes */
}

static int run(const char *name, aq_boundary *b) {
  if (!b) {
    fprintf(stderr, "%s: fixture failed\n", name);
    return 1;
  }
  aq_mesh2d *m = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  double tm[5];
  struct timespec a, z, ca, cz;
  clock_gettime(CLOCK_MONOTONIC, &a);
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ca);
  aq_status st = aq_tri_mesh_timed(b, NULL, &m, &d, tm);
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &cz);
  clock_gettime(CLOCK_MONOTONIC, &z);
  if (st != AQ_OK) {
    fprintf(stderr, "%s: %s: %s\n", name, aq_strerror(st), d.msg);
    aq_fixture_free(b);
    return 1;
  }
  double wall = (double)(z.tv_sec - a.tv_sec) + 1e-9 * (double)(z.tv_nsec - a.tv_nsec);
  double secs = (double)(cz.tv_sec - ca.tv_sec) + 1e-9 * (double)(cz.tv_nsec - ca.tv_nsec);
  double mb = peak_mb();
  printf("%-18s %10d %8.3f %12.0f %9.1f %9.1f   | wall %.3f | bnd %.3f rec %.3f int %.3f "
         "smooth %.3f out %.3f\n",
         name, (int)m->nelems, secs, m->nelems / secs, mb, mb * 1048576.0 / m->nelems, wall,
         tm[0], tm[1], tm[2], tm[3], tm[4]);
  aq_mesh2d_destroy(m);
  aq_fixture_free(b);
  return 0;
}

int main(int argc, char **argv) {
  double want = argc > 1 ? atof(argv[1]) : 1.2e6;
  /* equilateral triangles of side h: area sqrt(3)/4 h^2 each */
  double h = sqrt(1.0 / (want * 0.4330127));
  printf("%-18s %10s %8s %12s %9s %9s\n", "case", "triangles", "seconds", "triangles/s",
         "peak MB", "bytes/tri");
  int rc = 0;
  rc |= run("square const", aq_fixture_square(0, 0, 1, h));
  if (argc > 2) return rc; /* "bench_tri N 1": the first case only */
  {
    static const double sq[8] = {0, 0, 1, 0, 1, 1, 0, 1};
    aq_fixture_poly p = {0, 4, sq};
    aq_boundary *b = NULL;
    double h0 = h * 0.8;
    aq_fixture_polygons(&p, 1, 1, h0, mild, &h0, &b);
    rc |= run("square graded 1:2", b);
  }
  return rc;
}
