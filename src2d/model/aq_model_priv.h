/* aq_model_priv.h -- internals shared by the model parser (aq_model.c),
 * its semantic validator (aq_model_validate.c) and its geometric checks
 * (aq_model_geom.c).  Not part of the public API.
 *
 * The parser fills an aq_model whose point references are still USER ids
 * (loop_pts, curve_pts, river_pts, well_pt) and whose layer surfaces are
 * still names (in aq_model_build); aq_model_validate_() resolves them to
 * indices, checks everything and orients the loops.
 */
#ifndef AQ_MODEL_PRIV_H
#define AQ_MODEL_PRIV_H

#include <stddef.h>
#include <stdint.h>

#include "aq_model.h"

/* Parser state handed to the validator.  Owns the two name arrays. */
typedef struct aq_model_build {
  aq_model *m;              /* In/Out: the model being built (owned by the caller of validate) */
  const char *file;         /* In: name used in messages (not owned)  */
  char **layer_top_name;    /* [m->nlayers] owned strings             */
  char **layer_bottom_name; /* [m->nlayers] owned strings             */
  int aqmesh_line;          /* line of the `aqmesh 1` statement        */
} aq_model_build;

/* Resolve references, run every semantic and geometric check and orient
 * the loops.  AQ_OK, or an error status with d filled. */
aq_status aq_model_validate_(aq_model_build *b, aq_diag *d);

/* Refuse spacings too small to mesh: below AQ_SPACING_MIN_REL of the
 * model's size, or needing more than AQ_MAX_TRIANGLES (aq_model_size.c). */
aq_status aq_model_check_spacings_(const aq_model *m, const char *file, aq_diag *d);

/* Geometric checks on a model whose references are resolved and whose
 * topology is checked: crossings, T-junctions, orientation (loops are
 * reversed so that their domain lies on the left), holes inside their
 * outer loop, interface directions, areas, overlaps, wells (fills
 * well_domain).  AQ_OK, AQ_ERR_GEOMETRY or AQ_ERR_NOMEM with d filled. */
aq_status aq_model_geom_check_(aq_model *m, const char *file, aq_diag *d);
/* 1 if a loop point lies within r of a loop edge (its chord) that shares
 * no point with one of the edges at it, 0 if none, -1 out of memory;
 * through the same edge hierarchy as the checks. */
int aq_model_geom_near_(aq_model *m, double r);

/* --- boundary, material and units statements (aq_model_hydro.c) -------- */
struct aq_tok;
/* `boundary NAME head H ID1 ... IDn` (tokens t[0..n), t[0] the keyword):
 * appended to m with user ids.  AQ_ERR_SYNTAX or AQ_ERR_NOMEM. */
aq_status aq_model_st_boundary_(aq_model *m, const struct aq_tok *t, size_t n, const char *file,
                                int line, aq_diag *d);
/* `material M k K [k33 K33]`: appended to m.  AQ_ERR_SYNTAX, AQ_ERR_MODEL
 * (k or k33 <= 0, M given twice) or AQ_ERR_NOMEM. */
aq_status aq_model_st_material_(aq_model *m, const struct aq_tok *t, size_t n, const char *file,
                                int line, aq_diag *d);
/* The value of `option units` into m->units.  AQ_ERR_SYNTAX or AQ_ERR_NOMEM. */
aq_status aq_model_opt_units_(aq_model *m, const struct aq_tok *v, const char *file, int line,
                              aq_diag *d);
/* Resolve the boundary chains' user ids (the loops' must be resolved) and
 * check them: unique names, known points, every edge on the outline (one
 * domain only), no edge in two chains.  AQ_ERR_MODEL or AQ_ERR_NOMEM. */
aq_status aq_model_check_hydro_(aq_model *m, const char *file, aq_diag *d);
/* `crs EPSG:CODE` or `crs "WKT"` (aq_model_crs.c): m->crs, the text as
 * written without the outer quotes.  *seen: line of an earlier crs (0:
 * none), set on success.  AQ_ERR_SYNTAX, AQ_ERR_MODEL or AQ_ERR_NOMEM. */
aq_status aq_model_st_crs_(aq_model *m, const struct aq_tok *t, size_t n, const char *file,
                           int line, int *seen, aq_diag *d);
/* Free what the statements above allocated (the model itself is the caller's). */
void aq_model_free_hydro_(aq_model *m);

/* --- small open-addressing hash map from a 64-bit key to an int32 ------- */
typedef struct aq_hmap {
  uint64_t *keys; /* owned; slot empty when vals[i] < 0 */
  int32_t *vals;  /* owned                               */
  size_t cap;     /* power of two                        */
  size_t n;
} aq_hmap;

/* Make an empty map sized for about `expect` keys.  AQ_OK or AQ_ERR_NOMEM. */
aq_status aq_hmap_init(aq_hmap *h, size_t expect);
/* Free the map's arrays (the struct itself is the caller's). */
void aq_hmap_free(aq_hmap *h);
/* Value stored for key, or -1. */
int32_t aq_hmap_get(const aq_hmap *h, uint64_t key);
/* Store key -> val (val >= 0) unless key is present; *old receives the
 * present value or -1.  AQ_OK or AQ_ERR_NOMEM. */
aq_status aq_hmap_put(aq_hmap *h, uint64_t key, int32_t val, int32_t *old);

/* --- tokens (aq_model_lex.c) ------------------------------------------- */
typedef struct aq_tok {
  const char *s; /* not owned, not NUL-terminated */
  size_t n;
} aq_tok;

/* 1 if the token is exactly the word w. */
int aq_tok_is(const aq_tok *t, const char *w);
/* A NUL-terminated copy (caller frees), or NULL when out of memory. */
char *aq_tok_dup(const aq_tok *t);
/* Copy the token into buf[n] for messages (cut when long); return buf. */
const char *aq_tok_show(const aq_tok *t, char *buf, size_t n);
/* Strict decimal number: [+-]digits[.digits][e[+-]digits], finite; no hex,
 * nan or inf.  1 and *out set, or 0. */
int aq_tok_number(const aq_tok *t, double *out);
/* Decimal integer that fits an int32.  1 and *out set, or 0. */
int aq_tok_int(const aq_tok *t, int32_t *out);
/* 1 if the token is a name [A-Za-z_][A-Za-z0-9_.-]*. */
int aq_tok_name(const aq_tok *t);

/* Undirected edge key of point indices a, b. */
static inline uint64_t aq_edge_key(int32_t a, int32_t b) {
  uint32_t lo = (uint32_t)(a < b ? a : b), hi = (uint32_t)(a < b ? b : a);
  return ((uint64_t)hi << 32) | lo;
}

/* --- unique undirected edges of all loops, with their users ----------- */
typedef struct aq_edges {
  int32_t n;          /* number of unique edges                         */
  int32_t *a, *b;     /* [n] point indices, a < b                       */
  int32_t *use_start; /* [n+1] CSR into use_loop / use_fwd              */
  int32_t *use_loop;  /* loop using the edge                            */
  int8_t *use_fwd;    /* 1 if that loop runs a -> b                     */
  int32_t *loop_domain; /* [nloops] domain of each loop                 */
  aq_hmap map;        /* edge key -> edge index                         */
} aq_edges;

/* Build the edge table of m's loops (point references resolved, no loop
 * repeats a point).  AQ_OK or AQ_ERR_NOMEM; free with aq_edges_free. */
aq_status aq_edges_build(const aq_model *m, aq_edges *e);
/* Free an edge table (the struct itself is the caller's). */
void aq_edges_free(aq_edges *e);

/* --- curved loop edges as their arcs (aq_model_arcs.c) ----------------- */
typedef struct aq_arcs {
  int32_t n;         /* curved edges                                       */
  int32_t *edge_arc; /* [e.n] owned: arc of each edge of the table, or -1  */
  double *poly;      /* [8*n] owned: the span as a cubic in s on [0, 1]    */
  double *box;       /* [4*n] owned: box of the span's control points      */
} aq_arcs;

/* The arcs of every curve edge of e (m's references resolved).  AQ_OK or
 * AQ_ERR_NOMEM; free with aq_arcs_free_ (also after an error). */
aq_status aq_arcs_build_(const aq_model *m, const aq_edges *e, aq_arcs *a);
void aq_arcs_free_(aq_arcs *a);
/* For edge ed and the ray from p towards +x: 1 if the arc and the chord
 * cross it a different number of times modulo 2 (p lies between them),
 * 0 if not or if ed is straight, -1 if p lies on the arc. */
int aq_arcs_flip_(const aq_arcs *a, const aq_model *m, const aq_edges *e, int32_t ed, const double *p);

/* Exact orientation of loop l: +1 counter-clockwise, -1 clockwise, 0 if
 * degenerate (all points collinear or coincident). */
int aq_loop_orientation(const aq_model *m, int32_t l);

#endif /* AQ_MODEL_PRIV_H */
