// Whole-mesh decoding on top of the stream, and the file helpers.
#include "gatun/Decoder.h"

#include "MetaSection.h"
#include "PiecedFile.h"
#include "gatun/Pieces.h"
#include "TetStreamImpl.h"

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

namespace gatun {
namespace {

/// Checks that ids are a permutation of 0..n-1.
bool isPermutation(const std::vector<uint32_t>& ids, uint64_t n) {
  if (ids.size() != n) return false;
  std::vector<uint8_t> seen(ids.size(), 0);
  for (uint32_t i : ids) {
    if (i >= n || seen[i]) return false;
    seen[i] = 1;
  }
  return true;
}

/// Moves tuples from decode/stream order to original order: out[order[i]] = in[i].
std::vector<uint8_t> scatter(const std::vector<uint8_t>& in, const std::vector<uint32_t>& order, size_t tupleBytes) {
  std::vector<uint8_t> out(in.size());
  for (size_t i = 0; i < order.size(); ++i)
    std::memcpy(&out[size_t(order[i]) * tupleBytes], &in[i * tupleBytes], tupleBytes);
  return out;
}

template <typename Dec>
std::vector<uint8_t> takeValues(Dec& dec, bool keep, const std::vector<uint32_t>& order, size_t tupleBytes) {
  // Predictive arrays are in decode order; generic ones already in storage order.
  if (dec.predictive() && keep) return scatter(dec.takeBytes(), order, tupleBytes);
  return dec.takeBytes();
}

void remapActive(const std::array<int32_t, kAttributeKinds>& active, const std::vector<int>& kept,
                 std::array<int32_t, kAttributeKinds>& out) {
  for (int k = 0; k < kAttributeKinds; ++k) {
    auto it = std::find(kept.begin(), kept.end(), active[k]);
    out[k] = (active[k] >= 0 && it != kept.end()) ? int32_t(it - kept.begin()) : -1;
  }
}

Status assemble(TetStream::Impl& s, Mesh& mesh) {
  const Meta& M = s.M;
  const bool keep = M.keepOrder();
  if (s.vertexCount() != M.points) return {StatusCode::Corrupt, "the stream decoded fewer points than the file declares"};
  if (keep && !isPermutation(s.OrigOf, M.points)) return {StatusCode::Corrupt, "the original point order is not a permutation"};
  if (keep && !isPermutation(s.TetOrig, M.tets)) return {StatusCode::Corrupt, "the original cell order is not a permutation"};
  mesh = Mesh{};
  mesh.points = emptyArray(M.coordinates);
  mesh.points.bytes = takeValues(s.Geometry, keep, s.OrigOf, 3 * scalarSize(M.coordinates.type));
  mesh.tets.resize(size_t(M.tets) * 4);
  for (size_t t = 0; t < size_t(M.tets); ++t) {
    size_t dst = keep ? size_t(s.TetOrig[t]) : t;
    for (int k = 0; k < 4; ++k) {
      uint32_t v = s.TetTuples[4 * t + k];
      mesh.tets[4 * dst + k] = keep ? s.OrigOf[v] : v;
    }
  }
  for (size_t i = 0; i < s.PointArrays.size(); ++i) {
    const auto& d = M.pointArrays[s.PointArrayIds[i]];
    DataArray a = emptyArray(d);
    a.bytes = takeValues(s.PointArrays[i], keep, s.OrigOf, d.components * scalarSize(d.type));
    mesh.pointData.arrays.push_back(std::move(a));
  }
  for (size_t i = 0; i < s.CellArrays.size(); ++i) {
    const auto& d = M.cellArrays[s.CellArrayIds[i]];
    DataArray a = emptyArray(d);
    // Cell arrays are always in stream order.
    a.bytes = keep ? scatter(s.CellArrays[i].takeBytes(), s.TetOrig, d.components * scalarSize(d.type))
                   : s.CellArrays[i].takeBytes();
    mesh.cellData.arrays.push_back(std::move(a));
  }
  remapActive(M.pointActive, s.PointArrayIds, mesh.pointData.active);
  remapActive(M.cellActive, s.CellArrayIds, mesh.cellData.active);
  if (M.fieldArrays) {
    Status st = parseFieldData(s.FieldData, s.FieldDataSize, M.fieldArrays, mesh.fieldData);
    if (!st) return st;
  }
  return Status::ok();
}

bool listed(const std::vector<std::string>& names, const std::string& name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

} // namespace

Status decodeLayout(const uint8_t* data, size_t size, const DecoderOptions& options, Mesh& mesh) {
  Meta meta;
  std::vector<SectionView> sections;
  FileInfo info;
  Status st = readHeader(data, size, options.verifyChecksums, meta, sections, info);
  if (!st) return st;
  mesh = Mesh{};
  mesh.points = emptyArray(meta.coordinates);
  const bool all = options.allArrays && options.pointArrays.empty() && options.cellArrays.empty();
  std::vector<int> points, cells;
  for (size_t i = 0; i < meta.pointArrays.size(); ++i)
    if (all || listed(options.pointArrays, meta.pointArrays[i].name)) {
      points.push_back(int(i));
      mesh.pointData.arrays.push_back(emptyArray(meta.pointArrays[i]));
    }
  for (size_t i = 0; i < meta.cellArrays.size(); ++i)
    if (all || listed(options.cellArrays, meta.cellArrays[i].name)) {
      cells.push_back(int(i));
      mesh.cellData.arrays.push_back(emptyArray(meta.cellArrays[i]));
    }
  remapActive(meta.pointActive, points, mesh.pointData.active);
  remapActive(meta.cellActive, cells, mesh.cellData.active);
  return Status::ok();
}

namespace {

Status decodeAllPieces(const uint8_t* data, size_t size, Mesh& mesh, const DecoderOptions& options, DecodeStats* stats) {
  PiecedFile f;
  Status st = openPiecedFile(data, size, options.verifyChecksums, f);
  if (!st) return st;
  std::vector<uint32_t> all(f.pieces.size());
  for (uint32_t p = 0; p < all.size(); ++p) all[p] = p;
  st = decodePieces(data, size, all, mesh, options);
  if (st && stats) {
    *stats = DecodeStats{};
    stats->points = mesh.pointCount();
    stats->tets = mesh.tetCount();
  }
  return st;
}

} // namespace

Status readInfo(const uint8_t* data, size_t size, FileInfo& info) {
  if (isPiecedFile(data, size)) return readPiecedInfo(data, size, info);
  Meta meta;
  std::vector<SectionView> sections;
  Status s = readHeader(data, size, true, meta, sections, info);
  if (!s || !meta.fieldArrays) return s;
  // Field data is small: list its arrays too.
  for (const SectionView& v : sections)
    if (v.kind == SectionKind::FieldData) {
      std::vector<DataArray> arrays;
      s = parseFieldData(v.data, v.size, meta.fieldArrays, arrays);
      if (!s) return s;
      for (const DataArray& a : arrays) info.fieldArrays.push_back({a.name, a.type, a.components});
    }
  return Status::ok();
}

Status decode(const uint8_t* data, size_t size, Mesh& mesh, const DecoderOptions& options, DecodeStats* stats) {
  if (isPiecedFile(data, size)) return decodeAllPieces(data, size, mesh, options, stats);
  StreamConfig cfg;
  cfg.allArrays = options.allArrays && options.pointArrays.empty() && options.cellArrays.empty();
  cfg.pointNames = options.pointArrays;
  cfg.cellNames = options.cellArrays;
  cfg.retainCellValues = true;
  cfg.retainTets = true;
  cfg.verifyChecksums = options.verifyChecksums;
  TetStream::Impl s;
  Status st = s.open(data, size, cfg);
  if (!st) return st;
  StreamTet tet;
  while (s.next(tet)) {
    if (options.progress && (tet.index & 0xFFFF) == 0 && s.M.tets &&
        !options.progress(0.95 * double(tet.index) / double(s.M.tets)))
      return {StatusCode::InvalidArgument, "cancelled"};
  }
  if (!s.St) return s.St;
  st = assemble(s, mesh);
  if (!st) return st;
  if (stats) {
    stats->points = s.M.points;
    stats->tets = s.M.tets;
    stats->peakCutBorderFaces = s.PeakFaces;
    stats->peakWorkingSetBytes = std::max(s.PeakBytes, s.workingSetBytes());
  }
  if (options.progress) options.progress(1.0);
  return Status::ok();
}

Status readFile(const std::string& path, std::vector<uint8_t>& bytes) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    return {StatusCode::IoError, "'" + path + "' is not a regular file (missing, or a directory)"};
  std::ifstream in(path, std::ios::binary);
  if (!in) return {StatusCode::IoError, "cannot open '" + path + "' for reading"};
  in.seekg(0, std::ios::end);
  std::streamoff n = in.tellg();
  if (n < 0) return {StatusCode::IoError, "cannot read '" + path + "'"};
  in.seekg(0);
  bytes.resize(size_t(n));
  if (n && !in.read(reinterpret_cast<char*>(bytes.data()), n)) return {StatusCode::IoError, "cannot read '" + path + "'"};
  return Status::ok();
}

Status writeFile(const std::string& path, const std::vector<uint8_t>& bytes) {
  // Write beside the target and rename: a failed write never leaves a half file under the name.
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) return {StatusCode::IoError, "cannot open '" + path + "' for writing"};
    out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
    out.close();
    if (!out) {
      std::remove(tmp.c_str());
      return {StatusCode::IoError, "cannot write '" + path + "' (disk full?)"};
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    return {StatusCode::IoError, "cannot move the new file into place as '" + path + "'"};
  }
  return Status::ok();
}

} // namespace gatun
