#include "MetaSection.h"

#include "GenericCompressor.h"

#include <cmath>

namespace gatun {
namespace {

void writeDescriptor(ByteWriter& w, const ArrayDescriptor& d) {
  w.str(d.name);
  w.u8(d.hasName ? 1 : 0);
  w.u8(uint8_t(d.type));
  w.u8(d.typeHint);
  w.u32(d.components);
  w.u32(uint32_t(d.componentNames.size()));
  for (const auto& n : d.componentNames) w.str(n);
}

bool readDescriptor(ByteReader& r, ArrayDescriptor& d, bool allowString) {
  if (!r.str(d.name)) return false;
  d.hasName = r.u8() != 0;
  uint8_t t = r.u8();
  d.typeHint = r.u8();
  d.components = r.u32();
  uint32_t names = r.u32();
  if (!r.ok() || !isValidScalarType(t) || (!allowString && t == uint8_t(ScalarType::String))) return false;
  if (d.components == 0 || d.components > kMaxComponents || (names != 0 && names != d.components)) return false;
  d.type = ScalarType(t);
  d.componentNames.resize(names);
  for (auto& n : d.componentNames)
    if (!r.str(n)) return false;
  return true;
}

void writeActive(ByteWriter& w, const std::array<int32_t, kAttributeKinds>& a) {
  for (int32_t v : a) w.u32(uint32_t(v));
}

bool readActive(ByteReader& r, std::array<int32_t, kAttributeKinds>& a, size_t arrays) {
  for (int32_t& v : a) {
    v = int32_t(r.u32());
    if (v < -1 || v >= int64_t(arrays)) return false;
  }
  return r.ok();
}

} // namespace

ArrayDescriptor describe(const DataArray& a) {
  ArrayDescriptor d;
  d.name = a.name;
  d.hasName = a.hasName;
  d.type = a.type;
  d.typeHint = a.typeHint;
  d.components = a.components;
  d.componentNames = a.componentNames;
  return d;
}

DataArray emptyArray(const ArrayDescriptor& d) {
  DataArray a;
  a.name = d.name;
  a.hasName = d.hasName;
  a.type = d.type;
  a.typeHint = d.typeHint;
  a.components = d.components;
  a.componentNames = d.componentNames;
  return a;
}

void writeMeta(const Meta& m, std::vector<uint8_t>& out) {
  ByteWriter w(out);
  w.u64(m.points);
  w.u64(m.tets);
  w.u64(m.boundaryFaces);
  w.u64(m.rawTets);
  w.u32(m.flags);
  writeDescriptor(w, m.coordinates);
  for (double b : m.bounds) w.f64(b);
  w.u32(uint32_t(m.pointArrays.size()));
  for (const auto& d : m.pointArrays) writeDescriptor(w, d);
  writeActive(w, m.pointActive);
  w.u32(uint32_t(m.cellArrays.size()));
  for (const auto& d : m.cellArrays) writeDescriptor(w, d);
  writeActive(w, m.cellActive);
  w.u32(m.fieldArrays);
}

Status parseMeta(const uint8_t* data, size_t size, Meta& m) {
  ByteReader r(data, size);
  m.points = r.u64();
  m.tets = r.u64();
  m.boundaryFaces = r.u64();
  m.rawTets = r.u64();
  m.flags = r.u32();
  if (!readDescriptor(r, m.coordinates, false) || m.coordinates.components != 3)
    return {StatusCode::Corrupt, "invalid point coordinate descriptor in metadata"};
  for (double& b : m.bounds) b = r.f64();
  if (!r.ok()) return {StatusCode::Truncated, "metadata section is truncated"};
  if (m.points > kMaxPoints || m.rawTets > m.tets || m.tets > (uint64_t(1) << 40) || m.boundaryFaces > 4 * m.tets)
    return {StatusCode::Corrupt, "implausible counts in metadata"};
  if (m.tets >= (uint64_t(1) << 32)) return {StatusCode::Unsupported, "more than 2^32 tetrahedra"};
  for (auto* list : {&m.pointArrays, &m.cellArrays}) {
    uint32_t n = r.u32();
    if (!r.ok() || n > r.remaining()) return {StatusCode::Corrupt, "implausible array count in metadata"};
    list->resize(n);
    for (auto& d : *list)
      if (!readDescriptor(r, d, false)) return {StatusCode::Corrupt, "invalid array descriptor in metadata"};
    if (!readActive(r, list == &m.pointArrays ? m.pointActive : m.cellActive, n))
      return {StatusCode::Corrupt, "invalid active-attribute table in metadata"};
  }
  m.fieldArrays = r.u32();
  if (!r.ok() || m.fieldArrays > (1u << 20)) return {StatusCode::Corrupt, "invalid field data count in metadata"};
  return Status::ok();
}

void writeFieldData(const std::vector<DataArray>& arrays, std::vector<uint8_t>& out) {
  std::vector<uint8_t> raw;
  ByteWriter w(raw);
  for (const auto& a : arrays) {
    writeDescriptor(w, describe(a));
    if (a.type == ScalarType::String) {
      w.u64(a.strings.size());
      for (const auto& s : a.strings) w.str(s);
    } else {
      w.u64(a.bytes.size());
      w.bytes(a.bytes.data(), a.bytes.size());
    }
  }
  std::vector<uint8_t> packed;
  compressGeneric(Method::Zstd, raw, packed);
  ByteWriter o(out);
  o.u64(raw.size());
  o.bytes(packed.data(), packed.size());
}

Status parseFieldData(const uint8_t* data, size_t size, uint32_t count, std::vector<DataArray>& arrays) {
  ByteReader head(data, size);
  uint64_t rawSize = head.u64();
  if (!head.ok() || rawSize > (uint64_t(1) << 34)) return {StatusCode::Corrupt, "invalid field data section"};
  std::vector<uint8_t> raw;
  Status s = decompressGeneric(Method::Zstd, data + 8, size - 8, size_t(rawSize), raw);
  if (!s) return {StatusCode::Corrupt, "field data section: " + s.message()};
  ByteReader r(raw.data(), raw.size());
  arrays.clear();
  for (uint32_t i = 0; i < count; ++i) {
    ArrayDescriptor d;
    if (!readDescriptor(r, d, true)) return {StatusCode::Corrupt, "invalid field data array"};
    DataArray a = emptyArray(d);
    uint64_t n = r.u64();
    if (!r.ok() || n > r.remaining()) return {StatusCode::Corrupt, "invalid field data array size"};
    if (a.type == ScalarType::String) {
      a.strings.resize(size_t(n));
      for (auto& str : a.strings)
        if (!r.str(str, r.remaining())) return {StatusCode::Corrupt, "invalid field data string"};
    } else {
      if (n % scalarSize(a.type)) return {StatusCode::Corrupt, "invalid field data array size"};
      a.bytes.resize(size_t(n));
      r.bytes(a.bytes.data(), size_t(n));
    }
    arrays.push_back(std::move(a));
  }
  return r.ok() ? Status::ok() : Status{StatusCode::Corrupt, "field data section is truncated"};
}

} // namespace gatun
