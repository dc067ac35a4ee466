#include "vtkGatunReader.h"

#include "vtkGatunMeshAdapter.h"

#include "vtkCallbackCommand.h"
#include "vtkDataArraySelection.h"
#include "vtkErrorCode.h"
#include "vtkExecutive.h"
#include "vtkInformationExecutivePortKey.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationIntegerRequestKey.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkSMPTools.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTypeInt64Array.h"
#include "vtkTypeUInt32Array.h"
#include "vtkUnstructuredGrid.h"

#include "gatun/Decoder.h"
#include "gatun/Pieces.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <system_error>

vtkStandardNewMacro(vtkGatunReader);

namespace
{
// The stand-in is granted where it is made: at a vtkGatunReader's output, unless the reader's
// consumers need the mesh (ConsumersNeedMesh). Elsewhere (a filter the request passes through)
// the request's own value.
bool ResolveStreamingOnly(vtkInformation* pipelineInfo)
{
  if (!pipelineInfo->Has(vtkGatunReader::STREAMING_ONLY()) ||
    pipelineInfo->Get(vtkGatunReader::STREAMING_ONLY()) == 0)
  {
    return false;
  }
  vtkExecutive* producer = nullptr;
  int port = 0;
  vtkExecutive::PRODUCER()->Get(pipelineInfo, producer, port);
  auto* reader = producer ? vtkGatunReader::SafeDownCast(producer->GetAlgorithm()) : nullptr;
  return !(reader && reader->GetConsumersNeedMesh());
}

// STREAMING_ONLY(): a request key whose resolved value (ResolveStreamingOnly) is stored in the
// output's information after each execution (under the data key below) and compared with the
// next request's. Unlike its base class it reads a missing data key as 0 (the mesh), so asking
// an output made before anyone used the key for the mesh does not execute the reader again.
class vtkGatunStreamingOnlyKey : public vtkInformationIntegerRequestKey
{
public:
  vtkGatunStreamingOnlyKey(vtkInformationIntegerKey* dataKey)
    : vtkInformationIntegerRequestKey("STREAMING_ONLY", "vtkGatunReader")
  {
    this->DataKey = dataKey;
  }

  bool NeedToExecute(vtkInformation* pipelineInfo, vtkInformation* dobjInfo) override
  {
    const int made = dobjInfo->Has(this->DataKey) ? dobjInfo->Get(this->DataKey) : 0;
    return made != (ResolveStreamingOnly(pipelineInfo) ? 1 : 0);
  }

  void StoreMetaData(vtkInformation*, vtkInformation* pipelineInfo, vtkInformation* dobjInfo) override
  {
    dobjInfo->Set(this->DataKey, ResolveStreamingOnly(pipelineInfo) ? 1 : 0);
  }
};

// Names for a vtkDataArraySelection. Unnamed arrays cannot be selected by name: they are left
// out of the selection and always read.
std::vector<const char*> SelectableNames(const std::vector<gatun::ArrayInfo>& arrays)
{
  std::vector<const char*> names;
  for (const gatun::ArrayInfo& array : arrays)
  {
    if (!array.name.empty())
    {
      names.push_back(array.name.c_str());
    }
  }
  return names;
}

bool AllEnabled(vtkDataArraySelection* selection)
{
  return selection->GetNumberOfArraysEnabled() == selection->GetNumberOfArrays();
}

bool HasUnnamed(const std::vector<gatun::ArrayInfo>& arrays)
{
  return std::any_of(arrays.begin(), arrays.end(),
    [](const gatun::ArrayInfo& array) { return array.name.empty(); });
}

// Remove the disabled arrays from a decoded set, keeping unnamed ones, and renumber the active
// attributes to match.
void DropDisabled(gatun::AttributeSet& set, vtkDataArraySelection* selection)
{
  gatun::AttributeSet kept;
  for (size_t i = 0; i < set.arrays.size(); ++i)
  {
    gatun::DataArray& array = set.arrays[i];
    if (!array.name.empty() && !selection->ArrayIsEnabled(array.name.c_str()))
    {
      continue;
    }
    for (int kind = 0; kind < gatun::kAttributeKinds; ++kind)
    {
      if (set.active[kind] == static_cast<int32_t>(i))
      {
        kept.active[kind] = static_cast<int32_t>(kept.arrays.size());
      }
    }
    kept.arrays.push_back(std::move(array));
  }
  set = std::move(kept);
}

std::vector<std::string> EnabledNames(vtkDataArraySelection* selection)
{
  std::vector<std::string> names;
  for (int i = 0; i < selection->GetNumberOfArrays(); ++i)
  {
    if (selection->GetArraySetting(i))
    {
      names.emplace_back(selection->GetArrayName(i));
    }
  }
  return names;
}
} // namespace

//------------------------------------------------------------------------------
vtkInformationIntegerKey* vtkGatunReader::STREAMING_ONLY()
{
  // Created on first use and never deleted (a few bytes): the keys must outlive every
  // vtkInformation that holds them, including ones destroyed during static destruction.
  static vtkInformationIntegerKey* const key = new vtkGatunStreamingOnlyKey(
    new vtkInformationIntegerKey("DATA_STREAMING_ONLY", "vtkGatunReader"));
  return key;
}

//------------------------------------------------------------------------------
const char* vtkGatunReader::GetStreamFileName(vtkDataObject* data)
{
  vtkFieldData* fields = data ? data->GetFieldData() : nullptr;
  auto* names = vtkStringArray::SafeDownCast(
    fields ? fields->GetAbstractArray(vtkGatunReader::GetStreamFileArrayName()) : nullptr);
  if (!names || names->GetNumberOfValues() != 1 || names->GetValue(0).empty())
  {
    return nullptr;
  }
  return names->GetValue(0).c_str();
}

//------------------------------------------------------------------------------
vtkGatunReader::vtkGatunReader()
{
  this->SetNumberOfInputPorts(0);
  this->PointDataArraySelection = vtkDataArraySelection::New();
  this->CellDataArraySelection = vtkDataArraySelection::New();
  // A changed selection must re-execute the reader, as for every VTK reader with selections.
  this->SelectionObserver = vtkCallbackCommand::New();
  this->SelectionObserver->SetCallback(&vtkGatunReader::SelectionModified);
  this->SelectionObserver->SetClientData(this);
  this->PointDataArraySelection->AddObserver(vtkCommand::ModifiedEvent, this->SelectionObserver);
  this->CellDataArraySelection->AddObserver(vtkCommand::ModifiedEvent, this->SelectionObserver);
}

//------------------------------------------------------------------------------
vtkGatunReader::~vtkGatunReader()
{
  this->PointDataArraySelection->RemoveObserver(this->SelectionObserver);
  this->CellDataArraySelection->RemoveObserver(this->SelectionObserver);
  this->SelectionObserver->Delete();
  this->PointDataArraySelection->Delete();
  this->CellDataArraySelection->Delete();
  this->SetFileName(nullptr);
}

//------------------------------------------------------------------------------
void vtkGatunReader::SelectionModified(vtkObject*, unsigned long, void* clientData, void*)
{
  auto* self = static_cast<vtkGatunReader*>(clientData);
  // Filling the selections from the file is not a user's change: it must not make the next
  // Update run the reader again.
  if (!self->UpdatingSelections)
  {
    self->Modified();
  }
}

//------------------------------------------------------------------------------
int vtkGatunReader::CanReadFile(const char* filename)
{
  // The first bytes only (magic and version), as VTK readers do: ParaView asks every reader
  // when a file is opened, and a large file must not be read for that. A damaged .gtn file is
  // still "ours"; reading it then reports what is wrong, naming the file.
  std::error_code ec;
  if (!filename || !std::filesystem::is_regular_file(filename, ec))
  {
    return 0;
  }
  std::ifstream in(filename, std::ios::binary);
  uint8_t head[gatun::kHeaderProbeBytes];
  if (!in.read(reinterpret_cast<char*>(head), sizeof(head)))
  {
    return 0;
  }
  return gatun::isGatunHeader(head, sizeof(head)) ? 1 : 0;
}

//------------------------------------------------------------------------------
bool vtkGatunReader::Fail(unsigned long code, const std::string& problem)
{
  vtkErrorMacro("Cannot read '" << (this->FileName ? this->FileName : "") << "': " << problem);
  this->SetErrorCode(code);
  return false;
}

//------------------------------------------------------------------------------
std::string vtkGatunReader::FileKey() const
{
  std::error_code ec;
  const std::filesystem::path path(this->FileName ? this->FileName : "");
  const auto size = std::filesystem::file_size(path, ec);
  if (ec)
  {
    return std::string();
  }
  const auto time = std::filesystem::last_write_time(path, ec);
  if (ec)
  {
    return std::string();
  }
  return path.string() + '\n' + std::to_string(size) + '\n' +
    std::to_string(time.time_since_epoch().count());
}

//------------------------------------------------------------------------------
bool vtkGatunReader::ReadBytes()
{
  this->Bytes.clear();
  this->BytesKey.clear();
  if (!this->FileName || !*this->FileName)
  {
    return this->Fail(vtkErrorCode::NoFileNameError, "no FileName was set.");
  }
  std::error_code ec;
  if (!std::filesystem::exists(this->FileName, ec))
  {
    return this->Fail(vtkErrorCode::FileNotFoundError, "the file does not exist.");
  }
  // Directories and devices are refused here, before anything sizes a buffer from them.
  if (!std::filesystem::is_regular_file(this->FileName, ec))
  {
    return this->Fail(vtkErrorCode::CannotOpenFileError, "not a regular file.");
  }
  const std::string key = this->FileKey();
  gatun::Status status = gatun::readFile(this->FileName, this->Bytes);
  if (!status)
  {
    this->Bytes.clear();
    return this->Fail(vtkErrorCode::CannotOpenFileError, status.message());
  }
  this->BytesKey = key;
  return true;
}

//------------------------------------------------------------------------------
void vtkGatunReader::UpdateSelections(const gatun::FileInfo& info)
{
  this->UpdatingSelections = true;
  std::vector<const char*> names = SelectableNames(info.pointArrays);
  this->PointDataArraySelection->SetArrays(names.data(), static_cast<int>(names.size()));
  names = SelectableNames(info.cellArrays);
  this->CellDataArraySelection->SetArrays(names.data(), static_cast<int>(names.size()));
  this->UpdatingSelections = false;
  this->FileHasUnnamedArrays = HasUnnamed(info.pointArrays) || HasUnnamed(info.cellArrays);
}

//------------------------------------------------------------------------------
int vtkGatunReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  this->SetErrorCode(vtkErrorCode::NoError);
  if (!this->ReadBytes())
  {
    return 0;
  }
  gatun::FileInfo info;
  gatun::Status status = gatun::readInfo(this->Bytes.data(), this->Bytes.size(), info);
  if (!status)
  {
    this->Bytes.clear();
    return this->Fail(vtkGatunMeshAdapter::ErrorCodeFor(status.code()), status.message());
  }
  this->UpdateSelections(info);
  this->NumberOfFilePieces = static_cast<int>(info.pieceCount());
  outputVector->GetInformationObject(0)->Set(
    vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

//------------------------------------------------------------------------------
bool vtkGatunReader::Decode(
  vtkUnstructuredGrid* output, bool streamingOnly, int piece, int numberOfPieces)
{
  gatun::DecoderOptions options;
  const bool partial = streamingOnly || !AllEnabled(this->PointDataArraySelection) ||
    !AllEnabled(this->CellDataArraySelection);
  // The core selects arrays by name, which cannot reach unnamed arrays: a file that has some is
  // decoded whole and the disabled arrays dropped afterwards.
  // The stand-in needs only the named point arrays it carries (unnamed ones cannot be streamed).
  const bool dropAfterwards = partial && this->FileHasUnnamedArrays && !streamingOnly;
  options.allArrays = !partial || dropAfterwards;
  if (!options.allArrays)
  {
    options.pointArrays = EnabledNames(this->PointDataArraySelection);
    if (!streamingOnly)
    {
      options.cellArrays = EnabledNames(this->CellDataArraySelection);
    }
  }
  options.progress = [this](double fraction) {
    this->UpdateProgress(fraction);
    return !this->GetAbortExecute();
  };
  options.threads = static_cast<unsigned>(vtkSMPTools::GetEstimatedNumberOfThreads());
  gatun::Mesh mesh;
  gatun::DecodeStats stats;
  gatun::Status status;
  // This process's share of the pieces (all of them for one process).
  const std::vector<uint32_t> share = gatun::piecesForRank(
    static_cast<uint32_t>(this->NumberOfFilePieces), static_cast<uint32_t>(piece),
    static_cast<uint32_t>(numberOfPieces));
  if (this->NumberOfFilePieces > 1)
  {
    status = gatun::decodePieces(this->Bytes.data(), this->Bytes.size(), share, mesh, options);
    stats.points = mesh.pointCount();
    stats.tets = mesh.tetCount();
  }
  else
  {
    status = gatun::decode(this->Bytes.data(), this->Bytes.size(), mesh, options, &stats);
  }
  std::vector<uint8_t>().swap(this->Bytes); // give the file's memory back before building VTK's
  this->BytesKey.clear();
  if (!status)
  {
    return this->Fail(vtkGatunMeshAdapter::ErrorCodeFor(status.code()), status.message());
  }
  if (dropAfterwards)
  {
    DropDisabled(mesh.pointData, this->PointDataArraySelection);
    DropDisabled(mesh.cellData, this->CellDataArraySelection);
  }
  if (streamingOnly)
  {
    // The stand-in: no cells (the renderer streams them from the file).
    std::vector<uint32_t>().swap(mesh.tets);
    mesh.cellData = gatun::AttributeSet();
  }
  std::string problem;
  if (!vtkGatunMeshAdapter::FromMesh(mesh, output, problem))
  {
    output->Initialize();
    return this->Fail(vtkErrorCode::FileFormatError, problem);
  }
  if (streamingOnly)
  {
    this->AddStreamMarker(output->GetFieldData(), this->FileName, stats.tets, share);
  }
  this->LastFileName = this->FileName;
  this->LastShare = share;
  this->LastOutputDecoded = true;
  this->LastNumberOfPoints = stats.points;
  this->LastNumberOfTetrahedra = stats.tets;
  this->LastPeakWorkingSetBytes = stats.peakWorkingSetBytes;
  return true;
}

//------------------------------------------------------------------------------
bool vtkGatunReader::AddStreamMarkerTo(vtkDataObject* data)
{
  if (!data || !this->LastOutputDecoded)
  {
    return false;
  }
  // The file as it was decoded (FileName may have changed since).
  this->AddStreamMarker(
    data->GetFieldData(), this->LastFileName, this->LastNumberOfTetrahedra, this->LastShare);
  return true;
}

//------------------------------------------------------------------------------
void vtkGatunReader::AddStreamMarker(vtkFieldData* fields, const std::string& fileName,
  uint64_t tets, const std::vector<uint32_t>& share) const
{
  // An absolute path: the consumer may run with another working directory (pvserver).
  std::error_code ec;
  std::filesystem::path path = std::filesystem::absolute(fileName, ec);
  vtkNew<vtkStringArray> file;
  file->SetName(vtkGatunReader::GetStreamFileArrayName());
  file->InsertNextValue(ec ? fileName : path.string());
  vtkNew<vtkTypeInt64Array> count;
  count->SetName(vtkGatunReader::GetStreamTetrahedraArrayName());
  count->InsertNextValue(static_cast<vtkTypeInt64>(tets));
  fields->AddArray(file);
  fields->AddArray(count);
  if (this->NumberOfFilePieces > 1)
  {
    // A multi-piece file: the renderer of this process streams only this share of it.
    vtkNew<vtkTypeUInt32Array> pieces;
    pieces->SetName(vtkGatunReader::GetStreamPiecesArrayName());
    for (uint32_t p : share)
    {
      pieces->InsertNextValue(p);
    }
    fields->AddArray(pieces);
  }
}

//------------------------------------------------------------------------------
int vtkGatunReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkUnstructuredGrid* output = vtkUnstructuredGrid::GetData(outInfo);
  output->Initialize();
  this->LastOutputWasStreamingOnly = 0;
  this->LastOutputDecoded = false;
  const bool streamingOnly = this->StreamingOnly || ResolveStreamingOnly(outInfo);
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const int numberOfPieces =
    outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  if (piece < 0 || piece >= numberOfPieces)
  {
    return this->Fail(vtkErrorCode::UserError,
      "piece " + std::to_string(piece) + " of " + std::to_string(numberOfPieces) +
        " requested");
  }
  if (piece > 0 && this->NumberOfFilePieces <= 1)
  {
    // The whole mesh goes to piece 0; decoding it again for other pieces would only cost time.
    std::vector<uint8_t>().swap(this->Bytes);
    this->BytesKey.clear();
    return 1;
  }
  this->SetErrorCode(vtkErrorCode::NoError);
  if ((this->Bytes.empty() || this->BytesKey != this->FileKey()) && !this->ReadBytes())
  {
    return 0;
  }
  if (!this->Decode(output, streamingOnly, piece, numberOfPieces))
  {
    return 0;
  }
  this->LastOutputWasStreamingOnly = streamingOnly;
  return 1;
}

//------------------------------------------------------------------------------
int vtkGatunReader::GetNumberOfPointArrays()
{
  return this->PointDataArraySelection->GetNumberOfArrays();
}

const char* vtkGatunReader::GetPointArrayName(int index)
{
  return this->PointDataArraySelection->GetArrayName(index);
}

int vtkGatunReader::GetPointArrayStatus(const char* name)
{
  return this->PointDataArraySelection->ArrayIsEnabled(name);
}

void vtkGatunReader::SetPointArrayStatus(const char* name, int status)
{
  this->PointDataArraySelection->SetArraySetting(name, status);
}

int vtkGatunReader::GetNumberOfCellArrays()
{
  return this->CellDataArraySelection->GetNumberOfArrays();
}

const char* vtkGatunReader::GetCellArrayName(int index)
{
  return this->CellDataArraySelection->GetArrayName(index);
}

int vtkGatunReader::GetCellArrayStatus(const char* name)
{
  return this->CellDataArraySelection->ArrayIsEnabled(name);
}

void vtkGatunReader::SetCellArrayStatus(const char* name, int status)
{
  this->CellDataArraySelection->SetArraySetting(name, status);
}

//------------------------------------------------------------------------------
void vtkGatunReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "PointDataArraySelection:\n";
  this->PointDataArraySelection->PrintSelf(os, indent.GetNextIndent());
  os << indent << "CellDataArraySelection:\n";
  this->CellDataArraySelection->PrintSelf(os, indent.GetNextIndent());
  os << indent << "StreamingOnly: " << this->StreamingOnly << "\n";
  os << indent << "ConsumersNeedMesh: " << this->ConsumersNeedMesh << "\n";
  os << indent << "LastOutputWasStreamingOnly: " << this->LastOutputWasStreamingOnly << "\n";
  os << indent << "LastNumberOfPoints: " << this->LastNumberOfPoints << "\n";
  os << indent << "LastNumberOfTetrahedra: " << this->LastNumberOfTetrahedra << "\n";
  os << indent << "LastPeakWorkingSetBytes: " << this->LastPeakWorkingSetBytes << "\n";
  os << indent << "NumberOfFilePieces: " << this->NumberOfFilePieces << "\n";
}
