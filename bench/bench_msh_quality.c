/* bench_msh_quality.c -- quality figures of a gmsh mesh file (MSH 2 ASCII),
 * computed the same way as aqmesh computes its own, so bench/run.sh can
 * print both side by side.
 *
 *   bench_msh_quality FILE.msh
 * prints one line: triangles quads nodes sj_min sj_mean sj_ge_0_5 irregular_share
 * Only 2D elements are read (type 2 triangle, 3 quad); lines and points
 * are skipped.  Orientation is normalised (gmsh may write clockwise). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_quad.h"

typedef struct { int32_t a, b; } edge_t;

static int cmp_edge(const void *x, const void *y) {
  const edge_t *p = x, *q = y;
  if (p->a != q->a) return p->a < q->a ? -1 : 1;
  return (p->b > q->b) - (p->b < q->b);
}

int main(int argc, char **argv) {
  if (argc != 2) { fprintf(stderr, "usage: bench_msh_quality FILE.msh\n"); return 2; }
  FILE *f = fopen(argv[1], "r");
  if (!f) { perror(argv[1]); return 1; }
  char line[4096];
  int64_t nn = 0, maxid = 0;
  double *xy = NULL;
  int32_t *elem = NULL; /* 4 per element, -1 for triangles */
  int64_t ne = 0, cap = 0;
  while (fgets(line, sizeof line, f)) {
    if (!strncmp(line, "$Nodes", 6)) {
      if (!fgets(line, sizeof line, f)) break;
      nn = atoll(line);
      long pos = ftell(f);
      for (int64_t i = 0; i < nn; i++) {
        long long id; double x, y, z;
        if (fscanf(f, "%lld %lf %lf %lf", &id, &x, &y, &z) != 4) return 1;
        if (id > maxid) maxid = id;
      }
      xy = calloc((size_t)(maxid + 1) * 2, sizeof(double));
      fseek(f, pos, SEEK_SET);
      for (int64_t i = 0; i < nn; i++) {
        long long id; double x, y, z;
        if (fscanf(f, "%lld %lf %lf %lf", &id, &x, &y, &z) != 4) return 1;
        xy[2 * id] = x; xy[2 * id + 1] = y;
      }
    } else if (!strncmp(line, "$Elements", 9)) {
      if (!fgets(line, sizeof line, f)) break;
      int64_t n = atoll(line);
      for (int64_t i = 0; i < n; i++) {
        if (!fgets(line, sizeof line, f)) return 1;
        long long v[16]; int k = 0; char *p = line, *end;
        while (k < 16) { long long t = strtoll(p, &end, 10); if (end == p) break; v[k++] = t; p = end; }
        if (k < 3) continue;
        int type = (int)v[1], ntags = (int)v[2], nv = type == 2 ? 3 : type == 3 ? 4 : 0;
        if (!nv || k < 3 + ntags + nv) continue;
        if (ne == cap) { cap = cap ? 2 * cap : 1024; elem = realloc(elem, (size_t)cap * 4 * sizeof(int32_t)); }
        for (int j = 0; j < 4; j++) elem[4 * ne + j] = j < nv ? (int32_t)v[3 + ntags + j] : -1;
        ne++;
      }
    }
  }
  fclose(f);
  if (!xy || !elem) { fprintf(stderr, "no 2D mesh in %s\n", argv[1]); return 1; }
  int64_t ntri = 0, nquad = 0, nge = 0;
  double smin = 1e300, ssum = 0;
  int32_t *val = calloc((size_t)maxid + 1, sizeof(int32_t));
  char *used = calloc((size_t)maxid + 1, 1), *bnd = calloc((size_t)maxid + 1, 1);
  edge_t *edges = malloc((size_t)ne * 4 * sizeof(edge_t));
  int64_t nedge = 0;
  for (int64_t e = 0; e < ne; e++) {
    int32_t *c = elem + 4 * e;
    int nv = c[3] < 0 ? 3 : 4;
    for (int j = 0; j < nv; j++) {
      val[c[j]]++; used[c[j]] = 1;
      int32_t a = c[j], b = c[(j + 1) % nv];
      edges[nedge].a = a < b ? a : b; edges[nedge].b = a < b ? b : a; nedge++;
    }
    if (nv == 3) { ntri++; continue; }
    nquad++;
    const double *p[4];
    for (int j = 0; j < 4; j++) p[j] = xy + 2 * c[j];
    double area = 0;
    for (int j = 0; j < 4; j++) area += p[j][0] * p[(j + 1) % 4][1] - p[(j + 1) % 4][0] * p[j][1];
    double sj = area > 0 ? aq_quad_scaled_jacobian(p[0], p[1], p[2], p[3])
                         : aq_quad_scaled_jacobian(p[0], p[3], p[2], p[1]);
    if (sj < smin) smin = sj;
    ssum += sj;
    if (sj >= 0.5) nge++;
  }
  qsort(edges, (size_t)nedge, sizeof *edges, cmp_edge);
  for (int64_t i = 0; i < nedge;) {
    int64_t j = i;
    while (j < nedge && edges[j].a == edges[i].a && edges[j].b == edges[i].b) j++;
    if (j - i == 1) { bnd[edges[i].a] = 1; bnd[edges[i].b] = 1; }
    i = j;
  }
  int64_t nodes = 0, interior = 0, irregular = 0;
  for (int64_t i = 0; i <= maxid; i++) {
    if (!used[i]) continue;
    nodes++;
    if (bnd[i]) continue;
    interior++;
    if (val[i] != 4) irregular++;
  }
  printf("%lld %lld %lld %.4f %.4f %.4f %.4f\n", (long long)ntri, (long long)nquad,
         (long long)nodes, nquad ? smin : 0.0, nquad ? ssum / (double)nquad : 0.0,
         nquad ? (double)nge / (double)nquad : 0.0,
         interior ? (double)irregular / (double)interior : 0.0);
  free(xy); free(elem); free(val); free(used); free(bnd); free(edges);
  return 0;
}
