/* aq_gdal.h -- GDAL's C API, loaded on first use.
 *
 * GDAL and the ~90 shared libraries it pulls in cost a run about 0.06 s of
 * CPU (0.1 s and more of wall time on a loaded machine) to load and
 * relocate at start, before main: more than the whole 2D mesh of a small
 * model.  Most runs need no GDAL (it reads rasters, interprets a `crs`,
 * and imports GIS data), so it is opened with dlopen() only when one of
 * those asks for it, and its functions are called through a table filled
 * once by dlsym().
 *
 * Use: include this header instead of GDAL's own (it includes them), call
 * aq_gdal_load() at the start of every function that reaches GDAL, and
 * call GDAL by its own names: each name used is redefined below to the
 * table's entry.  A name not in AQ_GDAL_FUNCTIONS fails to link (the
 * program no longer links GDAL), so none is missed.
 *
 * State: the table is the library's one process-wide object, written once
 * under pthread_once and read-only after; the GDAL library stays loaded
 * until the process ends (GDAL keeps state of its own: its drivers).
 */
#ifndef AQ_GDAL_H
#define AQ_GDAL_H

#include <cpl_conv.h>
#include <cpl_error.h>
#include <gdal.h>
#include <gdal_utils.h>
#include <ogr_api.h>
#include <ogr_srs_api.h>

#include "aq_status.h"

/* Every GDAL function aqmesh calls (CPLFree is GDAL's macro for VSIFree). */
#define AQ_GDAL_FUNCTIONS(X) \
  X(GDALAllRegister) \
  X(GDALOpen) \
  X(GDALOpenEx) \
  X(GDALClose) \
  X(GDALGetRasterXSize) \
  X(GDALGetRasterYSize) \
  X(GDALGetRasterCount) \
  X(GDALGetGeoTransform) \
  X(GDALInvGeoTransform) \
  X(GDALGetRasterBand) \
  X(GDALGetRasterNoDataValue) \
  X(GDALGetRasterDataType) \
  X(GDALRasterIO) \
  X(GDALGetProjectionRef) \
  X(GDALDatasetGetLayerCount) \
  X(GDALDatasetGetLayerByName) \
  X(GDALDatasetGetLayer) \
  X(GDALWarpAppOptionsNew) \
  X(GDALWarpAppOptionsFree) \
  X(GDALWarp) \
  X(CPLPushErrorHandler) \
  X(CPLPopErrorHandler) \
  X(CPLGetLastErrorMsg) \
  X(CPLErrorReset) \
  X(CPLQuietErrorHandler) \
  X(VSIFree) \
  X(OSRNewSpatialReference) \
  X(OSRDestroySpatialReference) \
  X(OSRSetFromUserInput) \
  X(OSRGetName) \
  X(OSRIsSame) \
  X(OSRGetAuthorityCode) \
  X(OSRGetAuthorityName) \
  X(OSRSetAxisMappingStrategy) \
  X(OSRIsGeographic) \
  X(OSRExportToWkt) \
  X(OSRExportToWktEx) \
  X(OSRAutoIdentifyEPSG) \
  X(OSRClone) \
  X(OCTNewCoordinateTransformation) \
  X(OCTDestroyCoordinateTransformation) \
  X(OGR_G_GetY) \
  X(OGR_G_GetX) \
  X(OGR_G_GetGeometryType) \
  X(OGR_G_GetGeometryRef) \
  X(OGR_G_GetGeometryCount) \
  X(OGR_G_DestroyGeometry) \
  X(OGR_G_GetPointCount) \
  X(OGR_G_Transform) \
  X(OGR_G_GetLinearGeometry) \
  X(OGR_G_Clone) \
  X(OGR_GT_IsNonLinear) \
  X(OGR_GT_Flatten) \
  X(OGRGeometryTypeToName) \
  X(OGR_L_ResetReading) \
  X(OGR_L_GetNextFeature) \
  X(OGR_L_GetSpatialRef) \
  X(OGR_L_GetName) \
  X(OGR_L_GetLayerDefn) \
  X(OGR_F_GetFID) \
  X(OGR_F_Destroy) \
  X(OGR_F_IsFieldSetAndNotNull) \
  X(OGR_F_GetGeometryRef) \
  X(OGR_F_GetFieldAsString) \
  X(OGR_F_GetFieldAsInteger) \
  X(OGR_F_GetFieldAsDouble) \
  X(OGR_FD_GetFieldIndex)

typedef struct aq_gdal_api {
#define AQ_GDAL_FIELD(f) __typeof__(f) *f;
  AQ_GDAL_FUNCTIONS(AQ_GDAL_FIELD)
#undef AQ_GDAL_FIELD
} aq_gdal_api;

/* Open GDAL (once per process; later calls return the first result) and
 * register its drivers.  AQ_ERR_UNAVAILABLE, with d naming the library
 * and the loader's reason, if it cannot be opened or lacks a function. */
aq_status aq_gdal_load(aq_diag *d);

/* The table; only valid after aq_gdal_load() returned AQ_OK. */
const aq_gdal_api *aq_gdal_api_table(void);

#ifndef AQ_GDAL_LOADER
#define GDALAllRegister (aq_gdal_api_table()->GDALAllRegister)
#define GDALOpen (aq_gdal_api_table()->GDALOpen)
#define GDALOpenEx (aq_gdal_api_table()->GDALOpenEx)
#define GDALClose (aq_gdal_api_table()->GDALClose)
#define GDALGetRasterXSize (aq_gdal_api_table()->GDALGetRasterXSize)
#define GDALGetRasterYSize (aq_gdal_api_table()->GDALGetRasterYSize)
#define GDALGetRasterCount (aq_gdal_api_table()->GDALGetRasterCount)
#define GDALGetGeoTransform (aq_gdal_api_table()->GDALGetGeoTransform)
#define GDALInvGeoTransform (aq_gdal_api_table()->GDALInvGeoTransform)
#define GDALGetRasterBand (aq_gdal_api_table()->GDALGetRasterBand)
#define GDALGetRasterNoDataValue (aq_gdal_api_table()->GDALGetRasterNoDataValue)
#define GDALGetRasterDataType (aq_gdal_api_table()->GDALGetRasterDataType)
#define GDALRasterIO (aq_gdal_api_table()->GDALRasterIO)
#define GDALGetProjectionRef (aq_gdal_api_table()->GDALGetProjectionRef)
#define GDALDatasetGetLayerCount (aq_gdal_api_table()->GDALDatasetGetLayerCount)
#define GDALDatasetGetLayerByName (aq_gdal_api_table()->GDALDatasetGetLayerByName)
#define GDALDatasetGetLayer (aq_gdal_api_table()->GDALDatasetGetLayer)
#define GDALWarpAppOptionsNew (aq_gdal_api_table()->GDALWarpAppOptionsNew)
#define GDALWarpAppOptionsFree (aq_gdal_api_table()->GDALWarpAppOptionsFree)
#define GDALWarp (aq_gdal_api_table()->GDALWarp)
#define CPLPushErrorHandler (aq_gdal_api_table()->CPLPushErrorHandler)
#define CPLPopErrorHandler (aq_gdal_api_table()->CPLPopErrorHandler)
#define CPLGetLastErrorMsg (aq_gdal_api_table()->CPLGetLastErrorMsg)
#define CPLErrorReset (aq_gdal_api_table()->CPLErrorReset)
#define CPLQuietErrorHandler (aq_gdal_api_table()->CPLQuietErrorHandler)
#define VSIFree (aq_gdal_api_table()->VSIFree)
#define OSRNewSpatialReference (aq_gdal_api_table()->OSRNewSpatialReference)
#define OSRDestroySpatialReference (aq_gdal_api_table()->OSRDestroySpatialReference)
#define OSRSetFromUserInput (aq_gdal_api_table()->OSRSetFromUserInput)
#define OSRGetName (aq_gdal_api_table()->OSRGetName)
#define OSRIsSame (aq_gdal_api_table()->OSRIsSame)
#define OSRGetAuthorityCode (aq_gdal_api_table()->OSRGetAuthorityCode)
#define OSRGetAuthorityName (aq_gdal_api_table()->OSRGetAuthorityName)
#define OSRSetAxisMappingStrategy (aq_gdal_api_table()->OSRSetAxisMappingStrategy)
#define OSRIsGeographic (aq_gdal_api_table()->OSRIsGeographic)
#define OSRExportToWkt (aq_gdal_api_table()->OSRExportToWkt)
#define OSRExportToWktEx (aq_gdal_api_table()->OSRExportToWktEx)
#define OSRAutoIdentifyEPSG (aq_gdal_api_table()->OSRAutoIdentifyEPSG)
#define OSRClone (aq_gdal_api_table()->OSRClone)
#define OCTNewCoordinateTransformation (aq_gdal_api_table()->OCTNewCoordinateTransformation)
#define OCTDestroyCoordinateTransformation (aq_gdal_api_table()->OCTDestroyCoordinateTransformation)
#define OGR_G_GetY (aq_gdal_api_table()->OGR_G_GetY)
#define OGR_G_GetX (aq_gdal_api_table()->OGR_G_GetX)
#define OGR_G_GetGeometryType (aq_gdal_api_table()->OGR_G_GetGeometryType)
#define OGR_G_GetGeometryRef (aq_gdal_api_table()->OGR_G_GetGeometryRef)
#define OGR_G_GetGeometryCount (aq_gdal_api_table()->OGR_G_GetGeometryCount)
#define OGR_G_DestroyGeometry (aq_gdal_api_table()->OGR_G_DestroyGeometry)
#define OGR_G_GetPointCount (aq_gdal_api_table()->OGR_G_GetPointCount)
#define OGR_G_Transform (aq_gdal_api_table()->OGR_G_Transform)
#define OGR_G_GetLinearGeometry (aq_gdal_api_table()->OGR_G_GetLinearGeometry)
#define OGR_G_Clone (aq_gdal_api_table()->OGR_G_Clone)
#define OGR_GT_IsNonLinear (aq_gdal_api_table()->OGR_GT_IsNonLinear)
#define OGR_GT_Flatten (aq_gdal_api_table()->OGR_GT_Flatten)
#define OGRGeometryTypeToName (aq_gdal_api_table()->OGRGeometryTypeToName)
#define OGR_L_ResetReading (aq_gdal_api_table()->OGR_L_ResetReading)
#define OGR_L_GetNextFeature (aq_gdal_api_table()->OGR_L_GetNextFeature)
#define OGR_L_GetSpatialRef (aq_gdal_api_table()->OGR_L_GetSpatialRef)
#define OGR_L_GetName (aq_gdal_api_table()->OGR_L_GetName)
#define OGR_L_GetLayerDefn (aq_gdal_api_table()->OGR_L_GetLayerDefn)
#define OGR_F_GetFID (aq_gdal_api_table()->OGR_F_GetFID)
#define OGR_F_Destroy (aq_gdal_api_table()->OGR_F_Destroy)
#define OGR_F_IsFieldSetAndNotNull (aq_gdal_api_table()->OGR_F_IsFieldSetAndNotNull)
#define OGR_F_GetGeometryRef (aq_gdal_api_table()->OGR_F_GetGeometryRef)
#define OGR_F_GetFieldAsString (aq_gdal_api_table()->OGR_F_GetFieldAsString)
#define OGR_F_GetFieldAsInteger (aq_gdal_api_table()->OGR_F_GetFieldAsInteger)
#define OGR_F_GetFieldAsDouble (aq_gdal_api_table()->OGR_F_GetFieldAsDouble)
#define OGR_FD_GetFieldIndex (aq_gdal_api_table()->OGR_FD_GetFieldIndex)
#endif

#endif /* AQ_GDAL_H */
