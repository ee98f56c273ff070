// A float grid's .vdb write with its leaves serialised in parallel.
//
// OpenVDB's io::File::write is serial, and most of it is the leaves: each
// one's value mask, its active-mask compression and its Blosc (or zip)
// block, one leaf after another (0.43 s of CPU for the dragon at 1024, 10.8 M
// band voxels, on one thread while the other waits). Each leaf's bytes
// depend only on the leaf and on two settings of the stream (its compression
// flags and the grid's background, which RootNode::writeTopology sets), so
// ParallelWriteGrid serialises batches of leaves on the TBB threads with
// LeafNode::writeBuffers itself, into buffers of their own, and writes them
// in tree order (the order of Tree::writeBuffers): the file is the bytes
// OpenVDB writes, apart from the file's UUID. Everything else of the write
// (header, metadata, transform, topology) is still OpenVDB's own.
#pragma once

#include <ostream>

#include <openvdb/openvdb.h>

namespace isoz::levelset {

// Shares `grid`'s tree, metadata and transform (a shallow copy): give it to
// io::File::write in place of the grid. Half-float grids (saveFloatAsHalf)
// are written by OpenVDB's own serial path. The leaves must be in memory
// (a grid built in memory, as the level-set output's, or read without
// delayed loading): a delay-loaded leaf loads its values as it is written.
class ParallelWriteGrid final : public openvdb::FloatGrid {
 public:
  explicit ParallelWriteGrid(openvdb::FloatGrid& grid) : openvdb::FloatGrid(grid, openvdb::ShallowCopy()) {}
  void writeBuffers(std::ostream& os) const override;
};

}  // namespace isoz::levelset
