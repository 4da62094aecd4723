/* aq_randmodel_dump -- write generated models (tests/unit/support/
 * aq_randmodel.h) as .aqm files, for CLI tests that need many models.
 *
 * usage: aq_randmodel_dump OUTDIR [NPOLAR [NOTHER [--graded]]]
 * writes OUTDIR/polar_<seed>.aqm for NPOLAR seeds from 1001 (default 2) and
 * OUTDIR/<family>_<seed>.aqm for NOTHER seeds from 2000 (default 2) of each
 * other family: grid 3x3, touching, holes, strip and, with --graded, graded
 * (half a million quads each: not for every test run).  Exit 0, or 1 if a
 * file cannot be written or a polar model cannot be made valid. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_randmodel.h"

static int put(const char *dir, const char *name, unsigned long seed, char *text) {
  char path[4096];
  snprintf(path, sizeof path, "%s/%s_%lu.aqm", dir, name, seed);
  FILE *f = text ? fopen(path, "w") : NULL;
  int ok = f && fputs(text, f) >= 0;
  if (f && fclose(f) != 0) ok = 0;
  if (!ok) fprintf(stderr, "aq_randmodel_dump: cannot write %s\n", path);
  free(text);
  return ok ? 0 : 1;
}

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: aq_randmodel_dump OUTDIR [NPOLAR [NOTHER [--graded|-] [SEED_OFFSET]]]\n");
    return 2;
  }
  int npolar = argc > 2 ? atoi(argv[2]) : 2, nother = argc > 3 ? atoi(argv[3]) : 2, bad = 0;
  int graded = argc > 4 && !strcmp(argv[4], "--graded");
  /* (an offset explores other seeds than the tests' own) */
  uint64_t off = argc > 5 ? (uint64_t)strtoull(argv[5], NULL, 10) : 0;
  for (int i = 0; i < npolar; i++) {
    uint64_t seed = 1001 + off + (uint64_t)i;
    aq_model *m = NULL;
    char *text = NULL;
    aq_diag d;
    if (aq_randmodel_polar_model(seed, &m, &text, NULL, &d) != AQ_OK) {
      fprintf(stderr, "aq_randmodel_dump: polar %lu: %s\n", (unsigned long)seed, d.msg);
      bad = 1;
      continue;
    }
    aq_model_destroy(m);
    bad |= put(argv[1], "polar", (unsigned long)seed, text);
  }
  for (int i = 0; i < nother; i++) {
    uint64_t seed = 2000 + off + (uint64_t)i;
    bad |= put(argv[1], "grid", (unsigned long)seed, aq_randmodel_grid(seed, 3, 3));
    bad |= put(argv[1], "touching", (unsigned long)seed, aq_randmodel_touching(seed));
    bad |= put(argv[1], "holes", (unsigned long)seed, aq_randmodel_holes(seed, 3));
    bad |= put(argv[1], "strip", (unsigned long)seed, aq_randmodel_strip(seed));
    if (graded) bad |= put(argv[1], "graded", (unsigned long)seed, aq_randmodel_graded(seed));
  }
  return bad;
}
