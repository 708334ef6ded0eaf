#pragma once
// The average of a moving load's field in the load's own frame, on a block of sites: samples
// of a row-major nx x ny field, each taken when the load is a whole number of columns k past
// where it was for the first, are shifted back k columns and averaged (at a site over the
// samples that reach it). A field that moves with the load is unchanged; a part that does not
// follow it (a specimen's ringing under a sliding grain) averages down. Used by the strain
// suite's rubber-wheel snapshots (strain_suite.hpp).

#include <cstddef>
#include <vector>

namespace msdm::validation {

class GrainFrameAverage {
public:
  GrainFrameAverage(int nx, int ny);
  // 'field' holds nx * ny values, row by row; the load is 'k' columns (+: towards larger i)
  // past its reference column.
  void add(const std::vector<double>& field, int k);
  int samples() const { return samples_; }
  // The average; sites no sample reached are 0 (none when |k| < nx for some sample).
  std::vector<double> mean() const;

private:
  int nx_, ny_, samples_ = 0;
  std::vector<double> sum_;
  std::vector<int> count_;
};

} // namespace msdm::validation
