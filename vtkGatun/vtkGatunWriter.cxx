#include "vtkGatunWriter.h"

#include "vtkGatunMeshAdapter.h"

#include "vtkDataSetTriangleFilter.h"
#include "vtkErrorCode.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkUnstructuredGrid.h"

#include "gatun/Decoder.h"
#include "gatun/Encoder.h"

#include <filesystem>
#include <system_error>

vtkStandardNewMacro(vtkGatunWriter);

//------------------------------------------------------------------------------
vtkGatunWriter::vtkGatunWriter() = default;

//------------------------------------------------------------------------------
vtkGatunWriter::~vtkGatunWriter()
{
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
vtkUnstructuredGrid* vtkGatunWriter::GetInput()
{
  return vtkUnstructuredGrid::SafeDownCast(this->Superclass::GetInput());
}

//------------------------------------------------------------------------------
vtkUnstructuredGrid* vtkGatunWriter::GetInput(int port)
{
  return vtkUnstructuredGrid::SafeDownCast(this->Superclass::GetInput(port));
}

//------------------------------------------------------------------------------
int vtkGatunWriter::FillInputPortInformation(int, vtkInformation* info)
{
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkUnstructuredGrid");
  return 1;
}

//------------------------------------------------------------------------------
void vtkGatunWriter::Fail(unsigned long code, const std::string& problem)
{
  vtkErrorMacro("Cannot write '" << (this->FileName ? this->FileName : "") << "': " << problem);
  this->SetErrorCode(code);
}

//------------------------------------------------------------------------------
void vtkGatunWriter::WriteData()
{
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName was set; there is nowhere to write the .gtn file.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return;
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = this->PrepareInput(this->GetInput());
  if (grid)
  {
    this->EncodeToFile(grid);
  }
}

//------------------------------------------------------------------------------
// Only a grid with non-tetrahedra is run through the filter, so TetrahedralizeOnWrite never
// alters a grid that could have been stored exactly.
vtkSmartPointer<vtkUnstructuredGrid> vtkGatunWriter::PrepareInput(vtkUnstructuredGrid* input)
{
  if (!input)
  {
    this->Fail(vtkErrorCode::UserError, "the input is not a vtkUnstructuredGrid.");
    return nullptr;
  }
  const long long first = vtkGatunMeshAdapter::FirstNonTetrahedron(input);
  if (first < 0 || !this->TetrahedralizeOnWrite)
  {
    return input; // the adapter reports the offending cell, if any
  }
  vtkWarningMacro("TetrahedralizeOnWrite: '"
    << this->FileName << "' gets a tetrahedralization of the input (first non-tetrahedral cell: "
    << first << "). This is not lossless for the original cells; lower-dimensional cells are "
                "dropped and cell data is copied to each tetrahedron.");
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize;
  tetrahedralize->SetInputData(input);
  tetrahedralize->TetrahedraOnlyOn();
  tetrahedralize->Update();
  vtkSmartPointer<vtkUnstructuredGrid> output = tetrahedralize->GetOutput();
  // Field data is not cell-based; keep it as it was.
  output->GetFieldData()->ShallowCopy(input->GetFieldData());
  return output;
}

//------------------------------------------------------------------------------
bool vtkGatunWriter::EncodeToFile(vtkUnstructuredGrid* grid)
{
  gatun::Mesh mesh;
  std::string problem;
  if (!vtkGatunMeshAdapter::ToMesh(grid, mesh, problem))
  {
    this->Fail(vtkErrorCode::UserError, problem);
    return false;
  }
  gatun::EncoderOptions options;
  options.keepOriginalOrder = this->KeepOriginalOrder;
  options.tryGenericCompressors = this->TryGenericCompressors;
  options.pieces = uint32_t(this->NumberOfPieces);
  options.progress = [this](double fraction) {
    this->UpdateProgress(fraction);
    return !this->GetAbortExecute();
  };
  std::vector<uint8_t> bytes;
  gatun::Status status = gatun::encode(mesh, options, bytes);
  mesh = gatun::Mesh(); // the input copy is no longer needed; give the memory back before I/O
  if (!status)
  {
    this->Fail(vtkGatunMeshAdapter::ErrorCodeFor(status.code()), status.message());
    return false;
  }

  const std::string target = this->FileName;
  const std::string temporary = target + ".tmp";
  status = gatun::writeFile(temporary, bytes);
  std::error_code renameError;
  if (status)
  {
    std::filesystem::rename(temporary, target, renameError);
  }
  if (!status || renameError)
  {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    this->Fail(vtkErrorCode::CannotOpenFileError,
      status ? "renaming '" + temporary + "' to it failed: " + renameError.message() + "."
             : status.message());
    return false;
  }
  this->UpdateProgress(1.0);
  return true;
}

//------------------------------------------------------------------------------
void vtkGatunWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "KeepOriginalOrder: " << (this->KeepOriginalOrder ? "On" : "Off") << "\n";
  os << indent << "TetrahedralizeOnWrite: " << (this->TetrahedralizeOnWrite ? "On" : "Off")
     << "\n";
  os << indent << "NumberOfPieces: " << this->NumberOfPieces << "\n";
  os << indent << "TryGenericCompressors: " << (this->TryGenericCompressors ? "On" : "Off")
     << "\n";
}
