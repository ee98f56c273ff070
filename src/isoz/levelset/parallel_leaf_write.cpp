#include "isoz/levelset/parallel_leaf_write.h"

#include <algorithm>
#include <cstdint>
#include <sstream>
#include <string>
#include <vector>

#include <openvdb/io/io.h>
#include <tbb/parallel_pipeline.h>
#include <tbb/task_arena.h>

namespace isoz::levelset {
namespace {

using Leaf = openvdb::FloatTree::LeafNodeType;

// Leaves a batch: about 0.5 MB of output for a level set's leaves (their
// inactive values compress to one or two floats), so that the pipeline's
// batches in flight stay a few MB whatever the grid's size.
constexpr std::size_t kBatchLeaves = 512;

struct Batch {
  std::size_t begin = 0, end = 0;
  std::string bytes;
};

}  // namespace

void ParallelWriteGrid::writeBuffers(std::ostream& os) const {
  if (saveFloatAsHalf()) {
    openvdb::FloatGrid::writeBuffers(os);
    return;
  }
  std::vector<const Leaf*> leaves;
  leaves.reserve(tree().leafCount());
  for (auto it = tree().cbeginLeaf(); it; ++it) leaves.push_back(it.getLeaf());
  // What LeafNode::writeBuffers reads from the stream (io::writeCompressedValues).
  const std::uint32_t compression = openvdb::io::getDataCompression(os);
  const void* background = openvdb::io::getGridBackgroundValuePtr(os);

  std::size_t next = 0;
  const std::size_t tokens = 2 * std::size_t(std::max(1, tbb::this_task_arena::max_concurrency()));
  tbb::parallel_pipeline(tokens,
                         tbb::make_filter<void, Batch>(tbb::filter_mode::serial_in_order, [&](tbb::flow_control& fc) {
                           Batch b;
                           if (next >= leaves.size()) {
                             fc.stop();
                             return b;
                           }
                           b.begin = next;
                           b.end = next = std::min(leaves.size(), next + kBatchLeaves);
                           return b;
                         }) & tbb::make_filter<Batch, Batch>(tbb::filter_mode::parallel, [&](Batch b) {
                           std::ostringstream out;
                           openvdb::io::setDataCompression(out, compression);
                           openvdb::io::setGridBackgroundValuePtr(out, background);
                           for (std::size_t i = b.begin; i < b.end; ++i) leaves[i]->writeBuffers(out, /*toHalf=*/false);
                           b.bytes = out.str();
                           return b;
                         }) & tbb::make_filter<Batch, void>(tbb::filter_mode::serial_in_order, [&](const Batch& b) {
                           os.write(b.bytes.data(), std::streamsize(b.bytes.size()));
                         }));
}

}  // namespace isoz::levelset
