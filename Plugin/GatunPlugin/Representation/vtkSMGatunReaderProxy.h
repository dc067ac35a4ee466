/**
 * @class   vtkSMGatunReaderProxy
 * @brief   the server-manager proxy of vtkGatunReader: tells the reader whether a filter needs
 *          its cells
 *
 * A streaming "Gatun Volume" of the reader asks it for its cell-less stand-in
 * (vtkGatunReader::STREAMING_ONLY()). The reader's output is shared by all its consumers, and
 * on the server nothing says safely who they are (vtkExecutive::CONSUMERS() keeps raw
 * pointers, which ParaView leaves dangling when it deletes a consumer). Here, on the client,
 * the proxy's consumers are known: whenever one is connected or removed, the proxy sets the
 * reader's ConsumersNeedMesh property to whether any consumer other than a representation or
 * ParaView's internal selection extraction (a filter such as Clip) is connected. The reader
 * then gives the mesh to everyone while such a filter exists, and the stand-in again once it
 * is gone.
 *
 * Representations are left out: the Gatun Volume wants the stand-in, and the others draw
 * only while visible, which the Gatun Volume's request already follows (it asks only while it
 * is shown; a visible representation of the reader in another view still gets the stand-in,
 * see Plugin/README.md).
 */

#ifndef vtkSMGatunReaderProxy_h
#define vtkSMGatunReaderProxy_h

#include "vtkGatunParaViewModule.h" // for export macro
#include "vtkSMSourceProxy.h"

#include "vtkWeakPointer.h" // for vtkWeakPointer

#include <utility> // for std::pair
#include <vector>  // for std::vector

class VTKGATUNPARAVIEW_EXPORT vtkSMGatunReaderProxy : public vtkSMSourceProxy
{
public:
  static vtkSMGatunReaderProxy* New();
  vtkTypeMacro(vtkSMGatunReaderProxy, vtkSMSourceProxy);
  void PrintSelf(ostream& os, vtkIndent indent) override;

  /**
   * Whether a consumer that needs the cells is connected (what ConsumersNeedMesh is set to),
   * `ignore` (one being deleted) left out.
   */
  bool HasMeshConsumers(vtkSMProxy* ignore = nullptr);

protected:
  vtkSMGatunReaderProxy();
  ~vtkSMGatunReaderProxy() override;

  void AddConsumer(vtkSMProperty* property, vtkSMProxy* proxy) override;
  void RemoveConsumer(vtkSMProperty* property, vtkSMProxy* proxy) override;
  void RemoveAllConsumers() override;
  void CreateVTKObjects() override;

private:
  vtkSMGatunReaderProxy(const vtkSMGatunReaderProxy&) = delete;
  void operator=(const vtkSMGatunReaderProxy&) = delete;

  void UpdateConsumersNeedMesh(vtkSMProxy* ignore = nullptr);
  // A consumer proxy that is destroyed leaves the consumer list without RemoveConsumer() (its
  // entry just goes null): each consumer is watched for its DeleteEvent.
  void WatchConsumer(vtkSMProxy* proxy);
  void ConsumerDeleted(vtkObject* caller, unsigned long, void*);
  // Weak: a consumer can go without its DeleteEvent (collected with a reference loop).
  std::vector<std::pair<vtkWeakPointer<vtkSMProxy>, unsigned long>> Watched;
};

#endif
