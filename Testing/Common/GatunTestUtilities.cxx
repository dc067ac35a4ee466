#include "GatunTestUtilities.h"

#include <vtkAbstractArray.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDataArray.h>
#include <vtkDataSetAttributes.h>
#include <vtkFieldData.h>
#include <vtkObjectFactory.h>
#include <vtkOutputWindow.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkStringArray.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>
#include <vtkUnstructuredGridReader.h>
#include <vtkVariant.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cstring>
#include <fstream>
#include <iostream>
#include <sstream>

namespace gatuntest
{

std::string Lower(std::string s)
{
  for (char& c : s)
  {
    c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return s;
}

bool Contains(const std::string& haystack, const std::string& needle)
{
  return Lower(haystack).find(Lower(needle)) != std::string::npos;
}

namespace
{
bool EndsWith(const std::string& s, const std::string& suffix)
{
  return s.size() >= suffix.size() &&
    Lower(s.substr(s.size() - suffix.size())) == Lower(suffix);
}

std::string Name(vtkAbstractArray* a)
{
  if (!a)
  {
    return "(null array)";
  }
  return a->GetName() ? std::string("'") + a->GetName() + "'" : std::string("(unnamed)");
}

/// VTK types without a fixed width of their own (char, long, unsigned long): a format of
/// fixed-width types can only give them back as a type of the same width and signedness, so any
/// such type is accepted for them (with a note). Every other type must come back exactly: a
/// vtkTypeInt64Array (long long) that comes back as a vtkIdTypeArray is a difference.
bool SameWidthIntegers(int a, int b)
{
  auto key = [](int t) -> int {
    switch (t)
    {
      case VTK_CHAR:
      case VTK_SIGNED_CHAR:
        return 1;
      case VTK_LONG:
        return sizeof(long) == 8 ? 8 : 4;
      case VTK_ID_TYPE:
      case VTK_LONG_LONG:
        return 8;
      case VTK_INT:
        return 4;
      case VTK_UNSIGNED_LONG:
        return sizeof(long) == 8 ? -8 : -4;
      case VTK_UNSIGNED_LONG_LONG:
        return -8;
      case VTK_UNSIGNED_INT:
        return -4;
      default:
        return 1000 + t;
    }
  };
  return key(a) == key(b);
}

bool WithoutFixedWidth(int t)
{
  return t == VTK_CHAR || t == VTK_LONG || t == VTK_UNSIGNED_LONG;
}

std::string Hex(const uint8_t* p, size_t n)
{
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (size_t i = 0; i < n; ++i)
  {
    s += digits[p[i] >> 4];
    s += digits[p[i] & 15];
  }
  return s;
}

// Bytes of tuple `t` of a numeric array, appended to `out`. String arrays append their strings.
void AppendTuple(vtkAbstractArray* a, vtkIdType t, std::string& out)
{
  if (auto* da = vtkArrayDownCast<vtkDataArray>(a))
  {
    const size_t w = static_cast<size_t>(da->GetDataTypeSize()) * da->GetNumberOfComponents();
    const auto* base = static_cast<const char*>(da->GetVoidPointer(0));
    out.append(base + w * t, w);
    return;
  }
  for (int c = 0; c < a->GetNumberOfComponents(); ++c)
  {
    const std::string v = a->GetVariantValue(t * a->GetNumberOfComponents() + c).ToString();
    const uint64_t n = v.size();
    out.append(reinterpret_cast<const char*>(&n), sizeof n);
    out += v;
  }
}

// The 12 even permutations of 4 elements: these and only these keep a tetrahedron's orientation.
const int kEvenPermutations[12][4] = { { 0, 1, 2, 3 }, { 0, 2, 3, 1 }, { 0, 3, 1, 2 },
  { 1, 0, 3, 2 }, { 1, 2, 0, 3 }, { 1, 3, 2, 0 }, { 2, 0, 1, 3 }, { 2, 1, 3, 0 }, { 2, 3, 0, 1 },
  { 3, 0, 2, 1 }, { 3, 1, 0, 2 }, { 3, 2, 1, 0 } };

std::string PointKey(vtkUnstructuredGrid* g, vtkIdType i)
{
  std::string key;
  AppendTuple(g->GetPoints()->GetData(), i, key);
  vtkPointData* pd = g->GetPointData();
  for (int a = 0; a < pd->GetNumberOfArrays(); ++a)
  {
    AppendTuple(pd->GetAbstractArray(a), i, key);
  }
  return key;
}

std::string Describe(const std::string& pointKey)
{
  return "bytes " + Hex(reinterpret_cast<const uint8_t*>(pointKey.data()),
                      std::min<size_t>(pointKey.size(), 24)) +
    (pointKey.size() > 24 ? "..." : "");
}
} // namespace

vtkSmartPointer<vtkUnstructuredGrid> ReadGrid(const std::string& path, std::string* error)
{
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe)
    {
      if (error)
      {
        *error = "cannot open " + path;
      }
      return nullptr;
    }
  }
  OutputCapture capture;
  vtkSmartPointer<vtkUnstructuredGrid> out;
  if (EndsWith(path, ".vtk"))
  {
    vtkNew<vtkUnstructuredGridReader> r;
    r->SetFileName(path.c_str());
    r->ReadAllScalarsOn();
    r->ReadAllVectorsOn();
    r->ReadAllFieldsOn();
    r->Update();
    out = r->GetOutput();
  }
  else
  {
    vtkNew<vtkXMLUnstructuredGridReader> r;
    r->SetFileName(path.c_str());
    r->Update();
    out = r->GetOutput();
  }
  if (!capture.Errors().empty() || !out)
  {
    if (error)
    {
      *error = "reading " + path + " failed: " + capture.Errors();
    }
    return nullptr;
  }
  return out;
}

bool WriteVTU(vtkUnstructuredGrid* grid, const std::string& path, VTUCompressor compressor)
{
  vtkNew<vtkXMLUnstructuredGridWriter> w;
  w->SetInputData(grid);
  w->SetFileName(path.c_str());
  w->SetDataModeToAppended();
  w->EncodeAppendedDataOff();
  switch (compressor)
  {
    case VTUCompressor::None:
      w->SetCompressorTypeToNone();
      break;
    case VTUCompressor::ZLib:
      w->SetCompressorTypeToZLib();
      break;
    case VTUCompressor::LZ4:
      w->SetCompressorTypeToLZ4();
      break;
    case VTUCompressor::LZMA:
      w->SetCompressorTypeToLZMA();
      break;
  }
  w->SetHeaderTypeToUInt64();
  return w->Write() == 1;
}

std::vector<uint8_t> RawBytes(vtkAbstractArray* array)
{
  std::vector<uint8_t> bytes;
  auto* da = vtkArrayDownCast<vtkDataArray>(array);
  if (!da || da->GetNumberOfValues() == 0)
  {
    return bytes;
  }
  const size_t n = static_cast<size_t>(da->GetNumberOfValues()) * da->GetDataTypeSize();
  bytes.resize(n);
  std::memcpy(bytes.data(), da->GetVoidPointer(0), n);
  return bytes;
}

double TetVolume(const double a[3], const double b[3], const double c[3], const double d[3])
{
  const double u[3] = { b[0] - a[0], b[1] - a[1], b[2] - a[2] };
  const double v[3] = { c[0] - a[0], c[1] - a[1], c[2] - a[2] };
  const double w[3] = { d[0] - a[0], d[1] - a[1], d[2] - a[2] };
  return (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
           u[2] * (v[0] * w[1] - v[1] * w[0])) /
    6.0;
}

std::string CompareArrays(vtkAbstractArray* e, vtkAbstractArray* a, const std::string& where,
  bool compareValues)
{
  std::ostringstream msg;
  if (!e || !a)
  {
    if (e != a)
    {
      msg << where << ": array " << (e ? "missing in actual" : "unexpected in actual");
    }
    return msg.str();
  }
  const bool eNamed = e->GetName() != nullptr, aNamed = a->GetName() != nullptr;
  if (eNamed != aNamed || (eNamed && std::strcmp(e->GetName(), a->GetName()) != 0))
  {
    msg << where << ": name " << Name(e) << " != " << Name(a);
    return msg.str();
  }
  if (e->GetDataType() != a->GetDataType())
  {
    if (!WithoutFixedWidth(e->GetDataType()) ||
      !SameWidthIntegers(e->GetDataType(), a->GetDataType()))
    {
      msg << where << " " << Name(e) << ": data type " << e->GetDataTypeAsString() << " != "
          << a->GetDataTypeAsString();
      return msg.str();
    }
    std::cout << "note: " << where << " " << Name(e) << ": " << e->GetDataTypeAsString()
              << " came back as the same-width type " << a->GetDataTypeAsString() << "\n";
  }
  if (e->GetNumberOfComponents() != a->GetNumberOfComponents())
  {
    msg << where << " " << Name(e) << ": components " << e->GetNumberOfComponents()
        << " != " << a->GetNumberOfComponents();
    return msg.str();
  }
  if (e->GetNumberOfTuples() != a->GetNumberOfTuples())
  {
    msg << where << " " << Name(e) << ": tuples " << e->GetNumberOfTuples()
        << " != " << a->GetNumberOfTuples();
    return msg.str();
  }
  if (e->HasAComponentName() != a->HasAComponentName())
  {
    msg << where << " " << Name(e) << ": has component names " << e->HasAComponentName()
        << " != " << a->HasAComponentName();
    return msg.str();
  }
  if (e->HasAComponentName())
  {
    for (int c = 0; c < e->GetNumberOfComponents(); ++c)
    {
      const char* en = e->GetComponentName(c);
      const char* an = a->GetComponentName(c);
      if ((en == nullptr) != (an == nullptr) || (en && std::strcmp(en, an) != 0))
      {
        msg << where << " " << Name(e) << ": component " << c << " name '" << (en ? en : "(none)")
            << "' != '" << (an ? an : "(none)") << "'";
        return msg.str();
      }
    }
  }
  if (!compareValues)
  {
    return "";
  }
  auto* eda = vtkArrayDownCast<vtkDataArray>(e);
  auto* ada = vtkArrayDownCast<vtkDataArray>(a);
  if ((eda == nullptr) != (ada == nullptr))
  {
    msg << where << " " << Name(e) << ": numeric vs non-numeric array";
    return msg.str();
  }
  if (eda)
  {
    const std::vector<uint8_t> eb = RawBytes(e), ab = RawBytes(a);
    if (eb.size() != ab.size())
    {
      msg << where << " " << Name(e) << ": " << eb.size() << " bytes != " << ab.size();
      return msg.str();
    }
    const auto mm = std::mismatch(eb.begin(), eb.end(), ab.begin());
    if (mm.first != eb.end())
    {
      const size_t byte = static_cast<size_t>(mm.first - eb.begin());
      const size_t vs = static_cast<size_t>(eda->GetDataTypeSize());
      const size_t value = byte / vs;
      msg << where << " " << Name(e) << ": value " << value << " (tuple "
          << value / e->GetNumberOfComponents() << ") differs: expected bytes "
          << Hex(eb.data() + value * vs, vs) << ", got " << Hex(ab.data() + value * vs, vs);
      return msg.str();
    }
    return "";
  }
  for (vtkIdType i = 0; i < e->GetNumberOfValues(); ++i)
  {
    const std::string ev = e->GetVariantValue(i).ToString();
    const std::string av = a->GetVariantValue(i).ToString();
    if (ev != av)
    {
      msg << where << " " << Name(e) << ": value " << i << " '" << ev << "' != '" << av << "'";
      return msg.str();
    }
  }
  return "";
}

std::string CompareAttributeMetadata(vtkDataSetAttributes* e, vtkDataSetAttributes* a,
  const std::string& where, bool compareValues)
{
  std::ostringstream msg;
  if (e->GetNumberOfArrays() != a->GetNumberOfArrays())
  {
    msg << where << ": " << e->GetNumberOfArrays() << " arrays != " << a->GetNumberOfArrays()
        << " (expected:";
    for (int i = 0; i < e->GetNumberOfArrays(); ++i)
    {
      msg << " " << Name(e->GetAbstractArray(i));
    }
    msg << "; actual:";
    for (int i = 0; i < a->GetNumberOfArrays(); ++i)
    {
      msg << " " << Name(a->GetAbstractArray(i));
    }
    msg << ")";
    return msg.str();
  }
  for (int i = 0; i < e->GetNumberOfArrays(); ++i)
  {
    const std::string d = CompareArrays(e->GetAbstractArray(i), a->GetAbstractArray(i),
      where + " array " + std::to_string(i), compareValues);
    if (!d.empty())
    {
      return d;
    }
  }
  int ei[vtkDataSetAttributes::NUM_ATTRIBUTES], ai[vtkDataSetAttributes::NUM_ATTRIBUTES];
  e->GetAttributeIndices(ei);
  a->GetAttributeIndices(ai);
  for (int k = 0; k < vtkDataSetAttributes::NUM_ATTRIBUTES; ++k)
  {
    if (ei[k] != ai[k])
    {
      msg << where << ": active " << vtkDataSetAttributes::GetAttributeTypeAsString(k)
          << " is array " << ei[k] << " in expected, " << ai[k] << " in actual";
      return msg.str();
    }
  }
  return "";
}

std::string CompareFieldData(vtkFieldData* e, vtkFieldData* a, const std::string& where)
{
  const int en = e ? e->GetNumberOfArrays() : 0;
  const int an = a ? a->GetNumberOfArrays() : 0;
  if (en != an)
  {
    return where + ": " + std::to_string(en) + " arrays != " + std::to_string(an);
  }
  for (int i = 0; i < en; ++i)
  {
    const std::string d = CompareArrays(e->GetAbstractArray(i), a->GetAbstractArray(i),
      where + " array " + std::to_string(i), true);
    if (!d.empty())
    {
      return d;
    }
  }
  return "";
}

namespace
{
std::string ComparePointsMetadata(vtkUnstructuredGrid* e, vtkUnstructuredGrid* a, bool values)
{
  std::ostringstream msg;
  if (e->GetNumberOfPoints() != a->GetNumberOfPoints())
  {
    msg << "points: " << e->GetNumberOfPoints() << " != " << a->GetNumberOfPoints();
    return msg.str();
  }
  if (e->GetNumberOfCells() != a->GetNumberOfCells())
  {
    msg << "cells: " << e->GetNumberOfCells() << " != " << a->GetNumberOfCells();
    return msg.str();
  }
  if (e->GetNumberOfPoints() > 0)
  {
    // Point arrays are named differently by different writers ("Points", none): compare the rest.
    vtkDataArray* ep = e->GetPoints()->GetData();
    vtkDataArray* ap = a->GetPoints()->GetData();
    if (ep->GetDataType() != ap->GetDataType())
    {
      msg << "points: data type " << ep->GetDataTypeAsString() << " != "
          << ap->GetDataTypeAsString();
      return msg.str();
    }
    if (values)
    {
      const std::vector<uint8_t> eb = RawBytes(ep), ab = RawBytes(ap);
      const auto mm = std::mismatch(eb.begin(), eb.end(), ab.begin());
      if (eb.size() != ab.size() || mm.first != eb.end())
      {
        const size_t byte = static_cast<size_t>(mm.first - eb.begin());
        const size_t vs = static_cast<size_t>(ep->GetDataTypeSize());
        msg << "points: coordinate " << byte / vs << " (point " << byte / vs / 3
            << ") differs: expected bytes " << Hex(eb.data() + (byte / vs) * vs, vs) << ", got "
            << Hex(ab.data() + (byte / vs) * vs, vs);
        return msg.str();
      }
    }
  }
  return "";
}

std::vector<vtkIdType> CellPoints(vtkUnstructuredGrid* g, vtkIdType c)
{
  vtkIdType npts = 0;
  const vtkIdType* pts = nullptr;
  g->GetCells()->GetCellAtId(c, npts, pts);
  return std::vector<vtkIdType>(pts, pts + npts);
}
} // namespace

std::string CompareExact(vtkUnstructuredGrid* e, vtkUnstructuredGrid* a)
{
  if (!e || !a)
  {
    return e == a ? "" : "one of the grids is null";
  }
  std::string d = ComparePointsMetadata(e, a, true);
  if (!d.empty())
  {
    return d;
  }
  const vtkIdType nc = e->GetNumberOfCells();
  for (vtkIdType c = 0; c < nc; ++c)
  {
    if (e->GetCellType(c) != a->GetCellType(c))
    {
      return "cell " + std::to_string(c) + ": type " + std::to_string(e->GetCellType(c)) +
        " != " + std::to_string(a->GetCellType(c));
    }
    const std::vector<vtkIdType> ep = CellPoints(e, c), ap = CellPoints(a, c);
    if (ep != ap)
    {
      std::ostringstream msg;
      msg << "cell " << c << ": vertices (";
      for (vtkIdType v : ep)
      {
        msg << " " << v;
      }
      msg << " ) != (";
      for (vtkIdType v : ap)
      {
        msg << " " << v;
      }
      msg << " )";
      return msg.str();
    }
  }
  d = CompareAttributeMetadata(e->GetPointData(), a->GetPointData(), "point data", true);
  if (d.empty())
  {
    d = CompareAttributeMetadata(e->GetCellData(), a->GetCellData(), "cell data", true);
  }
  if (d.empty())
  {
    d = CompareFieldData(e->GetFieldData(), a->GetFieldData(), "field data");
  }
  return d;
}

std::string CompareUnordered(vtkUnstructuredGrid* e, vtkUnstructuredGrid* a)
{
  if (!e || !a)
  {
    return e == a ? "" : "one of the grids is null";
  }
  std::string d = ComparePointsMetadata(e, a, false);
  if (d.empty())
  {
    d = CompareAttributeMetadata(e->GetPointData(), a->GetPointData(), "point data", false);
  }
  if (d.empty())
  {
    d = CompareAttributeMetadata(e->GetCellData(), a->GetCellData(), "cell data", false);
  }
  if (d.empty())
  {
    d = CompareFieldData(e->GetFieldData(), a->GetFieldData(), "field data");
  }
  if (!d.empty())
  {
    return d;
  }
  const vtkIdType np = e->GetNumberOfPoints();
  std::vector<std::string> ek(np), ak(np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    ek[i] = PointKey(e, i);
    ak[i] = PointKey(a, i);
  }
  std::vector<std::string> dict = ek;
  std::sort(dict.begin(), dict.end());
  {
    std::vector<std::string> sa = ak;
    std::sort(sa.begin(), sa.end());
    const auto mm = std::mismatch(dict.begin(), dict.end(), sa.begin());
    if (mm.first != dict.end())
    {
      return "points (order-free): the multisets of (coordinates + point data) differ; first "
             "difference in sorted order: expected " +
        Describe(*mm.first) + ", got " + Describe(*mm.second);
    }
  }
  dict.erase(std::unique(dict.begin(), dict.end()), dict.end());
  auto canonical = [&dict](const std::string& key) -> uint64_t {
    return static_cast<uint64_t>(std::lower_bound(dict.begin(), dict.end(), key) - dict.begin());
  };
  std::vector<uint64_t> ecan(np), acan(np);
  for (vtkIdType i = 0; i < np; ++i)
  {
    ecan[i] = canonical(ek[i]);
    acan[i] = canonical(ak[i]);
  }
  ek.clear();
  ak.clear();
  auto cellKeys = [](vtkUnstructuredGrid* g, const std::vector<uint64_t>& can) {
    const vtkIdType nc = g->GetNumberOfCells();
    std::vector<std::string> keys(nc);
    vtkCellData* cd = g->GetCellData();
    for (vtkIdType c = 0; c < nc; ++c)
    {
      std::string& key = keys[c];
      const unsigned char type = static_cast<unsigned char>(g->GetCellType(c));
      key += static_cast<char>(type);
      std::vector<vtkIdType> pts = CellPoints(g, c);
      std::vector<uint64_t> ids;
      for (vtkIdType p : pts)
      {
        ids.push_back(can[p]);
      }
      if (type == VTK_TETRA && ids.size() == 4)
      {
        std::array<uint64_t, 4> best{ ~0ull, ~0ull, ~0ull, ~0ull };
        for (const auto& perm : kEvenPermutations)
        {
          const std::array<uint64_t, 4> cand{ ids[perm[0]], ids[perm[1]], ids[perm[2]],
            ids[perm[3]] };
          best = std::min(best, cand);
        }
        ids.assign(best.begin(), best.end());
      }
      for (uint64_t id : ids)
      {
        key.append(reinterpret_cast<const char*>(&id), sizeof id);
      }
      for (int i = 0; i < cd->GetNumberOfArrays(); ++i)
      {
        AppendTuple(cd->GetAbstractArray(i), c, key);
      }
    }
    std::sort(keys.begin(), keys.end());
    return keys;
  };
  const std::vector<std::string> ec = cellKeys(e, ecan), ac = cellKeys(a, acan);
  const auto mm = std::mismatch(ec.begin(), ec.end(), ac.begin());
  if (mm.first != ec.end())
  {
    auto describe = [](const std::string& k) {
      std::ostringstream s;
      s << "type " << int(static_cast<unsigned char>(k[0])) << " vertices";
      for (size_t i = 1; i + 8 <= k.size() && i < 1 + 8 * 4; i += 8)
      {
        uint64_t id;
        std::memcpy(&id, k.data() + i, 8);
        s << " " << id;
      }
      return s.str();
    };
    return "cells (order-free): the multisets of (type, oriented vertices, cell data) differ; "
           "first difference in sorted order: expected " +
      describe(*mm.first) + ", got " + describe(*mm.second) +
      " (vertex ids are ranks of distinct points)";
  }
  return "";
}

// ---------------------------------------------------------------------------------------------
namespace
{
class CaptureWindow : public vtkOutputWindow
{
public:
  static CaptureWindow* New();
  vtkTypeMacro(CaptureWindow, vtkOutputWindow);
  void DisplayText(const char* text) override
  {
    if (text)
    {
      Text += text;
    }
  }
  void DisplayErrorText(const char* text) override
  {
    if (text)
    {
      Errors += text;
      Text += text;
    }
  }
  void DisplayWarningText(const char* text) override
  {
    if (text)
    {
      Warnings += text;
      Text += text;
    }
  }
  void DisplayGenericWarningText(const char* text) override { DisplayWarningText(text); }
  std::string Text, Errors, Warnings;
};
vtkStandardNewMacro(CaptureWindow);
} // namespace

struct OutputCapture::Impl
{
  vtkOutputWindow* Previous = nullptr;
  vtkSmartPointer<CaptureWindow> Window;
};

OutputCapture::OutputCapture()
  : P(new Impl)
{
  P->Previous = vtkOutputWindow::GetInstance();
  P->Previous->Register(nullptr);
  P->Window = vtkSmartPointer<CaptureWindow>::New();
  vtkOutputWindow::SetInstance(P->Window);
}

OutputCapture::~OutputCapture()
{
  vtkOutputWindow::SetInstance(P->Previous);
  P->Previous->UnRegister(nullptr);
  delete P;
}

std::string OutputCapture::Text() const
{
  return P->Window->Text;
}

std::string OutputCapture::Errors() const
{
  return P->Window->Errors;
}

std::string OutputCapture::Warnings() const
{
  return P->Window->Warnings;
}

void OutputCapture::Clear()
{
  P->Window->Text.clear();
  P->Window->Errors.clear();
  P->Window->Warnings.clear();
}

} // namespace gatuntest
