# The vtkGatun VTK module: a reader and a writer for .gtn files, on top of the plain C++ core.
# vtkGatunMeshAdapter is a private class: the Python wrapper skips it because it speaks gatun::Mesh,
# a type Python cannot see. It is still exported, because the gatun tool converts meshes with it.
vtk_module_add_module(Gatun::vtkGatun
  CLASSES
    vtkGatunReader
    vtkGatunStreamingRayCaster
    vtkGatunWriter
  PRIVATE_CLASSES
    vtkGatunMeshAdapter)
# Static and position independent: the codec ends up inside libvtkGatun, with no extra .so to ship.
vtk_module_link(Gatun::vtkGatun PRIVATE gatun_core)

# `import vtkGatun` for Python users. The wrapper puts the extension module at
# vtkGatunPython/vtkGatun.*.so (PYTHON_PACKAGE is vtkGatunPython); this one-line shim beside the
# package lets the short name work from the same PYTHONPATH.
set(_gatun_python_dir "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
file(WRITE "${_gatun_python_dir}/vtkGatun.py"
  "\"\"\"Gatun: losslessly compressed tetrahedral meshes (.gtn) for VTK.\"\"\"\n"
  "from vtkGatunPython.vtkGatun import *  # noqa: F401,F403\n")
install(FILES "${_gatun_python_dir}/vtkGatun.py"
  DESTINATION "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages")
