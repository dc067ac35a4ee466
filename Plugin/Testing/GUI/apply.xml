<?xml version="1.0" ?>
<!-- Played by TestGatunGUI.sh after paraview has opened the .gtn given with (- -data): press Apply
     in the Properties panel, so the reader runs and the mesh is shown. -->
<pqevents>
  <pqevent object="pqClientMainWindow/propertiesDock/propertiesPanel/Accept" command="activate" arguments="" />
</pqevents>
