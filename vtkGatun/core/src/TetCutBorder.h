// The tetrahedron peeling state of Section 3 (the partly-used face list T, the surface queues),
// shared by the encoder and the decoder so that both enumerate candidates identically.
// Vertices are decode ids (order of first appearance). Faces keep their vertices sorted.
#pragma once
#include "SmallList.h"

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gatun {

constexpr uint32_t kNoVertex = 0xFFFFFFFFu;
constexpr uint32_t kNoTet = 0xFFFFFFFFu;

struct OpenFace {
  uint32_t v[3];       // sorted decode ids
  uint32_t creator;    // tetrahedron that created it, or the boundary face index
  uint32_t opposite;   // creator's vertex not on this face (kNoVertex for boundary faces)
  bool boundary;
  bool open;           // still partly used
  bool queued;         // still waiting in the queue (the slot is freed only when both are false)
};

/// An apex candidate: a vertex sharing an open face with an edge of the current face.
struct Candidate {
  uint32_t vertex;
  uint32_t score; // how many edges of the current face it is adjacent to (1..3+)
};

/// Stable insertion sort by descending score: lists are short (a handful of candidates).
inline void sortByScore(Candidate* c, size_t n) {
  for (size_t i = 1; i < n; ++i) {
    Candidate x = c[i];
    size_t j = i;
    while (j > 0 && c[j - 1].score < x.score) {
      c[j] = c[j - 1];
      --j;
    }
    c[j] = x;
  }
}
inline void sortByScore(std::vector<Candidate>& c) { sortByScore(c.data(), c.size()); }

/// Result of closing or opening the faces of a newly attached tetrahedron.
struct FaceOutcome {
  bool wasOpen;     // matched an open face (closed it now)
  bool boundary;    // ... which was a boundary face
  uint32_t creator; // its creator tetrahedron or boundary index (when wasOpen)
  uint32_t slot;    // the face's slot: the one it was closed from, or the new open face's
};

class TetCutBorder {
public:
  void reserveVertices(size_t n) { Lists.reserve(n); }
  void addVertex() { Lists.addVertex(); }

  /// Boundary faces open the surface (processed in the order given).
  void addBoundaryFace(const uint32_t v[3], uint32_t boundaryIndex);

  /// Next queued face still open; false when the queue is exhausted. Closed faces met on the way
  /// are freed.
  /// `copy` gets the face as it is before the pop (still marked queued). The caller reads
  /// the whole face right away: read back across the pop's one-byte write to it, the load
  /// could not be served from that store and waited for it to reach the cache (the one
  /// instruction most of the decoder's time was sampled at beside another busy thread of the
  /// process; alone, a decode is 1-2% faster without it).
  bool popOpenFace(uint32_t& face, OpenFace& copy);

  /// Apex candidates of `face`, best first: vertices across its edges, ordered by how many
  /// edges they are adjacent to (a vertex closing two or three faces at once is by far the most
  /// likely fourth vertex), then by discovery order.
  void faceCandidates(uint32_t face, std::vector<Candidate>& out);
  /// The paper's VERTEX list: vertices of open faces at the face's vertices that are neither on
  /// the face nor FACE candidates, in discovery order.
  void vertexCandidates(uint32_t face, const std::vector<Candidate>& faceCands, std::vector<uint32_t>& out);

  /// Attach tetrahedron `tet` = current face + apex; closes the current face. outcome[k] is for
  /// the face opposite the face's vertex k (k = 0..2), i.e. faces {apex, two face vertices}.
  /// Right after faceCandidates(face) it needs no search: the scan found every open face across
  /// the current face's edges.
  void attach(uint32_t face, uint32_t apex, uint32_t tet, FaceOutcome outcome[3]);
  /// A face with no tetrahedron behind it (only in non-manifold input): close it.
  void closeTerminal(uint32_t face);
  /// A seed tetrahedron (no current face): outcome[k] for the face opposite v[k].
  void attachSeed(const uint32_t v[4], uint32_t tet, FaceOutcome outcome[4]);

  size_t openFaces() const { return OpenCount; }
  size_t peakOpenFaces() const { return PeakOpen; }
  uint64_t workingSetBytes() const;
  /// Steps spent scanning lists: bounded by the caller to keep hostile input from going quadratic.
  uint64_t work() const { return Work; }

private:
  uint32_t findOpen(uint32_t a, uint32_t b, uint32_t c);
  uint32_t newFace(const uint32_t v[3], uint32_t creator, uint32_t opposite, bool boundary);
  void close(uint32_t id);
  void release(uint32_t id);
  FaceOutcome touch(uint32_t a, uint32_t b, uint32_t c, uint32_t tet, uint32_t opposite);
  FaceOutcome touchKnown(uint32_t a, uint32_t b, uint32_t c, uint32_t tet, uint32_t opposite, uint32_t found);
  void knownFaces(uint32_t face, uint32_t apex, uint32_t found[3]) const;

  std::vector<OpenFace> Faces;
  std::vector<Candidate> Scratch; // faceCandidates' working array, in discovery order
  /// Per Scratch entry and edge of the scanned face: the open face {edge, candidate}, kNoTet
  /// (none) or kSeveral (only corrupt input has duplicate faces: then findOpen decides).
  std::vector<std::array<uint32_t, 3>> ScratchFaces;
  static constexpr uint32_t kSeveral = 0xFFFFFFFEu;
  uint32_t ScannedFace = kNoTet; // the face ScratchFaces describe, until the border changes
  size_t ScannedCount = 0;
  std::vector<uint32_t> FreeSlots;
  VertexLists Lists;
  IdQueue Queue;
  size_t OpenCount = 0, PeakOpen = 0;
  uint64_t Work = 0;
};

} // namespace gatun
