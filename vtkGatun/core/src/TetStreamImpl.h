// The streaming decoder's state (private: Decoder.cpp builds whole meshes from it).
#pragma once
#include "ApexCoder.h"
#include "ArrayCodec.h"
#include "Container.h"
#include "MetaSection.h"
#include "OrderCodec.h"
#include "SurfaceCutBorder.h"
#include "TetCutBorder.h"
#include "gatun/TetStream.h"

#include <memory>
#include <string>
#include <vector>

namespace gatun {

struct StreamConfig {
  std::vector<std::string> pointNames, cellNames; // arrays to decode by name ...
  bool allArrays = false;                         // ... or all of them
  std::vector<int> pointArrays, cellArrays;       // resolved meta indices
  bool retainCellValues = false; // keep every tetrahedron's cell values (full decode)
  bool retainTets = false;       // full decode: keep tuples and original cell ids
  bool vertexOrder = true;       // decode each tetrahedron's vertex order (StreamOptions)
  bool verifyChecksums = true;
  SectionCache* sections = nullptr; // StreamOptions::sections
};

/// Container + metadata + the FileInfo summary (readInfo() and TetStream::open()).
Status readHeader(const uint8_t* data, size_t size, bool verifyChecksums, Meta& meta,
                  std::vector<SectionView>& sections, FileInfo& info);

class TetStream::Impl {
public:
  Status open(const uint8_t* data, size_t size, const StreamConfig& cfg);
  bool next(StreamTet& tet);

  // --- state visible to Decoder.cpp -------------------------------------------------------
  FileInfo Info;
  Meta M;
  Status St;
  bool Done = false;
  std::vector<uint32_t> Boundary;       // 3 decode ids per boundary triangle
  std::vector<uint32_t> OrigOf;         // decode id -> original point id (order kept)
  std::vector<uint32_t> TetOrig;        // stream index -> original cell id (retainTets)
  std::vector<uint32_t> TetTuples;      // 4 decode ids per tetrahedron (retainTets)
  PointArrayDecoder Geometry;
  std::vector<PointArrayDecoder> PointArrays;
  std::vector<CellArrayDecoder> CellArrays;
  std::vector<int> PointArrayIds, CellArrayIds;
  const uint8_t* FieldData = nullptr;
  size_t FieldDataSize = 0;
  uint64_t Emitted = 0, PeakBytes = 0, PeakFaces = 0;

  uint32_t vertexCount() const { return VertexCount; }
  void position(uint32_t v, double out[3]) const;
  uint64_t storageIndex(const PointArrayDecoder& a, uint32_t v) const { return a.inOriginalOrder() ? OrigOf[v] : v; }
  uint64_t workingSetBytes() const;

private:
  Status fail(StatusCode c, const std::string& m);
  bool corrupt(const char* message);
  Status resolveArrays(StreamConfig& cfg) const;
  Status locateSections(const std::vector<SectionView>& sections, const StreamConfig& cfg);
  bool newVertex(const Stencil& s, uint32_t& id);
  bool decodeSurface();
  bool peelStep(StreamTet& tet, bool& emitted);
  bool seedStep(StreamTet& tet);
  bool tailAndRaw(StreamTet& tet);
  /// Common tail of every emitted tetrahedron; `across` is the stream index of the one across
  /// the current face (kNoTet for boundary faces, seeds and raw tetrahedra).
  bool finishTet(StreamTet& tet, const uint32_t canonical[4], const FaceLink links[4], uint32_t across);
  bool checkCoders();
  Stencil previousStencil() const;

  RangeDecoder SurfRc, TetRc, TupleRc, PointOrderRc, CellOrderRc;
  ApexCoder SurfCoder, TetCoder;
  TetPermutationCoder Perms;
  BitModel Parity[3];
  DeltaCoder PointOrder;
  DeltaCoder CellOrders[25]; // per vertex-order symbol (24: none)
  SurfaceCutBorder Scb;
  TetCutBorder Tcb;
  std::vector<Candidate> Cands;
  std::vector<uint32_t> VCands;
  std::vector<uint8_t> PointSeen, CellSeen; // original ids already produced (order kept)
  uint32_t VertexCount = 0;
  uint64_t PeelTotal = 0, RawDone = 0;
  bool TailDone = false, RetainTets = false, VertexOrder = true;
  uint64_t WorkBudget = 0;
};

} // namespace gatun
