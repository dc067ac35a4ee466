// The comparisons every round-trip test relies on must be able to fail. This test mutates a mesh
// in each way a codec could go wrong and checks that CompareExact (and, where the change is not
// a mere renumbering, CompareUnordered) reports it; and that pure renumberings and even vertex
// permutations pass CompareUnordered.
#include "GatunTestUtilities.h"
#include "MeshGenerators.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnstructuredGrid.h>

#include <functional>
#include <iostream>
#include <numeric>
#include <string>
#include <vector>

using namespace gatuntest;

namespace
{
int failures = 0;

vtkSmartPointer<vtkUnstructuredGrid> Copy(vtkUnstructuredGrid* g)
{
  auto c = vtkSmartPointer<vtkUnstructuredGrid>::New();
  c->DeepCopy(g);
  return c;
}

void FlipBit(vtkDataArray* a, vtkIdType value, int bit)
{
  auto* bytes = static_cast<unsigned char*>(a->GetVoidPointer(0));
  bytes[value * a->GetDataTypeSize() + bit / 8] ^= static_cast<unsigned char>(1u << (bit % 8));
  a->Modified();
}

std::vector<vtkIdType> Cell(vtkUnstructuredGrid* g, vtkIdType c)
{
  vtkIdType n;
  const vtkIdType* p;
  g->GetCells()->GetCellAtId(c, n, p);
  return std::vector<vtkIdType>(p, p + n);
}

void SetCells(vtkUnstructuredGrid* g, const std::vector<std::vector<vtkIdType>>& cells)
{
  vtkNew<vtkCellArray> ca;
  for (const auto& c : cells)
  {
    ca->InsertNextCell(static_cast<vtkIdType>(c.size()), c.data());
  }
  g->SetCells(VTK_TETRA, ca);
}

std::vector<std::vector<vtkIdType>> Cells(vtkUnstructuredGrid* g)
{
  std::vector<std::vector<vtkIdType>> cells;
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    cells.push_back(Cell(g, c));
  }
  return cells;
}

/// Renumber points: new point i is old point perm[i]; connectivity and point data follow.
void PermutePoints(vtkUnstructuredGrid* g, const std::vector<vtkIdType>& perm)
{
  auto old = Copy(g);
  std::vector<vtkIdType> inverse(perm.size());
  for (size_t i = 0; i < perm.size(); ++i)
  {
    inverse[perm[i]] = static_cast<vtkIdType>(i);
  }
  for (size_t i = 0; i < perm.size(); ++i)
  {
    g->GetPoints()->GetData()->SetTuple(i, perm[i], old->GetPoints()->GetData());
    for (int a = 0; a < g->GetPointData()->GetNumberOfArrays(); ++a)
    {
      g->GetPointData()->GetAbstractArray(a)->SetTuple(
        i, perm[i], old->GetPointData()->GetAbstractArray(a));
    }
  }
  auto cells = Cells(old);
  for (auto& c : cells)
  {
    for (auto& v : c)
    {
      v = inverse[v];
    }
  }
  SetCells(g, cells);
}

/// Renumber cells: new cell i is old cell perm[i]; cell data follows.
void PermuteCells(vtkUnstructuredGrid* g, const std::vector<vtkIdType>& perm)
{
  auto old = Copy(g);
  auto oldCells = Cells(old);
  std::vector<std::vector<vtkIdType>> cells;
  for (size_t i = 0; i < perm.size(); ++i)
  {
    cells.push_back(oldCells[perm[i]]);
    for (int a = 0; a < g->GetCellData()->GetNumberOfArrays(); ++a)
    {
      g->GetCellData()->GetAbstractArray(a)->SetTuple(
        i, perm[i], old->GetCellData()->GetAbstractArray(a));
    }
  }
  SetCells(g, cells);
}

void Expect(const std::string& what, vtkUnstructuredGrid* reference,
  const std::function<void(vtkUnstructuredGrid*)>& mutate, bool exactDiffers,
  bool unorderedDiffers)
{
  auto m = Copy(reference);
  mutate(m);
  const std::string e = CompareExact(reference, m);
  const std::string u = CompareUnordered(reference, m);
  const bool ok = (!e.empty()) == exactDiffers && (!u.empty()) == unorderedDiffers;
  std::cout << (ok ? "ok   " : "FAIL ") << what << "\n      exact: " << (e.empty() ? "equal" : e)
            << "\n      order-free: " << (u.empty() ? "equal" : u) << "\n";
  if (!ok)
  {
    ++failures;
  }
}
} // namespace

int main()
{
  std::string error;
  vtkSmartPointer<vtkUnstructuredGrid> ref = MakeMesh("edge_arrays", ".", &error);
  if (!ref)
  {
    std::cerr << "FAIL: " << error << "\n";
    return 1;
  }
  const vtkIdType np = ref->GetNumberOfPoints(), nc = ref->GetNumberOfCells();

  Expect("identical copy", ref, [](vtkUnstructuredGrid*) {}, false, false);
  Expect("one coordinate bit", ref,
    [](vtkUnstructuredGrid* g) { FlipBit(g->GetPoints()->GetData(), 17, 0); }, true, true);
  Expect("one bit of a float point value (a NaN payload may be all that differs)", ref,
    [](vtkUnstructuredGrid* g) { FlipBit(g->GetPointData()->GetArray("f32"), 4, 0); }, true,
    true);
  Expect("one bit of a uint64 cell value", ref,
    [](vtkUnstructuredGrid* g) { FlipBit(g->GetCellData()->GetArray("u64"), 7, 63); }, true,
    true);
  Expect("two cells swapped (with their cell data)", ref,
    [nc](vtkUnstructuredGrid* g) {
      std::vector<vtkIdType> perm(nc);
      std::iota(perm.begin(), perm.end(), 0);
      std::swap(perm[0], perm[nc - 1]);
      PermuteCells(g, perm);
    },
    true, false);
  Expect("two cells swapped without their cell data", ref,
    [](vtkUnstructuredGrid* g) {
      auto cells = Cells(g);
      std::swap(cells[0], cells[5]);
      SetCells(g, cells);
    },
    true, true);
  Expect("points renumbered (reversed, with point data)", ref,
    [np](vtkUnstructuredGrid* g) {
      std::vector<vtkIdType> perm(np);
      std::iota(perm.rbegin(), perm.rend(), 0);
      PermutePoints(g, perm);
    },
    true, false);
  Expect("a tetrahedron's vertices rotated (even permutation: same orientation)", ref,
    [](vtkUnstructuredGrid* g) {
      auto cells = Cells(g);
      auto& c = cells[3];
      cells[3] = { c[1], c[2], c[0], c[3] };
      SetCells(g, cells);
    },
    true, false);
  Expect("a tetrahedron inverted (two vertices swapped)", ref,
    [](vtkUnstructuredGrid* g) {
      auto cells = Cells(g);
      std::swap(cells[3][0], cells[3][1]);
      SetCells(g, cells);
    },
    true, true);
  Expect("a tetrahedron's vertex replaced", ref,
    [](vtkUnstructuredGrid* g) {
      auto cells = Cells(g);
      cells[2][0] = cells[2][0] == 0 ? 1 : 0;
      SetCells(g, cells);
    },
    true, true);
  Expect("a cell removed", ref,
    [](vtkUnstructuredGrid* g) {
      auto cells = Cells(g);
      cells.pop_back();
      SetCells(g, cells);
      for (int a = 0; a < g->GetCellData()->GetNumberOfArrays(); ++a)
        g->GetCellData()->GetAbstractArray(a)->SetNumberOfTuples(cells.size());
    },
    true, true);
  Expect("active scalars changed", ref,
    [](vtkUnstructuredGrid* g) { g->GetPointData()->SetActiveScalars("u8"); }, true, true);
  Expect("active cell vectors unset", ref,
    [](vtkUnstructuredGrid* g) { g->GetCellData()->SetActiveAttribute(-1, vtkDataSetAttributes::VECTORS); },
    true, true);
  Expect("a point array renamed", ref,
    [](vtkUnstructuredGrid* g) { g->GetPointData()->GetArray("i32")->SetName("i32x"); }, true,
    true);
  Expect("a component name changed", ref,
    [](vtkUnstructuredGrid* g) { g->GetPointData()->GetArray("vec_f64")->SetComponentName(1, "VY"); },
    true, true);
  Expect("a float array stored as double (same values)", ref,
    [](vtkUnstructuredGrid* g) {
      vtkDataArray* f = g->GetCellData()->GetArray("f32");
      vtkNew<vtkDoubleArray> d;
      d->DeepCopy(f);
      d->SetName("f32");
      const int index = [&] {
        int i = -1;
        g->GetCellData()->GetArray("f32", i);
        return i;
      }();
      // replace in place, keeping the array order
      std::vector<vtkSmartPointer<vtkAbstractArray>> arrays;
      for (int i = 0; i < g->GetCellData()->GetNumberOfArrays(); ++i)
        arrays.push_back(i == index ? vtkSmartPointer<vtkAbstractArray>(d)
                                    : vtkSmartPointer<vtkAbstractArray>(g->GetCellData()->GetAbstractArray(i)));
      int active[vtkDataSetAttributes::NUM_ATTRIBUTES];
      g->GetCellData()->GetAttributeIndices(active);
      vtkNew<vtkCellData> cd;
      for (auto& a : arrays)
        cd->AddArray(a);
      for (int k = 0; k < vtkDataSetAttributes::NUM_ATTRIBUTES; ++k)
        if (active[k] >= 0)
          cd->SetActiveAttribute(active[k], k);
      g->GetCellData()->ShallowCopy(cd);
    },
    true, true);
  Expect("point coordinates stored as float instead of double", ref,
    [](vtkUnstructuredGrid* g) {
      vtkNew<vtkPoints> p;
      p->SetDataTypeToFloat();
      p->DeepCopy(g->GetPoints());
      vtkNew<vtkPoints> f;
      f->SetDataTypeToFloat();
      f->SetNumberOfPoints(p->GetNumberOfPoints());
      for (vtkIdType i = 0; i < p->GetNumberOfPoints(); ++i)
        f->SetPoint(i, g->GetPoint(i));
      g->SetPoints(f);
    },
    true, true);
  Expect("a field data string changed", ref,
    [](vtkUnstructuredGrid* g) {
      vtkStringArray::SafeDownCast(g->GetFieldData()->GetAbstractArray("notes"))->SetValue(1, "hellO");
    },
    true, true);
  Expect("a field data array dropped", ref,
    [](vtkUnstructuredGrid* g) { g->GetFieldData()->RemoveArray("steps"); }, true, true);

  std::cout << (failures ? "FAILED\n" : "PASS\n");
  return failures ? 1 : 0;
}
