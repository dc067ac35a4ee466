// gatun: command-line front end of the Gatun codec.
//
//   gatun compress IN OUT.gtn [--no-order] [--tetrahedralize] [--pieces N]
//   gatun decompress IN.gtn OUT.vtu
//   gatun info IN [--commands] [--no-order] [--tetrahedralize] [--pieces N]
//   gatun verify IN [--tetrahedralize] [--pieces N]
//   gatun render IN.gtn OUT.png|OUT.exr [options]   (RenderCommand.cxx)
//
// Exit status: 0 success (verify: bit-exact), 1 verify found a difference, 2 any error.
// Every error goes to stderr as one message naming the file and the problem.

#include "vtkGatunMeshAdapter.h"
#include "vtkGatunReader.h"
#include "vtkGatunWriter.h"

#include "vtkAppendFilter.h"
#include "vtkCommand.h"
#include "vtkDataObjectTreeIterator.h"
#include "vtkDataSetReader.h"
#include "vtkDataSetTriangleFilter.h"
#include "vtkExodusIIReader.h"
#include "vtkFieldData.h"
#include "vtkLogger.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkOutputWindow.h"
#include "vtkSmartPointer.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLPUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridReader.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include "gatun/Gatun.h"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

int gatunRender(int argc, char** argv); // RenderCommand.cxx

namespace
{
constexpr int ExitOk = 0;
constexpr int ExitDifferent = 1;
constexpr int ExitError = 2;

const char* const Usage = R"(gatun: lossless compression of tetrahedral meshes (.gtn)

usage:
  gatun compress IN OUT.gtn [--no-order] [--tetrahedralize] [--pieces N]
      Compress a mesh (.vtu, .pvtu, legacy .vtk, ExodusII .ex2/.exo/.e, or .gtn).
      --no-order        do not store the original point/cell/vertex order (smaller file;
                        every value stays bit-exact for its point or cell)
      --tetrahedralize  split non-tetrahedral cells first (NOT lossless for those cells)
      --pieces N        split into N spatially compact pieces coded independently (format
                        2.0: parallel decode, one share per process); default 1 (format 1.0)
  gatun decompress IN.gtn OUT.vtu
      Write the mesh as a VTK XML unstructured grid (binary, appended).
  gatun info IN [--commands] [--no-order] [--tetrahedralize] [--pieces N]
      IN.gtn: header, arrays, and the size of every section in bytes and bits per tetrahedron.
      --commands also decodes and re-encodes the mesh in memory to report the command
      histogram and the FACE order table, which the file itself does not hold.
      IN a mesh file: encode it in memory (in N pieces) and report the same figures.
  gatun verify IN [--tetrahedralize] [--pieces N]
      Round trip IN (a mesh file or a .gtn) through the codec and through VTK in memory and
      compare bit for bit (with N pieces: through the multi-piece format). Exit 0 if
      identical, 1 if different, 2 on error.
  gatun render IN.gtn OUT.png|OUT.exr [--size W H] [--azimuth A] [--elevation E]
               [--array NAME] [--integrator exact|sampled] [--step S] [--alpha]
               [--range LO HI] [--unit-distance U] [--threads N] [--max-ray-memory MIB]
      Volume-render IN.gtn while it decodes (no window needed). Camera fitted to the bounds
      (view angle 30, like vtkRenderer::ResetCamera), then rotated by azimuth / elevation in
      degrees; default size 512 512. A cool-to-warm colour ramp and linear opacity over the
      array's range (found by streaming the array once, or --range), unit distance
      diagonal/50. NAME: a point array (else a cell array); default the first point array.
      .png: 8 bits over black (--alpha: RGBA); .exr: float RGBA, premultiplied.
      --max-ray-memory: most MiB for the rays in flight (default 64, 0: no bound); an image
      that needs more is rendered in slabs of rows, decoding the file once per slab.
  gatun --help

A progress bar is drawn on stderr when it is a terminal.
)";

//------------------------------------------------------------------------------
// VTK reports problems through its output window, often from objects deep inside a reader.
// Collect error text here so the tool prints one message naming the file, instead of VTK's
// multi-line dumps with source paths; warnings are passed on at once.
class ToolOutputWindow : public vtkOutputWindow
{
public:
  static ToolOutputWindow* New();
  vtkTypeMacro(ToolOutputWindow, vtkOutputWindow);

  void DisplayErrorText(const char* text) override
  {
    const std::string message = Strip(text);
    // The executive's echo of a failed request adds nothing to the algorithm's own message.
    if (message.find("returned failure for request") == std::string::npos)
    {
      this->Errors.push_back(message);
    }
  }
  void DisplayWarningText(const char* text) override
  {
    std::cerr << "gatun: warning: " << Strip(text) << "\n";
  }
  void DisplayGenericWarningText(const char* text) override { this->DisplayWarningText(text); }
  void DisplayText(const char* text) override { std::cerr << text; }

  // All errors since the last call, joined; "" when there were none.
  std::string TakeErrors()
  {
    std::string joined;
    for (const std::string& e : this->Errors)
    {
      const bool sentence = !joined.empty() && joined.back() == '.';
      joined += (joined.empty() ? "" : sentence ? " " : "; ") + e;
    }
    this->Errors.clear();
    return joined;
  }

private:
  // "ERROR: In file.cxx, line 12\nvtkFoo (0x1234): message\n\n" -> "message"
  static std::string Strip(const char* text)
  {
    std::string s = text ? text : "";
    const size_t line = s.find('\n');
    const size_t cls = s.find("): ", line == std::string::npos ? 0 : line);
    if (cls != std::string::npos)
    {
      s = s.substr(cls + 3);
    }
    while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back())))
    {
      s.pop_back();
    }
    return s;
  }

  std::vector<std::string> Errors;
};
vtkStandardNewMacro(ToolOutputWindow);

ToolOutputWindow* Output()
{
  return static_cast<ToolOutputWindow*>(vtkOutputWindow::GetInstance());
}

//------------------------------------------------------------------------------
// A one-line progress bar; drawn only for a terminal so logs and pipes stay clean.
class ProgressBar : public vtkCommand
{
public:
  static ProgressBar* New() { return new ProgressBar; }
  std::string Label;

  void Execute(vtkObject*, unsigned long event, void* data) override
  {
    if (!isatty(STDERR_FILENO))
    {
      return;
    }
    if (event == vtkCommand::EndEvent)
    {
      std::cerr << "\r" << std::string(this->Label.size() + 40, ' ') << "\r" << std::flush;
      return;
    }
    const double fraction = std::clamp(*static_cast<double*>(data), 0.0, 1.0);
    const int width = 30, filled = static_cast<int>(fraction * width + 0.5);
    const int percent = static_cast<int>(fraction * 100 + 0.5);
    if (percent == this->LastPercent)
    {
      return;
    }
    this->LastPercent = percent;
    std::cerr << "\r" << this->Label << " [" << std::string(filled, '#')
              << std::string(width - filled, ' ') << "] " << std::setw(3) << percent << "%"
              << std::flush;
  }

private:
  int LastPercent = -1;
};

void AttachProgress(vtkAlgorithm* algorithm, const std::string& label)
{
  vtkNew<ProgressBar> bar;
  bar->Label = label;
  algorithm->AddObserver(vtkCommand::ProgressEvent, bar);
  algorithm->AddObserver(vtkCommand::EndEvent, bar);
}

//------------------------------------------------------------------------------
int Fail(const std::string& file, const std::string& problem)
{
  std::cerr << "gatun: " << file << ": " << problem << "\n";
  return ExitError;
}

std::string Extension(const std::string& path)
{
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
    [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool IsGatunFile(const std::string& path)
{
  return Extension(path) == ".gtn";
}

bool IsExodusFile(const std::string& path)
{
  const std::string ext = Extension(path);
  return ext == ".ex2" || ext == ".exo" || ext == ".e" || ext == ".exii" || ext == ".g" ||
    ext == ".gen";
}

// gatun::readFile on a directory or a device would try to size a buffer from nonsense; only
// regular files get that far.
std::string NotAFileProblem(const std::string& path)
{
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec))
  {
    return std::string();
  }
  return std::filesystem::exists(path, ec) ? "not a regular file" : "no such file";
}

gatun::Status ReadFileBytes(const std::string& path, std::vector<uint8_t>& bytes)
{
  const std::string problem = NotAFileProblem(path);
  return problem.empty() ? gatun::readFile(path, bytes)
                         : gatun::Status(gatun::StatusCode::IoError, problem);
}

//------------------------------------------------------------------------------
// Blocks become one grid. Exodus gives each block its own copy of shared nodes; merging exactly
// coincident points (tolerance 0) stitches the blocks back together along their common faces.
vtkSmartPointer<vtkUnstructuredGrid> MergeBlocks(vtkDataObject* data)
{
  vtkNew<vtkAppendFilter> append;
  auto* tree = vtkDataObjectTree::SafeDownCast(data);
  if (tree)
  {
    auto it = vtk::TakeSmartPointer(tree->NewTreeIterator());
    for (it->InitTraversal(); !it->IsDoneWithTraversal(); it->GoToNextItem())
    {
      append->AddInputDataObject(it->GetCurrentDataObject());
    }
  }
  else if (data)
  {
    append->AddInputDataObject(data);
  }
  if (append->GetNumberOfInputConnections(0) == 0)
  {
    return vtkSmartPointer<vtkUnstructuredGrid>::New();
  }
  append->SetMergePoints(append->GetNumberOfInputConnections(0) > 1);
  append->SetTolerance(0.0);
  append->Update();
  vtkSmartPointer<vtkUnstructuredGrid> merged = append->GetOutput();
  // vtkAppendFilter drops field data; the blocks of one file share theirs (title, QA records).
  auto* first = vtkDataSet::SafeDownCast(append->GetInputDataObject(0, 0));
  if (first && first->GetFieldData())
  {
    merged->GetFieldData()->ShallowCopy(first->GetFieldData());
  }
  return merged;
}

template <typename ReaderT>
vtkSmartPointer<vtkAlgorithm> NewFileReader(const std::string& path)
{
  auto reader = vtkSmartPointer<ReaderT>::New();
  reader->SetFileName(path.c_str());
  return reader;
}

// Legacy files can hold several scalars, vectors, ... of which VTK reads only the first of each
// kind unless told otherwise.
vtkSmartPointer<vtkAlgorithm> NewLegacyReader(const std::string& path)
{
  auto legacy = vtkSmartPointer<vtkDataSetReader>::New();
  legacy->SetFileName(path.c_str());
  legacy->ReadAllScalarsOn();
  legacy->ReadAllVectorsOn();
  legacy->ReadAllNormalsOn();
  legacy->ReadAllTensorsOn();
  legacy->ReadAllColorScalarsOn();
  legacy->ReadAllTCoordsOn();
  legacy->ReadAllFieldsOn();
  return legacy;
}

// The Exodus reader loads no result variables by default; a compressor should keep them all.
vtkSmartPointer<vtkAlgorithm> NewExodusReader(const std::string& path)
{
  auto exodus = vtkSmartPointer<vtkExodusIIReader>::New();
  exodus->SetFileName(path.c_str());
  exodus->UpdateInformation();
  exodus->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK_ELEM_CONN, 1);
  exodus->SetAllArrayStatus(vtkExodusIIReader::NODAL, 1);
  exodus->SetAllArrayStatus(vtkExodusIIReader::ELEM_BLOCK, 1);
  return exodus;
}

vtkSmartPointer<vtkAlgorithm> NewReader(const std::string& path)
{
  const std::string ext = Extension(path);
  if (ext == ".vtu")
  {
    return NewFileReader<vtkXMLUnstructuredGridReader>(path);
  }
  if (ext == ".pvtu")
  {
    return NewFileReader<vtkXMLPUnstructuredGridReader>(path);
  }
  if (ext == ".vtk")
  {
    return NewLegacyReader(path);
  }
  if (IsExodusFile(path))
  {
    return NewExodusReader(path);
  }
  if (IsGatunFile(path))
  {
    vtkSmartPointer<vtkAlgorithm> gtn = NewFileReader<vtkGatunReader>(path);
    AttachProgress(gtn, "decompress");
    return gtn;
  }
  return nullptr;
}

vtkSmartPointer<vtkDataObject> RunReader(const std::string& path)
{
  vtkSmartPointer<vtkAlgorithm> reader = NewReader(path);
  if (!reader)
  {
    return nullptr;
  }
  reader->Update();
  return reader->GetOutputDataObject(0);
}

// Read any supported mesh file as one unstructured grid; nullptr after printing an error.
vtkSmartPointer<vtkUnstructuredGrid> ReadGrid(const std::string& path)
{
  const std::string problem = NotAFileProblem(path);
  if (!problem.empty())
  {
    Fail(path, problem);
    return nullptr;
  }
  vtkSmartPointer<vtkDataObject> data = RunReader(path);
  std::string errors = Output()->TakeErrors();
  if (!data && errors.empty())
  {
    Fail(path,
      "unknown file type '" + Extension(path) +
        "' (expected .vtu, .pvtu, .vtk, .ex2/.exo/.e or .gtn)");
    return nullptr;
  }
  if (!errors.empty())
  {
    // vtkGatunReader names the file itself; most other readers do not.
    if (errors.find(path) != std::string::npos)
    {
      std::cerr << "gatun: " << errors << "\n";
    }
    else
    {
      Fail(path, "cannot read: " + errors);
    }
    return nullptr;
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = vtkUnstructuredGrid::SafeDownCast(data);
  return grid ? grid : MergeBlocks(data);
}

// The same preparation vtkGatunWriter does on TetrahedralizeOnWrite, for the in-memory paths.
vtkSmartPointer<vtkUnstructuredGrid> Tetrahedralize(vtkUnstructuredGrid* grid)
{
  if (vtkGatunMeshAdapter::FirstNonTetrahedron(grid) < 0)
  {
    return grid;
  }
  std::cerr << "gatun: warning: tetrahedralizing the input; not lossless for non-tetrahedral "
               "cells\n";
  vtkNew<vtkDataSetTriangleFilter> filter;
  filter->SetInputData(grid);
  filter->TetrahedraOnlyOn();
  filter->Update();
  vtkSmartPointer<vtkUnstructuredGrid> out = filter->GetOutput();
  out->GetFieldData()->ShallowCopy(grid->GetFieldData());
  return out;
}

//------------------------------------------------------------------------------
struct Arguments
{
  std::vector<std::string> files;
  bool keepOrder = true;
  bool tetrahedralize = false;
  bool commands = false;
  uint32_t pieces = 1;
};

// The value after an option that takes one (e.g. --pieces 8); false with a message if absent
// or not an integer in [lo, hi].
bool ParseCount(int argc, char* argv[], int& i, uint32_t lo, uint32_t hi, uint32_t& value)
{
  const std::string option = argv[i];
  char* end = nullptr;
  const long long v = i + 1 < argc ? std::strtoll(argv[i + 1], &end, 10) : -1;
  if (i + 1 >= argc || *end != '\0' || v < lo || v > hi)
  {
    std::cerr << "gatun: " << argv[1] << ": " << option << " needs an integer from " << lo
              << " to " << hi << "\n";
    return false;
  }
  value = uint32_t(v);
  ++i;
  return true;
}

// Parse the options a command allows; prints the error and returns false on anything else.
bool ParseArguments(int argc, char* argv[], const std::string& allowed, size_t fileCount,
  Arguments& args)
{
  for (int i = 2; i < argc; ++i)
  {
    const std::string a = argv[i];
    const bool known = a.rfind("--", 0) == 0 && allowed.find(a + " ") != std::string::npos;
    if (a.rfind("--", 0) == 0 && !known)
    {
      std::cerr << "gatun: " << argv[1] << ": unknown option '" << a << "' (see gatun --help)\n";
      return false;
    }
    if (a == "--pieces" && known)
    {
      if (!ParseCount(argc, argv, i, 1, 32768, args.pieces))
      {
        return false;
      }
      continue;
    }
    args.keepOrder = args.keepOrder && a != "--no-order";
    args.tetrahedralize = args.tetrahedralize || a == "--tetrahedralize";
    args.commands = args.commands || a == "--commands";
    if (!known)
    {
      args.files.push_back(a);
    }
  }
  if (args.files.size() != fileCount)
  {
    std::cerr << "gatun: " << argv[1] << ": expected " << fileCount << " file name"
              << (fileCount > 1 ? "s" : "") << ", got " << args.files.size()
              << " (see gatun --help)\n";
    return false;
  }
  return true;
}

//------------------------------------------------------------------------------
std::string BitsPerTet(uint64_t bytes, uint64_t tets)
{
  if (tets == 0)
  {
    return "-";
  }
  std::ostringstream s;
  s << std::fixed << std::setprecision(2) << 8.0 * static_cast<double>(bytes) / tets;
  return s.str();
}

void PrintSizeRow(const std::string& name, uint64_t bytes, uint64_t tets, const std::string& tail)
{
  std::cout << "  " << std::left << std::setw(28) << name << std::right << std::setw(12) << bytes
            << std::setw(12) << BitsPerTet(bytes, tets) << "  " << tail << "\n";
}

// The paper's breakdown: boundary, connectivity, geometry, attributes, order, and the rest.
std::string SectionGroup(const std::string& name)
{
  if (name == "boundary" || name == "connectivity" || name == "geometry")
  {
    return name;
  }
  if (name.rfind("point:", 0) == 0 || name.rfind("cell:", 0) == 0)
  {
    return "attributes";
  }
  if (name.rfind("order", 0) == 0)
  {
    return "order";
  }
  return "other";
}

void PrintSections(const std::vector<gatun::SectionSize>& sections, uint64_t total, uint64_t tets)
{
  std::cout << "sections:" << std::setw(33) << "bytes" << std::setw(12) << "bits/tet"
            << "  method\n";
  std::map<std::string, uint64_t> groups{ { "boundary", 0 }, { "connectivity", 0 },
    { "geometry", 0 }, { "attributes", 0 }, { "order", 0 }, { "other", 0 } };
  uint64_t listed = 0;
  for (const gatun::SectionSize& s : sections)
  {
    PrintSizeRow(s.name, s.bytes, tets, s.method);
    groups[SectionGroup(s.name)] += s.bytes;
    listed += s.bytes;
  }
  groups["other"] += total > listed ? total - listed : 0; // header, section table, checksums
  std::cout << "summary:\n";
  for (const char* g : { "boundary", "connectivity", "geometry", "attributes", "order", "other" })
  {
    PrintSizeRow(g, groups[g], tets, "");
  }
  PrintSizeRow("total", total, tets, "");
}

void PrintCommands(const gatun::EncodeStats& stats)
{
  std::cout << "commands:\n";
  for (int c = 0; c < gatun::kCommandKinds; ++c)
  {
    std::cout << "  " << std::left << std::setw(10) << gatun::commandName(gatun::Command(c))
              << std::right << std::setw(14) << stats.commands[static_cast<size_t>(c)] << "\n";
  }
  std::cout << "FACE order:\n";
  const char* labels[4] = { "0", "1", "2", ">2" };
  for (size_t k = 0; k < 4; ++k)
  {
    std::cout << "  " << std::left << std::setw(10) << labels[k] << std::right << std::setw(14)
              << stats.faceOrders[k] << "\n";
  }
}

void PrintArrays(const char* title, const std::vector<gatun::ArrayInfo>& arrays)
{
  std::cout << title << ":";
  if (arrays.empty())
  {
    std::cout << " none";
  }
  for (const gatun::ArrayInfo& a : arrays)
  {
    std::cout << "\n  " << (a.name.empty() ? "(unnamed)" : a.name) << " ("
              << gatun::scalarTypeName(a.type) << " x" << a.components << ")";
  }
  std::cout << "\n";
}

// Multi-piece files: how many, what the cuts cost in repeated points, and (up to 64) each piece.
void PrintPieces(const gatun::FileInfo& info)
{
  if (info.pieces.empty())
  {
    return;
  }
  uint64_t stored = 0;
  for (const gatun::PieceInfo& p : info.pieces)
  {
    stored += p.points;
  }
  std::cout << "pieces:          " << info.pieces.size() << " (points stored " << stored
            << " times for " << info.points << ": " << std::fixed << std::setprecision(1)
            << (info.points ? 100.0 * double(stored - info.points) / double(info.points) : 0.0)
            << "% repeated on the cuts)\n"
            << std::defaultfloat;
  if (info.pieces.size() > 64)
  {
    return;
  }
  for (size_t i = 0; i < info.pieces.size(); ++i)
  {
    const gatun::PieceInfo& p = info.pieces[i];
    std::cout << "  piece " << std::setw(2) << i << ": " << std::setw(9) << p.tets
              << " tets " << std::setw(9) << p.points << " points " << std::setw(10) << p.size
              << " bytes  bounds [" << std::setprecision(6) << p.bounds[0] << ", " << p.bounds[1]
              << "] x [" << p.bounds[2] << ", " << p.bounds[3] << "] x [" << p.bounds[4] << ", "
              << p.bounds[5] << "]\n";
  }
}

void PrintFileInfo(const std::string& path, const gatun::FileInfo& info)
{
  std::cout << "file:            " << path << " (" << info.fileBytes << " bytes)\n"
            << "format version:  " << info.versionMajor << "." << info.versionMinor << "\n"
            << "points:          " << info.points << " ("
            << gatun::scalarTypeName(info.pointType) << ")\n"
            << "tetrahedra:      " << info.tets << "\n"
            << "boundary faces:  " << info.boundaryFaces << "\n"
            << "original order:  " << (info.keepsOriginalOrder ? "kept" : "not kept") << "\n"
            << std::setprecision(17) << "bounds:          [" << info.bounds[0] << ", "
            << info.bounds[1] << "] x [" << info.bounds[2] << ", " << info.bounds[3] << "] x ["
            << info.bounds[4] << ", " << info.bounds[5] << "]\n";
  PrintPieces(info);
  PrintArrays("point arrays", info.pointArrays);
  PrintArrays("cell arrays", info.cellArrays);
  const bool hasFieldSection = std::any_of(info.sections.begin(), info.sections.end(),
    [](const gatun::SectionSize& s) { return s.name == "field"; });
  if (info.fieldArrays.empty() && hasFieldSection)
  {
    // The header lists field arrays only if the core reports them; the section says they exist.
    std::cout << "field arrays: present (see section 'field'; not listed in the header)\n";
    return;
  }
  PrintArrays("field arrays", info.fieldArrays);
}

//------------------------------------------------------------------------------
// A mesh for the in-memory commands: decoded by the core from a .gtn, else read through VTK.
bool LoadMesh(const std::string& path, bool tetrahedralize, gatun::Mesh& mesh)
{
  if (IsGatunFile(path))
  {
    std::vector<uint8_t> bytes;
    gatun::Status status = ReadFileBytes(path, bytes);
    status = status ? gatun::decode(bytes.data(), bytes.size(), mesh) : status;
    if (!status)
    {
      Fail(path, status.message());
    }
    return status.isOk();
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = ReadGrid(path);
  if (!grid)
  {
    return false;
  }
  if (tetrahedralize)
  {
    grid = Tetrahedralize(grid);
  }
  std::string problem;
  if (!vtkGatunMeshAdapter::ToMesh(grid, mesh, problem))
  {
    Fail(path, problem);
    return false;
  }
  return true;
}

int EncodeInMemory(const std::string& path, const gatun::Mesh& mesh, bool keepOrder,
  uint32_t pieces, std::vector<uint8_t>& bytes, gatun::EncodeStats& stats)
{
  gatun::EncoderOptions options;
  options.keepOriginalOrder = keepOrder;
  options.pieces = pieces;
  gatun::Status status = gatun::encode(mesh, options, bytes, &stats);
  return status ? ExitOk : Fail(path, "encoding failed: " + status.message());
}

//------------------------------------------------------------------------------
int Compress(const Arguments& args)
{
  const std::string& in = args.files[0];
  const std::string& out = args.files[1];
  vtkSmartPointer<vtkUnstructuredGrid> grid = ReadGrid(in);
  if (!grid)
  {
    return ExitError;
  }
  vtkNew<vtkGatunWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(out.c_str());
  writer->SetKeepOriginalOrder(args.keepOrder);
  writer->SetTetrahedralizeOnWrite(args.tetrahedralize);
  writer->SetNumberOfPieces(int(args.pieces));
  AttachProgress(writer, "compress");
  const bool ok = writer->Write() != 0;
  const std::string errors = Output()->TakeErrors();
  if (!ok || !errors.empty())
  {
    // vtkGatunWriter's messages already name the file.
    std::cerr << "gatun: " << (errors.empty() ? "cannot write '" + out + "'" : errors) << "\n";
    return ExitError;
  }
  std::vector<uint8_t> bytes;
  gatun::FileInfo info;
  gatun::Status status = ReadFileBytes(out, bytes);
  status = status ? gatun::readInfo(bytes.data(), bytes.size(), info) : status;
  if (!status)
  {
    return Fail(out, "the file just written does not read back: " + status.message());
  }
  std::cout << in << " -> " << out << ": " << info.points << " points, " << info.tets
            << " tetrahedra, " << info.fileBytes << " bytes ("
            << BitsPerTet(info.fileBytes, info.tets) << " bits/tet)\n";
  return ExitOk;
}

int Decompress(const Arguments& args)
{
  const std::string& in = args.files[0];
  const std::string& out = args.files[1];
  if (!IsGatunFile(in))
  {
    return Fail(in, "decompress expects a .gtn file");
  }
  vtkSmartPointer<vtkUnstructuredGrid> grid = ReadGrid(in);
  if (!grid)
  {
    return ExitError;
  }
  vtkNew<vtkXMLUnstructuredGridWriter> writer;
  writer->SetInputData(grid);
  writer->SetFileName(out.c_str());
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  AttachProgress(writer, "write");
  const bool ok = writer->Write() != 0;
  const std::string errors = Output()->TakeErrors();
  if (!ok || !errors.empty())
  {
    std::error_code ec;
    std::filesystem::remove(out, ec); // never leave a half-written .vtu behind
    return Fail(out, errors.empty() ? "writing failed" : errors);
  }
  std::cout << out << ": " << grid->GetNumberOfPoints() << " points, " << grid->GetNumberOfCells()
            << " tetrahedra\n";
  return ExitOk;
}

int InfoOfGatunFile(const Arguments& args)
{
  const std::string& path = args.files[0];
  std::vector<uint8_t> bytes;
  gatun::FileInfo info;
  gatun::Status status = ReadFileBytes(path, bytes);
  status = status ? gatun::readInfo(bytes.data(), bytes.size(), info) : status;
  if (!status)
  {
    return Fail(path, status.message());
  }
  PrintFileInfo(path, info);
  PrintSections(info.sections, info.fileBytes, info.tets);
  if (!args.commands)
  {
    std::cout << "(command histogram and FACE order table: not stored in the file; "
                 "use --commands)\n";
    return ExitOk;
  }
  gatun::Mesh mesh;
  status = gatun::decode(bytes.data(), bytes.size(), mesh);
  if (!status)
  {
    return Fail(path, status.message());
  }
  std::vector<uint8_t> again;
  gatun::EncodeStats stats;
  const int rc = EncodeInMemory(path, mesh, info.keepsOriginalOrder, info.pieceCount(), again, stats);
  if (rc == ExitOk)
  {
    std::cout << "(measured by re-encoding the decoded mesh in memory)\n";
    PrintCommands(stats);
  }
  return rc;
}

int Info(const Arguments& args)
{
  if (IsGatunFile(args.files[0]))
  {
    return InfoOfGatunFile(args);
  }
  const std::string& path = args.files[0];
  gatun::Mesh mesh;
  if (!LoadMesh(path, args.tetrahedralize, mesh))
  {
    return ExitError;
  }
  std::vector<uint8_t> bytes;
  gatun::EncodeStats stats;
  if (EncodeInMemory(path, mesh, args.keepOrder, args.pieces, bytes, stats) != ExitOk)
  {
    return ExitError;
  }
  std::cout << "mesh:            " << path << " (encoded in memory, not written)\n"
            << "points:          " << stats.points << "\n"
            << "tetrahedra:      " << stats.tets << "\n"
            << "boundary faces:  " << stats.boundaryFaces << "\n"
            << "isolated points: " << stats.isolatedPoints << "\n"
            << "seed / raw tets: " << stats.seedTets << " / " << stats.rawTets << "\n";
  PrintSections(stats.sections, bytes.size(), stats.tets);
  PrintCommands(stats);
  return ExitOk;
}

int Verify(const Arguments& args)
{
  const std::string& path = args.files[0];
  gatun::Mesh original;
  if (!LoadMesh(path, args.tetrahedralize, original))
  {
    return ExitError;
  }
  std::vector<uint8_t> bytes;
  gatun::EncodeStats stats;
  if (EncodeInMemory(path, original, true, args.pieces, bytes, stats) != ExitOk)
  {
    return ExitError;
  }
  gatun::Mesh decoded;
  gatun::Status status = gatun::decode(bytes.data(), bytes.size(), decoded);
  if (!status)
  {
    return Fail(path, "decoding what was just encoded failed: " + status.message());
  }
  std::string difference = gatun::compareMeshes(original, decoded);
  // Then through VTK, as vtkGatunReader and vtkGatunWriter would carry it.
  vtkNew<vtkUnstructuredGrid> grid;
  gatun::Mesh viaVTK;
  std::string problem;
  if (difference.empty() &&
    !(vtkGatunMeshAdapter::FromMesh(decoded, grid, problem) &&
      vtkGatunMeshAdapter::ToMesh(grid, viaVTK, problem)))
  {
    return Fail(path, "converting through VTK failed: " + problem);
  }
  difference = difference.empty() ? gatun::compareMeshes(decoded, viaVTK) : difference;
  if (!difference.empty())
  {
    std::cout << path << ": DIFFERENT: " << difference << "\n";
    return ExitDifferent;
  }
  std::cout << path << ": bit-exact (" << original.pointCount() << " points, "
            << original.tetCount() << " tetrahedra, " << bytes.size() << " bytes encoded, "
            << BitsPerTet(bytes.size(), original.tetCount()) << " bits/tet)\n";
  return ExitOk;
}

//------------------------------------------------------------------------------
int Run(int argc, char* argv[])
{
  const std::string command = argc > 1 ? argv[1] : "";
  for (int i = 1; i < argc; ++i)
  {
    if (std::string(argv[i]) == "--help" || std::string(argv[i]) == "-h")
    {
      std::cout << Usage;
      return ExitOk;
    }
  }
  Arguments args;
  if (command == "compress")
  {
    return ParseArguments(argc, argv, "--no-order --tetrahedralize --pieces ", 2, args) ? Compress(args)
                                                                               : ExitError;
  }
  if (command == "decompress")
  {
    return ParseArguments(argc, argv, "", 2, args) ? Decompress(args) : ExitError;
  }
  if (command == "info")
  {
    return ParseArguments(argc, argv, "--commands --no-order --tetrahedralize --pieces ", 1, args)
      ? Info(args)
      : ExitError;
  }
  if (command == "render")
  {
    return gatunRender(argc, argv);
  }
  if (command == "verify")
  {
    return ParseArguments(argc, argv, "--tetrahedralize --pieces ", 1, args) ? Verify(args) : ExitError;
  }
  std::cerr << (command.empty() ? std::string("gatun: no command given")
                                : "gatun: unknown command '" + command + "'")
            << "\n\n"
            << Usage;
  return ExitError;
}
} // namespace

int main(int argc, char* argv[])
{
  // VTK 9 also logs every error through loguru; the tool prints its own single message.
  vtkLogger::SetStderrVerbosity(vtkLogger::VERBOSITY_OFF);
  vtkNew<ToolOutputWindow> window;
  vtkOutputWindow::SetInstance(window);
  try
  {
    return Run(argc, argv);
  }
  catch (const std::bad_alloc&)
  {
    std::cerr << "gatun: out of memory\n";
  }
  catch (const std::exception& e)
  {
    std::cerr << "gatun: " << e.what() << "\n";
  }
  return ExitError;
}
