#include "vtkSMGatunReaderProxy.h"

#include "vtkCommand.h"
#include "vtkObjectFactory.h"
#include "vtkSMInputProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMProxyManager.h"
#include "vtkSMRepresentationProxy.h"
#include "vtkSMSessionProxyManager.h"

#include <algorithm>
#include <cstring>

vtkStandardNewMacro(vtkSMGatunReaderProxy);

namespace
{
constexpr const char* kProperty = "ConsumersNeedMesh";
}

//------------------------------------------------------------------------------
vtkSMGatunReaderProxy::vtkSMGatunReaderProxy() = default;

vtkSMGatunReaderProxy::~vtkSMGatunReaderProxy()
{
  this->RemoveManagerObservers();
  for (const auto& watched : this->Watched)
  {
    if (vtkSMProxy* proxy = watched.Proxy)
    {
      proxy->RemoveObserver(watched.Deleted);
      proxy->RemoveObserver(watched.Modified);
    }
  }
}

//------------------------------------------------------------------------------
// A representation that draws the reader's data as it is: a visible registered representation
// (one per view, e.g. UnstructuredGridRepresentation, SpreadSheetRepresentation) other than a
// Gatun Volume, which streams from the file. Its sub-representations (Surface, Outline, the
// Gatun Volume, ...) are consumers too, visible or not: the one that draws is chosen by the
// registered one's Representation.
bool vtkSMGatunReaderProxy::RepresentationNeedsMesh(vtkSMProxy* representation)
{
  // Registered ones only: the user's. Sub-representations are not registered (and once their
  // composite is deleted they lose their parent proxy, so nothing else tells them apart).
  vtkSMSessionProxyManager* manager = this->GetSessionProxyManager();
  if (representation == this->Unregistering || !manager ||
    !manager->IsProxyInGroup(representation, "representations"))
  {
    return false;
  }
  if (!representation->GetProperty("Visibility") ||
    vtkSMPropertyHelper(representation, "Visibility").GetAsInt() == 0)
  {
    return false;
  }
  if (!representation->GetProperty("Representation"))
  {
    return true;
  }
  const char* drawn = vtkSMPropertyHelper(representation, "Representation").GetAsString();
  return !drawn || std::strcmp(drawn, "Gatun Volume") != 0;
}

//------------------------------------------------------------------------------
bool vtkSMGatunReaderProxy::HasMeshConsumers(vtkSMProxy* ignore)
{
  for (unsigned int i = 0; i < this->GetNumberOfConsumers(); ++i)
  {
    // Data flows into pipeline proxies (filters, writers) and representations through input
    // properties. Other consumers only refer to the reader: the time keeper, the animation
    // helper, a filter's implicit functions (for the input's bounds).
    vtkSMProxy* consumer = this->GetConsumerProxy(i);
    if (!consumer || consumer == ignore || !vtkSMInputProperty::SafeDownCast(this->GetConsumerProperty(i)))
    {
      continue;
    }
    if (vtkSMRepresentationProxy::SafeDownCast(consumer))
    {
      if (this->RepresentationNeedsMesh(consumer))
      {
        return true;
      }
      continue;
    }
    // The extraction ParaView connects to every source for selections (vtkSMSourceProxy::
    // CreateSelectionProxies); the "Extract Selection" filter is "ExtractSelection".
    const char* name = consumer->GetXMLName();
    if (vtkSMSourceProxy::SafeDownCast(consumer) && !(name && std::strcmp(name, "PVExtractSelection") == 0))
    {
      return true;
    }
  }
  return false;
}

//------------------------------------------------------------------------------
// Pushed at once: the consumer's own update, which comes next, must find the reader set.
void vtkSMGatunReaderProxy::UpdateConsumersNeedMesh(vtkSMProxy* ignore)
{
  if (this->Ending || !this->GetProperty(kProperty))
  {
    return;
  }
  const int need = this->HasMeshConsumers(ignore) ? 1 : 0;
  vtkSMPropertyHelper helper(this, kProperty);
  if (helper.GetAsInt() == need)
  {
    return;
  }
  helper.Set(need);
  if (this->ObjectsCreated)
  {
    this->UpdateProperty(kProperty);
  }
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::CreateVTKObjects()
{
  this->Superclass::CreateVTKObjects();
  // A representation is connected before it is registered, and unregistered before it goes.
  vtkSMSessionProxyManager* manager = this->GetSessionProxyManager();
  if (manager && !this->Manager)
  {
    this->Manager = manager;
    this->ManagerTags[0] =
      manager->AddObserver(vtkCommand::RegisterEvent, this, &vtkSMGatunReaderProxy::Registration);
    this->ManagerTags[1] =
      manager->AddObserver(vtkCommand::UnRegisterEvent, this, &vtkSMGatunReaderProxy::Registration);
    this->ManagerTags[2] =
      manager->AddObserver(vtkCommand::DeleteEvent, this, &vtkSMGatunReaderProxy::SessionEnding);
  }
  this->UpdateConsumersNeedMesh();
}

//------------------------------------------------------------------------------
// The session's proxy manager is going (a disconnection, the end of the process): its proxies
// are deleted next, and nothing may be pushed to the server any more (at the end of the
// process that would touch torn-down protobuf state).
void vtkSMGatunReaderProxy::SessionEnding(vtkObject*, unsigned long, void*)
{
  this->Ending = true;
  this->RemoveManagerObservers();
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::RemoveManagerObservers()
{
  if (vtkSMSessionProxyManager* manager = this->Manager)
  {
    for (unsigned long tag : this->ManagerTags)
    {
      manager->RemoveObserver(tag);
    }
  }
  this->Manager = nullptr;
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::Registration(vtkObject*, unsigned long event, void* data)
{
  auto* info = static_cast<vtkSMProxyManager::RegisteredProxyInformation*>(data);
  if (!info || info->Type != vtkSMProxyManager::RegisteredProxyInformation::PROXY ||
    !vtkSMRepresentationProxy::SafeDownCast(info->Proxy))
  {
    return;
  }
  // (The event comes before an unregistered proxy leaves its group.)
  this->Unregistering = event == vtkCommand::UnRegisterEvent ? info->Proxy : nullptr;
  this->UpdateConsumersNeedMesh();
  this->Unregistering = nullptr;
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::WatchConsumer(vtkSMProxy* proxy)
{
  // (Dropped entries first: the list stays as long as the live consumers.)
  auto gone = [](const Watch& w) { return !w.Proxy; };
  this->Watched.erase(std::remove_if(this->Watched.begin(), this->Watched.end(), gone), this->Watched.end());
  if (!proxy ||
    std::any_of(this->Watched.begin(), this->Watched.end(), [proxy](const Watch& w) { return w.Proxy == proxy; }))
  {
    return;
  }
  Watch watch;
  watch.Proxy = proxy;
  watch.Deleted = proxy->AddObserver(vtkCommand::DeleteEvent, this, &vtkSMGatunReaderProxy::ConsumerDeleted);
  watch.Modified =
    proxy->AddObserver(vtkCommand::PropertyModifiedEvent, this, &vtkSMGatunReaderProxy::ConsumerModified);
  this->Watched.push_back(watch);
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::ConsumerDeleted(vtkObject* caller, unsigned long, void*)
{
  this->UpdateConsumersNeedMesh(static_cast<vtkSMProxy*>(caller));
}

//------------------------------------------------------------------------------
// A representation shown, hidden, or switched to or from Gatun Volume (the call data is the
// property's name).
void vtkSMGatunReaderProxy::ConsumerModified(vtkObject*, unsigned long, void* name)
{
  const char* property = static_cast<const char*>(name);
  if (property && (std::strcmp(property, "Visibility") == 0 || std::strcmp(property, "Representation") == 0))
  {
    this->UpdateConsumersNeedMesh();
  }
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::AddConsumer(vtkSMProperty* property, vtkSMProxy* proxy)
{
  this->Superclass::AddConsumer(property, proxy);
  this->WatchConsumer(proxy);
  this->UpdateConsumersNeedMesh();
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::RemoveConsumer(vtkSMProperty* property, vtkSMProxy* proxy)
{
  this->Superclass::RemoveConsumer(property, proxy);
  this->UpdateConsumersNeedMesh();
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::RemoveAllConsumers()
{
  this->Superclass::RemoveAllConsumers();
  this->UpdateConsumersNeedMesh();
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "HasMeshConsumers: " << this->HasMeshConsumers() << "\n";
}
