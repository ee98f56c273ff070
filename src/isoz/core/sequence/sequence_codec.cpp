// SequenceEncoder and SequenceDecoder: the frames' streams, each coded with
// the previous frame as its reference (inter) or alone (key); which, the
// candidates of frame_candidates.h decide.
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "isoz/sequence.h"

#include "isoz/core/codec/geometry_traversal.h"
#include "isoz/core/codec/surface_vertices.h"
#include "isoz/core/octree/cell_key.h"
#include "isoz/core/reference/motion_field.h"
#include "isoz/core/reference/reference_planes.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/reference/vertex_reference.h"
#include "isoz/core/sequence/frame_candidates.h"

namespace isoz {

void SequenceOptions::validate() const { validate(Names{}); }

void SequenceOptions::validate(const Names& names) const {
  if (keyInterval < 1)
    throw std::invalid_argument(std::string(names.keyInterval) + " must be at least 1 (got " +
                                std::to_string(keyInterval) + ")");
  // Blocks of 2^N voxels a side: no domain is wider than 2^kMaxLevels.
  if (motionBlockLog2 < -1 || motionBlockLog2 > kMaxLevels)
    throw std::invalid_argument(std::string(names.motionBlock) + " must be -1 (about 16 voxels) or 0.." +
                                std::to_string(kMaxLevels) + " (got " + std::to_string(motionBlockLog2) + ")");
}

SequenceEncoder::SequenceEncoder(std::uint32_t frameCount, const EncodeOptions& options,
                                 const SequenceOptions& sequence)
    : writer_(frameCount, std::uint32_t(sequence.keyInterval < 1 ? 1 : sequence.keyInterval)),
      options_(options),
      sequence_(sequence) {
  if (frameCount == 0) throw std::invalid_argument("a sequence needs at least one frame");
  sequence.validate();
  options.validate();
  options_.inter = {};
}

SequenceFrameStats SequenceEncoder::add(SignOctree octree, const StreamHeader& header,
                                        const std::vector<Vec3>* vertexPositions, std::vector<Vec3>* decodedPositions) {
  const std::uint32_t k = writer_.framesWritten();
  const bool key = k % std::uint32_t(sequence_.keyInterval) == 0 || !(header.transform == previousTransform_);
  // What an inter frame is coded against: the previous frame's signs (moved
  // by the block motion) and, when both frames have geometry, its vertices.
  MotionField motion;
  std::vector<std::uint8_t> motionBytes;
  std::optional<SignReference> reference;
  if (!key) reference.emplace(previous_);
  if (!key && sequence_.motion) {
    const int blockLog2 = sequence_.motionBlockLog2 >= 0 ? std::min(sequence_.motionBlockLog2, octree.depth())
                                                         : motionBlockLog2(octree.depth());
    motion = estimateMotion(octree, *reference, blockLog2, options_.threads);
    motionBytes = encodeMotion(motion);
    reference->setMotion(&motion);
  }
  const bool geometry = vertexPositions != nullptr;
  const bool referToVertices = !key && geometry && sequence_.geometryReference && previousHasGeometry_;
  VertexReference vertices;
  // The smooth motion field's makings (format 3.2): the previous decoded
  // surface's planes, and the pairs the inter trial's referenced vertices give.
  ReferencePlanes planes;
  SmoothMotionPairs pairs;
  SmoothMotionFrame smooth;
  const bool smoothMotion =
      referToVertices && sequence_.referenceTangents && sequence_.smoothMotion && sequence_.motion;
  if (referToVertices) {
    const std::vector<SurfaceVertex> previousVertices = surfaceVertices(previous_);
    vertices = VertexReference(previous_, previousVertices, previousPositions_);
    if (smoothMotion) {
      planes = ReferencePlanes(previousPositions_, earlierFaceNeighbours(previous_, previousVertices));
      pairs.planes = &planes;
      smooth = {&motion, &planes, previousField_ ? &*previousField_ : nullptr, octree.domain(), &pairs};
    }
  }

  FrameTrials::Frame frame{octree, header, options_, vertexPositions};
  frame.wantDecoded = decodedPositions || (geometry && sequence_.geometryReference);
  frame.signs = key ? nullptr : &*reference;
  frame.vertices = referToVertices ? &vertices : nullptr;
  frame.referenceTangents = referToVertices && sequence_.referenceTangents;
  frame.tangentFlags = frame.referenceTangents && sequence_.tangentFlags;
  frame.motionBytes = motionBytes.size();
  frame.smooth = smoothMotion ? &smooth : nullptr;
  frame.refinedReferences = smoothMotion && sequence_.refinedReferences;
  frame.clampedTangents = frame.referenceTangents && sequence_.clampedTangents;
  // Each candidate's decoded vertices are weighed against the input surface
  // (frame_cost.h): bytes plus lambda x distortion, and a bound.
  std::vector<Vec3> normals;
  PolygonMesh faces;  // and the faces that candidates' decoded meshes share (zero_area_faces.h)
  if (geometry) normals = inputNormals(octree, *vertexPositions, &faces);
  frame.normals = geometry ? &normals : nullptr;
  frame.faces = geometry ? &faces : nullptr;
  frame.cost = FrameCost::forError(options_.normalError);
  if (frame.tangentFlags) frame.cost.slide = FrameCost::slideFor(options_.normalError, options_.tangentError);
  FrameTrials trials(frame);
  const std::vector<Candidate> candidates = frameCandidates(frame, sequence_.keepCheaper);
  if (sequence_.codeAhead) trials.codeAhead(candidates);  // what the candidates code anyway, two at once
  std::vector<CandidateReport> report;
  FrameCoding coded = chooseCoding(candidates, trials, &report);
  if (coded.key) motionBytes.clear();
  if (coded.field) motionBytes = joinFrameMotion(motionBytes, coded.fieldBytes);

  SequenceFrameStats out;
  out.key = coded.key;
  out.coding = coded.name;
  out.geometryReference = coded.geometryReference;
  out.motionBytes = motionBytes.size();
  out.stream = coded.stats;
  out.trialsAhead = trials.codedAhead(), out.trialsAsked = trials.asked();
  for (const CandidateReport& r : report) {
    SequenceCandidateStats c;
    c.name = r.name;
    c.bytes = r.bytes;
    if (r.distortion) {
      c.distortion = r.distortion->squared, c.largestOffset = r.distortion->largest;
      c.beyondBound = r.distortion->beyond, c.zeroAreaFaces = r.distortion->zeroAreaFaces;
      // The slide is measured with a slide rule only.
      if (std::isfinite(frame.cost.slide))
        c.largestSlide = r.distortion->largestSlide, c.beyondSlide = r.distortion->slid;
    }
    c.cost = r.cost;
    c.refused = r.refused;
    out.candidates.push_back(c);
  }
  writer_.add(out.key ? FrameKind::Key : FrameKind::Inter, motionBytes, coded.stream);
  if (decodedPositions) *decodedPositions = coded.decoded;
  previousPositions_ = std::move(coded.decoded);
  previousHasGeometry_ = geometry && sequence_.geometryReference;
  previousField_ = std::move(coded.field);
  previous_ = std::move(octree);
  previousTransform_ = header.transform;
  return out;
}

SequenceDecoder::SequenceDecoder(const std::uint8_t* data, std::size_t size, const DecodeOptions& options)
    : data_(data), options_(options), parsed_(parseSequence(data, size, options.allowPrefix)) {
  if (options.region) throw std::invalid_argument("a sequence decodes whole frames (no region)");
  if (options.maxBytes < size) throw std::invalid_argument("a sequence decodes whole frames (no byte budget)");
  options_.inter = {};
}

std::size_t SequenceDecoder::keyFrameOf(std::size_t k) const {
  if (k >= parsed_.frames.size()) throw std::out_of_range("frame " + std::to_string(k) + " is not in the sequence");
  while (parsed_.frames[k].kind != FrameKind::Key) --k;  // frame 0 is a key frame (parseSequence)
  return k;
}

const DecodedSurface& SequenceDecoder::frame(std::size_t k) {
  const std::size_t key = keyFrameOf(k);
  if (current_ && *current_ == k) return surface_;
  std::size_t first = key;
  if (current_ && *current_ >= key && *current_ < k) first = *current_ + 1;  // on from the last decoded frame
  for (std::size_t f = first; f <= k; ++f) {
    const SequenceFrameView& v = parsed_.frames[f];
    const std::string what = "frame " + std::to_string(f);
    DecodeOptions o = options_;
    o.allowPrefix = options_.allowPrefix && !v.complete();
    if (!v.complete() && !o.allowPrefix) throw FormatError("sequence cut short: " + what + " is incomplete");
    const bool inter = v.kind == FrameKind::Inter;
    MotionField motion;
    std::optional<SignReference> reference;
    VertexReference vertices;
    std::optional<SmoothMotion> field;  // this frame's, format 3.2
    ReferencePlanes planes;
    SmoothMotionPrediction smooth;
    DecodedSurface next;
    try {
      if (inter) {
        // The motion's blocks cover this frame's domain, which its header gives.
        const StreamHeader header = parseStreamHeader(data_ + v.offset, v.available);
        const FormatFeatures& features = header.features;
        FrameMotionParts parts{data_ + v.motionOffset, v.motionLength, nullptr, 0};
        if (features.smoothMotion) parts = splitFrameMotion(data_ + v.motionOffset, v.motionLength);
        if (parts.blockLength > 0) motion = decodeMotion(parts.blocks, parts.blockLength, header.domain);
        reference.emplace(surface_.decoded.octree, &motion);
        o.inter.signs = &*reference;
        if (features.geometryReference) {
          const Decoded& p = surface_.decoded;
          if (p.vertexPositions.size() != p.vertices.size() || !p.complete)
            throw FormatError("an inter frame's geometry refers to vertices the frame before it lacks");
          vertices = VertexReference(p.octree, p.vertices, p.vertexPositions);
          o.inter.vertices = &vertices;
          if (features.smoothMotion) {
            // The field (against the previous frame's, where it says so),
            // and the previous decoded surface's planes it moves.
            field = decodeSmoothMotion(parts.field, parts.fieldLength, header.domain, motion,
                                       f > key && field_ ? &*field_ : nullptr);
            planes = ReferencePlanes(p.vertexPositions, earlierFaceNeighbours(p.octree, p.vertices));
            smooth = SmoothMotionPrediction{&*field, &planes};
            o.inter.smooth = &smooth;
          }
        }
      }
      next = decodeSurface(data_ + v.offset, v.available, o);
    } catch (const FormatError& e) {
      current_.reset();
      surface_ = DecodedSurface();
      field_.reset();
      throw FormatError(what + ": " + e.what());
    }
    // The container and the stream must agree on what the frame is, and an
    // inter frame shares its reference's index space.
    const char* problem = nullptr;
    if (next.decoded.header.features.interFrame != inter)
      problem = inter ? "an inter frame holds a key frame's stream" : "a key frame holds an inter frame's stream";
    else if (inter && !(next.decoded.header.transform == surface_.decoded.header.transform))
      problem = "an inter frame's transform differs from the frame before it";
    if (problem) {
      current_.reset();
      surface_ = DecodedSurface();
      field_.reset();
      throw FormatError("corrupted sequence: " + what + ": " + problem);
    }
    surface_ = std::move(next);
    field_ = std::move(field);
    current_ = f;
  }
  return surface_;
}

}  // namespace isoz
