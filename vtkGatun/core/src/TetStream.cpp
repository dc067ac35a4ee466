// The decoder, as a stream: mirrors Encoder.cpp step for step. open() decodes the boundary
// surface; next() runs the peeling one tetrahedron at a time, decoding each new vertex's
// coordinates and selected arrays the moment it appears.
#include "gatun/TetStream.h"

#include "Limits.h"
#include "ParallelFor.h"
#include "StatsReport.h"
#include "TetGeometry.h"
#include "TetStreamImpl.h"

#include <algorithm>
#include <functional>
#include <cstring>
#include <sstream>

namespace gatun {

Status TetStream::Impl::fail(StatusCode c, const std::string& m) {
  if (St) St = Status(c, m);
  Done = true;
  return St;
}

bool TetStream::Impl::corrupt(const char* message) {
  fail(StatusCode::Corrupt, message);
  return false;
}

Stencil TetStream::Impl::previousStencil() const {
  Stencil s;
  if (VertexCount) {
    s.kind = StencilKind::Previous;
    s.v[0] = VertexCount - 1;
  }
  return s;
}

void TetStream::Impl::position(uint32_t v, double out[3]) const {
  uint64_t idx = storageIndex(Geometry, v);
  for (uint32_t k = 0; k < 3; ++k) out[k] = Geometry.value(idx, k);
}

namespace {
Status resolveNames(const std::vector<std::string>& names, const std::vector<ArrayDescriptor>& arrays, const char* what,
                    std::vector<int>& ids) {
  for (const auto& n : names) {
    auto it = std::find_if(arrays.begin(), arrays.end(), [&](const ArrayDescriptor& d) { return d.name == n; });
    if (it == arrays.end()) return {StatusCode::InvalidArgument, std::string("no ") + what + " array named '" + n + "' in the file"};
    ids.push_back(int(it - arrays.begin()));
  }
  return Status::ok();
}
} // namespace

Status TetStream::Impl::resolveArrays(StreamConfig& cfg) const {
  if (cfg.allArrays) {
    for (size_t i = 0; i < M.pointArrays.size(); ++i) cfg.pointArrays.push_back(int(i));
    for (size_t i = 0; i < M.cellArrays.size(); ++i) cfg.cellArrays.push_back(int(i));
    return Status::ok();
  }
  Status s = resolveNames(cfg.pointNames, M.pointArrays, "point", cfg.pointArrays);
  if (s) s = resolveNames(cfg.cellNames, M.cellArrays, "cell", cfg.cellArrays);
  return s;
}

Status TetStream::Impl::locateSections(const std::vector<SectionView>& sections, const StreamConfig& cfg) {
  const SectionView *surf = nullptr, *tets = nullptr, *tuples = nullptr, *geom = nullptr, *porder = nullptr, *corder = nullptr;
  std::vector<const SectionView*> parr(M.pointArrays.size(), nullptr), carr(M.cellArrays.size(), nullptr);
  for (const SectionView& s : sections) {
    const SectionView** slot = nullptr;
    switch (s.kind) {
      case SectionKind::Surface: slot = &surf; break;
      case SectionKind::Tets: slot = &tets; break;
      case SectionKind::TetVertexOrder: slot = &tuples; break;
      case SectionKind::Geometry: slot = &geom; break;
      case SectionKind::PointOrder: slot = &porder; break;
      case SectionKind::CellOrder: slot = &corder; break;
      case SectionKind::PointArray:
        if (s.index >= parr.size()) return {StatusCode::Corrupt, "point array section without a descriptor"};
        slot = &parr[s.index];
        break;
      case SectionKind::CellArray:
        if (s.index >= carr.size()) return {StatusCode::Corrupt, "cell array section without a descriptor"};
        slot = &carr[s.index];
        break;
      case SectionKind::FieldData:
        FieldData = s.data;
        FieldDataSize = s.size;
        continue;
      case SectionKind::Meta: continue;
      case SectionKind::PieceTable: case SectionKind::Piece: case SectionKind::PieceMap:
        return {StatusCode::Corrupt, "a piece section in a version-1 stream"}; // parseContainer rejects them first
    }
    if (*slot) return {StatusCode::Corrupt, "duplicate section"};
    *slot = &s;
  }
  if (!surf || !tets || !tuples || !geom) return {StatusCode::Corrupt, "a required section is missing"};
  if (M.keepOrder() && (!porder || !corder)) return {StatusCode::Corrupt, "an order section is missing"};
  if (M.fieldArrays && !FieldData) return {StatusCode::Corrupt, "the field data section is missing"};
  for (auto* s : {surf, tets, tuples, porder, corder})
    if (s && s->method != Method::RangeCoded) return {StatusCode::Corrupt, "connectivity sections must be range coded"};
  // Every boundary triangle and every tetrahedron costs at least one coded decision.
  if (M.boundaryFaces > maxDecisions(surf->size) || M.tets > maxDecisions(tets->size))
    return {StatusCode::Corrupt, "element counts are larger than the connectivity sections can hold"};
  SurfRc.reset(surf->data, surf->size);
  TetRc.reset(tets->data, tets->size);
  TupleRc.reset(tuples->data, tuples->size);
  if (porder) PointOrderRc.reset(porder->data, porder->size);
  if (corder) CellOrderRc.reset(corder->data, corder->size);
  PointArrays.resize(cfg.pointArrays.size());
  CellArrays.resize(cfg.cellArrays.size());
  // Every array's decoder is set up on its own: on a few threads when several sections are
  // decompressed whole here (zstd / lzma), which is most of open()'s time, and of a frame's
  // serial setup, for files whose arrays were best stored that way.
  std::vector<std::function<Status()>> jobs;
  size_t whole = 0;
  jobs.push_back([&] {
    const Status st = Geometry.init(*geom, M.coordinates.type, 3, M.points, M.keepOrder(), cfg.sections);
    return st ? st : Status(st.code(), "geometry: " + st.message());
  });
  whole += geom->method != Method::RangeCoded ? 1 : 0;
  for (size_t i = 0; i < cfg.pointArrays.size(); ++i) {
    const int id = cfg.pointArrays[i];
    if (!parr[id]) return {StatusCode::Corrupt, "point array section '" + M.pointArrays[id].name + "' is missing"};
    whole += parr[id]->method != Method::RangeCoded ? 1 : 0;
    jobs.push_back([&, i, id] {
      const auto& d = M.pointArrays[id];
      const Status st = PointArrays[i].init(*parr[id], d.type, d.components, M.points, M.keepOrder(), cfg.sections);
      return st ? st : Status(st.code(), "point array '" + d.name + "': " + st.message());
    });
  }
  for (size_t i = 0; i < cfg.cellArrays.size(); ++i) {
    const int id = cfg.cellArrays[i];
    if (!carr[id]) return {StatusCode::Corrupt, "cell array section '" + M.cellArrays[id].name + "' is missing"};
    whole += carr[id]->method != Method::RangeCoded ? 1 : 0;
    jobs.push_back([&, i, id] {
      const auto& d = M.cellArrays[id];
      const Status st = CellArrays[i].init(*carr[id], d.type, d.components, M.tets, cfg.retainCellValues, cfg.sections);
      return st ? st : Status(st.code(), "cell array '" + d.name + "': " + st.message());
    });
  }
  const Status s = parallelFor(jobs.size(), whole >= 2 ? 0u : 1u, [&](size_t j) { return jobs[j](); });
  if (!s) return s;
  if (Geometry.predictive() && Geometry.predictor() == Predictor::LinearFit)
    return {StatusCode::Corrupt, "geometry section uses a predictor that needs its own output"};
  return Status::ok();
}

Status readHeader(const uint8_t* data, size_t size, bool verifyChecksums, Meta& meta,
                  std::vector<SectionView>& sections, FileInfo& info) {
  Status st = parseContainer(data, size, verifyChecksums, sections);
  if (!st) return st;
  if (sections.empty() || sections[0].kind != SectionKind::Meta)
    return {StatusCode::Corrupt, "the first section is not the metadata"};
  st = parseMeta(sections[0].data, sections[0].size, meta);
  if (!st) return st;
  info = FileInfo{};
  info.versionMajor = kVersionMajor;
  info.versionMinor = uint16_t(data[10] | (data[11] << 8));
  info.points = meta.points;
  info.tets = meta.tets;
  info.boundaryFaces = meta.boundaryFaces;
  info.pointType = meta.coordinates.type;
  info.keepsOriginalOrder = meta.keepOrder();
  std::memcpy(info.bounds, meta.bounds, sizeof(meta.bounds));
  for (const auto& d : meta.pointArrays) info.pointArrays.push_back({d.name, d.type, d.components});
  for (const auto& d : meta.cellArrays) info.cellArrays.push_back({d.name, d.type, d.components});
  for (const auto& s : sections) info.sections.push_back({sectionName(s.kind, s.index, meta), s.size, methodName(s.method)});
  info.fileBytes = size;
  return Status::ok();
}

Status TetStream::Impl::open(const uint8_t* data, size_t size, const StreamConfig& cfg) {
  std::vector<SectionView> sections;
  St = readHeader(data, size, cfg.verifyChecksums, M, sections, Info);
  if (!St) return fail(St.code(), St.message());
  StreamConfig resolved = cfg;
  Status s = resolveArrays(resolved);
  if (s) s = locateSections(sections, resolved);
  if (!s) return fail(s.code(), s.message());
  PointArrayIds = resolved.pointArrays;
  CellArrayIds = resolved.cellArrays;
  RetainTets = cfg.retainTets;
  VertexOrder = cfg.vertexOrder || cfg.retainTets; // a whole mesh needs its order
  PeelTotal = M.tets - M.rawTets;
  WorkBudget = workBudget(M.tets, M.boundaryFaces);
  if (RetainTets) {
    // The counts are bounded by the section sizes by now (Limits.h), but reserve modestly anyway.
    TetTuples.reserve(size_t(std::min<uint64_t>(M.tets, 1u << 24)) * 4);
    TetOrig.reserve(size_t(std::min<uint64_t>(M.tets, 1u << 24)));
  }
  // Per-vertex state grows one vertex at a time; reserve what the sections can really hold
  // (every vertex of the surface or the peeling costs a coded decision) so it grows in place.
  const uint64_t plausible = std::min<uint64_t>(M.points, maxDecisions(size) / 8);
  Scb.reserveVertices(size_t(plausible));
  Tcb.reserveVertices(size_t(plausible));
  if (!decodeSurface()) return St;
  for (size_t i = 0; i < Boundary.size() / 3; ++i) Tcb.addBoundaryFace(&Boundary[3 * i], uint32_t(i));
  return St;
}

bool TetStream::Impl::checkCoders() {
  bool over = SurfRc.overrun() || TetRc.overrun() || TupleRc.overrun() || PointOrderRc.overrun() ||
              CellOrderRc.overrun() || Geometry.overrun();
  for (const auto& a : PointArrays) over |= a.overrun();
  for (const auto& a : CellArrays) over |= a.overrun();
  if (over) {
    fail(StatusCode::Truncated, "a coded section ends before its data does (file truncated or corrupted)");
    return false;
  }
  if (Tcb.work() + Scb.work() > WorkBudget) {
    fail(StatusCode::Corrupt, "connectivity is implausibly irregular (decoder work budget exceeded)");
    return false;
  }
  return true;
}

bool TetStream::Impl::newVertex(const Stencil& st, uint32_t& id) {
  if (VertexCount >= M.points) {
    fail(StatusCode::Corrupt, "the connectivity introduces more points than the file declares");
    return false;
  }
  id = VertexCount++;
  Scb.addVertex();
  Tcb.addVertex();
  if (M.keepOrder()) {
    int64_t o = int64_t(orderReference(st, OrigOf, id)) + PointOrder.decode(PointOrderRc);
    if (o < 0 || uint64_t(o) >= M.points) {
      fail(StatusCode::Corrupt, "original point id out of range");
      return false;
    }
    OrigOf.push_back(uint32_t(o));
  }
  static const std::function<const double*(int)> noPositions = [](int) -> const double* { return nullptr; };
  Geometry.decodeVertex(id, st, noPositions);
  if (!PointArrays.empty()) {
    // Positions of the stencil's vertices (0..3) and the new one (4), computed when first asked
    // for. The lambda captures one pointer, so the std::function holds it in place: capturing
    // each variable by reference cost a heap allocation per vertex.
    struct Lazy {
      const Impl* self;
      const Stencil* st;
      uint32_t id;
      bool have[5];
      double pos[5][3];
    } lazy{this, &st, id, {false, false, false, false, false}, {}};
    const std::function<const double*(int)> posFn = [&lazy](int i) -> const double* {
      if (!lazy.have[i]) {
        lazy.self->position(i == 4 ? lazy.id : lazy.st->v[i], lazy.pos[i]);
        lazy.have[i] = true;
      }
      return lazy.pos[i];
    };
    for (auto& a : PointArrays) a.decodeVertex(id, st, posFn);
  }
  return true;
}

bool TetStream::Impl::decodeSurface() {
  const bool flags = M.flags & kMetaSurfaceFlags;
  uint64_t coded = 0;
  while (coded < M.boundaryFaces) {
    if ((coded & 1023) == 0 && !checkCoders()) return false;
    uint32_t e, v;
    if (Scb.popOpenEdge(e)) {
      const OpenEdge E = Scb.edge(e);
      if (flags && !SurfCoder.decodeHas(SurfRc)) {
        Scb.closeTerminal(e);
        continue;
      }
      Scb.candidates(e, Cands);
      Apex a = SurfCoder.decode(SurfRc, Cands, VertexCount);
      if (a.kind == ApexKind::Candidate) {
        if (a.value >= Cands.size()) return corrupt("surface candidate out of range");
        v = Cands[a.value].vertex;
      } else if (a.kind == ApexKind::New) {
        Stencil s;
        s.kind = StencilKind::Parallelogram;
        s.v[0] = E.v[0]; s.v[1] = E.v[1]; s.v[2] = E.opposite;
        if (!newVertex(s, v)) return false;
      } else if (a.kind == ApexKind::Index && a.value < VertexCount && a.value != E.v[0] && a.value != E.v[1]) {
        v = a.value;
      } else {
        fail(StatusCode::Corrupt, "invalid boundary surface command");
        return false;
      }
      Scb.attach(e, v);
      Boundary.insert(Boundary.end(), {E.v[0], E.v[1], v});
    } else {
      uint32_t s[3];
      for (int k = 0; k < 3; ++k) {
        uint32_t id = SurfCoder.decodeSeedVertex(SurfRc, VertexCount);
        if (id == kNoVertex) {
          if (!newVertex(previousStencil(), id)) return false;
        } else if (id >= VertexCount) {
          fail(StatusCode::Corrupt, "surface seed vertex out of range");
          return false;
        }
        s[k] = id;
      }
      if (s[0] == s[1] || s[0] == s[2] || s[1] == s[2]) {
        fail(StatusCode::Corrupt, "degenerate surface seed triangle");
        return false;
      }
      Scb.attachSeed(s);
      Boundary.insert(Boundary.end(), {s[0], s[1], s[2]});
    }
    ++coded;
  }
  return checkCoders();
}

namespace {
inline FaceLink linkOf(const FaceOutcome& o) {
  if (!o.wasOpen) return {FaceKind::Later, 0, o.slot};
  return {o.boundary ? FaceKind::Boundary : FaceKind::Earlier, o.creator, o.slot};
}
} // namespace

bool TetStream::Impl::finishTet(StreamTet& tet, const uint32_t c[4], const FaceLink links[4], uint32_t across) {
  uint32_t out[4] = {c[0], c[1], c[2], c[3]};
  uint32_t perm = 24;
  if (Emitted < PeelTotal && VertexOrder) {
    if (M.keepOrder()) {
      perm = Perms.decode(TupleRc);
      if (perm >= 24) {
        fail(StatusCode::Corrupt, "invalid tetrahedron vertex order");
        return false;
      }
      uint32_t sorted[4];
      sortByOriginal(c, OrigOf, sorted);
      uint8_t p[4];
      permutationFromIndex(perm, p);
      for (int k = 0; k < 4; ++k) out[k] = sorted[p[k]];
    } else {
      double p[4][3];
      for (int k = 0; k < 4; ++k) position(c[k], p[k]);
      int sign = volumeSign(p[0], p[1], p[2], p[3]);
      unsigned parity = TupleRc.decode(Parity[sign + 1]) ^ unsigned(sign < 0);
      if (parity) std::swap(out[0], out[1]);
    }
  }
  for (int k = 0; k < 4; ++k) {
    tet.v[k] = out[k];
    int j = int(std::find(c, c + 4, out[k]) - c);
    tet.face[k] = links[j];
  }
  for (auto& a : CellArrays) a.decodeTet(Emitted);
  if (RetainTets) {
    TetTuples.insert(TetTuples.end(), out, out + 4);
    // The original cell order is needed only to assemble a whole mesh: the stream skips it.
    if (M.keepOrder()) {
      int64_t ref = across != kNoTet ? int64_t(TetOrig[across]) : Emitted ? int64_t(TetOrig.back()) : 0;
      int64_t o = ref + CellOrders[perm].decode(CellOrderRc);
      if (o < 0 || uint64_t(o) >= M.tets) {
        fail(StatusCode::Corrupt, "original cell id out of range");
        return false;
      }
      TetOrig.push_back(uint32_t(o));
    }
  }
  tet.index = Emitted++;
  if ((Emitted & 1023) == 0) {
    PeakBytes = std::max(PeakBytes, workingSetBytes());
    if (!checkCoders()) return false;
  }
  PeakFaces = std::max<uint64_t>(PeakFaces, Tcb.openFaces());
  return true;
}

bool TetStream::Impl::peelStep(StreamTet& tet, bool& emitted) {
  emitted = false;
  uint32_t f, v = 0; // (every kind of apex sets v; inlining left the compiler unsure)
  OpenFace F;
  if (!Tcb.popOpenFace(f, F)) return seedStep(tet) && (emitted = true);
  if ((M.flags & kMetaTetFlags) && !TetCoder.decodeHas(TetRc)) {
    Tcb.closeTerminal(f);
    return checkCoders();
  }
  Tcb.faceCandidates(f, Cands);
  Apex a = TetCoder.decode(TetRc, Cands, VertexCount);
  switch (a.kind) {
    case ApexKind::Candidate:
      if (a.value >= Cands.size()) return corrupt("FACE order out of range");
      v = Cands[a.value].vertex;
      break;
    case ApexKind::Vertex:
      Tcb.vertexCandidates(f, Cands, VCands);
      if (a.value >= VCands.size()) return corrupt("VERTEX order out of range");
      v = VCands[a.value];
      break;
    case ApexKind::Index:
      v = a.value;
      if (v >= VertexCount || v == F.v[0] || v == F.v[1] || v == F.v[2])
        return corrupt("INDEX out of range");
      break;
    case ApexKind::New: {
      Stencil s;
      s.kind = F.boundary ? StencilKind::FaceCentroid : StencilKind::FaceOpposite;
      s.v[0] = F.v[0]; s.v[1] = F.v[1]; s.v[2] = F.v[2]; s.v[3] = F.opposite;
      if (!newVertex(s, v)) return false;
      break;
    }
  }
  FaceOutcome outc[3];
  Tcb.attach(f, v, uint32_t(Emitted), outc);
  const uint32_t c[4] = {F.v[0], F.v[1], F.v[2], v};
  const FaceLink links[4] = {linkOf(outc[0]), linkOf(outc[1]), linkOf(outc[2]),
                             {F.boundary ? FaceKind::Boundary : FaceKind::Earlier, F.creator, f}};
  emitted = true;
  return finishTet(tet, c, links, F.boundary ? kNoTet : F.creator);
}

bool TetStream::Impl::seedStep(StreamTet& tet) {
  uint32_t s[4];
  for (int k = 0; k < 4; ++k) {
    uint32_t id = TetCoder.decodeSeedVertex(TetRc, VertexCount);
    if (id == kNoVertex) {
      if (!newVertex(previousStencil(), id)) return false;
    } else if (id >= VertexCount) {
      return corrupt("seed vertex out of range");
    }
    s[k] = id;
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if (s[i] == s[j]) return corrupt("degenerate seed tetrahedron");
  FaceOutcome outc[4];
  Tcb.attachSeed(s, uint32_t(Emitted), outc);
  const FaceLink links[4] = {linkOf(outc[0]), linkOf(outc[1]), linkOf(outc[2]), linkOf(outc[3])};
  return finishTet(tet, s, links, kNoTet);
}

bool TetStream::Impl::tailAndRaw(StreamTet& tet) {
  if (!TailDone) {
    uint32_t id;
    while (VertexCount < M.points) {
      if (!newVertex(previousStencil(), id)) return false;
      // Predictive coordinates cost decisions: a lying point count runs the coder dry here.
      if ((VertexCount & 1023) == 0 && !checkCoders()) return false;
    }
    TailDone = true;
  }
  if (RawDone >= M.rawTets) return false;
  if (!TetCoder.decodeHas(TetRc)) return corrupt("invalid raw tetrahedron marker");
  uint32_t c[4];
  for (int k = 0; k < 4; ++k) {
    c[k] = ApexCoder::decodeIndex(TetRc, VertexCount);
    if (c[k] >= VertexCount) return corrupt("raw tetrahedron index out of range");
  }
  ++RawDone;
  const FaceLink none[4] = {};
  return finishTet(tet, c, none, kNoTet);
}

bool TetStream::Impl::next(StreamTet& tet) {
  if (Done || !St) return false;
  while (Emitted < PeelTotal) {
    bool emitted;
    if (!peelStep(tet, emitted)) return false;
    if (emitted) return true;
  }
  if (tailAndRaw(tet)) return true;
  if (St && checkCoders()) {
    PeakBytes = std::max(PeakBytes, workingSetBytes());
    Done = true;
  }
  return false;
}

uint64_t TetStream::Impl::workingSetBytes() const {
  // Generic arrays whole (also when a SectionCache holds them: the stream needs them).
  uint64_t b = Geometry.predictive() ? uint64_t(VertexCount) * 3 * scalarSize(M.coordinates.type) : Geometry.wholeBytes();
  for (const auto& a : PointArrays)
    b += a.predictive() ? uint64_t(VertexCount) * a.components() * scalarSize(a.type()) : a.wholeBytes();
  for (const auto& a : CellArrays) b += a.wholeBytes();
  b += OrigOf.capacity() * 4 + Boundary.capacity() * 4;
  return b + Tcb.workingSetBytes() + Scb.workingSetBytes();
}

// ---- public wrapper -----------------------------------------------------------------------

TetStream::TetStream() : P(std::make_unique<Impl>()) {}
TetStream::~TetStream() = default;

Status TetStream::open(const uint8_t* data, size_t size, const StreamOptions& options) {
  P = std::make_unique<Impl>();
  StreamConfig cfg;
  cfg.pointNames = options.pointArrays;
  cfg.cellNames = options.cellArrays;
  cfg.vertexOrder = options.vertexOrder;
  cfg.sections = options.sections;
  return P->open(data, size, cfg);
}

const FileInfo& TetStream::info() const { return P->Info; }
const std::vector<uint32_t>& TetStream::boundaryFaces() const { return P->Boundary; }
bool TetStream::next(StreamTet& tet) { return P->next(tet); }
const Status& TetStream::status() const { return P->St; }
bool TetStream::finished() const { return P->Done && P->St; }
uint32_t TetStream::vertexCount() const { return P->vertexCount(); }
void TetStream::position(uint32_t v, double xyz[3]) const { P->position(v, xyz); }
double TetStream::pointValue(size_t which, uint32_t v, uint32_t c) const {
  const auto& a = P->PointArrays[which];
  return a.value(P->storageIndex(a, v), c);
}
uint32_t TetStream::pointComponents(size_t which) const { return P->PointArrays[which].components(); }
uint32_t TetStream::cellComponents(size_t which) const {
  return P->M.cellArrays[size_t(P->CellArrayIds[which])].components;
}
double TetStream::cellValue(size_t which, uint32_t c) const {
  return P->CellArrays[which].value(P->Emitted ? P->Emitted - 1 : 0, c);
}
uint64_t TetStream::workingSetBytes() const { return P->workingSetBytes(); }
uint64_t TetStream::peakWorkingSetBytes() const { return std::max(P->PeakBytes, P->workingSetBytes()); }
uint64_t TetStream::peakCutBorderFaces() const { return P->PeakFaces; }

} // namespace gatun
