// Gatun tests: writing and reading .gtn through the VTK classes, with errors captured.
#pragma once

#include "GatunTestUtilities.h"

#include <vtkSmartPointer.h>

#include <string>

class vtkUnstructuredGrid;

namespace gatuntest
{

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
