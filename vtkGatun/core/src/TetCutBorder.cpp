#include "TetCutBorder.h"

#include <algorithm>
#include <utility>

namespace gatun {

namespace {

inline void sort3(uint32_t& a, uint32_t& b, uint32_t& c) {
  if (a > b) std::swap(a, b);
  if (b > c) std::swap(b, c);
  if (a > b) std::swap(a, b);
}

inline bool hasVertex(const OpenFace& f, uint32_t x) { return f.v[0] == x || f.v[1] == x || f.v[2] == x; }

inline uint32_t thirdVertex(const OpenFace& f, uint32_t x, uint32_t y) {
  for (uint32_t w : f.v)
    if (w != x && w != y) return w;
  return kNoVertex;
}

} // namespace

uint32_t TetCutBorder::newFace(const uint32_t v[3], uint32_t creator, uint32_t opposite, bool boundary) {
  uint32_t id;
  if (!FreeSlots.empty()) {
    id = FreeSlots.back();
    FreeSlots.pop_back();
  } else {
    id = uint32_t(Faces.size());
    Faces.emplace_back();
  }
  ScannedFace = kNoTet;
  OpenFace& f = Faces[id];
  f.v[0] = v[0];
  f.v[1] = v[1];
  f.v[2] = v[2];
  f.creator = creator;
  f.opposite = opposite;
  f.boundary = boundary;
  f.open = true;
  f.queued = true;
  for (uint32_t w : f.v) Lists.add(w, id);
  Queue.push(id);
  PeakOpen = std::max(PeakOpen, ++OpenCount);
  return id;
}

void TetCutBorder::addBoundaryFace(const uint32_t v[3], uint32_t boundaryIndex) {
  uint32_t s[3] = {v[0], v[1], v[2]};
  sort3(s[0], s[1], s[2]);
  newFace(s, boundaryIndex, kNoVertex, true);
}

void TetCutBorder::release(uint32_t id) { FreeSlots.push_back(id); }

void TetCutBorder::close(uint32_t id) {
  ScannedFace = kNoTet;
  OpenFace& f = Faces[id];
  f.open = false;
  for (uint32_t w : f.v) Lists.remove(w, id);
  --OpenCount;
  if (!f.queued) release(id);
}

bool TetCutBorder::popOpenFace(uint32_t& id, OpenFace& copy) {
  while (!Queue.empty()) {
    id = Queue.pop();
    OpenFace& f = Faces[id];
    if (f.open) {
      copy = f; // read before the flag is written: see the header
      f.queued = false;
      return true;
    }
    f.queued = false;
    release(id);
  }
  return false;
}

uint32_t TetCutBorder::findOpen(uint32_t a, uint32_t b, uint32_t c) {
  // Scan the shortest of the three vertex lists.
  uint32_t x = a;
  if (Lists.count(b) < Lists.count(x)) x = b;
  if (Lists.count(c) < Lists.count(x)) x = c;
  const auto l = Lists.at(x);
  Work += l.size();
  for (uint32_t id : l) {
    const OpenFace& f = Faces[id];
    if (f.v[0] == a && f.v[1] == b && f.v[2] == c) return id;
  }
  return kNoTet;
}

void TetCutBorder::faceCandidates(uint32_t face, std::vector<Candidate>& out) {
  const OpenFace& cur = Faces[face];
  const uint32_t edges[3][2] = {{cur.v[0], cur.v[1]}, {cur.v[1], cur.v[2]}, {cur.v[0], cur.v[2]}};
  VertexLists::Range lists[3];
  uint32_t others[3];
  size_t bound = 0;
  for (int k = 0; k < 3; ++k) {
    // Scan the shorter list, of x; every face in it has x, so only the other end is tested.
    const bool first = Lists.count(edges[k][0]) <= Lists.count(edges[k][1]);
    lists[k] = Lists.at(first ? edges[k][0] : edges[k][1]);
    others[k] = first ? edges[k][1] : edges[k][0];
    bound += lists[k].size();
  }
  Work += bound;
  // Collected in a plain array (at most one candidate per scanned face): find_if and push_back
  // on the output vector were a third of this function's instructions.
  if (Scratch.size() < bound) {
    Scratch.resize(std::max(bound, 2 * Scratch.size()));
    ScratchFaces.resize(Scratch.size());
  }
  Candidate* c = Scratch.data();
  std::array<uint32_t, 3>* found = ScratchFaces.data();
  size_t n = 0;
  for (int k = 0; k < 3; ++k) {
    const uint32_t y = others[k];
    for (uint32_t id : lists[k]) {
      if (id == face) continue;
      const OpenFace& g = Faces[id];
      if (!hasVertex(g, y)) continue;
      const uint32_t w = thirdVertex(g, edges[k][0], edges[k][1]);
      size_t i = 0;
      while (i < n && c[i].vertex != w) ++i;
      if (i == n) {
        c[n] = {w, 1};
        found[n++] = {kNoTet, kNoTet, kNoTet};
      } else {
        ++c[i].score;
      }
      found[i][k] = found[i][k] == kNoTet ? id : kSeveral;
    }
  }
  ScannedFace = face;
  ScannedCount = n;
  out.assign(c, c + n);
  sortByScore(out);
}

void TetCutBorder::knownFaces(uint32_t face, uint32_t apex, uint32_t found[3]) const {
  // faceCandidates' edges are {v0,v1}, {v1,v2}, {v0,v2}; attach's faces are opposite v0, v1, v2.
  static constexpr int kEdgeOpposite[3] = {1, 2, 0};
  for (int k = 0; k < 3; ++k) found[k] = ScannedFace == face ? kNoTet : kSeveral;
  if (ScannedFace != face) return;
  for (size_t i = 0; i < ScannedCount; ++i)
    if (Scratch[i].vertex == apex) {
      for (int k = 0; k < 3; ++k) found[k] = ScratchFaces[i][kEdgeOpposite[k]];
      return;
    }
}

void TetCutBorder::vertexCandidates(uint32_t face, const std::vector<Candidate>& faceCands,
                                    std::vector<uint32_t>& out) {
  out.clear();
  const OpenFace& cur = Faces[face];
  for (uint32_t x : cur.v) {
    const auto l = Lists.at(x);
    Work += l.size();
    for (uint32_t id : l) {
      if (id == face) continue;
      for (uint32_t w : Faces[id].v) {
        if (hasVertex(cur, w)) continue;
        if (std::any_of(faceCands.begin(), faceCands.end(), [w](const Candidate& c) { return c.vertex == w; })) continue;
        if (std::find(out.begin(), out.end(), w) == out.end()) out.push_back(w);
      }
    }
  }
}

FaceOutcome TetCutBorder::touch(uint32_t a, uint32_t b, uint32_t c, uint32_t tet, uint32_t opposite) {
  sort3(a, b, c);
  uint32_t id = findOpen(a, b, c);
  if (id != kNoTet) {
    FaceOutcome o{true, Faces[id].boundary, Faces[id].creator, id};
    close(id);
    return o;
  }
  const uint32_t v[3] = {a, b, c};
  return {false, false, kNoTet, newFace(v, tet, opposite, false)};
}

FaceOutcome TetCutBorder::touchKnown(uint32_t a, uint32_t b, uint32_t c, uint32_t tet, uint32_t opposite,
                                     uint32_t found) {
  if (found == kSeveral) return touch(a, b, c, tet, opposite);
  // Charged as findOpen would be, so the work budget trips exactly where it did.
  Work += std::min({Lists.count(a), Lists.count(b), Lists.count(c)});
  if (found != kNoTet) {
    FaceOutcome o{true, Faces[found].boundary, Faces[found].creator, found};
    close(found);
    return o;
  }
  uint32_t v[3] = {a, b, c};
  sort3(v[0], v[1], v[2]);
  return {false, false, kNoTet, newFace(v, tet, opposite, false)};
}

void TetCutBorder::attach(uint32_t face, uint32_t apex, uint32_t tet, FaceOutcome outcome[3]) {
  const uint32_t a = Faces[face].v[0], b = Faces[face].v[1], c = Faces[face].v[2];
  // Looked up before the first touch changes the border: each touch closes or opens only its
  // own face, so the other two faces' ids stay valid.
  uint32_t found[3];
  knownFaces(face, apex, found);
  outcome[0] = touchKnown(apex, b, c, tet, a, found[0]);
  outcome[1] = touchKnown(a, apex, c, tet, b, found[1]);
  outcome[2] = touchKnown(a, b, apex, tet, c, found[2]);
  close(face);
}

void TetCutBorder::closeTerminal(uint32_t face) { close(face); }

void TetCutBorder::attachSeed(const uint32_t v[4], uint32_t tet, FaceOutcome outcome[4]) {
  outcome[0] = touch(v[1], v[2], v[3], tet, v[0]);
  outcome[1] = touch(v[0], v[2], v[3], tet, v[1]);
  outcome[2] = touch(v[0], v[1], v[3], tet, v[2]);
  outcome[3] = touch(v[0], v[1], v[2], tet, v[3]);
}

uint64_t TetCutBorder::workingSetBytes() const {
  return Faces.capacity() * sizeof(OpenFace) + FreeSlots.capacity() * 4 + Lists.bytes() + Queue.bytes();
}

} // namespace gatun
