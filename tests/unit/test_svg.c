/* test_svg.c -- aq_svg_write: a small two-domain mesh gives a readable SVG
 * with one path per domain; writing into a missing folder fails cleanly. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "aq_svg.h"
#include "aq_test.h"

static int count(const char *hay, const char *needle) {
  int n = 0;
  for (const char *p = strstr(hay, needle); p; p = strstr(p + 1, needle)) n++;
  return n;
}

/* Files in dir whose name starts with prefix. */
static int files_with_prefix(const char *dir, const char *prefix) {
  DIR *dd = opendir(dir);
  if (!dd) return -1;
  int n = 0;
  struct dirent *de;
  while ((de = readdir(dd)))
    if (strncmp(de->d_name, prefix, strlen(prefix)) == 0) n++;
  closedir(dd);
  return n;
}

int main(void) {
  /* two unit quads side by side (domains 0 and 1), UTM-like offsets, and
   * a triangle pair in domain 2 above them */
  const double xy[] = {500000, 6000000, 500001, 6000000, 500002, 6000000,
                       500002, 6000001, 500001, 6000001, 500000, 6000001,
                       500000.5, 6000002};
  const int32_t conn[] = {0, 1, 4, 5, 1, 2, 3, 4, 5, 4, 6, -1};
  const int32_t dom[] = {0, 1, 2};
  aq_mesh2d *m = aq_mesh2d_new(3, 7, 3);
  m->nnodes = 7;
  m->nbnodes = 7;
  memcpy(m->xy, xy, sizeof xy);
  m->nelems = 3;
  memcpy(m->conn, conn, sizeof conn);
  memcpy(m->elem_domain, dom, sizeof dom);

  /* a boundary with one interface (1->4) and some outer edges */
  aq_boundary b;
  memset(&b, 0, sizeof b);
  int32_t edge[] = {0, 1, 1, 2, 1, 4}, left[] = {0, 1, 0}, right[] = {-1, -1, 1};
  b.ndomains = 3;
  b.nnodes = 7;
  b.xy = m->xy;
  b.nedges = 3;
  b.edge = edge;
  b.edge_left = left;
  b.edge_right = right;

  char dir[] = "/tmp/aq_test_svg_XXXXXX";
  AQ_CHECK(mkdtemp(dir) != NULL);
  char path[256];
  snprintf(path, sizeof path, "%s/mesh.svg", dir);
  aq_diag d;
  AQ_CHECK(aq_svg_write(path, m, &b, &d) == AQ_OK);
  char *s = aq_test_read_file(path);
  AQ_CHECK(s != NULL);
  if (s) {
    AQ_CHECK(strstr(s, "<svg") != NULL);
    AQ_CHECK(strstr(s, "</svg>") != NULL);
    AQ_CHECK(count(s, "<path id=\"domain") == 3);
    AQ_CHECK(strstr(s, "id=\"domain0\"") && strstr(s, "id=\"domain1\"") &&
             strstr(s, "id=\"domain2\""));
    AQ_CHECK(count(s, "id=\"interfaces\"") == 1);
    AQ_CHECK(count(s, "id=\"outer\"") == 1);
    AQ_CHECK(strstr(s, "scale(1,-1)") != NULL);       /* +y up */
    AQ_CHECK(strstr(s, "d=\"m500000,6000000 ") != NULL); /* first point absolute */
    AQ_CHECK(strstr(s, "domain 1</tspan><tspan> 1 quads") != NULL);
    AQ_CHECK(strstr(s, "domain 2</tspan><tspan> 1 triangles") != NULL);
    AQ_CHECK(count(s, "class=\"legend-domain\"") == 3);
    AQ_CHECK(strstr(s, "viewBox=") != NULL && strstr(s, " width=\"1") == NULL); /* scales */
    AQ_CHECK(strstr(s, "CRS: unknown") != NULL && strstr(s, "id=\"scalebar\"") != NULL);
    /* every polygon is closed: 3 elements -> 3 'z' inside the paths */
    AQ_CHECK(count(s, "z\"/>") == 3);
    AQ_CHECK(strstr(s, "M500001,6000000 500001,6000001 ") != NULL); /* interface 1->4 */
    AQ_CHECK(count(s, "<") == count(s, ">")); /* balanced tags */
  }
  free(s);
  AQ_CHECK(files_with_prefix(dir, "mesh.svg.tmp") == 0);

  /* a CRS name is shown; above detail_max the domains are filled from
   * the boundary's loops and the elements are only in the inset */
  aq_svg_opts so = aq_svg_opts_default();
  so.crs = "ETRS89 / UTM zone 32N";
  so.title = "two & three.aqm";
  so.detail_max = 2;
  AQ_CHECK(aq_svg_write_map(path, m, &b, NULL, &so, &d) == AQ_OK);
  s = aq_test_read_file(path);
  AQ_CHECK(s && strstr(s, "CRS: ETRS89 / UTM zone 32N") && !strstr(s, "CRS: unknown"));
  AQ_CHECK(s && strstr(s, "<title>two &amp; three.aqm</title>"));  /* escaped */
  AQ_CHECK(s && count(s, "id=\"inset\"") == 1 && count(s, "id=\"inset-domain") >= 1);
  AQ_CHECK(s && strstr(s, "fill-rule=\"evenodd\""));
  free(s);

  /* without a boundary: no boundary paths */
  AQ_CHECK(aq_svg_write(path, m, NULL, &d) == AQ_OK);
  s = aq_test_read_file(path);
  AQ_CHECK(s && !strstr(s, "interfaces") && count(s, "<path id=\"domain") == 3);
  free(s);

  /* a missing folder: AQ_ERR_IO naming the path, nothing created */
  char bad[300];
  snprintf(bad, sizeof bad, "%s/no/such/dir/mesh.svg", dir);
  AQ_CHECK(aq_svg_write(bad, m, &b, &d) == AQ_ERR_IO);
  AQ_CHECK(strcmp(d.file, bad) == 0);
  AQ_CHECK(files_with_prefix(dir, "no") == 0);

  /* an invalid mesh is refused before any file is made */
  char path2[300];
  snprintf(path2, sizeof path2, "%s/bad.svg", dir);
  m->conn[0] = 99;
  AQ_CHECK(aq_svg_write(path2, m, NULL, &d) == AQ_ERR_ARG);
  AQ_CHECK(files_with_prefix(dir, "bad") == 0);
  m->conn[0] = 0;

  unlink(path);
  rmdir(dir);
  aq_mesh2d_destroy(m);
  return aq_test_result("test_svg");
}
