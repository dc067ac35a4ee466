// The boundary-surface traversal state: a breadth-first triangle-mesh traversal (the paper's [9]),
// one dimension down from TetCutBorder: open edges instead of open faces, triangles instead of
// tetrahedra. Shared by encoder and decoder. Vertices are decode ids.
#pragma once
#include "SmallList.h"
#include "TetCutBorder.h"

#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

struct OpenEdge {
  uint32_t v[2];     // sorted
  uint32_t opposite; // third vertex of the triangle that opened it (parallelogram prediction)
  bool open;
  bool queued;
};

class SurfaceCutBorder {
public:
  void reserveVertices(size_t n) { Lists.reserve(n); }
  void addVertex() { Lists.addVertex(); }
  bool popOpenEdge(uint32_t& edge);
  const OpenEdge& edge(uint32_t id) const { return Edges[id]; }

  /// Vertices joined by an open edge to an end of `edge`; those joined to both ends first.
  void candidates(uint32_t edge, std::vector<Candidate>& out);
  /// Triangle = edge + apex; closes the edge and toggles the two new edges.
  void attach(uint32_t edge, uint32_t apex);
  void closeTerminal(uint32_t edge) { close(edge); }
  /// A seed triangle starting a new surface component.
  void attachSeed(const uint32_t v[3]);

  size_t peakOpenEdges() const { return PeakOpen; }
  uint64_t work() const { return Work; }
  uint64_t workingSetBytes() const;

private:
  void touch(uint32_t a, uint32_t b, uint32_t opposite);
  void close(uint32_t id);

  std::vector<OpenEdge> Edges;
  std::vector<uint32_t> FreeSlots;
  VertexLists Lists;
  IdQueue Queue;
  size_t OpenCount = 0, PeakOpen = 0;
  uint64_t Work = 0;
};

} // namespace gatun
