#include "vtkGatunMeshAdapter.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkCellType.h"
#include "vtkCellTypes.h"
#include "vtkDataArray.h"
#include "vtkErrorCode.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkSmartPointer.h"
#include "vtkStringArray.h"
#include "vtkUnstructuredGrid.h"

#include <algorithm>
#include <cstring>
#include <limits>
#include <sstream>
#include <type_traits>

namespace
{
using gatun::ScalarType;

// The core stores an element type by width and kind only; derive it from the C++ type so every
// VTK type that vtkTemplateMacro knows maps without a hand-written table to get wrong.
template <typename T>
ScalarType GatunTypeOf()
{
  if (std::is_floating_point<T>::value)
  {
    return sizeof(T) == 4 ? ScalarType::Float32 : ScalarType::Float64;
  }
  const bool s = std::is_signed<T>::value;
  switch (sizeof(T))
  {
    case 1:
      return s ? ScalarType::Int8 : ScalarType::UInt8;
    case 2:
      return s ? ScalarType::Int16 : ScalarType::UInt16;
    case 4:
      return s ? ScalarType::Int32 : ScalarType::UInt32;
    default:
      return s ? ScalarType::Int64 : ScalarType::UInt64;
  }
}

bool ToGatunType(int vtkType, ScalarType& out)
{
  switch (vtkType)
  {
    vtkTemplateMacro(out = GatunTypeOf<VTK_TT>(); return true);
    default:
      return false; // VTK_BIT and anything non-numeric
  }
}

int ToVTKType(ScalarType type)
{
  switch (type)
  {
    case ScalarType::Int8:
      return VTK_TYPE_INT8;
    case ScalarType::UInt8:
      return VTK_TYPE_UINT8;
    case ScalarType::Int16:
      return VTK_TYPE_INT16;
    case ScalarType::UInt16:
      return VTK_TYPE_UINT16;
    case ScalarType::Int32:
      return VTK_TYPE_INT32;
    case ScalarType::UInt32:
      return VTK_TYPE_UINT32;
    case ScalarType::Int64:
      return VTK_TYPE_INT64;
    case ScalarType::UInt64:
      return VTK_TYPE_UINT64;
    case ScalarType::Float32:
      return VTK_TYPE_FLOAT32;
    case ScalarType::Float64:
      return VTK_TYPE_FLOAT64;
    case ScalarType::String:
      return VTK_STRING;
  }
  return VTK_VOID;
}

std::string Quoted(const gatun::DataArray& array)
{
  return array.hasName ? "'" + array.name + "'" : std::string("(unnamed)");
}

std::string Quoted(vtkAbstractArray* array)
{
  return array->GetName() ? "'" + std::string(array->GetName()) + "'" : "(unnamed)";
}

// Copy the values of `array` in tuple-major native layout. Arrays with another memory layout
// (e.g. structure-of-arrays) are deep-copied into a standard one first, which is exactly what
// the core expects and costs nothing for the common case.
void CopyValueBytes(vtkDataArray* array, std::vector<uint8_t>& bytes)
{
  vtkSmartPointer<vtkDataArray> aos = array;
  if (!array->HasStandardMemoryLayout())
  {
    aos.TakeReference(vtkDataArray::CreateDataArray(array->GetDataType()));
    aos->DeepCopy(array);
  }
  const size_t size = static_cast<size_t>(aos->GetNumberOfValues()) *
    static_cast<size_t>(aos->GetDataTypeSize());
  bytes.resize(size);
  if (size > 0)
  {
    std::memcpy(bytes.data(), aos->GetVoidPointer(0), size);
  }
}

void CopyComponentNames(vtkAbstractArray* array, gatun::DataArray& out)
{
  out.componentNames.clear();
  if (!array->HasAComponentName())
  {
    return;
  }
  for (int c = 0; c < array->GetNumberOfComponents(); ++c)
  {
    const char* name = array->GetComponentName(c);
    out.componentNames.emplace_back(name ? name : "");
  }
}

// vtkFieldData::AddArray replaces an array of the same name, which would shift the indices the
// active attributes refer to: refuse instead of silently losing an array.
bool AddArrayKeepingIndex(vtkFieldData* fields, vtkAbstractArray* array, const char* where,
  std::string& error)
{
  const int before = fields->GetNumberOfArrays();
  fields->AddArray(array);
  if (fields->GetNumberOfArrays() == before + 1)
  {
    return true;
  }
  error = std::string("The file holds two ") + where + " arrays named " + Quoted(array) +
    "; VTK cannot keep both.";
  return false;
}
} // namespace

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::ArrayToGatun(
  vtkAbstractArray* array, bool allowStrings, gatun::DataArray& out, std::string& error)
{
  out.hasName = array->GetName() != nullptr;
  out.name = out.hasName ? array->GetName() : "";
  out.components = static_cast<uint32_t>(std::max(array->GetNumberOfComponents(), 1));
  CopyComponentNames(array, out);
  out.bytes.clear();
  out.strings.clear();

  vtkDataArray* numeric = vtkDataArray::SafeDownCast(array);
  if (numeric && ToGatunType(numeric->GetDataType(), out.type))
  {
    // The VTK type itself (char vs signed char, long vs long long, vtkIdType) rides along so the
    // reader recreates the same array class.
    out.typeHint = static_cast<uint8_t>(numeric->GetDataType());
    CopyValueBytes(numeric, out.bytes);
    return true;
  }
  vtkStringArray* strings = vtkStringArray::SafeDownCast(array);
  if (strings && allowStrings)
  {
    out.type = ScalarType::String;
    out.strings.reserve(static_cast<size_t>(strings->GetNumberOfValues()));
    for (vtkIdType i = 0; i < strings->GetNumberOfValues(); ++i)
    {
      out.strings.push_back(strings->GetValue(i));
    }
    return true;
  }
  error = std::string("array ") + Quoted(array) + " is a " + array->GetClassName() +
    "; only numeric arrays" + (allowStrings ? " and vtkStringArray" : "") + " can be stored" +
    (allowStrings ? "." : " in point and cell data (strings are allowed in field data).");
  return false;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::AttributesToGatun(vtkDataSetAttributes* attributes, const char* where,
  long long expectedTuples, gatun::AttributeSet& out, std::string& error)
{
  out = gatun::AttributeSet();
  const int count = attributes->GetNumberOfArrays();
  out.arrays.resize(static_cast<size_t>(count));
  for (int i = 0; i < count; ++i)
  {
    vtkAbstractArray* array = attributes->GetAbstractArray(i);
    if (array->GetNumberOfTuples() != expectedTuples)
    {
      error = std::string(where) + " data array " + Quoted(array) + " has " +
        std::to_string(array->GetNumberOfTuples()) + " tuples, but the grid has " +
        std::to_string(expectedTuples) + " " + where + "s.";
      return false;
    }
    if (!ArrayToGatun(array, false, out.arrays[static_cast<size_t>(i)], error))
    {
      error = std::string(where) + " data " + error;
      return false;
    }
  }
  int indices[vtkDataSetAttributes::NUM_ATTRIBUTES];
  attributes->GetAttributeIndices(indices);
  const int kinds = std::min<int>(vtkDataSetAttributes::NUM_ATTRIBUTES, gatun::kAttributeKinds);
  std::copy(indices, indices + kinds, out.active.begin());
  return true;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::FieldDataToGatun(
  vtkFieldData* fields, gatun::Mesh& mesh, std::string& error)
{
  mesh.fieldData.clear();
  if (!fields)
  {
    return true;
  }
  mesh.fieldData.resize(static_cast<size_t>(fields->GetNumberOfArrays()));
  for (int i = 0; i < fields->GetNumberOfArrays(); ++i)
  {
    if (!ArrayToGatun(fields->GetAbstractArray(i), true, mesh.fieldData[i], error))
    {
      error = "field data " + error;
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::PointsToGatun(
  vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error)
{
  mesh.points = gatun::DataArray();
  mesh.points.name = "Points";
  mesh.points.components = 3;
  vtkPoints* points = grid->GetPoints();
  if (!points)
  {
    // An empty grid often has no vtkPoints at all; store it as zero float points.
    return true;
  }
  // Point ids are stored as 32-bit values: ids 0 .. 2^32-1.
  const long long limit = static_cast<long long>(std::numeric_limits<uint32_t>::max()) + 1;
  if (points->GetNumberOfPoints() > limit)
  {
    error = "The grid has " + std::to_string(points->GetNumberOfPoints()) +
      " points; a .gtn file holds at most 2^32 (point ids must fit in 32 bits).";
    return false;
  }
  if (!ArrayToGatun(points->GetData(), false, mesh.points, error))
  {
    error = "The point coordinate " + error;
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
long long vtkGatunMeshAdapter::FirstNonTetrahedron(vtkUnstructuredGrid* grid)
{
  for (vtkIdType i = 0; i < grid->GetNumberOfCells(); ++i)
  {
    if (grid->GetCellType(i) != VTK_TETRA)
    {
      return i;
    }
  }
  return -1;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::CellsToGatun(
  vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error)
{
  mesh.tets.clear();
  const long long bad = FirstNonTetrahedron(grid);
  if (bad >= 0)
  {
    const int type = grid->GetCellType(bad);
    const char* name = vtkCellTypes::GetClassNameFromTypeId(type);
    error = "Cell " + std::to_string(bad) + " is a " + (name ? name : "cell") + " (VTK cell type " +
      std::to_string(type) +
      "); a .gtn file holds only tetrahedra (VTK_TETRA). Tetrahedralize the grid first "
      "(vtkGatunWriter::TetrahedralizeOnWrite, gatun compress --tetrahedralize).";
    return false;
  }
  vtkCellArray* cells = grid->GetCells();
  if (!cells || cells->GetNumberOfCells() == 0)
  {
    return true;
  }
  const vtkIdType pointCount = grid->GetNumberOfPoints();
  mesh.tets.reserve(static_cast<size_t>(cells->GetNumberOfCells()) * 4);
  auto it = vtk::TakeSmartPointer(cells->NewIterator());
  for (it->GoToFirstCell(); !it->IsDoneWithTraversal(); it->GoToNextCell())
  {
    vtkIdType count;
    const vtkIdType* ids;
    it->GetCurrentCell(count, ids);
    for (vtkIdType k = 0; k < count; ++k)
    {
      if (ids[k] < 0 || ids[k] >= pointCount)
      {
        error = "Cell " + std::to_string(it->GetCurrentCellId()) + " refers to point " +
          std::to_string(ids[k]) + ", but the grid has " + std::to_string(pointCount) + " points.";
        return false;
      }
      mesh.tets.push_back(static_cast<uint32_t>(ids[k]));
    }
    if (count != 4)
    {
      error = "Tetrahedron " + std::to_string(it->GetCurrentCellId()) + " has " +
        std::to_string(count) + " point ids instead of 4.";
      return false;
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::ToMesh(vtkUnstructuredGrid* grid, gatun::Mesh& mesh, std::string& error)
{
  mesh = gatun::Mesh();
  if (!grid)
  {
    error = "There is no input grid.";
    return false;
  }
  return PointsToGatun(grid, mesh, error) && CellsToGatun(grid, mesh, error) &&
    AttributesToGatun(grid->GetPointData(), "point", grid->GetNumberOfPoints(), mesh.pointData,
      error) &&
    AttributesToGatun(grid->GetCellData(), "cell", grid->GetNumberOfCells(), mesh.cellData,
      error) &&
    FieldDataToGatun(grid->GetFieldData(), mesh, error);
}

//------------------------------------------------------------------------------
vtkAbstractArray* vtkGatunMeshAdapter::ArrayFromGatun(
  const gatun::DataArray& in, bool isIds, std::string& error)
{
  // The format has one 64-bit signed type. VTK requires global ids to be a vtkIdTypeArray, and
  // pedigree ids normally are; every other 64-bit array becomes vtkTypeInt64Array.
  const bool idType = isIds && in.type == ScalarType::Int64 && sizeof(vtkIdType) == 8;
  int vtkType = idType ? VTK_ID_TYPE : ToVTKType(in.type);
  // Files written from VTK name the exact VTK type; use it when it agrees with the stored one.
  ScalarType hinted;
  if (in.typeHint != 0 && ToGatunType(in.typeHint, hinted) && hinted == in.type)
  {
    vtkType = in.typeHint;
  }
  vtkAbstractArray* out = vtkAbstractArray::CreateArray(vtkType);
  vtkDataArray* numeric = vtkDataArray::SafeDownCast(out);
  if (!out || (in.type != ScalarType::String && !numeric) ||
    (numeric && in.bytes.size() % (scalarSize(in.type) * std::max<uint32_t>(in.components, 1))))
  {
    error = "Array " + Quoted(in) + " has an invalid type or size.";
    if (out)
    {
      out->Delete();
    }
    return nullptr;
  }
  out->SetName(in.hasName ? in.name.c_str() : nullptr);
  out->SetNumberOfComponents(static_cast<int>(std::max<uint32_t>(in.components, 1)));
  out->SetNumberOfTuples(static_cast<vtkIdType>(in.tupleCount()));
  if (numeric && !in.bytes.empty())
  {
    std::memcpy(numeric->GetVoidPointer(0), in.bytes.data(), in.bytes.size());
  }
  vtkStringArray* strings = vtkStringArray::SafeDownCast(out);
  for (size_t i = 0; strings && i < in.strings.size(); ++i)
  {
    strings->SetValue(static_cast<vtkIdType>(i), in.strings[i]);
  }
  for (size_t c = 0; c < in.componentNames.size(); ++c)
  {
    if (!in.componentNames[c].empty())
    {
      out->SetComponentName(static_cast<vtkIdType>(c), in.componentNames[c].c_str());
    }
  }
  return out;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::AttributesFromGatun(const gatun::AttributeSet& in, const char* where,
  vtkDataSetAttributes* attributes, std::string& error)
{
  attributes->Initialize();
  for (size_t i = 0; i < in.arrays.size(); ++i)
  {
    const int index = static_cast<int>(i);
    const bool isIds = in.active[vtkDataSetAttributes::GLOBALIDS] == index ||
      in.active[vtkDataSetAttributes::PEDIGREEIDS] == index;
    auto out = vtk::TakeSmartPointer(ArrayFromGatun(in.arrays[i], isIds, error));
    if (!out || !AddArrayKeepingIndex(attributes, out, where, error))
    {
      return false;
    }
  }
  const int kinds = std::min<int>(vtkDataSetAttributes::NUM_ATTRIBUTES, gatun::kAttributeKinds);
  for (int kind = 0; kind < kinds; ++kind)
  {
    const int index = in.active[static_cast<size_t>(kind)];
    if (index >= 0 && index < attributes->GetNumberOfArrays())
    {
      attributes->SetActiveAttribute(index, kind);
    }
  }
  return true;
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::PointsFromGatun(
  const gatun::Mesh& mesh, vtkUnstructuredGrid* grid, std::string& error)
{
  if (mesh.points.components != 3 || mesh.points.type == ScalarType::String)
  {
    error = "The point coordinates must be numeric with 3 components.";
    return false;
  }
  auto coordinates = vtk::TakeSmartPointer(ArrayFromGatun(mesh.points, false, error));
  if (!coordinates)
  {
    return false;
  }
  vtkNew<vtkPoints> points;
  points->SetData(vtkDataArray::SafeDownCast(coordinates));
  grid->SetPoints(points);
  return true;
}

//------------------------------------------------------------------------------
void vtkGatunMeshAdapter::CellsFromGatun(const gatun::Mesh& mesh, vtkUnstructuredGrid* grid)
{
  const vtkIdType count = static_cast<vtkIdType>(mesh.tetCount());
  vtkNew<vtkIdTypeArray> offsets;
  offsets->SetNumberOfValues(count + 1);
  for (vtkIdType i = 0; i <= count; ++i)
  {
    offsets->SetValue(i, 4 * i);
  }
  vtkNew<vtkIdTypeArray> connectivity;
  connectivity->SetNumberOfValues(4 * count);
  std::copy(mesh.tets.begin(), mesh.tets.begin() + 4 * count, connectivity->GetPointer(0));
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  grid->SetCells(VTK_TETRA, cells);
}

//------------------------------------------------------------------------------
bool vtkGatunMeshAdapter::FromMesh(
  const gatun::Mesh& mesh, vtkUnstructuredGrid* grid, std::string& error)
{
  grid->Initialize();
  if (!PointsFromGatun(mesh, grid, error))
  {
    return false;
  }
  CellsFromGatun(mesh, grid);
  if (!AttributesFromGatun(mesh.pointData, "point", grid->GetPointData(), error) ||
    !AttributesFromGatun(mesh.cellData, "cell", grid->GetCellData(), error))
  {
    return false;
  }
  vtkNew<vtkFieldData> fields;
  for (const gatun::DataArray& array : mesh.fieldData)
  {
    auto out = vtk::TakeSmartPointer(ArrayFromGatun(array, false, error));
    if (!out || !AddArrayKeepingIndex(fields, out, "field", error))
    {
      return false;
    }
  }
  grid->SetFieldData(fields);
  return true;
}

//------------------------------------------------------------------------------
unsigned long vtkGatunMeshAdapter::ErrorCodeFor(gatun::StatusCode code)
{
  switch (code)
  {
    case gatun::StatusCode::Ok:
      return vtkErrorCode::NoError;
    case gatun::StatusCode::Corrupt:
      return vtkErrorCode::FileFormatError;
    case gatun::StatusCode::Truncated:
      return vtkErrorCode::PrematureEndOfFileError;
    case gatun::StatusCode::IoError:
      return vtkErrorCode::CannotOpenFileError;
    case gatun::StatusCode::InvalidArgument:
    case gatun::StatusCode::Unsupported:
      // The input, not the file, is at fault; VTK has no code of its own for that.
      return vtkErrorCode::UserError;
  }
  return vtkErrorCode::UnknownError;
}
