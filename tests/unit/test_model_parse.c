/* test_model_parse.c -- the model-file parser and validator.
 *
 * Good files (tests/data/good) must parse into the right counts, values and
 * orientations; every file in tests/data/bad must be refused with the status,
 * line and message substring written in its header comments:
 *   # expect-status: AQ_ERR_GEOMETRY
 *   # expect-line: 7
 *   # expect: crosses
 *
 * One function per property: two_domains.aqm has its points, curve,
 * domains and loops; outer loops are counterclockwise and holes clockwise;
 * surfaces and layers are read with their values; options not given take
 * their defaults; points are found by their id; every item remembers its
 * line; CRLF line ends and trailing comments read the same; the model check
 * notices a reversed loop and a bad index; the other good files give their
 * loops, options, wells and rivers; a raster path is resolved against the
 * model file's folder; a missing file is an I/O error; every bad file is
 * refused as its header expects; generated models are accepted with the
 * right orientations; a large model parses, and a crossing in it is found.
 */
#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "aq_model.h"
#include "aq_predicates.h"
#include "aq_randmodel.h"
#include "aq_test.h"

#ifndef AQ_TEST_DATA
#define AQ_TEST_DATA "tests/data"
#endif

/* Twice the signed area of loop l (positive: counter-clockwise). */
static double loop_area2(const aq_model *m, int32_t l) {
  double a = 0;
  int32_t s = m->loop_start[l], n = m->loop_start[l + 1] - s;
  for (int32_t k = 0; k < n; k++) {
    const double *p = m->point_xy + 2 * m->loop_pts[s + k];
    const double *q = m->point_xy + 2 * m->loop_pts[s + (k + 1) % n];
    a += p[0] * q[1] - q[0] * p[1];
  }
  return a;
}

static aq_model *read_good(const char *name) {
  char path[1024];
  aq_diag d;
  aq_model *m = NULL;
  snprintf(path, sizeof path, "%s/good/%s", AQ_TEST_DATA, name);
  aq_status s = aq_model_read(path, &m, &d);
  AQ_CHECK_MSG(s == AQ_OK && m, "%s: %s:%d: %s", name, d.file, d.line, d.msg);
  if (m) AQ_CHECK(aq_model_check(m, &d) == AQ_OK);
  return m;
}

/* ---- two_domains.aqm: domain A (curved outline, a hole) around B ---------- */

static void two_domains_has_its_points_curve_domains_and_loops(const aq_model *m) {
  AQ_CHECK(m->npoints == 12);
  AQ_CHECK(m->ncurves == 1 && m->curve_start[1] == 9);
  AQ_CHECK(m->curve_pts[0] == m->curve_pts[8]); /* closed curve */
  AQ_CHECK(m->ndomains == 2 && m->nloops == 3);
  AQ_CHECK(strcmp(m->domain_name[0], "A") == 0 && strcmp(m->domain_name[1], "B") == 0);
  AQ_CHECK(m->domain_material[0] == 1 && m->domain_material[1] == 2);
  AQ_CHECK(m->domain_loop_start[1] == 2 && m->domain_loop_start[2] == 3);
}

/* Outer loops counter-clockwise, the hole clockwise; the hole was given
 * clockwise (9 12 11 10) and is kept as written. */
static void outer_loops_are_counterclockwise_and_holes_clockwise(const aq_model *m) {
  AQ_CHECK(loop_area2(m, 0) > 0); /* outer CCW */
  AQ_CHECK(loop_area2(m, 1) < 0); /* hole CW    */
  AQ_CHECK(loop_area2(m, 2) > 0); /* B's outer  */
  AQ_CHECK(fabs(loop_area2(m, 1) + loop_area2(m, 2)) < 1e-12); /* hole == B, reversed */
  int32_t h = m->loop_start[1];
  AQ_CHECK(m->point_id[m->loop_pts[h]] == 9 && m->point_id[m->loop_pts[h + 1]] == 12);
}

static void surfaces_and_layers_are_read_with_their_values(const aq_model *m) {
  AQ_CHECK(m->nsurfaces == 3 && m->surface_kind[0] == AQ_SURF_PLANE);
  AQ_CHECK(m->surface_param[0] == 20 && m->surface_param[1] == 0.1 && m->surface_param[2] == 0);
  AQ_CHECK(m->surface_kind[2] == AQ_SURF_CONSTANT && m->surface_param[6] == -10);
  AQ_CHECK(m->surface_path[0] == NULL);
  AQ_CHECK(m->nlayers == 2);
  AQ_CHECK(m->layer_top[0] == 0 && m->layer_bottom[0] == 1);
  AQ_CHECK(m->layer_top[1] == 1 && m->layer_bottom[1] == 2);
  AQ_CHECK(m->layer_sublayers[0] == 3 && m->layer_sublayers[1] == 2);
  AQ_CHECK(m->layer_material[0] == 1 && m->layer_material[1] == 2);
}

static void options_not_given_take_their_defaults(const aq_model *m) {
  AQ_CHECK(m->elements == AQ_ELEM_QUAD && !m->has_min_thickness && m->smoothing == -1);
  AQ_CHECK(m->river_nodes == AQ_RIVER_SHARED && !m->fill_rivers);
  AQ_CHECK(m->nrivers == 0 && m->nwells == 0);
}

static void points_are_found_by_their_id_with_their_spacing(const aq_model *m) {
  AQ_CHECK(aq_model_find_point(m, 12) >= 0 && m->point_id[aq_model_find_point(m, 12)] == 12);
  AQ_CHECK(aq_model_find_point(m, 13) == -1);
  AQ_CHECK(m->point_spacing[aq_model_find_point(m, 3)] == 0.45);
}

static void every_item_remembers_its_line(const aq_model *m) {
  AQ_CHECK(m->loop_line[0] == 19 && m->domain_line[1] == 21);
}

static void check_two_domains(const aq_model *m) {
  two_domains_has_its_points_curve_domains_and_loops(m);
  outer_loops_are_counterclockwise_and_holes_clockwise(m);
  surfaces_and_layers_are_read_with_their_values(m);
  options_not_given_take_their_defaults(m);
  points_are_found_by_their_id_with_their_spacing(m);
  every_item_remembers_its_line(m);
}

static void two_domains_aqm_reads_into_the_right_model(void) {
  aq_model *m = read_good("two_domains.aqm");
  if (m) {
    check_two_domains(m);
    AQ_CHECK(strstr(m->path, "two_domains.aqm") != NULL);
  }
  aq_model_destroy(m);
}

/* The same text with CRLF line ends and a comment at the end of every
 * line; a string's path is "<string>". */
static void crlf_line_ends_and_trailing_comments_read_the_same(void) {
  char path[1024];
  snprintf(path, sizeof path, "%s/good/two_domains.aqm", AQ_TEST_DATA);
  char *txt = aq_test_read_file(path);
  AQ_CHECK(txt != NULL);
  if (!txt) return;
  size_t n = strlen(txt);
  char *crlf = malloc(3 * n + 64), *o = crlf;
  for (size_t i = 0; i < n; i++) {
    if (txt[i] == '\n') {
      memcpy(o, "   # trailing comment\r\n", 23);
      o += 23;
    } else {
      *o++ = txt[i];
    }
  }
  *o = '\0';
  aq_diag d;
  aq_model *m = NULL;
  aq_status s = aq_model_parse(crlf, NULL, &m, &d);
  AQ_CHECK_MSG(s == AQ_OK, "CRLF: %d: %s", d.line, d.msg);
  if (m) {
    check_two_domains(m);
    AQ_CHECK(strcmp(m->path, "<string>") == 0);
  }
  aq_model_destroy(m);
  free(crlf);
  free(txt);
}

/* Reversed and back: refused, then accepted again. */
static void model_check_notices_a_reversed_loop(aq_model *m) {
  aq_diag d;
  int32_t s0 = m->loop_start[2], t0 = m->loop_pts[s0 + 1];
  m->loop_pts[s0 + 1] = m->loop_pts[s0 + 3];
  m->loop_pts[s0 + 3] = t0;
  AQ_CHECK(aq_model_check(m, &d) == AQ_ERR_INTERNAL);
  m->loop_pts[s0 + 3] = m->loop_pts[s0 + 1];
  m->loop_pts[s0 + 1] = t0;
  AQ_CHECK(aq_model_check(m, &d) == AQ_OK);
}

static void model_check_notices_a_bad_index(aq_model *m) {
  aq_diag d;
  m->layer_bottom[0] = 7;
  AQ_CHECK(aq_model_check(m, &d) == AQ_ERR_INTERNAL);
}

/* ---- the other good files ---------------------------------------------------- */

static void grid_2x2_aqm_gives_four_ccw_squares_and_its_options(void) {
  aq_model *m = read_good("grid_2x2.aqm");
  if (m) {
    AQ_CHECK(m->ndomains == 4 && m->nloops == 4);
    for (int32_t l = 0; l < 4; l++) AQ_CHECK(fabs(loop_area2(m, l) - 2.0) < 1e-12);
    AQ_CHECK(m->elements == AQ_ELEM_TRI && m->smoothing == 3);
    AQ_CHECK(m->domain_material[3] == 4);
  }
  aq_model_destroy(m);
}

static void two_holes_aqm_gives_two_cw_holes_and_min_thickness(void) {
  aq_model *m = read_good("two_holes.aqm");
  if (m) {
    AQ_CHECK(m->ndomains == 1 && m->nloops == 3);
    AQ_CHECK(loop_area2(m, 0) > 0 && loop_area2(m, 1) < 0 && loop_area2(m, 2) < 0);
    AQ_CHECK(fabs(loop_area2(m, 0) - 400) < 1e-9 && fabs(loop_area2(m, 1) + 32) < 1e-9);
    AQ_CHECK(m->has_min_thickness && m->min_thickness == 0.5);
  }
  aq_model_destroy(m);
}

static void wells_are_placed_in_the_domain_around_them(void) {
  aq_model *m = read_good("wells.aqm");
  if (m) {
    AQ_CHECK(m->nwells == 2);
    AQ_CHECK(m->point_id[m->well_pt[0]] == 200 && m->well_domain[0] == 1);
    AQ_CHECK(m->point_id[m->well_pt[1]] == 100 && m->well_domain[1] == 0);
    AQ_CHECK(m->well_line[0] == 14);
  }
  aq_model_destroy(m);
}

/* A well between a curved edge's chord and its arc is on the arc's side:
 * in models/well_curve.aqm well 9 is north of the chord 1-5 and south of
 * the curve; a well just outside a convex bulge's chord is inside it. */
static void wells_are_placed_against_the_curves_not_their_chords(void) {
  char path[1024];
  aq_diag d;
  aq_model *m = NULL;
  snprintf(path, sizeof path, "%s/models/well_curve.aqm", AQ_TEST_DATA);
  aq_status s = aq_model_read(path, &m, &d);
  AQ_CHECK_MSG(s == AQ_OK && m, "well_curve.aqm: %d: %s", d.line, d.msg);
  if (m) {
    AQ_CHECK(m->nwells == 2);
    AQ_CHECK_MSG(m->well_domain[0] == 1, "well 9 in domain %d, not 'south'", (int)m->well_domain[0]);
    AQ_CHECK(m->well_domain[1] == 0);
  }
  aq_model_destroy(m);
  const char *bulge = "aqmesh 1\npoint 1 0 0 5\npoint 2 100 0 5\npoint 3 100 100 5\n"
                      "point 4 0 100 5\npoint 5 50 -20 5\npoint 9 25 -12 2\ncurve 1 5 2\n"
                      "domain d material 1\nloop 1 5 2 3 4\nwell 9\n";
  m = NULL;
  s = aq_model_parse(bulge, "bulge", &m, &d);
  AQ_CHECK_MSG(s == AQ_OK && m && m->well_domain[0] == 0, "bulge: %d: %s", d.line, d.msg);
  aq_model_destroy(m);
}

static void rivers_are_read_with_name_width_points_and_options(void) {
  aq_model *m = read_good("river_interface.aqm");
  if (m) {
    AQ_CHECK(m->nrivers == 1);
    AQ_CHECK(strcmp(m->river_name[0], "main") == 0 && m->river_width[0] == 2.5);
    AQ_CHECK(m->river_start[1] == 3);
    AQ_CHECK(m->point_id[m->river_pts[1]] == 7);
    AQ_CHECK(m->river_nodes == AQ_RIVER_SPLIT && m->fill_rivers == 1);
    AQ_CHECK(m->nlayers == 1 && m->layer_sublayers[0] == 2);
  }
  aq_model_destroy(m);
}

static void a_raster_path_is_resolved_against_the_model_files_folder(void) {
  const char *txt = "aqmesh 1\npoint 1 0 0 1\npoint 2 1 0 1\npoint 3 0 1 1\n"
                    "domain D material 1\nloop 1 2 3\nsurface dem raster two_holes.aqm\n";
  char name[1024];
  snprintf(name, sizeof name, "%s/good/in_memory.aqm", AQ_TEST_DATA);
  aq_model *m = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(txt, name, &m, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s", d.msg);
  if (m) {
    char want[1024];
    snprintf(want, sizeof want, "%s/good/two_holes.aqm", AQ_TEST_DATA);
    AQ_CHECK(m->surface_kind[0] == AQ_SURF_RASTER);
    AQ_CHECK(m->surface_path[0] && strcmp(m->surface_path[0], want) == 0);
  }
  aq_model_destroy(m);
}

static void a_missing_file_is_an_io_error_naming_it_and_leaves_no_model(void) {
  aq_diag d;
  aq_model *m = (aq_model *)&d; /* must be reset to NULL on failure */
  aq_status s = aq_model_read(AQ_TEST_DATA "/good/no_such_file.aqm", &m, &d);
  AQ_CHECK(s == AQ_ERR_IO && m == NULL && strstr(d.file, "no_such_file") != NULL);
}

/* A folder given as the model path is named as such (it used to be "error
 * reading the model file"). */
static void a_folder_as_model_path_is_refused_as_a_folder(void) {
  aq_diag d;
  aq_model *m = (aq_model *)&d;
  aq_status s = aq_model_read(AQ_TEST_DATA "/good", &m, &d);
  AQ_CHECK_MSG(s == AQ_ERR_IO && m == NULL && strstr(d.msg, "is a folder") != NULL, "folder: %s", d.msg);
}

/* A UTF-8 byte-order mark before 'aqmesh 1' is skipped (it was read as part
 * of the first word: "got '\ufeffaqmesh'"), and line numbers are unchanged. */
static void a_utf8_byte_order_mark_is_skipped(void) {
  const char *txt = "\xEF\xBB\xBF" "aqmesh 1\npoint 1 0 0 1\npoint 2 1 0 1\npoint 3 0 1 1\n"
                    "domain D material 1\nloop 1 2 3\n";
  aq_model *m = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(txt, "bom.aqm", &m, &d);
  AQ_CHECK_MSG(s == AQ_OK, "bom: %s:%d: %s", d.file, d.line, d.msg);
  if (m) AQ_CHECK(m->npoints == 3 && m->point_line[0] == 2);
  aq_model_destroy(m);
}

/* ---- bad files ------------------------------------------------------------------ */

static int status_of(const char *name) {
  for (int s = 0; s < AQ_STATUS_COUNT; s++) {
    static const char *const names[] = {
        "AQ_OK", "AQ_ERR_NOMEM", "AQ_ERR_IO", "AQ_ERR_SYNTAX", "AQ_ERR_MODEL",
        "AQ_ERR_GEOMETRY", "AQ_ERR_MESH", "AQ_ERR_QUAD", "AQ_ERR_LAYERS", "AQ_ERR_VOLUME",
        "AQ_ERR_UNAVAILABLE", "AQ_ERR_EXTERNAL", "AQ_ERR_ARG", "AQ_ERR_INTERNAL"};
    if (s < (int)(sizeof names / sizeof names[0]) && strcmp(names[s], name) == 0) return s;
  }
  return -1;
}

/* Read the expectation header of a bad file. */
static int read_expect(const char *path, int *status, int *line, char *sub, size_t nsub) {
  FILE *f = fopen(path, "rb");
  if (!f) return 0;
  char buf[512];
  int got = 0;
  while (fgets(buf, sizeof buf, f) && buf[0] == '#') {
    buf[strcspn(buf, "\r\n")] = '\0';
    if (strncmp(buf, "# expect-status: ", 17) == 0) {
      *status = status_of(buf + 17);
      got |= 1;
    } else if (strncmp(buf, "# expect-line: ", 15) == 0) {
      *line = atoi(buf + 15);
      got |= 2;
    } else if (strncmp(buf, "# expect: ", 10) == 0) {
      snprintf(sub, nsub, "%s", buf + 10);
      got |= 4;
    }
  }
  fclose(f);
  return got == 7;
}

static int by_str(const void *a, const void *b) {
  return strcmp(*(char *const *)a, *(char *const *)b);
}

/* The .aqm files in dir, sorted by name (the caller frees each); -1 when
 * dir cannot be opened. */
static int list_aqm_files(const char *dir, char **names, int max) {
  DIR *dd = opendir(dir);
  AQ_CHECK(dd != NULL);
  if (!dd) return -1;
  int n = 0;
  struct dirent *de;
  while ((de = readdir(dd)) && n < max) {
    size_t len = strlen(de->d_name);
    if (len > 4 && strcmp(de->d_name + len - 4, ".aqm") == 0) {
      names[n] = malloc(len + 1);
      if (names[n]) strcpy(names[n++], de->d_name);
    }
  }
  closedir(dd);
  qsort(names, (size_t)n, sizeof names[0], by_str);
  return n;
}

/* aq_model_read refuses path with the status, line and message its header
 * expects, names the file, and leaves *out NULL. */
static void a_bad_file_is_refused_as_its_header_expects(const char *path, const char *name) {
  char sub[512];
  int want_status = -1, want_line = -1;
  AQ_CHECK_MSG(read_expect(path, &want_status, &want_line, sub, sizeof sub),
               "%s: missing expect header", name);
  aq_model *m = (aq_model *)path; /* any non-NULL value: must come back NULL */
  aq_diag d;
  aq_status s = aq_model_read(path, &m, &d);
  AQ_CHECK_MSG((int)s == want_status, "%s: status %s, expected status %d (%s:%d: %s)",
               name, aq_strerror(s), want_status, d.file, d.line, d.msg);
  AQ_CHECK_MSG(d.status == s, "%s: diag status", name);
  AQ_CHECK_MSG(d.line == want_line, "%s: line %d, expected %d (%s)", name, d.line,
               want_line, d.msg);
  AQ_CHECK_MSG(strstr(d.msg, sub) != NULL, "%s: message '%s' lacks '%s'", name, d.msg,
               sub);
  AQ_CHECK_MSG(strcmp(d.file, path) == 0, "%s: diag file '%s'", name, d.file);
  AQ_CHECK_MSG(m == NULL, "%s: *out not NULL", name);
}

/* At least 25 of them, each refused as its header expects. */
static void every_bad_file_is_refused_with_its_status_line_and_message(void) {
  char dir[1024];
  snprintf(dir, sizeof dir, "%s/bad", AQ_TEST_DATA);
  char *names[512];
  int n = list_aqm_files(dir, names, 512);
  if (n < 0) return;
  AQ_CHECK_MSG(n >= 25, "only %d bad inputs", n);
  for (int i = 0; i < n; i++) {
    char path[1200];
    snprintf(path, sizeof path, "%s/%s", dir, names[i]);
    a_bad_file_is_refused_as_its_header_expects(path, names[i]);
    free(names[i]);
  }
}

/* ---- generated and large models ------------------------------------------------ */

/* Generated valid models (tests/unit/support/aq_randmodel.h) are accepted,
 * and come out with every outer loop CCW and every hole CW. */
static void generated_models_are_accepted_with_ccw_outer_loops_and_cw_holes(void) {
  for (uint64_t seed = 1; seed <= 60; seed++) {
    char *txt[6] = {aq_randmodel_polar(seed), aq_randmodel_grid(seed, 1 + (int)(seed % 5), 2),
                    aq_randmodel_touching(seed), aq_randmodel_holes(seed, 1 + (int)(seed % 4)),
                    aq_randmodel_strip(seed), aq_randmodel_graded(seed)};
    for (int k = 0; k < 6; k++) {
      aq_model *m = NULL;
      aq_diag d;
      AQ_CHECK(txt[k] != NULL);
      aq_status s = txt[k] ? aq_model_parse(txt[k], "gen", &m, &d) : AQ_ERR_NOMEM;
      AQ_CHECK_MSG(s == AQ_OK, "generator %d seed %llu: line %d: %s", k,
                   (unsigned long long)seed, d.line, d.msg);
      if (m) {
        AQ_CHECK(aq_model_check(m, &d) == AQ_OK);
        for (int32_t dm = 0; dm < m->ndomains; dm++)
          for (int32_t l = m->domain_loop_start[dm]; l < m->domain_loop_start[dm + 1]; l++)
            AQ_CHECK((loop_area2(m, l) > 0) == (l == m->domain_loop_start[dm]));
        for (int32_t w = 0; w < m->nwells; w++)
          AQ_CHECK(m->well_domain[w] >= 0 && m->well_domain[w] < m->ndomains);
      }
      aq_model_destroy(m);
      free(txt[k]);
    }
  }
}

/* Append " first..last" (consecutive ids) to t. */
static size_t put_ids(char *t, size_t len, size_t cap, int first, int last) {
  for (int i = first; i <= last; i++) len += (size_t)snprintf(t + len, cap - len, " %d", i);
  return len;
}

/* Two concentric discretised circles of half points each: an outer domain
 * with a hole and the domain filling it, and a well at the centre.  Caller
 * frees; NULL when out of memory. */
static char *concentric_circles_text(int half) {
  size_t cap = (size_t)(2 * half) * 64 + 1024, len = 0;
  char *t = malloc(cap);
  if (!t) return NULL;
  len += (size_t)snprintf(t + len, cap - len, "aqmesh 1\n");
  for (int r = 0; r < 2; r++)
    for (int i = 0; i < half; i++) {
      double a = 2 * 3.14159265358979323846 * i / half, rad = r ? 50.0 : 100.0;
      len += (size_t)snprintf(t + len, cap - len, "point %d %.17g %.17g 0.1\n", r * half + i + 1,
                              rad * cos(a), rad * sin(a));
    }
  len += (size_t)snprintf(t + len, cap - len, "domain outer material 1\nloop");
  len = put_ids(t, len, cap, 1, half);
  len += (size_t)snprintf(t + len, cap - len, "\nloop");
  len = put_ids(t, len, cap, half + 1, 2 * half);
  len += (size_t)snprintf(t + len, cap - len, "\ndomain inner material 2\nloop");
  len = put_ids(t, len, cap, half + 1, 2 * half);
  snprintf(t + len, cap - len, "\npoint %d 0 0 0.1\nwell %d\n", 2 * half + 1, 2 * half + 1);
  return t;
}

/* A scaling check: the time is printed, not asserted. */
static void a_large_model_parses_with_its_loops_and_well(const char *t, int half) {
  clock_t c0 = clock();
  aq_model *m = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(t, "large", &m, &d);
  double sec = (double)(clock() - c0) / CLOCKS_PER_SEC;
  AQ_CHECK_MSG(s == AQ_OK, "large: %d: %s", d.line, d.msg);
  if (m) {
    AQ_CHECK(m->npoints == 2 * half + 1 && m->nloops == 3);
    AQ_CHECK(loop_area2(m, 0) > 0 && loop_area2(m, 1) < 0 && loop_area2(m, 2) > 0);
    AQ_CHECK(m->nwells == 1 && m->well_domain[0] == 1);
  }
  printf("large model: %d points, parse+validate %.3f s (informative)\n", 2 * half + 1, sec);
  aq_model_destroy(m);
}

/* The inner circle's first point moved outside the outer one ("50..." ->
 * "250..."): its edges cross the outer circle. */
static void a_crossing_in_a_large_model_is_found(char *t, int half) {
  char key[64];
  snprintf(key, sizeof key, "\npoint %d ", half + 1);
  char *p = strstr(t, key);
  AQ_CHECK(p != NULL);
  if (!p) return;
  memmove(p + strlen(key) + 1, p + strlen(key), strlen(p + strlen(key)) + 1);
  p[strlen(key)] = '2';
  aq_model *m = NULL;
  aq_diag d;
  aq_status s = aq_model_parse(t, "large", &m, &d);
  AQ_CHECK_MSG(s == AQ_ERR_GEOMETRY && m == NULL, "large/crossing: %s", d.msg);
  AQ_CHECK_MSG(strstr(d.msg, "cross") != NULL, "large/crossing: %s", d.msg);
}

int main(void) {
  two_domains_aqm_reads_into_the_right_model();
  crlf_line_ends_and_trailing_comments_read_the_same();
  aq_model *m = read_good("two_domains.aqm");
  if (m) {
    model_check_notices_a_reversed_loop(m);
    model_check_notices_a_bad_index(m);
  }
  aq_model_destroy(m);
  grid_2x2_aqm_gives_four_ccw_squares_and_its_options();
  two_holes_aqm_gives_two_cw_holes_and_min_thickness();
  wells_are_placed_in_the_domain_around_them();
  wells_are_placed_against_the_curves_not_their_chords();
  rivers_are_read_with_name_width_points_and_options();
  a_raster_path_is_resolved_against_the_model_files_folder();
  a_missing_file_is_an_io_error_naming_it_and_leaves_no_model();
  a_folder_as_model_path_is_refused_as_a_folder();
  a_utf8_byte_order_mark_is_skipped();
  every_bad_file_is_refused_with_its_status_line_and_message();
  generated_models_are_accepted_with_ccw_outer_loops_and_cw_holes();
  int half = 100000 / 2;
  char *large = concentric_circles_text(half);
  AQ_CHECK(large != NULL);
  if (large) {
    a_large_model_parses_with_its_loops_and_well(large, half);
    a_crossing_in_a_large_model_is_found(large, half);
  }
  free(large);
  return aq_test_result("test_model_parse");
}
