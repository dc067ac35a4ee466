// Gatun tests: vtkGatunReader's streaming-only output and vtkGatunStreamingRayCaster on it.
//
//   TestGatunReaderStreaming --temp DIR
//
// - StreamingOnly: the reader's output has the file's points and the selected point arrays
//   (same values as the full read), no cells and no cell arrays, field data naming the file
//   (absolute path) and its number of tetrahedra, and takes a small fraction of the full grid's
//   memory;
// - the STREAMING_ONLY() request, set downstream of a pass-through filter, gives the same
//   stand-in; asking for the mesh again re-executes the reader and gives the full grid; an
//   unchanged request does not re-execute it;
// - the mapper fed the stand-in (as data, with no reader behind it, and through the filter)
//   streams the file: its image equals the SetFileName image exactly, nothing is encoded; a
//   grid without the marker is still encoded and rendered as before;
// - a stand-in naming a missing file is an error naming it, not a crash.
// Needs X (run under xvfb-run). Exit status 0 pass, 1 fail.
#include "GatunTestDriverUtilities.h"
#include "MeshGenerators.h"

#include "vtkGatunReader.h"
#include "vtkGatunStreamingRayCaster.h"
#include "vtkGatunWriter.h"

#include <vtkCamera.h>
#include <vtkCellData.h>
#include <vtkColorTransferFunction.h>
#include <vtkFieldData.h>
#include <vtkImageData.h>
#include <vtkInformation.h>
#include <vtkInformationVector.h>
#include <vtkNew.h>
#include <vtkObjectFactory.h>
#include <vtkPassThrough.h>
#include <vtkPiecewiseFunction.h>
#include <vtkPointData.h>
#include <vtkRenderWindow.h>
#include <vtkRenderer.h>
#include <vtkSmartPointer.h>
#include <vtkStringArray.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridAlgorithm.h>
#include <vtkVolume.h>
#include <vtkVolumeProperty.h>
#include <vtkWindowToImageFilter.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

using gatuntest::Check;
using gatuntest::CheckFailures;
using gatuntest::ErrorLog;

// A consumer that asks its input for the streaming-only stand-in (or the mesh), as ParaView's
// "Gatun Volume" representation does, and passes the data on.
class vtkGatunTestStreamingConsumer : public vtkUnstructuredGridAlgorithm
{
public:
  static vtkGatunTestStreamingConsumer* New();
  vtkTypeMacro(vtkGatunTestStreamingConsumer, vtkUnstructuredGridAlgorithm);
  vtkSetMacro(Want, int);

protected:
  int RequestUpdateExtent(
    vtkInformation*, vtkInformationVector** in, vtkInformationVector*) override
  {
    in[0]->GetInformationObject(0)->Set(vtkGatunReader::STREAMING_ONLY(), this->Want);
    return 1;
  }
  int RequestData(vtkInformation*, vtkInformationVector** in, vtkInformationVector* out) override
  {
    vtkUnstructuredGrid::GetData(out)->ShallowCopy(vtkUnstructuredGrid::GetData(in[0]));
    return 1;
  }
  int Want = 0;
};
vtkStandardNewMacro(vtkGatunTestStreamingConsumer);

namespace
{
struct Scene
{
  vtkNew<vtkRenderWindow> Window;
  vtkNew<vtkRenderer> Renderer;
  vtkNew<vtkVolume> Volume;
  vtkNew<vtkVolumeProperty> Property;

  Scene()
  {
    this->Window->SetOffScreenRendering(1);
    this->Window->SetMultiSamples(0);
    this->Window->SetSize(200, 150);
    this->Window->AddRenderer(this->Renderer);
    this->Renderer->SetBackground(0.1, 0.2, 0.3);
    vtkNew<vtkColorTransferFunction> color;
    color->AddRGBPoint(0.5, 0.1, 0.2, 0.9);
    color->AddRGBPoint(1.5, 0.2, 0.9, 0.3);
    color->AddRGBPoint(2.4, 0.9, 0.1, 0.1);
    vtkNew<vtkPiecewiseFunction> opacity;
    opacity->AddPoint(0.5, 0.0);
    opacity->AddPoint(1.5, 0.5);
    opacity->AddPoint(2.4, 0.9);
    this->Property->SetColor(color);
    this->Property->SetScalarOpacity(opacity);
    this->Property->SetScalarOpacityUnitDistance(0.6);
    this->Property->SetInterpolationTypeToLinear();
    this->Volume->SetProperty(this->Property);
    this->Renderer->AddVolume(this->Volume);
  }

  // Render with `mapper` from the same oblique camera; the RGB pixels.
  std::vector<unsigned char> Render(vtkGatunStreamingRayCaster* mapper, const double bounds[6])
  {
    this->Volume->SetMapper(mapper);
    vtkCamera* c = this->Renderer->GetActiveCamera();
    c->SetPosition(0, 0, 1);
    c->SetFocalPoint(0, 0, 0);
    c->SetViewUp(0, 1, 0);
    this->Renderer->ResetCamera(const_cast<double*>(bounds));
    c->Azimuth(25);
    c->Elevation(35);
    c->OrthogonalizeViewUp();
    this->Renderer->ResetCameraClippingRange(const_cast<double*>(bounds));
    this->Window->Render();
    vtkNew<vtkWindowToImageFilter> grab;
    grab->SetInput(this->Window);
    grab->ReadFrontBufferOff();
    grab->ShouldRerenderOff();
    grab->SetInputBufferTypeToRGB();
    grab->Update();
    auto* s = vtkUnsignedCharArray::SafeDownCast(grab->GetOutput()->GetPointData()->GetScalars());
    return std::vector<unsigned char>(s->GetPointer(0), s->GetPointer(0) + s->GetNumberOfValues());
  }
};

int MaxDifference(const std::vector<unsigned char>& a, const std::vector<unsigned char>& b)
{
  if (a.size() != b.size())
  {
    return 256;
  }
  int max = 0;
  for (size_t k = 0; k < a.size(); ++k)
  {
    max = std::max(max, std::abs(int(a[k]) - int(b[k])));
  }
  return max;
}

long Lit(const std::vector<unsigned char>& image, const std::vector<unsigned char>& background)
{
  long n = 0;
  for (size_t k = 0; k + 2 < image.size(); k += 3)
  {
    bool differs = false;
    for (size_t c = 0; c < 3; ++c)
    {
      differs = differs || std::abs(int(image[k + c]) - int(background[k + c])) > 2;
    }
    n += differs ? 1 : 0;
  }
  return n;
}

// The stand-in's contents against the full grid and the file.
void CheckStandIn(vtkUnstructuredGrid* standIn, vtkUnstructuredGrid* full, const std::string& gtn,
  const std::string& what)
{
  Check(standIn->GetNumberOfCells() == 0, what + ": no cells");
  Check(standIn->GetNumberOfPoints() == full->GetNumberOfPoints(),
    what + ": the file's " + std::to_string(full->GetNumberOfPoints()) + " points");
  Check(standIn->GetCellData()->GetNumberOfArrays() == 0, what + ": no cell arrays");
  vtkDataArray* density = standIn->GetPointData()->GetArray("density");
  bool same = density && density->GetNumberOfTuples() == full->GetNumberOfPoints();
  for (vtkIdType i = 0; same && i < full->GetNumberOfPoints(); ++i)
  {
    same = density->GetTuple1(i) == full->GetPointData()->GetArray("density")->GetTuple1(i);
    double p[3], q[3];
    standIn->GetPoint(i, p);
    full->GetPoint(i, q);
    same = same && p[0] == q[0] && p[1] == q[1] && p[2] == q[2];
  }
  Check(same, what + ": points and the point array 'density' equal the full read's");
  const char* named = vtkGatunReader::GetStreamFileName(standIn);
  Check(named && std::filesystem::path(named).is_absolute() &&
      std::filesystem::equivalent(named, gtn),
    what + ": field data names the file by its absolute path (" + (named ? named : "none") + ")");
  auto* tets = vtkTypeInt64Array::SafeDownCast(
    standIn->GetFieldData()->GetAbstractArray(vtkGatunReader::GetStreamTetrahedraArrayName()));
  Check(tets && tets->GetNumberOfValues() == 1 && tets->GetValue(0) == full->GetNumberOfCells(),
    what + ": field data gives the file's number of tetrahedra");
}

int Run(const std::string& temp)
{
  std::filesystem::create_directories(temp);
  const std::string gtn = temp + "/stream.gtn";
  vtkSmartPointer<vtkUnstructuredGrid> grid = gatuntest::MakeCurvilinear(14, 12, 10, false);
  {
    vtkNew<vtkGatunWriter> writer;
    writer->SetInputData(grid);
    writer->SetFileName(gtn.c_str());
    if (!writer->Write())
    {
      Check(false, "write " + gtn);
      return 1;
    }
  }

  // The full read, for reference.
  vtkNew<vtkGatunReader> fullReader;
  fullReader->SetFileName(gtn.c_str());
  fullReader->Update();
  vtkUnstructuredGrid* full = fullReader->GetOutput();
  Check(full->GetNumberOfCells() == grid->GetNumberOfCells() && full->GetNumberOfCells() > 0 &&
      !fullReader->GetLastOutputWasStreamingOnly() && !vtkGatunReader::GetStreamFileName(full),
    "the default read gives the mesh, without the stream marker");

  // AddStreamMarkerTo: a copy of the mesh marked as the stand-in is, the output itself not.
  {
    vtkNew<vtkUnstructuredGrid> copy;
    copy->ShallowCopy(full);
    copy->SetFieldData(vtkNew<vtkFieldData>());
    const bool marked = fullReader->AddStreamMarkerTo(copy);
    const char* named = vtkGatunReader::GetStreamFileName(copy);
    auto* count = vtkTypeInt64Array::SafeDownCast(
      copy->GetFieldData()->GetAbstractArray(vtkGatunReader::GetStreamTetrahedraArrayName()));
    Check(marked && named && std::filesystem::equivalent(named, gtn) && count &&
        count->GetValue(0) == full->GetNumberOfCells() && !vtkGatunReader::GetStreamFileName(full) &&
        copy->GetNumberOfCells() == full->GetNumberOfCells(),
      "AddStreamMarkerTo marks a copy of the mesh with the file and its tetrahedra, not the output");
    // The file as decoded, not a FileName set since.
    const std::string decoded = fullReader->GetFileName();
    fullReader->SetFileName((temp + "/elsewhere.gtn").c_str());
    vtkNew<vtkUnstructuredGrid> later;
    fullReader->AddStreamMarkerTo(later);
    const char* laterName = vtkGatunReader::GetStreamFileName(later);
    Check(laterName && std::filesystem::equivalent(laterName, gtn),
      "AddStreamMarkerTo names the file that was decoded, not a FileName set since");
    fullReader->SetFileName(decoded.c_str());
    // Piece 1 of 2 of a one-piece file: nothing decoded there, nothing to stream.
    vtkNew<vtkGatunReader> second;
    second->SetFileName(gtn.c_str());
    second->UpdatePiece(1, 2, 0);
    vtkNew<vtkUnstructuredGrid> other;
    Check(second->GetOutput()->GetNumberOfCells() == 0 && !second->AddStreamMarkerTo(other) &&
        !vtkGatunReader::GetStreamFileName(other),
      "AddStreamMarkerTo refuses where the reader decoded nothing (piece 1 of a one-piece file)");
  }

  // StreamingOnly.
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(gtn.c_str());
  reader->StreamingOnlyOn();
  reader->Update();
  vtkUnstructuredGrid* standIn = reader->GetOutput();
  CheckStandIn(standIn, full, gtn, "StreamingOnly");
  const double fraction =
    double(standIn->GetActualMemorySize()) / double(full->GetActualMemorySize());
  std::cout << "  memory: stand-in " << standIn->GetActualMemorySize() << " KiB, full grid "
            << full->GetActualMemorySize() << " KiB (" << 100.0 * fraction << "%)\n";
  // Points (3 floats) and one float per point against that plus 5-6 tetrahedra per point of
  // 4 ids, an offset and a type (about 250 bytes per point): well under a quarter.
  Check(fraction < 0.25, "the stand-in takes a small fraction of the full grid's memory");
  Check(reader->GetLastOutputWasStreamingOnly() != 0, "LastOutputWasStreamingOnly");

  // The pipeline request, through a filter.
  vtkNew<vtkGatunReader> requested;
  requested->SetFileName(gtn.c_str());
  vtkNew<vtkPassThrough> pass;
  pass->SetInputConnection(requested->GetOutputPort());
  vtkNew<vtkGatunTestStreamingConsumer> consumer;
  consumer->SetInputConnection(pass->GetOutputPort());
  consumer->SetWant(1);
  consumer->Update();
  CheckStandIn(vtkUnstructuredGrid::SafeDownCast(consumer->GetOutputDataObject(0)), full, gtn,
    "STREAMING_ONLY request through vtkPassThrough");
  const vtkMTimeType madeAt = requested->GetOutputDataObject(0)->GetMTime();
  consumer->Modified();
  consumer->Update();
  Check(requested->GetOutputDataObject(0)->GetMTime() == madeAt,
    "the same request again does not re-execute the reader");
  consumer->SetWant(0);
  consumer->Update();
  auto* back = vtkUnstructuredGrid::SafeDownCast(consumer->GetOutputDataObject(0));
  Check(back->GetNumberOfCells() == full->GetNumberOfCells() &&
      !vtkGatunReader::GetStreamFileName(back) && !requested->GetLastOutputWasStreamingOnly(),
    "asking for the mesh again re-executes the reader and gives the whole grid");

  // A consumer that needs the cells (ConsumersNeedMesh): the request for the stand-in gives the
  // mesh, without executing again on the next request; cleared, the stand-in again.
  consumer->SetWant(1);
  requested->ConsumersNeedMeshOn();
  consumer->Update();
  auto cells = [&]() {
    return vtkUnstructuredGrid::SafeDownCast(consumer->GetOutputDataObject(0))->GetNumberOfCells();
  };
  Check(cells() == full->GetNumberOfCells() && !requested->GetLastOutputWasStreamingOnly(),
    "ConsumersNeedMesh: the stand-in requested, the mesh given");
  const vtkMTimeType meshAt = requested->GetOutputDataObject(0)->GetMTime();
  consumer->Modified();
  consumer->Update();
  Check(requested->GetOutputDataObject(0)->GetMTime() == meshAt,
    "ConsumersNeedMesh: the same request again does not re-execute the reader");
  requested->ConsumersNeedMeshOff();
  consumer->Update();
  Check(cells() == 0 && requested->GetLastOutputWasStreamingOnly() != 0,
    "ConsumersNeedMesh cleared: the stand-in again");
  consumer->SetWant(0);
  consumer->Update();

  // Rendering.
  Scene scene;
  double bounds[6];
  full->GetBounds(bounds);
  vtkNew<vtkGatunStreamingRayCaster> fromFile;
  fromFile->SetFileName(gtn.c_str());
  const std::vector<unsigned char> background = [&]() {
    scene.Volume->VisibilityOff();
    auto b = scene.Render(fromFile, bounds);
    scene.Volume->VisibilityOn();
    return b;
  }();
  const std::vector<unsigned char> reference = scene.Render(fromFile, bounds);
  Check(fromFile->GetLastRenderSucceeded() && Lit(reference, background) > 1000,
    "SetFileName renders the mesh (" + std::to_string(Lit(reference, background)) + " pixels)");

  vtkNew<vtkUnstructuredGrid> detached; // the stand-in as data, no reader behind it
  detached->ShallowCopy(standIn);
  vtkNew<vtkGatunStreamingRayCaster> fromStandIn;
  fromStandIn->SetInputData(detached);
  ErrorLog log;
  log.Watch(fromStandIn);
  const std::vector<unsigned char> image = scene.Render(fromStandIn, bounds);
  std::cout << "  stand-in vs SetFileName: max difference " << MaxDifference(image, reference)
            << "/255\n";
  Check(log.Messages.empty(), "no errors (" + log.All() + ")");
  Check(fromStandIn->GetLastRenderSucceeded() && fromStandIn->GetLastRenderFromFile() == 1 &&
      fromStandIn->GetNumberOfEncodes() == 0,
    "the stand-in as input: streamed from its file, nothing encoded");
  Check(MaxDifference(image, reference) == 0, "the stand-in's image equals the SetFileName image");

  vtkNew<vtkGatunStreamingRayCaster> throughFilter;
  consumer->SetWant(1);
  throughFilter->SetInputConnection(consumer->GetOutputPort());
  const std::vector<unsigned char> viaFilter = scene.Render(throughFilter, bounds);
  Check(throughFilter->GetLastRenderFromFile() == 1 && throughFilter->GetNumberOfEncodes() == 0 &&
      MaxDifference(viaFilter, reference) == 0 && requested->GetLastOutputWasStreamingOnly(),
    "through the requesting filter: the stand-in is made and streamed, same image");

  // A grid without the marker is rendered from its cells as before.
  vtkNew<vtkGatunStreamingRayCaster> fromGrid;
  fromGrid->SetInputData(full);
  const std::vector<unsigned char> encoded = scene.Render(fromGrid, bounds);
  Check(fromGrid->GetLastRenderSucceeded() && fromGrid->GetLastRenderFromFile() == 0 &&
      fromGrid->GetNumberOfEncodes() == 1 && MaxDifference(encoded, reference) <= 1,
    "the full grid is encoded and rendered as before (max difference " +
      std::to_string(MaxDifference(encoded, reference)) + ")");

  // A stand-in whose file has gone.
  const std::string missing = temp + "/gone.gtn";
  vtkNew<vtkUnstructuredGrid> orphan;
  orphan->ShallowCopy(standIn);
  vtkNew<vtkFieldData> fields;
  vtkNew<vtkStringArray> name;
  name->SetName(vtkGatunReader::GetStreamFileArrayName());
  name->InsertNextValue(missing);
  fields->AddArray(name);
  orphan->SetFieldData(fields);
  vtkNew<vtkGatunStreamingRayCaster> fromOrphan;
  fromOrphan->SetInputData(orphan);
  ErrorLog orphanLog;
  orphanLog.Watch(fromOrphan);
  scene.Render(fromOrphan, bounds);
  Check(!fromOrphan->GetLastRenderSucceeded() &&
      orphanLog.All().find("gone.gtn") != std::string::npos,
    "a stand-in naming a missing file is an error naming it (" + orphanLog.All() + ")");
  return 0;
}
} // namespace

int main(int argc, char* argv[])
{
  gatuntest::PrintEveryCheck();
  std::string temp;
  for (int i = 1; i + 1 < argc; ++i)
  {
    if (std::string(argv[i]) == "--temp")
    {
      temp = argv[i + 1];
    }
  }
  if (temp.empty())
  {
    std::cerr << "usage: TestGatunReaderStreaming --temp DIR\n";
    return 1;
  }
  const int rc = Run(temp);
  std::cout << (rc == 0 && CheckFailures() == 0 ? "PASS" : "FAIL") << "\n";
  return rc == 0 && CheckFailures() == 0 ? 0 : 1;
}
