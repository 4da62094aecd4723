/* consumer.c -- mesh a model through the installed library: read it, run
 * the 2D pipeline, print what came out.  Exit 0 when every domain is all
 * quads and whole (the pipeline's own checks), 1 otherwise. */
#include <stdio.h>

#include <aqmesh.h>

int main(int argc, char **argv) {
  if (argc < 2) {
    fprintf(stderr, "usage: consumer MODEL.aqm\n");
    return 2;
  }
  aq_model *md = NULL;
  aq_pipeline2d p = {0};
  aq_diag d;
  aq_diag_clear(&d);
  aq_status s = aq_model_read(argv[1], &md, &d);
  if (!s) s = aq_pipeline2d_run(md, NULL, &p, &d);
  if (s) {
    char msg[1600];
    aq_diag_format(&d, msg, sizeof msg);
    fprintf(stderr, "%s\n", msg);
  } else {
    printf("%s: %d domains, %d quads, %d triangles, coverage error %.1e\n", argv[1],
           (int)p.mesh->ndomains, (int)aq_mesh2d_count_quads(p.mesh, -1),
           (int)aq_mesh2d_count_tris(p.mesh, -1), p.coverage.max_rel_error);
  }
  aq_pipeline2d_free(&p);
  aq_model_destroy(md);
  return s ? 1 : 0;
}
