/**
 * @class   vtkGatunVolumeRepresentation
 * @brief   ParaView's unstructured-grid volume representation, with vtkGatunStreamingRayCaster
 *          as a fifth volume mapper
 *
 * vtkUnstructuredGridVolumeRepresentation renders with whichever mapper SetActiveVolumeMapper()
 * names among those registered with AddVolumeMapper(). ParaView registers its four built-in ones
 * (vtkSIUnstructuredGridVolumeRepresentationProxy); this subclass adds
 * "Gatun streaming ray cast" (GetGatunMapperName()), a vtkGatunStreamingRayCaster, and forwards
 * the ray caster's own settings. The plugin's XML offers it as the "Gatun Volume" representation
 * of unstructured grids.
 *
 * The representation hands the mapper ParaView's delivered copy of the grid, so the mapper encodes
 * that grid in memory (once per change) and streams it; it does not read the .gtn file itself.
 */

#ifndef vtkGatunVolumeRepresentation_h
#define vtkGatunVolumeRepresentation_h

#include "vtkGatunParaViewModule.h" // for export macro
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkGatunStreamingRayCaster;

class VTKGATUNPARAVIEW_EXPORT vtkGatunVolumeRepresentation
  : public vtkUnstructuredGridVolumeRepresentation
{
public:
  static vtkGatunVolumeRepresentation* New();
  vtkTypeMacro(vtkGatunVolumeRepresentation, vtkUnstructuredGridVolumeRepresentation);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * The name the ray caster is registered under ("Gatun streaming ray cast").
   */
  static const char* GetGatunMapperName();

  ///@{
  /**
   * Forwarded to the vtkGatunStreamingRayCaster.
   */
  void SetGatunIntegrator(int integrator);
  void SetGatunSampleDistance(double distance);
  void SetGatunNumberOfThreads(int threads);
  void SetGatunUseDepthBuffer(int use);
  ///@}

  /**
   * The ray caster (for tests and for reading its counters).
   */
  vtkGatunStreamingRayCaster* GetGatunMapper();

protected:
  vtkGatunVolumeRepresentation();
  ~vtkGatunVolumeRepresentation() override;

private:
  vtkGatunVolumeRepresentation(const vtkGatunVolumeRepresentation&) = delete;
  void operator=(const vtkGatunVolumeRepresentation&) = delete;

  vtkGatunStreamingRayCaster* GatunMapper;
};

#endif
