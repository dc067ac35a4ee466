#include "vtkSMGatunReaderProxy.h"

#include "vtkCommand.h"
#include "vtkObjectFactory.h"
#include "vtkSMInputProperty.h"
#include "vtkSMPropertyHelper.h"
#include "vtkSMRepresentationProxy.h"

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
  for (const auto& watched : this->Watched)
  {
    if (vtkSMProxy* proxy = watched.first)
    {
      proxy->RemoveObserver(watched.second);
    }
  }
}

//------------------------------------------------------------------------------
bool vtkSMGatunReaderProxy::HasMeshConsumers(vtkSMProxy* ignore)
{
  for (unsigned int i = 0; i < this->GetNumberOfConsumers(); ++i)
  {
    // Data flows into pipeline proxies (filters, writers) through input properties. Other
    // consumers only refer to the reader: the time keeper, the animation helper, a filter's
    // implicit functions (for the input's bounds), and representations (see the class notes).
    vtkSMProxy* consumer = this->GetConsumerProxy(i);
    if (!consumer || consumer == ignore ||
      !vtkSMInputProperty::SafeDownCast(this->GetConsumerProperty(i)) ||
      !vtkSMSourceProxy::SafeDownCast(consumer) || vtkSMRepresentationProxy::SafeDownCast(consumer))
    {
      continue;
    }
    // The extraction ParaView connects to every source for selections (vtkSMSourceProxy::
    // CreateSelectionProxies); the "Extract Selection" filter is "ExtractSelection".
    const char* name = consumer->GetXMLName();
    if (name && std::strcmp(name, "PVExtractSelection") == 0)
    {
      continue;
    }
    return true;
  }
  return false;
}

//------------------------------------------------------------------------------
// Pushed at once: the consumer's own update, which comes next, must find the reader set.
void vtkSMGatunReaderProxy::UpdateConsumersNeedMesh(vtkSMProxy* ignore)
{
  if (!this->GetProperty(kProperty))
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
  this->UpdateConsumersNeedMesh();
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::WatchConsumer(vtkSMProxy* proxy)
{
  // (Dropped entries first: the list stays as long as the live consumers.)
  auto gone = [](const std::pair<vtkWeakPointer<vtkSMProxy>, unsigned long>& w) { return !w.first; };
  this->Watched.erase(std::remove_if(this->Watched.begin(), this->Watched.end(), gone), this->Watched.end());
  for (const auto& watched : this->Watched)
  {
    if (watched.first == proxy)
    {
      return;
    }
  }
  if (proxy)
  {
    this->Watched.emplace_back(
      proxy, proxy->AddObserver(vtkCommand::DeleteEvent, this, &vtkSMGatunReaderProxy::ConsumerDeleted));
  }
}

//------------------------------------------------------------------------------
void vtkSMGatunReaderProxy::ConsumerDeleted(vtkObject* caller, unsigned long, void*)
{
  this->UpdateConsumersNeedMesh(static_cast<vtkSMProxy*>(caller));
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
