/* bench_extrude.c -- extrusion and .vtu writing at scale.
 *
 * A 500 x 400 structured quad grid (200,000 quads) over 5 km x 4 km, three
 * layers between tilted planes, 50 sublayers in all: 10 million hexahedra.
 * Prints the extrusion time, the write time with LZ4, zlib and no
 * compression, file sizes, peak memory (getrusage ru_maxrss) and bytes per
 * cell.  Targets (issue 19): extrusion + LZ4 write <= 3 s, peak <= 120
 * bytes/cell, on all cores (argument 5: the extrusion's threads).
 * Then times the validators the CLI runs: aq_mesh3d_check and the volume
 * oracle aq_mesh3d_check_layers.
 *
 * Usage: bench_extrude [output folder (default /tmp)] [nx ny nsub-per-layer [threads]]
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "aq_extrude.h"
#include "aq_layer_volume.h"
#include "aq_vtk.h"

static double now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* CPU seconds (user + system) of this process so far. */
static double cpu(void) {
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_utime.tv_sec + 1e-6 * ru.ru_utime.tv_usec + ru.ru_stime.tv_sec +
         1e-6 * ru.ru_stime.tv_usec;
}

static double file_mb(const char *path) {
  struct stat s;
  return stat(path, &s) == 0 ? s.st_size / 1e6 : -1.0;
}

int main(int argc, char **argv) {
  const char *dir = argc > 1 ? argv[1] : "/tmp";
  int nx = argc > 2 ? atoi(argv[2]) : 500, ny = argc > 3 ? atoi(argv[3]) : 400;
  int nsub = argc > 4 ? atoi(argv[4]) : 0;
  /* threads of the extrusion: argument 5, default all cores */
  long ncpu = sysconf(_SC_NPROCESSORS_ONLN);
  int nthreads = argc > 5 ? atoi(argv[5]) : (ncpu >= 1 ? (int)ncpu : 1);
  int sub[3] = {20, 20, 10};
  if (nsub > 0) sub[0] = sub[1] = sub[2] = nsub;

  /* 2D grid */
  aq_mesh2d *g = aq_mesh2d_new(1, (nx + 1) * (ny + 1), nx * ny);
  if (!g) return 1;
  g->nnodes = (nx + 1) * (ny + 1);
  for (int j = 0; j <= ny; j++)
    for (int i = 0; i <= nx; i++) {
      int k = j * (nx + 1) + i;
      g->xy[2 * k] = 5000.0 * i / nx;
      g->xy[2 * k + 1] = 4000.0 * j / ny;
    }
  g->nelems = nx * ny;
  for (int j = 0; j < ny; j++)
    for (int i = 0; i < nx; i++) {
      int e = j * nx + i, a = j * (nx + 1) + i;
      g->conn[4 * e] = a;
      g->conn[4 * e + 1] = a + 1;
      g->conn[4 * e + 2] = a + nx + 2;
      g->conn[4 * e + 3] = a + nx + 1;
      g->elem_domain[e] = 0;
    }

  /* model: surfaces and layers */
  char *sname[4] = {"top", "s1", "s2", "base"}, *lname[3] = {"a", "b", "c"};
  aq_surface_kind kind[4] = {AQ_SURF_PLANE, AQ_SURF_PLANE, AQ_SURF_CONSTANT, AQ_SURF_PLANE};
  double param[12] = {120, 0.002, -0.001, 80, -0.001, 0.001, 40, 0, 0, -50, 0.001, 0.0005};
  int32_t sline[4] = {1, 2, 3, 4}, top[3] = {0, 1, 2}, bot[3] = {1, 2, 3};
  int32_t mat[3] = {1, 2, 3}, lline[3] = {5, 6, 7};
  aq_model m;
  memset(&m, 0, sizeof m);
  m.path = "bench";
  m.nsurfaces = 4;
  m.surface_name = sname;
  m.surface_kind = kind;
  m.surface_param = param;
  m.surface_line = sline;
  m.nlayers = 3;
  m.layer_name = lname;
  m.layer_top = top;
  m.layer_bottom = bot;
  m.layer_sublayers = sub;
  m.layer_material = mat;
  uint8_t matdom[3] = {0, 0, 0};
  m.layer_material_domain = matdom;
  m.layer_line = lline;

  aq_diag d;
  aq_stack *st = NULL;
  aq_mesh3d *m3 = NULL;
  double t0 = now(), c0 = cpu();
  aq_status s = aq_stack_build(&m, g, &st, &d);
  double t1 = now(), c1 = cpu();
  if (s == AQ_OK) s = aq_extrude_threads(g, st, nthreads, &m3, &d);
  double t2 = now(), c2 = cpu();
  if (s != AQ_OK) {
    fprintf(stderr, "bench_extrude: %s: %s\n", aq_strerror(s), d.msg);
    return 1;
  }
  aq_stack_destroy(st);
  printf("bench_extrude: %d quads x %d sublayers -> %d cells, %d nodes\n", g->nelems,
         sub[0] + sub[1] + sub[2], m3->ncells, m3->nnodes);
  printf("  (wall seconds; cpu = user + system seconds of this process)\n");
  printf("  stack              %8.3f s  cpu %7.3f s\n", t1 - t0, c1 - c0);
  printf("  extrusion          %8.3f s  cpu %7.3f s\n", t2 - t1, c2 - c1);

  const char *names[3] = {"lz4", "zlib", "raw"};
  aq_vtk_compress modes[3] = {AQ_VTK_LZ4, AQ_VTK_ZLIB, AQ_VTK_NONE};
  double tw[3] = {0, 0, 0}, cw[3] = {0, 0, 0};
  for (int k = 0; k < 3; k++) {
    char path[512];
    snprintf(path, sizeof path, "%s/bench_extrude_%s.vtu", dir, names[k]);
    double a = now(), ca = cpu();
    s = aq_mesh3d_write_vtu(path, m3, NULL, NULL, modes[k], &d);
    tw[k] = now() - a;
    cw[k] = cpu() - ca;
    if (s != AQ_OK) {
      fprintf(stderr, "bench_extrude: write %s: %s: %s\n", names[k], aq_strerror(s), d.msg);
      return 1;
    }
    printf("  write %-4s         %8.3f s  cpu %7.3f s  %9.1f MB\n", names[k], tw[k], cw[k],
           file_mb(path));
    remove(path);
  }
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  double peak = ru.ru_maxrss * 1024.0;
  printf("  extrusion + lz4    %8.3f s  cpu %7.3f s  (target <= 3 s)\n", t2 - t0 + tw[0],
         c2 - c0 + cw[0]);
  printf("  peak memory        %8.1f MB  %.1f bytes/cell (target <= 120)\n", peak / 1e6,
         peak / m3->ncells);
  /* the checker the CLI runs after every extrusion (own peak reported) */
  double a = now(), ca = cpu();
  s = aq_mesh3d_check(m3, g, &d);
  getrusage(RUSAGE_SELF, &ru);
  printf("  aq_mesh3d_check    %8.3f s  cpu %7.3f s  %s, peak now %.1f MB\n", now() - a,
         cpu() - ca, s == AQ_OK ? "ok" : d.msg, ru.ru_maxrss * 1024.0 / 1e6);
  /* the volume oracle the CLI runs on every 3D mesh */
  if (s == AQ_OK) {
    aq_layer_volume lv;
    a = now(), ca = cpu();
    s = aq_mesh3d_check_layers(m3, g, &m, &lv, &d);
    getrusage(RUSAGE_SELF, &ru);
    printf("  volume oracle      %8.3f s  cpu %7.3f s  %s (max rel error %.1e), peak now %.1f MB\n",
           now() - a, cpu() - ca, s == AQ_OK ? "ok" : d.msg, lv.max_rel_error,
           ru.ru_maxrss * 1024.0 / 1e6);
    aq_layer_volume_free(&lv);
  }
  aq_mesh3d_destroy(m3);
  aq_mesh2d_destroy(g);
  return s == AQ_OK ? 0 : 1;
}
