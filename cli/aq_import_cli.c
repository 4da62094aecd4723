/* aq_import_cli.c -- `aqmesh import ZONES -o MODEL.aqm [options]`
 * (aq_import_cli.h, io/aq_import.h). */
#include "aq_import_cli.h"

#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_import.h"

static void usage(FILE *f) {
  fprintf(f,
          "usage: aqmesh import ZONES -o MODEL.aqm [options]\n"
          "\n"
          "Reads zone polygons (any vector format GDAL reads: GeoPackage, Shapefile,\n"
          "GeoJSON, ...) and writes a model file: one domain per polygon part, shared\n"
          "borders as interface edges, borders simplified into curves.\n"
          "\n"
          "options:\n"
          "  -o, --output MODEL.aqm    the model file to write (required)\n"
          "  --layer NAME              layer of ZONES (default: the first)\n"
          "  --material-field F        integer material attribute (default: 1, 2, ... by feature)\n"
          "  --name-field F            domain name attribute (default: zone_FID)\n"
          "  --spacing S               default spacing (default: 1/50 of the zones' extent)\n"
          "  --spacing-field F         spacing attribute per zone (empty: --spacing)\n"
          "  --rivers LINES            river lines along zone borders -> river reaches\n"
          "  --river-layer NAME        its layer (default: the first)\n"
          "  --river-name-field F      river names (default: river_FID)\n"
          "  --width-field F           river width attribute (> 0: a river with a width)\n"
          "  --wells POINTS            well points -> well statements\n"
          "  --well-layer NAME         its layer\n"
          "  --well-spacing S          spacing at the wells (default: their zone's)\n"
          "  --boundaries LINES        fixed-head lines on the outer boundary -> boundary chains\n"
          "  --boundary-layer NAME     its layer\n"
          "  --head-field F            head attribute (default: head)\n"
          "  --boundary-name-field F   boundary names (default: bc_FID)\n"
          "  --snap TOL                snap tolerance (default: 1/1000 of the smallest spacing)\n"
          "  --simplify TOL            simplification tolerance (default: 1/10 of the local spacing)\n"
          "  --keep-vertices           keep every vertex (no simplification, straight edges)\n"
          "  --layers FILE             surface/layer lines to copy into the model\n"
          "  --crs CRS                 reproject everything to CRS (EPSG:n or WKT)\n"
          "  -q, --quiet               no messages but errors\n"
          "  -h, --help                this text\n");
}

static int bad(const char *fmt, const char *arg) {
  fprintf(stderr, "aqmesh import: ");
  fprintf(stderr, fmt, arg);
  fprintf(stderr, "\n(try 'aqmesh import --help')\n");
  return 2;
}

/* A positive number, or -1. */
static double number(const char *s) {
  char *end = NULL;
  double v = s ? strtod(s, &end) : -1;
  return s && end && *end == '\0' && v > 0 ? v : -1;
}

typedef struct sopt {
  const char *name;
  size_t off;
} sopt;

#define SO(n, f) {n, offsetof(aq_import_opts, f)}

static const sopt string_opts[] = {
    SO("--layer", layer), SO("--material-field", material_field), SO("--name-field", name_field),
    SO("--spacing-field", spacing_field), SO("--rivers", rivers), SO("--river-layer", river_layer),
    SO("--river-name-field", river_name_field), SO("--width-field", width_field),
    SO("--wells", wells), SO("--well-layer", well_layer), SO("--boundaries", boundaries),
    SO("--boundary-layer", boundary_layer), SO("--head-field", head_field),
    SO("--boundary-name-field", boundary_name_field), SO("--layers", layers_file),
    SO("--crs", crs), SO("-o", out), SO("--output", out)};

static const sopt number_opts[] = {SO("--spacing", spacing), SO("--well-spacing", well_spacing),
                                   SO("--snap", snap), SO("--simplify", simplify)};

/* Parse the options into o; 0, or the exit status of a bad line. */
static int parse(int argc, char **argv, aq_import_opts *o, int *quiet) {
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i], *next = i + 1 < argc ? argv[i + 1] : NULL;
    int done = 0;
    if (!strcmp(a, "-h") || !strcmp(a, "--help")) { usage(stdout); return -1; }
    if (!strcmp(a, "-q") || !strcmp(a, "--quiet")) { *quiet = 1; continue; }
    if (!strcmp(a, "--keep-vertices")) { o->keep_vertices = 1; continue; }
    for (size_t k = 0; k < sizeof string_opts / sizeof *string_opts && !done; k++)
      if (!strcmp(a, string_opts[k].name)) {
        if (!next) return bad("%s needs a value", a);
        *(const char **)((char *)o + string_opts[k].off) = next;
        done = 1;
      }
    for (size_t k = 0; k < sizeof number_opts / sizeof *number_opts && !done; k++)
      if (!strcmp(a, number_opts[k].name)) {
        if (number(next) <= 0) return bad("%s needs a number > 0", a);
        *(double *)((char *)o + number_opts[k].off) = number(next);
        done = 1;
      }
    if (done) { i++; continue; }
    if (a[0] == '-' && a[1]) return bad("unknown option '%s'", a);
    if (o->zones) return bad("only one zones source may be given ('%s')", a);
    o->zones = a;
  }
  if (!o->zones) return bad("%s", "no zones given");
  if (!o->out) return bad("%s", "no model file given (-o MODEL.aqm)");
  return 0;
}

int aq_import_main(int argc, char **argv) {
  aq_import_opts o;
  memset(&o, 0, sizeof o);
  int quiet = 0, rc = parse(argc, argv, &o, &quiet);
  if (rc) return rc < 0 ? 0 : rc;
  aq_import_result r;
  aq_diag d;
  aq_status s = aq_import_run(&o, &r, &d);
  for (int32_t i = 0; i < r.nlog && !quiet; i++) fprintf(stderr, "aqmesh import: %s\n", r.log[i]);
  if (s) {
    char buf[2048];
    if (d.status == AQ_OK) d.status = s;
    aq_diag_format(&d, buf, sizeof buf);
    fprintf(stderr, "%s\n", buf);
    aq_import_result_free(&r);
    return 1;
  }
  if (!quiet)
    fprintf(stderr,
            "aqmesh import: %d zone features (%d parts, %d vertices), %d rivers, %d wells, %d "
            "boundaries read\n"
            "aqmesh import: wrote %s: %d points, %d curves, %d domains, %d rivers, %d wells, %d "
            "boundaries (%d vertices kept where borders would cross, %d tightenings) in %.3f s\n",
            (int)r.zone_features, (int)r.zone_parts, (int)r.vertices_read, (int)r.river_features,
            (int)r.well_features, (int)r.boundary_features, o.out, (int)r.points_written,
            (int)r.curves, (int)r.domains, (int)r.rivers, (int)r.wells, (int)r.boundaries,
            (int)r.refined, (int)r.tightened, r.seconds);
  aq_import_result_free(&r);
  return 0;
}
