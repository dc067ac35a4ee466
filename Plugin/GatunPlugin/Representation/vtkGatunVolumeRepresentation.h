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
 * Streaming from the file (GatunStreamFromFile, on by default): when the input comes straight
 * from a vtkGatunReader (through ParaView's vtkPVPostFilter only), the representation asks the
 * reader for its streaming-only stand-in (vtkGatunReader::STREAMING_ONLY(): points and point
 * arrays, no cells, field data naming the file) instead of the mesh. The stand-in is what
 * ParaView delivers to the rendering processes, and vtkGatunStreamingRayCaster streams the file
 * it names, so no vtkUnstructuredGrid of the mesh is kept anywhere. The request is a setting of
 * the reader's output port, which all its consumers share: while the representation is visible
 * and streaming, the other consumers of that reader (ParaView's selection extraction, filters,
 * other views) get the stand-in too; when it is hidden, removed or stops streaming, it sets
 * the request back and they get the mesh again. (A per-request setting does not work: every
 * view update also updates ParaView's selection extraction from the same port, which would
 * make the reader decode the mesh again each time.)
 * The stand-in is not redistributed for ordered compositing (only piece 0 has it): the ranks'
 * images are ordered by their bounds.
 *
 * Any other input (a filter's output, GatunStreamFromFile off) is handed to the mapper as
 * ParaView delivers it: the mapper encodes that grid in memory (once per change) and streams it.
 */

#ifndef vtkGatunVolumeRepresentation_h
#define vtkGatunVolumeRepresentation_h

#include "vtkGatunParaViewModule.h" // for export macro
#include "vtkUnstructuredGridVolumeRepresentation.h"

class vtkGatunReader;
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
  void SetGatunMaximumRayMemory(double mebibytes);
  void SetGatunUseDepthBuffer(int use);
  ///@}

  ///@{
  /**
   * Ask a vtkGatunReader input for its streaming-only stand-in, so the mapper streams the file
   * (default on). No effect on other inputs.
   */
  void SetGatunStreamFromFile(int stream);
  vtkGetMacro(GatunStreamFromFile, int);
  ///@}

  ///@{
  /**
   * For information properties (client/server tests read them through the server manager):
   * whether the last update asked the input for the streaming-only stand-in, and the mapper's
   * LastRenderFromFile, NumberOfEncodes and LastRenderSucceeded.
   */
  int GetGatunRequestedStreamingOnly() { return this->RequestedStreamingOnly ? 1 : 0; }
  int GetGatunLastRenderFromFile();
  int GetGatunNumberOfEncodes();
  int GetGatunLastRenderSucceeded();
  /// The image sample distance of the last render (1: a ray per pixel; more during interaction
  /// when AutoAdjustSampleDistances finds the allocated time short).
  double GetGatunLastImageSampleDistance();
  ///@}

  int ProcessViewRequest(vtkInformationRequestKey* request_type, vtkInformation* inInfo,
    vtkInformation* outInfo) override;

  /**
   * True when GatunStreamFromFile is on and the input comes straight from a vtkGatunReader
   * (used by the representation's executive, which asks for the stand-in).
   */
  bool WantsStreamingOnly();

  /**
   * Put this representation's wish on its input port: STREAMING_ONLY() = 1 while it is visible
   * and WantsStreamingOnly(), back to 0 (if it had set 1) otherwise. Called by the
   * representation's executive before every request it sends upstream, and when hidden.
   */
  void UpdateStreamingRequest();

  void SetVisibility(bool visible) override;
  bool RemoveFromView(vtkView* view) override;

  /**
   * The ray caster (for tests and for reading its counters).
   */
  vtkGatunStreamingRayCaster* GetGatunMapper();

protected:
  vtkGatunVolumeRepresentation();
  ~vtkGatunVolumeRepresentation() override;

  vtkExecutive* CreateDefaultExecutive() override;
  int RequestData(vtkInformation* request, vtkInformationVector** inputVector,
    vtkInformationVector* outputVector) override;

private:
  vtkGatunVolumeRepresentation(const vtkGatunVolumeRepresentation&) = delete;
  void operator=(const vtkGatunVolumeRepresentation&) = delete;

  /// A vtkGatunReader right upstream (or behind ParaView's vtkPVPostFilter), else nullptr.
  vtkGatunReader* UpstreamGatunReader();
  vtkInformation* InputPortInformation();

  vtkGatunStreamingRayCaster* GatunMapper;
  int GatunStreamFromFile = 1;
  bool RequestedStreamingOnly = false;
  bool DeliveredStandIn = false;
  bool DeliveredStreamableMesh = false; // the reader's mesh, marked for streaming
  bool StreamingRequestIsOurs = false;
};

#endif
