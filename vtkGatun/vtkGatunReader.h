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
 * Streaming-only output: for a consumer that renders straight from the file
 * (vtkGatunStreamingRayCaster), a full vtkUnstructuredGrid would be a second, uncompressed copy
 * of the mesh that nobody reads. With StreamingOnly on, or when the request asks for it with
 * STREAMING_ONLY() (set by downstream in REQUEST_UPDATE_EXTENT, as ParaView's "Gatun Volume"
 * representation does), piece 0 (each process's share, for a multi-piece file) gets a light
 * stand-in instead: the points and the selected
 * point arrays (so bounds, outlines, camera resets and colour-map ranges still work), no cells
 * and no cell arrays, the file's field data, and two field arrays that survive shallow copies
 * and ParaView's data delivery: GetStreamFileArrayName() (a vtkStringArray with the file's
 * absolute path) and GetStreamTetrahedraArrayName() (the number of tetrahedra in the file).
 * For a multi-piece file each process's stand-in holds its share's points and a third array,
 * GetStreamPiecesArrayName(), listing the share's pieces.
 * vtkGatunStreamingRayCaster recognizes such an input and streams that file. The request is a
 * vtkInformationIntegerRequestKey: the reader executes again whenever the requested mode
 * differs from the one its output was made in.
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
class vtkFieldData;
class vtkInformationIntegerKey;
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
   * Return 1 if `filename` is a readable file that starts as a .gtn file of a version this
   * reader reads (magic bytes and major version; only those 12 bytes are read), else 0. A
   * damaged .gtn file gives 1: reading it reports the damage, naming the file.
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
   * Produce the streaming-only stand-in (see the class description) instead of the mesh,
   * whatever the request says. Default off.
   */
  vtkSetMacro(StreamingOnly, vtkTypeBool);
  vtkGetMacro(StreamingOnly, vtkTypeBool);
  vtkBooleanMacro(StreamingOnly, vtkTypeBool);
  ///@}

  /**
   * Request key (integer, 0 or 1): downstream sets it to 1 in REQUEST_UPDATE_EXTENT to ask for
   * the streaming-only stand-in, 0 for the mesh. Copied upstream through filters like
   * UPDATE_PIECE_NUMBER.
   */
  static vtkInformationIntegerKey* STREAMING_ONLY();

  ///@{
  /**
   * Some consumer of the output needs the cells (default off). The output's data is shared by
   * all its consumers, so while this is on a STREAMING_ONLY() request gives the mesh too: set
   * it when a filter that works on cells is connected to a reader whose stand-in a renderer
   * asked for (ParaView's plugin does, from the reader proxy's consumers).
   */
  vtkSetMacro(ConsumersNeedMesh, vtkTypeBool);
  vtkGetMacro(ConsumersNeedMesh, vtkTypeBool);
  vtkBooleanMacro(ConsumersNeedMesh, vtkTypeBool);
  ///@}

  /**
   * Whether the last RequestData produced the streaming-only stand-in.
   */
  vtkGetMacro(LastOutputWasStreamingOnly, vtkTypeBool);

  ///@{
  /**
   * Names of the field arrays that mark a streaming-only stand-in: the file to stream (a
   * vtkStringArray, one value) and the file's number of tetrahedra (a vtkTypeInt64Array).
   */
  static const char* GetStreamFileArrayName() { return "GatunStreamFile"; }
  static const char* GetStreamTetrahedraArrayName() { return "GatunStreamTetrahedra"; }
  /// Multi-piece files only: the pieces of this process's share (vtkTypeUInt32Array).
  static const char* GetStreamPiecesArrayName() { return "GatunStreamPieces"; }
  ///@}

  /**
   * The file a streaming-only stand-in names, or nullptr when `data` is none.
   */
  static const char* GetStreamFileName(vtkDataObject* data);

  /**
   * Add the stand-in's field arrays (the file, its tetrahedra, this process's pieces) to
   * `data`, a copy of the mesh this reader last gave, so that a renderer streams the file
   * instead of encoding the mesh. Only for a consumer that knows `data` is that output,
   * unmodified (ParaView's Gatun Volume when another consumer made the reader give the mesh):
   * a filter's output must never carry them. False when the last execution decoded nothing on
   * this process (a piece past a one-piece file's first, or an error).
   */
  bool AddStreamMarkerTo(vtkDataObject* data);

  ///@{
  /**
   * Figures of the last successful decode: points and tetrahedra decoded, and the decoder's
   * peak working set in bytes (its own state, excluding the output grid).
   */
  vtkGetMacro(LastNumberOfPoints, vtkTypeUInt64);
  vtkGetMacro(LastNumberOfTetrahedra, vtkTypeUInt64);
  vtkGetMacro(LastPeakWorkingSetBytes, vtkTypeUInt64);
  ///@}

  /**
   * Pieces in the file (1 for a version-1 file; vtkGatunWriter::NumberOfPieces), known after
   * UpdateInformation(). With P processes asking for pieces (UPDATE_PIECE_NUMBER,
   * UPDATE_NUMBER_OF_PIECES), each decodes only its share: a contiguous run of the file's
   * bisection order, so a share is spatially compact. A one-piece file goes whole to piece 0.
   * Pieces of one share decode on vtkSMPTools::GetEstimatedNumberOfThreads() threads.
   */
  vtkGetMacro(NumberOfFilePieces, int);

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
  vtkTypeBool StreamingOnly = 0;
  vtkTypeBool ConsumersNeedMesh = 0;
  vtkTypeBool LastOutputWasStreamingOnly = 0;
  int NumberOfFilePieces = 1;

private:
  vtkGatunReader(const vtkGatunReader&) = delete;
  void operator=(const vtkGatunReader&) = delete;

  bool ReadBytes();
  bool Fail(unsigned long code, const std::string& problem);
  void UpdateSelections(const gatun::FileInfo& info);
  bool Decode(vtkUnstructuredGrid* output, bool streamingOnly, int piece, int numberOfPieces);
  void AddStreamMarker(vtkFieldData* fields, const std::string& fileName, uint64_t tets,
    const std::vector<uint32_t>& share) const;
  static void SelectionModified(vtkObject*, unsigned long, void* clientData, void*);

  vtkCallbackCommand* SelectionObserver = nullptr;
  bool UpdatingSelections = false;
  bool FileHasUnnamedArrays = false;
  // The file bytes between RequestInformation and RequestData, and which file state they are
  // (name, size, modification time), so a file changed in between is read again.
  std::vector<uint8_t> Bytes;
  // What the last execution decoded on this process, for AddStreamMarkerTo().
  bool LastOutputDecoded = false;
  std::string LastFileName;
  std::vector<uint32_t> LastShare;
  std::string BytesKey;
  std::string FileKey() const;
};

#endif
