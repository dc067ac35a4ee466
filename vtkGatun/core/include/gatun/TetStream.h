// Gatun core: streaming decode. Hands out tetrahedra one at a time in decode order (boundary
// first, then peeling inwards), each with its vertices and face adjacency, without building a mesh.
// This is what the streaming ray caster consumes; Decoder.h's decode() is built on it too.
#pragma once
#include "gatun/Decoder.h"
#include "gatun/Status.h"

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace gatun {

/// What is on the far side of a tetrahedron's face, as known when the tetrahedron is emitted.
enum class FaceKind : uint8_t {
  Boundary = 0, // a boundary face: `id` is its index in TetStream::boundaryFaces()
  Earlier = 1,  // shared with an earlier tetrahedron: `id` is that tetrahedron's stream index
  Later = 2,    // shared with a tetrahedron not yet emitted (it will name this one as Earlier)
  None = 3      // a face of a fallback ("raw") tetrahedron: adjacency is not tracked
};

/// `slot` names an interior face while it is open in the decoder's cut border: its Later side
/// and its Earlier side carry the same slot, so a consumer pairs the two sides with an array
/// indexed by slot instead of a hash of vertex ids. Slots are small (below the peak number of
/// open faces) and reused once a face is closed, possibly by a Later face of the very tetrahedron
/// that closes it: handle a tetrahedron's Earlier faces before its Later ones.
struct FaceLink {
  FaceKind kind = FaceKind::None;
  uint64_t id = 0;
  uint32_t slot = 0xFFFFFFFFu; // Earlier / Later faces only
};

/// One decoded tetrahedron. Face k is the face opposite v[k]. The vertex order has the original
/// orientation (sign of the volume) of the tetrahedron as written.
struct StreamTet {
  uint64_t index = 0;   // position in decode order, 0-based
  uint32_t v[4] = {0, 0, 0, 0};
  FaceLink face[4];
};

/// The sections a stream decompresses whole when it opens (arrays stored with zstd or lzma, a
/// few bytes per point), kept for the streams of the same file opened after it: a renderer's
/// next frame, the next slab of a frame. Those open without decompressing them again, which was
/// most of what opening cost (40 ms of a 0.9 s frame on a 1.08M-tetrahedron file). A section is
/// known by where its bytes are, their length, the section table's CRC of them, its method and
/// the type and components the metadata gives it, so a cache must only outlive the file bytes
/// it was used with if it is cleared first.
/// Streams share what it holds, read-only; several streams may use it at once.
class SectionCache {
public:
  /// Keeps sections while they total at most `maxBytes` (the ones beyond are decompressed for
  /// their stream and not kept).
  explicit SectionCache(uint64_t maxBytes = uint64_t(256) << 20);
  ~SectionCache();
  SectionCache(const SectionCache&) = delete;
  SectionCache& operator=(const SectionCache&) = delete;
  /// Decompressed bytes held.
  uint64_t bytes() const;
  void clear();

  class Impl; // (the decoding side's: SectionCacheImpl.h)
  Impl& impl() const { return *P; }

private:
  std::unique_ptr<Impl> P;
};

struct StreamOptions {
  /// Point / cell arrays to decode alongside the tetrahedra, by name (empty: none).
  std::vector<std::string> pointArrays, cellArrays;
  /// Give each tetrahedron's vertices in their original order (or, for files without it, in
  /// an order of positive volume). false: in any order (the faces' links follow the vertices
  /// either way), and that section of the file is not decoded at all: for consumers that need
  /// only the shape, such as the ray caster.
  bool vertexOrder = true;
  /// Where to find (and keep) the sections decompressed whole at open; null: decompress them.
  SectionCache* sections = nullptr;
};

/// A streaming decoder. The byte buffer given to open() must outlive the stream.
/// Vertices are numbered in order of first appearance (the paper's implicit vertex table);
/// all vertices of a tetrahedron are available when it is emitted.
class TetStream {
public:
  TetStream();
  ~TetStream();
  TetStream(const TetStream&) = delete;
  TetStream& operator=(const TetStream&) = delete;

  /// Validate the file and decode the boundary surface (its vertices become available).
  Status open(const uint8_t* data, size_t size, const StreamOptions& options = {});
  const FileInfo& info() const;

  /// Boundary triangles, 3 vertex ids each, in the order the decoder will attach tetrahedra.
  const std::vector<uint32_t>& boundaryFaces() const;

  /// Next tetrahedron; false at the end of the stream or on error (then status() says which).
  bool next(StreamTet& tet);
  const Status& status() const;
  bool finished() const;

  /// Vertices decoded so far; position(v) gives x,y,z (converted exactly to double).
  uint32_t vertexCount() const;
  void position(uint32_t v, double xyz[3]) const;
  /// Value of selected point array `which` (index into StreamOptions::pointArrays), component c.
  double pointValue(size_t which, uint32_t v, uint32_t c = 0) const;
  uint32_t pointComponents(size_t which) const;
  uint32_t cellComponents(size_t which) const;
  /// Value of selected cell array `which` for the tetrahedron last returned by next().
  double cellValue(size_t which, uint32_t c = 0) const;

  /// Bytes held by the decoder now and at its peak (vertex table, cut border, queues, buffers).
  uint64_t workingSetBytes() const;
  uint64_t peakWorkingSetBytes() const;
  uint64_t peakCutBorderFaces() const;

  class Impl;
private:
  std::unique_ptr<Impl> P;
};

} // namespace gatun
