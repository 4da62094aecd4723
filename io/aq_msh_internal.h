/* aq_msh_internal.h -- the gmsh MSH 4.1 document behind aq_msh.h, written
 * ASCII or binary by aq_msh_doc_write (aq_msh_doc.c).
 *
 * A document is a list of entities, one per physical group (entity tag ==
 * physical tag, so a group is found by either), the nodes classified on
 * them and element blocks, each one gmsh type on one entity.  The caller
 * describes the elements by a function, so no copy of a big mesh is made.
 *
 * The file, as gmsh 4.x reads and writes it (gmsh reference manual,
 * "MSH file format"; checked against files gmsh 4.8 writes):
 *   $MeshFormat 4.1 FILETYPE 8   (FILETYPE 1: binary, then the int 1 in
 *                                 the writer's byte order, then a newline)
 *   $PhysicalNames  always ASCII: dim tag "name"
 *   $Entities       numPoints numCurves numSurfaces numVolumes (size_t),
 *                   per entity: tag (int), min x y z, max x y z (double),
 *                   numPhysicalTags (size_t) and the tags (int),
 *                   numBounding (size_t, here 0)
 *   $Nodes          numBlocks numNodes minTag maxTag (size_t), per block:
 *                   entityDim entityTag parametric (int) numNodes (size_t),
 *                   the node tags (size_t), then x y z (double) of each
 *   $Elements       numBlocks numElements minTag maxTag (size_t), per
 *                   block: entityDim entityTag type (int) numElements
 *                   (size_t), then per element its tag and node tags (size_t)
 * In binary, each section's data are followed by a newline before its
 * $End line.  Node tags are node index + 1.
 */
#ifndef AQ_MSH_INTERNAL_H
#define AQ_MSH_INTERNAL_H

#include <stdint.h>

#include "aq_status.h"

/* gmsh element types (first order) */
enum { AQ_MSH_LINE = 1, AQ_MSH_TRIANGLE = 2, AQ_MSH_QUAD = 3, AQ_MSH_TET = 4,
       AQ_MSH_HEX = 5, AQ_MSH_PRISM = 6, AQ_MSH_PYRAMID = 7 };

typedef struct aq_msh_entity {
  int dim;          /* In: 1 curve, 2 surface, 3 volume                        */
  int tag;          /* In: entity and physical tag, > 0, unique per dimension  */
  const char *name; /* In: physical name (not owned; '"' is written as '\'')   */
  double box[6];    /* Out: bounding box of its elements (zeros when none)    */
} aq_msh_entity;

typedef struct aq_msh_block {
  int32_t entity;      /* index into the document's entities              */
  int type;            /* gmsh element type                                */
  int src;             /* which element list of the caller (passed to elem) */
  int32_t n;           /* elements in the block (blocks with 0 are skipped) */
  const int32_t *item; /* [n] the caller's element indices (not owned)    */
} aq_msh_block;

/* Element `item` of the caller's list `src`: *tag (> 0, unique in the file)
 * and its nodes (0-based indices, gmsh order); returns the node count. */
typedef int (*aq_msh_elem_fn)(const void *ctx, int src, int32_t item, uint64_t *tag,
                              int32_t nodes[8]);

/* Everything In and not owned, except the boxes the writer fills. */
typedef struct aq_msh_doc {
  int32_t nent;
  aq_msh_entity *ent;          /* listed in the file by dimension, then in order */
  int32_t nnodes;
  const double *xyz;           /* [stride*nnodes]                           */
  int stride;                  /* 3: x y z; 2: x y with z = 0                */
  const int32_t *node_entity;  /* [nnodes] index into ent                    */
  int32_t nblocks;
  const aq_msh_block *blk;
  aq_msh_elem_fn elem;
  const void *ctx;             /* passed to elem                             */
} aq_msh_doc;

/* Write doc to path (whole or not at all, aq_atomic.h), binary (1) or
 * ASCII (0).  Errors: AQ_ERR_IO, AQ_ERR_NOMEM, AQ_ERR_ARG (a node index
 * or an entity index out of range). */
aq_status aq_msh_doc_write(const char *path, aq_msh_doc *doc, int binary, aq_diag *d);

#endif /* AQ_MSH_INTERNAL_H */
