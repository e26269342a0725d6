// BatchedSum: a double-precision sum that does not lose digits over millions of terms. Terms are
// added plainly into a batch of 4096 (as OpenImageIO's image comparison does); the batch sums are
// then added pairwise. The error is about (4096 + log2(n / 4096)) ulps of the sum of |terms| in
// the worst case, against n ulps for one running sum.
#pragma once

#include <cstddef>
#include <vector>

namespace dvr {

class BatchedSum {
  public:
    static constexpr int kBatchSize = 4096;

    void add(double term) {
        batch_ += term;
        if (++in_batch_ == kBatchSize) {
            batches_.push_back(batch_);
            batch_ = 0.0;
            in_batch_ = 0;
        }
    }

    // The sum of every term added so far (pairwise over the finished batches, then the open one).
    double total() const { return pairwise(0, batches_.size()) + batch_; }

  private:
    double pairwise(std::size_t begin, std::size_t end) const {
        if (end - begin == 0) return 0.0;
        if (end - begin == 1) return batches_[begin];
        const std::size_t middle = begin + (end - begin) / 2;
        return pairwise(begin, middle) + pairwise(middle, end);
    }

    double batch_ = 0.0;
    int in_batch_ = 0;
    std::vector<double> batches_;
};

}  // namespace dvr
