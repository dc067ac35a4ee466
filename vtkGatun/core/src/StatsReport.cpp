#include "StatsReport.h"

#include <algorithm>

namespace gatun {

const char* commandName(Command c) {
  static const char* n[] = {"FACE", "VERTEX", "EXPLICIT", "INDEX", "SEED", "RAW"};
  return unsigned(c) < kCommandKinds ? n[unsigned(c)] : "?";
}

std::string sectionName(SectionKind kind, uint32_t index, const Meta& meta) {
  switch (kind) {
    case SectionKind::Meta: return "meta";
    case SectionKind::Surface: return "boundary";
    case SectionKind::Tets: return "connectivity";
    case SectionKind::Geometry: return "geometry";
    case SectionKind::PointArray:
      return "point:" + (index < meta.pointArrays.size() ? meta.pointArrays[index].name : std::to_string(index));
    case SectionKind::CellArray:
      return "cell:" + (index < meta.cellArrays.size() ? meta.cellArrays[index].name : std::to_string(index));
    case SectionKind::FieldData: return "field";
    case SectionKind::PointOrder: return "order:points";
    case SectionKind::CellOrder: return "order:cells";
    case SectionKind::TetVertexOrder: return meta.keepOrder() ? "order:tet-vertices" : "orientation";
    case SectionKind::PieceTable: return "piece-table";
    case SectionKind::Piece: return "piece:" + std::to_string(index);
    case SectionKind::PieceMap: return "piece-map:" + std::to_string(index);
  }
  return "?";
}

void addSectionSize(std::vector<SectionSize>& total, const SectionSize& s) {
  auto it = std::find_if(total.begin(), total.end(), [&](const SectionSize& t) { return t.name == s.name; });
  if (it == total.end()) {
    total.push_back(s);
    return;
  }
  it->bytes += s.bytes;
  if (it->method != s.method) it->method = "mixed";
}

void fillEncodeStats(const std::vector<Section>& sections, const Meta& meta, uint64_t total, EncodeStats& s) {
  s.points = meta.points;
  s.tets = meta.tets;
  s.boundaryFaces = meta.boundaryFaces;
  s.totalBytes = total;
  uint64_t counted = 0;
  for (const Section& sec : sections) {
    uint64_t b = sec.payload.size();
    s.sections.push_back({sectionName(sec.kind, sec.index, meta), b, methodName(sec.method)});
    switch (sec.kind) {
      case SectionKind::Surface: s.boundaryBytes += b; break;
      case SectionKind::Tets: s.connectivityBytes += b; break;
      case SectionKind::Geometry: s.geometryBytes += b; break;
      case SectionKind::PointArray: s.pointDataBytes += b; break;
      case SectionKind::CellArray: s.cellDataBytes += b; break;
      case SectionKind::PointOrder: case SectionKind::CellOrder: case SectionKind::TetVertexOrder: s.orderBytes += b; break;
      default: continue;
    }
    counted += b;
  }
  s.otherBytes = total - counted;
}

} // namespace gatun
