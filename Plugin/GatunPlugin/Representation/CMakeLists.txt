# ParaView-only code of the plugin (nothing of ParaView goes into vtkGatun itself).
vtk_module_add_module(Gatun::vtkGatunParaView
  CLASSES
    vtkGatunVolumeRepresentation
    vtkSMGatunReaderProxy)
