#include "MeshGenerators.h"

#include "GatunTestUtilities.h"
#include "TetGenRun.h"
#include "TetGenShapes.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCompositeDataSet.h>
#include <vtkDataSetTriangleFilter.h>
#include <vtkDelaunay3D.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkCharArray.h>
#include <vtkLongArray.h>
#include <vtkUnsignedLongArray.h>
#include <vtkMultiBlockDataSet.h>
#include <vtkMultiBlockPLOT3DReader.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkStringArray.h>
#include <vtkStructuredGrid.h>
#include <vtkTypeFloat32Array.h>
#include <vtkTypeFloat64Array.h>
#include <vtkTypeInt16Array.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkTypeInt8Array.h>
#include <vtkTypeUInt16Array.h>
#include <vtkTypeUInt32Array.h>
#include <vtkTypeUInt64Array.h>
#include <vtkTypeUInt8Array.h>
#include <vtkUnstructuredGrid.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <sys/stat.h>

namespace gatuntest
{
namespace
{
constexpr double kPi = 3.14159265358979323846;

/// splitmix64: a tiny PRNG with the same output on every platform (unlike <random>'s
/// distributions), so generated meshes are identical everywhere.
struct Random
{
  uint64_t State;
  explicit Random(uint64_t seed)
    : State(seed)
  {
  }
  uint64_t Next()
  {
    uint64_t z = (State += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  double Uniform() { return static_cast<double>(Next() >> 11) * (1.0 / 9007199254740992.0); }
};

double Density(double x, double y, double z)
{
  return 1.0 + 0.5 * std::sin(3.0 * x) * std::cos(2.0 * y) + 0.1 * z * z;
}

/// Builds small unstructured grids point by point. Points get "density" (float32, active scalars);
/// Finish() adds cell array "cell_id" (int32).
class Builder
{
public:
  explicit Builder(int pointType = VTK_FLOAT)
  {
    Grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    Points = vtkSmartPointer<vtkPoints>::New();
    Points->SetDataType(pointType);
    Grid->SetPoints(Points);
    Grid->Allocate(64);
    Rho = vtkSmartPointer<vtkFloatArray>::New();
    Rho->SetName("density");
  }

  /// Add a point; with merge, a point at the same coordinates as an earlier merged one is reused.
  vtkIdType Point(double x, double y, double z, bool merge = true)
  {
    const std::array<double, 3> key{ x, y, z };
    if (merge)
    {
      auto it = Merged.find(key);
      if (it != Merged.end())
      {
        return it->second;
      }
    }
    const vtkIdType id = Points->InsertNextPoint(x, y, z);
    Rho->InsertNextValue(static_cast<float>(Density(x, y, z)));
    if (merge)
    {
      Merged[key] = id;
    }
    return id;
  }

  double Volume(const vtkIdType* v) const
  {
    double p[4][3];
    for (int i = 0; i < 4; ++i)
    {
      Points->GetPoint(v[i], p[i]);
    }
    return TetVolume(p[0], p[1], p[2], p[3]);
  }

  /// Add a tetrahedron; with orient, vertices 2 and 3 are swapped if needed to make it positive.
  void Tet(vtkIdType a, vtkIdType b, vtkIdType c, vtkIdType d, bool orient = false)
  {
    vtkIdType v[4] = { a, b, c, d };
    if (orient && Volume(v) < 0)
    {
      std::swap(v[2], v[3]);
    }
    Grid->InsertNextCell(VTK_TETRA, 4, v);
  }

  void Cell(int type, std::initializer_list<vtkIdType> ids)
  {
    std::vector<vtkIdType> v(ids);
    Grid->InsertNextCell(type, static_cast<vtkIdType>(v.size()), v.data());
  }

  /// nx*ny*nz hexahedra of edge h at (ox,oy,oz), each split in 5 positive tetrahedra with the
  /// diagonal pattern alternating so that neighbours share faces exactly. `skip(i,j,k)` leaves
  /// a hexahedron out; `merge` = false gives every block its own points (no sharing with earlier
  /// points at the same coordinates).
  void Block(double ox, double oy, double oz, int nx, int ny, int nz, double h,
    const std::function<bool(int, int, int)>& skip = nullptr, bool merge = true)
  {
    std::map<std::array<int, 3>, vtkIdType> local;
    auto id = [&](int i, int j, int k) {
      const std::array<int, 3> key{ i, j, k };
      auto it = local.find(key);
      if (it != local.end())
      {
        return it->second;
      }
      const vtkIdType p = Point(ox + i * h, oy + j * h, oz + k * h, merge);
      local[key] = p;
      return p;
    };
    for (int k = 0; k < nz; ++k)
    {
      for (int j = 0; j < ny; ++j)
      {
        for (int i = 0; i < nx; ++i)
        {
          if (skip && skip(i, j, k))
          {
            continue;
          }
          const vtkIdType c[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
            id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
            id(i, j + 1, k + 1) };
          static const int even[5][4] = { { 0, 1, 3, 4 }, { 2, 3, 1, 6 }, { 5, 1, 6, 4 },
            { 7, 3, 4, 6 }, { 1, 3, 4, 6 } };
          static const int odd[5][4] = { { 1, 0, 2, 5 }, { 3, 0, 2, 7 }, { 4, 0, 5, 7 },
            { 6, 2, 5, 7 }, { 0, 2, 5, 7 } };
          const auto& pattern = ((i + j + k) % 2 == 0) ? even : odd;
          for (const auto& t : pattern)
          {
            Tet(c[t[0]], c[t[1]], c[t[2]], c[t[3]], true);
          }
        }
      }
    }
  }

  vtkSmartPointer<vtkUnstructuredGrid> Finish()
  {
    Grid->GetPointData()->AddArray(Rho);
    Grid->GetPointData()->SetActiveScalars("density");
    vtkNew<vtkTypeInt32Array> ids;
    ids->SetName("cell_id");
    for (vtkIdType c = 0; c < Grid->GetNumberOfCells(); ++c)
    {
      ids->InsertNextValue(static_cast<int32_t>(c));
    }
    Grid->GetCellData()->AddArray(ids);
    return Grid;
  }

  vtkSmartPointer<vtkUnstructuredGrid> Grid;
  vtkSmartPointer<vtkPoints> Points;
  vtkSmartPointer<vtkFloatArray> Rho;
  std::map<std::array<double, 3>, vtkIdType> Merged;
};

vtkSmartPointer<vtkStructuredGrid> CurvilinearStructured(int ni, int nj, int nk, bool dbl)
{
  auto sg = vtkSmartPointer<vtkStructuredGrid>::New();
  sg->SetDimensions(ni, nj, nk);
  vtkNew<vtkPoints> pts;
  pts->SetDataType(dbl ? VTK_DOUBLE : VTK_FLOAT);
  const vtkIdType n = static_cast<vtkIdType>(ni) * nj * nk;
  pts->SetNumberOfPoints(n);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("density");
  rho->SetNumberOfTuples(n);
  vtkSmartPointer<vtkDataArray> vel;
  if (dbl)
  {
    vel = vtkSmartPointer<vtkDoubleArray>::New();
  }
  else
  {
    vel = vtkSmartPointer<vtkFloatArray>::New();
  }
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  vel->SetNumberOfTuples(n);
  for (int k = 0; k < nk; ++k)
  {
    for (int j = 0; j < nj; ++j)
    {
      for (int i = 0; i < ni; ++i)
      {
        const vtkIdType id = i + static_cast<vtkIdType>(ni) * (j + static_cast<vtkIdType>(nj) * k);
        const double u = i / double(ni - 1), v = j / double(nj - 1), w = k / double(nk - 1);
        const double theta = 1.5 * kPi * v; // a 270 degree annular sector: not convex
        const double r = 1.0 + u * (1.0 + 0.15 * std::sin(2.0 * kPi * w));
        const double x = r * std::cos(theta), y = r * std::sin(theta);
        const double z = 3.0 * w + 0.2 * u * std::sin(3.0 * theta);
        pts->SetPoint(id, x, y, z);
        rho->SetValue(id, static_cast<float>(Density(x, y, z)));
        vel->SetTuple3(id, -y * (1.0 + 0.1 * z), x * (1.0 + 0.1 * z), 0.3 * std::sin(kPi * w));
      }
    }
  }
  sg->SetPoints(pts);
  sg->GetPointData()->AddArray(rho);
  sg->GetPointData()->AddArray(vel);
  sg->GetPointData()->SetActiveScalars("density");
  sg->GetPointData()->SetActiveVectors("velocity");
  vtkNew<vtkTypeInt32Array> block;
  block->SetName("block");
  const vtkIdType nc = static_cast<vtkIdType>(ni - 1) * (nj - 1) * (nk - 1);
  block->SetNumberOfTuples(nc);
  for (vtkIdType c = 0; c < nc; ++c)
  {
    block->SetValue(c, static_cast<int32_t>(c));
  }
  sg->GetCellData()->AddArray(block);
  return sg;
}

// ------------------------------------------------------------------------------------ TetGen
bool FileExists(const std::string& path)
{
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

vtkSmartPointer<vtkUnstructuredGrid> RunTetGen(const std::string& workDir, const std::string& base,
  const std::string& poly, const std::string& switches, std::string* error)
{
  gatun::testing::TetGenOutput out;
  if (!gatun::testing::runTetGen(poly, switches, workDir, base, out, error))
  {
    return nullptr;
  }
  // TetGen's points and tetrahedra, with our own arrays.
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> points;
  points->SetDataType(VTK_DOUBLE);
  const vtkIdType np = static_cast<vtkIdType>(out.xyz.size() / 3);
  points->SetNumberOfPoints(np);
  vtkNew<vtkFloatArray> rho;
  rho->SetName("density");
  vtkNew<vtkDoubleArray> potential;
  potential->SetName("potential");
  for (vtkIdType i = 0; i < np; ++i)
  {
    const double* p = &out.xyz[3 * static_cast<size_t>(i)];
    points->SetPoint(i, p);
    rho->InsertNextValue(static_cast<float>(Density(p[0], p[1], p[2])));
    potential->InsertNextValue(p[0] * p[1] - std::exp(-p[2]));
  }
  g->SetPoints(points);
  const vtkIdType nt = static_cast<vtkIdType>(out.tets.size() / 4);
  g->Allocate(nt);
  vtkNew<vtkDoubleArray> volume;
  volume->SetName("volume");
  for (vtkIdType c = 0; c < nt; ++c)
  {
    vtkIdType pts[4];
    double p[4][3];
    for (int i = 0; i < 4; ++i)
    {
      pts[i] = out.tets[4 * static_cast<size_t>(c) + static_cast<size_t>(i)];
      points->GetPoint(pts[i], p[i]);
    }
    g->InsertNextCell(VTK_TETRA, 4, pts);
    volume->InsertNextValue(TetVolume(p[0], p[1], p[2], p[3]));
  }
  g->GetPointData()->AddArray(rho);
  g->GetPointData()->AddArray(potential);
  g->GetPointData()->SetActiveScalars("density");
  g->GetCellData()->AddArray(volume);
  return g;
}

// ---------------------------------------------------------------------------------- Delaunay
vtkSmartPointer<vtkUnstructuredGrid> MakeDelaunay(int n, uint64_t seed, double alpha)
{
  Random rnd(seed);
  vtkNew<vtkPoints> pts;
  pts->SetDataType(VTK_DOUBLE);
  vtkNew<vtkDoubleArray> temperature;
  temperature->SetName("temperature");
  vtkNew<vtkTypeInt32Array> label;
  label->SetName("label");
  for (int i = 0; i < n; ++i)
  {
    double p[3];
    if (i % 3 == 0)
    {
      // a denser cluster (Box-Muller)
      for (double& c : p)
      {
        const double u1 = std::max(rnd.Uniform(), 1e-12), u2 = rnd.Uniform();
        c = 0.3 + 0.08 * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
      }
    }
    else
    {
      for (double& c : p)
      {
        c = rnd.Uniform();
      }
    }
    pts->InsertNextPoint(p);
    temperature->InsertNextValue(300.0 + 50.0 * p[0] * p[1] + rnd.Uniform());
    label->InsertNextValue(static_cast<int32_t>(i));
  }
  vtkNew<vtkPolyData> cloud;
  cloud->SetPoints(pts);
  cloud->GetPointData()->AddArray(temperature);
  cloud->GetPointData()->AddArray(label);
  cloud->GetPointData()->SetActiveScalars("temperature");
  vtkNew<vtkDelaunay3D> del;
  del->SetInputData(cloud);
  del->SetAlpha(alpha);
  del->AlphaTetsOn();
  del->AlphaTrisOff();
  del->AlphaLinesOff();
  del->AlphaVertsOff();
  del->Update();
  vtkUnstructuredGrid* d = del->GetOutput();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->SetPoints(d->GetPoints());
  g->GetPointData()->ShallowCopy(d->GetPointData());
  g->Allocate(d->GetNumberOfCells());
  for (vtkIdType c = 0; c < d->GetNumberOfCells(); ++c)
  {
    if (d->GetCellType(c) != VTK_TETRA)
    {
      continue; // keep only the tetrahedra
    }
    vtkIdType npts;
    const vtkIdType* ids;
    d->GetCells()->GetCellAtId(c, npts, ids);
    g->InsertNextCell(VTK_TETRA, npts, ids);
  }
  return g;
}

// ---------------------------------------------------------------------------------- edge cases
template <class ArrayT>
vtkSmartPointer<ArrayT> RandomArray(
  const char* name, int components, vtkIdType tuples, Random& rnd)
{
  auto a = vtkSmartPointer<ArrayT>::New();
  if (name)
  {
    a->SetName(name);
  }
  a->SetNumberOfComponents(components);
  a->SetNumberOfTuples(tuples);
  auto* bytes = static_cast<uint8_t*>(a->GetVoidPointer(0));
  const size_t n = static_cast<size_t>(tuples) * components * a->GetDataTypeSize();
  for (size_t i = 0; i < n; ++i)
  {
    bytes[i] = static_cast<uint8_t>(rnd.Next() >> 56);
  }
  return a;
}

/// Random bit patterns, so NaNs with payloads, infinities, -0 and denormals all occur; plus a
/// few of them placed on purpose at the start.
template <class ArrayT, class T>
vtkSmartPointer<ArrayT> RandomFloatArray(const char* name, int components, vtkIdType tuples,
  Random& rnd)
{
  auto a = RandomArray<ArrayT>(name, components, tuples, rnd);
  const T specials[] = { T(0), -T(0), std::numeric_limits<T>::infinity(),
    -std::numeric_limits<T>::infinity(), std::numeric_limits<T>::quiet_NaN(),
    std::numeric_limits<T>::denorm_min(), std::numeric_limits<T>::max(),
    std::numeric_limits<T>::lowest() };
  T* v = static_cast<T*>(a->GetVoidPointer(0));
  const vtkIdType count = a->GetNumberOfValues();
  for (vtkIdType i = 0; i < count && i < vtkIdType(sizeof(specials) / sizeof(T)); ++i)
  {
    v[i] = specials[i];
  }
  return a;
}

void AddAllTypes(vtkDataSetAttributes* attrs, vtkIdType n, Random& rnd, bool pointData)
{
  attrs->AddArray(RandomArray<vtkTypeInt8Array>("i8", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeUInt8Array>("u8", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeInt16Array>("i16", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeUInt16Array>("u16", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeInt32Array>("i32", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeUInt32Array>("u32", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeInt64Array>("i64", 1, n, rnd));
  attrs->AddArray(RandomArray<vtkTypeUInt64Array>("u64", 1, n, rnd));
  attrs->AddArray(RandomFloatArray<vtkTypeFloat32Array, float>("f32", 1, n, rnd));
  attrs->AddArray(RandomFloatArray<vtkTypeFloat64Array, double>("f64", 1, n, rnd));
  auto vec = RandomFloatArray<vtkTypeFloat64Array, double>("vec_f64", 3, n, rnd);
  vec->SetComponentName(0, "vx");
  vec->SetComponentName(1, "vy");
  vec->SetComponentName(2, "vz");
  attrs->AddArray(vec);
  attrs->AddArray(RandomFloatArray<vtkTypeFloat32Array, float>("tensor", 9, n, rnd));
  auto partlyNamed = RandomArray<vtkTypeInt32Array>("partly_named", 5, n, rnd);
  partlyNamed->SetComponentName(0, "first");
  partlyNamed->SetComponentName(3, "fourth");
  attrs->AddArray(partlyNamed);
  auto normals = vtkSmartPointer<vtkTypeFloat32Array>::New();
  normals->SetName("normals");
  normals->SetNumberOfComponents(3);
  for (vtkIdType i = 0; i < n; ++i)
  {
    const double t = 0.37 * i, u = 0.11 * i;
    normals->InsertNextTuple3(std::cos(t) * std::sin(u), std::sin(t) * std::sin(u), std::cos(u));
  }
  attrs->AddArray(normals);
  attrs->SetActiveScalars("i16");
  attrs->SetActiveVectors("vec_f64");
  attrs->SetActiveTensors("tensor");
  attrs->SetActiveNormals("normals");
  if (pointData)
  {
    attrs->AddArray(RandomFloatArray<vtkTypeFloat32Array, float>("tcoords", 2, n, rnd));
    attrs->SetActiveTCoords("tcoords");
  }
}

vtkSmartPointer<vtkUnstructuredGrid> EdgeArrays()
{
  Builder b(VTK_DOUBLE);
  b.Block(0, 0, 0, 2, 2, 2, 0.5);
  auto g = b.Finish();
  // Replace the builder's arrays by the full set.
  g->GetPointData()->Initialize();
  g->GetCellData()->Initialize();
  Random rnd(42);
  AddAllTypes(g->GetPointData(), g->GetNumberOfPoints(), rnd, true);
  AddAllTypes(g->GetCellData(), g->GetNumberOfCells(), rnd, false);
  vtkFieldData* fd = g->GetFieldData();
  vtkNew<vtkStringArray> notes;
  notes->SetName("notes");
  for (const char* s : { "", "hello", "\xc3\xbc" "n\xc3\xaf" "c\xc3\xb6" "d\xc3\xa9", "two\nlines",
         "tab\tand \"quotes\" <xml> & amp" })
  {
    notes->InsertNextValue(s);
  }
  notes->InsertNextValue(std::string(300, 'x'));
  fd->AddArray(notes);
  vtkNew<vtkTypeInt32Array> steps;
  steps->SetName("steps");
  for (int v : { 1, -2, 2147483647 })
  {
    steps->InsertNextValue(v);
  }
  fd->AddArray(steps);
  vtkNew<vtkTypeFloat64Array> time;
  time->SetName("TimeValue");
  time->InsertNextValue(0.125);
  fd->AddArray(time);
  fd->AddArray(RandomFloatArray<vtkTypeFloat32Array, float>("range", 2, 3, rnd));
  fd->AddArray(RandomArray<vtkTypeUInt64Array>("u64_field", 1, 4, rnd));
  return g;
}

/// Arrays whose VTK types have no fixed width of their own (vtkIdType, long, char) and the id
/// attributes (global ids must be vtkIdTypeArray in VTK).
vtkSmartPointer<vtkUnstructuredGrid> EdgeIdTypeArrays()
{
  Builder b;
  b.Block(0, 0, 0, 2, 1, 1, 0.5);
  auto g = b.Finish();
  Random rnd(7);
  vtkNew<vtkIdTypeArray> gids;
  gids->SetName("GlobalCellIds");
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    gids->InsertNextValue(1000 + c);
  }
  g->GetCellData()->SetGlobalIds(gids);
  vtkNew<vtkIdTypeArray> pids;
  pids->SetName("GlobalNodeIds");
  for (vtkIdType p = 0; p < g->GetNumberOfPoints(); ++p)
  {
    pids->InsertNextValue(5000 + p);
  }
  g->GetPointData()->SetGlobalIds(pids);
  g->GetPointData()->AddArray(RandomArray<vtkLongArray>("long", 1, g->GetNumberOfPoints(), rnd));
  g->GetPointData()->AddArray(
    RandomArray<vtkUnsignedLongArray>("ulong", 2, g->GetNumberOfPoints(), rnd));
  g->GetPointData()->AddArray(RandomArray<vtkCharArray>("char", 1, g->GetNumberOfPoints(), rnd));
  return g;
}

vtkSmartPointer<vtkUnstructuredGrid> EdgeMixedCells()
{
  Builder b;
  const vtkIdType h[8] = { b.Point(0, 0, 0), b.Point(1, 0, 0), b.Point(1, 1, 0), b.Point(0, 1, 0),
    b.Point(0, 0, 1), b.Point(1, 0, 1), b.Point(1, 1, 1), b.Point(0, 1, 1) };
  b.Cell(VTK_HEXAHEDRON, { h[0], h[1], h[2], h[3], h[4], h[5], h[6], h[7] });
  const vtkIdType apex = b.Point(0.5, 0.5, 1.6);
  b.Cell(VTK_PYRAMID, { h[4], h[5], h[6], h[7], apex });
  b.Cell(VTK_WEDGE,
    { h[1], b.Point(2, 0, 0), h[5], h[2], b.Point(2, 1, 0), h[6] });
  b.Tet(h[4], h[5], apex, b.Point(0.5, -0.6, 1.4), true);
  return b.Finish();
}

} // namespace

// ------------------------------------------------------------------------------------ public
vtkSmartPointer<vtkUnstructuredGrid> MakeCurvilinear(int ni, int nj, int nk, bool dbl)
{
  vtkSmartPointer<vtkStructuredGrid> sg = CurvilinearStructured(ni, nj, nk, dbl);
  vtkNew<vtkDataSetTriangleFilter> tri;
  tri->SetInputData(sg);
  tri->Update();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->ShallowCopy(tri->GetOutput());
  // vtkDataSetTriangleFilter always makes float points. It keeps the structured grid's points in
  // their order, so give the output the original points back (float64 for the f64 variants),
  // after checking that the order really is the same.
  vtkPoints* in = sg->GetPoints();
  vtkPoints* out = g->GetPoints();
  if (!out || out->GetNumberOfPoints() != in->GetNumberOfPoints())
  {
    return nullptr;
  }
  for (vtkIdType i = 0; i < in->GetNumberOfPoints(); ++i)
  {
    double a[3], b[3];
    in->GetPoint(i, a);
    out->GetPoint(i, b);
    for (int c = 0; c < 3; ++c)
    {
      if (static_cast<float>(a[c]) != static_cast<float>(b[c]))
      {
        return nullptr;
      }
    }
  }
  g->SetPoints(in);
  return g;
}

vtkSmartPointer<vtkUnstructuredGrid> MakeHexahedra(int ni, int nj, int nk)
{
  // A rectilinear grid with uneven spacing, mapped by one linear map (a shear): every cell is a
  // parallelepiped, so its faces are planar and its volume does not depend on how it is split.
  std::vector<double> a(ni), b(nj), c(nk);
  for (int i = 0; i < ni; ++i)
    a[i] = i + 0.15 * i * i;
  for (int j = 0; j < nj; ++j)
    b[j] = 0.8 * j + 0.1 * j * j;
  for (int k = 0; k < nk; ++k)
    c[k] = 0.5 * k + 0.2 * std::sqrt(double(k));
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  vtkNew<vtkPoints> pts;
  vtkNew<vtkFloatArray> rho;
  rho->SetName("density");
  vtkNew<vtkDoubleArray> vel;
  vel->SetName("velocity");
  vel->SetNumberOfComponents(3);
  for (int k = 0; k < nk; ++k)
    for (int j = 0; j < nj; ++j)
      for (int i = 0; i < ni; ++i)
      {
        const double x = a[i] + 0.3 * b[j], y = b[j] - 0.1 * c[k], z = c[k] + 0.2 * a[i];
        pts->InsertNextPoint(x, y, z);
        rho->InsertNextValue(static_cast<float>(Density(x, y, z)));
        vel->InsertNextTuple3(-y, x, 0.5 * z);
      }
  g->SetPoints(pts);
  g->GetPointData()->AddArray(rho);
  g->GetPointData()->AddArray(vel);
  g->GetPointData()->SetActiveScalars("density");
  g->GetPointData()->SetActiveVectors("velocity");
  vtkNew<vtkTypeInt32Array> block;
  block->SetName("block");
  g->Allocate((ni - 1) * (nj - 1) * (nk - 1));
  auto id = [&](int i, int j, int k) -> vtkIdType { return i + ni * (j + nj * k); };
  for (int k = 0; k + 1 < nk; ++k)
  {
    for (int j = 0; j + 1 < nj; ++j)
    {
      for (int i = 0; i + 1 < ni; ++i)
      {
        const vtkIdType h[8] = { id(i, j, k), id(i + 1, j, k), id(i + 1, j + 1, k),
          id(i, j + 1, k), id(i, j, k + 1), id(i + 1, j, k + 1), id(i + 1, j + 1, k + 1),
          id(i, j + 1, k + 1) };
        block->InsertNextValue(static_cast<int32_t>(g->InsertNextCell(VTK_HEXAHEDRON, 8, h)));
      }
    }
  }
  g->GetCellData()->AddArray(block);
  return g;
}

const std::vector<MeshSpec>& MeshSpecs()
{
  static const std::vector<MeshSpec> specs = {
    { "curv_small_f32", "curvilinear 9x7x5, float32 points", true, false },
    { "curv_small_f64", "curvilinear 9x7x5, float64 points", true, false },
    { "curv_medium_f32", "curvilinear 33x25x17, float32 points", true, false },
    { "curv_medium_f64", "curvilinear 33x25x17, float64 points", true, false },
    { "curv_large_f32", "curvilinear 61x61x61 (1,080,000 tetrahedra), float32 points", true,
      true },
    { "hex_grid_small", "6x5x4 points of sheared, unevenly spaced hexahedra (planar faces)",
      false, false },
    { "tetgen_holed", "TetGen: L-shaped slab with a through-hole (not convex)", true, false },
    { "tetgen_cavity", "TetGen: box with an inner cavity (nested shells)", true, false },
    { "tetgen_holed_bench", "TetGen: the holed slab, finer (benchmark)", true, true },
    { "delaunay_small", "vtkDelaunay3D of 400 random points", true, false },
    { "delaunay_medium", "vtkDelaunay3D of 12000 random points", true, false },
    { "delaunay_alpha", "vtkDelaunay3D alpha shape of 3000 points (non-manifold spots)", true,
      false },
    { "edge_components", "four disconnected components", true, false },
    { "edge_cavity_grid", "3x3x3 hexahedra minus the centre one, 5 tets each", true, false },
    { "edge_nonmanifold_edge", "tets and blocks sharing only an edge; a fan around an edge", true,
      false },
    { "edge_nonmanifold_vertex", "tets and blocks sharing only a vertex", true, false },
    { "edge_unused_points", "points used by no tetrahedron (first, middle, last)", true, false },
    { "edge_duplicate_points", "coincident points: a crack and an unused duplicate", true, false },
    { "edge_zero_volume", "zero-volume tetrahedra (coplanar, coincident points)", true, false },
    { "edge_inverted", "inverted tetrahedra, mixed orientation in one component", true, false },
    { "edge_repeated_vertex", "a tetrahedron that names one point twice", true, false },
    { "edge_single_tet", "one tetrahedron", true, false },
    { "edge_empty", "no points, no cells", true, false },
    { "edge_points_only", "points, no cells", true, false },
    { "edge_arrays", "point/cell arrays of every type, names, active attributes, field data",
      true, false },
    { "edge_idtype_arrays", "vtkIdType/long/char arrays, global ids", true, false },
    { "edge_unnamed_array", "unnamed point, cell and field arrays (in memory only)", true, false,
      false },
    { "edge_hexahedron", "one hexahedron", false, false },
    { "edge_mixed_cells", "hexahedron + pyramid + wedge + tetrahedron", false, false },
  };
  return specs;
}

vtkSmartPointer<vtkUnstructuredGrid> MakeMesh(
  const std::string& name, const std::string& workDir, std::string* error)
{
  std::string dummy;
  if (!error)
  {
    error = &dummy;
  }
  if (name == "curv_small_f32")
    return MakeCurvilinear(9, 7, 5, false);
  if (name == "curv_small_f64")
    return MakeCurvilinear(9, 7, 5, true);
  if (name == "curv_medium_f32")
    return MakeCurvilinear(33, 25, 17, false);
  if (name == "curv_medium_f64")
    return MakeCurvilinear(33, 25, 17, true);
  if (name == "curv_large_f32")
    return MakeCurvilinear(61, 61, 61, false);
  if (name == "hex_grid_small")
    return MakeHexahedra(6, 5, 4);
  if (name == "tetgen_holed")
    return RunTetGen(workDir, name, gatun::testing::holedSlabPoly(), "pq1.4a0.004", error);
  if (name == "tetgen_cavity")
    return RunTetGen(workDir, name, gatun::testing::cavityBoxPoly(), "pq1.4a0.01", error);
  if (name == "tetgen_holed_bench")
    return RunTetGen(workDir, name, gatun::testing::holedSlabPoly(), "pq1.4a0.00008", error);
  if (name == "delaunay_small")
    return MakeDelaunay(400, 1, 0.0);
  if (name == "delaunay_medium")
    return MakeDelaunay(12000, 2, 0.0);
  if (name == "delaunay_alpha")
    return MakeDelaunay(3000, 3, 0.06);
  if (name == "edge_components")
  {
    Builder b;
    b.Block(0, 0, 0, 2, 2, 2, 0.5);
    b.Block(3, 0, 0, 1, 1, 1, 1.0);
    b.Tet(b.Point(0, 3, 0), b.Point(1, 3, 0), b.Point(0, 4, 0), b.Point(0, 3, 1), true);
    b.Block(0, 0, 3, 3, 1, 1, 0.4);
    return b.Finish();
  }
  if (name == "edge_cavity_grid")
  {
    Builder b;
    b.Block(0, 0, 0, 3, 3, 3, 1.0, [](int i, int j, int k) { return i == 1 && j == 1 && k == 1; });
    return b.Finish();
  }
  if (name == "edge_nonmanifold_edge")
  {
    Builder b;
    const vtkIdType p0 = b.Point(0, 0, 0), p1 = b.Point(0, 0, 1);
    b.Tet(p0, p1, b.Point(1, 0, 0.3), b.Point(0.6, 0.8, 0.5), true);
    b.Tet(p0, p1, b.Point(-1, 0, 0.4), b.Point(-0.5, -0.8, 0.6), true);
    // a fan of three tetrahedra around one edge, no two sharing a face
    const vtkIdType q0 = b.Point(10, 0, 0), q1 = b.Point(10, 0, 1);
    for (int s = 0; s < 3; ++s)
    {
      const double a0 = 2.0 * kPi * s / 3.0, a1 = a0 + 1.0;
      b.Tet(q0, q1, b.Point(10 + std::cos(a0), std::sin(a0), 0.5),
        b.Point(10 + std::cos(a1), std::sin(a1), 0.5), true);
    }
    // two blocks sharing only the edge x = 6, y = 1
    b.Block(5, 0, 0, 2, 2, 2, 0.5);
    b.Block(6, 1, 0, 2, 2, 2, 0.5);
    return b.Finish();
  }
  if (name == "edge_nonmanifold_vertex")
  {
    Builder b;
    const vtkIdType p = b.Point(0, 0, 0);
    b.Tet(p, b.Point(1, 0, 0), b.Point(0, 1, 0), b.Point(0, 0, 1), true);
    b.Tet(p, b.Point(-1, 0, 0), b.Point(0, -1, 0), b.Point(0, 0, -1), true);
    b.Tet(p, b.Point(-1, 1, 0), b.Point(-1, 1, 1), b.Point(-1, 2, 0.5), true);
    // two blocks sharing only the corner (6, 1, 1)
    b.Block(5, 0, 0, 2, 2, 2, 0.5);
    b.Block(6, 1, 1, 2, 2, 2, 0.5);
    return b.Finish();
  }
  if (name == "edge_unused_points")
  {
    Builder b;
    b.Point(-5, -5, -5, false);
    b.Block(0, 0, 0, 2, 2, 2, 0.5);
    b.Point(-6, -6, -6, false);
    b.Point(0.25, 0.25, 0.25, false); // inside the block, used by nothing
    b.Block(1, 0, 0, 2, 2, 2, 0.5);   // shares the face x = 1
    b.Point(9, 9, 9, false);
    return b.Finish();
  }
  if (name == "edge_duplicate_points")
  {
    Builder b;
    b.Block(0, 0, 0, 2, 2, 2, 0.5);
    // the second block has its own copy of the shared face's points: a crack
    b.Block(1, 0, 0, 2, 2, 2, 0.5, nullptr, false);
    b.Point(0, 0, 0, false); // an unused exact duplicate of point 0
    // a tetrahedron on four coincident points (distinct ids)
    b.Tet(b.Point(5, 5, 5, false), b.Point(5, 5, 5, false), b.Point(5, 5, 5, false),
      b.Point(5, 5, 5, false));
    return b.Finish();
  }
  if (name == "edge_zero_volume")
  {
    Builder b;
    b.Block(0, 0, 0, 2, 2, 2, 0.5);
    // flat tetrahedra glued on the face z = 0 and on its own
    b.Tet(b.Point(0, 0, 0), b.Point(0.5, 0, 0), b.Point(0, 0.5, 0), b.Point(0.5, 0.5, 0));
    b.Tet(b.Point(3, 0, 0), b.Point(4, 0, 0), b.Point(3, 1, 0), b.Point(4, 1, 0));
    b.Tet(b.Point(3, 0, 0), b.Point(3.5, 0, 0), b.Point(4, 0, 0), b.Point(4.5, 0, 0)); // collinear
    return b.Finish();
  }
  if (name == "edge_inverted")
  {
    Builder b;
    b.Block(0, 0, 0, 3, 2, 2, 0.5);
    // invert every third tetrahedron of the first block (odd permutation: swap two vertices)
    vtkNew<vtkCellArray> cells;
    const vtkIdType n = b.Grid->GetNumberOfCells();
    for (vtkIdType c = 0; c < n; ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      b.Grid->GetCells()->GetCellAtId(c, npts, pts);
      vtkIdType v[4] = { pts[0], pts[1], pts[2], pts[3] };
      if (c % 3 == 1)
      {
        std::swap(v[0], v[1]);
      }
      cells->InsertNextCell(4, v);
    }
    b.Grid->SetCells(VTK_TETRA, cells);
    // a second component, inverted throughout
    const vtkIdType first = b.Grid->GetNumberOfCells();
    b.Block(3, 0, 0, 2, 2, 1, 0.5);
    vtkNew<vtkCellArray> cells2;
    for (vtkIdType c = 0; c < b.Grid->GetNumberOfCells(); ++c)
    {
      vtkIdType npts;
      const vtkIdType* pts;
      b.Grid->GetCells()->GetCellAtId(c, npts, pts);
      vtkIdType v[4] = { pts[0], pts[1], pts[2], pts[3] };
      if (c >= first)
      {
        std::swap(v[2], v[3]);
      }
      cells2->InsertNextCell(4, v);
    }
    b.Grid->SetCells(VTK_TETRA, cells2);
    return b.Finish();
  }
  if (name == "edge_repeated_vertex")
  {
    Builder b;
    b.Block(0, 0, 0, 1, 1, 1, 1.0);
    const vtkIdType a = b.Point(0, 0, 0), c = b.Point(1, 0, 0), d = b.Point(0, 0, -1);
    b.Tet(a, c, a, d);
    return b.Finish();
  }
  if (name == "edge_single_tet")
  {
    Builder b;
    b.Tet(b.Point(0, 0, 0), b.Point(1, 0, 0), b.Point(0, 1, 0), b.Point(0, 0, 1));
    return b.Finish();
  }
  if (name == "edge_empty")
  {
    auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
    vtkNew<vtkPoints> pts;
    g->SetPoints(pts);
    vtkNew<vtkCellArray> cells;
    g->SetCells(VTK_TETRA, cells);
    return g;
  }
  if (name == "edge_points_only")
  {
    Builder b;
    for (int i = 0; i < 7; ++i)
    {
      b.Point(i, i * i, -i, false);
    }
    return b.Finish();
  }
  if (name == "edge_arrays")
    return EdgeArrays();
  if (name == "edge_idtype_arrays")
    return EdgeIdTypeArrays();
  if (name == "edge_unnamed_array")
  {
    // XML .vtu files cannot hold an unnamed array (the writer invents a name): in memory only.
    Builder b;
    b.Block(0, 0, 0, 2, 1, 1, 0.5);
    auto g = b.Finish();
    Random rnd(11);
    g->GetPointData()->AddArray(
      RandomArray<vtkTypeUInt16Array>(nullptr, 2, g->GetNumberOfPoints(), rnd));
    g->GetCellData()->AddArray(RandomArray<vtkTypeInt8Array>(nullptr, 1, g->GetNumberOfCells(), rnd));
    g->GetFieldData()->AddArray(RandomArray<vtkTypeInt32Array>(nullptr, 1, 3, rnd));
    return g;
  }
  if (name == "edge_hexahedron")
  {
    Builder b;
    b.Cell(VTK_HEXAHEDRON,
      { b.Point(0, 0, 0), b.Point(1, 0, 0), b.Point(1, 1, 0), b.Point(0, 1, 0), b.Point(0, 0, 1),
        b.Point(1, 0, 1), b.Point(1, 1, 1), b.Point(0, 1, 1) });
    return b.Finish();
  }
  if (name == "edge_mixed_cells")
    return EdgeMixedCells();
  *error = "unknown mesh '" + name + "'";
  return nullptr;
}

vtkSmartPointer<vtkUnstructuredGrid> LoadCombustor(
  const std::string& dataDir, bool* missing, std::string* error)
{
  const std::string xyz = dataDir + "/combxyz.bin", q = dataDir + "/combq.bin";
  *missing = !FileExists(xyz) || !FileExists(q);
  if (*missing)
  {
    *error = "NASA combustor data not found: expected " + xyz + " and " + q;
    return nullptr;
  }
  OutputCapture capture;
  vtkNew<vtkMultiBlockPLOT3DReader> reader;
  reader->SetXYZFileName(xyz.c_str());
  reader->SetQFileName(q.c_str());
  reader->AutoDetectFormatOn();
  reader->Update();
  vtkMultiBlockDataSet* mb = reader->GetOutput();
  auto* sg = mb && mb->GetNumberOfBlocks() > 0 ? vtkStructuredGrid::SafeDownCast(mb->GetBlock(0))
                                               : nullptr;
  if (!sg)
  {
    *error = "vtkMultiBlockPLOT3DReader gave no structured grid for " + xyz + ": " + capture.Text();
    return nullptr;
  }
  vtkNew<vtkDataSetTriangleFilter> tri;
  tri->SetInputData(sg);
  tri->Update();
  auto g = vtkSmartPointer<vtkUnstructuredGrid>::New();
  g->ShallowCopy(tri->GetOutput());
  if (g->GetNumberOfPoints() != kCombustorPoints || g->GetNumberOfCells() != kCombustorTets)
  {
    *error = "combustor: expected " + std::to_string(kCombustorPoints) + " points and " +
      std::to_string(kCombustorTets) + " tetrahedra, got " +
      std::to_string(g->GetNumberOfPoints()) + " and " + std::to_string(g->GetNumberOfCells());
    return nullptr;
  }
  for (vtkIdType c = 0; c < g->GetNumberOfCells(); ++c)
  {
    if (g->GetCellType(c) != VTK_TETRA)
    {
      *error = "combustor: cell " + std::to_string(c) + " is not a tetrahedron";
      return nullptr;
    }
  }
  if (!g->GetPointData()->GetArray("Density") || !g->GetPointData()->GetScalars())
  {
    *error = "combustor: no Density scalars";
    return nullptr;
  }
  return g;
}

} // namespace gatuntest
