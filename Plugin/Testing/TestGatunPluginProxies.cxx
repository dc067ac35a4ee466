// Gatun plugin: the reader and writer proxies inside ParaView's server manager, in-process.
//
//   TestGatunPluginProxies <path to GatunPlugin.so> <scratch directory>
//
// Starts a built-in ParaView session, loads the plugin with the plugin manager and checks what
// the GUI and pvpython rely on:
//   - the proxy definitions exist; the reader factory picks GatunReader for *.gtn and lists
//     "Gatun compressed tetrahedral mesh (*.gtn)"; the writer factory offers .gtn for an
//     unstructured grid and not for polygonal data;
//   - the reader proxy lists the point/cell arrays, reports progress, delivers the written grid
//     bit for bit (counts and array ranges also through vtkPVDataInformation), and decodes only
//     the selected arrays;
//   - the writer proxy (made by the writer factory, as File > Save Data does) writes the same
//     bytes as vtkGatunWriter itself for the same grid and settings, with the defaults
//     KeepOriginalOrder=1, TetrahedralizeOnWrite=0, TryGenericCompressors=1, reads back bit for
//     bit, refuses hexahedra-like cells unless TetrahedralizeOnWrite is on.
// Any failed check prints "FAIL: ..." and the test exits non-zero.

#include "GatunTestUtilities.h"

#include "vtkGatunReader.h"
#include "vtkGatunWriter.h"

#include <vtkAlgorithm.h>
#include <vtkAppendFilter.h>
#include <vtkCallbackCommand.h>
#include <vtkCellData.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkDoubleArray.h>
#include <vtkFileSeriesWriter.h>
#include <vtkFloatArray.h>
#include <vtkImageData.h>
#include <vtkInitializationHelper.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPVArrayInformation.h>
#include <vtkPVDataInformation.h>
#include <vtkPVDataSetAttributesInformation.h>
#include <vtkPVTrivialProducer.h>
#include <vtkPointData.h>
#include <vtkProcessModule.h>
#include <vtkSMParaViewPipelineController.h>
#include <vtkSMPluginManager.h>
#include <vtkSMPropertyHelper.h>
#include <vtkSMProxyDefinitionManager.h>
#include <vtkSMProxyManager.h>
#include <vtkSMReaderFactory.h>
#include <vtkSMSession.h>
#include <vtkSMSessionProxyManager.h>
#include <vtkSMSourceProxy.h>
#include <vtkSMWriterFactory.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>

#include <vtksys/SystemTools.hxx>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

namespace
{
int Failures = 0;

void Check(bool ok, const std::string& what)
{
  if (!ok)
  {
    ++Failures;
    std::cerr << "FAIL: " << what << "\n";
  }
  else
  {
    std::cout << "ok: " << what << "\n";
  }
}

bool FileExists(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return f.good();
}

std::vector<char> FileBytes(const std::string& path)
{
  std::ifstream f(path, std::ios::binary);
  return std::vector<char>(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

// A tetrahedralized nx*ny*nz block of points (5 tetrahedra per voxel): float point scalar
// "temperature" (active scalars), double point vector "velocity", int cell array "material"
// (repeated per tetrahedron).
vtkSmartPointer<vtkUnstructuredGrid> MakeTetGrid(int nx = 12, int ny = 10, int nz = 8)
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(nx, ny, nz);
  image->SetOrigin(-1.0, 0.5, 2.0);
  image->SetSpacing(0.25, 0.3, 0.35);
  const vtkIdType np = image->GetNumberOfPoints();
  vtkNew<vtkFloatArray> temperature;
  temperature->SetName("temperature");
  temperature->SetNumberOfTuples(np);
  vtkNew<vtkDoubleArray> velocity;
  velocity->SetName("velocity");
  velocity->SetNumberOfComponents(3);
  velocity->SetNumberOfTuples(np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    double p[3];
    image->GetPoint(i, p);
    temperature->SetValue(i, static_cast<float>(300.0 + 40.0 * std::sin(p[0] * 2.1) * std::cos(p[1] * 1.3) + 7.0 * p[2]));
    velocity->SetTuple3(i, p[1] * p[2], -p[0], 0.1 * p[0] * p[1]);
  }
  image->GetPointData()->SetScalars(temperature);
  image->GetPointData()->AddArray(velocity);
  vtkNew<vtkIntArray> material;
  material->SetName("material");
  material->SetNumberOfTuples(image->GetNumberOfCells());
  for (vtkIdType c = 0; c < image->GetNumberOfCells(); ++c)
  {
    material->SetValue(c, static_cast<int>(c % 7) - 3);
  }
  image->GetCellData()->AddArray(material);

  vtkNew<vtkDataSetTriangleFilter> tetra;
  tetra->SetInputData(image);
  tetra->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = tetra->GetOutput();
  return grid;
}

// The same block as voxels (not tetrahedra), with its point scalar.
vtkSmartPointer<vtkUnstructuredGrid> MakeVoxelGrid()
{
  vtkNew<vtkImageData> image;
  image->SetDimensions(5, 4, 3);
  vtkNew<vtkFloatArray> s;
  s->SetName("s");
  s->SetNumberOfTuples(image->GetNumberOfPoints());
  for (vtkIdType i = 0; i < image->GetNumberOfPoints(); ++i)
  {
    s->SetValue(i, static_cast<float>(i) * 0.5f);
  }
  image->GetPointData()->SetScalars(s);
  vtkNew<vtkAppendFilter> append;
  append->AddInputData(image);
  append->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = append->GetOutput();
  return grid;
}

bool WriteDirect(vtkUnstructuredGrid* grid, const std::string& path, bool keepOrder)
{
  std::remove(path.c_str());
  vtkNew<vtkGatunWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(path.c_str());
  writer->SetKeepOriginalOrder(keepOrder);
  return writer->Write() == 1 && FileExists(path);
}

vtkSmartPointer<vtkUnstructuredGrid> ReadDirect(const std::string& path)
{
  vtkNew<vtkGatunReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkSmartPointer<vtkUnstructuredGrid> grid = reader->GetOutput();
  return grid;
}

bool ListContains(vtkSMProxy* proxy, const char* property, const std::string& name)
{
  vtkSMPropertyHelper helper(proxy, property);
  for (unsigned int i = 0; i < helper.GetNumberOfElements(); ++i)
  {
    const char* value = helper.GetAsString(i);
    if (value && name == value)
    {
      return true;
    }
  }
  return false;
}

std::vector<double> Range(vtkDataArray* array, int component)
{
  double r[2];
  array->GetRange(r, component);
  return { r[0], r[1] };
}

struct ProgressCounter
{
  int Events = 0;
  int Intermediate = 0; // strictly between 0 and 1
  static void Callback(vtkObject* caller, unsigned long, void* clientData, void* callData)
  {
    auto* self = static_cast<ProgressCounter*>(clientData);
    const double p = callData ? *static_cast<double*>(callData) : -1.0;
    (void)caller;
    ++self->Events;
    if (p > 0.0 && p < 1.0)
    {
      ++self->Intermediate;
    }
  }
};

// A PVTrivialProducer proxy that hands `data` to the pipeline (built-in session only).
vtkSmartPointer<vtkSMSourceProxy> Producer(vtkSMSessionProxyManager* pxm,
  vtkSMParaViewPipelineController* controller, vtkDataObject* data)
{
  vtkSmartPointer<vtkSMSourceProxy> producer;
  producer.TakeReference(
    vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("sources", "PVTrivialProducer")));
  controller->InitializeProxy(producer);
  producer->UpdateVTKObjects();
  vtkPVTrivialProducer::SafeDownCast(producer->GetClientSideObject())->SetOutput(data);
  producer->UpdatePipeline();
  return producer;
}

// Writes `producer`'s output through the writer the factory picks for `path`.
vtkSmartPointer<vtkSMSourceProxy> FactoryWriter(vtkSMSourceProxy* producer, const std::string& path)
{
  vtkSMWriterFactory* factory = vtkSMProxyManager::GetProxyManager()->GetWriterFactory();
  vtkSmartPointer<vtkSMSourceProxy> writer;
  writer.TakeReference(vtkSMSourceProxy::SafeDownCast(factory->CreateWriter(path.c_str(), producer)));
  return writer;
}

bool RunWriter(vtkSMSourceProxy* writer, const std::string& path)
{
  std::remove(path.c_str());
  writer->UpdateVTKObjects();
  writer->UpdatePipeline();
  return FileExists(path);
}
} // namespace

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: " << argv[0] << " <GatunPlugin.so> <scratch directory>\n";
    return 2;
  }
  const std::string pluginPath = argv[1];
  const std::string dir = argv[2];
  if (!vtksys::SystemTools::MakeDirectory(dir))
  {
    std::cerr << "FAIL: cannot create the scratch directory " << dir << "\n";
    return 1;
  }

  if (!vtkInitializationHelper::Initialize(argv[0], vtkProcessModule::PROCESS_CLIENT))
  {
    std::cerr << "FAIL: vtkInitializationHelper::Initialize\n";
    return 1;
  }
  const vtkIdType sessionId = vtkSMSession::ConnectToSelf();
  vtkSMProxyManager* proxyManager = vtkSMProxyManager::GetProxyManager();
  proxyManager->SetActiveSession(sessionId);
  vtkSMSession* session =
    vtkSMSession::SafeDownCast(vtkProcessModule::GetProcessModule()->GetSession(sessionId));
  vtkNew<vtkSMParaViewPipelineController> controller;
  controller->InitializeSession(session);
  vtkSMSessionProxyManager* pxm = proxyManager->GetActiveSessionProxyManager();

  {
    // ---- the plugin and its definitions ------------------------------------------------------
    Check(proxyManager->GetPluginManager()->LoadLocalPlugin(pluginPath.c_str()),
      "LoadLocalPlugin(" + pluginPath + ")");
    vtkSMProxyDefinitionManager* definitions = pxm->GetProxyDefinitionManager();
    Check(definitions->HasDefinition("sources", "GatunReader"), "sources/GatunReader defined");
    Check(definitions->HasDefinition("writers", "GatunWriter"), "writers/GatunWriter defined");
    if (Failures)
    {
      std::cerr << "the plugin did not load; stopping\n";
      return 1;
    }

    // ---- test data, written by the module's own writer ---------------------------------------
    vtkSmartPointer<vtkUnstructuredGrid> grid = MakeTetGrid();
    const std::string direct = dir + "/direct.gtn";
    Check(grid->GetNumberOfCells() > 0 && grid->IsHomogeneous() &&
        grid->GetCellType(0) == VTK_TETRA,
      "test grid is " + std::to_string(grid->GetNumberOfCells()) + " tetrahedra");
    Check(WriteDirect(grid, direct, true), "vtkGatunWriter wrote " + direct);

    // ---- reader factory (File > Open) --------------------------------------------------------
    vtkSMReaderFactory* readers = proxyManager->GetReaderFactory();
    const bool canRead = readers->CanReadFile(direct.c_str(), session);
    Check(canRead && readers->GetReaderName() &&
        std::string(readers->GetReaderName()) == "GatunReader" &&
        std::string(readers->GetReaderGroup()) == "sources",
      "reader factory picks sources/GatunReader for .gtn");
    const std::string types = readers->GetSupportedFileTypes(session);
    Check(types.find("Gatun compressed tetrahedral mesh (*.gtn)") != std::string::npos,
      "File > Open lists \"Gatun compressed tetrahedral mesh (*.gtn)\"");

    // ---- reader proxy ------------------------------------------------------------------------
    vtkSmartPointer<vtkSMSourceProxy> reader;
    reader.TakeReference(vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("sources", "GatunReader")));
    Check(reader != nullptr, "NewProxy(sources, GatunReader)");
    controller->PreInitializeProxy(reader);
    vtkSMPropertyHelper(reader, "FileName").Set(direct.c_str());
    reader->UpdateVTKObjects();
    reader->UpdatePipelineInformation();
    controller->PostInitializeProxy(reader);
    controller->RegisterPipelineProxy(reader, "direct.gtn");
    Check(ListContains(reader, "PointArrayInfo", "temperature") &&
        ListContains(reader, "PointArrayInfo", "velocity"),
      "PointArrayInfo lists temperature and velocity");
    Check(ListContains(reader, "CellArrayInfo", "material"), "CellArrayInfo lists material");

    auto* readerAlgorithm = vtkAlgorithm::SafeDownCast(reader->GetClientSideObject());
    reader->UpdatePipeline();

    vtkPVDataInformation* info = reader->GetDataInformation(0);
    Check(info->GetDataSetType() == VTK_UNSTRUCTURED_GRID, "reader output is a vtkUnstructuredGrid");
    Check(info->GetNumberOfPoints() == grid->GetNumberOfPoints(),
      "point count " + std::to_string(info->GetNumberOfPoints()) + " == " +
        std::to_string(grid->GetNumberOfPoints()));
    Check(info->GetNumberOfCells() == grid->GetNumberOfCells(),
      "cell count " + std::to_string(info->GetNumberOfCells()) + " == " +
        std::to_string(grid->GetNumberOfCells()));
    vtkPVArrayInformation* tInfo = info->GetPointDataInformation()->GetArrayInformation("temperature");
    const std::vector<double> tRange = Range(grid->GetPointData()->GetArray("temperature"), 0);
    Check(tInfo && tInfo->GetComponentRange(0)[0] == tRange[0] &&
        tInfo->GetComponentRange(0)[1] == tRange[1],
      "temperature range through the proxy equals the original's [" + std::to_string(tRange[0]) +
        ", " + std::to_string(tRange[1]) + "]");
    vtkPVArrayInformation* mInfo = info->GetCellDataInformation()->GetArrayInformation("material");
    Check(mInfo && mInfo->GetComponentRange(0)[0] == -3 && mInfo->GetComponentRange(0)[1] == 3,
      "material range through the proxy is [-3, 3]");
    auto* readerOutput = vtkUnstructuredGrid::SafeDownCast(readerAlgorithm->GetOutputDataObject(0));
    const std::string readDiff = gatuntest::CompareExact(grid, readerOutput);
    Check(readDiff.empty(), "reader proxy output equals the written grid bit for bit" +
        (readDiff.empty() ? std::string() : ": " + readDiff));

    // Array selection: disabled arrays are not decoded.
    vtkSMPropertyHelper status(reader, "PointArrayStatus");
    const char* selection[] = { "temperature", "0", "velocity", "1" };
    status.SetNumberOfElements(4);
    for (unsigned int i = 0; i < 4; ++i)
    {
      status.Set(i, selection[i]);
    }
    reader->UpdateVTKObjects();
    reader->UpdatePipeline();
    info = reader->GetDataInformation(0);
    Check(info->GetPointDataInformation()->GetArrayInformation("temperature") == nullptr &&
        info->GetPointDataInformation()->GetArrayInformation("velocity") != nullptr &&
        info->GetCellDataInformation()->GetArrayInformation("material") != nullptr,
      "PointArrayStatus temperature=0 drops only temperature");
    Check(info->GetNumberOfPoints() == grid->GetNumberOfPoints() &&
        info->GetNumberOfCells() == grid->GetNumberOfCells(),
      "counts unchanged under an array selection");
    vtkSMPropertyHelper cellStatus(reader, "CellArrayStatus");
    cellStatus.SetNumberOfElements(2);
    cellStatus.Set(0, "material");
    cellStatus.Set(1, "0");
    reader->UpdateVTKObjects();
    reader->UpdatePipeline();
    info = reader->GetDataInformation(0);
    Check(info->GetCellDataInformation()->GetArrayInformation("material") == nullptr,
      "CellArrayStatus material=0 drops material");
    controller->UnRegisterProxy(reader);

    // Progress: the decoder reports every 65536 tetrahedra, so this needs a bigger mesh.
    {
      vtkSmartPointer<vtkUnstructuredGrid> big = MakeTetGrid(26, 26, 26);
      const std::string bigPath = dir + "/big.gtn";
      Check(big->GetNumberOfCells() > 65536 && WriteDirect(big, bigPath, true),
        "vtkGatunWriter wrote " + std::to_string(big->GetNumberOfCells()) + " tetrahedra");
      vtkSmartPointer<vtkSMSourceProxy> bigReader;
      bigReader.TakeReference(
        vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("sources", "GatunReader")));
      controller->PreInitializeProxy(bigReader);
      vtkSMPropertyHelper(bigReader, "FileName").Set(bigPath.c_str());
      bigReader->UpdateVTKObjects();
      controller->PostInitializeProxy(bigReader);
      ProgressCounter progress;
      vtkNew<vtkCallbackCommand> progressCommand;
      progressCommand->SetCallback(&ProgressCounter::Callback);
      progressCommand->SetClientData(&progress);
      vtkAlgorithm::SafeDownCast(bigReader->GetClientSideObject())
        ->AddObserver(vtkCommand::ProgressEvent, progressCommand);
      bigReader->UpdatePipeline();
      Check(progress.Intermediate > 0,
        "reader reports progress (" + std::to_string(progress.Events) + " events, " +
          std::to_string(progress.Intermediate) + " strictly between 0 and 1)");
      Check(bigReader->GetDataInformation(0)->GetNumberOfCells() == big->GetNumberOfCells(),
        "big mesh cell count through the proxy");
    }

    // ---- writer factory (File > Save Data) ---------------------------------------------------
    vtkSMWriterFactory* writers = proxyManager->GetWriterFactory();
    vtkSmartPointer<vtkSMSourceProxy> producer = Producer(pxm, controller, grid);
    const std::string writerTypes = writers->GetSupportedFileTypes(producer);
    // (The writer factory formats its entries as "description(*.ext )".)
    Check(writerTypes.find("Gatun compressed tetrahedral mesh(*.gtn") != std::string::npos,
      "File > Save Data offers .gtn for an unstructured grid (offered: " + writerTypes + ")");
    vtkSmartPointer<vtkSMSourceProxy> sphere;
    sphere.TakeReference(vtkSMSourceProxy::SafeDownCast(pxm->NewProxy("sources", "SphereSource")));
    controller->InitializeProxy(sphere);
    sphere->UpdateVTKObjects();
    sphere->UpdatePipeline();
    const std::string polyTypes = writers->GetSupportedFileTypes(sphere);
    Check(!polyTypes.empty() && polyTypes.find("*.gtn") == std::string::npos,
      "File > Save Data does not offer .gtn for polygonal data");

    // ---- writer proxy: same bytes as vtkGatunWriter, read back bit for bit -------------------
    const std::string viaProxy = dir + "/proxy.gtn";
    vtkSmartPointer<vtkSMSourceProxy> writer = FactoryWriter(producer, viaProxy);
    Check(writer && std::string(writer->GetXMLName()) == "GatunWriter",
      "writer factory makes a GatunWriter for .gtn");
    if (writer)
    {
      Check(vtkSMPropertyHelper(writer, "KeepOriginalOrder").GetAsInt() == 1 &&
          vtkSMPropertyHelper(writer, "TetrahedralizeOnWrite").GetAsInt() == 0 &&
          vtkSMPropertyHelper(writer, "TryGenericCompressors").GetAsInt() == 1,
        "writer defaults KeepOriginalOrder=1 TetrahedralizeOnWrite=0 TryGenericCompressors=1");
      Check(RunWriter(writer, viaProxy), "writer proxy wrote " + viaProxy);
      const std::vector<char> a = FileBytes(direct), b = FileBytes(viaProxy);
      Check(!a.empty() && a == b,
        "writer proxy's file is byte-identical to vtkGatunWriter's (" + std::to_string(b.size()) +
          " vs " + std::to_string(a.size()) + " bytes)");
      const std::string backDiff = gatuntest::CompareExact(grid, ReadDirect(viaProxy));
      Check(backDiff.empty(), "writer proxy's file reads back bit for bit" +
          (backDiff.empty() ? std::string() : ": " + backDiff));

      // KeepOriginalOrder=0: the same bytes as the module writer with that setting, and the
      // same points and cells in the codec's order.
      const std::string unorderedDirect = dir + "/direct-unordered.gtn";
      const std::string unorderedProxy = dir + "/proxy-unordered.gtn";
      Check(WriteDirect(grid, unorderedDirect, false), "vtkGatunWriter KeepOriginalOrder=0");
      vtkSMPropertyHelper(writer, "FileName").Set(unorderedProxy.c_str());
      vtkSMPropertyHelper(writer, "KeepOriginalOrder").Set(0);
      Check(RunWriter(writer, unorderedProxy), "writer proxy KeepOriginalOrder=0 wrote a file");
      Check(FileBytes(unorderedProxy) == FileBytes(unorderedDirect),
        "KeepOriginalOrder=0 reaches the writer (bytes equal vtkGatunWriter's)");
      Check(FileBytes(unorderedProxy) != b, "KeepOriginalOrder=0 changes the file");
      const std::string unorderedDiff =
        gatuntest::CompareUnordered(grid, ReadDirect(unorderedProxy));
      Check(unorderedDiff.empty(), "KeepOriginalOrder=0 file holds the same mesh" +
          (unorderedDiff.empty() ? std::string() : ": " + unorderedDiff));

      // TryGenericCompressors=0 reaches the writer: the file still decodes to the same grid.
      const std::string plainProxy = dir + "/proxy-nogeneric.gtn";
      vtkSMPropertyHelper(writer, "FileName").Set(plainProxy.c_str());
      vtkSMPropertyHelper(writer, "KeepOriginalOrder").Set(1);
      vtkSMPropertyHelper(writer, "TryGenericCompressors").Set(0);
      Check(RunWriter(writer, plainProxy), "writer proxy TryGenericCompressors=0 wrote a file");
      const std::string plainDiff = gatuntest::CompareExact(grid, ReadDirect(plainProxy));
      Check(plainDiff.empty(), "TryGenericCompressors=0 file reads back bit for bit" +
          (plainDiff.empty() ? std::string() : ": " + plainDiff));
      auto* series = vtkFileSeriesWriter::SafeDownCast(writer->GetClientSideObject());
      auto* coreWriter = series ? vtkGatunWriter::SafeDownCast(series->GetWriter()) : nullptr;
      Check(coreWriter && !coreWriter->GetTryGenericCompressors() && coreWriter->GetKeepOriginalOrder(),
        "TryGenericCompressors=0 and KeepOriginalOrder=1 set on the vtkGatunWriter");
    }

    // ---- non-tetrahedral input ---------------------------------------------------------------
    vtkSmartPointer<vtkUnstructuredGrid> voxels = MakeVoxelGrid();
    vtkSmartPointer<vtkSMSourceProxy> voxelProducer = Producer(pxm, controller, voxels);
    const std::string voxelPath = dir + "/voxels.gtn";
    vtkSmartPointer<vtkSMSourceProxy> voxelWriter = FactoryWriter(voxelProducer, voxelPath);
    Check(voxelWriter != nullptr, "writer factory makes a writer for a voxel grid");
    if (voxelWriter)
    {
      std::string errors;
      {
        std::cout << "(an error about cell 0 being a vtkVoxel is expected next)" << std::endl;
        gatuntest::OutputCapture capture;
        Check(!RunWriter(voxelWriter, voxelPath), "voxels are refused with TetrahedralizeOnWrite=0");
        errors = capture.Errors();
      }
      Check(gatuntest::Contains(errors, "cell"), "the refusal is an error naming the cell: " + errors);
      Check(!FileExists(voxelPath + ".tmp"), "no temporary file is left behind");
      vtkSMPropertyHelper(voxelWriter, "TetrahedralizeOnWrite").Set(1);
      Check(RunWriter(voxelWriter, voxelPath), "TetrahedralizeOnWrite=1 writes the voxel grid");
      vtkSmartPointer<vtkUnstructuredGrid> back = ReadDirect(voxelPath);
      Check(back->GetNumberOfPoints() == voxels->GetNumberOfPoints() &&
          back->GetNumberOfCells() >= 5 * voxels->GetNumberOfCells() && back->IsHomogeneous() &&
          back->GetCellType(0) == VTK_TETRA,
        "tetrahedralized voxel grid: " + std::to_string(back->GetNumberOfPoints()) + " points, " +
          std::to_string(back->GetNumberOfCells()) + " tetrahedra");
    }
  }

  vtkProcessModule::GetProcessModule()->UnRegisterSession(sessionId);
  vtkInitializationHelper::Finalize();
  if (Failures)
  {
    std::cerr << Failures << " check(s) failed\n";
    return 1;
  }
  std::cout << "all checks passed\n";
  return 0;
}
