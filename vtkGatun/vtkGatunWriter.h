/**
 * @class   vtkGatunWriter
 * @brief   write a tetrahedral vtkUnstructuredGrid to a losslessly compressed .gtn file
 *
 * vtkGatunWriter stores the points, the tetrahedra, every numeric point and cell array, the
 * active attributes and the field data of its input so that vtkGatunReader gives back the same
 * bits. The input must consist of VTK_TETRA cells only; anything else is an error naming the
 * first offending cell, unless TetrahedralizeOnWrite is on.
 *
 * The file is written to FileName + ".tmp" and renamed over FileName only when complete, so a
 * failed or cancelled write never leaves a partial .gtn behind (nor destroys an older file).
 *
 * Errors are reported with vtkErrorMacro and an error code: NoFileNameError,
 * CannotOpenFileError (the file system refused), UserError (the input cannot be stored, e.g. a
 * hexahedron or a string point array; the message says which).
 *
 * @sa vtkGatunReader
 */

#ifndef vtkGatunWriter_h
#define vtkGatunWriter_h

#include "vtkGatunModule.h" // for export macro
#include "vtkSmartPointer.h" // for vtkSmartPointer
#include "vtkWriter.h"

#include <string> // for std::string

class vtkUnstructuredGrid;

class VTKGATUN_EXPORT vtkGatunWriter : public vtkWriter
{
public:
  static vtkGatunWriter* New();
  vtkTypeMacro(vtkGatunWriter, vtkWriter);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  ///@{
  /**
   * Name of the .gtn file to write.
   */
  vtkSetStringMacro(FileName);
  vtkGetStringMacro(FileName);
  ///@}

  ///@{
  /**
   * Store what it takes to restore the original point order, cell order and per-cell vertex
   * order (default on). Off makes the file smaller; points and cells then come back in the
   * codec's order, with every value still bit-exact for its point or cell.
   */
  vtkSetMacro(KeepOriginalOrder, bool);
  vtkGetMacro(KeepOriginalOrder, bool);
  vtkBooleanMacro(KeepOriginalOrder, bool);
  ///@}

  ///@{
  /**
   * Split non-tetrahedral cells into tetrahedra (vtkDataSetTriangleFilter) before writing
   * (default off). This is NOT lossless for the original cells: the file holds the
   * tetrahedralization, cell data is repeated per tetrahedron, and cells of dimension below 3
   * are dropped. A grid of tetrahedra only is written unchanged either way.
   */
  vtkSetMacro(TetrahedralizeOnWrite, bool);
  vtkGetMacro(TetrahedralizeOnWrite, bool);
  vtkBooleanMacro(TetrahedralizeOnWrite, bool);
  ///@}

  ///@{
  /**
   * Also try byte-shuffled zstd and lzma on every array and keep the smallest coding per
   * array (default on). Off writes faster and may be larger.
   */
  vtkSetMacro(TryGenericCompressors, bool);
  vtkGetMacro(TryGenericCompressors, bool);
  vtkBooleanMacro(TryGenericCompressors, bool);
  ///@}

  ///@{
  /**
   * Split the mesh into this many spatially compact pieces (recursive bisection of the
   * tetrahedron centroids), each coded independently (default 1: one piece, a version-1
   * file). Pieces let vtkGatunReader decode on all cores at once and give each process of a
   * parallel ParaView its own share; they cost a little size (points on the cuts are stored by
   * every piece that uses them). At most 32768, and never more than the tetrahedra.
   */
  vtkSetClampMacro(NumberOfPieces, int, 1, 32768);
  vtkGetMacro(NumberOfPieces, int);
  ///@}

  ///@{
  /**
   * The input of this writer.
   */
  vtkUnstructuredGrid* GetInput();
  vtkUnstructuredGrid* GetInput(int port);
  ///@}

protected:
  vtkGatunWriter();
  ~vtkGatunWriter() override;

  void WriteData() override;
  int FillInputPortInformation(int port, vtkInformation* info) override;

  char* FileName = nullptr;
  bool KeepOriginalOrder = true;
  bool TetrahedralizeOnWrite = false;
  bool TryGenericCompressors = true;
  int NumberOfPieces = 1;

private:
  vtkGatunWriter(const vtkGatunWriter&) = delete;
  void operator=(const vtkGatunWriter&) = delete;

  vtkSmartPointer<vtkUnstructuredGrid> PrepareInput(vtkUnstructuredGrid* input);
  bool EncodeToFile(vtkUnstructuredGrid* grid);
  void Fail(unsigned long code, const std::string& problem);
};

#endif
