/* test_river_sweep.c -- every valid model with width rivers meshes (issue
 * 20), label `sweep`.
 *
 * Perturbed copies of the width-river models (examples/three_reaches_width,
 * tests/data/good/river_interface, tests/data/models/river_width_corner)
 * and of examples/basin with a width on every reach: each point statement
 * is moved with probability 1/3 by a log-uniform distance of 0.01 to 50 m
 * (in a random direction), each river width is redrawn with probability
 * 1/2 uniformly in 10 to 120 m (always, for the basin's new widths), and
 * `option fill-rivers` is flipped half the time; both ranges are scaled
 * by the model's size factor (1 for the 4 km basins, 5 for the 25 km
 * basin, 0.05 for the 20 m river_interface).  Each text the reader accepts runs the library's
 * 2D pipeline and the rivers (aq_pipeline2d_run, aq_pipeline2d_rivers: the
 * river oracle against the model) in quad and in tri mode, as the program
 * does.  A model is
 *   refused  when the width stage refuses it (AQ_ERR_MODEL / AQ_ERR_GEOMETRY
 *            naming a line: banks too wide for an edge, crossing, ...);
 *   gave up  when the quad stage gives up (AQ_ERR_QUAD, "a defect of aqmesh
 *            on a valid model ... --elements tri meshes it meanwhile"):
 *            counted and printed, and tri mode must then mesh it (a
 *            case found goes to tests/data/known_defects/ until fixed,
 *            issue 20);
 *   failed   when any other error comes back in either mode (the oracle's
 *            AQ_ERR_INTERNAL above all).
 * The test fails on any failed model.  Near-straight turns are part of the
 * draw on purpose: the examples' reaches run straight through some points,
 * and moves under a metre make turns below AQ_RIVER_STRAIGHT_SIN there.
 *
 *   test_river_sweep [--count N] [--seed S] [--dump DIR] [--keep DIR] [--verbose 1]
 * N variants per model (default 100), seeds S.. (default 1); --dump writes
 * every failed text to DIR/sweep_<model>_<seed>.aqm, --keep every text the
 * reader accepts (to mesh them with the program and compare); --verbose 1
 * prints every refusal's message.
 */
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_pipeline2d.h"
#include "aq_test.h"
#include "aq_test_rng.h"

/* The moves and widths the brief of issue 20 asks for, in metres. */
#define SWEEP_MOVE_MIN 0.01
#define SWEEP_MOVE_MAX 50.0
#define SWEEP_WIDTH_MIN 10.0
#define SWEEP_WIDTH_MAX 120.0
#define SWEEP_P_MOVE (1.0 / 3.0)
#define SWEEP_P_WIDTH 0.5

/* scale: the ranges' factor; widen: 1 gives every river without a width
 * one (basin.aqm's six reaches on interfaces, two junctions, curved
 * outline edges at the mouths). */
typedef struct base { const char *dir, *file; double scale; int widen; } base;

static const base BASES[] = {
  {AQ_EXAMPLES_DIR, "three_reaches_width.aqm", 1.0, 0},
  {AQ_TEST_DATA "/good", "river_interface.aqm", 0.05, 0},
  {AQ_TEST_DATA "/models", "river_width_corner.aqm", 1.0, 0},
  {AQ_EXAMPLES_DIR, "basin.aqm", 5.0, 1},
};

typedef struct tally { int tried, reader_refused, refused, gave_up, failed, failed_mode[2]; } tally;

/* Append printf output to a growing buffer. */
typedef struct sbuf { char *s; size_t n, cap; } sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void sb_printf(sbuf *b, const char *fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  int k = vsnprintf(NULL, 0, fmt, ap);
  va_end(ap);
  if (k < 0) return;
  if (b->n + (size_t)k + 1 > b->cap) {
    size_t cap = 2 * (b->n + (size_t)k + 1);
    char *s = realloc(b->s, cap);
    if (!s) return;
    b->s = s;
    b->cap = cap;
  }
  va_start(ap, fmt);
  vsnprintf(b->s + b->n, b->cap - b->n, fmt, ap);
  va_end(ap);
  b->n += (size_t)k;
}

/* One line of the model text, perturbed (point positions, river widths,
 * fill-rivers flipped with probability 1/2: *fill_seen set). */
static void perturb_line(sbuf *out, const char *line, size_t len, rng *g, const base *b,
                         int *fill_seen) {
  double scale = b->scale;
  char buf[1024];
  if (len >= sizeof buf) len = sizeof buf - 1;
  memcpy(buf, line, len);
  buf[len] = '\0';
  char id[128];
  double x, y, w;
  int used = 0;
  if (sscanf(buf, "point %127s %lf %lf %n", id, &x, &y, &used) == 3 && used > 0) {
    if (runi(g, 0, 1) < SWEEP_P_MOVE) {
      double r = scale * SWEEP_MOVE_MIN * pow(SWEEP_MOVE_MAX / SWEEP_MOVE_MIN, runi(g, 0, 1));
      double a = runi(g, 0, 2 * 3.14159265358979323846);
      x += r * cos(a);
      y += r * sin(a);
    }
    sb_printf(out, "point %s %.17g %.17g %s\n", id, x, y, buf + used);
    return;
  }
  char name[128], word[16];
  if (sscanf(buf, "river %127s width %lf %n", name, &w, &used) == 2 && used > 0) {
    if (runi(g, 0, 1) < SWEEP_P_WIDTH) w = scale * runi(g, SWEEP_WIDTH_MIN, SWEEP_WIDTH_MAX);
    sb_printf(out, "river %s width %.17g %s\n", name, w, buf + used);
    return;
  }
  if (b->widen && sscanf(buf, "river %127s %n", name, &used) == 1 && used > 0) {
    w = scale * runi(g, SWEEP_WIDTH_MIN, SWEEP_WIDTH_MAX);
    sb_printf(out, "river %s width %.17g %s\n", name, w, buf + used);
    return;
  }
  if (sscanf(buf, "option fill-rivers %15s", word) == 1) {
    int yes = !strcmp(word, "yes");
    if (runi(g, 0, 1) < 0.5) yes = !yes;
    sb_printf(out, "option fill-rivers %s\n", yes ? "yes" : "no");
    *fill_seen = 1;
    return;
  }
  sb_printf(out, "%s\n", buf);
}

static char *perturb(const char *text, uint64_t seed, const base *b) {
  rng g = {seed * 0x2545F4914F6CDD1DULL + 7};
  sbuf out = {NULL, 0, 0};
  int fill_seen = 0;
  for (const char *p = text; *p;) {
    const char *e = strchr(p, '\n');
    size_t len = e ? (size_t)(e - p) : strlen(p);
    perturb_line(&out, p, len, &g, b, &fill_seen);
    p += len + (e ? 1 : 0);
  }
  if (!fill_seen && runi(&g, 0, 1) < 0.5) sb_printf(&out, "option fill-rivers yes\n");
  return out.s;
}

/* One mode: AQ_OK, or the status with the message in d. */
static aq_status mesh_once(const aq_model *md, int elements, aq_diag *d) {
  aq_pipeline2d p;
  memset(&p, 0, sizeof p);
  aq_pipeline2d_opts o = aq_pipeline2d_opts_default();
  o.elements = elements;
  aq_status s = aq_pipeline2d_run(md, &o, &p, d);
  aq_rivers r;
  memset(&r, 0, sizeof r);
  if (s == AQ_OK && md->nrivers > 0) s = aq_pipeline2d_rivers(md, &p, &r, d);
  aq_rivers_free(&r);
  aq_pipeline2d_free(&p);
  return s;
}

static void dump(const char *dir, const base *b, uint64_t seed, const char *text) {
  if (!dir) return;
  char path[4096];
  snprintf(path, sizeof path, "%s/sweep_%.*s_%llu.aqm", dir, (int)(strlen(b->file) - 4), b->file,
           (unsigned long long)seed);
  FILE *f = fopen(path, "w");
  if (f) { fputs(text, f); fclose(f); }
}

static int verbose = 0; /* --verbose: print every refusal */
static const char *keepdir = NULL; /* --keep: every accepted text */

static void sweep_one(const base *b, const char *text, uint64_t seed, const char *dumpdir,
                      tally *t) {
  char *v = perturb(text, seed, b);
  AQ_CHECK(v != NULL);
  if (!v) return;
  aq_model *md = NULL;
  aq_diag d;
  aq_diag_clear(&d);
  t->tried++;
  if (aq_model_parse(v, b->file, &md, &d) != AQ_OK) {
    t->reader_refused++;
    free(v);
    return;
  }
  dump(keepdir, b, seed, v);
  int refused = 0, failed = 0;
  for (int e = 0; e < 2 && !refused; e++) {
    aq_diag_clear(&d);
    aq_status s = mesh_once(md, e ? AQ_ELEM_TRI : AQ_ELEM_QUAD, &d);
    if (s == AQ_ERR_MODEL || s == AQ_ERR_GEOMETRY) {
      refused = 1;
      if (verbose) printf("  %s seed %llu refused: %s:%d: %s\n", b->file, (unsigned long long)seed,
                          d.file, d.line, d.msg);
    }
    else if (s == AQ_ERR_QUAD && e == 0) {
      /* the quad stage gave up (it says so: a known defect, the model is
       * valid, tri mode must mesh it) */
      t->gave_up++;
      printf("  %s seed %llu (quad): the quad stage gave up: %s\n", b->file,
             (unsigned long long)seed, d.msg);
      dump(dumpdir, b, seed, v);
    } else if (s != AQ_OK) {
      if (!failed) dump(dumpdir, b, seed, v);
      failed = 1;
      t->failed_mode[e]++;
      fprintf(stderr, "  %s seed %llu (%s): %s: %s:%d: %s\n", b->file, (unsigned long long)seed,
              e ? "tri" : "quad", aq_strerror(s), d.file, d.line, d.msg);
    }
  }
  t->refused += refused;
  t->failed += failed;
  aq_model_destroy(md);
  free(v);
}

int main(int argc, char **argv) {
  int count = 100;
  uint64_t seed0 = 1;
  const char *dumpdir = NULL;
  for (int i = 1; i + 1 < argc; i += 2) {
    if (!strcmp(argv[i], "--count")) count = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--seed")) seed0 = strtoull(argv[i + 1], NULL, 10);
    else if (!strcmp(argv[i], "--dump")) dumpdir = argv[i + 1];
    else if (!strcmp(argv[i], "--verbose")) verbose = atoi(argv[i + 1]);
    else if (!strcmp(argv[i], "--keep")) keepdir = argv[i + 1];
  }
  tally all = {0, 0, 0, 0, 0, {0, 0}};
  for (size_t k = 0; k < sizeof BASES / sizeof BASES[0]; k++) {
    const base *b = &BASES[k];
    char path[4096];
    snprintf(path, sizeof path, "%s/%s", b->dir, b->file);
    char *text = aq_test_read_file(path);
    AQ_CHECK_MSG(text != NULL, "cannot read %s", path);
    if (!text) continue;
    tally t = {0, 0, 0, 0, 0, {0, 0}};
    for (int i = 0; i < count; i++) sweep_one(b, text, seed0 + (uint64_t)i, dumpdir, &t);
    printf("%s: %d variants, %d refused by the reader, %d refused by the width stage, %d failed "
           "(%d in quad, %d in tri mode), quad stage gave up on %d (tri meshed them)\n", b->file,
           t.tried, t.reader_refused, t.refused, t.failed, t.failed_mode[0], t.failed_mode[1],
           t.gave_up);
    all.gave_up += t.gave_up;
    all.failed_mode[0] += t.failed_mode[0];
    all.failed_mode[1] += t.failed_mode[1];
    all.tried += t.tried;
    all.reader_refused += t.reader_refused;
    all.refused += t.refused;
    all.failed += t.failed;
    free(text);
  }
  printf("all: %d variants, %d refused by the reader, %d refused by the width stage, %d failed "
         "(%d in quad, %d in tri mode), quad stage gave up on %d\n", all.tried, all.reader_refused,
         all.refused, all.failed, all.failed_mode[0], all.failed_mode[1], all.gave_up);
  AQ_CHECK_MSG(all.failed == 0, "%d valid models failed to mesh", all.failed);
  AQ_CHECK_MSG(all.tried > all.reader_refused + all.refused,
               "no variant meshed: the sweep tests nothing");
  return aq_test_result("test_river_sweep");
}
