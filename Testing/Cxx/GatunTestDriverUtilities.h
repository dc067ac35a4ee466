// Gatun tests: writing and reading .gtn through the VTK classes, with errors captured.
#pragma once

#include "GatunTestUtilities.h"

#include <vtkCallbackCommand.h>
#include <vtkNew.h>
#include <vtkSmartPointer.h>

#include <string>
#include <vector>

class vtkObject;
class vtkUnstructuredGrid;

namespace gatuntest
{

/// One assertion of a test driver. A failed one is counted (CheckFailures()) and printed as
/// "FAIL: what" on stderr; after PrintEveryCheck(), every check is printed on stdout as
/// "  ok:   what" or "  FAIL: what". Returns ok.
bool Check(bool ok, const std::string& what);

/// How many Check()s have failed so far in this process.
int CheckFailures();

/// From now on Check() prints the checks that pass too, all on stdout (the rendering drivers).
void PrintEveryCheck();

/// Collects the messages of the errors (and with WatchWithWarnings, the warnings) that the
/// watched objects report through their events (once it is gone, they are no longer collected).
class ErrorLog
{
public:
  std::vector<std::string> Messages;

  ErrorLog();
  ~ErrorLog();
  ErrorLog(const ErrorLog&) = delete;
  ErrorLog& operator=(const ErrorLog&) = delete;
  void Watch(vtkObject* o);             // vtkCommand::ErrorEvent
  void WatchWithWarnings(vtkObject* o); // ErrorEvent and WarningEvent
  std::string All() const;              // the messages, each followed by " | "

private:
  vtkNew<vtkCallbackCommand> Command;
};

struct WriteOptions
{
  bool KeepOriginalOrder = true;
  bool TetrahedralizeOnWrite = false;
  bool TryGenericCompressors = true;
  int NumberOfPieces = 1;
};

struct WriteResult
{
  bool Ok = false;            // Write() returned 1, error code 0 and no error was reported
  int ReturnValue = 0;        // what Write() returned
  unsigned long ErrorCode = 0;
  std::string Messages;       // everything VTK printed during the write
  std::string Errors;         // the errors among them
};

WriteResult WriteGatun(vtkUnstructuredGrid* grid, const std::string& path, const WriteOptions& o);

struct ReadResult
{
  bool Ok = false; // no error reported and an output grid
  unsigned long ErrorCode = 0;
  std::string Messages; // everything VTK printed
  std::string Errors;   // the errors among them
  vtkSmartPointer<vtkUnstructuredGrid> Grid;
};

ReadResult ReadGatun(const std::string& path);

/// Obtain the mesh a test was asked for: `--mesh NAME` (generated in memory), `--file PATH`
/// (.vtu/.vtk) or `--combustor DIR`. Sets `skip` when the combustor data is missing.
vtkSmartPointer<vtkUnstructuredGrid> ObtainMesh(const std::string& kind, const std::string& what,
  const std::string& workDir, bool* skip, std::string* error);

long long FileSize(const std::string& path);
bool PathExists(const std::string& path);

} // namespace gatuntest
