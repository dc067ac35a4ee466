/**
 * @class   vtkGatunReader
 * @brief   read a losslessly compressed tetrahedral mesh (.gtn) into a vtkUnstructuredGrid
 *
 * vtkGatunReader gives back exactly what vtkGatunWriter stored: points, tetrahedra, point, cell
 * and field data and the active attributes. RequestInformation reads only the file's header and
 * metadata and lists the point and cell arrays in PointDataArraySelection and
 * CellDataArraySelection; disabled arrays are not decoded at all. Unnamed arrays cannot be
 * listed and are always read (a file with unnamed arrays is decoded whole when some array is
 * disabled, and the disabled arrays are dropped afterwards).
 *
 * The file is read once per update: the bytes read for RequestInformation are handed to
 * RequestData and released after decoding.
 *
 * The reader handles piece requests the simple way: piece 0 gets the whole mesh, every other
 * piece an empty grid (the codec decodes a mesh as a whole).
 *
 * Errors name the file and the problem, with error codes FileNotFoundError (missing file),
 * CannotOpenFileError (unreadable), FileFormatError (not a .gtn file, or corrupt) and
 * PrematureEndOfFileError (truncated).
 *
 * @sa vtkGatunWriter
 */

#ifndef vtkGatunReader_h
#define vtkGatunReader_h

#include "vtkGatunModule.h" // for export macro
#include "vtkUnstructuredGridAlgorithm.h"

#include <cstdint> // for uint8_t
#include <string>  // for std::string
#include <vector>  // for std::vector

class vtkCallbackCommand;
class vtkDataArraySelection;
namespace gatun
{
struct FileInfo;
}

class VTKGATUN_EXPORT vtkGatunReader : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkGatunReader* New();
  vtkTypeMacro(vtkGatunReader, vtkUnstructuredGridAlgorithm);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Name of the .gtn file to read.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  /**
   * Return 1 if `filename` is a readable .gtn file whose header, section table and metadata are
   * valid, else 0. Does not decode the mesh.
   */
  int CanReadFile(const char* filename);

  ///@{
  /**
   * Which point and cell arrays to decode (all by default). Filled in by UpdateInformation();
   * settings for names that are still in the file survive a change of FileName.
   */
  vtkGetObjectMacro(PointDataArraySelection, vtkDataArraySelection);
  vtkGetObjectMacro(CellDataArraySelection, vtkDataArraySelection);
  ///@}

  ///@{
  /**
   * ParaView-style access to the array selections.
   */
  int GetNumberOfPointArrays();
  const char* GetPointArrayName(int index);
  int GetPointArrayStatus(const char* name);
  void SetPointArrayStatus(const char* name, int status);
  int GetNumberOfCellArrays();
  const char* GetCellArrayName(int index);
  int GetCellArrayStatus(const char* name);
  void SetCellArrayStatus(const char* name, int status);
  ///@}

  ///@{
  /**
   * Figures of the last successful decode: points and tetrahedra decoded, and the decoder's
   * peak working set in bytes (its own state, excluding the output grid).
   */
  vtkGetMacro(LastNumberOfPoints, vtkTypeUInt64);
  vtkGetMacro(LastNumberOfTetrahedra, vtkTypeUInt64);
  vtkGetMacro(LastPeakWorkingSetBytes, vtkTypeUInt64);
  ///@}

protected:
  vtkGatunReader();
  ~vtkGatunReader() override;

  int RequestInformation(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

  char* FileName = nullptr;
  vtkDataArraySelection* PointDataArraySelection = nullptr;
  vtkDataArraySelection* CellDataArraySelection = nullptr;
  vtkTypeUInt64 LastNumberOfPoints = 0;
  vtkTypeUInt64 LastNumberOfTetrahedra = 0;
  vtkTypeUInt64 LastPeakWorkingSetBytes = 0;

private:
  vtkGatunReader(const vtkGatunReader&) = delete;
  void operator=(const vtkGatunReader&) = delete;

  bool ReadBytes();
  bool Fail(unsigned long code, const std::string& problem);
  void UpdateSelections(const gatun::FileInfo& info);
  bool Decode(vtkUnstructuredGrid* output);
  static void SelectionModified(vtkObject*, unsigned long, void* clientData, void*);

  vtkCallbackCommand* SelectionObserver = nullptr;
  bool UpdatingSelections = false;
  bool FileHasUnnamedArrays = false;
  // The file bytes between RequestInformation and RequestData, and which file state they are
  // (name, size, modification time), so a file changed in between is read again.
  std::vector<uint8_t> Bytes;
  std::string BytesKey;
  std::string FileKey() const;
};

#endif
