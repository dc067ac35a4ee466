#include "GatunTestDriverUtilities.h"

#include "MeshGenerators.h"

#include <vtkCommand.h>
#include <vtkGatunReader.h>
#include <vtkGatunWriter.h>
#include <vtkObject.h>
#include <vtkUnstructuredGrid.h>

#include <iostream>
#include <sys/stat.h>

namespace gatuntest
{

namespace
{
int Failures = 0;
bool EveryCheck = false;
}

bool Check(bool ok, const std::string& what)
{
  Failures += ok ? 0 : 1;
  if (EveryCheck)
  {
    std::cout << (ok ? "  ok:   " : "  FAIL: ") << what << "\n";
  }
  else if (!ok)
  {
    std::cerr << "FAIL: " << what << "\n";
  }
  return ok;
}

int CheckFailures()
{
  return Failures;
}

void PrintEveryCheck()
{
  EveryCheck = true;
}

ErrorLog::ErrorLog()
{
  Command->SetClientData(this);
  Command->SetCallback([](vtkObject*, unsigned long, void* self, void* data) {
    if (self)
    {
      static_cast<ErrorLog*>(self)->Messages.push_back(data ? static_cast<const char*>(data) : "");
    }
  });
}

ErrorLog::~ErrorLog()
{
  // The watched objects hold the command and may outlive the log.
  Command->SetClientData(nullptr);
}

void ErrorLog::Watch(vtkObject* o)
{
  o->AddObserver(vtkCommand::ErrorEvent, Command);
}

void ErrorLog::WatchWithWarnings(vtkObject* o)
{
  o->AddObserver(vtkCommand::ErrorEvent, Command);
  o->AddObserver(vtkCommand::WarningEvent, Command);
}

std::string ErrorLog::All() const
{
  std::string s;
  for (const std::string& m : Messages)
  {
    s += m + " | ";
  }
  return s;
}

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
