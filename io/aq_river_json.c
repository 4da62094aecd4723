/* aq_river_json.c -- rivers.json, the 1D river network and its mapping to
 * the 2D overland mesh (see aq_river.h for the meaning of the fields):
 *
 *   {"river_nodes": "shared" | "split",
 *    "reaches": [{"name": "...", "width": W,
 *                 "nodes": [{"x": X, "y": Y, "junction": true|false,
 *                            "overland": [{"node": N, "domain": "NAME"}, ...],
 *                            "mesh3d_node": T}, ...],
 *                 "elements": [[i, j], ...]}, ...]}
 *
 * "node" is the 0-based node id in mesh2d.vtu (and the 2D footprint of the
 * 3D mesh); "mesh3d_node" (only with a 3D mesh) the node of mesh3d.vtu's
 * top surface at the river node: one per 2D position, since the aquifer
 * is continuous under a split river; "elements" index that reach's own
 * "nodes" list.  The file is
 * written whole or not at all (aq_atomic.h).
 */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "aq_river_json.h"

#include "aq_atomic.h"
#include "aq_json.h"

static void write_net(FILE *f, const aq_river_net *n, int with_3d, const int32_t *origin) {
  fprintf(f, "{\n  \"river_nodes\": \"%s\",\n  \"reaches\": [", n->split ? "split" : "shared");
  for (int32_t r = 0; r < n->nreaches; r++) {
    fprintf(f, "%s\n    {\"name\": ", r ? "," : "");
    aq_json_put_string(f, n->name[r]);
    fprintf(f, ", \"width\": %.17g,\n     \"nodes\": [", n->width[r]);
    for (int32_t i = n->node_start[r]; i < n->node_start[r + 1]; i++) {
      fprintf(f, "%s\n      {\"x\": %.17g, \"y\": %.17g, \"junction\": %s, \"overland\": [",
              i > n->node_start[r] ? "," : "", n->xy[2 * i], n->xy[2 * i + 1],
              n->junction[i] ? "true" : "false");
      for (int32_t t = n->ov_start[i]; t < n->ov_start[i + 1]; t++) {
        fprintf(f, "%s{\"node\": %d, \"domain\": ", t > n->ov_start[i] ? ", " : "", (int)n->ov_node[t]);
        int32_t dm = n->ov_domain[t];
        aq_json_put_string(f, dm >= 0 && dm < n->ndomains ? n->domain_name[dm] : "");
        fputc('}', f);
      }
      fputc(']', f);
      if (with_3d && n->ov_start[i] < n->ov_start[i + 1]) {
        int32_t v = n->ov_node[n->ov_start[i]];
        fprintf(f, ", \"mesh3d_node\": %d", (int)(origin ? origin[v] : v));
      }
      fputc('}', f);
    }
    fputs("],\n     \"elements\": [", f);
    for (int32_t e = n->elem_start[r]; e < n->elem_start[r + 1]; e++)
      fprintf(f, "%s[%d, %d]", e > n->elem_start[r] ? ", " : "", (int)n->elem[2 * e],
              (int)n->elem[2 * e + 1]);
    fputs("]}", f);
  }
  fputs("\n  ]\n}\n", f);
}

aq_status aq_river_write_json(const char *path, const aq_river_net *net, int with_3d,
                              const int32_t *origin, aq_diag *d) {
  if (!path || !net) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "aq_river_write_json: bad argument");
  aq_atomic a;
  aq_status s = aq_atomic_open(&a, path, d);
  if (s != AQ_OK) return s;
  write_net(a.f, net, with_3d, origin);
  return aq_atomic_commit(&a, d);
}
