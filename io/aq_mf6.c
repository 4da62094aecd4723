/* aq_mf6.c -- the files of the MODFLOW 6 simulation (aq_mf6.h), every
 * keyword as in the input definitions (.dfn) of MODFLOW 6: sim-nam,
 * sim-tdis, sln-ims, gwf-nam, gwf-disv, gwf-npf, gwf-ic, gwf-oc, gwf-chd.
 * The folder is made whole in DIR/mf6.tmp-XXXXXX and renamed over DIR/mf6. */
#include <dirent.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "aq_mf6.h"
#include "aq_mf6_priv.h"

const char *aq_mf6_length_units(const aq_model *m) {
  if (m->units && strcmp(m->units, "feet") == 0) return "FEET";
  if (m->units && strcmp(m->units, "centimetres") == 0) return "CENTIMETERS";
  return "METERS";
}

/* One file of the folder: opened in the temporary folder, checked at close;
 * messages name it as it will be, DIR/mf6/NAME. */
typedef struct mf6_file {
  FILE *f;
  char path[4096];
  char shown[4096];
} mf6_file;

static aq_status file_open(mf6_file *o, const char *tmpdir, const char *name, aq_diag *d) {
  int k = snprintf(o->path, sizeof o->path, "%s/%s", tmpdir, name);
  if (k < 0 || (size_t)k >= sizeof o->path)
    return aq_diag_set(d, AQ_ERR_IO, tmpdir, 0, "output path too long");
  const char *tmp = strstr(o->path, "/mf6.tmp-");
  int n = tmp ? (int)(tmp - o->path) : 0;
  snprintf(o->shown, sizeof o->shown, tmp ? "%.*s/mf6/%s" : "%.*s%s", n, o->path, tmp ? name : o->path);
  o->f = fopen(o->path, "w");
  if (!o->f) return aq_diag_set(d, AQ_ERR_IO, o->shown, 0, "cannot create: %s", strerror(errno));
  return AQ_OK;
}

static aq_status file_close(mf6_file *o, aq_diag *d) {
  int bad = ferror(o->f), err = errno;
  if (fclose(o->f) != 0 && !bad) {
    bad = 1;
    err = errno;
  }
  o->f = NULL;
  return bad ? aq_diag_set(d, AQ_ERR_IO, o->shown, 0, "cannot write: %s", strerror(err ? err : EIO))
             : AQ_OK;
}

/* A readarray block: n values of v (layer-major), `per` to an INTERNAL record. */
static void put_array(FILE *f, const char *name, const double *v, int32_t n, int32_t per) {
  fprintf(f, "  %s%s\n", name, per < n ? " LAYERED" : "");
  for (int32_t i = 0; i < n; i++) {
    if (i % per == 0) fprintf(f, "    INTERNAL FACTOR 1.0\n");
    fprintf(f, "%s%.17g", i % 8 == 0 ? "      " : " ", v[i]);
    if (i % 8 == 7 || i % per == per - 1) fputc('\n', f);
  }
}

static void put_iarray(FILE *f, const char *name, const int32_t *v, int32_t n, int32_t per) {
  fprintf(f, "  %s LAYERED\n", name);
  for (int32_t i = 0; i < n; i++) {
    if (i % per == 0) fprintf(f, "    INTERNAL FACTOR 1\n");
    fprintf(f, "%s%d", i % 20 == 0 ? "      " : " ", (int)v[i]);
    if (i % 20 == 19 || i % per == per - 1) fputc('\n', f);
  }
}

static void write_disv(FILE *f, const aq_mf6 *g, const aq_model *m) {
  int32_t n = g->nlay * g->ncpl;
  fprintf(f, "# DISV of %s, written by aqmesh: one layer per sublayer, top down\n", m->path);
  fprintf(f, "BEGIN options\n  LENGTH_UNITS %s\nEND options\n\n", aq_mf6_length_units(m));
  fprintf(f, "BEGIN dimensions\n  NLAY %d\n  NCPL %d\n  NVERT %d\nEND dimensions\n\n", (int)g->nlay,
          (int)g->ncpl, (int)g->nvert);
  fprintf(f, "BEGIN griddata\n");
  put_array(f, "TOP", g->top, g->ncpl, g->ncpl);
  put_array(f, "BOTM", g->botm, n, g->ncpl);
  put_iarray(f, "IDOMAIN", g->idomain, n, g->ncpl);
  fprintf(f, "END griddata\n\nBEGIN vertices\n");
  for (int32_t i = 0; i < g->nvert; i++)
    fprintf(f, "  %d %.17g %.17g\n", (int)i + 1, g->vert_xy[2 * i], g->vert_xy[2 * i + 1]);
  fprintf(f, "END vertices\n\nBEGIN cell2d\n");
  for (int32_t c = 0; c < g->ncpl; c++) {
    int32_t a = g->cell_start[c], b = g->cell_start[c + 1];
    fprintf(f, "  %d %.17g %.17g %d", (int)c + 1, g->cell_xy[2 * c], g->cell_xy[2 * c + 1], (int)(b - a));
    for (int32_t j = a; j < b; j++) fprintf(f, " %d", (int)g->cell_vert[j] + 1);
    fputc('\n', f);
  }
  fprintf(f, "END cell2d\n");
}

static void write_npf(FILE *f, const aq_mf6 *g, const aq_mf6_opts *o) {
  int32_t n = g->nlay * g->ncpl;
  fprintf(f, "BEGIN options\n  SAVE_FLOWS\n%sEND options\n\n", o->xt3d ? "  XT3D\n" : "");
  fprintf(f, "BEGIN griddata\n  ICELLTYPE\n    CONSTANT 0\n");
  put_array(f, "K", g->k, n, g->ncpl);
  put_array(f, "K33", g->k33, n, g->ncpl);
  fprintf(f, "END griddata\n");
}

/* Start heads at the top of each column; without fixed heads one level
 * (the highest top) everywhere, so that nothing flows. */
static void write_ic(FILE *f, const aq_mf6 *g, aq_status *s) {
  int32_t n = g->nlay * g->ncpl;
  double *h = malloc(((size_t)n + 1) * sizeof *h), hmax = g->top[0];
  if (!h) {
    *s = AQ_ERR_NOMEM;
    return;
  }
  for (int32_t c = 0; c < g->ncpl; c++) hmax = g->top[c] > hmax ? g->top[c] : hmax;
  for (int32_t i = 0; i < n; i++) h[i] = g->nchd ? g->top[i % g->ncpl] : hmax;
  fprintf(f, "BEGIN griddata\n");
  put_array(f, "STRT", h, n, g->ncpl);
  fprintf(f, "END griddata\n");
  free(h);
}

static void write_chd(FILE *f, const aq_mf6 *g, const aq_model *m) {
  fprintf(f, "BEGIN options\n  BOUNDNAMES\n  SAVE_FLOWS\nEND options\n\n");
  fprintf(f, "BEGIN dimensions\n  MAXBOUND %d\nEND dimensions\n\nBEGIN period 1\n", (int)g->nchd);
  for (int32_t i = 0; i < g->nchd; i++) {
    int32_t c = g->chd_cell[i], b = g->chd_boundary[i];
    fprintf(f, "  %d %d %.17g %s\n", (int)(c / g->ncpl) + 1, (int)(c % g->ncpl) + 1, m->boundary_head[b],
            m->boundary_name[b]);
  }
  fprintf(f, "END period\n");
}

static void write_fixed(FILE *f, const char *name, const aq_mf6 *g) {
  if (!strcmp(name, "mfsim.nam"))
    fprintf(f, "BEGIN options\nEND options\n\nBEGIN timing\n  TDIS6 sim.tdis\nEND timing\n\n"
               "BEGIN models\n  GWF6 model.nam model\nEND models\n\nBEGIN exchanges\nEND exchanges\n\n"
               "BEGIN solutiongroup 1\n  IMS6 sim.ims model\nEND solutiongroup\n");
  else if (!strcmp(name, "sim.tdis")) /* one steady period (no STO package: steady state) */
    fprintf(f, "BEGIN options\n  TIME_UNITS days\nEND options\n\nBEGIN dimensions\n  NPER 1\n"
               "END dimensions\n\nBEGIN perioddata\n  1.0 1 1.0\nEND perioddata\n");
  else if (!strcmp(name, "sim.ims")) /* BICGSTAB: XT3D makes the matrix unsymmetric */
    fprintf(f, "BEGIN options\n  PRINT_OPTION summary\n  COMPLEXITY simple\nEND options\n\n"
               "BEGIN nonlinear\n  OUTER_DVCLOSE 1e-10\n  OUTER_MAXIMUM 50\nEND nonlinear\n\n"
               "BEGIN linear\n  INNER_MAXIMUM 1000\n  INNER_DVCLOSE 1e-11\n"
               "  INNER_RCLOSE 1e-9 L2NORM_RCLOSE\n  LINEAR_ACCELERATION bicgstab\n"
               "  PRECONDITIONER_LEVELS 2\nEND linear\n");
  else if (!strcmp(name, "model.nam"))
    fprintf(f, "BEGIN options\n  SAVE_FLOWS\nEND options\n\nBEGIN packages\n  DISV6 model.disv disv\n"
               "  NPF6 model.npf npf\n  IC6 model.ic ic\n%s  OC6 model.oc oc\nEND packages\n",
            g->nchd ? "  CHD6 model.chd chd\n" : "");
  else if (!strcmp(name, "model.oc"))
    fprintf(f, "BEGIN options\n  BUDGET FILEOUT model.cbc\n  HEAD FILEOUT model.hds\nEND options\n\n"
               "BEGIN period 1\n  SAVE HEAD ALL\n  SAVE BUDGET ALL\n  PRINT BUDGET ALL\nEND period\n");
}

static const char *const FILES[] = {"mfsim.nam", "sim.tdis", "sim.ims", "model.nam", "model.disv",
                                    "model.npf", "model.ic", "model.oc", "model.chd"};
enum { NFILES = sizeof FILES / sizeof FILES[0] };

static aq_status write_file(const char *tmp, int i, const aq_mf6 *g, const aq_model *m,
                            const aq_mf6_opts *o, aq_diag *d) {
  mf6_file mf;
  aq_status s = file_open(&mf, tmp, FILES[i], d), ws = AQ_OK;
  if (s) return s;
  if (!strcmp(FILES[i], "model.disv")) write_disv(mf.f, g, m);
  else if (!strcmp(FILES[i], "model.npf")) write_npf(mf.f, g, o);
  else if (!strcmp(FILES[i], "model.ic")) write_ic(mf.f, g, &ws);
  else if (!strcmp(FILES[i], "model.chd")) write_chd(mf.f, g, m);
  else write_fixed(mf.f, FILES[i], g);
  s = file_close(&mf, d);
  if (ws) return aq_diag_set(d, ws, mf.path, 0, "out of memory");
  return s;
}

/* Remove a flat folder and the files in it (best effort). */
static void remove_dir(const char *dir) {
  DIR *dh = opendir(dir);
  if (dh) {
    struct dirent *de;
    char p[4096];
    while ((de = readdir(dh)))
      if (strcmp(de->d_name, ".") && strcmp(de->d_name, "..")) {
        int k = snprintf(p, sizeof p, "%s/%s", dir, de->d_name);
        if (k > 0 && (size_t)k < sizeof p) unlink(p);
      }
    closedir(dh);
  }
  rmdir(dir);
}

/* Put the finished folder tmp at final: an old final folder is moved
 * aside first (a folder cannot be renamed over a non-empty one), then
 * removed. */
static aq_status install(const char *dir, const char *tmp, const char *final, aq_diag *d) {
  char old[4096];
  int k = snprintf(old, sizeof old, "%s/mf6.old-XXXXXX", dir);
  if (k < 0 || (size_t)k >= sizeof old) return aq_diag_set(d, AQ_ERR_IO, dir, 0, "output path too long");
  int had_old = access(final, F_OK) == 0;
  if (had_old && (!mkdtemp(old) || rename(final, old) != 0)) {
    aq_status s = aq_diag_set(d, AQ_ERR_IO, final, 0, "cannot replace the folder: %s", strerror(errno));
    rmdir(old);
    return s;
  }
  if (rename(tmp, final) != 0) {
    aq_status s = aq_diag_set(d, AQ_ERR_IO, final, 0, "cannot create the folder: %s", strerror(errno));
    if (had_old) rename(old, final);
    return s;
  }
  if (had_old) remove_dir(old);
  return AQ_OK;
}

aq_status aq_mf6_write(const char *dir, const aq_mf6 *g, const aq_model *m,
                       const aq_mf6_opts *opts, aq_diag *d) {
  aq_mf6_opts o = {1};
  if (opts) o = *opts;
  char tmp[4096], final[4096];
  int k1 = snprintf(tmp, sizeof tmp, "%s/mf6.tmp-XXXXXX", dir);
  int k2 = snprintf(final, sizeof final, "%s/mf6", dir);
  if (k1 < 0 || k2 < 0 || (size_t)k1 >= sizeof tmp || (size_t)k2 >= sizeof final)
    return aq_diag_set(d, AQ_ERR_IO, dir, 0, "output path too long");
  if (!mkdtemp(tmp)) return aq_diag_set(d, AQ_ERR_IO, tmp, 0, "cannot create: %s", strerror(errno));
  aq_status s = AQ_OK;
  chmod(tmp, 0755); /* mkdtemp makes it private; the folder is an ordinary output */
  for (int i = 0; i < NFILES && !s; i++)
    if (g->nchd || strcmp(FILES[i], "model.chd")) s = write_file(tmp, i, g, m, &o, d);
  if (!s) s = install(dir, tmp, final, d);
  if (s) remove_dir(tmp);
  return s;
}
