/* aq_vtk_adapter.cpp -- the only file of aqmesh that talks to VTK.
 *
 * aq_vtk_write wraps the caller's arrays in VTK arrays without copying
 * them (SetArray with save = 1: VTK never frees or changes them), writes
 * a binary appended .vtu to "<path>.tmp-<pid>" and renames it over path.
 * aq_vtk_read reads a .vtu back into plain malloc'ed arrays.
 *
 * Every VTK call runs inside try/catch; VTK error messages are caught by
 * an observer (so nothing is printed) and end up in the aq_diag.
 */
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>
#include <string>

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCommand.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkExecutive.h>
#include <vtkFieldData.h>
#include <vtkLZ4DataCompressor.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkType.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>
#include <vtkZLibDataCompressor.h>

extern "C" {
#include "aq_atomic.h"
#include "aq_vtk.h"
}

namespace {

/* ---------------------------------------------------------------------
 * Error observer: records the first VTK error message instead of letting
 * VTK print it.  Warnings are swallowed.
 * ------------------------------------------------------------------- */
class aq_vtk_observer : public vtkCommand {
 public:
  static aq_vtk_observer *New() { return new aq_vtk_observer; }
  void Execute(vtkObject *, unsigned long event, void *data) override {
    if (event != vtkCommand::ErrorEvent) return;
    if (!failed && data) msg = static_cast<const char *>(data);
    failed = true;
  }
  bool failed = false;
  std::string msg;
};

/* Attach obs to the error and warning events of o. */
void observe(vtkObject *o, aq_vtk_observer *obs) {
  o->AddObserver(vtkCommand::ErrorEvent, obs);
  o->AddObserver(vtkCommand::WarningEvent, obs);
}

/* Strip VTK's "ERROR: In file, line N\nclass (0x..): " prefix to one line. */
std::string one_line(const std::string &m) {
  std::string s = m;
  size_t p = s.rfind("): ");
  if (p != std::string::npos) s = s.substr(p + 3);
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  for (char &c : s)
    if (c == '\n') c = ' ';
  return s.empty() ? std::string("unknown VTK error") : s;
}

/* Wrap n values of caller memory as a VTK array of type A (no copy). */
template <class A, class T>
vtkSmartPointer<A> wrap(const T *p, vtkIdType ntuples, int ncomp, const char *name) {
  vtkSmartPointer<A> a = vtkSmartPointer<A>::New();
  a->SetNumberOfComponents(ncomp);
  if (name) a->SetName(name);
  if (ntuples > 0) a->SetArray(const_cast<T *>(p), ntuples * ncomp, 1);
  return a;
}

/* Add the aq_vtk_array list to a point or cell data set. */
void add_arrays(vtkDataSetAttributes *attr, int n, const aq_vtk_array *arr, vtkIdType ntuples) {
  for (int i = 0; i < n; i++) {
    const aq_vtk_array &a = arr[i];
    if (a.type == AQ_VTK_INT32)
      attr->AddArray(wrap<vtkTypeInt32Array>(static_cast<const int32_t *>(a.data), ntuples,
                                             a.ncomp, a.name));
    else if (a.type == AQ_VTK_UINT64)
      attr->AddArray(wrap<vtkTypeUInt64Array>(static_cast<const vtkTypeUInt64 *>(a.data), ntuples,
                                              a.ncomp, a.name));
    else
      attr->AddArray(wrap<vtkDoubleArray>(static_cast<const double *>(a.data), ntuples,
                                          a.ncomp, a.name));
  }
}

/* Check the arrays of one attribute set. */
aq_status check_arrays(const char *path, int n, const aq_vtk_array *arr, int64_t ntuples,
                       const char *what, aq_diag *d) {
  if (n > 0 && !arr) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "%s arrays missing", what);
  for (int i = 0; i < n; i++) {
    if (!arr[i].name || !arr[i].name[0] || arr[i].ncomp < 1 ||
        (arr[i].type != AQ_VTK_INT32 && arr[i].type != AQ_VTK_FLOAT64 &&
         arr[i].type != AQ_VTK_UINT64) ||
        (ntuples > 0 && !arr[i].data))
      return aq_diag_set(d, AQ_ERR_ARG, path, 0, "%s array %d is invalid", what, i);
  }
  return AQ_OK;
}

/* Validate counts and pointers of g before VTK sees it. */
aq_status check_grid(const char *path, const aq_vtk_grid *g, aq_diag *d) {
  if (g->npoints < 0 || g->ncells < 0 || g->ncells >= INT32_MAX)
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "invalid point or cell count");
  if ((g->npoints > 0 && !g->xyz) || !g->offsets ||
      (g->ncells > 0 && (!g->types || !g->conn)))
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "grid array missing");
  if (g->offsets[0] != 0)
    return aq_diag_set(d, AQ_ERR_ARG, path, 0, "offsets[0] must be 0");
  for (int64_t c = 0; c < g->ncells; c++)
    if (g->offsets[c + 1] < g->offsets[c])
      return aq_diag_set(d, AQ_ERR_ARG, path, 0, "offsets decrease at cell %lld", (long long)c);
  for (int64_t k = 0; k < g->offsets[g->ncells]; k++)
    if (g->conn[k] < 0 || g->conn[k] >= g->npoints)
      return aq_diag_set(d, AQ_ERR_ARG, path, 0, "connectivity entry %lld is %d, not a point",
                         (long long)k, (int)g->conn[k]);
  aq_status s = check_arrays(path, g->ncell_arrays, g->cell_arrays, g->ncells, "cell", d);
  if (s == AQ_OK)
    s = check_arrays(path, g->npoint_arrays, g->point_arrays, g->npoints, "point", d);
  return s;
}

/* Largest uncompressed array in bytes: decides the header integer size. */
int64_t largest_array_bytes(const aq_vtk_grid *g) {
  int64_t m = 24 * g->npoints;
  int64_t c = 4 * (int64_t)g->offsets[g->ncells];
  if (c > m) m = c;
  for (int i = 0; i < g->ncell_arrays; i++) {
    int64_t b = g->ncells * g->cell_arrays[i].ncomp * (g->cell_arrays[i].type ? 8 : 4);
    if (b > m) m = b;
  }
  for (int i = 0; i < g->npoint_arrays; i++) {
    int64_t b = g->npoints * g->point_arrays[i].ncomp * (g->point_arrays[i].type ? 8 : 4);
    if (b > m) m = b;
  }
  return m;
}

/* Build the grid around the caller's memory and write it to tmp. */
aq_status write_grid(const char *path, const std::string &tmp, const aq_vtk_grid *g,
                     const char *crs_text, aq_vtk_compress compress, aq_diag *d) {
  vtkNew<aq_vtk_observer> obs;

  vtkNew<vtkPoints> pts;
  observe(pts, obs);
  pts->SetData(wrap<vtkDoubleArray>(g->xyz, g->npoints, 3, "Points"));

  vtkIdType nc = g->ncells;
  vtkSmartPointer<vtkTypeInt32Array> offs = wrap<vtkTypeInt32Array>(g->offsets, nc + 1, 1, nullptr);
  vtkSmartPointer<vtkTypeInt32Array> conn =
      wrap<vtkTypeInt32Array>(g->conn, g->offsets[nc], 1, nullptr);
  vtkNew<vtkCellArray> cells;
  observe(cells, obs);
  cells->SetData(offs, conn);
  vtkSmartPointer<vtkUnsignedCharArray> types = wrap<vtkUnsignedCharArray>(g->types, nc, 1, nullptr);

  vtkNew<vtkUnstructuredGrid> ug;
  observe(ug, obs);
  ug->SetPoints(pts);
  ug->SetCells(types, cells);
  add_arrays(ug->GetCellData(), g->ncell_arrays, g->cell_arrays, nc);
  add_arrays(ug->GetPointData(), g->npoint_arrays, g->point_arrays, g->npoints);
  if (crs_text) { /* the model's coordinate reference system, as one string */
    vtkNew<vtkStringArray> crs;
    crs->SetName("CRS");
    crs->InsertNextValue(crs_text);
    ug->GetFieldData()->AddArray(crs);
  }

  vtkNew<vtkXMLUnstructuredGridWriter> w;
  observe(w, obs);
  observe(w->GetExecutive(), obs);
  w->SetFileName(tmp.c_str());
  w->SetInputData(ug);
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  if (largest_array_bytes(g) >= ((int64_t)1 << 31)) w->SetHeaderTypeToUInt64();
  vtkSmartPointer<vtkDataCompressor> comp;
  if (compress == AQ_VTK_LZ4)
    comp = vtkSmartPointer<vtkLZ4DataCompressor>::New();
  else if (compress == AQ_VTK_ZLIB)
    comp = vtkSmartPointer<vtkZLibDataCompressor>::New();
  if (comp) observe(comp, obs);
  w->SetCompressor(comp);
  /* 1 MiB blocks instead of VTK's 32 KiB, and zlib level 1 instead of 5.
   * Measured on 10M extruded hexahedra (regular, repetitive indices): zlib
   * 150 s -> 23 s with a smaller file, LZ4 ~4.5 s -> ~3.3 s, 10% smaller. */
  w->SetBlockSize(1 << 20);
  if (compress == AQ_VTK_ZLIB) w->SetCompressionLevel(1);

  errno = 0;
  int ok = w->Write();
  int err = errno; /* the failing write's reason, if it was the last call */
  unsigned long code = w->GetErrorCode();
  if (ok && code == vtkErrorCode::NoError && !obs->failed) return AQ_OK;
  /* VTK reports a failed stream write as OutOfDiskSpaceError or as the
   * system's errno: name the reason like every other writer (aq_atomic.c) */
  if (code == vtkErrorCode::OutOfDiskSpaceError || code == ENOSPC || code == EDQUOT) {
    if (code == ENOSPC || code == EDQUOT) err = (int)code;
    int why = (err == ENOSPC || err == EDQUOT || err == EIO || err == EFBIG) ? err : ENOSPC;
    return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot write: %s", std::strerror(why));
  }
  aq_status s = code == vtkErrorCode::CannotOpenFileError ? AQ_ERR_IO : AQ_ERR_EXTERNAL;
  /* the executive's "returned failure for request: vtkInformation ..." is a
   * dump of pipeline state, not a reason: the error code says more */
  bool dump = obs->failed && obs->msg.find("returned failure for request") != std::string::npos;
  std::string why = obs->failed && !dump ? one_line(obs->msg)
                                         : std::string(vtkErrorCode::GetStringFromErrorCode(code));
  return aq_diag_set(d, s, path, 0, "VTK could not write the file: %s", why.c_str());
}

/* Copy one VTK data array into a new double array. NULL on OOM. */
double *to_double(vtkDataArray *a) {
  vtkIdType n = a->GetNumberOfTuples() * a->GetNumberOfComponents();
  double *out = static_cast<double *>(std::malloc((size_t)(n > 0 ? n : 1) * sizeof(double)));
  if (!out) return nullptr;
  int nc = a->GetNumberOfComponents();
  for (vtkIdType i = 0; i < n; i++) out[i] = a->GetComponent(i / nc, (int)(i % nc));
  return out;
}

/* Append the numeric arrays of attr to g (is_point tags them). */
aq_status take_arrays(vtkDataSetAttributes *attr, int is_point, aq_vtk_read_grid *g) {
  for (int i = 0; i < attr->GetNumberOfArrays(); i++) {
    vtkDataArray *a = attr->GetArray(i);
    if (!a) continue; /* string or other non-numeric array */
    int k = g->narrays;
    const char *name = a->GetName() ? a->GetName() : "";
    g->array_name[k] = static_cast<char *>(std::malloc(std::strlen(name) + 1));
    g->array_data[k] = to_double(a);
    if (!g->array_name[k] || !g->array_data[k]) {
      std::free(g->array_name[k]);
      std::free(g->array_data[k]);
      return AQ_ERR_NOMEM;
    }
    std::strcpy(g->array_name[k], name);
    g->array_is_point[k] = is_point;
    g->array_ncomp[k] = a->GetNumberOfComponents();
    g->narrays++;
  }
  return AQ_OK;
}

/* Convert the reader's output into g (already zeroed). */
aq_status take_grid(const char *path, vtkUnstructuredGrid *ug, aq_vtk_read_grid *g, aq_diag *d) {
  g->npoints = ug->GetNumberOfPoints();
  g->ncells = ug->GetNumberOfCells();
  vtkCellArray *cells = ug->GetCells();
  vtkIdType nconn = cells ? cells->GetNumberOfConnectivityIds() : 0;
  if (nconn > INT32_MAX || g->ncells >= INT32_MAX)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "grid too large for 32-bit offsets");
  int na = ug->GetCellData()->GetNumberOfArrays() + ug->GetPointData()->GetNumberOfArrays();
  g->xyz = static_cast<double *>(std::malloc((size_t)(3 * g->npoints + 1) * sizeof(double)));
  g->types = static_cast<uint8_t *>(std::malloc((size_t)g->ncells + 1));
  g->offsets = static_cast<int32_t *>(std::malloc((size_t)(g->ncells + 1) * sizeof(int32_t)));
  g->conn = static_cast<int32_t *>(std::malloc((size_t)(nconn + 1) * sizeof(int32_t)));
  g->array_name = static_cast<char **>(std::calloc((size_t)na + 1, sizeof(char *)));
  g->array_is_point = static_cast<int *>(std::calloc((size_t)na + 1, sizeof(int)));
  g->array_ncomp = static_cast<int *>(std::calloc((size_t)na + 1, sizeof(int)));
  g->array_data = static_cast<double **>(std::calloc((size_t)na + 1, sizeof(double *)));
  if (!g->xyz || !g->types || !g->offsets || !g->conn || !g->array_name ||
      !g->array_is_point || !g->array_ncomp || !g->array_data)
    return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory reading the grid");

  for (vtkIdType i = 0; i < g->npoints; i++) ug->GetPoint(i, g->xyz + 3 * i);
  g->offsets[0] = 0;
  if (cells) {
    vtkDataArray *off = cells->GetOffsetsArray();
    vtkDataArray *con = cells->GetConnectivityArray();
    for (vtkIdType c = 0; c <= g->ncells; c++) g->offsets[c] = (int32_t)off->GetComponent(c, 0);
    for (vtkIdType k = 0; k < nconn; k++) g->conn[k] = (int32_t)con->GetComponent(k, 0);
  }
  for (vtkIdType c = 0; c < g->ncells; c++) g->types[c] = (uint8_t)ug->GetCellType(c);

  if (take_arrays(ug->GetCellData(), 0, g) != AQ_OK ||
      take_arrays(ug->GetPointData(), 1, g) != AQ_OK)
    return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory reading the arrays");
  return AQ_OK;
}

/* Read path with VTK into *out. */
aq_status read_grid(const char *path, aq_vtk_read_grid *g, aq_diag *d) {
  vtkNew<aq_vtk_observer> obs;
  vtkNew<vtkXMLUnstructuredGridReader> r;
  observe(r, obs);
  observe(r->GetExecutive(), obs);
  r->SetReaderErrorObserver(obs);
  r->SetParserErrorObserver(obs);
  r->SetFileName(path);
  r->Update();
  if (obs->failed || r->GetErrorCode() != vtkErrorCode::NoError)
    return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "VTK could not read the file: %s",
                       obs->failed ? one_line(obs->msg).c_str()
                                   : vtkErrorCode::GetStringFromErrorCode(r->GetErrorCode()));
  vtkUnstructuredGrid *ug = r->GetOutput();
  if (!ug) return aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "VTK returned no grid");
  return take_grid(path, ug, g, d);
}

} /* namespace */

/* =====================================================================
 * C entry points
 * =================================================================== */
extern "C" aq_status aq_vtk_write(const char *path, const aq_vtk_grid *g,
                                  aq_vtk_compress compress, aq_diag *d) {
  return aq_vtk_write_crs(path, g, nullptr, compress, d);
}

extern "C" aq_status aq_vtk_write_crs(const char *path, const aq_vtk_grid *g, const char *crs,
                                      aq_vtk_compress compress, aq_diag *d) {
  if (!path || !path[0] || !g) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "no path or grid");
  aq_status s = check_grid(path, g, d);
  if (s != AQ_OK) return s;

  /* the temporary file first, as every writer makes it (aq_atomic.h):
   * a clear AQ_ERR_IO when the folder is missing or not writable; VTK
   * then writes to it by name */
  aq_atomic a;
  s = aq_atomic_open(&a, path, d);
  if (s != AQ_OK) return s;
  std::fclose(a.f);
  a.f = nullptr;
  try {
    s = write_grid(path, std::string(a.tmp), g, crs, compress, d);
  } catch (const std::bad_alloc &) {
    s = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory while writing");
  } catch (...) {
    s = aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "VTK threw an exception while writing");
  }
  if (s != AQ_OK) {
    aq_atomic_abort(&a);
    return s;
  }
  return aq_atomic_commit(&a, d);
}

extern "C" aq_status aq_vtk_read(const char *path, aq_vtk_read_grid **out, aq_diag *d) {
  if (!path || !out) return aq_diag_set(d, AQ_ERR_ARG, path, 0, "no path or output");
  *out = nullptr;
  FILE *f = std::fopen(path, "rb");
  if (!f) return aq_diag_set(d, AQ_ERR_IO, path, 0, "cannot open: %s", std::strerror(errno));
  std::fclose(f);

  aq_vtk_read_grid *g = static_cast<aq_vtk_read_grid *>(std::calloc(1, sizeof *g));
  if (!g) return aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory");
  aq_status s;
  try {
    s = read_grid(path, g, d);
  } catch (const std::bad_alloc &) {
    s = aq_diag_set(d, AQ_ERR_NOMEM, path, 0, "out of memory while reading");
  } catch (...) {
    s = aq_diag_set(d, AQ_ERR_EXTERNAL, path, 0, "VTK threw an exception while reading");
  }
  if (s != AQ_OK) {
    aq_vtk_read_grid_destroy(g);
    return s;
  }
  *out = g;
  return AQ_OK;
}
