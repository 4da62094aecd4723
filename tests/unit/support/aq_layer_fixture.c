/* aq_layer_fixture.c -- hand-made layer stacks (aq_layer_fixture.h). */
#include "aq_layer_fixture.h"

#include <string.h>

void aq_lfx_init(aq_lfx *F) {
  memset(F, 0, sizeof *F);
  F->m.path = "hand.aqm";
  F->m.surface_name = F->sname;
  F->m.surface_kind = F->kind;
  F->m.surface_param = F->param;
  F->m.surface_path = F->spath;
  F->m.surface_line = F->sline;
  F->m.layer_name = F->lname;
  F->m.layer_top = F->top;
  F->m.layer_bottom = F->bot;
  F->m.layer_sublayers = F->nsub;
  F->m.layer_material = F->mat;
  F->m.layer_material_domain = F->matdom;
  F->m.ndomains = AQ_LFX_MAX;
  F->m.domain_material = F->dmat;
  F->m.layer_line = F->lline;
}

int aq_lfx_surface(aq_lfx *F, char *name, aq_surface_kind k, double a, double b, double c) {
  int s = F->m.nsurfaces++;
  F->sname[s] = name;
  F->kind[s] = k;
  F->param[3 * s] = a;
  F->param[3 * s + 1] = b;
  F->param[3 * s + 2] = c;
  F->sline[s] = 10 + s;
  return s;
}

void aq_lfx_layer(aq_lfx *F, char *name, int top, int bot, int nsub, int mat) {
  int l = F->m.nlayers++;
  F->lname[l] = name;
  F->top[l] = top;
  F->bot[l] = bot;
  F->nsub[l] = nsub;
  F->mat[l] = mat;
  F->lline[l] = 20 + l;
}
