/* test_vtk_io.c -- round trip of io/aq_vtk.h: write with every
 * compression, read back, compare everything exactly; atomic failure. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aq_test.h"
#include "aq_types.h"
#include "aq_vtk.h"

static char g_dir[64];

static int exists(const char *p) {
  struct stat st;
  return stat(p, &st) == 0;
}

/* Number of entries of g_dir whose name contains ".tmp-". */
static int count_temp_files(void) {
  int n = 0;
  DIR *dir = opendir(g_dir);
  if (!dir) return -1;
  struct dirent *e;
  while ((e = readdir(dir)) != NULL)
    if (strstr(e->d_name, ".tmp-")) n++;
  closedir(dir);
  return n;
}

/* Compare an array read back with the values written (ints or doubles). */
static void check_array(const aq_vtk_read_grid *r, const char *name, int is_point,
                        const aq_vtk_array *a, int64_t ntuples) {
  int k = aq_vtk_read_grid_find(r, name, is_point);
  AQ_CHECK_MSG(k >= 0, "array %s missing", name);
  if (k < 0) return;
  AQ_CHECK(r->array_ncomp[k] == a->ncomp);
  int bad = 0;
  for (int64_t i = 0; i < ntuples * a->ncomp; i++) {
    double want = a->type == AQ_VTK_INT32 ? (double)((const int32_t *)a->data)[i]
                                          : ((const double *)a->data)[i];
    if (r->array_data[k][i] != want) bad++;
  }
  AQ_CHECK_MSG(bad == 0, "array %s: %d values differ", name, bad);
}

/* Read path back and compare with g exactly. */
static void check_round_trip(const char *path, const aq_vtk_grid *g) {
  aq_vtk_read_grid *r = NULL;
  aq_diag d;
  aq_status s = aq_vtk_read(path, &r, &d);
  AQ_CHECK_MSG(s == AQ_OK, "read %s: %s", path, d.msg);
  if (s != AQ_OK) return;
  AQ_CHECK(r->npoints == g->npoints);
  AQ_CHECK(r->ncells == g->ncells);
  if (r->npoints == g->npoints && r->ncells == g->ncells) {
    AQ_CHECK(memcmp(r->xyz, g->xyz, (size_t)(3 * g->npoints) * sizeof(double)) == 0);
    AQ_CHECK(memcmp(r->types, g->types, (size_t)g->ncells) == 0);
    AQ_CHECK(memcmp(r->offsets, g->offsets, (size_t)(g->ncells + 1) * sizeof(int32_t)) == 0);
    AQ_CHECK(memcmp(r->conn, g->conn, (size_t)g->offsets[g->ncells] * sizeof(int32_t)) == 0);
    AQ_CHECK(r->narrays == g->ncell_arrays + g->npoint_arrays);
    for (int i = 0; i < g->ncell_arrays; i++)
      check_array(r, g->cell_arrays[i].name, 0, &g->cell_arrays[i], g->ncells);
    for (int i = 0; i < g->npoint_arrays; i++)
      check_array(r, g->point_arrays[i].name, 1, &g->point_arrays[i], g->npoints);
  }
  AQ_CHECK(aq_vtk_read_grid_find(r, "NoSuchArray", 0) == -1);
  aq_vtk_read_grid_destroy(r);
}

/* A hexahedron, a wedge, a pyramid and a tetrahedron with 14 points. */
static double xyz[3 * 14];
static const uint8_t types3[4] = {AQ_VTK_HEXAHEDRON, AQ_VTK_WEDGE, AQ_VTK_PYRAMID, AQ_VTK_TETRA};
static const int32_t offs3[5] = {0, 8, 14, 19, 23};
static const int32_t conn3[23] = {0, 1, 2, 3, 4, 5, 6, 7,  4, 5, 6, 8, 9, 10,
                                  8, 9, 10, 11, 12,        10, 11, 12, 13};
static int32_t cell_mat[4] = {1, -2, 300000, 4};
static double cell_vec[12];
static double point_head[14];
static int32_t point_id[14];

static aq_vtk_grid make_grid3(aq_vtk_array *ca, aq_vtk_array *pa) {
  for (int i = 0; i < 3 * 14; i++) xyz[i] = i / 3.0 - 1e-7 * i * i;
  for (int i = 0; i < 12; i++) cell_vec[i] = 1.0 / (i + 1);
  for (int i = 0; i < 14; i++) point_head[i] = 100.0 + i / 7.0, point_id[i] = 1000 - 3 * i;
  ca[0] = (aq_vtk_array){"MaterialIDs", AQ_VTK_INT32, 1, cell_mat};
  ca[1] = (aq_vtk_array){"Vec", AQ_VTK_FLOAT64, 3, cell_vec};
  pa[0] = (aq_vtk_array){"Head", AQ_VTK_FLOAT64, 1, point_head};
  pa[1] = (aq_vtk_array){"NodeID", AQ_VTK_INT32, 1, point_id};
  return (aq_vtk_grid){14, xyz, 4, types3, offs3, conn3, 2, ca, 2, pa};
}

static void test_grid3(void) {
  aq_vtk_array ca[2], pa[2];
  aq_vtk_grid g = make_grid3(ca, pa);
  const char *cname[3] = {"lz4", "zlib", "none"};
  char path[128];
  for (int c = 0; c < 3; c++) {
    snprintf(path, sizeof path, "%s/grid_%s.vtu", g_dir, cname[c]);
    aq_diag d;
    aq_status s = aq_vtk_write(path, &g, (aq_vtk_compress)c, &d);
    AQ_CHECK_MSG(s == AQ_OK, "write %s: %s", path, d.msg);
    check_round_trip(path, &g);
  }
  /* Overwriting an existing file replaces it. */
  snprintf(path, sizeof path, "%s/grid_lz4.vtu", g_dir);
  cell_mat[0] = 77;
  AQ_CHECK(aq_vtk_write(path, &g, AQ_VTK_LZ4, NULL) == AQ_OK);
  check_round_trip(path, &g);
  AQ_CHECK(count_temp_files() == 0);
}

static void test_mesh2d(void) {
  static const double pxy[14] = {0, 0, 1, 0, 2, 0, 0, 1, 1, 1, 2, 1, 1, 2};
  static const int32_t econn[16] = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, -1, 4, 5, 6, -1};
  static const int32_t edom[4] = {0, 1, 0, 1};
  static const int32_t material[2] = {7, 3};
  aq_mesh2d *m = aq_mesh2d_new(2, 7, 4);
  AQ_CHECK(m != NULL);
  if (!m) return;
  m->nnodes = 7;
  m->nelems = 4;
  memcpy(m->xy, pxy, sizeof pxy);
  memcpy(m->conn, econn, sizeof econn);
  memcpy(m->elem_domain, edom, sizeof edom);

  char path[128];
  snprintf(path, sizeof path, "%s/mesh2d.vtu", g_dir);
  aq_diag d;
  aq_status s = aq_mesh2d_write_vtu(path, m, material, AQ_VTK_ZLIB, &d);
  AQ_CHECK_MSG(s == AQ_OK, "mesh2d write: %s", d.msg);
  aq_vtk_read_grid *r = NULL;
  if (s == AQ_OK && aq_vtk_read(path, &r, &d) == AQ_OK) {
    static const uint8_t want_types[4] = {AQ_VTK_QUAD, AQ_VTK_QUAD, AQ_VTK_TRIANGLE,
                                          AQ_VTK_TRIANGLE};
    static const int32_t want_offs[5] = {0, 4, 8, 11, 14};
    static const int32_t want_conn[14] = {0, 1, 4, 3, 1, 2, 5, 4, 3, 4, 6, 4, 5, 6};
    AQ_CHECK(r->npoints == 7 && r->ncells == 4);
    if (r->npoints == 7 && r->ncells == 4) {
      for (int i = 0; i < 7; i++) {
        AQ_CHECK(r->xyz[3 * i] == pxy[2 * i] && r->xyz[3 * i + 1] == pxy[2 * i + 1]);
        AQ_CHECK(r->xyz[3 * i + 2] == 0.0);
      }
      AQ_CHECK(memcmp(r->types, want_types, 4) == 0);
      AQ_CHECK(memcmp(r->offsets, want_offs, sizeof want_offs) == 0);
      AQ_CHECK(memcmp(r->conn, want_conn, sizeof want_conn) == 0);
      int kd = aq_vtk_read_grid_find(r, "DomainIDs", 0);
      int km = aq_vtk_read_grid_find(r, "MaterialIDs", 0);
      AQ_CHECK(kd >= 0 && km >= 0);
      for (int e = 0; kd >= 0 && km >= 0 && e < 4; e++) {
        AQ_CHECK(r->array_data[kd][e] == edom[e]);
        AQ_CHECK(r->array_data[km][e] == material[edom[e]]);
      }
    }
  } else {
    AQ_CHECK_MSG(0, "mesh2d read back: %s", d.msg);
  }
  aq_vtk_read_grid_destroy(r);

  /* A node index out of range is refused before anything is written. */
  m->conn[5] = 99;
  snprintf(path, sizeof path, "%s/bad2d.vtu", g_dir);
  AQ_CHECK(aq_mesh2d_write_vtu(path, m, material, AQ_VTK_LZ4, NULL) == AQ_ERR_ARG);
  AQ_CHECK(!exists(path));
  aq_mesh2d_destroy(m);
}

static void test_failures(void) {
  aq_vtk_array ca[2], pa[2];
  aq_vtk_grid g = make_grid3(ca, pa);
  char path[128];
  aq_diag d;
  snprintf(path, sizeof path, "%s/missing/grid.vtu", g_dir);
  AQ_CHECK(aq_vtk_write(path, &g, AQ_VTK_LZ4, &d) == AQ_ERR_IO);
  AQ_CHECK(d.status == AQ_ERR_IO && d.msg[0] != '\0');
  AQ_CHECK(!exists(path));
  AQ_CHECK(count_temp_files() == 0);

  /* A node index out of range is refused before anything is written. */
  int32_t conn_bad[23];
  memcpy(conn_bad, conn3, sizeof conn_bad);
  conn_bad[20] = 14;
  aq_vtk_grid gb = g;
  gb.conn = conn_bad;
  snprintf(path, sizeof path, "%s/bad3d.vtu", g_dir);
  AQ_CHECK(aq_vtk_write(path, &gb, AQ_VTK_NONE, &d) == AQ_ERR_ARG);
  AQ_CHECK(!exists(path) && count_temp_files() == 0);
  snprintf(path, sizeof path, "%s/missing/grid.vtu", g_dir);

  /* Reading: a missing file is an I/O error, garbage is VTK's error. */
  aq_vtk_read_grid *r = NULL;
  AQ_CHECK(aq_vtk_read(path, &r, &d) == AQ_ERR_IO && r == NULL);
  snprintf(path, sizeof path, "%s/garbage.vtu", g_dir);
  FILE *f = fopen(path, "w");
  AQ_CHECK(f != NULL);
  if (f) {
    fputs("<VTKFile type=\"UnstructuredGrid\"><oops></VTKFile>\n", f);
    fclose(f);
  }
  AQ_CHECK(aq_vtk_read(path, &r, &d) == AQ_ERR_EXTERNAL && r == NULL);
  remove(path);
}

/* Remove every file of g_dir, then g_dir. */
static void cleanup(void) {
  DIR *dir = opendir(g_dir);
  if (!dir) return;
  struct dirent *e;
  char p[512];
  while ((e = readdir(dir)) != NULL) {
    if (e->d_name[0] == '.') continue;
    snprintf(p, sizeof p, "%s/%s", g_dir, e->d_name);
    remove(p);
  }
  closedir(dir);
  rmdir(g_dir);
}

int main(void) {
  snprintf(g_dir, sizeof g_dir, "/tmp/aq_vtk_io_XXXXXX");
  if (!mkdtemp(g_dir)) {
    perror("mkdtemp");
    return 1;
  }
  aq_vtk_array ca[2], pa[2];
  aq_vtk_grid g = make_grid3(ca, pa);
  char path[128];
  snprintf(path, sizeof path, "%s/probe.vtu", g_dir);
  if (aq_vtk_write(path, &g, AQ_VTK_NONE, NULL) == AQ_ERR_UNAVAILABLE) {
    aq_vtk_read_grid *r = NULL;
    AQ_CHECK(aq_vtk_read(path, &r, NULL) == AQ_ERR_UNAVAILABLE);
    printf("test_vtk_io: built without VTK, only the stubs were checked\n");
  } else {
    test_grid3();
    test_mesh2d();
    test_failures();
  }
  cleanup();
  return aq_test_result("test_vtk_io");
}
