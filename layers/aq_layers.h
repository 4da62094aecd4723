/* aq_layers.h -- surfaces and the layer stack over a 2D mesh.
 *
 * A model's `surface` statements give elevations z(x, y) (constant, plane,
 * raster); its `layer` statements stack layers from the top down, each
 * split into `sublayers` equal sublayers.  aq_stack_build() evaluates the
 * surfaces at every 2D node and returns the elevation of every *level*:
 *
 *   level 0            the model's top surface (top of layer 0)
 *   level 1 .. n-2     sublayer boundaries, top down
 *   level nlevels-1    the model's bottom surface (bottom of the last layer)
 *
 * Sublayer s (0-based, global, top down) lies between levels s (its top)
 * and s+1 (its bottom).  z is stored level-major: z[k*nnodes + i] is the
 * elevation of level k at 2D node i, and z never increases with k.
 *
 * Crossing surfaces (a layer's bottom above its top at a node) are an
 * error (AQ_ERR_LAYERS) unless the model sets `option min-thickness T`.
 * With T set ("pinch-out"): the top and bottom surfaces of the model never
 * move; every intermediate layer surface is clipped to lie between them and
 * never above the surface over it; then, at every node where a layer is
 * thinner than T (or has zero thickness), the layer pinches out: its top
 * and bottom (and all its sublayer levels) get one common elevation.
 * A run of adjacent pinched layers gets the top surface's elevation if it
 * contains the model's top, the bottom surface's if it contains the model's
 * bottom, else the middle of the run's range.  Layers that do not pinch out
 * never become thinner.  If every layer at a node would pinch out while the
 * model's top lies above its bottom, the thickest layer there is kept.
 * Without min-thickness, a layer of exactly zero thickness at a node is
 * accepted and treated like a pinch-out (its levels coincide there), but a
 * layer of zero thickness at every node is refused at its line; with it, a
 * model whose top and bottom coincide at every node is refused (its 3D
 * mesh would be empty).
 *
 * Two consecutive levels with exactly equal elevation at a node coincide;
 * the extrusion (extrude/aq_extrude.h) merges their 3D nodes.
 */
#ifndef AQ_LAYERS_H
#define AQ_LAYERS_H

#include <stdint.h>

#include "aq_model.h"
#include "aq_status.h"
#include "aq_types.h"

/* The layer stack of a model over a 2D mesh.  All arrays owned by the
 * stack (aq_stack_destroy). */
typedef struct aq_stack {
  int32_t nnodes;        /* 2D nodes (the mesh's nnodes)                     */
  int32_t nlayers;       /* model layers                                      */
  int32_t nlevels;       /* total sublayers + 1                               */
  int32_t *layer_level;  /* [nlayers+1] level of each layer's top surface;
                            layer_level[nlayers] = nlevels-1 (model bottom)   */
  int32_t *sub_layer;    /* [nlevels-1] layer (0-based) of each sublayer      */
  int32_t *sub_index;    /* [nlevels-1] index of the sublayer in its layer    */
  int32_t *sub_material; /* [nlevels-1] material of the sublayer's layer      */
  uint8_t *sub_material_domain; /* [nlevels-1] 1: the layer says `material
                            domain`: its cells take domain_material[domain] */
  int32_t ndomains;      /* the model's domains                               */
  int32_t *domain_material; /* [ndomains] copy of the model's                 */
  double *z;             /* [nlevels*nnodes] level-major elevations           */
  int64_t npinched;      /* (layer, node) pairs that pinched out              */
  int has_coincident;    /* 1 if two consecutive levels coincide at a node    */
  int any_raster;        /* 1 if a surface used by a layer is a raster        */
} aq_stack;

/* Evaluate surface `s` of model m at every node of mesh: z[i] for node i.
 * Raster surfaces are sampled bilinearly (layers/aq_raster.h); a node
 * outside the raster or on a no-data cell gives AQ_ERR_LAYERS with d
 * naming the surface, the node's coordinates and the raster's extent
 * (file: the model, line: the surface statement).  In: m, mesh (not
 * owned).  Out: z[mesh->nnodes] (caller's memory). */
aq_status aq_surface_eval(const aq_model *m, int32_t s, const aq_mesh2d *mesh,
                          double *z, aq_diag *d);

/* Build the layer stack of model m over mesh (see the file comment).
 * Out: *out owned by the caller (aq_stack_destroy), NULL on error.
 * Errors: AQ_ERR_MODEL (no layers, inconsistent layer list),
 * AQ_ERR_LAYERS (crossing surfaces, raster not covering the mesh),
 * AQ_ERR_NOMEM, and raster reader errors. */
aq_status aq_stack_build(const aq_model *m, const aq_mesh2d *mesh,
                         aq_stack **out, aq_diag *d);

/* Material of a cell of sublayer s over 2D domain dom. */
static inline int32_t aq_stack_material(const aq_stack *st, int32_t s, int32_t dom) {
  return st->sub_material_domain[s] ? st->domain_material[dom] : st->sub_material[s];
}

/* Free a stack and everything it owns.  NULL is allowed. */
void aq_stack_destroy(aq_stack *st);

/* Check a stack's invariants: index arrays consistent, z finite and
 * non-increasing with the level at every node.  AQ_OK or AQ_ERR_INTERNAL. */
aq_status aq_stack_check(const aq_stack *st, aq_diag *d);

/* 1 if any surface used by a layer of m is a raster, else 0 (the CLI uses
 * this to choose the volume-check bound: planar vs raster). */
int aq_layers_any_raster(const aq_model *m);

#endif /* AQ_LAYERS_H */
