/* test_mf6_model.c -- the model statements for simulators: `boundary`,
 * `material M k`, `option units`; what they accept, what they refuse (with
 * the line), and that they survive the river-width step, which writes the
 * model back as text and parses it again. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_river.h"
#include "aq_test.h"

/* Two domains side by side: a [0,100]x[0,50], b [100,200]x[0,50]; the
 * edge 2-5 is their interface. */
static const char *BASE =
    "aqmesh 1\n"
    "point 1 0 0 10\npoint 2 100 0 10\npoint 3 200 0 10\n"
    "point 4 200 50 10\npoint 5 100 50 10\npoint 6 0 50 10\n"
    "domain a material 1\nloop 1 2 5 6\n"
    "domain b material 2\nloop 2 3 4 5\n";

static aq_model *parse_with(const char *extra, aq_status *st, aq_diag *d) {
  size_t n = strlen(BASE) + strlen(extra) + 1;
  char *t = malloc(n);
  snprintf(t, n, "%s%s", BASE, extra);
  aq_model *m = NULL;
  *st = aq_model_parse(t, "m.aqm", &m, d);
  free(t);
  return m;
}

static void test_accepts(void) {
  aq_diag d;
  aq_status s;
  aq_model *m = parse_with("boundary west head 10 6 1\n"
                           "boundary rim head -2.5 1 2 3\n"
                           "material 1 k 2.5\nmaterial 2 k 1e-4 k33 1e-5\n"
                           "option units feet\n", &s, &d);
  AQ_CHECK_MSG(s == AQ_OK && m, "%s:%d: %s", d.file, d.line, d.msg);
  if (!m) return;
  AQ_CHECK(m->nboundaries == 2 && strcmp(m->boundary_name[1], "rim") == 0);
  AQ_CHECK(m->boundary_head[0] == 10 && m->boundary_head[1] == -2.5);
  AQ_CHECK(m->boundary_start[0] == 0 && m->boundary_start[1] == 2 && m->boundary_start[2] == 5);
  AQ_CHECK(m->point_id[m->boundary_pts[0]] == 6 && m->point_id[m->boundary_pts[4]] == 3);
  AQ_CHECK(m->boundary_line[0] == 12 && m->matprop_line[1] == 15);
  AQ_CHECK(m->nmatprops == 2 && m->matprop_k[0] == 2.5 && m->matprop_k33[0] == 2.5);
  AQ_CHECK(m->matprop_k33[1] == 1e-5 && aq_model_find_matprop(m, 2) == 1);
  AQ_CHECK(aq_model_find_matprop(m, 7) == -1);
  AQ_CHECK(m->units && strcmp(m->units, "feet") == 0);
  aq_model_destroy(m);
  m = parse_with("", &s, &d);
  AQ_CHECK(s == AQ_OK && m && m->nboundaries == 0 && m->boundary_start[0] == 0 && !m->units);
  aq_model_destroy(m);
}

/* Each bad text is refused at line 12 with a message containing `want`. */
static void test_refuses(void) {
  static const char *const cases[][2] = {
      {"boundary mid head 1 2 5\n", "not on the outer boundary"},      /* interface */
      {"boundary x head 1 1 5\n", "no loop edge"},                     /* a diagonal */
      {"boundary x head 1 1 99\n", "unknown point id 99"},
      {"boundary x head 1 1\n", "wrong number of arguments"},
      {"boundary x level 1 1 2\n", "expected 'head'"},
      {"material 1 k 0\n", "k must be > 0"},
      {"material 1 k -3\n", "k must be > 0"},
      {"material 1 k 1 k33 0\n", "k33 must be > 0"},
      {"material 1 k 1 kz 2\n", "expected 'k33'"},
      {"option units parsecs\n", "bad value 'parsecs' for option 'units'"},
  };
  for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
    aq_diag d;
    aq_status s;
    aq_model *m = parse_with(cases[i][0], &s, &d);
    AQ_CHECK_MSG(s != AQ_OK && !m && d.line == 12 && strstr(d.msg, cases[i][1]),
                 "case %zu: line %d: %s", i, d.line, d.msg);
    aq_model_destroy(m);
  }
  static const char *const twice[][2] = {
      {"boundary x head 1 1 2\nboundary y head 2 2 1\n", "has one head"},
      {"boundary x head 1 1 2\nboundary x head 2 3 4\n", "duplicate boundary name"},
      {"material 1 k 1\nmaterial 1 k 2\n", "twice (first on line 12)"},
  };
  for (size_t i = 0; i < sizeof twice / sizeof twice[0]; i++) {
    aq_diag d;
    aq_status s;
    aq_model *m = parse_with(twice[i][0], &s, &d);
    AQ_CHECK_MSG(s != AQ_OK && !m && d.line == 13 && strstr(d.msg, twice[i][1]),
                 "twice %zu: line %d: %s", i, d.line, d.msg);
    aq_model_destroy(m);
  }
}

/* The width step regenerates the model text: the new statements come
 * back with their original lines. */
static void test_survive_width(void) {
  char *text = aq_test_read_file(AQ_EXAMPLES_DIR "/three_reaches_width.aqm");
  AQ_CHECK(text);
  if (!text) return;
  const char *extra = "boundary east head 5 2 3\nmaterial 10 k 1e-4 k33 1e-5\noption units centimeters\n";
  size_t n = strlen(text) + strlen(extra) + 1;
  char *t = malloc(n);
  snprintf(t, n, "%s%s", text, extra);
  int32_t nlines = 0;
  for (const char *c = text; *c; c++) nlines += *c == '\n';
  aq_diag d;
  aq_model *src = NULL, *w = NULL;
  aq_river_map mp;
  memset(&mp, 0, sizeof mp);
  aq_status s = aq_model_parse(t, "w.aqm", &src, &d);
  AQ_CHECK_MSG(s == AQ_OK, "%s:%d: %s", d.file, d.line, d.msg);
  if (!s) s = aq_river_apply_width(src, &w, &mp, &d);
  AQ_CHECK_MSG(s == AQ_OK && w, "%s:%d: %s", d.file, d.line, d.msg);
  if (w) {
    AQ_CHECK(w->nboundaries == 1 && w->boundary_head[0] == 5 && w->boundary_line[0] == nlines + 1);
    AQ_CHECK(w->point_id[w->boundary_pts[0]] == 2 && w->point_id[w->boundary_pts[1]] == 3);
    AQ_CHECK(w->nmatprops == 1 && w->matprop_k[0] == 1e-4 && w->matprop_k33[0] == 1e-5);
    AQ_CHECK(w->matprop_line[0] == nlines + 2);
    AQ_CHECK(w->units && strcmp(w->units, "centimetres") == 0);
  }
  aq_river_map_free(&mp);
  aq_model_destroy(w);
  aq_model_destroy(src);
  free(t);
  free(text);
}

int main(void) {
  test_accepts();
  test_refuses();
  test_survive_width();
  return aq_test_result("test_mf6_model");
}
