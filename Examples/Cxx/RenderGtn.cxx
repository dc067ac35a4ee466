// Volume-render a compressed tetrahedral mesh while it decodes, with vtkGatunStreamingRayCaster
// in an offscreen VTK render window, and save the picture.
//
//   RenderGtn [IN.gtn] OUT.png [--size W H]
//
// Without IN.gtn it makes a small curvilinear grid (a warped annulus split into tetrahedra)
// with a "density" point array and writes it next to OUT.png as OUT.gtn first. The mapper
// streams the file itself (SetFileName): no vtkUnstructuredGrid is built. The colour and
// opacity ramps span the file's first point array (the mapper's default scalar), whose range
// ComputeScalarRange finds by streaming that array once. Needs an X display (run under
// xvfb-run without one).
// Exit status 0 on success.
#include <vtkCamera.h>
#include <vtkColorTransferFunction.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkFloatArray.h>
#include <vtkGatunStreamingRayCaster.h>
#include <vtkGatunWriter.h>
#include <vtkNew.h>
#include <vtkPNGWriter.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStructuredGrid.h>
#include <vtkUnstructuredGrid.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

namespace
{
vtkSmartPointer<vtkUnstructuredGrid> MakeGrid()
{
  const int ni = 30, nj = 40, nk = 20;
  vtkNew<vtkStructuredGrid> sg;
  sg->SetDimensions(ni, nj, nk);
  vtkNew<vtkPoints> points;
  vtkNew<vtkFloatArray> density;
  density->SetName("density");
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const double theta = 4.7 * j / (nj - 1), r = 1.0 + double(i) / (ni - 1);
        const double x = r * std::cos(theta), y = r * std::sin(theta), z = 0.1 * k;
        points->InsertNextPoint(x, y, z);
        density->InsertNextValue(static_cast<float>(std::exp(-x * x - y * y) + z));
      }
  sg->SetPoints(points);
  sg->GetPointData()->SetScalars(density);
  vtkNew<vtkDataSetTriangleFilter> tetrahedralize; // 5 tetrahedra per hexahedron
  tetrahedralize->SetInputData(sg);
  tetrahedralize->Update();
  return tetrahedralize->GetOutput();
}

std::string WithExtension(const std::string& path, const std::string& ext)
{
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  const bool hasExt = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  return (hasExt ? path.substr(0, dot) : path) + ext;
}
} // namespace

int main(int argc, char* argv[])
{
  std::vector<std::string> files;
  int width = 480, height = 360;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--size" && i + 2 < argc)
    {
      width = std::atoi(argv[i + 1]);
      height = std::atoi(argv[i + 2]);
      i += 2;
    }
    else
    {
      files.push_back(a);
    }
  }
  if (files.empty() || files.size() > 2 || width < 1 || height < 1)
  {
    std::cerr << "usage: RenderGtn [IN.gtn] OUT.png [--size W H]\n";
    return 2;
  }
  const std::string png = files.back();
  std::string gtn = files.size() == 2 ? files[0] : WithExtension(png, ".gtn");
  if (files.size() == 1)
  {
    vtkNew<vtkGatunWriter> writer;
    writer->SetInputData(MakeGrid());
    writer->SetFileName(gtn.c_str());
    if (writer->Write() != 1)
    {
      return 1;
    }
    std::cout << "wrote " << gtn << "\n";
  }

  // The mapper streams the file itself; its first point array is the default scalar.
  vtkNew<vtkGatunStreamingRayCaster> mapper;
  mapper->SetFileName(gtn.c_str());
  double range[2];
  if (!mapper->ComputeScalarRange(range)) // streams that one array once, no mesh built
  {
    return 1;
  }

  vtkNew<vtkColorTransferFunction> color;
  color->AddRGBPoint(range[0], 0.23, 0.30, 0.75);
  color->AddRGBPoint(0.5 * (range[0] + range[1]), 0.87, 0.87, 0.87);
  color->AddRGBPoint(range[1], 0.71, 0.02, 0.15);
  vtkNew<vtkPiecewiseFunction> opacity;
  opacity->AddPoint(range[0], 0.0);
  opacity->AddPoint(range[1], 0.8);
  vtkNew<vtkVolumeProperty> property;
  property->SetColor(color);
  property->SetScalarOpacity(opacity);
  double bounds[6];
  mapper->GetBounds(bounds);
  const double diagonal = std::sqrt((bounds[1] - bounds[0]) * (bounds[1] - bounds[0]) +
    (bounds[3] - bounds[2]) * (bounds[3] - bounds[2]) +
    (bounds[5] - bounds[4]) * (bounds[5] - bounds[4]));
  property->SetScalarOpacityUnitDistance(diagonal / 20.0);

  vtkNew<vtkVolume> volume;
  volume->SetMapper(mapper);
  volume->SetProperty(property);
  vtkNew<vtkRenderer> renderer;
  renderer->AddVolume(volume);
  renderer->SetBackground(0.1, 0.1, 0.15);
  vtkNew<vtkRenderWindow> window;
  window->SetOffScreenRendering(1);
  window->SetSize(width, height);
  window->AddRenderer(renderer);
  renderer->ResetCamera();
  renderer->GetActiveCamera()->Azimuth(30);
  renderer->GetActiveCamera()->Elevation(25);
  renderer->GetActiveCamera()->OrthogonalizeViewUp();
  renderer->ResetCameraClippingRange();
  window->Render();
  if (!mapper->GetLastRenderSucceeded())
  {
    return 1;
  }
  std::cout << gtn << ": scalar range [" << range[0] << ", " << range[1] << "], "
            << mapper->GetTetsDecoded() << " tetrahedra decoded, " << mapper->GetTetsTouched()
            << " touched, peak " << mapper->GetPeakLiveTets() << " live, "
            << mapper->GetTotalSeconds() << " s (first ray done after "
            << mapper->GetFirstPartialSeconds() << " s)\n";

  vtkNew<vtkWindowToImageFilter> grab;
  grab->SetInput(window);
  grab->ReadFrontBufferOff();
  grab->ShouldRerenderOff();
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputConnection(grab->GetOutputPort());
  writer->SetFileName(png.c_str());
  writer->Write();
  std::cout << "wrote " << png << " (" << width << "x" << height << ")\n";
  return 0;
}
