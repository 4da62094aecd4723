/* test_tetgen.c -- aq_tetgen_volume on closed surfaces with known
 * volumes, and refusal of open / self-intersecting surfaces. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "aq_extrude.h"
#include "aq_tetgen.h"
#include "aq_types.h"
#include "aq_test.h"

/* Unit cube [0,1]^3, 8 corners, 12 outward triangles. */
static const double cube_xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0,
                                    0, 0, 1, 1, 0, 1, 1, 1, 1, 0, 1, 1};
static const int32_t cube_tris[36] = {
    0, 2, 1, 0, 3, 2, /* bottom z=0 */ 4, 5, 6, 4, 6, 7, /* top z=1 */
    0, 1, 5, 0, 5, 4, /* y=0 */        1, 2, 6, 1, 6, 5, /* x=1 */
    2, 3, 7, 2, 7, 6, /* y=1 */        3, 0, 4, 3, 4, 7  /* x=0 */
};

static void test_cube(void) {
  double vol = -1;
  int64_t nt = 0;
  aq_diag d;
  aq_status s = aq_tetgen_volume(8, cube_xyz, 12, cube_tris, &vol, &nt, &d);
  AQ_CHECK_MSG(s == AQ_OK, "cube: %s", d.msg);
  AQ_CHECK_MSG(fabs(vol - 1.0) <= 1e-12, "cube volume %.17g", vol);
  AQ_CHECK(nt >= 5);

  /* Scaled and shifted: volume scales with the product of the factors. */
  double xyz[24];
  for (int i = 0; i < 8; i++) {
    xyz[3 * i] = 1000.0 + 250.0 * cube_xyz[3 * i];
    xyz[3 * i + 1] = -40.0 + 4.0 * cube_xyz[3 * i + 1];
    xyz[3 * i + 2] = 12.5 + 0.5 * cube_xyz[3 * i + 2];
  }
  s = aq_tetgen_volume(8, xyz, 12, cube_tris, &vol, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "box: %s", d.msg);
  AQ_CHECK_MSG(fabs(vol - 500.0) <= 1e-12 * 500.0, "box volume %.17g", vol);
}

/* A prism over the triangle (0,0) (3,0) (0,2), from z = 1 to z = 2.5 with
 * its three quadrilateral sides split into two triangles each:
 * volume = area 3 * height 1.5 = 4.5. */
static void test_prism(void) {
  static const double xyz[18] = {0, 0, 1, 3, 0, 1, 0, 2, 1, 0, 0, 2.5, 3, 0, 2.5, 0, 2, 2.5};
  static const int32_t tris[24] = {0, 2, 1, 3, 4, 5, 0, 1, 4, 0, 4, 3,
                                   1, 2, 5, 1, 5, 4, 2, 0, 3, 2, 3, 5};
  double vol = -1;
  aq_diag d;
  aq_status s = aq_tetgen_volume(6, xyz, 8, tris, &vol, NULL, &d);
  AQ_CHECK_MSG(s == AQ_OK, "prism: %s", d.msg);
  AQ_CHECK_MSG(fabs(vol - 4.5) <= 1e-12 * 4.5, "prism volume %.17g", vol);
}

static void test_failures(void) {
  double vol = -1;
  aq_diag d;
  /* Open: the cube without its top (10 triangles). */
  int32_t open_tris[30];
  memcpy(open_tris, cube_tris, 6 * sizeof(int32_t));
  memcpy(open_tris + 6, cube_tris + 12, 24 * sizeof(int32_t));
  aq_status s = aq_tetgen_volume(8, cube_xyz, 10, open_tris, &vol, NULL, &d);
  AQ_CHECK(s == AQ_ERR_EXTERNAL);
  AQ_CHECK(strstr(d.msg, "not closed") != NULL);

  /* Index out of range is an argument error. */
  int32_t bad[36];
  memcpy(bad, cube_tris, sizeof bad);
  bad[7] = 8;
  AQ_CHECK(aq_tetgen_volume(8, cube_xyz, 12, bad, &vol, NULL, &d) == AQ_ERR_ARG);

  /* Self-intersecting: two closed tetrahedra that pierce each other
   * (every edge still used twice, so only TetGen can tell). */
  static const double xyz[24] = {0, 0, 0,     2, 0, 0,     0, 2, 0,     0, 0, 2,
                                 0.5, 0.5, 0.5, 2.5, 0.5, 0.5, 0.5, 2.5, 0.5, 0.5, 0.5, 2.5};
  static const int32_t tris[24] = {0, 2, 1, 0, 1, 3, 1, 2, 3, 0, 3, 2,
                                   4, 6, 5, 4, 5, 7, 5, 6, 7, 4, 7, 6};
  s = aq_tetgen_volume(8, xyz, 8, tris, &vol, NULL, &d);
  AQ_CHECK_MSG(s == AQ_ERR_EXTERNAL, "self-intersection: status %d (%s), volume %g", (int)s,
               d.msg, vol);
}

/* A hexahedron whose node 6 lies below its bottom face: its own faces
 * cross, so TetGen cannot tetrahedralise the material's surface.  The
 * volume check must then say where, that the mesh is not the fault, and
 * what to do (issue 20: never only "the surface intersects itself"). */
static void a_failed_check_says_where_and_what_to_do(void) {
  double xyz[24] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0, 0, 0, 1, 1, 0, 1, 0.6, 0.6, -1, 0, 1, 1};
  int32_t conn[8] = {0, 1, 2, 3, 4, 5, 6, 7}, offsets[2] = {0, 8}, zero = 0, mat = 7;
  int32_t node2d[8] = {0, 1, 2, 3, 0, 1, 2, 3}, level[8] = {1, 1, 1, 1, 0, 0, 0, 0};
  uint8_t type = AQ_VTK_HEXAHEDRON;
  aq_mesh3d m = {.nnodes2d = 4, .nlevels = 2, .nnodes = 8, .xyz = xyz, .elevation = NULL,
                 .node2d = node2d, .node_level = level, .ncells = 1, .types = &type,
                 .offsets = offsets, .conn = conn, .material = &mat, .layer = &zero,
                 .sublayer = &zero, .domain = &zero};
  aq_volume_check *vc = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_volume_check_run(&m, &vc, &d);
  if (s == AQ_OK) { /* TetGen took it: nothing to explain, but it must not agree */
    AQ_CHECK_MSG(vc->rel_error[0] > 1e-6, "twisted cell: TetGen volume %g = mesh %g",
                 vc->tetgen_volume[0], vc->mesh_volume[0]);
    aq_volume_check_destroy(vc);
    return;
  }
  AQ_CHECK_MSG(s == AQ_ERR_EXTERNAL, "status %d: %s", (int)s, d.msg);
  AQ_CHECK_MSG(strstr(d.msg, "material 7") && strstr(d.msg, "without --check-volume") &&
                   strstr(d.msg, "x 0..1"),
               "%s", d.msg);
}

int main(void) {
  double vol;
  aq_status s = aq_tetgen_volume(8, cube_xyz, 12, cube_tris, &vol, NULL, NULL);
  if (s == AQ_ERR_UNAVAILABLE) {
    printf("test_tetgen: built without TetGen, only the stub was checked\n");
  } else {
    test_cube();
    test_prism();
    test_failures();
    a_failed_check_says_where_and_what_to_do();
  }
  return aq_test_result("test_tetgen");
}
