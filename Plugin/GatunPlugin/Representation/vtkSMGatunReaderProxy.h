/**
 * @class   vtkSMGatunReaderProxy
 * @brief   the server-manager proxy of vtkGatunReader: tells the reader whether a consumer
 *          needs its cells
 *
 * A streaming "Gatun Volume" of the reader asks it for its cell-less stand-in
 * (vtkGatunReader::STREAMING_ONLY()). The reader's output is shared by all its consumers, and
 * on the server nothing says safely who they are (vtkExecutive::CONSUMERS() keeps raw
 * pointers, which ParaView leaves dangling when it deletes a consumer). Here, on the client,
 * the proxy's consumers are known: whenever one is connected or removed, the proxy sets the
 * reader's ConsumersNeedMesh property to whether any consumer needs the cells: a pipeline proxy
 * other than ParaView's internal selection extraction (a filter such as Clip, a writer), or a
 * representation that draws the data as it is (below). The reader then gives the mesh to
 * everyone while such a consumer exists, and the stand-in again once it is gone.
 *
 * Representations count too while they draw the data: a visible representation of the reader
 * in another view (Surface, Volume, a spreadsheet) needs the cells; a Gatun Volume does not.
 * Their Visibility and Representation are watched for that, and their registration (only
 * registered ones count: not the sub-representations every view's representation holds).
 */

#ifndef vtkSMGatunReaderProxy_h
#define vtkSMGatunReaderProxy_h

#include "vtkGatunParaViewModule.h" // for export macro
#include "vtkSMSourceProxy.h"

#include "vtkWeakPointer.h" // for vtkWeakPointer

#include <vector> // for std::vector

class vtkSMSessionProxyManager;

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
  bool RepresentationNeedsMesh(vtkSMProxy* representation);
  // A consumer proxy that is destroyed leaves the consumer list without RemoveConsumer() (its
  // entry just goes null): each consumer is watched for its DeleteEvent, and for changes of
  // its Visibility and Representation.
  void WatchConsumer(vtkSMProxy* proxy);
  void ConsumerDeleted(vtkObject* caller, unsigned long, void*);
  void ConsumerModified(vtkObject* caller, unsigned long, void* name);
  struct Watch
  {
    // Weak: a consumer can go without its DeleteEvent (collected with a reference loop).
    vtkWeakPointer<vtkSMProxy> Proxy;
    unsigned long Deleted = 0, Modified = 0; // observer tags
  };
  std::vector<Watch> Watched;
  // Registration of representations in the session's proxy manager.
  void Registration(vtkObject*, unsigned long event, void* data);
  void SessionEnding(vtkObject*, unsigned long, void*);
  void RemoveManagerObservers();
  vtkWeakPointer<vtkSMSessionProxyManager> Manager;
  unsigned long ManagerTags[3] = {0, 0, 0};
  bool Ending = false; // the session's proxy manager is being deleted
  vtkSMProxy* Unregistering = nullptr; // while its UnRegisterEvent is handled
};

#endif
