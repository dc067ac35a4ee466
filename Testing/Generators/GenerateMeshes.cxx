// gatunGenerateMeshes: write the test meshes as .vtu files (binary, uncompressed) into a directory
// of the build tree, and check that each file reads back bit for bit equal to the mesh in memory
// (so the .vtu files are faithful inputs for the round-trip tests).
//
//   gatunGenerateMeshes --out DIR [--work DIR] [--default | --all | --list | NAME...]
//     --default  every mesh except the large benchmark ones (the default)
//     --all      every mesh
//     --list     print the names and descriptions
//     --check-list NAME...  exit 1 unless NAME... are exactly the known meshes
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkCellTypes.h>
#include <vtkUnstructuredGrid.h>

#include <chrono>
#include <cstdio>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <sys/stat.h>
#include <vector>

int main(int argc, char* argv[])
{
  std::string out, work;
  std::vector<std::string> names;
  bool all = false, list = false, checkList = false;
  for (int i = 1; i < argc; ++i)
  {
    const std::string a = argv[i];
    if (a == "--out" && i + 1 < argc)
      out = argv[++i];
    else if (a == "--work" && i + 1 < argc)
      work = argv[++i];
    else if (a == "--all")
      all = true;
    else if (a == "--default")
      all = false;
    else if (a == "--list")
      list = true;
    else if (a == "--check-list")
      checkList = true;
    else if (!a.empty() && a[0] == '-')
    {
      std::cerr << "gatunGenerateMeshes: unknown option " << a << "\n";
      return 2;
    }
    else
      names.push_back(a);
  }
  if (list)
  {
    for (const auto& s : gatuntest::MeshSpecs())
    {
      std::cout << s.Name << (s.Large ? " [large]" : "") << (s.TetOnly ? "" : " [non-tet]")
                << (s.VtuFaithful ? "" : " [in-memory only]")
                << "  " << s.Description << "\n";
    }
    return 0;
  }
  if (checkList)
  {
    // The names the build system lists must be exactly the meshes the generator knows.
    std::set<std::string> known, listed(names.begin(), names.end());
    for (const auto& s : gatuntest::MeshSpecs())
      known.insert(s.Name);
    int bad = 0;
    for (const auto& n : known)
      if (!listed.count(n))
      {
        std::cerr << "mesh " << n << " is not listed in Testing/CMakeLists.txt\n";
        ++bad;
      }
    for (const auto& n : listed)
      if (!known.count(n))
      {
        std::cerr << "Testing/CMakeLists.txt lists unknown mesh " << n << "\n";
        ++bad;
      }
    std::cout << known.size() << " meshes known, " << listed.size() << " listed\n";
    return bad ? 1 : 0;
  }
  if (out.empty())
  {
    std::cerr << "usage: gatunGenerateMeshes --out DIR [--work DIR] [--all | NAME...]\n";
    return 2;
  }
  if (work.empty())
    work = out + "/work";
  ::mkdir(out.c_str(), 0755);
  ::mkdir(work.c_str(), 0755);
  if (names.empty())
  {
    for (const auto& s : gatuntest::MeshSpecs())
    {
      if ((all || !s.Large) && s.VtuFaithful)
        names.push_back(s.Name);
    }
  }
  int failures = 0;
  for (const std::string& name : names)
  {
    const auto t0 = std::chrono::steady_clock::now();
    std::string error;
    vtkSmartPointer<vtkUnstructuredGrid> g = gatuntest::MakeMesh(name, work, &error);
    if (!g)
    {
      std::cerr << "FAILED " << name << ": " << error << "\n";
      ++failures;
      continue;
    }
    const std::string path = out + "/" + name + ".vtu";
    if (!gatuntest::WriteVTU(g, path))
    {
      std::cerr << "FAILED " << name << ": cannot write " << path << "\n";
      ++failures;
      continue;
    }
    vtkSmartPointer<vtkUnstructuredGrid> back = gatuntest::ReadGrid(path, &error);
    const std::string diff = back ? gatuntest::CompareExact(g, back) : error;
    if (!diff.empty())
    {
      std::cerr << "FAILED " << name << ": " << path
                << " does not read back equal to the generated mesh: " << diff << "\n";
      ++failures;
      continue;
    }
    std::map<std::string, long long> types;
    for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
    {
      ++types[vtkCellTypes::GetClassNameFromTypeId(g->GetCellType(c))];
    }
    const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::cout << name << ": " << g->GetNumberOfPoints() << " points, " << g->GetNumberOfCells()
              << " cells";
    for (const auto& t : types)
    {
      std::cout << " [" << t.first << " " << t.second << "]";
    }
    std::cout << ", point type " << (g->GetPoints() ? g->GetPoints()->GetData()->GetDataTypeAsString() : "none")
              << " -> " << path << " (" << s << " s)\n";
  }
  return failures == 0 ? 0 : 1;
}
