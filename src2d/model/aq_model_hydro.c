/* aq_model_hydro.c -- the statements a simulator needs beyond the mesh:
 * `boundary NAME head H ID1 ... IDn` (fixed heads on a chain of outline
 * edges), `material M k K [k33 K33]` (hydraulic conductivity) and
 * `option units`.  The parser (aq_model.c) hands their tokens here; the
 * validator (aq_model_validate.c) calls aq_model_check_hydro_() once the
 * loops are resolved.  Status policy as in aq_model.c.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_model.h"
#include "aq_model_priv.h"

/* Grow `arr` to n items (NOMEM on failure). */
#define GROW(arr, n)                                                          \
  do {                                                                        \
    void *np_ = realloc((arr), (size_t)(n) * sizeof *(arr));                  \
    if (!np_) return AQ_ERR_NOMEM;                                            \
    (arr) = np_;                                                              \
  } while (0)

static aq_status syntax(aq_diag *d, const char *file, int line, const char *usage) {
  return aq_diag_set(d, AQ_ERR_SYNTAX, file, line, "wrong number of arguments: expected '%s'", usage);
}

static aq_status bad_number(aq_diag *d, const char *file, int line, const char *what,
                            const aq_tok *t) {
  char buf[64];
  return aq_diag_set(d, AQ_ERR_SYNTAX, file, line, "%s must be a decimal number, got '%s'", what,
                     aq_tok_show(t, buf, sizeof buf));
}

/* Append one boundary slot (name NULL, no points) to m. */
static aq_status add_boundary(aq_model *m, int line) {
  int32_t n = m->nboundaries + 1;
  GROW(m->boundary_name, n);
  m->boundary_name[n - 1] = NULL;
  GROW(m->boundary_head, n);
  GROW(m->boundary_line, n);
  GROW(m->boundary_start, n + 1);
  if (n == 1) m->boundary_start[0] = 0;
  m->boundary_start[n] = m->boundary_start[n - 1];
  m->boundary_line[n - 1] = line;
  m->boundary_head[n - 1] = 0;
  m->nboundaries = n;
  return AQ_OK;
}

aq_status aq_model_st_boundary_(aq_model *m, const aq_tok *t, size_t n, const char *file,
                                int line, aq_diag *d) {
  const char *usage = "boundary NAME head H ID1 ID2 ...";
  char buf[64];
  if (n < 6) return syntax(d, file, line, usage);
  aq_status s = add_boundary(m, line);
  if (s) return s;
  int32_t b = m->nboundaries - 1;
  if (!aq_tok_name(&t[1]))
    return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                       "boundary name must be a name ([A-Za-z_][A-Za-z0-9_.-]*), got '%s'",
                       aq_tok_show(&t[1], buf, sizeof buf));
  if (!(m->boundary_name[b] = aq_tok_dup(&t[1]))) return AQ_ERR_NOMEM;
  if (!aq_tok_is(&t[2], "head"))
    return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                       "expected 'head' after the boundary name, got '%s'",
                       aq_tok_show(&t[2], buf, sizeof buf));
  if (!aq_tok_number(&t[3], &m->boundary_head[b])) return bad_number(d, file, line, "head H", &t[3]);
  int32_t end = m->boundary_start[b];
  GROW(m->boundary_pts, end + (int32_t)(n - 4));
  for (size_t k = 4; k < n; k++) {
    int32_t id;
    if (!aq_tok_int(&t[k], &id) || id < 1)
      return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                         "point id must be a positive integer, got '%s'",
                         aq_tok_show(&t[k], buf, sizeof buf));
    m->boundary_pts[end++] = id; /* a user id until aq_model_check_hydro_ */
  }
  m->boundary_start[b + 1] = end;
  return AQ_OK;
}

aq_status aq_model_st_material_(aq_model *m, const aq_tok *t, size_t n, const char *file,
                                int line, aq_diag *d) {
  const char *usage = "material M k K [k33 K33]";
  char buf[64];
  if (n != 4 && n != 6) return syntax(d, file, line, usage);
  int32_t id;
  if (!aq_tok_int(&t[1], &id))
    return aq_diag_set(d, AQ_ERR_SYNTAX, file, line, "material M must be an integer, got '%s'",
                       aq_tok_show(&t[1], buf, sizeof buf));
  for (int k = 2; k < (int)n; k += 2)
    if (!aq_tok_is(&t[k], k == 2 ? "k" : "k33"))
      return aq_diag_set(d, AQ_ERR_SYNTAX, file, line, "expected '%s' in material statement, got '%s'",
                         k == 2 ? "k" : "k33", aq_tok_show(&t[k], buf, sizeof buf));
  double k = 0, k33;
  if (!aq_tok_number(&t[3], &k)) return bad_number(d, file, line, "k", &t[3]);
  k33 = k;
  if (n == 6 && !aq_tok_number(&t[5], &k33)) return bad_number(d, file, line, "k33", &t[5]);
  if (!(k > 0) || !(k33 > 0))
    return aq_diag_set(d, AQ_ERR_MODEL, file, line,
                       "material %d: %s must be > 0 (got %g): a hydraulic conductivity is positive",
                       (int)id, k > 0 ? "k33" : "k", k > 0 ? k33 : k);
  int32_t old = aq_model_find_matprop(m, id);
  if (old >= 0)
    return aq_diag_set(d, AQ_ERR_MODEL, file, line,
                       "material %d is given a conductivity twice (first on line %d)", (int)id,
                       (int)m->matprop_line[old]);
  int32_t i = m->nmatprops;
  GROW(m->matprop_id, i + 1);
  GROW(m->matprop_k, i + 1);
  GROW(m->matprop_k33, i + 1);
  GROW(m->matprop_line, i + 1);
  m->matprop_id[i] = id;
  m->matprop_k[i] = k;
  m->matprop_k33[i] = k33;
  m->matprop_line[i] = line;
  m->nmatprops = i + 1;
  return AQ_OK;
}

aq_status aq_model_opt_units_(aq_model *m, const aq_tok *v, const char *file, int line,
                              aq_diag *d) {
  static const char *const names[][2] = {
      {"metres", "metres"}, {"meters", "metres"}, {"feet", "feet"},
      {"centimetres", "centimetres"}, {"centimeters", "centimetres"}};
  char buf[64];
  for (size_t i = 0; i < sizeof names / sizeof names[0]; i++)
    if (aq_tok_is(v, names[i][0])) {
      free(m->units);
      m->units = malloc(strlen(names[i][1]) + 1);
      if (!m->units) return AQ_ERR_NOMEM;
      strcpy(m->units, names[i][1]);
      return AQ_OK;
    }
  return aq_diag_set(d, AQ_ERR_SYNTAX, file, line,
                     "bad value '%s' for option 'units' (expected metres, feet or centimetres)",
                     aq_tok_show(v, buf, sizeof buf));
}

int32_t aq_model_find_matprop(const aq_model *m, int32_t id) {
  for (int32_t i = 0; m && i < m->nmatprops; i++)
    if (m->matprop_id[i] == id) return i;
  return -1;
}

void aq_model_free_hydro_(aq_model *m) {
  for (int32_t i = 0; m->boundary_name && i < m->nboundaries; i++) free(m->boundary_name[i]);
  free(m->boundary_name);
  free(m->boundary_head);
  free(m->boundary_start);
  free(m->boundary_pts);
  free(m->boundary_line);
  free(m->matprop_id);
  free(m->matprop_k);
  free(m->matprop_k33);
  free(m->matprop_line);
  free(m->units);
}

/* ======================================================================
 * Checks, once the loops' point references are resolved
 * ==================================================================== */

/* Boundary names are unique; user ids become point indices. */
static aq_status resolve_boundaries(aq_model *m, const char *file, aq_diag *d) {
  for (int32_t b = 0; b < m->nboundaries; b++)
    for (int32_t c = 0; c < b; c++)
      if (strcmp(m->boundary_name[b], m->boundary_name[c]) == 0)
        return aq_diag_set(d, AQ_ERR_MODEL, file, m->boundary_line[b],
                           "duplicate boundary name '%s' (first defined on line %d)",
                           m->boundary_name[b], (int)m->boundary_line[c]);
  aq_hmap ids;
  if (aq_hmap_init(&ids, (size_t)m->npoints)) return AQ_ERR_NOMEM;
  aq_status s = AQ_OK;
  for (int32_t i = 0; i < m->npoints && !s; i++)
    s = aq_hmap_put(&ids, (uint64_t)(uint32_t)m->point_id[i], i, NULL);
  for (int32_t b = 0; b < m->nboundaries && !s; b++)
    for (int32_t k = m->boundary_start[b]; k < m->boundary_start[b + 1] && !s; k++) {
      int32_t ix = aq_hmap_get(&ids, (uint64_t)(uint32_t)m->boundary_pts[k]);
      if (ix < 0)
        s = aq_diag_set(d, AQ_ERR_MODEL, file, m->boundary_line[b],
                        "unknown point id %d in boundary '%s'", (int)m->boundary_pts[k],
                        m->boundary_name[b]);
      else
        m->boundary_pts[k] = ix;
    }
  aq_hmap_free(&ids);
  return s;
}

/* Every consecutive pair is an outline edge (a loop edge of one domain
 * only), and no edge is in two chains (its cells would get two heads). */
static aq_status check_chains(const aq_model *m, const aq_edges *e, aq_hmap *used,
                              const char *file, aq_diag *d) {
  const int32_t *id = m->point_id;
  for (int32_t b = 0; b < m->nboundaries; b++)
    for (int32_t k = m->boundary_start[b]; k + 1 < m->boundary_start[b + 1]; k++) {
      int32_t p = m->boundary_pts[k], q = m->boundary_pts[k + 1], old;
      int32_t ed = p == q ? -1 : aq_hmap_get(&e->map, aq_edge_key(p, q));
      int32_t nd = ed < 0 ? 0 : e->use_start[ed + 1] - e->use_start[ed];
      if (nd != 1)
        return aq_diag_set(d, AQ_ERR_MODEL, file, m->boundary_line[b],
                           "edge %d-%d of boundary '%s' is not on the outer boundary (%s); a "
                           "boundary chain follows edges of one domain only",
                           (int)id[p], (int)id[q], m->boundary_name[b],
                           ed < 0 ? "it is no loop edge" : "it is an interface between two domains");
      if (aq_hmap_put(used, (uint64_t)ed, b, &old)) return AQ_ERR_NOMEM;
      if (old >= 0)
        return aq_diag_set(d, AQ_ERR_MODEL, file, m->boundary_line[b],
                           "edge %d-%d is in boundary '%s' and boundary '%s' (line %d); an edge "
                           "has one head",
                           (int)id[p], (int)id[q], m->boundary_name[b], m->boundary_name[old],
                           (int)m->boundary_line[old]);
    }
  return AQ_OK;
}

aq_status aq_model_check_hydro_(aq_model *m, const char *file, aq_diag *d) {
  if (m->nboundaries == 0) return AQ_OK;
  aq_status s = resolve_boundaries(m, file, d);
  if (s) return s;
  aq_edges e;
  aq_hmap used;
  if (aq_edges_build(m, &e)) return AQ_ERR_NOMEM;
  if (aq_hmap_init(&used, (size_t)m->boundary_start[m->nboundaries])) {
    aq_edges_free(&e);
    return AQ_ERR_NOMEM;
  }
  s = check_chains(m, &e, &used, file, d);
  aq_hmap_free(&used);
  aq_edges_free(&e);
  return s;
}
