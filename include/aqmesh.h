/* aqmesh.h -- the aqmesh library: everything a program needs to mesh a
 * groundwater model as the aqmesh program does.
 *
 *   aq_model_read()        read and validate a model file    (aq_model.h)
 *   aq_pipeline2d_run()    the 2D mesh: river banks, boundary with parity,
 *                          triangles, quads, checks, coverage (aq_pipeline2d.h)
 *   aq_pipeline2d_rivers() split river nodes, the 1D network and its
 *                          check                              (aq_pipeline2d.h)
 *   aq_pipeline3d_run()    layers, the 3D mesh and its checks;
 *   aq_pipeline3d_check_volume()  the TetGen comparison      (aq_pipeline3d.h)
 *   aq_mesh2d_write_vtu(), aq_mesh3d_write_vtu(), aq_svg_write_map(),
 *   aq_river_write_json(), aq_render_mesh3d_png()
 *                                outputs                      (aq_vtk.h,
 *                                aq_svg.h, aq_river_json.h, aq_render.h)
 * Every function that can fail returns an aq_status and fills an aq_diag
 * (file, line, message); the library never prints and never exits.
 * CMake: find_package(aqmesh) and link aqmesh::aqmesh.
 */
#ifndef AQMESH_H
#define AQMESH_H

#include "aq_status.h"
#include "aq_types.h"
#include "aq_model.h"
#include "aq_pipeline2d.h"
#include "aq_river.h"
#include "aq_layers.h"
#include "aq_extrude.h"
#include "aq_layer_volume.h"
#include "aq_pipeline3d.h"
#include "aq_vtk.h"
#include "aq_svg.h"
#include "aq_render.h"
#include "aq_river_json.h"

#endif /* AQMESH_H */
