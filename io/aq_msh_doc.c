/* aq_msh_doc.c -- a gmsh MSH 4.1 document, ASCII or binary (the layout is
 * in aq_msh_internal.h). */
#include <float.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "aq_atomic.h"
#include "aq_msh_internal.h"

/* Values of one line: separated by spaces in ASCII, packed in binary. */
typedef struct out {
  FILE *f;
  int bin;
  int first; /* ASCII: nothing on the line yet */
} out;

static void sep(out *o) {
  if (!o->first) fputc(' ', o->f);
  o->first = 0;
}
static void put_int(out *o, int v) {
  if (o->bin) { int32_t x = v; fwrite(&x, sizeof x, 1, o->f); return; }
  sep(o);
  fprintf(o->f, "%d", v);
}
static void put_size(out *o, uint64_t v) {
  if (o->bin) { fwrite(&v, sizeof v, 1, o->f); return; }
  sep(o);
  fprintf(o->f, "%llu", (unsigned long long)v);
}
static void put_double(out *o, double v) {
  if (o->bin) { fwrite(&v, sizeof v, 1, o->f); return; }
  sep(o);
  fprintf(o->f, "%.17g", v);
}
static void eol(out *o) {
  if (!o->bin) fputc('\n', o->f);
  o->first = 1;
}
/* The $End line of a section (binary data end with a newline of their own). */
static void end_section(out *o, const char *name) {
  if (o->bin) fputc('\n', o->f);
  fprintf(o->f, "$End%s\n", name);
  o->first = 1;
}

/* Bounding box of every entity from its elements; checks node indices. */
static aq_status fill_boxes(aq_msh_doc *doc, uint64_t *tmin, uint64_t *tmax, aq_diag *d) {
  for (int32_t e = 0; e < doc->nent; e++)
    for (int k = 0; k < 3; k++) { doc->ent[e].box[k] = DBL_MAX; doc->ent[e].box[3 + k] = -DBL_MAX; }
  *tmin = UINT64_MAX;
  *tmax = 0;
  for (int32_t b = 0; b < doc->nblocks; b++) {
    const aq_msh_block *bl = &doc->blk[b];
    if (bl->entity < 0 || bl->entity >= doc->nent)
      return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "msh: block %d on entity %d of %d", (int)b,
                         (int)bl->entity, (int)doc->nent);
    double *box = doc->ent[bl->entity].box;
    for (int32_t k = 0; k < bl->n; k++) {
      uint64_t tag;
      int32_t nodes[8];
      int nn = doc->elem(doc->ctx, bl->src, bl->item[k], &tag, nodes);
      if (tag < *tmin) *tmin = tag;
      if (tag > *tmax) *tmax = tag;
      for (int j = 0; j < nn; j++) {
        if (nodes[j] < 0 || nodes[j] >= doc->nnodes)
          return aq_diag_set(d, AQ_ERR_ARG, NULL, 0, "msh: element %llu uses node %d of %d",
                             (unsigned long long)tag, (int)nodes[j], (int)doc->nnodes);
        const double *p = doc->xyz + (size_t)doc->stride * (size_t)nodes[j];
        for (int c = 0; c < 3; c++) {
          double v = c < doc->stride ? p[c] : 0.0;
          if (v < box[c]) box[c] = v;
          if (v > box[3 + c]) box[3 + c] = v;
        }
      }
    }
  }
  for (int32_t e = 0; e < doc->nent; e++)
    if (doc->ent[e].box[0] > doc->ent[e].box[3]) memset(doc->ent[e].box, 0, sizeof doc->ent[e].box);
  return AQ_OK;
}

static void put_names(out *o, const aq_msh_doc *doc) {
  fprintf(o->f, "$PhysicalNames\n%d\n", (int)doc->nent);
  for (int32_t e = 0; e < doc->nent; e++) {
    fprintf(o->f, "%d %d \"", doc->ent[e].dim, doc->ent[e].tag);
    for (const char *c = doc->ent[e].name; *c; c++) fputc(*c == '"' ? '\'' : *c, o->f);
    fputs("\"\n", o->f);
  }
  fputs("$EndPhysicalNames\n", o->f);
}

static void put_entities(out *o, const aq_msh_doc *doc) {
  fputs("$Entities\n", o->f);
  int32_t count[4] = {0, 0, 0, 0};
  for (int32_t e = 0; e < doc->nent; e++) count[doc->ent[e].dim]++;
  for (int dim = 0; dim < 4; dim++) put_size(o, (uint64_t)count[dim]);
  eol(o);
  for (int dim = 1; dim < 4; dim++)
    for (int32_t e = 0; e < doc->nent; e++) {
      const aq_msh_entity *en = &doc->ent[e];
      if (en->dim != dim) continue;
      put_int(o, en->tag);
      for (int k = 0; k < 6; k++) put_double(o, en->box[k]);
      put_size(o, 1);
      put_int(o, en->tag);
      put_size(o, 0);
      eol(o);
    }
  end_section(o, "Entities");
}

/* Nodes, one block per entity that has any; perm: [nnodes] scratch. */
static void put_nodes(out *o, const aq_msh_doc *doc, int32_t *perm, int32_t *start) {
  memset(start, 0, sizeof(int32_t) * ((size_t)doc->nent + 1));
  for (int32_t i = 0; i < doc->nnodes; i++) start[doc->node_entity[i] + 1]++;
  int32_t nblocks = 0;
  for (int32_t e = 0; e < doc->nent; e++) {
    nblocks += start[e + 1] > 0;
    start[e + 1] += start[e];
  }
  for (int32_t i = 0; i < doc->nnodes; i++) perm[start[doc->node_entity[i]]++] = i;
  memmove(start + 1, start, sizeof(int32_t) * (size_t)doc->nent);
  start[0] = 0;
  fputs("$Nodes\n", o->f);
  put_size(o, (uint64_t)nblocks);
  put_size(o, (uint64_t)doc->nnodes);
  put_size(o, 1);
  put_size(o, (uint64_t)doc->nnodes);
  eol(o);
  for (int32_t e = 0; e < doc->nent; e++) {
    if (start[e + 1] == start[e]) continue;
    put_int(o, doc->ent[e].dim);
    put_int(o, doc->ent[e].tag);
    put_int(o, 0);
    put_size(o, (uint64_t)(start[e + 1] - start[e]));
    eol(o);
    for (int32_t k = start[e]; k < start[e + 1]; k++) { put_size(o, (uint64_t)perm[k] + 1); eol(o); }
    for (int32_t k = start[e]; k < start[e + 1]; k++) {
      const double *p = doc->xyz + (size_t)doc->stride * (size_t)perm[k];
      for (int c = 0; c < 3; c++) put_double(o, c < doc->stride ? p[c] : 0.0);
      eol(o);
    }
  }
  end_section(o, "Nodes");
}

static void put_elements(out *o, const aq_msh_doc *doc, uint64_t tmin, uint64_t tmax) {
  int64_t nblocks = 0, nelems = 0;
  for (int32_t b = 0; b < doc->nblocks; b++) {
    nblocks += doc->blk[b].n > 0;
    nelems += doc->blk[b].n;
  }
  fputs("$Elements\n", o->f);
  put_size(o, (uint64_t)nblocks);
  put_size(o, (uint64_t)nelems);
  put_size(o, nelems ? tmin : 0);
  put_size(o, nelems ? tmax : 0);
  eol(o);
  for (int32_t b = 0; b < doc->nblocks; b++) {
    const aq_msh_block *bl = &doc->blk[b];
    if (bl->n == 0) continue;
    put_int(o, doc->ent[bl->entity].dim);
    put_int(o, doc->ent[bl->entity].tag);
    put_int(o, bl->type);
    put_size(o, (uint64_t)bl->n);
    eol(o);
    for (int32_t k = 0; k < bl->n; k++) {
      uint64_t v[9];
      int32_t nodes[8];
      int nn = doc->elem(doc->ctx, bl->src, bl->item[k], &v[0], nodes);
      for (int j = 0; j < nn; j++) v[j + 1] = (uint64_t)nodes[j] + 1;
      if (o->bin) fwrite(v, sizeof(uint64_t), (size_t)nn + 1, o->f);
      else for (int j = 0; j <= nn; j++) put_size(o, v[j]);
      eol(o);
    }
  }
  end_section(o, "Elements");
}

aq_status aq_msh_doc_write(const char *path, aq_msh_doc *doc, int binary, aq_diag *d) {
  for (int32_t i = 0; i < doc->nnodes; i++)
    if (doc->node_entity[i] < 0 || doc->node_entity[i] >= doc->nent)
      return aq_diag_set(d, AQ_ERR_ARG, path, 0, "msh: node %d on entity %d of %d", (int)i,
                         (int)doc->node_entity[i], (int)doc->nent);
  uint64_t tmin, tmax;
  aq_status s = fill_boxes(doc, &tmin, &tmax, d);
  if (s) return s;
  int32_t *perm = malloc(sizeof(int32_t) * ((size_t)doc->nnodes + 1));
  int32_t *start = malloc(sizeof(int32_t) * ((size_t)doc->nent + 1));
  aq_atomic a;
  if (!perm || !start) s = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory (%s)", path);
  if (!s) s = aq_atomic_open(&a, path, d);
  if (!s) {
    out o = {a.f, binary, 1};
    fprintf(a.f, "$MeshFormat\n4.1 %d 8\n", binary ? 1 : 0);
    if (binary) {
      int32_t one = 1; /* tells the reader the byte order */
      fwrite(&one, sizeof one, 1, a.f);
      fputc('\n', a.f);
    }
    fputs("$EndMeshFormat\n", a.f);
    put_names(&o, doc);
    put_entities(&o, doc);
    put_nodes(&o, doc, perm, start);
    put_elements(&o, doc, tmin, tmax);
    s = aq_atomic_commit(&a, d);
  }
  free(perm);
  free(start);
  return s;
}
