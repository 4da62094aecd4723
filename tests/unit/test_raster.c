/* test_raster.c -- layers/aq_raster.h: read ESRI ASCII grids (from
 * tests/data/rasters) and a GeoTIFF written here byte by byte, sample known
 * planes, and the outside / no-data answers. */
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_raster.h"
#include "aq_test.h"

#define RASTERS AQ_TEST_DATA "/rasters"

/* The plane of plane.asc / holes.asc (4 x 3 cells of 10, corner 100,200). */
static double plane_asc(double x, double y) { return 1 + 0.25 * (x - 100) + 0.5 * (y - 200); }

static void test_asc_plane(void) {
  aq_raster *r = NULL;
  aq_diag d;
  aq_status s = aq_raster_open(RASTERS "/plane.asc", &r, &d);
  AQ_CHECK_MSG(s == AQ_OK, "plane.asc: %s", d.msg);
  if (s != AQ_OK) return;
  AQ_CHECK(r->nx == 4 && r->ny == 3 && r->has_nodata && r->nodata == -9999.0);
  double x0, x1, y0, y1;
  aq_raster_extent(r, &x0, &x1, &y0, &y1);
  AQ_CHECK(x0 == 100.0 && x1 == 140.0 && y0 == 200.0 && y1 == 230.0);

  /* Between the outermost centres (105..135, 205..225) the plane is exact. */
  int bad = 0, n = 0;
  for (int a = 0; a <= 30; a++)
    for (int b = 0; b <= 20; b++) {
      double x = 105 + a * 1.0 + (a % 3) * 0.1, y = 205 + b * 0.97;
      if (x > 135) x = 135;
      double z = -1;
      n++;
      if (aq_raster_sample(r, x, y, &z) != AQ_RASTER_INSIDE ||
          fabs(z - plane_asc(x, y)) > 1e-12 * fabs(plane_asc(x, y)))
        bad++;
    }
  AQ_CHECK_MSG(bad == 0, "%d of %d plane samples wrong", bad, n);

  /* The half-cell border holds the outermost centres' values. */
  double z = 0;
  AQ_CHECK(aq_raster_sample(r, 101, 215, &z) == AQ_RASTER_INSIDE);
  AQ_CHECK(fabs(z - plane_asc(105, 215)) <= 1e-12);
  AQ_CHECK(aq_raster_sample(r, 100, 200, &z) == AQ_RASTER_INSIDE);
  AQ_CHECK(fabs(z - plane_asc(105, 205)) <= 1e-12);
  AQ_CHECK(aq_raster_sample(r, 140, 230, &z) == AQ_RASTER_INSIDE);
  AQ_CHECK(fabs(z - plane_asc(135, 225)) <= 1e-12);

  /* Outside, just beyond each edge. */
  AQ_CHECK(aq_raster_sample(r, 99.999, 210, &z) == AQ_RASTER_OUTSIDE);
  AQ_CHECK(aq_raster_sample(r, 140.001, 210, &z) == AQ_RASTER_OUTSIDE);
  AQ_CHECK(aq_raster_sample(r, 120, 199.999, &z) == AQ_RASTER_OUTSIDE);
  AQ_CHECK(aq_raster_sample(r, 120, 230.001, &z) == AQ_RASTER_OUTSIDE);
  AQ_CHECK(aq_raster_sample(r, NAN, 210, &z) == AQ_RASTER_OUTSIDE);
  aq_raster_close(r);
}

static void test_asc_nodata(void) {
  aq_raster *r = NULL;
  aq_diag d;
  aq_status s = aq_raster_open(RASTERS "/holes.asc", &r, &d);
  AQ_CHECK_MSG(s == AQ_OK, "holes.asc: %s", d.msg);
  if (s != AQ_OK) return;
  double z = 0;
  /* Cell (column 2, row 1) has its centre at (125, 215) and holds no-data. */
  AQ_CHECK(aq_raster_sample(r, 125, 215, &z) == AQ_RASTER_NODATA);
  AQ_CHECK(aq_raster_sample(r, 120, 215, &z) == AQ_RASTER_NODATA);
  AQ_CHECK(aq_raster_sample(r, 130, 210, &z) == AQ_RASTER_NODATA);
  AQ_CHECK(aq_raster_sample(r, 134, 224, &z) == AQ_RASTER_NODATA);
  /* A neighbouring centre gives it zero weight. */
  AQ_CHECK(aq_raster_sample(r, 115, 215, &z) == AQ_RASTER_INSIDE && z == plane_asc(115, 215));
  AQ_CHECK(aq_raster_sample(r, 125, 225, &z) == AQ_RASTER_INSIDE && z == plane_asc(125, 225));
  AQ_CHECK(aq_raster_sample(r, 108, 207, &z) == AQ_RASTER_INSIDE &&
           fabs(z - plane_asc(108, 207)) <= 1e-12);
  aq_raster_close(r);
}

/* ---- a minimal GeoTIFF: one strip of Float64, pixel scale + tie point --- */
static void put16(uint8_t *b, size_t at, unsigned v) {
  b[at] = (uint8_t)(v & 0xff), b[at + 1] = (uint8_t)(v >> 8);
}
static void put32(uint8_t *b, size_t at, uint32_t v) {
  for (int k = 0; k < 4; k++) b[at + k] = (uint8_t)(v >> (8 * k));
}
static void putf64(uint8_t *b, size_t at, double v) {
  uint64_t u;
  memcpy(&u, &v, 8);
  for (int k = 0; k < 8; k++) b[at + k] = (uint8_t)(u >> (8 * k));
}

/* Write an nx x ny Float64 GeoTIFF with top-left corner (x0, y0), cell
 * size (sx, sy) (y decreasing downwards) and no-data "-9999". */
static int write_geotiff(const char *path, int nx, int ny, double x0, double y0, double sx,
                         double sy, const double *z) {
  enum { NTAG = 15, IFD = 8, EXTRA = 200, IMG = 296 };
  size_t size = IMG + (size_t)nx * ny * 8;
  uint8_t *b = calloc(size, 1);
  if (!b) return 0;
  b[0] = 'I', b[1] = 'I';
  put16(b, 2, 42);
  put32(b, 4, IFD);
  put16(b, IFD, NTAG);
  static const unsigned tag[NTAG] = {256, 257, 258, 259, 262, 273, 277, 278,
                                     279, 284, 339, 33550, 33922, 34735, 42113};
  static const unsigned type[NTAG] = {4, 4, 3, 3, 3, 4, 3, 4, 4, 3, 3, 12, 12, 3, 2};
  uint32_t count[NTAG] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 3, 6, 8, 6};
  uint32_t value[NTAG] = {(uint32_t)nx, (uint32_t)ny, 64, 1, 1, IMG, 1, (uint32_t)ny,
                          (uint32_t)(nx * ny * 8), 1, 3, EXTRA, EXTRA + 24, EXTRA + 72,
                          EXTRA + 88};
  for (int k = 0; k < NTAG; k++) {
    size_t e = IFD + 2 + 12 * (size_t)k;
    put16(b, e, tag[k]);
    put16(b, e + 2, type[k]);
    put32(b, e + 4, count[k]);
    put32(b, e + 8, value[k]);
  }
  put32(b, IFD + 2 + 12 * NTAG, 0); /* no next IFD */
  putf64(b, EXTRA, sx), putf64(b, EXTRA + 8, sy), putf64(b, EXTRA + 16, 0);
  double tie[6] = {0, 0, 0, x0, y0, 0};
  for (int k = 0; k < 6; k++) putf64(b, EXTRA + 24 + 8 * (size_t)k, tie[k]);
  static const unsigned keys[8] = {1, 1, 0, 1, 1025, 0, 1, 1}; /* RasterPixelIsArea */
  for (int k = 0; k < 8; k++) put16(b, EXTRA + 72 + 2 * (size_t)k, keys[k]);
  memcpy(b + EXTRA + 88, "-9999", 6);
  for (int k = 0; k < nx * ny; k++) putf64(b, IMG + 8 * (size_t)k, z[k]);
  FILE *f = fopen(path, "wb");
  int ok = f && fwrite(b, 1, size, f) == size;
  if (f) ok = (fclose(f) == 0) && ok;
  free(b);
  return ok;
}

static double plane_tif(double x, double y) { return -3.0 + x / 3.0 - y / 7.0; }

static void test_geotiff(void) {
  enum { NX = 5, NY = 4 };
  const double x0 = 500, y0 = 1000, sx = 2, sy = 3;
  double z[NX * NY];
  for (int j = 0; j < NY; j++)
    for (int i = 0; i < NX; i++)
      z[j * NX + i] = plane_tif(x0 + sx * (i + 0.5), y0 - sy * (j + 0.5));
  z[2 * NX + 4] = -9999; /* column 4, row 2: centre (509, 992.5) */
  char path[] = "/tmp/aq_raster_XXXXXX"; /* GDAL goes by content */
  int fd = mkstemp(path);
  AQ_CHECK(fd >= 0);
  if (fd < 0) return;
  close(fd);
  AQ_CHECK(write_geotiff(path, NX, NY, x0, y0, sx, sy, z));

  aq_raster *r = NULL;
  aq_diag d;
  aq_status s = aq_raster_open(path, &r, &d);
  AQ_CHECK_MSG(s == AQ_OK, "GeoTIFF: %s", d.msg);
  if (s == AQ_OK) {
    AQ_CHECK(r->nx == NX && r->ny == NY && r->has_nodata && r->nodata == -9999.0);
    double a, b2, c, e;
    aq_raster_extent(r, &a, &b2, &c, &e);
    AQ_CHECK(a == 500 && b2 == 510 && c == 988 && e == 1000);
    int bad = 0;
    for (int k = 0; k <= 40; k++) {
      double x = 501 + 6.0 * k / 40.0, y = 998.5 - 7.5 * ((k * 7) % 41) / 40.0;
      double v = 0;
      if (aq_raster_sample(r, x, y, &v) != AQ_RASTER_INSIDE ||
          fabs(v - plane_tif(x, y)) > 1e-12 * fabs(plane_tif(x, y)))
        bad++;
    }
    AQ_CHECK_MSG(bad == 0, "%d GeoTIFF plane samples wrong", bad);
    double v = 0;
    AQ_CHECK(aq_raster_sample(r, 509, 992.5, &v) == AQ_RASTER_NODATA);
    AQ_CHECK(aq_raster_sample(r, 508, 991, &v) == AQ_RASTER_NODATA);
    AQ_CHECK(aq_raster_sample(r, 510.5, 995, &v) == AQ_RASTER_OUTSIDE);
    AQ_CHECK(aq_raster_sample(r, 505, 987.9, &v) == AQ_RASTER_OUTSIDE);
    aq_raster_close(r);
  }
  remove(path);
}

static void test_errors(void) {
  aq_raster *r = (aq_raster *)&r; /* must be reset to NULL */
  aq_diag d;
  AQ_CHECK(aq_raster_open(RASTERS "/no_such_file.asc", &r, &d) == AQ_ERR_IO && r == NULL);
  AQ_CHECK(strstr(d.file, "no_such_file.asc") != NULL);
  /* A text file that is no raster. */
  AQ_CHECK(aq_raster_open(AQ_TEST_DATA "/../unit/test_raster.c", &r, &d) == AQ_ERR_EXTERNAL);
  AQ_CHECK(r == NULL && d.msg[0] != '\0');
}

int main(void) {
  aq_raster *r = NULL;
  aq_status s = aq_raster_open(RASTERS "/plane.asc", &r, NULL);
  if (s == AQ_ERR_UNAVAILABLE) {
    AQ_CHECK(r == NULL);
    printf("test_raster: built without GDAL, only the stub was checked\n");
  } else {
    aq_raster_close(r);
    test_asc_plane();
    test_asc_nodata();
    test_geotiff();
    test_errors();
  }
  return aq_test_result("test_raster");
}
