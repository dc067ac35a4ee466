// The command coder of Section 3.2, with contexts. For every current face (or edge, on the
// boundary surface) it codes where the fourth (third) vertex comes from:
//   Candidate{rank}  the paper's FACE{order}: a vertex across an edge of the current face
//   Vertex{order}    the paper's VERTEX{order}: another vertex of the partly-used faces around it
//   New              the paper's EXPLICIT: first appearance (its values go to the array sections)
//   Index{id}        the paper's INDEX: any earlier vertex
// Contexts: the number of candidates, the best candidate's score, and whether the previous
// command was the top candidate.
#pragma once
#include "RangeCoder.h"
#include "ResidualCoder.h"
#include "TetCutBorder.h"

#include <cstdint>
#include <vector>

namespace gatun {

enum class ApexKind : uint8_t { Candidate = 0, New = 1, Vertex = 2, Index = 3 };

struct Apex {
  ApexKind kind = ApexKind::New;
  uint32_t value = 0; // rank, order or vertex id
};

class ApexCoder {
public:
  void encode(RangeEncoder& rc, const std::vector<Candidate>& cands, Apex a, uint32_t vertexCount);
  /// Decodes a command; the caller validates value against the candidate list / vertex count.
  Apex decode(RangeDecoder& rc, const std::vector<Candidate>& cands, uint32_t vertexCount);

  /// Whether a queued face has an element behind it (coded only for non-manifold input).
  void encodeHas(RangeEncoder& rc, bool has) { rc.encode(Has, has); }
  bool decodeHas(RangeDecoder& rc) { return rc.decode(Has) != 0; }
  /// A seed's vertex: new, or an index.
  void encodeSeedVertex(RangeEncoder& rc, bool isNew, uint32_t id, uint32_t vertexCount);
  /// Returns kNoVertex for a new vertex.
  uint32_t decodeSeedVertex(RangeDecoder& rc, uint32_t vertexCount);

  static void encodeIndex(RangeEncoder& rc, uint32_t id, uint32_t count);
  static uint32_t decodeIndex(RangeDecoder& rc, uint32_t count);

private:
  /// Inline: it runs once per command, and the call cost as much as the work.
  static int context(const std::vector<Candidate>& c) {
    const int n = int(c.size() < 3 ? c.size() : 3);
    const int top = c.empty() ? 0 : int(c[0].score < 3 ? c[0].score : 3);
    return n * 4 + top;
  }
  BitModel First[16][2];
  BitTree<2> Kind[16];
  BitModel Rank[4][8];
  UIntModel RankEscape, VertexOrder;
  BitModel Has, SeedNew;
  int PrevFirst = 0;
};

} // namespace gatun
