// The encoder: analyses the mesh, runs the boundary-surface traversal and the peeling with the
// shared cut-border state machines, then codes coordinates, arrays and the original order
// against the traversal order. Mirrors TetStream.cpp (the decoder) step for step.
#include "gatun/Encoder.h"

#include "EncoderInternal.h"

#include "ApexCoder.h"
#include "ArrayCodec.h"
#include "Container.h"
#include "Limits.h"
#include "MeshAnalysis.h"
#include "MetaSection.h"
#include "OrderCodec.h"
#include "SurfaceCutBorder.h"
#include "TetCutBorder.h"
#include "StatsReport.h"
#include "TetGeometry.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace gatun {
namespace {

/// One tetrahedron as the decoder will emit it.
struct TraceTet {
  uint32_t original;     // original cell id
  uint32_t canonical[4]; // decode ids in traversal order (current face sorted, then apex)
  bool raw;
  uint32_t across = kNoTet; // stream index of the tetrahedron across the current face, if any
  uint8_t perm = 24;        // original vertex order symbol (order kept), 24 when none
};

class EncoderImpl {
public:
  EncoderImpl(const Mesh& m, const EncoderOptions& o, EncodeStats* s) : M(m), Opt(o), Stats(s) {}
  Status run(std::vector<uint8_t>& out);
  /// Decode id -> original point: the order in which a decoder returns the points when the
  /// original order is not kept.
  std::vector<uint32_t> takeDecodeOrder() { return std::move(OrigOf); }

private:
  bool progress(double f) const { return !Opt.progress || Opt.progress(f); }
  uint32_t newVertex(uint32_t orig, const Stencil& s);
  Stencil previousStencil() const;
  void codeSurface(std::vector<uint8_t>& out);
  Status codeTets(std::vector<uint8_t>& out);
  void codeTuples(std::vector<uint8_t>& out);
  void codePointOrder(std::vector<uint8_t>& out);
  void codeCellOrder(std::vector<uint8_t>& out);
  void buildPositions();
  void tally(Command c) { if (Stats) ++Stats->commands[size_t(c)]; }

  const Mesh& M;
  const EncoderOptions& Opt;
  EncodeStats* Stats;

  std::vector<uint8_t> Raw; // per original tet: coded raw (repeats a vertex)
  TetAdjacency Adj;
  SurfaceAdjacency SurfAdj;
  std::vector<uint32_t> DecodeId; // original point -> decode id
  std::vector<uint32_t> OrigOf;   // decode id -> original point
  std::vector<Stencil> Stencils;
  std::vector<uint32_t> BoundaryOrder; // decode ids, 3 per boundary triangle, traversal order
  std::vector<TraceTet> Trace;
  std::vector<double> Positions;       // decode order
  SurfaceCutBorder Scb;
  TetCutBorder Tcb;
  uint32_t Flags = 0;
};

} // namespace

Status validateMesh(const Mesh& M) {
  const uint64_t np = M.pointCount();
  if (M.points.components != 3 || M.points.type == ScalarType::String)
    return {StatusCode::InvalidArgument, "points must be a 3-component numeric array"};
  if (M.points.bytes.size() != np * 3 * scalarSize(M.points.type))
    return {StatusCode::InvalidArgument, "point array size is not a whole number of points"};
  if (np > kMaxPoints) return {StatusCode::Unsupported, "more than 2^32-2 points"};
  if (M.tets.size() % 4) return {StatusCode::InvalidArgument, "tetrahedron list is not a multiple of 4 indices"};
  if (M.tetCount() >= (uint64_t(1) << 32) - 1) return {StatusCode::Unsupported, "more than 2^32-2 tetrahedra"};
  for (size_t i = 0; i < M.tets.size(); ++i)
    if (M.tets[i] >= np) {
      std::ostringstream s;
      s << "tetrahedron " << i / 4 << " refers to point " << M.tets[i] << " but there are " << np << " points";
      return {StatusCode::InvalidArgument, s.str()};
    }
  auto checkSet = [](const AttributeSet& set, uint64_t tuples, const char* what) -> Status {
    for (const auto& a : set.arrays) {
      if (a.type == ScalarType::String)
        return {StatusCode::Unsupported, std::string(what) + " array '" + a.name + "' holds strings (only field data may)"};
      if (a.components == 0 || a.components > kMaxComponents)
        return {StatusCode::Unsupported, std::string(what) + " array '" + a.name + "' has an unsupported number of components"};
      if (a.bytes.size() != tuples * a.components * scalarSize(a.type))
        return {StatusCode::InvalidArgument, std::string(what) + " array '" + a.name + "' does not have one tuple per element"};
      if (!a.componentNames.empty() && a.componentNames.size() != a.components)
        return {StatusCode::InvalidArgument, std::string(what) + " array '" + a.name + "' has a wrong number of component names"};
    }
    for (int32_t i : set.active)
      if (i < -1 || i >= int32_t(set.arrays.size())) return {StatusCode::InvalidArgument, "active attribute index out of range"};
    return Status::ok();
  };
  Status s = checkSet(M.pointData, np, "point");
  if (s) s = checkSet(M.cellData, M.tetCount(), "cell");
  for (const auto& a : M.fieldData)
    if (a.components == 0 || a.components > kMaxComponents) return {StatusCode::Unsupported, "field data array '" + a.name + "' has an unsupported number of components"};
  return s;
}

namespace {

Stencil EncoderImpl::previousStencil() const {
  Stencil s;
  if (!OrigOf.empty()) {
    s.kind = StencilKind::Previous;
    s.v[0] = uint32_t(OrigOf.size() - 1);
  }
  return s;
}

uint32_t EncoderImpl::newVertex(uint32_t orig, const Stencil& s) {
  uint32_t id = uint32_t(OrigOf.size());
  DecodeId[orig] = id;
  OrigOf.push_back(orig);
  Stencils.push_back(s);
  Scb.addVertex();
  Tcb.addVertex();
  return id;
}

void EncoderImpl::codeSurface(std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  ApexCoder coder;
  const auto& tris = Adj.boundary();
  std::vector<uint8_t> done(tris.size(), 0);
  std::vector<Candidate> cands;
  size_t coded = 0, seedScan = 0;
  const bool flags = Flags & kMetaSurfaceFlags;
  while (coded < tris.size()) {
    uint32_t e;
    if (Scb.popOpenEdge(e)) {
      const OpenEdge E = Scb.edge(e);
      auto range = SurfAdj.find(OrigOf[E.v[0]], OrigOf[E.v[1]]);
      const EdgeRecord* hit = nullptr;
      for (auto* r = range.first; r != range.second; ++r)
        if (!done[r->tri]) { hit = r; break; }
      if (flags) coder.encodeHas(rc, hit != nullptr);
      if (!hit) { Scb.closeTerminal(e); continue; }
      const FaceRecord& t = tris[hit->tri];
      uint32_t o = (t.a != hit->a && t.a != hit->b) ? t.a : (t.b != hit->a && t.b != hit->b) ? t.b : t.c;
      uint32_t count = uint32_t(OrigOf.size());
      Apex apex;
      uint32_t v = DecodeId[o];
      Scb.candidates(e, cands);
      if (v == kNoVertex) {
        apex.kind = ApexKind::New;
      } else {
        auto it = std::find_if(cands.begin(), cands.end(), [v](const Candidate& c) { return c.vertex == v; });
        apex = it != cands.end() ? Apex{ApexKind::Candidate, uint32_t(it - cands.begin())} : Apex{ApexKind::Index, v};
      }
      coder.encode(rc, cands, apex, count);
      if (v == kNoVertex) {
        Stencil s;
        s.kind = StencilKind::Parallelogram;
        s.v[0] = E.v[0]; s.v[1] = E.v[1]; s.v[2] = E.opposite;
        v = newVertex(o, s);
      }
      Scb.attach(e, v);
      BoundaryOrder.insert(BoundaryOrder.end(), {E.v[0], E.v[1], v});
      done[hit->tri] = 1;
      ++coded;
    } else {
      while (done[seedScan]) ++seedScan;
      const FaceRecord& t = tris[seedScan];
      uint32_t s[3];
      const uint32_t o[3] = {t.a, t.b, t.c};
      for (int k = 0; k < 3; ++k) {
        uint32_t v = DecodeId[o[k]];
        coder.encodeSeedVertex(rc, v == kNoVertex, v, uint32_t(OrigOf.size()));
        s[k] = v == kNoVertex ? newVertex(o[k], previousStencil()) : v;
      }
      Scb.attachSeed(s);
      BoundaryOrder.insert(BoundaryOrder.end(), {s[0], s[1], s[2]});
      done[seedScan] = 1;
      ++coded;
    }
  }
  rc.finish();
}

Status EncoderImpl::codeTets(std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  ApexCoder coder;
  const size_t nt = M.tetCount();
  for (size_t i = 0; i < BoundaryOrder.size() / 3; ++i) Tcb.addBoundaryFace(&BoundaryOrder[3 * i], uint32_t(i));
  std::vector<uint8_t> visited(nt, 0);
  const size_t peelTotal = nt - size_t(std::count(Raw.begin(), Raw.end(), 1));
  const bool flags = Flags & kMetaTetFlags;
  std::vector<Candidate> cands;
  std::vector<uint32_t> vcands;
  size_t seedScan = 0;
  Trace.reserve(nt);
  while (Trace.size() < peelTotal) {
    if ((Trace.size() & 0xFFFF) == 0 && !progress(0.1 + 0.5 * double(Trace.size()) / double(nt)))
      return {StatusCode::InvalidArgument, "cancelled"};
    uint32_t f;
    const uint32_t tetIndex = uint32_t(Trace.size());
    FaceOutcome outc[4];
    OpenFace F;
    if (Tcb.popOpenFace(f, F)) {
      auto range = Adj.find(OrigOf[F.v[0]], OrigOf[F.v[1]], OrigOf[F.v[2]]);
      const FaceRecord* hit = nullptr;
      for (auto* r = range.first; r != range.second; ++r)
        if (!visited[r->tet]) { hit = r; break; }
      if (flags) coder.encodeHas(rc, hit != nullptr);
      if (!hit) { Tcb.closeTerminal(f); continue; }
      const uint32_t* tv = &M.tets[4 * size_t(hit->tet)];
      uint32_t o = tv[0];
      for (int k = 0; k < 4; ++k)
        if (tv[k] != hit->a && tv[k] != hit->b && tv[k] != hit->c) o = tv[k];
      uint32_t v = DecodeId[o];
      const uint32_t count = uint32_t(OrigOf.size());
      Apex apex{ApexKind::New, 0};
      Tcb.faceCandidates(f, cands);
      if (v != kNoVertex) {
        auto it = std::find_if(cands.begin(), cands.end(), [v](const Candidate& c) { return c.vertex == v; });
        if (it != cands.end()) {
          apex = {ApexKind::Candidate, uint32_t(it - cands.begin())};
        } else {
          Tcb.vertexCandidates(f, cands, vcands);
          auto jt = std::find(vcands.begin(), vcands.end(), v);
          apex = jt != vcands.end() ? Apex{ApexKind::Vertex, uint32_t(jt - vcands.begin())} : Apex{ApexKind::Index, v};
        }
      }
      coder.encode(rc, cands, apex, count);
      switch (apex.kind) {
        case ApexKind::Candidate:
          tally(Command::Face);
          if (Stats) ++Stats->faceOrders[std::min<uint32_t>(apex.value, 3)];
          break;
        case ApexKind::Vertex: tally(Command::Vertex); break;
        case ApexKind::Index: tally(Command::Index); break;
        case ApexKind::New: tally(Command::Explicit); break;
      }
      if (v == kNoVertex) {
        Stencil s;
        s.kind = F.boundary ? StencilKind::FaceCentroid : StencilKind::FaceOpposite;
        s.v[0] = F.v[0]; s.v[1] = F.v[1]; s.v[2] = F.v[2]; s.v[3] = F.opposite;
        v = newVertex(o, s);
      }
      Tcb.attach(f, v, tetIndex, outc);
      Trace.push_back({hit->tet, {F.v[0], F.v[1], F.v[2], v}, false, F.boundary ? kNoTet : F.creator});
      visited[hit->tet] = 1;
    } else {
      while (visited[seedScan] || Raw[seedScan]) ++seedScan;
      const uint32_t* tv = &M.tets[4 * seedScan];
      uint32_t s[4];
      for (int k = 0; k < 4; ++k) {
        uint32_t v = DecodeId[tv[k]];
        coder.encodeSeedVertex(rc, v == kNoVertex, v, uint32_t(OrigOf.size()));
        s[k] = v == kNoVertex ? newVertex(tv[k], previousStencil()) : v;
      }
      tally(Command::Seed);
      if (Stats) ++Stats->seedTets;
      Tcb.attachSeed(s, tetIndex, outc);
      Trace.push_back({uint32_t(seedScan), {s[0], s[1], s[2], s[3]}, false});
      visited[seedScan] = 1;
    }
  }
  // Points no peeled tetrahedron uses, in original order, then the raw tetrahedra.
  for (uint32_t p = 0; p < uint32_t(M.pointCount()); ++p)
    if (DecodeId[p] == kNoVertex) {
      newVertex(p, previousStencil());
      if (Stats) ++Stats->isolatedPoints;
    }
  for (size_t t = 0; t < nt; ++t) {
    if (!Raw[t]) continue;
    const uint32_t* tv = &M.tets[4 * t];
    TraceTet r{uint32_t(t), {0, 0, 0, 0}, true};
    coder.encodeHas(rc, true); // costs a decision, so the decoder can bound the raw count
    for (int k = 0; k < 4; ++k) {
      r.canonical[k] = DecodeId[tv[k]];
      ApexCoder::encodeIndex(rc, r.canonical[k], uint32_t(OrigOf.size()));
    }
    tally(Command::Raw);
    if (Stats) ++Stats->rawTets;
    Trace.push_back(r);
  }
  rc.finish();
  if (Tcb.work() + Scb.work() > workBudget(nt, Adj.boundary().size()))
    return {StatusCode::Unsupported, "mesh is too irregular for the peeling coder (cut-border work budget exceeded)"};
  return Status::ok();
}

void EncoderImpl::buildPositions() {
  Positions.resize(3 * OrigOf.size());
  dispatchPositions(M.points, OrigOf, Positions);
}

// Original vertex order of each tetrahedron. With the order kept: the permutation from the
// vertices sorted by original point id. Otherwise only the orientation: one bit, predicted by
// the sign of the canonical tuple's volume.
void EncoderImpl::codeTuples(std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  TetPermutationCoder perms;
  BitModel parity[3];
  for (TraceTet& t : Trace) {
    if (t.raw) continue;
    const uint32_t* orig = &M.tets[4 * size_t(t.original)];
    uint32_t o[4];
    for (int k = 0; k < 4; ++k) o[k] = DecodeId[orig[k]];
    if (Flags & kMetaKeepOrder) {
      uint32_t sorted[4];
      sortByOriginal(t.canonical, OrigOf, sorted);
      uint8_t p[4];
      for (int k = 0; k < 4; ++k) p[k] = uint8_t(std::find(sorted, sorted + 4, o[k]) - sorted);
      t.perm = uint8_t(permutationIndex(p));
      perms.encode(rc, t.perm);
    } else {
      int sign = volumeSign(Positions, t.canonical);
      rc.encode(parity[sign + 1], permutationParity(t.canonical, o) ^ (sign < 0));
    }
  }
  rc.finish();
}

void EncoderImpl::codePointOrder(std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  DeltaCoder coder;
  for (size_t d = 0; d < OrigOf.size(); ++d)
    coder.encode(rc, int64_t(OrigOf[d]) - int64_t(orderReference(Stencils[d], OrigOf, d)));
  rc.finish();
}

// Original cell ids as differences from the tetrahedron across the current face (a spatial
// neighbour: in a tetrahedralised grid the difference is one of a few per tetrahedron type), in
// the context of the tetrahedron's vertex-order symbol, which tells those types apart.
void EncoderImpl::codeCellOrder(std::vector<uint8_t>& out) {
  RangeEncoder rc(out);
  std::vector<DeltaCoder> coders(25);
  for (size_t i = 0; i < Trace.size(); ++i) {
    const TraceTet& t = Trace[i];
    int64_t ref = t.across != kNoTet ? Trace[t.across].original : i ? Trace[i - 1].original : 0;
    coders[t.perm].encode(rc, int64_t(t.original) - ref);
  }
  rc.finish();
}

Status EncoderImpl::run(std::vector<uint8_t>& out) {
  Status st = validateMesh(M);
  if (!st) return st;
  const size_t nt = M.tetCount();
  if (!progress(0.0)) return {StatusCode::InvalidArgument, "cancelled"};
  Raw.assign(nt, 0);
  for (size_t t = 0; t < nt; ++t) Raw[t] = repeatsVertex(&M.tets[4 * t]);
  Adj.build(M.tets, Raw);
  SurfAdj.build(Adj.boundary());
  if (Opt.keepOriginalOrder) Flags |= kMetaKeepOrder;
  if (SurfAdj.irregular()) Flags |= kMetaSurfaceFlags;
  if (Adj.hasFacesOverTwo()) Flags |= kMetaTetFlags;
  DecodeId.assign(M.pointCount(), kNoVertex);
  OrigOf.reserve(M.pointCount());
  Scb.reserveVertices(M.pointCount());
  Tcb.reserveVertices(M.pointCount());
  Stencils.reserve(M.pointCount());
  if (!progress(0.1)) return {StatusCode::InvalidArgument, "cancelled"};

  std::vector<Section> sections;
  auto add = [&](SectionKind k, Method m, uint32_t index) -> std::vector<uint8_t>& {
    sections.push_back({k, m, index, {}});
    return sections.back().payload;
  };
  add(SectionKind::Meta, Method::Raw, 0);
  codeSurface(add(SectionKind::Surface, Method::RangeCoded, 0));
  st = codeTets(add(SectionKind::Tets, Method::RangeCoded, 0));
  if (!st) return st;
  buildPositions();
  codeTuples(add(SectionKind::TetVertexOrder, Method::RangeCoded, 0));
  if (Flags & kMetaKeepOrder) {
    codePointOrder(add(SectionKind::PointOrder, Method::RangeCoded, 0));
    codeCellOrder(add(SectionKind::CellOrder, Method::RangeCoded, 0));
  }
  if (!progress(0.65)) return {StatusCode::InvalidArgument, "cancelled"};

  PointTrace trace{&OrigOf, &Stencils, &Positions};
  ArrayEncodeChoice choice{false, Opt.keepOriginalOrder, Opt.tryGenericCompressors};
  sections.push_back(encodePointArray(M.points, trace, choice));
  sections.back().kind = SectionKind::Geometry;
  choice.allowLinearFit = true;
  for (size_t i = 0; i < M.pointData.arrays.size(); ++i) {
    sections.push_back(encodePointArray(M.pointData.arrays[i], trace, choice));
    sections.back().kind = SectionKind::PointArray;
    sections.back().index = uint32_t(i);
    if (!progress(0.7 + 0.1 * double(i + 1) / double(M.pointData.arrays.size()))) return {StatusCode::InvalidArgument, "cancelled"};
  }
  std::vector<uint32_t> cellOrder(Trace.size());
  for (size_t t = 0; t < Trace.size(); ++t) cellOrder[t] = Trace[t].original;
  for (size_t i = 0; i < M.cellData.arrays.size(); ++i) {
    sections.push_back(encodeCellArray(M.cellData.arrays[i], cellOrder, choice));
    sections.back().kind = SectionKind::CellArray;
    sections.back().index = uint32_t(i);
  }
  if (!M.fieldData.empty()) writeFieldData(M.fieldData, add(SectionKind::FieldData, Method::Zstd, 0));
  if (!progress(0.95)) return {StatusCode::InvalidArgument, "cancelled"};

  Meta meta;
  meta.points = M.pointCount();
  meta.tets = nt;
  meta.boundaryFaces = Adj.boundary().size();
  meta.rawTets = uint64_t(std::count(Raw.begin(), Raw.end(), 1));
  meta.flags = Flags;
  meta.coordinates = describe(M.points);
  computeBounds(Positions, meta.bounds);
  for (const auto& a : M.pointData.arrays) meta.pointArrays.push_back(describe(a));
  for (const auto& a : M.cellData.arrays) meta.cellArrays.push_back(describe(a));
  meta.pointActive = M.pointData.active;
  meta.cellActive = M.cellData.active;
  meta.fieldArrays = uint32_t(M.fieldData.size());
  writeMeta(meta, sections[0].payload);

  const size_t start = out.size();
  writeContainer(sections, out);
  if (Stats) fillEncodeStats(sections, meta, out.size() - start, *Stats);
  progress(1.0);
  return Status::ok();
}

} // namespace

Status encodeSinglePiece(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out,
                         EncodeStats* stats, std::vector<uint32_t>* decodeOrder) {
  if (stats) *stats = EncodeStats{};
  EncoderImpl impl(mesh, options, stats);
  Status st = impl.run(out);
  if (st && decodeOrder) *decodeOrder = impl.takeDecodeOrder();
  return st;
}

Status encode(const Mesh& mesh, const EncoderOptions& options, std::vector<uint8_t>& out, EncodeStats* stats) {
  if (options.pieces > 1) return encodePieces(mesh, options, out, stats);
  return encodeSinglePiece(mesh, options, out, stats, nullptr);
}

} // namespace gatun
