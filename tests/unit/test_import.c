/* test_import.c -- the pure geometry of `aqmesh import` (aq_import_topo.h,
 * aq_import_simplify.h), the `crs` statement of the model reader, and a
 * whole import of a GeoJSON file written here as text, read back with
 * aq_model_read.
 *
 * Independent expectations: coordinates and counts of the hand-made
 * fixtures (a shared border whose vertices differ on each side must end
 * up as the union of both vertex lists, on both sides), closed-form
 * distances for Douglas-Peucker, and the model reader's own parse of the
 * written file. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_import.h"
#include "aq_import_simplify.h"
#include "aq_import_topo.h"
#include "aq_model.h"
#include "aq_test.h"

/* Two unit-100 squares side by side; A has vertices at y = 25, 50 on
 * x = 100, B at y = 30, 70, and B's corner (100, 100) is off by dx. */
static aq_status two_squares(double dx, double tol, aq_topo *t, aq_diag *d) {
  static const int64_t fid[2] = {1, 2};
  static const double sp[2] = {10, 10};
  static const int32_t prs[3] = {0, 1, 2};
  static const int32_t rs[3] = {0, 6, 12};
  double xy[24] = {0, 0, 100, 0, 100, 25, 100, 50, 100, 100, 0, 100,
                   100, 0, 200, 0, 200, 100, 100, 100, 100, 70, 100, 30};
  xy[18] += dx; /* B's (100, 100) */
  aq_topo_input in = {2, fid, sp, prs, 2, rs, xy};
  return aq_topo_build(&in, tol, t, d);
}

static void test_shared_border(void) {
  aq_topo t;
  aq_diag d;
  AQ_CHECK(two_squares(1e-4, 1e-3, &t, &d) == AQ_OK);
  /* 6 + 6 points, (100,0) and (100,100) snapped together: 10 vertices */
  AQ_CHECK_MSG(t.nv == 10, "%d vertices", (int)t.nv);
  int32_t inter = 0, outline = 0;
  for (int32_t e = 0; e < t.ne; e++) {
    if (t.e_use[e] == 2) {
      inter++;
      for (int k = 0; k < 2; k++) AQ_CHECK(fabs(t.vxy[2 * t.e_v[2 * e + k]] - 100) < 1e-3);
    } else {
      outline++;
    }
  }
  /* x = 100 carries 0, 25, 30, 50, 70, 100: five interface edges */
  AQ_CHECK_MSG(inter == 5, "%d interface edges", (int)inter);
  AQ_CHECK_MSG(outline == 6, "%d outline edges", (int)outline);
  t.corner_deg = 60; /* the squares' corners (90 degrees, edges of 100 >= 0.1 x 10) */
  t.corner_len = 0.1;
  AQ_CHECK(aq_topo_finish(&t, &d) == AQ_OK);
  int nchar = 0;
  for (int32_t v = 0; v < t.nv; v++) nchar += (t.vflag[v] & AQ_TOPO_CHAR) != 0;
  /* (0,0), (0,100), (200,0), (200,100) and the two where A, B and the outside meet */
  AQ_CHECK_MSG(nchar == 6, "%d characteristic vertices", nchar);
  /* the border between the two meeting points is one chain of 6 vertices */
  int found = 0;
  for (int32_t c = 0; c < t.nchains; c++)
    if (t.chain_start[c + 1] - t.chain_start[c] == 6) found++;
  AQ_CHECK_MSG(found == 1, "%d chains of the shared border", found);
  aq_topo_free(&t);
}

static void test_overlap_gap(void) {
  aq_topo t;
  aq_diag d;
  /* B's corner 2 into A (a crossing beyond the tolerance) */
  AQ_CHECK(two_squares(-2, 1e-3, &t, &d) == AQ_ERR_GEOMETRY);
  AQ_CHECK_MSG(strstr(d.msg, "overlap") && strstr(d.msg, "1") && strstr(d.msg, "2"), "%s", d.msg);
  aq_topo_free(&t);
  /* B's corner 2 away from A: a wedge-shaped gap 30 long, up to 2 wide
   * (narrower than half the spacing, 5), far from where A and B meet */
  AQ_CHECK(two_squares(2, 1e-3, &t, &d) == AQ_ERR_GEOMETRY);
  AQ_CHECK_MSG(strstr(d.msg, "gap") && (strstr(d.msg, "features 1 and 2") || strstr(d.msg, "features 2 and 1")),
               "%s", d.msg);
  aq_topo_free(&t);
  /* 1e-4 off with a tolerance of 1e-3: snapped, accepted */
  AQ_CHECK(two_squares(1e-4, 1e-3, &t, &d) == AQ_OK);
  aq_topo_free(&t);
}

/* Four zones framing the square [40,60]^2, which belongs to none: a gap
 * enclosed by zones, refused; the same square as a hole of one zone with
 * the frame made of that zone alone: accepted. */
static void test_enclosed_gap(void) {
  static const int64_t fid[4] = {1, 2, 3, 4};
  static const double sp[4] = {10, 10, 10, 10};
  static const int32_t prs[5] = {0, 1, 2, 3, 4};
  static const int32_t rs[5] = {0, 4, 8, 12, 16};
  const double xy[32] = {0, 0, 100, 0, 100, 40, 0, 40,        /* A below  */
                         0, 60, 100, 60, 100, 100, 0, 100,    /* B above  */
                         0, 40, 40, 40, 40, 60, 0, 60,        /* C left   */
                         60, 40, 100, 40, 100, 60, 60, 60};   /* D right  */
  aq_topo_input in = {4, fid, sp, prs, 4, rs, xy};
  aq_topo t;
  aq_diag d;
  AQ_CHECK(aq_topo_build(&in, 1e-3, &t, &d) == AQ_ERR_GEOMETRY);
  AQ_CHECK_MSG(strstr(d.msg, "enclosed") != NULL, "%s", d.msg);
  aq_topo_free(&t);
  static const int32_t prs1[2] = {0, 2};
  static const int32_t rs1[3] = {0, 4, 8};
  const double xy1[16] = {0, 0, 100, 0, 100, 100, 0, 100, 40, 40, 40, 60, 60, 60, 60, 40};
  aq_topo_input in1 = {1, fid, sp, prs1, 2, rs1, xy1};
  AQ_CHECK(aq_topo_build(&in1, 1e-3, &t, &d) == AQ_OK);
  aq_topo_free(&t);
}

static void test_add_point_path(void) {
  aq_topo t;
  aq_diag d;
  AQ_CHECK(two_squares(0, 1e-3, &t, &d) == AQ_OK);
  int32_t v0, v1;
  AQ_CHECK(aq_topo_add_point(&t, 100, 10, &v0, &d) == AQ_OK); /* inside an interface edge */
  AQ_CHECK(aq_topo_add_point(&t, 100, 100, &v1, &d) == AQ_OK); /* an existing vertex */
  AQ_CHECK(aq_topo_add_point(&t, 50, 50, &v1, &d) == AQ_ERR_GEOMETRY); /* inside A */
  AQ_CHECK(aq_topo_add_point(&t, 100, 100, &v1, &d) == AQ_OK);
  AQ_CHECK(aq_topo_finish(&t, &d) == AQ_OK);
  double pl[4] = {100, 10, 100, 100};
  int32_t *path = NULL, n = 0;
  AQ_CHECK(aq_topo_path(&t, v0, v1, 2, pl, 2, &path, &n, &d) == AQ_OK);
  /* 10, 25, 30, 50, 70, 100 */
  AQ_CHECK_MSG(n == 6, "path of %d vertices", (int)n);
  free(path);
  double off[4] = {50, 10, 50, 100}; /* across A: no interface follows it */
  AQ_CHECK(aq_topo_path(&t, v0, v1, 2, off, 2, &path, &n, &d) == AQ_ERR_GEOMETRY);
  free(path);
  aq_topo_free(&t);
}

static double seg_dist(const double *p, const double *a, const double *b) {
  double dx = b[0] - a[0], dy = b[1] - a[1], l2 = dx * dx + dy * dy;
  double u = ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / l2;
  u = u < 0 ? 0 : u > 1 ? 1 : u;
  return hypot(p[0] - a[0] - u * dx, p[1] - a[1] - u * dy);
}

/* Every dropped point within tol of the chord of the kept ones around it;
 * the number kept. */
static int check_dp(const double *xy, const uint8_t *keep, int n, double tol) {
  int kept = 0, last = 0;
  for (int i = 1; i < n; i++) {
    if (!keep[i]) continue;
    for (int k = last + 1; k < i; k++)
      AQ_CHECK_MSG(seg_dist(&xy[2 * k], &xy[2 * last], &xy[2 * i]) <= tol, "point %d", k);
    last = i;
    kept++;
  }
  return kept + 1;
}

static void test_dp(void) {
  /* a zigzag of amplitude 1 every 1 m over 100 m with a spike of 5 at 50 */
  double xy[2 * 101];
  int32_t idx[101];
  uint8_t keep[101];
  for (int i = 0; i <= 100; i++) {
    xy[2 * i] = i;
    xy[2 * i + 1] = i == 50 ? 5 : (i % 2 ? 1 : 0);
    idx[i] = i;
  }
  AQ_CHECK(aq_simplify_dp(xy, idx, 101, 2, keep) == AQ_OK);
  int kept = check_dp(xy, keep, 101, 2);
  AQ_CHECK_MSG(kept <= 9 && keep[0] && keep[50] && keep[100], "kept %d", kept);
  AQ_CHECK(aq_simplify_dp(xy, idx, 101, 1.5, keep) == AQ_OK);
  kept = check_dp(xy, keep, 101, 1.5);
  AQ_CHECK(aq_simplify_dp(xy, idx, 101, 0.5, keep) == AQ_OK);
  AQ_CHECK_MSG(check_dp(xy, keep, 101, 0.5) > 50, "kept at 0.5");
  /* a closed square ring of 40 points: at least 3 kept */
  double sq[2 * 41];
  int32_t ci[41];
  for (int i = 0; i < 40; i++) {
    int side = i / 10, k = i % 10;
    double pts[4][2] = {{k, 0}, {10, k}, {10 - k, 10}, {0, 10 - k}};
    sq[2 * i] = pts[side][0];
    sq[2 * i + 1] = pts[side][1];
    ci[i] = i;
  }
  ci[40] = 0;
  uint8_t ck[41];
  AQ_CHECK(aq_simplify_dp(sq, ci, 41, 0.1, ck) == AQ_OK);
  int ckept = 0;
  for (int i = 0; i < 40; i++) ckept += ck[i];
  AQ_CHECK_MSG(ckept == 4 && ck[0] && ck[10] && ck[20] && ck[30], "square kept %d", ckept);
  AQ_CHECK(fabs(aq_simplify_turn((double[]){0, 0}, (double[]){1, 0}, (double[]){1, 1}) - 90) < 1e-9);
}

/* A tolerance per point (the import's local tightening): the zigzag of
 * test_dp at 2, but 0.5 on points 20..30 and "keep" (< 0) at 80. */
static void test_dp_local(void) {
  double xy[2 * 101], tol[101];
  int32_t idx[101];
  uint8_t keep[101], keep2[101];
  for (int i = 0; i <= 100; i++) {
    xy[2 * i] = i;
    xy[2 * i + 1] = i == 50 ? 5 : (i % 2 ? 1 : 0);
    idx[i] = i;
    tol[i] = 2;
  }
  AQ_CHECK(aq_simplify_dp_local(xy, idx, 101, tol, keep) == AQ_OK);
  AQ_CHECK(aq_simplify_dp(xy, idx, 101, 2, keep2) == AQ_OK);
  AQ_CHECK_MSG(!memcmp(keep, keep2, sizeof keep), "one tolerance: not the points of aq_simplify_dp");
  for (int i = 20; i <= 30; i++) tol[i] = 0.5;
  tol[80] = -1;
  AQ_CHECK(aq_simplify_dp_local(xy, idx, 101, tol, keep) == AQ_OK);
  int last = 0, inside = 0, outside = 0;
  for (int i = 1; i <= 100; i++) {
    if (!keep[i]) continue;
    for (int k = last + 1; k < i; k++)
      AQ_CHECK_MSG(seg_dist(&xy[2 * k], &xy[2 * last], &xy[2 * i]) <= tol[k], "point %d off its chord", k);
    last = i;
    if (i >= 20 && i <= 30) inside++;
    else if (i < 100 && i != 80) outside++;
  }
  /* amplitude 1 > 0.5: at least every other point of 20..30 kept; elsewhere
   * as few as at 2 (test_dp: at most 9 in all), plus the ends of 20..30 */
  AQ_CHECK_MSG(inside >= 5 && outside <= 12 && keep[80], "kept %d in 20..30, %d elsewhere, 80: %d", inside,
               outside, keep[80]);
}

static void test_crs_statement(void) {
  const char *base = "aqmesh 1\npoint 1 0 0 10\npoint 2 100 0 10\npoint 3 0 100 10\n"
                     "domain a material 1\nloop 1 2 3\n";
  char buf[1024];
  aq_model *m = NULL;
  aq_diag d;
  snprintf(buf, sizeof buf, "%scrs EPSG:32633  # UTM 33N\n", base);
  AQ_CHECK(aq_model_parse(buf, NULL, &m, &d) == AQ_OK && m && m->crs && !strcmp(m->crs, "EPSG:32633"));
  aq_model_destroy(m);
  snprintf(buf, sizeof buf, "%scrs \"PROJCS[\"WGS 84 / UTM zone 33N\",UNIT[\"metre\",1]]\"\n", base);
  AQ_CHECK(aq_model_parse(buf, NULL, &m, &d) == AQ_OK && m &&
           !strcmp(m->crs, "PROJCS[\"WGS 84 / UTM zone 33N\",UNIT[\"metre\",1]]"));
  aq_model_destroy(m);
  AQ_CHECK(aq_model_parse(base, NULL, &m, &d) == AQ_OK && m && m->crs == NULL);
  aq_model_destroy(m);
  snprintf(buf, sizeof buf, "%scrs EPSG:1\ncrs EPSG:2\n", base);
  AQ_CHECK(aq_model_parse(buf, NULL, &m, &d) == AQ_ERR_MODEL && d.line == 8);
  snprintf(buf, sizeof buf, "%scrs utm 33\n", base);
  AQ_CHECK(aq_model_parse(buf, NULL, &m, &d) == AQ_ERR_SYNTAX && d.line == 7);
}

/* A GeoJSON file (plain text: no GDAL needed to write it) through the
 * whole import, read back by the model reader. */
static void test_geojson_import(void) {
  char dir[] = "/tmp/aq_test_import_XXXXXX";
  if (!mkdtemp(dir)) {
    AQ_CHECK(0);
    return;
  }
  char zones[256], out[256];
  snprintf(zones, sizeof zones, "%s/zones.geojson", dir);
  snprintf(out, sizeof out, "%s/model.aqm", dir);
  FILE *f = fopen(zones, "w");
  AQ_CHECK(f != NULL);
  if (!f) return;
  fputs("{\"type\":\"FeatureCollection\",\"crs\":{\"type\":\"name\",\"properties\":{\"name\":"
        "\"urn:ogc:def:crs:EPSG::32633\"}},\"features\":[\n"
        "{\"type\":\"Feature\",\"properties\":{\"mat\":3,\"name\":\"west zone\"},\"geometry\":"
        "{\"type\":\"Polygon\",\"coordinates\":[[[0,0],[100,0],[100,25],[100,50],[100,100],[0,100],[0,0]]]}},\n"
        "{\"type\":\"Feature\",\"properties\":{\"mat\":4,\"name\":\"east\"},\"geometry\":"
        "{\"type\":\"Polygon\",\"coordinates\":[[[100,0],[200,0],[200,100],[100,100],[100,70],[100,30],[100,0]]]}}\n"
        "]}\n", f);
  fclose(f);
  aq_import_opts o;
  memset(&o, 0, sizeof o);
  o.zones = zones;
  o.out = out;
  o.material_field = "mat";
  o.name_field = "name";
  o.spacing = 10;
  o.keep_vertices = 1;
  aq_import_result r;
  aq_diag d;
  aq_status s = aq_import_run(&o, &r, &d);
  if (s == AQ_ERR_UNAVAILABLE) {
    printf("test_import: no GDAL in this build, the GeoJSON import is skipped\n");
  } else {
    AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
    aq_model *m = NULL;
    AQ_CHECK(s || aq_model_read(out, &m, &d) == AQ_OK);
    if (m) {
      AQ_CHECK(m->ndomains == 2 && m->domain_material[0] == 3 && m->domain_material[1] == 4);
      AQ_CHECK(!strcmp(m->domain_name[0], "west_zone") && !strcmp(m->domain_name[1], "east"));
      AQ_CHECK(m->crs && !strcmp(m->crs, "EPSG:32633"));
      /* every vertex kept: 0,0 100,0 100,25 100,30 100,50 100,70 100,100 0,100 200,0 200,100 */
      AQ_CHECK_MSG(m->npoints == 10 && r.points_written == 10, "%d points", (int)m->npoints);
      /* both loops hold all six points of x = 100 */
      for (int32_t l = 0; l < 2; l++) {
        int on = 0;
        for (int32_t k = m->loop_start[l]; k < m->loop_start[l + 1]; k++)
          on += m->point_xy[2 * m->loop_pts[k]] == 100;
        AQ_CHECK_MSG(on == 6, "loop %d has %d points on x = 100", (int)l, on);
      }
      aq_model_destroy(m);
    }
  }
  aq_import_result_free(&r);
  unlink(zones);
  unlink(out);
  rmdir(dir);
}

int main(void) {
  test_shared_border();
  test_overlap_gap();
  test_add_point_path();
  test_enclosed_gap();
  test_dp();
  test_dp_local();
  test_crs_statement();
  test_geojson_import();
  return aq_test_result("test_import");
}
