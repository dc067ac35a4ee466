#include "vtkGatunVolumeRepresentation.h"

#include "vtkGatunStreamingRayCaster.h"
#include "vtkObjectFactory.h"

vtkStandardNewMacro(vtkGatunVolumeRepresentation);

//------------------------------------------------------------------------------
vtkGatunVolumeRepresentation::vtkGatunVolumeRepresentation()
  : GatunMapper(vtkGatunStreamingRayCaster::New())
{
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

void vtkGatunVolumeRepresentation::SetGatunUseDepthBuffer(int use)
{
  this->GatunMapper->SetUseDepthBuffer(use != 0);
}

//------------------------------------------------------------------------------
void vtkGatunVolumeRepresentation::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "GatunMapper: " << this->GatunMapper << "\n";
}
