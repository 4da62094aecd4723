/* aq_cell.c -- the local topology of the 3D cell types (aq_extrude.h):
 * node and face counts, and each face's local nodes in VTK order with
 * the right-hand normal pointing out of the cell.  Both the face
 * matching (aq_faces.c) and the cell geometry (aq_volume.c) read it. */
#include "aq_extrude.h"

static const int hex_faces[6][4] = {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4},
                                    {1, 2, 6, 5}, {2, 3, 7, 6}, {3, 0, 4, 7}};
static const int wedge_faces[5][4] = {
    {0, 1, 2, -1}, {3, 5, 4, -1}, {0, 3, 4, 1}, {1, 4, 5, 2}, {2, 5, 3, 0}};
static const int pyr_faces[5][4] = {
    {0, 3, 2, 1}, {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}};
static const int tet_faces[4][4] = {{0, 2, 1, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {0, 3, 2, -1}};

int aq_cell_nnodes(int type) {
  switch (type) {
  case AQ_VTK_HEXAHEDRON: return 8;
  case AQ_VTK_WEDGE: return 6;
  case AQ_VTK_PYRAMID: return 5;
  case AQ_VTK_TETRA: return 4;
  default: return 0;
  }
}

int aq_cell_nfaces(int type) {
  switch (type) {
  case AQ_VTK_HEXAHEDRON: return 6;
  case AQ_VTK_WEDGE: return 5;
  case AQ_VTK_PYRAMID: return 5;
  case AQ_VTK_TETRA: return 4;
  default: return 0;
  }
}

int aq_cell_face(int type, int f, int out[4]) {
  const int *row;
  switch (type) {
  case AQ_VTK_HEXAHEDRON: row = hex_faces[f]; break;
  case AQ_VTK_WEDGE: row = wedge_faces[f]; break;
  case AQ_VTK_PYRAMID: row = pyr_faces[f]; break;
  case AQ_VTK_TETRA: row = tet_faces[f]; break;
  default: return 0;
  }
  int n = row[3] < 0 ? 3 : 4;
  for (int j = 0; j < n; j++) out[j] = row[j];
  return n;
}

/* OpenGeoSys's face tables in VTK's local node numbering (hexahedra,
 * pyramids and tetrahedra have VTK's node order in OpenGeoSys; its prism
 * swaps the two triangles, so OpenGeoSys prism node j < 3 is VTK wedge
 * node j + 3 and the other way round). */
static const int ogs_hex[6][4] = {{0, 3, 2, 1}, {0, 1, 5, 4}, {1, 2, 6, 5},
                                  {2, 3, 7, 6}, {3, 0, 4, 7}, {4, 5, 6, 7}};
static const int ogs_wedge[5][4] = {
    {3, 5, 4, -1}, {3, 4, 1, 0}, {4, 5, 2, 1}, {5, 3, 0, 2}, {0, 1, 2, -1}};
static const int ogs_pyr[5][4] = {
    {0, 1, 4, -1}, {1, 2, 4, -1}, {2, 3, 4, -1}, {3, 0, 4, -1}, {0, 3, 2, 1}};
static const int ogs_tet[4][4] = {{0, 2, 1, -1}, {0, 1, 3, -1}, {1, 2, 3, -1}, {2, 0, 3, -1}};

int aq_cell_face_ogs(int type, int f, int out[4]) {
  if (f < 0 || f >= aq_cell_nfaces(type)) return 0;
  const int *row;
  switch (type) {
  case AQ_VTK_HEXAHEDRON: row = ogs_hex[f]; break;
  case AQ_VTK_WEDGE: row = ogs_wedge[f]; break;
  case AQ_VTK_PYRAMID: row = ogs_pyr[f]; break;
  case AQ_VTK_TETRA: row = ogs_tet[f]; break;
  default: return 0;
  }
  int n = row[3] < 0 ? 3 : 4;
  for (int j = 0; j < n; j++) out[j] = row[j];
  return n;
}
