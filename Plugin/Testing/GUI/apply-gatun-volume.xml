<?xml version="1.0" ?>
<!-- Played by TestGatunGUI.sh: press Apply, then choose the plugin's "Gatun Volume" representation
     (vtkGatunStreamingRayCaster) in the representation toolbar, which renders with it. (ParaView's
     own "Volume" asks for confirmation in a modal dialog first; "Gatun Volume" does not.) -->
<pqevents>
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
  <pqevent object="pqClientMainWindow/representationToolbar/displayRepresentation/comboBox" command="activated" arguments="Gatun Volume" />
</pqevents>
