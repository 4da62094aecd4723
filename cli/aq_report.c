/* aq_report.c -- DIR/report.json: what was built, per domain and loop. */
#include <stdio.h>
#include <stdlib.h>

#include "aq_atomic.h"
#include "aq_json.h"
#include "aq_report.h"
#include "aq_vtk.h"

static void write_domain(aq_json *j, const aq_results *r, int32_t dom) {
  const aq_model *m = r->p2d.model;
  const aq_boundary *b = r->p2d.bnd;
  aq_json_begin_object(j);
  aq_json_kv_string(j, "name", m->domain_name[dom]);
  aq_json_kv_int(j, "material", m->domain_material[dom]);
  aq_json_kv_int(j, "boundary_edges", aq_boundary_domain_edges(b, dom));
  aq_json_key(j, "loops");
  aq_json_begin_array(j);
  for (int32_t l = b->domain_loop_start[dom]; l < b->domain_loop_start[dom + 1]; l++) {
    aq_json_begin_object(j);
    aq_json_kv_int(j, "edges", b->loop_start[l + 1] - b->loop_start[l]);
    aq_json_kv_string(j, "kind", aq_loop_kind_name((aq_loop_kind)b->loop_kind[l]));
    aq_json_kv_int(j, "points_inserted_for_parity", b->loop_parity_points[l]);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  if (r->p2d.tris_per_domain) {
    aq_json_kv_int(j, "triangles", r->p2d.tris_per_domain[dom]);
    aq_json_kv_int(j, "nodes", r->p2d.tri_nodes_per_domain[dom]);
  }
  if (r->p2d.coverage.model_area) {
    aq_json_key(j, "area");
    aq_json_begin_object(j);
    aq_json_kv_double(j, "model", r->p2d.coverage.model_area[dom]);
    aq_json_kv_double(j, "mesh", r->p2d.coverage.mesh_area[dom]);
    aq_json_kv_double(j, "chord_error", r->p2d.coverage.chord_area[dom]);
    aq_json_kv_double(j, "rel_error", r->p2d.coverage.rel_error[dom]);
    aq_json_end_object(j);
  }
  if (r->p2d.qstats) {
    const aq_quad_stats *q = &r->p2d.qstats[dom];
    aq_json_kv_int(j, "residual_after_combination", q->residual_after_combination);
    aq_json_kv_int(j, "moves", q->moves);
    aq_json_kv_int(j, "template_points", q->template_points);
    aq_json_kv_int(j, "quads", q->quads);
    aq_json_kv_int(j, "triangles_left", q->triangles_left);
    aq_json_kv_double(j, "sj_min", q->sj_min);
    aq_json_kv_double(j, "sj_mean", q->sj_mean);
    aq_json_kv_double(j, "sj_ge_0_5", q->sj_ge_0_5);
    aq_json_kv_double(j, "irregular_share", q->irregular_share);
    aq_json_kv_double(j, "max_angle_deg", q->max_angle_deg);
    /* what the quad stage's safety net did (aq_quad_stats.safety_net):
     * 2 means the mesh is the midpoint split of the triangles */
    aq_json_kv_int(j, "safety_net", q->safety_net);
  }
  aq_json_end_object(j);
}

static void write_boundary(aq_json *j, const aq_results *r) {
  const aq_boundary *b = r->p2d.bnd;
  aq_json_key(j, "boundary");
  aq_json_begin_object(j);
  aq_spacing_stats st = aq_boundary_spacing_stats(b);
  aq_json_kv_int(j, "nodes", b->nnodes);
  aq_json_kv_int(j, "edges", b->nedges);
  aq_json_kv_int(j, "characteristic_points", b->nchar);
  aq_json_key(j, "spacing_ratio");
  aq_json_begin_object(j);
  aq_json_kv_double(j, "mean", st.mean);
  aq_json_kv_double(j, "min", st.min);
  aq_json_kv_double(j, "max", st.max);
  aq_json_kv_int(j, "edges", st.nedges);
  aq_json_end_object(j);
  aq_json_end_object(j);
}

static void write_mesh2d(aq_json *j, const aq_results *r) {
  aq_json_key(j, "mesh2d");
  aq_json_begin_object(j);
  aq_json_kv_int(j, "nodes", r->p2d.mesh->nnodes);
  aq_json_kv_int(j, "triangle_mesh_nodes", r->p2d.tri_nodes_total);
  aq_json_kv_int(j, "triangles", aq_mesh2d_count_tris(r->p2d.mesh, -1));
  aq_json_kv_int(j, "quads", aq_mesh2d_count_quads(r->p2d.mesh, -1));
  aq_json_end_object(j);
}

static void write_coverage(aq_json *j, const aq_results *r) {
  const aq_coverage *c = &r->p2d.coverage;
  aq_json_key(j, "coverage");
  aq_json_begin_object(j);
  aq_json_kv_string(j, "checked_against",
                    r->p2d.coverage_of_source ? "model file" : "model with river banks");
  aq_json_kv_int(j, "boundary_edges_on_model_loops", c->nbound_edges);
  aq_json_kv_double(j, "area_model", c->union_model);
  aq_json_kv_double(j, "area_mesh", c->union_mesh);
  aq_json_kv_double(j, "max_rel_error", c->max_rel_error);
  aq_json_end_object(j);
}

/* The volume oracle's figures (aq_layer_volume.h), per layer. */
static void write_volume_oracle(aq_json *j, const aq_layer_volume *v, const aq_model *md) {
  aq_json_key(j, "volume_oracle");
  aq_json_begin_object(j);
  aq_json_kv_double(j, "expected", v->total_expected);
  aq_json_kv_double(j, "mesh", v->total_mesh);
  aq_json_kv_double(j, "rel_error", v->total_rel_error);
  aq_json_kv_double(j, "max_rel_error", v->max_rel_error);
  aq_json_key(j, "layers");
  aq_json_begin_array(j);
  for (int32_t l = 0; l < v->nlayers; l++) {
    aq_json_begin_object(j);
    aq_json_kv_string(j, "name", md->layer_name[l]);
    if (md->layer_material_domain[l]) aq_json_kv_string(j, "material", "domain");
    else aq_json_kv_int(j, "material", md->layer_material[l]);
    aq_json_kv_double(j, "expected", v->expected[l]);
    aq_json_kv_double(j, "mesh", v->mesh[l]);
    aq_json_kv_double(j, "rel_error", v->rel_error[l]);
    aq_json_kv_double(j, "bound_rel", v->expected[l] != 0 ? v->bound[l] / v->expected[l] : 0);
    aq_json_kv_int(j, "cells", v->mesh_cells[l]);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  aq_json_end_object(j);
}

void aq_layer_dropped_message(const aq_model *m, int32_t l, char *buf, size_t n) {
  snprintf(buf, n,
           "%s:%d: layer '%s' has no cell: it is thinner than min-thickness %g at every node "
           "and pinches out everywhere, so the 3D mesh has no layer '%s'",
           m->path ? m->path : "", (int)m->layer_line[l], m->layer_name[l], m->min_thickness,
           m->layer_name[l]);
}

/* "warnings": layers left without a cell (they pinch out at every node
 * under min-thickness; without it such a layer is refused). */
static void write_dropped_layers(aq_json *j, const aq_results *r) {
  const aq_layer_volume *v = &r->p3d.layers;
  const aq_model *m = r->p2d.model;
  aq_json_key(j, "warnings");
  aq_json_begin_array(j);
  for (int32_t l = 0; v->mesh_cells && l < v->nlayers; l++) {
    if (v->mesh_cells[l] != 0) continue;
    char msg[600];
    aq_layer_dropped_message(m, l, msg, sizeof msg);
    aq_json_string(j, msg);
  }
  aq_json_end_array(j);
}

static void write_mesh3d(aq_json *j, const aq_results *r) {
  const aq_mesh3d *m3 = r->p3d.mesh;
  aq_json_key(j, "mesh3d");
  aq_json_begin_object(j);
  aq_json_kv_int(j, "nodes", m3->nnodes);
  aq_json_kv_int(j, "cells", m3->ncells);
  aq_json_kv_int(j, "hexahedra", aq_mesh3d_count_type(m3, AQ_VTK_HEXAHEDRON));
  aq_json_kv_int(j, "wedges", aq_mesh3d_count_type(m3, AQ_VTK_WEDGE));
  aq_json_kv_int(j, "pyramids", aq_mesh3d_count_type(m3, AQ_VTK_PYRAMID));
  aq_json_kv_int(j, "tetrahedra", aq_mesh3d_count_type(m3, AQ_VTK_TETRA));
  aq_json_kv_int(j, "split_columns", m3->nsplit_columns);
  if (r->p3d.layers.expected) write_volume_oracle(j, &r->p3d.layers, r->p2d.model);
  write_dropped_layers(j, r);
  aq_json_end_object(j);
}

/* The TetGen comparison (--check-volume), per material. */
static void write_volume(aq_json *j, const aq_volume_check *v, double bound) {
  aq_json_key(j, "volume");
  aq_json_begin_object(j);
  aq_json_kv_double(j, "mesh", v->total_mesh);
  aq_json_kv_double(j, "tetgen", v->total_tetgen);
  aq_json_kv_double(j, "rel_error", v->total_rel_error);
  aq_json_kv_double(j, "bound", bound);
  aq_json_key(j, "materials");
  aq_json_begin_array(j);
  for (int32_t i = 0; i < v->nmaterials; i++) {
    aq_json_begin_object(j);
    aq_json_kv_int(j, "material", v->material[i]);
    aq_json_kv_double(j, "mesh", v->mesh_volume[i]);
    aq_json_kv_double(j, "tetgen", v->tetgen_volume[i]);
    aq_json_kv_double(j, "rel_error", v->rel_error[i]);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  aq_json_end_object(j);
}

static void write_seconds(aq_json *j, const aq_results *r) {
  aq_json_key(j, "seconds");
  aq_json_begin_object(j);
  aq_json_kv_double(j, "boundary", r->p2d.t_boundary);
  aq_json_kv_double(j, "triangles", r->p2d.t_tri);
  aq_json_kv_double(j, "quads", r->p2d.t_quad);
  aq_json_kv_double(j, "coverage_check", r->p2d.t_coverage);
  aq_json_kv_double(j, "layers_3d", r->p3d.t_3d);
  aq_json_kv_double(j, "layer_volume_check", r->p3d.t_layer_check);
  aq_json_kv_double(j, "boundary_sets", r->p3d.t_bsets);
  aq_json_kv_double(j, "volume_check", r->t_volume);
  aq_json_kv_double(j, "write", r->t_write);
  aq_json_end_object(j);
}

/* "materials": material id -> the domains and layers that give it. */
static void write_material_names(aq_json *j, const aq_model *m) {
  aq_json_key(j, "materials");
  aq_json_begin_object(j);
  for (int pass = 0; pass < 2; pass++) {
    int32_t n = pass ? m->nlayers : m->ndomains;
    for (int32_t i = 0; i < n; i++) {
      if (pass && m->layer_material_domain[i]) continue;
      int32_t id = pass ? m->layer_material[i] : m->domain_material[i];
      int seen = 0; /* listed already, under an earlier domain or layer */
      for (int32_t q = 0; q < 2 && !seen; q++)
        for (int32_t k = 0; k < (q ? m->nlayers : m->ndomains) && !seen; k++) {
          if (q > pass || (q == pass && k >= i)) break;
          if (q && m->layer_material_domain[k]) continue;
          seen = (q ? m->layer_material[k] : m->domain_material[k]) == id;
        }
      if (seen) continue;
      char key[16];
      snprintf(key, sizeof key, "%d", (int)id);
      aq_json_key(j, key);
      aq_json_begin_array(j);
      for (int32_t k = 0; k < m->ndomains; k++)
        if (m->domain_material[k] == id) {
          char nm[300];
          snprintf(nm, sizeof nm, "domain %s", m->domain_name[k]);
          aq_json_string(j, nm);
        }
      for (int32_t k = 0; k < m->nlayers; k++)
        if (!m->layer_material_domain[k] && m->layer_material[k] == id) {
          char nm[300];
          snprintf(nm, sizeof nm, "layer %s", m->layer_name[k]);
          aq_json_string(j, nm);
        }
      aq_json_end_array(j);
    }
  }
  aq_json_end_object(j);
}

/* "names": every id of the output files (MaterialIDs, DomainIDs,
 * LayerIDs, ReachIDs, WellIDs) with its name in the model file. */
static void write_names(aq_json *j, const aq_results *r) {
  const aq_model *m = r->p2d.model;
  aq_json_key(j, "names");
  aq_json_begin_object(j);
  write_material_names(j, m);
  aq_json_key(j, "domains");
  aq_json_begin_array(j);
  for (int32_t i = 0; i < m->ndomains; i++) aq_json_string(j, m->domain_name[i]);
  aq_json_end_array(j);
  aq_json_key(j, "layers");
  aq_json_begin_array(j);
  for (int32_t i = 0; i < m->nlayers; i++) aq_json_string(j, m->layer_name[i]);
  aq_json_end_array(j);
  aq_json_key(j, "reaches");
  aq_json_begin_array(j);
  const aq_river_net *n = r->rivers.net;
  for (int32_t i = 0; n && i < n->nreaches; i++) aq_json_string(j, n->name[i]);
  aq_json_end_array(j);
  aq_json_key(j, "wells");
  aq_json_begin_array(j);
  for (int32_t w = 0; w < m->nwells; w++) {
    aq_json_begin_object(j);
    aq_json_kv_int(j, "point", m->point_id[m->well_pt[w]]);
    aq_json_kv_double(j, "x", m->point_xy[2 * (size_t)m->well_pt[w]]);
    aq_json_kv_double(j, "y", m->point_xy[2 * (size_t)m->well_pt[w] + 1]);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  aq_json_end_object(j);
}

/* "boundary_sets": the boundary meshes written beside mesh3d.vtu. */
static void write_bsets(aq_json *j, const aq_results *r) {
  const aq_bsets *b = &r->p3d.bsets;
  aq_json_key(j, "boundary_sets");
  aq_json_begin_array(j);
  for (int32_t i = 0; i < b->nsets; i++) {
    const aq_bset *t = &b->set[i];
    char *name = aq_bset_file_name(t, r->p2d.model->domain_name);
    aq_json_begin_object(j);
    aq_json_kv_string(j, "file", name ? name : "");
    aq_json_kv_string(j, "kind", t->kind == AQ_BSET_TOP ? "top" : t->kind == AQ_BSET_BOTTOM ? "bottom" : "lateral");
    if (t->kind == AQ_BSET_LATERAL) aq_json_kv_string(j, "domain", r->p2d.model->domain_name[t->domain]);
    aq_json_kv_int(j, "faces", t->nfaces);
    aq_json_kv_int(j, "nodes", t->nnodes);
    aq_json_kv_double(j, "area", t->area);
    aq_json_end_object(j);
    free(name);
  }
  aq_json_end_array(j);
}

/* "mf6" (--mf6): the DISV dimensions, pass-through cells, fixed heads,
 * missing conductivities and the cells around each well. */
static void write_mf6(aq_json *j, const aq_results *r) {
  const aq_mf6 *g = &r->mf6;
  const aq_model *m = r->p2d.model;
  aq_json_key(j, "mf6");
  aq_json_begin_object(j);
  aq_json_kv_string(j, "folder", "mf6");
  aq_json_kv_int(j, "nlay", g->nlay);
  aq_json_kv_int(j, "ncpl", g->ncpl);
  aq_json_kv_int(j, "nvert", g->nvert);
  aq_json_kv_string(j, "length_units", aq_mf6_length_units(m));
  aq_json_kv_int(j, "idomain_pass_through", g->npass);
  aq_json_kv_int(j, "chd_cells", g->nchd);
  aq_json_kv_int(j, "cells_on_two_boundaries", g->nchd_shared);
  aq_json_key(j, "boundaries");
  aq_json_begin_array(j);
  for (int32_t b = 0; b < m->nboundaries; b++) {
    aq_json_begin_object(j);
    aq_json_kv_string(j, "name", m->boundary_name[b]);
    aq_json_kv_double(j, "head", m->boundary_head[b]);
    aq_json_kv_int(j, "cells2d", g->boundary_cells2d[b]);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  aq_json_key(j, "warnings");
  aq_json_begin_array(j);
  if (!g->nchd)
    aq_json_string(j, "no boundary statement (or no active cell on one): no fixed head, the "
                      "start heads are one level and nothing flows");
  for (int32_t i = 0; i < g->nmissing_k; i++) {
    char msg[128];
    snprintf(msg, sizeof msg, "material %d has no 'material %d k K' statement: K = K33 = 1.0",
             (int)g->missing_k[i], (int)g->missing_k[i]);
    aq_json_string(j, msg);
  }
  aq_json_end_array(j);
  aq_json_key(j, "wells");
  aq_json_begin_array(j);
  for (int32_t w = 0; w < g->nwells; w++) {
    aq_json_begin_object(j);
    aq_json_kv_int(j, "point", m->point_id[m->well_pt[w]]);
    aq_json_kv_int(j, "vertex", g->well_node[w] + 1);
    aq_json_key(j, "cells"); /* [layer, icell2d], 1-based: the WEL cellids */
    aq_json_begin_array(j);
    for (int32_t k = 0; k < g->nlay; k++)
      for (int32_t i = g->well_start[w]; i < g->well_start[w + 1]; i++) {
        if (g->idomain[k * g->ncpl + g->well_cells[i]] < 1) continue;
        aq_json_begin_array(j);
        aq_json_int(j, k + 1);
        aq_json_int(j, g->well_cells[i] + 1);
        aq_json_end_array(j);
      }
    aq_json_end_array(j);
    aq_json_end_object(j);
  }
  aq_json_end_array(j);
  aq_json_end_object(j);
}

aq_status aq_report_write(const aq_results *r, const char *path, aq_diag *d) {
  aq_atomic a;
  aq_status s = aq_atomic_open(&a, path, d);
  if (s) return s;
  aq_json j;
  aq_json_init(&j, a.f);
  aq_json_begin_object(&j);
  aq_json_kv_string(&j, "model", r->source->path);
  aq_json_kv_string(&j, "elements", r->p2d.qstats ? "quad" : "tri");
  aq_json_kv_string(&j, "frame", aq_frame_kind_name(r->p2d.frame.kind));
  write_boundary(&j, r);
  write_mesh2d(&j, r);
  aq_json_key(&j, "domains");
  aq_json_begin_array(&j);
  for (int32_t dom = 0; dom < r->p2d.model->ndomains; dom++) write_domain(&j, r, dom);
  aq_json_end_array(&j);
  if (r->p2d.coverage.model_area) write_coverage(&j, r);
  if (r->p3d.mesh) write_mesh3d(&j, r);
  if (r->volume) write_volume(&j, r->volume, r->volume_bound);
  write_names(&j, r);
  if (r->p3d.mesh) write_bsets(&j, r);
  if (r->mf6.nlay) write_mf6(&j, r);
  aq_json_kv_int(&j, "threads", r->threads);
  write_seconds(&j, r);
  /* the threads that made the 2D domains' triangles (at most one per
   * domain; 0: one mesh of the whole): after the timings, as what may
   * differ between runs of one model */
  aq_json_kv_int(&j, "triangle_threads", r->p2d.tri_threads);
  aq_json_end_object(&j);
  s = aq_json_status(&j, path, d);
  if (s) {
    aq_atomic_abort(&a);
    return s;
  }
  return aq_atomic_commit(&a, d);
}
