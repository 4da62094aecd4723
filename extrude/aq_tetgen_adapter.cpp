/* aq_tetgen_adapter.cpp -- the only file of aqmesh that talks to TetGen.
 *
 * The surface becomes a piecewise linear complex (one facet per triangle).
 * TetGen tetrahedralises it ("p": respect the PLC, "Y": add no Steiner
 * point on the surface, so the surface it fills is exactly ours, "z":
 * 0-based, "O0": no mesh optimisation, which a volume does not need, "Q":
 * quiet, "T": see below), and the volumes of the output tetrahedra are
 * summed here from TetGen's points.
 *
 * "T" is TetGen's tolerance of its coplanarity test (default 1e-8): four
 * points count as coplanar when their orientation determinant is below
 * T times the cube of their mean distance.  Thin layers fail that test
 * honestly: the top and bottom faces of a layer 1e-6 thick under elements
 * 100 m wide give 1e-8, and TetGen then takes two parallel facets for
 * intersecting ("the surface intersects itself"), or, coarser still,
 * merges them and returns a wrong volume.  TetGen's predicates are exact
 * (Shewchuk's), so a small T only keeps the test for points that are
 * coplanar in fact; but TetGen's facet recovery does not always finish
 * with a tiny T (it keeps adding interior points).  So each attempt runs
 * under a CPU-time limit, and the tolerances are tried from fine to
 * coarse: 1e-14, then 1e-12, then 1e-10 (the caller stretches flat
 * pieces in z first, aq_volume.c, which makes most surfaces easy).
 *
 * Only when every attempt fails, and the surface is small, a
 * second run looks for self-intersections ("d") to explain the failure:
 * that test is far slower than the meshing (8 s against 0.9 s for 19,200
 * triangles, and it grows faster than linearly).
 *
 * TetGen runs in a forked child process.  TetGen 1.5.0 (Debian's libtet)
 * reports a failure by freeing its memory and throwing an int, and then
 * frees the same memory again while the exception unwinds: the process
 * crashes before any catch.  In a child the crash costs nothing, TetGen's
 * own printing goes to /dev/null, and the parent gets a status.
 */
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <new>
#include <utility>
#include <vector>

#define TETLIBRARY
#include <tetgen.h>

extern "C" {
#include "aq_tetgen.h"
}

namespace {

/* Check indices and that every undirected edge is used by an even number
 * of triangles (a closed surface, counted mod 2). */
aq_status check_surface(int32_t npoints, int32_t ntris, const int32_t *tris, aq_diag *d) {
  std::vector<std::pair<int32_t, int32_t>> edges;
  edges.reserve((size_t)3 * ntris);
  for (int32_t t = 0; t < ntris; t++) {
    const int32_t *v = tris + 3 * t;
    for (int k = 0; k < 3; k++) {
      if (v[k] < 0 || v[k] >= npoints)
        return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "triangle %d has point %d out of range",
                           (int)t, (int)v[k]);
      int32_t a = v[k], b = v[(k + 1) % 3];
      if (a == b)
        return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "triangle %d repeats point %d", (int)t,
                           (int)a);
      edges.emplace_back(std::min(a, b), std::max(a, b));
    }
  }
  std::sort(edges.begin(), edges.end());
  for (size_t i = 0; i < edges.size();) {
    size_t j = i;
    while (j < edges.size() && edges[j] == edges[i]) j++;
    if ((j - i) % 2 != 0)
      return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0,
                         "surface is not closed: edge %d-%d is used by %d triangle(s)",
                         (int)edges[i].first, (int)edges[i].second, (int)(j - i));
    i = j;
  }
  return AQ_OK;
}

/* Volume of tetrahedron (a, b, c, d), always >= 0. */
double tet_volume(const double *a, const double *b, const double *c, const double *e) {
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; k++) u[k] = b[k] - a[k], v[k] = c[k] - a[k], w[k] = e[k] - a[k];
  double det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
               u[2] * (v[0] * w[1] - v[1] * w[0]);
  return std::fabs(det) / 6.0;
}

/* Why TetGen stopped, from the int it threw. */
const char *tetgen_reason(int code) {
  switch (code) {
    case 1: return "out of memory";
    case 2: return "internal error";
    case 3: return "the surface intersects itself";
    case 4: return "a very small input feature was found";
    case 5: return "two input facets are very close";
    case 10: return "invalid input";
    default: return "unknown error";
  }
}

/* What the child sends back through the pipe. */
struct child_result {
  int status;      /* aq_status                                   */
  int code;        /* int thrown by TetGen, 0 if none               */
  int nself;       /* faces reported by the self-intersection test */
  int64_t ntets;
  double volume;
};

/* Fill a tetgenio with the surface as a PLC; its destructor frees it. */
void fill_plc(tetgenio &in, int32_t npoints, const double *xyz, int32_t ntris,
              const int32_t *tris) {
  in.firstnumber = 0;
  in.numberofpoints = npoints;
  in.pointlist = new REAL[(size_t)3 * npoints];
  std::copy(xyz, xyz + (size_t)3 * npoints, in.pointlist);
  in.numberoffacets = ntris;
  in.facetlist = new tetgenio::facet[(size_t)ntris];
  for (int32_t t = 0; t < ntris; t++) tetgenio::init(&in.facetlist[t]);
  for (int32_t t = 0; t < ntris; t++) {
    tetgenio::facet &f = in.facetlist[t];
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.numberofpolygons = 1;
    f.polygonlist[0].vertexlist = new int[3];
    f.polygonlist[0].numberofvertices = 3;
    for (int k = 0; k < 3; k++) f.polygonlist[0].vertexlist[k] = tris[3 * t + k];
  }
}

/* Sum the volumes of TetGen's tetrahedra into r. */
void sum_volumes(const tetgenio &out, child_result &r) {
  int base = out.firstnumber;
  if (out.numberoftetrahedra <= 0 || !out.tetrahedronlist || out.numberofcorners < 4) {
    r.status = AQ_ERR_EXTERNAL;
    return;
  }
  /* Neumaier summation: the total stays accurate for millions of tets. */
  double sum = 0.0, comp = 0.0;
  for (int t = 0; t < out.numberoftetrahedra; t++) {
    const int *c = out.tetrahedronlist + (size_t)t * out.numberofcorners;
    const double *p[4];
    for (int k = 0; k < 4; k++) {
      int i = c[k] - base;
      if (i < 0 || i >= out.numberofpoints) {
        r.status = AQ_ERR_INTERNAL;
        return;
      }
      p[k] = out.pointlist + (size_t)3 * i;
    }
    double v = tet_volume(p[0], p[1], p[2], p[3]);
    double s = sum + v;
    comp += std::fabs(sum) >= v ? (sum - s) + v : (v - s) + sum;
    sum = s;
  }
  r.volume = sum + comp;
  r.ntets = out.numberoftetrahedra;
  r.status = AQ_OK;
}

/* Coplanarity tolerances, tried in this order (see the top). */
const char *const tolerances[] = {"1e-14", "1e-12", "1e-10"};
const int ntolerances = 3;

/* The child's work: detect self-intersections (detect = 1) or mesh with
 * tolerances[-detect] (detect <= 0). */
child_result child_run(int detect, int32_t npoints, const double *xyz, int32_t ntris,
                       const int32_t *tris) {
  child_result r;
  std::memset(&r, 0, sizeof r); /* padding too: the bytes go down a pipe */
  r.status = AQ_ERR_EXTERNAL;
  try {
    tetgenio in, out;
    fill_plc(in, npoints, xyz, ntris, tris);
    char sw_detect[] = "dzQ", sw_mesh[32];
    std::snprintf(sw_mesh, sizeof sw_mesh, "pYzQO0T%s", tolerances[detect > 0 ? 0 : -detect]);
    tetrahedralize(detect > 0 ? sw_detect : sw_mesh, &in, &out);
    if (detect) {
      r.nself = out.numberoftrifaces;
      r.status = AQ_OK;
    } else {
      sum_volumes(out, r);
    }
  } catch (const std::bad_alloc &) {
    r.status = AQ_ERR_NOMEM;
  } catch (int code) {
    r.code = code;
    r.status = code == 1 ? AQ_ERR_NOMEM : AQ_ERR_EXTERNAL;
  } catch (...) {
    r.status = AQ_ERR_EXTERNAL;
  }
  return r;
}

/* Fork, run child_run in the child, collect its result into *r.  Returns
 * 1 if the child sent a result, 0 if it died first (*wst: its wait status),
 * -1 if no child could be started. */
int run_child(int detect, int32_t npoints, const double *xyz, int32_t ntris,
              const int32_t *tris, child_result *r, int *wst) {
  int fds[2];
  *wst = 0;
  if (pipe(fds) != 0) return -1;
  pid_t pid = fork();
  if (pid < 0) {
    close(fds[0]);
    close(fds[1]);
    return -1;
  }
  if (pid == 0) { /* child: never returns */
    close(fds[0]);
    /* CPU seconds: about 20 times TetGen's usual pace (50 us a triangle)
     * and at least 10; past it SIGXCPU ends the attempt */
    struct rlimit rl;
    rl.rlim_cur = rl.rlim_max = (rlim_t)(10 + ntris / 1000);
    setrlimit(RLIMIT_CPU, &rl);
    int nul = open("/dev/null", O_WRONLY);
    if (nul >= 0) {
      dup2(nul, STDOUT_FILENO);
      dup2(nul, STDERR_FILENO);
    }
    child_result res = child_run(detect, npoints, xyz, ntris, tris);
    const char *p = reinterpret_cast<const char *>(&res);
    size_t left = sizeof res;
    while (left > 0) {
      ssize_t n = write(fds[1], p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      p += n;
      left -= (size_t)n;
    }
    _exit(0);
  }
  close(fds[1]);
  char *p = reinterpret_cast<char *>(r);
  size_t got = 0;
  while (got < sizeof *r) {
    ssize_t n = read(fds[0], p + got, sizeof *r - got);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    got += (size_t)n;
  }
  close(fds[0]);
  while (waitpid(pid, wst, 0) < 0 && errno == EINTR) {
  }
  return got == sizeof *r ? 1 : 0;
}

/* Surfaces up to this many triangles get the self-intersection test when
 * the meshing fails (a few seconds at most). */
const int32_t detect_max_tris = 20000;

/* Mesh in a child, finest tolerance first; when all fail, explain it as
 * well as we can. */
aq_status run_isolated(int32_t npoints, const double *xyz, int32_t ntris, const int32_t *tris,
                       double *volume, int64_t *ntets, aq_diag *d) {
  child_result r;
  int wst = 0, got = 0;
  for (int k = 0; k < ntolerances; k++) {
    got = run_child(-k, npoints, xyz, ntris, tris, &r, &wst);
    if (got < 0)
      return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0, "cannot start TetGen: %s",
                         std::strerror(errno));
    if (got == 1 && r.status == AQ_OK) {
      *volume = r.volume;
      if (ntets) *ntets = r.ntets;
      return AQ_OK;
    }
    if (got == 1 && r.status == AQ_ERR_NOMEM) break;
  }
  if (got == 1 && r.status == AQ_ERR_NOMEM)
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "TetGen ran out of memory");
  if (got == 1 && r.status == AQ_ERR_INTERNAL)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0, "TetGen returned a bad point index");

  child_result dr;
  int dwst;
  if (ntris <= detect_max_tris && run_child(1, npoints, xyz, ntris, tris, &dr, &dwst) == 1 &&
      dr.status == AQ_OK && dr.nself > 0)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0,
                       "the surface intersects itself (TetGen marks %d triangles)", dr.nself);
  if (got == 1 && r.code != 0)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0, "TetGen failed (code %d): %s", r.code,
                       tetgen_reason(r.code));
  if (got == 1)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0, "TetGen produced no tetrahedra");
  return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0,
                     "TetGen stopped abnormally (%s %d): the surface probably intersects "
                     "itself or has nearly touching facets",
                     WIFSIGNALED(wst) ? "signal" : "exit status",
                     WIFSIGNALED(wst) ? WTERMSIG(wst) : WEXITSTATUS(wst));
}

} /* namespace */

extern "C" aq_status aq_tetgen_volume(int32_t npoints, const double *xyz, int32_t ntris,
                                      const int32_t *tris, double *volume, int64_t *ntets,
                                      aq_diag *d) {
  if (volume) *volume = 0.0;
  if (ntets) *ntets = 0;
  if (npoints < 4 || ntris < 4 || !xyz || !tris || !volume)
    return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "a closed surface needs 4 points and 4 triangles");
  try {
    aq_status s = check_surface(npoints, ntris, tris, d);
    if (s != AQ_OK) return s;
    return run_isolated(npoints, xyz, ntris, tris, volume, ntets, d);
  } catch (const std::bad_alloc &) {
    return aq_diag_set(d, AQ_ERR_NOMEM, NULL, 0, "out of memory in the TetGen adapter");
  } catch (...) {
    return aq_diag_set(d, AQ_ERR_EXTERNAL, NULL, 0, "unexpected exception in the TetGen adapter");
  }
}
