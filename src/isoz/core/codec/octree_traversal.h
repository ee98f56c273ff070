// The octree traversal, written once for both directions.
//
// OctreeTraversal<RangeEncoder> and OctreeTraversal<RangeDecoder> run the same
// code: every bit goes through coder.code(model, truth), where the encoder
// evaluates `truth` (a lambda reading the complete octree) and the decoder
// ignores it and returns the decoded bit. Both build the same reconstruction
// `out`, so the encoder can check, cheaply, that what it sent decodes to
// exactly the input octree.
//
// Per level l < L, two passes (each its own range-coded stream):
//   leaf pass: for each level-l cell in breadth-first order whose corners
//              agree, one leaf bit (context: previous leaf bit ...);
//   sign pass: for each refined level-l cell, for each child in order, for
//              each corner of the child in order, the sign of every point not
//              yet known (context: the child's other corners and the parent's
//              corners), then the 8 children are appended to level l+1.
// A point is known when it is a corner of the cell, was sent earlier in this
// level by a neighbour, or (scheme Isoz) lies in a leaf cell, whose points all
// share the leaf's sign.
//
// Bricks (format 2): a traversal can walk one brick, the subtree of a refined
// cell at the brick level B, in the brick's own coordinates (local level 0 is
// the brick cell). It then sees only its own cells and the levels <= B of the
// whole octree (`top`), which every brick's decoder has: a point on the
// brick's boundary is known from a leaf of the top, never from another brick,
// so bricks decode independently of each other.
//
// Inter frames (sequences): with a reference (the previous frame,
// reference/sign_reference.h), every context also holds what the reference
// says: its sign at the point coded and whether it agrees with the corners
// known around it (signs), or whether it differs from the cell's sign inside
// the cell (leaf bits). The reference is in index space, so a
// brick asks it for its own points without seeing any other brick.
#pragma once

#include <algorithm>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "isoz/core/codec/octree_contexts.h"
#include "isoz/core/entropy/bit_model.h"
#include "isoz/core/entropy/logistic_mixer.h"
#include "isoz/core/format/byte_io.h"
#include "isoz/core/octree/sign_octree.h"
#include "isoz/core/reference/sign_reference.h"
#include "isoz/core/util/sparse_bit_grid.h"

namespace isoz {

struct OctreeModels {
  // `inter`: the contexts also see a reference frame (reference sign models
  // and their mixer, 2 x the leaf models).
  explicit OctreeModels(ContextScheme s, bool inter = false)
      : sign(signContextCount(s)),
        leaf(inter ? leafContextCount(s) * 2 : leafContextCount(s)),
        referenceSign(inter ? kReferenceSignContexts : 0),
        mixer(inter ? kReferenceSignMixerSets : 0) {}
  // What each brick starts from: the top's models, shared until written
  // (bit_model.h). freeze() once the top is coded, then fork() per brick.
  void freeze() { sign.freeze(), leaf.freeze(), referenceSign.freeze(); }
  OctreeModels fork() const { return OctreeModels(sign.fork(), leaf.fork(), referenceSign.fork(), mixer); }

  BitModelTable sign;
  BitModelTable leaf;
  BitModelTable referenceSign;
  LogisticMixer<2> mixer;  // of sign and referenceSign (inter frames)

 private:
  OctreeModels(BitModelTable s, BitModelTable l, BitModelTable r, const LogisticMixer<2>& m)
      : sign(std::move(s)), leaf(std::move(l)), referenceSign(std::move(r)), mixer(m) {}
};

template <class Coder>
class OctreeTraversal {
 public:
  // `truth`: the complete octree when encoding, nullptr when decoding.
  OctreeTraversal(SignOctree& out, const SignOctree* truth, ContextScheme scheme, OctreeModels& models)
      : out_(&out), view_(out), truth_(truth), scheme_(scheme), models_(models), leaves_(gridLevels()) {}
  // Encoding without a reconstruction: the traversal walks the input octree
  // itself, which holds at every step exactly what a reconstruction would
  // (levels up to l are final when level l is coded). Faster, unchecked.
  OctreeTraversal(const SignOctree& truth, ContextScheme scheme, OctreeModels& models)
      : out_(nullptr), view_(truth), truth_(&truth), scheme_(scheme), models_(models), leaves_(gridLevels()) {}

  // Walk one brick: `top` holds levels 0..brickLevel of the whole octree,
  // `brickKey` is the brick's cell at brickLevel. The octree this traversal
  // walks has the brick's local coordinates.
  void setBrick(const SignOctree* top, int brickLevel, Key brickKey) {
    top_ = top;
    brickLevel_ = brickLevel;
    brickKey_ = brickKey;
  }

  // Inter frame: contexts also see `reference`; `whole` is the domain of the
  // whole octree being coded (a brick's traversal maps its points through it).
  void setReference(const SignReference* reference, const Domain& whole) {
    ref_ = reference;
    whole_ = whole;
  }

  // Refined cells of level l (after its leaf pass): what its sign pass will
  // make children for.
  std::size_t refinedCells(int l) const {
    std::size_t n = 0;
    for (const OctreeCell& c : view_.level(l).cells()) n += c.state == CellState::Refined;
    return n;
  }

  // Both return false when a decoder ran out of reliable bits in a truncated
  // stream; cells not decided are left Pending.
  bool leafPass(int l, Coder& coder) {
    const OctreeLevel& level = view_.level(l);
    int previous = 0;
    // Level l holds the 8 children of each refined level-(l-1) cell in turn:
    // cell i's parent is the (i / 8)-th refined cell above.
    const OctreeLevel* above = l > 0 ? &view_.level(l - 1) : nullptr;
    std::size_t parentAt = 0;
    bool parentHomogeneous = false;
    for (std::size_t i = 0; i < level.size(); ++i) {
      const OctreeCell& cell = level[i];
      if (above && i % 8 == 0) {
        while (parentAt < above->size() && (*above)[parentAt].state != CellState::Refined) ++parentAt;
        if (parentAt == above->size() || (*above)[parentAt].key != parentKey(cell.key))
          throw std::logic_error("octree level " + std::to_string(l) + " is not the children of level " +
                                 std::to_string(l - 1) + " in order");
        parentHomogeneous = (*above)[parentAt++].homogeneous();
      }
      if (!cell.homogeneous()) {
        setState(l, i, CellState::Refined);
        continue;
      }
      // A homogeneous cell of a homogeneous parent holds surface only when a
      // small component hides inside: that is rarer, so it is a context bit.
      std::size_t ctx = leafContext(scheme_, previous, cell.corners, l, view_.depth(), parentHomogeneous);
      if (ref_) ctx = ctx * 2 + referenceDiffersInside(l, cell);
      BitModel& model = models_.leaf[ctx];
      const int bit = coder.code(model, [&] { return truth_->level(l)[i].state == CellState::Leaf; });
      if (coder.unreliable()) {
        for (std::size_t j = i; j < level.size(); ++j) setState(l, j, CellState::Pending);
        return false;
      }
      setState(l, i, bit ? CellState::Leaf : CellState::Refined);
      if (bit) markLeaf(l, cell);
      previous = bit;
    }
    return true;
  }

  bool signPass(int l, Coder& coder) {
    const OctreeLevel& level = view_.level(l);
    const bool childrenAreLeaves = (l + 1 == view_.depth());
    const std::size_t refined = refinedCells(l);
    if (out_) out_->level(l + 1).reserve(out_->level(l + 1).size() + refined * 8);
    sent_ = SparseBitPlanes<2>(l + 2);  // level-(l+1) points run to 2^(l+1)
    // The leaves of level l are decided now: a new pass number invalidates
    // the memo's older answers without clearing it.
    if (neighbourMemo_.empty()) neighbourMemo_.resize(kNeighbourMemoSize);
    ++pass_;
    std::size_t childCursor = 0;  // children of this level coded so far
    const SignVisitOrder& order = SignVisitOrder::get();
    for (std::size_t i = 0; i < level.size(); ++i) {
      const OctreeCell& cell = level[i];
      if (cell.state != CellState::Refined) continue;
      const std::size_t base = childCursor;
      childCursor += 8;
      const OctreeCell* truthChildren = nullptr;
      if (truth_) truthChildren = &truth_->level(l + 1)[base];

      ChildGrid g;
      std::uint32_t knownPoints = 0;   // g.known as a mask
      std::uint32_t insidePoints = 0;  // inter frames: g.sign as a mask, at the known points
      const std::uint32_t x = keyX(cell.key) * 2, y = keyY(cell.key) * 2, z = keyZ(cell.key) * 2;
      for (int c = 0; c < 8; ++c) {
        const int gi = ChildGrid::index(cornerDx(c) * 2, cornerDy(c) * 2, cornerDz(c) * 2);
        g.sign[gi] = (cell.corners >> c) & 1;
        g.known[gi] = 1;
        knownPoints |= 1u << gi;
      }
      const std::uint32_t at[3] = {x, y, z};
      const std::array<std::uint32_t, 2> sent = sent_.grid27(at, 1, kSharedPoints);
      const std::uint32_t sentInside = sent[0], sentOutside = sent[1];
      // Isoz's contexts also know the points a neighbouring leaf implies.
      const std::uint32_t unsent = scheme_ == ContextScheme::Isoz ? kSharedPoints & ~(sentInside | sentOutside) : 0;
      NeighbourLeafSigns neighbours;
      for (std::uint32_t m = unsent; m; m &= m - 1) {
        const int gi = __builtin_ctz(m);
        const int s2 = signFromNeighbourLeaf(l, cell.key, gi % 3, (gi / 3) % 3, gi / 9, neighbours);
        if (s2 >= 0) {
          g.sign[gi] = std::uint8_t(s2);
          g.known[gi] = 1;
          knownPoints |= 1u << gi;
          insidePoints |= std::uint32_t(s2) << gi;
        }
      }
      for (std::uint32_t m = sentInside | sentOutside; m; m &= m - 1) {
        const int gi = __builtin_ctz(m);
        g.sign[gi] = std::uint8_t((sentInside >> gi) & 1);
        g.known[gi] = 1;
      }
      knownPoints |= sentInside | sentOutside;
      if (ref_) insidePoints |= kInsideCorners[cell.corners] | sentInside;  // (read by the reference's contexts only)

      // Inter frame: the reference's signs at the 27 points, asked once. Its
      // contexts read the known points as masks: knownPoints and
      // insidePoints as they stand here, with the signs coded since
      // (newInside, newOutside).
      const std::uint32_t refInside = ref_ ? referenceGrid(l + 1, x, y, z) : 0;

      // The points not known yet, in the order the children's corners meet them.
      std::uint32_t newInside = 0, newOutside = 0;
      for (std::uint32_t visits = order.order(~knownPoints & ((1u << 27) - 1)); visits; visits &= visits - 1) {
        const SignVisitOrder::Visit& v = order.visit[std::size_t(__builtin_ctz(visits))];
        const int gi = v.point, ch = v.child, k = v.corner;
        const std::size_t intraCtx = signContext(scheme_, g, ch, k, cell.corners);
        BitModel& model = models_.sign[intraCtx];
        int bit;
        if (ref_) {
          const ReferenceSignContext rc = referenceSignContext(
              knownPoints | newInside | newOutside, insidePoints | newInside, ch, k, refInside, view_.depth() - 1 - l);
          BitModel& reference = models_.referenceSign[rc.context];
          bit = models_.mixer.mixAndUpdate(rc.mixerSet, {&model, &reference}, [&](std::uint32_t p) {
            return coder.codeWith(p, [&] { return (truthChildren[ch].corners >> k) & 1; });
          });
          model.update(bit);
          reference.update(bit);
        } else {
          bit = coder.code(model, [&] { return (truthChildren[ch].corners >> k) & 1; });
        }
        // (Past the end of a cut stream bits are noise: the cell is dropped below.)
        if (bit && onDomainBoundary(l, x, y, z, gi) && !coder.unreliable()) insideOnBoundary(l, i);
        // The paper's contexts send signs a neighbouring leaf already
        // implies; an encoder's always agree with the leaf (the surface
        // would have a hole there otherwise).
        if (!truth_ && scheme_ == ContextScheme::Paper && gi != 13 && !coder.unreliable()) {
          const int implied = signFromNeighbourLeaf(l, cell.key, gi % 3, (gi / 3) % 3, gi / 9, neighbours);
          if (implied >= 0 && implied != bit)
            throw FormatError("corrupted stream: octree level " + std::to_string(brickLevel_ + l) + " cell " +
                              std::to_string(i) + ": a sign contradicts the leaf next to it");
        }
        g.sign[gi] = std::uint8_t(bit);
        g.known[gi] = 1;
        (bit ? newInside : newOutside) |= 1u << gi;
      }
      if (coder.unreliable()) {
        // This cell's children are not all trustworthy: it and every later
        // refined cell stay undecided.
        for (std::size_t j = i; j < level.size(); ++j)
          if (level[j].state == CellState::Refined) setState(l, j, CellState::Pending);
        return false;
      }
      sent_.set27(at, 1, {newInside & kSharedPoints, newOutside & kSharedPoints});
      if (!out_) continue;
      for (int ch = 0; ch < 8; ++ch) {
        OctreeCell child;
        child.key = childKey(cell.key, ch);
        for (int k = 0; k < 8; ++k) child.corners |= std::uint8_t(g.sign[ChildGrid::of(ch, k)] << k);
        child.state = childrenAreLeaves ? CellState::Leaf : CellState::Pending;
        if (truthChildren && (truthChildren[ch].key != child.key || truthChildren[ch].corners != child.corners))
          throw std::logic_error("octree traversal diverged from the input octree at level " + std::to_string(l + 1) +
                                 " cell " + std::to_string(base + ch) + " corners " + std::to_string(child.corners) +
                                 " vs " + std::to_string(truthChildren[ch].corners));
        out_->level(l + 1).add(child);
      }
    }
    return true;
  }

 private:
  // The reference's signs at the 3 x 3 x 3 lattice points from (px, py, pz)
  // of local level m, as a mask of the inside ones among `points`.
  std::uint32_t referenceGrid(int m, std::uint32_t px, std::uint32_t py, std::uint32_t pz,
                              std::uint32_t points = (1u << 27) - 1) const {
    const int shift = whole_.levels - (brickLevel_ + m);
    const std::int64_t p[3] = {(std::int64_t(keyX(brickKey_)) << m) + px, (std::int64_t(keyY(brickKey_)) << m) + py,
                               (std::int64_t(keyZ(brickKey_)) << m) + pz};
    return ref_->inside27(whole_.origin[0] + (p[0] << shift), whole_.origin[1] + (p[1] << shift),
                          whole_.origin[2] + (p[2] << shift), std::int64_t(1) << shift, points);
  }

  // Does the reference have, at the centre of the homogeneous level-l cell or
  // at the centres of its faces, a sign other than the cell's? Then its
  // surface passes through the cell, and the cell is more likely refined.
  int referenceDiffersInside(int l, const OctreeCell& cell) const {
    static constexpr int kPoints[7] = {13, 12, 14, 10, 16, 4, 22};  // the centre, then the face centres
    std::uint32_t mask = 0;
    for (int i : kPoints) mask |= 1u << i;
    const std::uint32_t inside = referenceGrid(l + 1, keyX(cell.key) * 2, keyY(cell.key) * 2, keyZ(cell.key) * 2, mask);
    return inside != ((cell.corners & 1) ? mask : 0u);
  }

  // Is point gi of the child grid of the level-l cell at (x, y, z) / 2 on the
  // boundary of the whole domain (brick coordinates included)?
  bool onDomainBoundary(int l, std::uint32_t x, std::uint32_t y, std::uint32_t z, int gi) const {
    const std::uint64_t p[3] = {x + std::uint32_t(gi % 3), y + std::uint32_t((gi / 3) % 3), z + std::uint32_t(gi / 9)};
    const std::uint64_t b[3] = {keyX(brickKey_), keyY(brickKey_), keyZ(brickKey_)};
    const std::uint64_t limit = std::uint64_t(1) << (brickLevel_ + l + 1);
    for (int a = 0; a < 3; ++a) {
      const std::uint64_t g = (b[a] << (l + 1)) + p[a];
      if (g == 0 || g == limit) return true;
    }
    return false;
  }

  // Every point on the domain boundary is outside: that is what closes the
  // surface (Dual Contouring gives sign changes on the boundary no polygon),
  // so no encoder sends an inside sign there, and a decoder that meets one
  // has a corrupt stream (meshing it would give an open, non-manifold surface).
  [[noreturn]] void insideOnBoundary(int l, std::size_t cell) const {
    const std::string where = "octree level " + std::to_string(brickLevel_ + l) + " cell " + std::to_string(cell) +
                              (top_ ? " of brick (" + std::to_string(keyX(brickKey_)) + ", " +
                                          std::to_string(keyY(brickKey_)) + ", " + std::to_string(keyZ(brickKey_)) + ")"
                                    : std::string());
    if (truth_) throw std::invalid_argument("the octree has an inside point on the domain boundary (" + where + ")");
    throw FormatError("corrupted stream: an inside sign on the domain boundary (" + where + ")");
  }

  // What the 26 level-l neighbours of one cell say (neighbourLeafSign), each
  // asked at most once: the points of a cell's child grid share neighbours
  // (a face's centre and its 4 edge midpoints all ask the face neighbour),
  // and the look-ups were a twelfth of a decode. Valid while one cell's
  // signs are coded: leaves are decided in the leaf pass, before.
  struct NeighbourLeafSigns {
    std::int8_t sign[27];  // by (dx + 1) + 3 (dy + 1) + 9 (dz + 1); kUnasked until asked
    static constexpr std::int8_t kUnasked = -2;
    NeighbourLeafSigns() { std::fill(sign, sign + 27, kUnasked); }
  };

  // Sign implied by a leaf cell that shares point (a, b, c) of cell `key`'s
  // child grid, or -1. Candidates are the level-l cells around the point.
  // (Two leaves that share a point agree on its sign, so the order in which
  // they are asked does not matter.)
  int signFromNeighbourLeaf(int l, Key key, int a, int b, int c, NeighbourLeafSigns& memo) const {
    const int off[3] = {a, b, c};
    int lo[3], hi[3];
    for (int d = 0; d < 3; ++d) {
      lo[d] = off[d] == 0 ? -1 : 0;
      hi[d] = off[d] == 2 ? 1 : 0;
    }
    for (int dz = lo[2]; dz <= hi[2]; ++dz)
      for (int dy = lo[1]; dy <= hi[1]; ++dy)
        for (int dx = lo[0]; dx <= hi[0]; ++dx) {
          if (dx == 0 && dy == 0 && dz == 0) continue;
          std::int8_t& s = memo.sign[(dx + 1) + 3 * (dy + 1) + 9 * (dz + 1)];
          if (s == NeighbourLeafSigns::kUnasked) s = std::int8_t(neighbourLeafSign(l, key, dx, dy, dz));
          if (s >= 0) return s;
        }
    return -1;
  }

  // The sign of the leaf that holds the level-l cell `key` + (dx, dy, dz), or
  // -1 (no leaf: the cell exists and is refined; or outside the domain). A
  // missing cell is covered by its deepest existing ancestor, which then must
  // be a leaf.
  int neighbourLeafSign(int l, Key key, int dx, int dy, int dz) const {
    const std::int64_t limit = std::int64_t(1) << l;
    const std::int64_t cx = std::int64_t(keyX(key)) + dx, cy = std::int64_t(keyY(key)) + dy,
                       cz = std::int64_t(keyZ(key)) + dz;
    if (cx < 0 || cy < 0 || cz < 0 || cx >= limit || cy >= limit || cz >= limit)
      return top_ ? signFromTopLeaf(l, cx, cy, cz) : -1;  // outside the brick; without a top, the domain
    // The 8 children of a cell, and the cells after them, ask the same
    // neighbours again: a direct-mapped memo of this pass's answers by the
    // cell's low coordinate bits (a hit is a compare; a descent of leaves_
    // three dependent loads).
    const Key k = packKey(std::uint32_t(cx), std::uint32_t(cy), std::uint32_t(cz));
    NeighbourMemo& e = neighbourMemo_[(cx & 15) | ((cy & 15) << 4) | ((cz & 15) << 8)];
    if (e.key == k && e.pass == pass_) return e.sign;
    // A leaf at level l or above holds the cell iff its region holds the
    // cell's first point (a leaf has no cells below it).
    const int shift = view_.depth() - l;
    const std::uint32_t o[3] = {std::uint32_t(cx) << shift, std::uint32_t(cy) << shift, std::uint32_t(cz) << shift};
    const std::uint32_t in = leaves_.sets(o[0], o[1], o[2]);
    const int sign = in & kUnderLeaf ? int(in & kUnderInsideLeaf ? 1 : 0) : -1;
    e = NeighbourMemo{k, sign, pass_};
    return sign;
  }
  struct NeighbourMemo {
    Key key = 0;
    std::int32_t sign = -1;
    std::uint32_t pass = 0;  // the sign pass that asked (0: none)
  };

  // A brick's neighbour cell (cx, cy, cz) at local level l, outside the brick:
  // the sign of the top leaf that covers it, or -1 (outside the domain, or in
  // another brick, whose cells this brick must not depend on).
  int signFromTopLeaf(int l, std::int64_t cx, std::int64_t cy, std::int64_t cz) const {
    const std::int64_t g[3] = {(std::int64_t(keyX(brickKey_)) << l) + cx, (std::int64_t(keyY(brickKey_)) << l) + cy,
                               (std::int64_t(keyZ(brickKey_)) << l) + cz};
    const std::int64_t limit = std::int64_t(1) << (brickLevel_ + l);
    for (std::int64_t v : g)
      if (v < 0 || v >= limit) return -1;
    Key k = packKey(std::uint32_t(g[0] >> l), std::uint32_t(g[1] >> l), std::uint32_t(g[2] >> l));
    for (int m = brickLevel_; m >= 0; --m, k = parentKey(k)) {
      const OctreeCell* cell = top_->find(m, k);
      if (!cell) continue;
      if (cell->state == CellState::Leaf) return cell->corners & 1;
      return -1;
    }
    return -1;
  }

  void setState(int l, std::size_t i, CellState state) {
    if (out_) out_->level(l)[i].state = state;
  }

  // The finest-lattice regions of the leaves decided so far, and which are
  // inside: signFromNeighbourLeaf's look-ups, without a hash look-up per
  // level of each neighbour's ancestors.
  int gridLevels() const { return view_.depth() < 1 ? 1 : view_.depth(); }
  void markLeaf(int l, const OctreeCell& cell) {
    const int shift = view_.depth() - l;
    const std::uint32_t o[3] = {keyX(cell.key) << shift, keyY(cell.key) << shift, keyZ(cell.key) << shift};
    leaves_.fill(o, std::uint32_t(1) << shift, cell.corners & 1 ? kUnderLeaf | kUnderInsideLeaf : kUnderLeaf);
  }

  SignOctree* out_;         // the reconstruction (null: encoding straight from the input)
  const SignOctree& view_;  // what the traversal walks: *out_, or the input octree
  const SignOctree* truth_;
  ContextScheme scheme_;
  OctreeModels& models_;
  // The points of a child grid that other cells' child grids share: all but
  // the 8 corners of the cell (known already) and the centre.
  static constexpr std::uint32_t kSharedPoints =
      ((1u << 27) - 1) &
      ~((1u << 0) | (1u << 2) | (1u << 6) | (1u << 8) | (1u << 13) | (1u << 18) | (1u << 20) | (1u << 24) | (1u << 26));
  // Points of level l+1 sent in this pass: set 0 inside, set 1 outside (one
  // descent for both).
  SparseBitPlanes<2> sent_;
  // Finest-lattice points under a leaf (markLeaf), and under an inside one.
  static constexpr std::uint32_t kUnderLeaf = 1, kUnderInsideLeaf = 2;
  SparseBitPlanes<2> leaves_;
  static constexpr std::size_t kNeighbourMemoSize = 4096;
  mutable std::vector<NeighbourMemo> neighbourMemo_;  // neighbourLeafSign's answers, by pass
  std::uint32_t pass_ = 0;                            // sign passes begun
  const SignOctree* top_ = nullptr;                   // brick mode: levels 0..brickLevel_ of the whole octree
  int brickLevel_ = 0;
  Key brickKey_ = 0;
  const SignReference* ref_ = nullptr;  // inter frame: the previous frame
  Domain whole_;                        // ... and the whole octree's domain
};

}  // namespace isoz
