#include "gatun/Mesh.h"

#include <cstring>
#include <sstream>

namespace gatun {

size_t scalarSize(ScalarType t) {
  switch (t) {
    case ScalarType::Int8: case ScalarType::UInt8: return 1;
    case ScalarType::Int16: case ScalarType::UInt16: return 2;
    case ScalarType::Int32: case ScalarType::UInt32: case ScalarType::Float32: return 4;
    case ScalarType::Int64: case ScalarType::UInt64: case ScalarType::Float64: return 8;
    case ScalarType::String: return 0;
  }
  return 0;
}

const char* scalarTypeName(ScalarType t) {
  static const char* names[] = {"?", "int8", "uint8", "int16", "uint16", "int32", "uint32",
                                "int64", "uint64", "float32", "float64", "string"};
  unsigned i = unsigned(t);
  return i < sizeof(names) / sizeof(names[0]) ? names[i] : "?";
}

bool isValidScalarType(uint8_t raw) { return raw >= 1 && raw <= 11; }

uint64_t DataArray::valueCount() const {
  if (type == ScalarType::String) return strings.size();
  size_t s = scalarSize(type);
  return s ? bytes.size() / s : 0;
}

uint64_t DataArray::tupleCount() const { return components ? valueCount() / components : 0; }

namespace {

std::string compareArray(const std::string& where, const DataArray& a, const DataArray& b) {
  std::ostringstream s;
  if (a.name != b.name || a.hasName != b.hasName) s << where << ": name '" << a.name << "' vs '" << b.name << "'";
  else if (a.typeHint != b.typeHint) s << where << " '" << a.name << "': type hint " << int(a.typeHint) << " vs " << int(b.typeHint);
  else if (a.type != b.type) s << where << " '" << a.name << "': type " << scalarTypeName(a.type) << " vs " << scalarTypeName(b.type);
  else if (a.components != b.components) s << where << " '" << a.name << "': " << a.components << " vs " << b.components << " components";
  else if (a.componentNames != b.componentNames) s << where << " '" << a.name << "': component names differ";
  else if (a.strings != b.strings) s << where << " '" << a.name << "': string values differ";
  else if (a.bytes.size() != b.bytes.size()) s << where << " '" << a.name << "': " << a.valueCount() << " vs " << b.valueCount() << " values";
  else if (!a.bytes.empty() && std::memcmp(a.bytes.data(), b.bytes.data(), a.bytes.size()) != 0) {
    size_t i = 0;
    while (a.bytes[i] == b.bytes[i]) ++i;
    size_t vs = scalarSize(a.type) * a.components;
    s << where << " '" << a.name << "': bytes differ first in tuple " << (vs ? i / vs : i);
  }
  return s.str();
}

std::string compareSet(const std::string& where, const AttributeSet& a, const AttributeSet& b) {
  if (a.arrays.size() != b.arrays.size()) {
    std::ostringstream s;
    s << where << ": " << a.arrays.size() << " vs " << b.arrays.size() << " arrays";
    return s.str();
  }
  for (size_t i = 0; i < a.arrays.size(); ++i) {
    std::string d = compareArray(where, a.arrays[i], b.arrays[i]);
    if (!d.empty()) return d;
  }
  if (a.active != b.active) return where + ": active attributes differ";
  return "";
}

} // namespace

std::string compareMeshes(const Mesh& a, const Mesh& b) {
  std::string d = compareArray("points", a.points, b.points);
  if (!d.empty()) return d;
  if (a.tets.size() != b.tets.size()) {
    std::ostringstream s;
    s << "tetrahedra: " << a.tetCount() << " vs " << b.tetCount();
    return s.str();
  }
  for (size_t i = 0; i < a.tets.size(); ++i)
    if (a.tets[i] != b.tets[i]) {
      std::ostringstream s;
      s << "tetrahedron " << i / 4 << ": vertex " << i % 4 << " is " << a.tets[i] << " vs " << b.tets[i];
      return s.str();
    }
  if (!(d = compareSet("point data", a.pointData, b.pointData)).empty()) return d;
  if (!(d = compareSet("cell data", a.cellData, b.cellData)).empty()) return d;
  if (a.fieldData.size() != b.fieldData.size()) return "field data: array counts differ";
  for (size_t i = 0; i < a.fieldData.size(); ++i)
    if (!(d = compareArray("field data", a.fieldData[i], b.fieldData[i])).empty()) return d;
  return "";
}

} // namespace gatun
