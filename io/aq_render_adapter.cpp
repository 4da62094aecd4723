// aq_render_adapter.cpp -- the shared module aqmesh_render.so
// (aq_render_priv.h): the layered mesh drawn off-screen into PNG files
// with VTK's rendering modules.  aq_render_module.c opens it with dlopen()
// when a picture is asked for and calls it through the table returned by
// its one exported function, aq_render_module_table().
//
// C interface, C++ inside: every exception is caught and becomes a
// status.  Debian's VTK 9.1 renders through GLX (vtkXOpenGLRenderWindow),
// which aborts the process when it cannot reach an X server, so the
// display is opened here first and handed to the window: no display, no
// picture, and the run goes on.
extern "C" {
#include "aq_render_priv.h"
}

#include <X11/Xlib.h>

#include <cmath>
#include <exception>
#include <new>

#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkCellType.h>
#include <vtkBox.h>
#include <vtkCutter.h>
#include <vtkExtractGeometry.h>
#include <vtkDataSetMapper.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLegendBoxActor.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPNGWriter.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkProperty2D.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkThreshold.h>
#include <vtkTransform.h>
#include <vtkTransformFilter.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkWindowToImageFilter.h>
#include <vtkCellArray.h>

namespace {

// Above this many faces on a layer's surface the edges would be a grey
// texture at 1600 px: they are left out.
constexpr vtkIdType kMaxEdgeFaces = 60000;

// Material colours: a qualitative palette (ColorBrewer Set2/Paired-like),
// distinct in print; cycled when there are more materials.
const double kPalette[][3] = {
    {0.40, 0.76, 0.65}, {0.99, 0.55, 0.38}, {0.55, 0.63, 0.80}, {0.91, 0.54, 0.76},
    {0.65, 0.85, 0.33}, {1.00, 0.85, 0.18}, {0.90, 0.77, 0.58}, {0.70, 0.70, 0.70},
    {0.12, 0.47, 0.71}, {0.89, 0.10, 0.11}, {0.20, 0.63, 0.17}, {0.42, 0.24, 0.60}};
constexpr int kNPalette = sizeof kPalette / sizeof kPalette[0];

// The mesh with z exaggerated and cell data "mat" (legend index) and "layer".
vtkSmartPointer<vtkUnstructuredGrid> make_grid(const aq_render_scene *sc) {
  const aq_mesh3d *m = sc->m;
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  pts->SetDataTypeToDouble();
  pts->SetNumberOfPoints(m->nnodes);
  for (vtkIdType v = 0; v < m->nnodes; v++)
    pts->SetPoint(v, m->xyz[3 * v], m->xyz[3 * v + 1], m->xyz[3 * v + 2] * sc->exaggeration);
  g->SetPoints(pts);
  vtkNew<vtkIdTypeArray> offs, conn;
  offs->SetNumberOfValues(m->ncells + 1);
  conn->SetNumberOfValues(m->offsets[m->ncells]);
  for (vtkIdType c = 0; c <= m->ncells; c++) offs->SetValue(c, m->offsets[c]);
  for (vtkIdType k = 0; k < m->offsets[m->ncells]; k++) conn->SetValue(k, m->conn[k]);
  vtkNew<vtkCellArray> cells;
  cells->SetData(offs, conn);
  vtkNew<vtkUnsignedCharArray> types;
  types->SetNumberOfValues(m->ncells);
  for (vtkIdType c = 0; c < m->ncells; c++) types->SetValue(c, m->types[c]);
  g->SetCells(types, cells);
  vtkNew<vtkIntArray> mat, layer;
  mat->SetName("mat");
  layer->SetName("layer");
  mat->SetNumberOfValues(m->ncells);
  layer->SetNumberOfValues(m->ncells);
  for (vtkIdType c = 0; c < m->ncells; c++) {
    mat->SetValue(c, sc->mat_of_cell[c]);
    layer->SetValue(c, m->layer[c]);
  }
  g->GetCellData()->AddArray(mat);
  g->GetCellData()->AddArray(layer);
  return g;
}

vtkSmartPointer<vtkLookupTable> make_lut(int nmat) {
  auto lut = vtkSmartPointer<vtkLookupTable>::New();
  lut->SetNumberOfTableValues(nmat > 0 ? nmat : 1);
  lut->SetTableRange(0, nmat > 1 ? nmat - 1 : 1);
  for (int k = 0; k < nmat; k++) {
    const double *c = kPalette[k % kNPalette];
    lut->SetTableValue(k, c[0], c[1], c[2], 1.0);
  }
  lut->Build();
  return lut;
}

// An actor for polygons coloured by "mat".
vtkSmartPointer<vtkActor> mat_actor(vtkAlgorithmOutput *port, vtkLookupTable *lut, int nmat,
                                    bool edges) {
  vtkNew<vtkPolyDataMapper> map;
  map->SetInputConnection(port);
  map->SetScalarModeToUseCellFieldData();
  map->SelectColorArray("mat");
  map->SetLookupTable(lut);
  map->SetScalarRange(0, nmat > 1 ? nmat - 1 : 1);
  map->ScalarVisibilityOn();
  auto a = vtkSmartPointer<vtkActor>::New();
  a->SetMapper(map);
  // some ambient light: the top faces, lit at a grazing angle, keep the
  // legend's colours recognisable
  a->GetProperty()->SetAmbient(0.35);
  a->GetProperty()->SetDiffuse(0.7);
  if (edges) {
    a->GetProperty()->EdgeVisibilityOn();
    a->GetProperty()->SetEdgeColor(0.15, 0.15, 0.15);
    a->GetProperty()->SetLineWidth(0.6f);
  }
  return a;
}

void add_text(vtkRenderer *r, const char *text, int size, double x, double y, bool bold) {
  vtkNew<vtkTextActor> t;
  t->SetInput(text);
  t->GetTextProperty()->SetFontSize(size);
  t->GetTextProperty()->SetColor(0.05, 0.05, 0.05);
  t->GetTextProperty()->SetBold(bold);
  t->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  t->GetPositionCoordinate()->SetValue(x, y);
  r->AddActor2D(t);
}

// The legend's symbol for entry k: a unit square with its colour as cell
// scalars (an entry colour would also tint the text).
vtkSmartPointer<vtkPolyData> swatch(int k) {
  auto sq = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> p;
  p->InsertNextPoint(0, 0, 0);
  p->InsertNextPoint(1, 0, 0);
  p->InsertNextPoint(1, 1, 0);
  p->InsertNextPoint(0, 1, 0);
  vtkNew<vtkCellArray> poly;
  vtkIdType ids[4] = {0, 1, 2, 3};
  poly->InsertNextCell(4, ids);
  sq->SetPoints(p);
  sq->SetPolys(poly);
  vtkNew<vtkUnsignedCharArray> rgb;
  rgb->SetNumberOfComponents(3);
  const double *c = kPalette[k % kNPalette];
  rgb->InsertNextTuple3(255 * c[0], 255 * c[1], 255 * c[2]);
  sq->GetCellData()->SetScalars(rgb);
  return sq;
}

void add_legend(vtkRenderer *r, const aq_render_scene *sc) {
  vtkNew<vtkLegendBoxActor> leg;
  leg->SetNumberOfEntries(sc->nmat);
  for (int k = 0; k < sc->nmat; k++) {
    double none[3] = {-1, -1, -1};
    leg->SetEntry(k, swatch(k), sc->mat_label[k], none);
  }
  leg->ScalarVisibilityOn();
  leg->GetEntryTextProperty()->SetColor(0.05, 0.05, 0.05);
  leg->GetEntryTextProperty()->SetFontSize(18);
  leg->BorderOn();
  leg->GetPositionCoordinate()->SetCoordinateSystemToNormalizedViewport();
  leg->GetPositionCoordinate()->SetValue(0.70, 0.04);
  leg->GetPosition2Coordinate()->SetCoordinateSystemToNormalizedViewport();
  double h = 0.045 * sc->nmat + 0.02;
  leg->GetPosition2Coordinate()->SetValue(0.28, h < 0.6 ? h : 0.6);
  r->AddActor2D(leg);
}

// The grid without the cells in the quarter facing the camera (x and y
// below the middle): the cut faces show every layer, its sublayers and
// pinch-outs.
vtkSmartPointer<vtkUnstructuredGrid> cut_away(vtkUnstructuredGrid *g) {
  double b[6];
  g->GetBounds(b);
  double dx = b[1] - b[0], dy = b[3] - b[2], dz = b[5] - b[4] + 1;
  vtkNew<vtkBox> box;
  box->SetBounds(b[0] - dx, 0.5 * (b[0] + b[1]), b[2] - dy, 0.5 * (b[2] + b[3]), b[4] - dz,
                 b[5] + dz);
  vtkNew<vtkExtractGeometry> ex;
  ex->SetInputData(g);
  ex->SetImplicitFunction(box);
  ex->ExtractInsideOff();
  ex->ExtractBoundaryCellsOff();
  ex->Update();
  auto out = vtkSmartPointer<vtkUnstructuredGrid>::New();
  out->ShallowCopy(ex->GetOutput());
  return out;
}

// Every layer's outer surface, moved down by its index times the gap.
vtkSmartPointer<vtkRenderer> exploded_view(const aq_render_scene *sc, vtkUnstructuredGrid *g,
                                           vtkLookupTable *lut) {
  auto r = vtkSmartPointer<vtkRenderer>::New();
  r->SetBackground(1, 1, 1);
  auto open = cut_away(g);
  for (int l = 0; l < sc->nlayers; l++) {
    vtkNew<vtkThreshold> th;
    th->SetInputData(open);
    th->SetInputArrayToProcess(0, 0, 0, vtkDataObject::FIELD_ASSOCIATION_CELLS, "layer");
    th->SetLowerThreshold(l - 0.5);
    th->SetUpperThreshold(l + 0.5);
    th->SetThresholdFunction(vtkThreshold::THRESHOLD_BETWEEN);
    vtkNew<vtkDataSetSurfaceFilter> surf;
    surf->SetInputConnection(th->GetOutputPort());
    vtkNew<vtkTransform> shift;
    shift->Translate(0, 0, -l * sc->gap);
    vtkNew<vtkTransformFilter> tf;
    tf->SetTransform(shift);
    tf->SetInputConnection(surf->GetOutputPort());
    surf->Update();
    bool edges = surf->GetOutput()->GetNumberOfCells() <= kMaxEdgeFaces;
    r->AddActor(mat_actor(tf->GetOutputPort(), lut, sc->nmat, edges));
  }
  r->ResetCamera();
  vtkCamera *cam = r->GetActiveCamera();
  double fp[3];
  cam->GetFocalPoint(fp);
  const double dir[3] = {-0.42, -0.85, 0.78};  // from the south-south-west, above
  cam->SetPosition(fp[0] + dir[0], fp[1] + dir[1], fp[2] + dir[2]);
  cam->SetViewUp(0, 0, 1);
  r->ResetCamera();
  cam->Zoom(1.2);
  return r;
}

// The mesh cut by a vertical plane through its middle along the longer
// horizontal axis, seen square on.
vtkSmartPointer<vtkRenderer> section_view(const aq_render_scene *sc, vtkUnstructuredGrid *g,
                                          vtkLookupTable *lut) {
  double b[6];
  g->GetBounds(b);
  bool along_x = b[1] - b[0] >= b[3] - b[2];
  vtkNew<vtkPlane> plane;
  plane->SetOrigin(0.5 * (b[0] + b[1]), 0.5 * (b[2] + b[3]), 0.5 * (b[4] + b[5]));
  plane->SetNormal(along_x ? 0 : 1, along_x ? 1 : 0, 0);
  vtkNew<vtkCutter> cut;
  cut->SetInputData(g);
  cut->SetCutFunction(plane);
  cut->GenerateTrianglesOff();  // the cells' own faces, not triangles
  cut->Update();
  bool edges = cut->GetOutput()->GetNumberOfCells() <= kMaxEdgeFaces;
  auto r = vtkSmartPointer<vtkRenderer>::New();
  r->SetBackground(1, 1, 1);
  r->AddActor(mat_actor(cut->GetOutputPort(), lut, sc->nmat, edges));
  r->ResetCamera();
  vtkCamera *cam = r->GetActiveCamera();
  double fp[3];
  cam->GetFocalPoint(fp);
  if (along_x) cam->SetPosition(fp[0], fp[1] - 1, fp[2]);  // from the south
  else cam->SetPosition(fp[0] + 1, fp[1], fp[2]);          // from the east
  cam->SetViewUp(0, 0, 1);
  cam->ParallelProjectionOn();
  r->ResetCamera();
  cam->Zoom(1.3);
  return r;
}

aq_status write_png(vtkRenderWindow *rw, const char *png, aq_diag *d) {
  rw->Render();
  vtkNew<vtkWindowToImageFilter> w2i;
  w2i->SetInput(rw);
  w2i->ReadFrontBufferOff();
  w2i->Update();
  vtkNew<vtkPNGWriter> pw;
  pw->SetFileName(png);
  pw->SetInputConnection(w2i->GetOutputPort());
  pw->Write();
  if (pw->GetErrorCode() != 0)
    return aq_diag_set(d, AQ_ERR_IO, png, 0, "cannot write the PNG picture");
  return AQ_OK;
}

aq_status render_all(const aq_render_scene *sc, Display *dpy, const char *png,
                     const char *section_png, aq_diag *d) {
  auto g = make_grid(sc);
  auto lut = make_lut(sc->nmat);
  vtkNew<vtkRenderWindow> rw;
  rw->SetDisplayId(dpy);
  rw->SetOffScreenRendering(1);
  rw->SetSize(sc->width, sc->height);
  auto r = exploded_view(sc, g, lut);
  // r->UseFXAAOn();
  add_text(r, sc->title, 30, 0.02, 0.94, true);
  add_text(r, sc->caption, 18, 0.02, 0.905, false);
  add_legend(r, sc);
  rw->AddRenderer(r);
  aq_status st = write_png(rw, png, d);
  if (!st && section_png) {
    rw->RemoveRenderer(r);
    auto s = section_view(sc, g, lut);
    // s->UseFXAAOn();
    add_text(s, sc->title, 30, 0.02, 0.94, true);
    add_text(s, sc->section_caption, 18, 0.02, 0.905, false);
    add_legend(s, sc);
    rw->AddRenderer(s);
    st = write_png(rw, section_png, d);
  }
  rw->Finalize();
  return st;
}

aq_status render(const aq_render_scene *sc, const char *png, const char *section_png,
                 aq_diag *d) {
  // GLX needs an X server; vtkXOpenGLRenderWindow would abort() without one.
  Display *dpy = XOpenDisplay(nullptr);
  if (!dpy)
    return aq_diag_set(d, AQ_ERR_UNAVAILABLE, png, 0,
                       "no X display for VTK's off-screen rendering (DISPLAY unset or "
                       "unreachable): run under `xvfb-run -a` to get the 3D picture");
  aq_status st;
  try {
    st = render_all(sc, dpy, png, section_png, d);
  } catch (const std::bad_alloc &) {
    st = aq_diag_set(d, AQ_ERR_NOMEM, png, 0, "out of memory while rendering");
  } catch (const std::exception &e) {
    st = aq_diag_set(d, AQ_ERR_INTERNAL, png, 0, "VTK rendering failed: %s", e.what());
  } catch (...) {
    st = aq_diag_set(d, AQ_ERR_INTERNAL, png, 0, "VTK rendering failed");
  }
  XCloseDisplay(dpy);
  return st;
}

const aq_render_module kModule = {AQ_RENDER_MODULE_ABI, sizeof(aq_render_scene), sizeof(aq_diag),
                                  render};

}  // namespace

// The module's only exported symbol (the rest is built hidden).
extern "C" __attribute__((visibility("default"))) const aq_render_module *
aq_render_module_table(void) {
  return &kModule;
}
