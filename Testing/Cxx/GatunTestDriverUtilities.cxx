#include "GatunTestDriverUtilities.h"

#include "MeshGenerators.h"

#include <vtkGatunReader.h>
#include <vtkGatunWriter.h>
#include <vtkUnstructuredGrid.h>

#include <sys/stat.h>

namespace gatuntest
{

long long FileSize(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 ? static_cast<long long>(st.st_size) : -1;
}

bool PathExists(const std::string& path)
{
  return FileSize(path) >= 0;
}

WriteResult WriteGatun(vtkUnstructuredGrid* grid, const std::string& path, const WriteOptions& o)
{
  WriteResult r;
  OutputCapture capture;
  vtkNew<vtkGatunWriter> w;
  w->SetInputData(grid);
  w->SetFileName(path.c_str());
  w->SetKeepOriginalOrder(o.KeepOriginalOrder);
  w->SetTetrahedralizeOnWrite(o.TetrahedralizeOnWrite);
  w->SetTryGenericCompressors(o.TryGenericCompressors);
  w->SetNumberOfPieces(o.NumberOfPieces);
  r.ReturnValue = w->Write();
  r.ErrorCode = w->GetErrorCode();
  r.Messages = capture.Text();
  r.Errors = capture.Errors();
  r.Ok = r.ReturnValue == 1 && r.ErrorCode == 0 && r.Errors.empty();
  return r;
}

ReadResult ReadGatun(const std::string& path)
{
  ReadResult r;
  OutputCapture capture;
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  r.ErrorCode = reader->GetErrorCode();
  r.Messages = capture.Text();
  r.Errors = capture.Errors();
  r.Grid = reader->GetOutput();
  r.Ok = r.Errors.empty() && r.ErrorCode == 0 && r.Grid != nullptr;
  return r;
}

vtkSmartPointer<vtkUnstructuredGrid> ObtainMesh(const std::string& kind, const std::string& what,
  const std::string& workDir, bool* skip, std::string* error)
{
  *skip = false;
  if (kind == "--mesh")
  {
    return MakeMesh(what, workDir, error);
  }
  if (kind == "--file")
  {
    return ReadGrid(what, error);
  }
  if (kind == "--combustor")
  {
    bool missing = false;
    auto g = LoadCombustor(what, &missing, error);
    *skip = missing;
    return g;
  }
  *error = "unknown mesh source " + kind;
  return nullptr;
}

} // namespace gatuntest
