#include "vtkGatunVolumeRepresentation.h"

#include "vtkGatunReader.h"
#include "vtkGatunStreamingRayCaster.h"

#include "vtkAlgorithmOutput.h"
#include "vtkExecutive.h"
#include "vtkDataObject.h"
#include "vtkDataSet.h"
#include "vtkFieldData.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPVDataRepresentationPipeline.h"
#include "vtkPVRenderView.h"
#include "vtkPVView.h"
#include "vtkVolumeRepresentationPreprocessor.h"

namespace
{
// The representation's executive: every request it sends upstream first says, on the input
// port, whether the representation wants the stand-in (vtkGatunVolumeRepresentation::
// UpdateStreamingRequest). ParaView forwards REQUEST_DATA upstream on every view update, also
// when the representation itself does not execute, so setting the key only in
// RequestUpdateExtent would not do.
class vtkGatunVolumeRepresentationPipeline : public vtkPVDataRepresentationPipeline
{
public:
  static vtkGatunVolumeRepresentationPipeline* New();
  vtkTypeMacro(vtkGatunVolumeRepresentationPipeline, vtkPVDataRepresentationPipeline);

protected:
  int ForwardUpstream(vtkInformation* request) override
  {
    this->UpdateStreamingRequest();
    return this->Superclass::ForwardUpstream(request);
  }
  int ForwardUpstream(int i, int j, vtkInformation* request) override
  {
    this->UpdateStreamingRequest();
    return this->Superclass::ForwardUpstream(i, j, request);
  }

private:
  void UpdateStreamingRequest()
  {
    if (auto* rep = vtkGatunVolumeRepresentation::SafeDownCast(this->GetAlgorithm()))
    {
      rep->UpdateStreamingRequest();
    }
  }
};
vtkStandardNewMacro(vtkGatunVolumeRepresentationPipeline);
} // namespace

vtkStandardNewMacro(vtkGatunVolumeRepresentation);

//------------------------------------------------------------------------------
vtkGatunVolumeRepresentation::vtkGatunVolumeRepresentation()
  : GatunMapper(vtkGatunStreamingRayCaster::New())
{
  // The base class's constructor made its executive before this class's
  // CreateDefaultExecutive() was in place.
  vtkExecutive* executive = vtkGatunVolumeRepresentation::CreateDefaultExecutive();
  this->SetExecutive(executive);
  executive->Delete();
  this->AddVolumeMapper(vtkGatunVolumeRepresentation::GetGatunMapperName(), this->GatunMapper);
  this->SetActiveVolumeMapper(vtkGatunVolumeRepresentation::GetGatunMapperName());
}

//------------------------------------------------------------------------------
vtkGatunVolumeRepresentation::~vtkGatunVolumeRepresentation()
{
  this->GatunMapper->Delete();
}

//------------------------------------------------------------------------------
const char* vtkGatunVolumeRepresentation::GetGatunMapperName()
{
  return "Gatun streaming ray cast";
}

//------------------------------------------------------------------------------
vtkGatunStreamingRayCaster* vtkGatunVolumeRepresentation::GetGatunMapper()
{
  return this->GatunMapper;
}

//------------------------------------------------------------------------------
// Rendering settings only: the mapper's MTime makes the next render use them; the delivered
// data does not change, so no MarkModified().
void vtkGatunVolumeRepresentation::SetGatunIntegrator(int integrator)
{
  this->GatunMapper->SetIntegrator(integrator);
}

void vtkGatunVolumeRepresentation::SetGatunSampleDistance(double distance)
{
  this->GatunMapper->SetSampleDistance(distance);
}

void vtkGatunVolumeRepresentation::SetGatunNumberOfThreads(int threads)
{
  this->GatunMapper->SetNumberOfThreads(threads);
}

void vtkGatunVolumeRepresentation::SetGatunMaximumRayMemory(double mebibytes)
{
  this->GatunMapper->SetMaximumRayMemory(mebibytes);
}

void vtkGatunVolumeRepresentation::SetGatunUseDepthBuffer(int use)
{
  this->GatunMapper->SetUseDepthBuffer(use != 0);
}

//------------------------------------------------------------------------------
int vtkGatunVolumeRepresentation::GetGatunLastRenderFromFile()
{
  return this->GatunMapper->GetLastRenderFromFile() ? 1 : 0;
}

int vtkGatunVolumeRepresentation::GetGatunNumberOfEncodes()
{
  return this->GatunMapper->GetNumberOfEncodes();
}

int vtkGatunVolumeRepresentation::GetGatunLastRenderSucceeded()
{
  return this->GatunMapper->GetLastRenderSucceeded() ? 1 : 0;
}

double vtkGatunVolumeRepresentation::GetGatunLastImageSampleDistance()
{
  return this->GatunMapper->GetLastImageSampleDistance();
}

//------------------------------------------------------------------------------
void vtkGatunVolumeRepresentation::SetGatunStreamFromFile(int stream)
{
  if (this->GatunStreamFromFile != (stream != 0))
  {
    this->GatunStreamFromFile = stream != 0;
    // What the input must deliver changes: the next update asks again.
    this->MarkModified();
  }
}

//------------------------------------------------------------------------------
// A vtkGatunReader right upstream, or behind the vtkPVPostFilter ParaView puts after every
// source's output port. Never through other filters: their output is not the file's mesh.
vtkGatunReader* vtkGatunVolumeRepresentation::UpstreamGatunReader()
{
  vtkAlgorithmOutput* port =
    this->GetNumberOfInputConnections(0) > 0 ? this->GetInputConnection(0, 0) : nullptr;
  vtkAlgorithm* producer = port ? port->GetProducer() : nullptr;
  if (producer && producer->IsA("vtkPVPostFilter") && producer->GetNumberOfInputConnections(0) > 0)
  {
    port = producer->GetInputConnection(0, 0);
    producer = port ? port->GetProducer() : nullptr;
  }
  return vtkGatunReader::SafeDownCast(producer);
}

//------------------------------------------------------------------------------
bool vtkGatunVolumeRepresentation::WantsStreamingOnly()
{
  return this->GatunStreamFromFile != 0 && this->UpstreamGatunReader() != nullptr;
}

//------------------------------------------------------------------------------
vtkInformation* vtkGatunVolumeRepresentation::InputPortInformation()
{
  return this->GetNumberOfInputConnections(0) > 0
    ? this->GetExecutive()->GetInputInformation(0, 0)
    : nullptr;
}

//------------------------------------------------------------------------------
// The request stays on the reader's output port, which every consumer of the reader shares
// (ParaView's selection extraction, other representations, filters): they all get the
// stand-in while this representation streams, unless one of them needs the cells (the
// reader's proxy, vtkSMGatunReaderProxy, then sets the reader's ConsumersNeedMesh), and the
// mesh again once it is hidden, removed or stops streaming.
void vtkGatunVolumeRepresentation::UpdateStreamingRequest()
{
  vtkInformation* info = this->InputPortInformation();
  const bool want = info && this->GetVisibility() && this->WantsStreamingOnly();
  if (want)
  {
    info->Set(vtkGatunReader::STREAMING_ONLY(), 1);
  }
  else if (this->StreamingRequestIsOurs && info)
  {
    info->Set(vtkGatunReader::STREAMING_ONLY(), 0);
  }
  this->StreamingRequestIsOurs = want;
}

//------------------------------------------------------------------------------
void vtkGatunVolumeRepresentation::SetVisibility(bool visible)
{
  this->Superclass::SetVisibility(visible);
  if (!visible)
  {
    this->UpdateStreamingRequest();
  }
}

//------------------------------------------------------------------------------
bool vtkGatunVolumeRepresentation::RemoveFromView(vtkView* view)
{
  this->Superclass::SetVisibility(false);
  this->UpdateStreamingRequest();
  return this->Superclass::RemoveFromView(view);
}

//------------------------------------------------------------------------------
vtkExecutive* vtkGatunVolumeRepresentation::CreateDefaultExecutive()
{
  return vtkGatunVolumeRepresentationPipeline::New();
}

//------------------------------------------------------------------------------
int vtkGatunVolumeRepresentation::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  const int ok = this->Superclass::RequestData(request, inputVector, outputVector);
  vtkInformation* inInfo = inputVector[0]->GetNumberOfInformationObjects() > 0
    ? inputVector[0]->GetInformationObject(0)
    : nullptr;
  vtkDataObject* input = inInfo ? inInfo->Get(vtkDataObject::DATA_OBJECT()) : nullptr;
  vtkDataObject* delivered = this->Preprocessor->GetOutputDataObject(0);
  this->RequestedStreamingOnly = this->WantsStreamingOnly();
  this->DeliveredStandIn = vtkGatunReader::GetStreamFileName(input) != nullptr;
  this->DeliveredStreamableMesh = false;
  if (this->DeliveredStandIn)
  {
    // The preprocessor (tetrahedra only) drops the points of a grid without cells: the view's
    // bounds (camera reset, clipping range) come from the stand-in's points instead.
    vtkDataSet::SafeDownCast(input)->GetBounds(this->DataBounds);
    if (delivered && !vtkGatunReader::GetStreamFileName(delivered))
    {
      // And the delivered data must still name the file.
      delivered->GetFieldData()->PassData(input->GetFieldData());
    }
  }
  else if (this->RequestedStreamingOnly && delivered && input)
  {
    // The reader gave its mesh (another consumer needs the cells: vtkSMGatunReaderProxy set
    // its ConsumersNeedMesh). The input is still the reader's own output, so the ray caster
    // can stream the file all the same instead of encoding the mesh: the delivered copy gets
    // the stand-in's marker, never the reader's output, which its filters pass on.
    if (delivered->GetFieldData() == input->GetFieldData())
    {
      vtkNew<vtkFieldData> own;
      own->ShallowCopy(input->GetFieldData());
      delivered->SetFieldData(own);
    }
    this->DeliveredStreamableMesh = this->UpstreamGatunReader()->AddStreamMarkerTo(delivered);
  }
  return ok;
}

//------------------------------------------------------------------------------
int vtkGatunVolumeRepresentation::ProcessViewRequest(
  vtkInformationRequestKey* request_type, vtkInformation* inInfo, vtkInformation* outInfo)
{
  if (!this->Superclass::ProcessViewRequest(request_type, inInfo, outInfo))
  {
    return 0;
  }
  if (request_type == vtkPVView::REQUEST_UPDATE() && this->RequestedStreamingOnly)
  {
    // A stand-in has no cells to redistribute, and only piece 0 has it: the mapper there
    // renders the whole file. Leave the data where it is and order the ranks' images by their
    // bounds (the file's on process 0, none on the others), as for data too heavy to move.
    // (With no data to build a k-d tree from, ParaView 5.11's GenerateCuts asserts.) Decided
    // from the request, which is the same on every process, not from the local piece.
    vtkPVRenderView::SetOrderedCompositingConfiguration(
      inInfo, this, vtkPVRenderView::USE_BOUNDS_FOR_REDISTRIBUTION);
  }
  return 1;
}

//------------------------------------------------------------------------------
void vtkGatunVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "GatunMapper: " << this->GatunMapper << "\n";
  os << indent << "GatunStreamFromFile: " << this->GatunStreamFromFile << "\n";
  os << indent << "RequestedStreamingOnly: " << this->RequestedStreamingOnly << "\n";
  os << indent << "DeliveredStandIn: " << this->DeliveredStandIn << "\n";
  os << indent << "DeliveredStreamableMesh: " << this->DeliveredStreamableMesh << "\n";
}
